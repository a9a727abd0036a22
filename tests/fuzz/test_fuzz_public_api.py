"""Fuzzing every public callable of mrkit (issue 14).

For each callable of the table in ``_cases.py`` (every module's ``__all__``, the ``OpenChain``
constructors and methods, all 47 functions of ``mrkit.modern_robotics``), the base call with valid
arguments must succeed with finite results; then each argument in turn is replaced by every
hostile value of ``_hostile.py`` (a systematic sweep), and by values Hypothesis draws (random
floats including NaN, infinities and subnormals, random shapes and dtypes, None, strings, bytes,
complex and huge integers). Every call runs in a reused child process (``_worker.py``) with a
timeout, and is classified:

crash       the child process died (segfault, abort)
hang        no answer within the timeout
panic       ``pyo3_runtime.PanicException`` reached Python
modified    an input array was changed by the call
wrong       an equivalent input (a list, Fortran order, a strided, big-endian, read-only or
            unaligned view of the same numbers) gave a different result than the base input
nonfinite   a non-finite result from finite inputs below 1e150, without an error
unclear     an exception other than ValueError / TypeError / MemoryError / LinAlgError / mrkit's
            own, or a message that does not name the replaced argument (RuntimeError, the
            library's documented error for a computation that cannot proceed, e.g. a diverged
            simulation from a huge but finite input, is clear without naming it)
clear       a clear error; ok: a finite result

The test fails on any crash, hang, panic, modified, wrong or nonfinite call, and when more than
1% of the calls are unclear; it prints the counts per class. ``MRKIT_FUZZ_EXAMPLES`` sets the
number of Hypothesis draws (default 400; e.g. 20000 for a long run); ``MRKIT_FUZZ_NO_SKIP=1``
ignores the list of defects known to be fixed on other branches (raw counts); run as a script,
``MRKIT_FUZZ_RANDOM=1`` draws new examples each run. Hypothesis runs with the
``ci`` profile of ``tests/conftest.py`` (no example database, derandomized), so the run is
deterministic.
"""

from __future__ import annotations

import fnmatch
import os
import sys
import time
from collections import Counter
from pathlib import Path
from typing import Any

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

sys.path.insert(0, str(Path(__file__).resolve().parent))

import _cases
import _hostile
from _worker import Worker

EXAMPLES = int(os.environ.get("MRKIT_FUZZ_EXAMPLES", "400"))
TIMEOUT = float(os.environ.get("MRKIT_FUZZ_TIMEOUT", "20"))
UNCLEAR_LIMIT = 0.01
LIST_EXAMPLES = int(os.environ.get("MRKIT_FUZZ_LIST", "40"))
FAILING = ("crash", "hang", "panic", "modified", "wrong", "nonfinite")

#: Exceptions that are a clear answer to bad input (by class name anywhere in the MRO).
CLEAR_TYPES = {"ValueError", "TypeError", "MemoryError", "LinAlgError"}

#: Callables whose results hold infinities by definition (documented), not by accident.
DOCUMENTED_INFINITE = {
    "spatial.screw_parameters": "pitch h = inf for a pure translation",
    "robots.description": "unlimited joints have limits +-inf",
    "description.RobotDescription": "unlimited joints have limits +-inf",
    "urdf.load_urdf": "continuous joints have limits +-inf",
    "OpenChain.force_ellipsoid": "infinite semi-axes at a singularity",
    "OpenChain.manipulability_ellipsoid": "condition number inf at a singularity",
    "trajectory.motion_cone": "rows with m = 0 leave sddot unbounded: L = -inf, U = inf",
}

#: Known defects not fixed yet, skipped with the reason (empty today; keep it empty):
#: (callable, argument, hostile kind, class) patterns -> the fix that will remove them.
#: Known hangs are not run (each would cost the whole timeout).
KNOWN_ELSEWHERE: dict[tuple[str, str, str, str], str] = {}


def classify(label: str, arg: str | None, kind: str, res: dict[str, Any]) -> str:
    status = res["status"]
    if status in ("crash", "hang", "harness", "skip"):
        return status
    if status == "error":
        if res["type"] == "PanicException":
            return "panic"
        if "RuntimeError" in res["mro"]:  # NumericalError included
            return "clear"
        clear_type = bool(CLEAR_TYPES & set(res["mro"])) or res["module"].startswith("mrkit")
        named = arg is None or arg.lower() in res["message"].lower()
        return "clear" if clear_type and named else "unclear"
    if res["modified"]:
        return "modified"
    if res.get("equivalent_ok") is False:
        return "wrong"
    if (
        res["nonfinite"]
        and label not in DOCUMENTED_INFINITE
        and res["input_max"] < 1e150
        and kind not in ("nan", "inf", "-inf")
    ):
        return "nonfinite"
    return "ok"


def known(label: str, arg: str | None, kind: str, cls: str) -> str | None:
    if os.environ.get("MRKIT_FUZZ_NO_SKIP"):  # raw counts, every call run
        return None
    for (pl, pa, pk, pc), why in KNOWN_ELSEWHERE.items():
        if (
            fnmatch.fnmatchcase(label, pl)
            and fnmatch.fnmatchcase(arg or "", pa)
            and fnmatch.fnmatchcase(kind, pk)
            and pc == cls
        ):
            return why
    return None


