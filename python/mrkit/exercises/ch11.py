"""Chapter 11: robot control. Error dynamics, stability, gains and root loci (mrkit.control).

Linear error dynamics a_n e^(n) + ... + a_1 e' + a_0 e = f are stable iff every root of the
characteristic polynomial has a negative real part (Routh-Hurwitz, exactly); the second-order
m e'' + b e' + k e = 0 has omega_n = sqrt(k/m), zeta = b / (2 sqrt(k m)) (section 11.2.2.2) and the
book's 2% settling time estimate 4 / (zeta omega_n).
"""

from __future__ import annotations

from functools import cache
from typing import Any

import numpy as np

from mrkit import control

from ._registry import Answer, omit, part, plot


@part("11.1a", "Natural frequency and damping ratio of m e'' + b e' + k e = 0")
def ex_11_1a() -> Answer:
    import sympy as sp

    m, b, k, s = sp.symbols("m b k s", positive=True)
    wn, zeta = sp.symbols("omega_n zeta", positive=True)
    # Match m s^2 + b s + k = m (s^2 + 2 zeta omega_n s + omega_n^2) coefficient by coefficient.
    lhs = sp.Poly(m * s**2 + b * s + k, s).all_coeffs()
    rhs = sp.Poly(m * (s**2 + 2 * zeta * wn * s + wn**2), s).all_coeffs()
    sol = sp.solve([lhs[1] - rhs[1], lhs[2] - rhs[2]], [wn, zeta], dict=True)[0]
    return {"omega_n": sol[wn], "zeta": sp.simplify(sol[zeta])}


omit(
    "11.1b",
    "the roots of A-E are given only by a figure (Figure 11.1); orderings are checked "
    "with roots placed as the text describes in tests/test_exercises_ch11_analysis.py",
)
omit("11.2b", "a drawing of a better error response")


@part(
    "11.2a",
    "Steady-state error and overshoot read off the error response of Figure 11.2",
    book={"e_ss": 0.88, "overshoot_percent": 49.123},
    rtol=0,
    atol=1e-3,
    note="The printed e_ss = 0.88 is a typo for 0.088: the printed overshoot formula "
    "|(-0.360 - 0.088) / (1 - 0.088)| uses 0.088, as does the figure. The overshoot 49.12% is right.",
)
def ex_11_2a() -> Answer:
    # Figure 11.2 (values as the solution reads them): e(0) = 1, the deepest excursion -0.360 and
    # the steady state 0.088.
    t = np.array([0.0, 1.0, 2.0, 3.0])
    e = np.array([1.0, -0.360, 0.088, 0.088])
    m = control.step_metrics(t, e)
    return {"e_ss": m["steady_state_error"], "overshoot_percent": 100 * m["overshoot"]}


@part(
    "11.3",
    "e^(5) + 2 e^(4) + e^(3) + 2 e'' + 4 e' + 2 e = 0: homogeneous? stable?",
    book={
        "homogeneous": True,
        "roots": [
            -np.sqrt(2),
            -1,
            -1,
            complex(0.63, 1.09),
            complex(0.63, -1.09),
        ],  # sorted as computed
        "stable": False,
    },
    rtol=0,
    atol=5e-3,
    note="The last term is read as 2 theta_e (as printed it says 2 theta, which would make the "
    "dynamics nonhomogeneous). The printed real root -sqrt(2) is wrong: the factor is s^3 + 2, so "
    "the root is -2^(1/3) = -1.260; the complex roots 0.63 +- 1.09j and the verdict (unstable) "
    "are right.",
)
def ex_11_3() -> Answer:
    d = control.ErrorDynamics([1, 2, 1, 2, 4, 2])
    roots = sorted(d.roots, key=lambda r: (round(r.real, 6), -r.imag))
    return {
        "homogeneous": d.is_homogeneous,
        "roots": roots,
        "stable": d.is_stable,  # Routh-Hurwitz: two sign changes
        "exact_roots": d.exact_roots(),
    }


