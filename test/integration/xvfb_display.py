"""A private X server (Debian's Xvfb) for the GUI and RViz tests, and helpers to look at it.

``Xvfb -displayfd`` picks a free display number itself, so tests running at the same time on one
machine never share (or fight over) a display.
"""

from __future__ import annotations

import os
import select
import subprocess
import time
from pathlib import Path
from typing import Callable


class XvfbError(RuntimeError):
    """The X server did not start, or a screenshot / window query failed."""


class Xvfb:
    """``with Xvfb() as x:`` starts Xvfb, ``x.display`` is its DISPLAY (":N"); stopped on exit."""

    def __init__(self, screen: str = "1280x1024x24", start_timeout_s: float = 30.0) -> None:
        self.screen = screen
        self.start_timeout_s = start_timeout_s
        self.display = ""
        self._proc: subprocess.Popen[bytes] | None = None

    def __enter__(self) -> "Xvfb":
        r, w = os.pipe()
        self._proc = subprocess.Popen(
            ["Xvfb", "-displayfd", str(w), "-screen", "0", self.screen, "-nolisten", "tcp"],
            pass_fds=(w,), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
        )
        os.close(w)
        number = b""
        try:
            while not number.endswith(b"\n"):
                ready, _, _ = select.select([r], [], [], self.start_timeout_s)
                chunk = os.read(r, 16) if ready else b""
                if not chunk:
                    raise XvfbError(f"Xvfb gave no display number within {self.start_timeout_s} s")
                number += chunk
        except XvfbError:
            self.__exit__()
            raise
        finally:
            os.close(r)
        self.display = f":{int(number)}"
        return self

    def __exit__(self, *exc: object) -> None:
        if self._proc is not None and self._proc.poll() is None:
            self._proc.terminate()
            self._proc.wait(timeout=10)
        self._proc = None

    def env(self) -> dict[str, str]:
        """The current environment with DISPLAY set to this server."""
        return {**os.environ, "DISPLAY": self.display}

    def screenshot(self, path: Path, crop: tuple[int, int, int, int] | None = None) -> Path:
        """Save the screen (or the ``(width, height, x, y)`` part of it) as PNG with ImageMagick's import."""
        path.parent.mkdir(parents=True, exist_ok=True)
        cmd = ["import", "-display", self.display, "-window", "root"]
        if crop is not None:
            cmd += ["-crop", "{}x{}+{}+{}".format(*crop)]
        subprocess.run([*cmd, str(path)], check=True, timeout=60, capture_output=True)
        if not path.is_file() or path.stat().st_size == 0:
            raise XvfbError(f"import wrote no image to {path}")
        return path

    def find_windows(self, name: str) -> list[str]:
        """Ids of the windows whose title matches ``name`` (xdotool search --name)."""
        r = subprocess.run(["xdotool", "search", "--name", name], env=self.env(), capture_output=True, text=True, timeout=30)
        return r.stdout.split()

    def window_name(self, window: str) -> str:
        """A window's title (xdotool getwindowname)."""
        r = subprocess.run(["xdotool", "getwindowname", window], env=self.env(), capture_output=True, text=True, timeout=30)
        return r.stdout.strip()


def wait_for(condition: Callable[[], object], timeout_s: float, step: Callable[[], None] | None = None,
             period_s: float = 0.02) -> bool:
    """Whether ``condition()`` became true within timeout_s (wall clock), calling ``step`` (e.g. a Tk
    update) between checks. A generous bound on a wait, never a timing assertion."""
    end = time.monotonic() + timeout_s
    while True:
        if step is not None:
            step()
        if condition():
            return True
        if time.monotonic() > end:
            return False
        time.sleep(period_s)
