"""The fuzz worker: a child process that runs one call per request and reports what happened.

Protocol (over the pipes set up by :class:`Worker`): the parent writes a pickled request
``(label, arg, kind, value)`` (``value`` is used when ``kind == "drawn"``, a value drawn by
Hypothesis; otherwise the worker builds the hostile value itself, so that views and memory
layouts reach the callable exactly as built) and reads a pickled result dict. A crash kills the
process (the parent sees end-of-file); a hang is a missing answer within the timeout. The
parent restarts the worker after either.
"""

from __future__ import annotations

import copy
import math
import os
import pickle
import select
import struct
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

HERE = Path(__file__).resolve().parent


def _send(f: Any, obj: Any) -> None:
    data = pickle.dumps(obj)
    f.write(struct.pack("<Q", len(data)) + data)
    f.flush()


def _recv(f: Any) -> Any:
    head = f.read(8)
    if len(head) < 8:
        raise EOFError
    (n,) = struct.unpack("<Q", head)
    return pickle.loads(f.read(n))


# ------------------------------------------------------------------------------------ child side


def _floats(x: Any, depth: int = 0) -> list[Any]:
    """Every float array or float inside a result (tuples, lists, dicts, dataclass fields)."""
    import numpy as np

    if depth > 3:
        return []
    if isinstance(x, (float, np.floating)):
        return [float(x)]
    if isinstance(x, np.ndarray):
        return [x] if x.dtype.kind in "fc" else []
    if isinstance(x, (list, tuple)):
        return [v for e in x[:64] for v in _floats(e, depth + 1)]
    if isinstance(x, dict):
        return [v for e in list(x.values())[:64] for v in _floats(e, depth + 1)]
    d = getattr(x, "__dict__", None)
    if isinstance(d, dict) and type(x).__module__.startswith("mrkit"):
        return [v for e in list(d.values())[:64] for v in _floats(e, depth + 1)]
    return []


def _nonfinite(x: Any) -> bool:
    import numpy as np

    for v in _floats(x):
        if isinstance(v, float):
            if not math.isfinite(v):
                return True
        elif v.size and not np.isfinite(v).all():
            return True
    return False


def _same(a: Any, b: Any) -> bool:
    """Deep equality of two argument values (NaN equal to NaN), for the input-modified check."""
    import numpy as np

    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        try:
            return bool(
                np.array_equal(
                    np.asarray(a), np.asarray(b), equal_nan=np.asarray(a).dtype.kind in "fc"
                )
            )
        except TypeError:
            return bool(np.array_equal(np.asarray(a), np.asarray(b)))
    if isinstance(a, (list, tuple)) and isinstance(b, (list, tuple)):
        return len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b))
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
        return True
    try:
        return (
            bool(a == b) if isinstance(a, (int, float, str, bytes, type(None), complex)) else True
        )
    except Exception:
        return True


def _close(a: Any, b: Any) -> bool:
    """Results of an equivalent input and of the base input agree (to rounding)."""
    fa, fb = _floats(a), _floats(b)
    import numpy as np

    if len(fa) != len(fb):
        return False
    for x, y in zip(fa, fb):
        x, y = np.asarray(x), np.asarray(y)
        if x.shape != y.shape or not np.allclose(x, y, rtol=1e-12, atol=1e-12, equal_nan=True):
            return False
    return True


def _snapshot(args: dict[str, Any]) -> dict[str, Any]:
    out = {}
    for k, v in args.items():
        try:
            out[k] = copy.deepcopy(v)
        except Exception:
            out[k] = v
    return out


def _run(label: str, arg: str | None, kind: str, value: Any) -> dict[str, Any]:
    import _cases
    import _hostile

    case = _cases.CASES[label]
    args = _snapshot(case.args)
    if arg is not None:
        args[arg] = value if kind == "drawn" else _hostile.make(kind, case.args[arg])
        if args[arg] is _hostile.SKIP:
            return {"status": "skip"}
    before = _snapshot(args)
    t0 = time.perf_counter()
    try:
        result = case.call(args)
    except BaseException as e:
        if isinstance(e, (KeyboardInterrupt, SystemExit)):
            raise
        return {
            "status": "error",
            "type": type(e).__name__,
            "module": type(e).__module__,
            "mro": [c.__name__ for c in type(e).__mro__],
            "message": str(e)[:500],
            "seconds": time.perf_counter() - t0,
        }
    r: dict[str, Any] = {
        "status": "ok",
        "seconds": time.perf_counter() - t0,
        "nonfinite": _nonfinite(result),
        "input_max": _hostile.max_abs(args[arg]) if arg is not None else 0.0,
        "modified": [k for k in args if not _same(args[k], before[k])],
    }
    if arg is not None and kind in _hostile.EQUIVALENT:
        try:
            base = case.call(_snapshot(case.args))
            r["equivalent_ok"] = _close(result, base)
        except Exception:
            r["equivalent_ok"] = False
    return r