# ---- 11.4: P and PI velocity control, theta_d(t) = t, theta(0) = 0.2 ---------------------------
KP_P, KP_PI, KI_PI = 20.0, 20.0, 200.0  # gains in the spirit of the textbook's Figure 11.8
DT, T_END = 1e-3, 1.0


@cache
def _ex_11_4_runs() -> dict[str, Any]:
    """Simulate one joint commanded in velocity: dtheta = Kp theta_e + Ki int theta_e (the
    controller of Figure 11.8 has no feedforward of dtheta_d)."""
    import mrkit

    # One revolute joint (a unit inertia; a velocity-controlled joint follows its command).
    joint = mrkit.OpenChain.from_mr(
        np.eye(4), [[0], [0], [1], [0], [0], [0]], [np.eye(4)] * 2, [np.eye(6)]
    )
    t = np.arange(int(round(T_END / DT)), dtype=np.float64) * DT
    ref = control.Reference(theta=t[:, None], dtheta=np.ones((t.size, 1)))  # theta_d(t) = t
    runs: dict[str, Any] = {}
    for name, kp, ki in (("P", KP_P, 0.0), ("PI", KP_PI, KI_PI)):
        c = control.JointVelocityPI(kp, ki, n=1, feedforward=False)
        runs[name] = control.simulate(joint, c, ref, DT, theta0=[0.2], g=(0, 0, 0))
    # The error dynamics, for comparison: P: e' + Kp e = 1; PI: e'' + Kp e' + Ki e = 0.
    runs["P_exact"] = control.ErrorDynamics.from_velocity_control(KP_P, reference_velocity=1.0)
    runs["PI_exact"] = control.ErrorDynamics.from_velocity_control(KP_PI, KI_PI)
    return runs


@part("11.4", "P and PI velocity control of theta_d(t) = t from theta(0) = 0.2 (Kp = 20, Ki = 200)")
def ex_11_4() -> Answer:
    r = _ex_11_4_runs()
    k = [50, 100, 200, 500, 999]  # samples at t = 0.05, 0.1, 0.2, 0.5, 0.999 s
    return {
        "t": r["P"].t[k],
        "theta_e_P": r["P"].error[k, 0],
        "theta_e_PI": r["PI"].error[k, 0],
        "e_ss_P": r["P_exact"].steady_state_error(),  # c / Kp = 0.05: P leaves a ramp error
        "e_ss_PI": r["PI_exact"].steady_state_error(),  # the integral removes it
        "PI_natural_frequency": r["PI_exact"].natural_frequency,  # sqrt(Ki)
        "PI_damping_ratio": r["PI_exact"].damping_ratio,  # Kp / (2 sqrt(Ki))
    }


@plot("11.4", "11.4_p_pi_velocity_control.png")
def plot_11_4() -> Any:
    from matplotlib.figure import Figure

    r = _ex_11_4_runs()
    fig = Figure(figsize=(10, 4))
    ax1, ax2 = fig.subplots(1, 2)
    t = r["P"].t
    ax1.plot(t, t, "k--", lw=1, label="theta_d = t")
    for name, lab in (("P", f"P (Kp = {KP_P:g})"), ("PI", f"PI (Kp = {KP_PI:g}, Ki = {KI_PI:g})")):
        ax1.plot(t, r[name].theta[:, 0], label=lab)
        ax2.plot(t[:-1], r[name].error[:, 0], label=f"{name}, simulated")
    e0 = -0.2
    te = np.linspace(0, T_END, 200)
    ax2.plot(te, r["P_exact"].response(te, initial=[e0]), "k:", lw=1, label="closed forms")
    ax2.plot(te, r["PI_exact"].response(te, initial=[e0, 1.0 - KP_PI * e0]), "k:", lw=1)
    ax2.axhline(0.0, color="k", lw=0.5)
    ax1.set(xlabel="t (s)", ylabel="theta (rad)", title="11.4: joint angle")
    ax2.set(xlabel="t (s)", ylabel="theta_e (rad)", title="11.4: error theta_d - theta")
    for ax in (ax1, ax2):
        ax.grid(True, alpha=0.3)
        ax.legend()
    fig.tight_layout()
    return fig


