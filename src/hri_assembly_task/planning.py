"""Planning off the 1 kHz path (architecture.md, "Timing").

IK and target construction run as jobs: the control tick submits one and keeps executing the active
segment. A job's result takes effect at a fixed tick (``due``), so in lockstep a run repeats
exactly: if the result is late there, a deterministic controller waits for it, a real-time one
uses it at the first tick after it is ready.
"""

from __future__ import annotations

import concurrent.futures as cf
import sys
from typing import Any, Callable


class InlinePlanner:
    """Runs each job at once, in the caller's thread (tests, and the simplest deterministic use)."""

    def submit(self, fn: Callable[[], Any]) -> cf.Future:
        fut: cf.Future = cf.Future()
        try:
            fut.set_result(fn())
        except Exception as e:  # the job's own error is the job's result
            fut.set_exception(e)
        return fut

    def shutdown(self) -> None:
        pass


class ThreadPlanner:
    """Runs jobs one at a time on a worker thread.

    The interpreter's switch interval is shortened so the control thread gets the GIL back within
    a fraction of a 1 ms tick while a job computes.
    """

    def __init__(self, switch_interval_s: float = 2e-4) -> None:
        sys.setswitchinterval(min(sys.getswitchinterval(), switch_interval_s))
        self._pool = cf.ThreadPoolExecutor(max_workers=1, thread_name_prefix="planner")

    def submit(self, fn: Callable[[], Any]) -> cf.Future:
        return self._pool.submit(fn)

    def shutdown(self) -> None:
        self._pool.shutdown(wait=False, cancel_futures=True)