def main() -> None:
    sys.path.insert(0, str(HERE))
    proto_out = os.fdopen(os.dup(1), "wb")
    os.dup2(2, 1)  # anything the callables print goes to stderr, never into the protocol
    proto_in = sys.stdin.buffer
    import warnings

    warnings.simplefilter("ignore")
    import _cases  # noqa: F401 - build the table once

    _send(proto_out, {"status": "ready"})
    while True:
        try:
            label, arg, kind, value = _recv(proto_in)
        except EOFError:
            return
        try:
            res = _run(label, arg, kind, value)
        except BaseException as e:
            res = {"status": "harness", "message": f"{type(e).__name__}: {e}"[:500]}
        try:
            _send(proto_out, res)
        except Exception as e:
            _send(proto_out, {"status": "harness", "message": f"result not picklable: {e}"})


# ----------------------------------------------------------------------------------- parent side


class Worker:
    """One reusable child process; :meth:`call` restarts it after a crash or a timeout."""

    def __init__(self, timeout: float = 10.0) -> None:
        self.timeout = timeout
        self.proc: subprocess.Popen[bytes] | None = None
        self.restarts = 0

    def _start(self) -> None:
        # the parent's import path, made absolute (the child runs elsewhere)
        path = [os.path.abspath(p) for p in sys.path if p]
        env = dict(os.environ, PYTHONPATH=os.pathsep.join(path))
        # in a scratch directory: callables given a hostile path (to_urdf(path="abc")) write there
        self._tmp = tempfile.TemporaryDirectory(prefix="mrkit-fuzz-")
        self.proc = subprocess.Popen(
            [sys.executable, str(Path(__file__)), "--worker"],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            stderr=subprocess.DEVNULL,
            cwd=self._tmp.name,
            env=env,
        )
        ready = self._read(60.0)
        if ready is None or ready.get("status") != "ready":
            raise RuntimeError(f"fuzz worker did not start: {ready}")

    def _read(self, timeout: float) -> dict[str, Any] | None:
        assert self.proc is not None and self.proc.stdout is not None
        fd = self.proc.stdout.fileno()
        deadline = time.monotonic() + timeout
        buf = b""
        need = 8
        header = True
        while True:
            left = deadline - time.monotonic()
            if left <= 0:
                return {"status": "hang"}
            r, _, _ = select.select([fd], [], [], left)
            if not r:
                return {"status": "hang"}
            chunk = os.read(fd, need - len(buf))
            if not chunk:
                return None  # the child died
            buf += chunk
            if len(buf) == need:
                if header:
                    (need,) = struct.unpack("<Q", buf)
                    buf, header = b"", False
                    if need == 0:
                        return {}
                else:
                    res: dict[str, Any] = pickle.loads(buf)
                    return res

    def _kill(self) -> None:
        if self.proc is not None:
            self.proc.kill()
            self._reap()
            self.restarts += 1

    def _reap(self) -> int:
        """Wait for the child and close its pipes."""
        assert self.proc is not None
        rc = self.proc.wait()
        for f in (self.proc.stdin, self.proc.stdout):
            if f is not None:
                try:
                    f.close()
                except OSError:  # the pipe of a dead child
                    pass
        self.proc = None
        return rc

    def call(self, label: str, arg: str | None, kind: str, value: Any = None) -> dict[str, Any]:
        if self.proc is None:
            self._start()
        assert self.proc is not None and self.proc.stdin is not None
        try:
            _send(self.proc.stdin, (label, arg, kind, value))
        except BrokenPipeError:
            self._kill()
            return {"status": "crash", "returncode": None}
        res = self._read(self.timeout)
        if res is None:
            rc = self._reap()
            self.restarts += 1
            return {"status": "crash", "returncode": rc}
        if res.get("status") == "hang":
            self._kill()
        return res

    def close(self) -> None:
        if self.proc is not None:
            assert self.proc.stdin is not None
            self.proc.stdin.close()
            try:
                self.proc.wait(timeout=5)
            except subprocess.TimeoutExpired:
                self.proc.kill()
            self._reap()
        if getattr(self, "_tmp", None) is not None:
            self._tmp.cleanup()


if __name__ == "__main__" and sys.argv[1:] == ["--worker"]:
    main()