omit("11.5a", "a symbolic controller law tau(t) = M~(theta)(...) + c~ + g~, no numbers")
omit("11.5b", "a symbolic error equation, no numbers")


@part(
    "11.5c",
    "Computed torque, Ki = 0: critically damped gains for a 0.1 s settling time",
    book={"kp": 1600, "kd": 80},
    rtol=0,
    atol=1e-9,
    note="Right for the book's settling-time estimate 4 / omega_n = 0.1 s (double root at -40). "
    "The true 2% settling time of the critically damped response (1 + 40 t) e^(-40 t) is 0.146 s.",
)
def ex_11_5c() -> Answer:
    g = control.critically_damped_gains(0.1)  # (s + 4/t_s)^2 = s^2 + kd s + kp
    d = control.ErrorDynamics.from_pid(g.kp, 0.0, g.kd)
    # The 2% settling time measured on the sampled step response (2 ms resolution).
    t = np.linspace(0.0, 0.6, 301)
    measured = control.step_metrics(t, d.step_response(t))["settling_time"]
    return {"kp": g.kp, "kd": g.kd, "roots": d.roots, "settling_time_2pct_measured": measured}


@part(
    "11.5d",
    "Ki = 0, constant disturbance c: steady-state error per unit of c",
    book={"e_ss_per_unit_c": -1 / 1600},
    rtol=0,
    atol=1e-12,
)
def ex_11_5d() -> Answer:
    # e'' + kd e' + kp e = -c: the steady state is -c / kp.
    d = control.ErrorDynamics.from_pid(1600.0, 0.0, 80.0, disturbance=1.0)
    return {"e_ss_per_unit_c": d.steady_state_error()}


@cache
def _locus_11_5e() -> tuple[Any, Any, Any]:
    import sympy as sp

    s, ki = sp.symbols("s k_i")
    # Differentiated error dynamics: e''' + kd e'' + kp e' + ki e = 0 with kp, kd of part (c).
    g = control.critically_damped_gains(0.1)
    poly = s**3 + sp.nsimplify(g.kd) * s**2 + sp.nsimplify(g.kp) * s + ki
    return poly, ki, s


@part(
    "11.5e",
    "PID with a constant disturbance: the root locus in Ki",
    book={
        "ki_double_root": 9481.48,
        "double_root": -13.33,
        "third_root": -53.33,
        "ki_marginal": 128000,
        "marginal_roots": [-80, complex(0, 40), complex(0, -40)],
    },
    rtol=0,
    atol=5e-3,
)
def ex_11_5e() -> Answer:
    poly, ki, s = _locus_11_5e()
    ev = control.root_locus_events(poly, ki, s)
    (meet,) = ev.double_roots  # two roots meet on the real axis (a = 40/3, b = 160/3)
    (cross,) = ev.crossings  # two roots on the imaginary axis
    third = next(complex(r) for r in meet.roots if abs(complex(r) - meet.point_value) > 1e-9)
    return {
        "ki_double_root": meet.gain_value,
        "double_root": meet.point_value.real,
        "third_root": third.real,
        "ki_marginal": cross.gain_value,
        "marginal_roots": sorted(
            (complex(r) for r in cross.roots), key=lambda r: (r.real, -r.imag)
        ),
        "stable_ki": [float(ev.stable_range.start), float(ev.stable_range.end)],
    }


@plot("11.5e", "11.5e_root_locus.png")
def plot_11_5e() -> Any:
    poly, ki, s = _locus_11_5e()
    gains = np.concatenate([np.linspace(1e-3, 20000, 300), np.linspace(20000, 160000, 300)])
    fig = control.plot_root_locus(poly, ki, s, gains)
    fig.set_size_inches(7.5, 5.5)
    fig.axes[0].set_title("11.5(e): roots of s^3 + 80 s^2 + 1600 s + k_i, k_i from 0 to 160000")
    return fig


omit("11.5f", "a choice of control law (PD plus gravity compensation), no numbers")