def _drawn(base: Any) -> st.SearchStrategy[Any]:
    """Random replacements for an argument whose valid value is ``base``."""
    junk = st.one_of(
        st.none(), st.text(max_size=3), st.binary(max_size=3), st.booleans(), st.complex_numbers()
    )
    if isinstance(base, np.ndarray):
        shapes = st.one_of(
            st.just(base.shape), hnp.array_shapes(min_dims=0, max_dims=3, max_side=7)
        )
        dtypes = st.sampled_from([np.float64, np.float64, np.float32, np.int64, np.complex128])
        return st.one_of(
            hnp.arrays(dtypes, shapes), hnp.arrays(np.float64, st.just(base.shape)), junk
        )
    if isinstance(base, (int, float, np.number)) and not isinstance(base, bool):
        return st.one_of(st.floats(), st.integers(-(2**70), 2**70), junk)
    return junk


class Tally:
    def __init__(self) -> None:
        self.counts: Counter[str] = Counter()
        self.examples: dict[str, list[str]] = {}
        self.known: Counter[str] = Counter()
        self.covered: set[str] = set()
        self.restarts = 0
        self.base_failures: list[str] = []
        self.seconds: Counter[str] = Counter()

    def add(self, label: str, arg: str | None, kind: str, res: dict[str, Any]) -> None:
        cls = classify(label, arg, kind, res)
        if cls == "skip":
            return
        self.covered.add(label)
        why = known(label, arg, kind, cls) if cls != "ok" and cls != "clear" else None
        if why is not None:
            self.known[why] += 1
            cls = "known-elsewhere"
        self.counts[cls] += 1
        if cls not in ("ok", "clear", "known-elsewhere"):
            msg = res.get("message", "") if res["status"] == "error" else ""
            what = f"{res.get('type', '')}: {msg}" if msg else res["status"]
            self.examples.setdefault(cls, []).append(f"{label}({arg}={kind}) -> {what[:160]}")

    @property
    def calls(self) -> int:
        return sum(self.counts.values())

    def report(self) -> str:
        lines = [f"base calls failing: {b}" for b in self.base_failures]
        lines += [
            f"fuzz: {len(self.covered)} callables, {self.calls} calls, "
            f"{self.restarts} worker restarts"
        ]
        lines += [f"  {k:16s} {v}" for k, v in sorted(self.counts.items())]
        lines.append(
            f"  unclear fraction {self.counts['unclear'] / max(self.calls, 1):.2%} "
            f"(limit {UNCLEAR_LIMIT:.0%})"
        )
        slow = ", ".join(f"{k} {v:.1f}s" for k, v in self.seconds.most_common(8))
        lines.append(f"  slowest: {slow}")
        lines += [f"  known elsewhere: {v} ({w})" for w, v in self.known.items()]
        for cls, ex in sorted(self.examples.items()):
            lines.append(f"{cls}: {len(ex)}")
            per = Counter(e.split("(")[0] for e in ex)
            lines.append("    by callable: " + ", ".join(f"{k} {v}" for k, v in per.most_common()))
            lines += [f"    {e}" for e in ex[:LIST_EXAMPLES]]
        return "\n".join(lines)


def run_fuzz(examples: int = EXAMPLES) -> Tally:
    tally = Tally()
    worker = Worker(TIMEOUT)
    base_failures = tally.base_failures
    try:
        for label, case in _cases.CASES.items():
            res = worker.call(label, None, "base")
            if res["status"] != "ok" or (res["nonfinite"] and label not in DOCUMENTED_INFINITE):
                base_failures.append(f"{label}: {res}")
                continue
            for arg, base in case.args.items():
                for kind in _hostile.KINDS:
                    if _hostile.make(kind, base) is _hostile.SKIP:
                        continue
                    if known(label, arg, kind, "hang"):
                        tally.add(label, arg, kind, {"status": "hang"})
                        continue
                    t1 = time.perf_counter()
                    tally.add(label, arg, kind, worker.call(label, arg, kind))
                    tally.seconds[label] += time.perf_counter() - t1

        targets = [(label, arg) for label, case in _cases.CASES.items() for arg in case.args]

        def draw(data: st.DataObject) -> None:
            label, arg = data.draw(st.sampled_from(targets))
            value = data.draw(_drawn(_cases.CASES[label].args[arg]))
            tally.add(label, arg, "drawn", worker.call(label, arg, "drawn", value))

        if examples > 0:
            # no example database even when run as a script (without tests/conftest.py)
            settings(
                max_examples=examples,
                suppress_health_check=list(HealthCheck),
                deadline=None,
                database=None,
            )(given(st.data())(draw))()
    finally:
        worker.close()
    tally.restarts = worker.restarts
    return tally


def test_fuzz_public_api() -> None:
    t0 = time.perf_counter()
    tally = run_fuzz()
    report = tally.report() + f"\n  ({time.perf_counter() - t0:.0f} s)"
    print(report)
    assert not tally.base_failures, "base calls of the fuzz table fail:\n" + "\n".join(
        tally.base_failures
    )
    bad = {k: tally.counts[k] for k in FAILING if tally.counts[k]}
    assert not bad, report
    unclear = tally.counts["unclear"] / max(tally.calls, 1)
    assert unclear <= UNCLEAR_LIMIT, f"unclear errors: {unclear:.2%} of calls\n{report}"


if (
    __name__ == "__main__"
):  # a long run: MRKIT_FUZZ_EXAMPLES=20000 python tests/fuzz/test_fuzz_public_api.py
    settings.register_profile("script", derandomize=not os.environ.get("MRKIT_FUZZ_RANDOM"))
    settings.load_profile("script")
    print(run_fuzz().report())
