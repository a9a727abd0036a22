"""Timelines: samples at times, read at any time by linear interpolation, and the clock that plays
them (play, pause, scrub, speed, loop)."""

from __future__ import annotations

import threading
import time
from collections.abc import Callable

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import _args
from ..errors import InvalidInputError

__all__ = ["Track", "Clock"]

_Array = NDArray[np.float64]


class Track:
    """Samples ``values`` (k, ...) at increasing ``times`` (k,), read by :meth:`at`.

    ``times`` defaults to ``0, dt, 2 dt, ...``. Between samples the value is interpolated
    linearly (joint angles and base poses between two close samples); before the first and after
    the last sample it is held.

    Examples
    --------
    >>> from mrkit.viewer.playback import Track
    >>> tr = Track("theta", [[0.0, 0.0], [1.0, 2.0]], times=[0.0, 2.0])
    >>> tr.at(0.5), tr.at(5.0)
    (array([0.25, 0.5 ]), array([1., 2.]))
    """

    def __init__(
        self,
        name: str,
        values: ArrayLike,
        times: ArrayLike | None = None,
        dt: float | None = None,
    ) -> None:
        v = _args.array(name, values)
        if v.ndim < 1 or v.shape[0] < 1:
            raise InvalidInputError(
                f"{name}: expected at least one sample (k, ...), got shape {v.shape}"
            )
        if not np.all(np.isfinite(v)):
            raise InvalidInputError(f"{name}: contains NaN or infinite entries")
        k = v.shape[0]
        if times is None:
            step = 1.0 if dt is None else _args.positive("dt", dt)
            t = np.arange(k) * step
        else:
            if dt is not None:
                raise InvalidInputError("times, dt: give one of them, not both")
            t = _args.array("times", times)
            if t.shape != (k,):
                raise InvalidInputError(
                    f"times: expected ({k},) times, one per sample of {name}, got {t.shape}"
                )
            if not np.all(np.isfinite(t)) or np.any(np.diff(t) <= 0):
                raise InvalidInputError("times: expected finite, strictly increasing times")
        self.name, self.values, self.times = name, v, t

    @property
    def start(self) -> float:
        return float(self.times[0])

    @property
    def end(self) -> float:
        return float(self.times[-1])

    def at(self, t: float) -> _Array:
        """The value at time ``t`` (linear interpolation, held outside the samples)."""
        tt = self.times
        if t <= tt[0]:
            return self.values[0].copy()
        if t >= tt[-1]:
            return self.values[-1].copy()
        i = int(np.searchsorted(tt, t, side="right")) - 1
        s = (t - tt[i]) / (tt[i + 1] - tt[i])
        return (1.0 - s) * self.values[i] + s * self.values[i + 1]


class Clock:
    """A playback clock on ``[start, end]`` ticking in a daemon thread at ``fps``.

    While playing, the time advances by the wall-clock time elapsed times ``speed``, and
    ``on_time(t)`` is called; at the end it wraps to the start when ``loop``, else pauses.
    """

    def __init__(self, on_time: Callable[[float], None], fps: float = 30.0) -> None:
        self.on_time = on_time
        self.start, self.end = 0.0, 0.0
        self.time = 0.0
        self.speed = 1.0
        self.loop = True
        self.playing = False
        self._period = 1.0 / fps
        self._stop = threading.Event()
        self._lock = threading.Lock()
        self._thread: threading.Thread | None = None

    def set_range(self, start: float, end: float) -> None:
        self.start, self.end = float(start), float(end)
        self.time = min(max(self.time, self.start), self.end)

    def seek(self, t: float) -> None:
        """Jump to ``t`` (clipped to the range) and show it."""
        with self._lock:
            self.time = min(max(float(t), self.start), self.end)
            t_now = self.time
        self.on_time(t_now)

    def play(self) -> None:
        self.playing = True
        if self._thread is None:
            self._thread = threading.Thread(
                target=self._run, name="mrkit-viewer-clock", daemon=True
            )
            self._thread.start()

    def pause(self) -> None:
        self.playing = False

    def stop(self) -> None:
        """End the thread (the viewer's shutdown)."""
        self.playing = False
        self._stop.set()
        if self._thread is not None and self._thread is not threading.current_thread():
            self._thread.join(timeout=2.0)
        self._thread = None

    def _advance(self, elapsed: float) -> float | None:
        with self._lock:
            if not self.playing or self.end <= self.start:
                return None
            t = self.time + elapsed * self.speed
            if t > self.end:
                if self.loop:
                    t = self.start + (t - self.end) % (self.end - self.start)
                else:
                    t, self.playing = self.end, False
            self.time = t
            return t

    def _run(self) -> None:
        last = time.monotonic()
        while not self._stop.wait(self._period):
            now = time.monotonic()
            t = self._advance(now - last)
            last = now
            if t is not None:
                self.on_time(t)
