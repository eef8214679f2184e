"""An emulated Robotiq 2F-85 on the slave side of a pseudo-terminal, for the Modbus RTU driver's tests.

It implements the register map of Robotiq's 2F-85 & 2F-140 Instruction Manual (section 4): function
16 writes the action registers from 0x03E8, functions 3 and 4 read the status from 0x07D0; other
functions and addresses get Modbus exceptions; requests with a bad CRC or for another slave get no
answer, as on a real bus. The fingers move at the commanded speed (wall clock), stop on an object
placed at a given opening, and the activation takes ``activation_s``. A test can corrupt the CRC of
answers, silence the gripper or raise a gFLT fault.

It is written apart from hri_assembly_task.robotiq_rtu (its own CRC, table-driven; its own
count <-> mm map) so that a mistake in the driver is not mirrored here.
"""

from __future__ import annotations

import os
import select
import threading
import time
import tty
from dataclasses import dataclass, field

STROKE_MM = 85.0
SPEED_MM_S = (20.0, 150.0)
FORCE_N = (20.0, 235.0)


def _crc_table() -> list[int]:
    table = []
    for i in range(256):
        c = i
        for _ in range(8):
            c = (c >> 1) ^ 0xA001 if c & 1 else c >> 1
        table.append(c)
    return table


_TABLE = _crc_table()


def crc(data: bytes) -> bytes:
    """CRC-16/MODBUS, table-driven, as the two bytes sent (low first)."""
    c = 0xFFFF
    for b in data:
        c = (c >> 8) ^ _TABLE[(c ^ b) & 0xFF]
    return bytes([c & 0xFF, c >> 8])


def mm_of_count(count: float) -> float:
    """The emulated fingers: 0x00 = 85 mm open, 0xFF = 0 mm closed."""
    return STROKE_MM * (1.0 - count / 255.0)


def count_of_mm(mm: float) -> float:
    return 255.0 * (1.0 - mm / STROKE_MM)


@dataclass
class Emulated2F85:
    """The gripper's state; every field may be read by a test (under ``lock``)."""

    slave_id: int = 9
    activation_s: float = 0.2
    activated: bool = False
    object_mm: float | None = None
    position: float = 0.0                       # gPO as a float count
    output: list[int] = field(default_factory=lambda: [0] * 8)   # registers from 0x03E8
    fault: int = 0
    injected_fault: int = 0
    silent: bool = False
    corrupt_answers: int = 0
    writes: list[list[int]] = field(default_factory=list)
    requests: int = 0
    bad_crc_requests: int = 0
    _activating_until: float | None = None
    _last: float = field(default_factory=time.monotonic)

    def __post_init__(self) -> None:
        if self.activated:
            self.output[0] |= 0x0100  # an activated gripper has seen rACT = 1

    # ---- registers
    @property
    def rACT(self) -> int:
        return (self.output[0] >> 8) & 0x01

    @property
    def rGTO(self) -> int:
        return (self.output[0] >> 11) & 0x01

    @property
    def rPR(self) -> int:
        return self.output[1] & 0xFF

    @property
    def rSP(self) -> int:
        return (self.output[2] >> 8) & 0xFF

    @property
    def rFR(self) -> int:
        return self.output[2] & 0xFF

    @property
    def speed_mm_s(self) -> float:
        """The commanded finger speed [mm/s] (0x00 slowest, 0xFF fastest)."""
        return SPEED_MM_S[0] + (SPEED_MM_S[1] - SPEED_MM_S[0]) * self.rSP / 255.0

    @property
    def force_n(self) -> float:
        """The commanded grip force [N]."""
        return FORCE_N[0] + (FORCE_N[1] - FORCE_N[0]) * self.rFR / 255.0

    @property
    def width_mm(self) -> float:
        return mm_of_count(self.position)

    def gSTA(self) -> int:
        if self.activated:
            return 3
        return 1 if self._activating_until is not None else 0

    def gOBJ(self) -> int:
        if not (self.activated and self.rGTO):
            return 0
        if self.object_mm is not None and abs(self.position - count_of_mm(self.object_mm)) < 1e-6 < self.rPR - self.position:
            return 2
        return 3 if abs(self.position - self.rPR) < 1e-6 else 0

    def status_registers(self) -> list[int]:
        gact = self.rACT if self.activated or self._activating_until is not None else 0
        gobj = self.gOBJ()
        status = gact | (self.rGTO << 3) | (self.gSTA() << 4) | (gobj << 6)
        moving = self.activated and self.rGTO and gobj == 0
        current = round(self.rFR * 0.5) if gobj == 2 else (5 if moving else 0)
        regs = [status << 8, (self.fault << 8) | self.rPR, (round(self.position) << 8) | current]
        return regs + [0] * 5

    # ---- time
    def advance(self, now: float) -> None:
        dt, self._last = now - self._last, now
        if self._activating_until is not None and now >= self._activating_until:
            self._activating_until, self.activated, self.position = None, True, 0.0
        if self.injected_fault:
            self.fault = self.injected_fault
        elif self.rGTO and self._activating_until is not None:
            self.fault = 0x05
        elif self.rGTO and not self.rACT:
            self.fault = 0x07
        else:
            self.fault = 0
        if not (self.activated and self.rGTO) or self.fault >= 0x08:
            return
        step = count_of_mm(0.0) / STROKE_MM * self.speed_mm_s * dt
        target = float(self.rPR)
        if target > self.position and self.object_mm is not None:
            target = min(target, max(self.position, count_of_mm(self.object_mm)))
        if abs(target - self.position) <= step:
            self.position = target
        else:
            self.position += step if target > self.position else -step

    def write(self, address: int, values: list[int], now: float) -> None:
        was_active = self.rACT
        self.output[address - 0x03E8:address - 0x03E8 + len(values)] = values
        self.writes.append(list(values))
        if not self.rACT:
            self.activated, self._activating_until, self.injected_fault = False, None, 0
        elif not was_active:
            self._activating_until = now + self.activation_s


