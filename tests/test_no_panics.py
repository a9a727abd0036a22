"""No Rust panic, crash or hang escapes the compiled module, whatever the arguments.

A deterministic fuzz over every callable of ``mrkit._core`` (module functions, ``OpenChain``,
``PiecewisePolynomial`` and time-optimal methods): each is called with plausible arguments (chosen
by parameter name), then with each argument in turn replaced by each hostile value below (NaN,
±inf, ±1e308, subnormals, negative and huge counts, None, strings, bytes, complex, empty and
wrong-shaped arrays, arrays full of NaN, 1e200 or subnormals, misaligned views). Every exception
is allowed except ``PanicException`` (PyO3 turns a Rust panic into it; it derives from
``BaseException``, so ``except Exception`` would not even see it). The calls run in child
processes under a memory cap and a timeout, so a segfault, an abort or an endless loop fails the
test with the call that caused it.
"""

from __future__ import annotations

import json
import subprocess
import sys
from typing import Any

import pytest

CHUNKS = 6

if __name__ != "__main__":
    pass


def _callables() -> list[tuple[str, Any]]:
    """(qualified name, callable) of every public function and method of the module."""
    import inspect

    import mrkit._core as core

    out: list[tuple[str, Any]] = []
    for name in sorted(dir(core)):
        if name.startswith("__"):
            continue
        obj = getattr(core, name)
        if isinstance(obj, type):
            for m in sorted(vars(obj)):
                if m.startswith("__"):
                    continue
                f = getattr(obj, m)
                if callable(f) and getattr(f, "__text_signature__", None):
                    out.append((f"{name}.{m}", f))
        elif callable(obj) and getattr(obj, "__text_signature__", None):
            out.append((name, obj))
    assert all(inspect.signature(f) for _, f in out)
    return out