class RobotiqEmulator:
    """``with RobotiqEmulator() as emu:`` serves an :class:`Emulated2F85` on ``emu.port`` (a pty)."""

    def __init__(self, **state: object) -> None:
        self.gripper = Emulated2F85(**state)  # type: ignore[arg-type]
        self.lock = threading.Lock()
        self._stop = threading.Event()
        self._master, self._slave = os.openpty()
        tty.setraw(self._slave)
        self.port = os.ttyname(self._slave)
        self._thread = threading.Thread(target=self._serve, daemon=True)

    def __enter__(self) -> "RobotiqEmulator":
        self._thread.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self._stop.set()
        self._thread.join(timeout=5.0)
        os.close(self._master)
        os.close(self._slave)

    def set(self, **fields: object) -> None:
        """Change the gripper's state (object_mm, silent, corrupt_answers, injected_fault, ...)."""
        with self.lock:
            for k, v in fields.items():
                setattr(self.gripper, k, v)

    def get(self, name: str) -> object:
        with self.lock:
            value = getattr(self.gripper, name)
            return list(value) if isinstance(value, list) else value

    def _serve(self) -> None:
        buf = b""
        while not self._stop.is_set():
            ready, _, _ = select.select([self._master], [], [], 0.002)
            if ready:
                try:
                    buf += os.read(self._master, 512)
                except OSError:
                    buf = b""
            with self.lock:
                self.gripper.advance(time.monotonic())
                while True:
                    frame, buf = self._take_frame(buf)
                    if frame is None:
                        break
                    answer = self._answer(frame)
                    if answer is not None:
                        os.write(self._master, answer)

    @staticmethod
    def _take_frame(buf: bytes) -> tuple[bytes | None, bytes]:
        if len(buf) < 2:
            return None, buf
        fc = buf[1]
        if fc in (0x03, 0x04):
            n = 8
        elif fc == 0x10:
            if len(buf) < 7:
                return None, buf
            n = 9 + buf[6]
        else:
            return buf, b""  # an unknown function: the rest of what came is its frame
        return (buf[:n], buf[n:]) if len(buf) >= n else (None, buf)

    def _answer(self, frame: bytes) -> bytes | None:
        g = self.gripper
        g.requests += 1
        if len(frame) < 4 or crc(frame[:-2]) != frame[-2:]:
            g.bad_crc_requests += 1
            return None
        if frame[0] != g.slave_id or g.silent:
            return None
        fc = frame[1]
        address = int.from_bytes(frame[2:4], "big")
        if fc in (0x03, 0x04):
            count = int.from_bytes(frame[4:6], "big")
            if not (0x07D0 <= address and address + count <= 0x07D8):
                return self._reply(bytes([g.slave_id, fc | 0x80, 0x02]))
            regs = g.status_registers()[address - 0x07D0:address - 0x07D0 + count]
            body = bytes([g.slave_id, fc, 2 * count]) + b"".join(r.to_bytes(2, "big") for r in regs)
        elif fc == 0x10:
            count = int.from_bytes(frame[4:6], "big")
            if not (0x03E8 <= address and address + count <= 0x03F0):
                return self._reply(bytes([g.slave_id, fc | 0x80, 0x02]))
            values = [int.from_bytes(frame[7 + 2 * i:9 + 2 * i], "big") for i in range(count)]
            g.write(address, values, time.monotonic())
            body = frame[:6]
        else:
            body = bytes([g.slave_id, fc | 0x80, 0x01])
        return self._reply(body)

    def _reply(self, body: bytes) -> bytes:
        out = body + crc(body)
        if self.gripper.corrupt_answers > 0:
            self.gripper.corrupt_answers -= 1
            out = out[:-1] + bytes([out[-1] ^ 0x5A])
        return out