def _child(chunk: int) -> None:
    """Run the calls of one chunk; print one JSON line per finding and a summary line."""
    import inspect
    import resource

    import numpy as np

    import mrkit._core as core
    from mrkit import robots

    resource.setrlimit(resource.RLIMIT_AS, (4 << 30, 4 << 30))
    ur5 = robots.ur5()
    M, S, Ml, Gl = ur5.to_mr()
    th = np.array([0.3, -0.8, 1.1, 0.4, -0.2, 0.7])
    T = ur5.fk(th)
    path = core.PiecewisePolynomial(np.array([0.0, 1.0]), np.zeros((1, 6, 2)) + th[None, :, None])
    problem = core.TimeOptimalProblem.from_chain(ur5, path, -np.ones(6) * 50, np.ones(6) * 50)
    solution = problem.solve(50, 20)
    owners = {
        "OpenChain": ur5,
        "PiecewisePolynomial": path,
        "TimeOptimalProblem": problem,
        "TimeOptimalSolution": solution,
    }
    good: dict[str, Any] = {
        "T": T,
        "X": np.stack([T] * 3),
        "Xstart": np.eye(4),
        "Xend": T,
        "M": M,
        "T_target": T,
        "t_ba": T,
        "T_ab": T,
        "R": T[:3, :3],
        "mat": T,
        "se3mat": np.zeros((4, 4)),
        "so3mat": np.zeros((3, 3)),
        "V_hat": np.zeros((4, 4)),
        "omega_hat": np.zeros((3, 3)),
        "Slist": S,
        "Blist": S,
        "Mlist": Ml,
        "Glist": Gl,
        "Mtildelist": Ml,
        "Gtildelist": Gl,
        "theta": th,
        "theta0": th,
        "thetalist": th,
        "thetalist0": th,
        "thetastart": th,
        "thetaend": -th,
        "dtheta": th,
        "dtheta0": th,
        "dthetalist": th,
        "ddtheta": th,
        "ddthetalist": th,
        "tau": np.stack([th] * 4),
        "taulist": th,
        "eint": th,
        "taumat": np.stack([th] * 4),
        "thetamatd": np.stack([th] * 4),
        "dthetamatd": np.stack([th] * 4),
        "ddthetamatd": np.stack([th] * 4),
        "thetalistd": th,
        "dthetalistd": th,
        "ddthetalistd": th,
        "theta_d": np.stack([th] * 4),
        "dtheta_d": np.stack([th] * 4),
        "ddtheta_d": np.stack([th] * 4),
        "g": np.array([0, 0, -9.81]),
        "gtilde": np.array([0, 0, -9.81]),
        "g_model": np.array([0, 0, -9.81]),
        "Ftip": np.zeros(6),
        "Ftipmat": np.zeros((4, 6)),
        "f_tip": np.zeros(6),
        "Kp": 1.0,
        "Ki": 0.1,
        "Kd": 1.0,
        "kp": 1.0,
        "ki": 0.1,
        "kd": 1.0,
        "gains": {"kp": 1.0, "ki": 0.0, "kd": 1.0},
        "plant": ur5,
        "model": ur5,
        "chain": ur5,
        "controller": "computed_torque",
        "dt": 0.01,
        "intRes": 2,
        "N": 5,
        "Tf": 2.0,
        "method": 3,
        "samples": 5,
        "t": 0.5,
        "s": 0.5,
        "states": np.array([[0.5, 0.1]]),
        "V": np.array([0.3, -0.5, 0.9, 1.5, -2.0, 0.25]),
        "V1": np.ones(6),
        "V2": np.ones(6),
        "V_b": np.ones(6),
        "F": np.ones(6),
        "F_b": np.ones(6),
        "S": np.array([0, 0, 1, 0, 0, 0.0]),
        "omega": np.array([0.3, -0.5, 0.9]),
        "omg": np.array([0.3, -0.5, 0.9]),
        "expc3": np.array([0.3, -0.5, 0.9]),
        "expc6": np.ones(6),
        "p": np.ones(3),
        "q": np.ones(3),
        "h": 0.5,
        "translation": False,
        "com": np.zeros(3),
        "inertia": np.eye(3),
        "i": np.eye(3),
        "mass": 1.0,
        "kind": "box",
        "dims": [1.0, 2.0, 3.0],
        "axis": np.array([0, 0, 1.0]),
        "gs": np.stack([np.eye(6)] * 2),
        "ts": np.stack([T] * 2),
        "times": np.array([0.0, 1.0, 2.0]),
        "points": np.stack([th, -th, th]),
        "velocities": None,
        "v_start": np.zeros(6),
        "v_end": np.zeros(6),
        "quintic": False,
        "t0": 0.0,
        "t1": 1.0,
        "start": np.zeros((2, 6)),
        "end": np.ones((2, 6)),
        "tau_min": -np.ones(6) * 50,
        "tau_max": np.ones(6) * 50,
        "grid": 50,
        "bisections": 20,
        "path": path,
        "rows": np.zeros((2, 5)),
        "sdot": 0.5,
        "order": 1,
        "n": 6,
        "xml": '<robot name="r"><link name="a"/></robot>',
        "pieces": [path, path],
        "v_max": 1.0,
        "a_max": 1.0,
        "j_max": 1.0,
        "tol": None,
        "frame": "space",
    }
    raw = np.zeros(6 * 8 + 1, np.uint8)
    hostile: list[Any] = [
        float("nan"),
        float("inf"),
        -float("inf"),
        1e308,
        -1e308,
        5e-324,
        0,
        -1,
        -3,
        2**63,
        2**70,
        -(2**70),
        True,
        None,
        "x",
        b"1",
        1 + 1j,
        [],
        [[]],
        np.zeros(0),
        np.zeros((0, 6)),
        np.ones(7),
        np.full((6, 7), 1e200),
        np.frombuffer(raw.tobytes(), offset=1),
    ]

    def variants(v: Any) -> list[Any]:
        """Array-shaped hostile values built from the plausible value `v`."""
        if not isinstance(v, np.ndarray) or v.dtype != float:
            return []
        b = np.frombuffer(b"x" + v.tobytes(), offset=1).reshape(v.shape)
        return [
            np.full(v.shape, np.nan),
            np.full(v.shape, 1e308),
            np.full(v.shape, 5e-324),
            np.full(v.shape, 1e200),
            np.stack([v, v]),
            v[..., :-1] if v.size else v,
            b,
            v.astype(">f8"),
            np.zeros((0,) + v.shape),
        ]

    calls = panics = 0
    mine = [c for k, c in enumerate(_callables()) if k % CHUNKS == chunk]
    for name, f in mine:
        owner = owners.get(name.split(".")[0]) if "." in name else None
        sig = inspect.signature(f)
        params = [p for p in sig.parameters.values() if p.name not in ("self", "$self")]
        base = [good.get(p.name, 1.0) for p in params]
        trials: list[tuple[int, Any]] = [(-1, None)]
        for i, _p in enumerate(params):
            trials += [(i, h) for h in hostile + variants(base[i])]
        for i, h in trials:
            args = list(base)
            if i >= 0:
                args[i] = h
            call = (
                f
                if owner is None
                or name.split(".")[1]
                in (
                    "from_chain",
                    "from_callable",
                    "concatenate",
                    "_from_mr",
                    "_from_description",
                    "_from_urdf",
                )
                else getattr(owner, name.split(".")[1])
            )
            where = f"{name}({params[i].name if i >= 0 else 'plausible'}={h!r:.60})"
            print(json.dumps({"start": where}), flush=True)
            calls += 1
            try:
                call(*args)
            except BaseException as e:
                if type(e).__name__ == "PanicException":
                    panics += 1
                    print(json.dumps({"panic": where, "msg": str(e)[:200]}), flush=True)
    print(json.dumps({"calls": calls, "panics": panics, "callables": len(mine)}), flush=True)


@pytest.mark.parametrize("chunk", range(CHUNKS))
def test_no_panic_crash_or_hang_over_hostile_arguments(chunk: int) -> None:
    try:
        p = subprocess.run(
            [sys.executable, __file__, str(chunk)], capture_output=True, text=True, timeout=600
        )
    except subprocess.TimeoutExpired as e:
        lines = (e.stdout or b"").decode().strip().splitlines()
        pytest.fail(f"hang: {lines[-1] if lines else 'before the first call'}")
    lines = [json.loads(x) for x in p.stdout.splitlines() if x.startswith("{")]
    started = [x["start"] for x in lines if "start" in x]
    assert p.returncode == 0, (
        f"exit {p.returncode} during {started[-1] if started else '?'}\n{p.stderr[-2000:]}"
    )
    panics = [x for x in lines if "panic" in x]
    assert not panics, panics[:10]
    summary = lines[-1]
    assert summary["callables"] > 0 and summary["calls"] > 10 * summary["callables"], summary


def test_every_callable_is_covered() -> None:
    names = [n for n, _ in _callables()]
    assert len(names) > 130
    for must in (
        "mr_ikin_body",
        "mr_joint_trajectory",
        "OpenChain._ik",
        "OpenChain.simulate",
        "simulate_control_loop",
        "mr_forward_dynamics_trajectory",
        "so3_project",
    ):
        assert must in names


if __name__ == "__main__":
    _child(int(sys.argv[1]))
