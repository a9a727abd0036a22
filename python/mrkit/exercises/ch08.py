"""Chapter 8: dynamics of open chains. Lagrangians (mrkit.symbolic), spatial inertias (mrkit.inertia).

Euler-Lagrange: tau_i = d/dt (dL/d dtheta_i) - dL/d theta_i (eq. 8.1), split as
tau = M(theta) ddtheta + c(theta, dtheta) + g(theta) (eq. 8.2); ``lagrangian_dynamics`` labels
every term as a mass-matrix, Coriolis (dtheta_i dtheta_j), centripetal (dtheta_i^2) or gravity
term. Spatial inertias G_b = [[I_b, 0], [0, m I]] at the centre of mass (eq. 8.32), moved with
the parallel-axis theorem / [Ad]^T G [Ad] (eq. 8.42).
"""

from __future__ import annotations

from functools import cache
from typing import Any

import numpy as np

from mrkit import inertia

from ._registry import Answer, omit, part, plot

# SymPy is imported on first use (``import mrkit.exercises.ch08`` stays cheap).


@cache
def _sym() -> Any:
    import sympy as sp

    import mrkit.symbolic as ms

    return sp, ms


@cache
def _rp() -> dict[str, Any]:
    """Exercise 8.1: the RP robot in a vertical plane. Returns the symbols and the pieces (a)-(d)."""
    sp, ms = _sym()
    (t1, t2), (d1, d2), (a1, a2) = q, dq, ddq = ms.joint_symbols(2)
    L1, m1, m2, I1, I2, g = sp.symbols("L1 m1 m2 I1 I2 g", positive=True)
    # (a) centres of mass: link 1 at L1 along the arm, link 2 at theta2 along it.
    x1, y1 = L1 * sp.cos(t1), L1 * sp.sin(t1)
    x2, y2 = t2 * sp.cos(t1), t2 * sp.sin(t1)

    def ddt(e: Any) -> Any:  # chain rule: d/dt e(theta) = sum de/dtheta_i dtheta_i
        return sum(sp.diff(e, qi) * dqi for qi, dqi in zip(q, dq))

    # (b) potential energies (gravity down the page, -y), (c) kinetic energies; both links turn
    # at dtheta1.
    P1, P2 = m1 * g * y1, m2 * g * y2
    K1 = sp.simplify(m1 * (ddt(x1) ** 2 + ddt(y1) ** 2) / 2 + I1 * d1**2 / 2)
    K2 = sp.simplify(m2 * (ddt(x2) ** 2 + ddt(y2) ** 2) / 2 + I2 * d1**2 / 2)
    return dict(
        q=q, dq=dq, ddq=ddq, L1=L1, m1=m1, m2=m2, I1=I1, I2=I2, g=g,
        x1=x1, y1=y1, x2=x2, y2=y2, dx1=ddt(x1), dy1=ddt(y1), dx2=ddt(x2), dy2=ddt(y2),
        P1=P1, P2=P2, K1=K1, K2=K2,
        L=K1 + K2 - P1 - P2,  # (d)
    )  # fmt: skip


def _S(expr: str) -> Any:
    """A printed expression in the symbols of exercise 8.1."""
    sp, _ = _sym()
    s = _rp()
    names = {
        str(v): v
        for v in (*s["q"], *s["dq"], *s["ddq"], s["L1"], s["m1"], s["m2"], s["I1"], s["I2"], s["g"])
    }
    return sp.sympify(expr, locals=names)


def _printed(parse: Any = None, **printed: Any) -> Any:
    """The printed values as SymPy, parsed on first comparison (``book=`` accepts a callable)."""

    def build() -> dict[str, Any]:
        sp, _ = _sym()
        f = parse or _S
        return {
            k: f(v) if isinstance(v, str) else sp.Matrix([[f(e) for e in row] for row in v])
            for k, v in printed.items()
        }

    return build


@part(
    "8.1a",
    "RP robot: centres of mass and their velocities",
    book=_printed(
        x1="L1*cos(theta1)", y1="L1*sin(theta1)", x2="theta2*cos(theta1)", y2="theta2*sin(theta1)",
        dx1="-L1*dtheta1*sin(theta1)", dy1="L1*dtheta1*cos(theta1)",
        dx2="dtheta2*cos(theta1) - theta2*dtheta1*sin(theta1)",
        dy2="dtheta2*sin(theta1) + theta2*dtheta1*cos(theta1)",
    ),
)  # fmt: skip
def ex_8_1a() -> Answer:
    s = _rp()
    return {k: s[k] for k in ("x1", "y1", "x2", "y2", "dx1", "dy1", "dx2", "dy2")}


@part(
    "8.1b",
    "RP robot: potential energies",
    book=_printed(P1="m1*g*L1*sin(theta1)", P2="m2*g*theta2*sin(theta1)"),
)
def ex_8_1b() -> Answer:
    s = _rp()
    return {"P1": s["P1"], "P2": s["P2"]}


@part(
    "8.1c",
    "RP robot: kinetic energies",
    book=_printed(
        K1="(I1 + m1*L1**2)*dtheta1**2/2", K2="((I2 + m2*theta2**2)*dtheta1**2 + m2*dtheta2**2)/2"
    ),
)
def ex_8_1c() -> Answer:
    s = _rp()
    return {"K1": s["K1"], "K2": s["K2"]}


@part("8.1d", "RP robot: the Lagrangian L = K1 + K2 - P1 - P2")
def ex_8_1d() -> Answer:
    return {"L": _rp()["L"]}


def _labelled(eom: Any, joint: int) -> dict[str, Any]:
    """The terms of tau_joint grouped by kind: mass matrix, Coriolis, centripetal, gravity."""
    sp, _ = _sym()
    out: dict[str, Any] = {}
    for t in eom.terms(joint):
        out[t.kind] = sp.simplify(out.get(t.kind, 0) + t.expr)
    return out


@part(
    "8.1e",
    "RP robot: equations of motion of the single term (1/2) m2 theta2^2 dtheta1^2",
    book=_printed(
        tau1="2*m2*theta2*dtheta1*dtheta2 + m2*theta2**2*ddtheta1", tau2="-m2*theta2*ddtheta1"
    ),
    note="The printed tau2 = -m2 theta2 ddtheta1 is wrong: dL/d dtheta2 = 0, so "
    "tau2 = -dL/d theta2 = -m2 theta2 dtheta1^2, a centripetal term (the printed solution even "
    "calls it centripetal). tau1 is right: 2 m2 theta2 dtheta1 dtheta2 (Coriolis) + m2 theta2^2 "
    "ddtheta1 (mass matrix).",
)
def ex_8_1e() -> Answer:
    _, ms = _sym()
    s = _rp()
    (_, t2), (d1, _) = s["q"], s["dq"]
    eom = ms.lagrangian_dynamics(s["m2"] * t2**2 * d1**2 / 2, s["q"], s["dq"], s["ddq"])
    return {
        "tau1": eom.tau[0],
        "tau2": eom.tau[1],
        "tau1_terms": _labelled(eom, 0),
        "tau2_terms": _labelled(eom, 1),
    }


@cache
def _rp_eom() -> Any:
    _, ms = _sym()
    s = _rp()
    return ms.lagrangian_dynamics(s["L"], s["q"], s["dq"], s["ddq"])


@part(
    "8.1f",
    "RP robot: tau = M(theta) ddtheta + c(theta, dtheta) + g(theta)",
    book=_printed(
        M=[["I1 + I2 + m1*L1**2 + m2*theta2**2", "0"], ["0", "m2"]],
        c=[["2*m2*theta2*dtheta1*dtheta2"], ["-m2*theta2*dtheta1**2"]],
        g=[["(m1*L1 + m2*theta2)*g*cos(theta1)"], ["m2*g*sin(theta1)"]],
    ),
)
def ex_8_1f() -> Answer:
    eom = _rp_eom()
    return {
        "M": eom.M,
        "c": eom.c,
        "g": eom.g,
        "coriolis": eom.coriolis,
        "centripetal": eom.centripetal,
    }


def _rp_numeric(expr: Any, **values: float) -> Any:
    """An expression of 8.1 with every parameter set to 1 (as the exercise suggests), as NumPy."""
    sp, _ = _sym()
    s = _rp()
    params = {s[k]: values.get(k, 1.0) for k in ("L1", "m1", "m2", "I1", "I2", "g")}
    return sp.lambdify(s["q"], expr.subs(params), "numpy")


_THETA2_G = (0.5, 1.0, 2.0)


@part(
    "8.1g",
    "RP robot: mass-matrix ellipse (tau for unit ddtheta) as theta2 grows (all parameters 1)",
)
def ex_8_1g() -> Answer:
    # M is diagonal: the ellipse's semi-axes are M11 = I1 + I2 + m1 L1^2 + m2 theta2^2 (along tau1)
    # and M22 = m2 (along tau2). It widens along tau1 as theta2 grows.
    M = _rp_numeric(_rp_eom().M)
    return {
        "theta2": list(_THETA2_G),
        "semi_axes": [np.diag(np.asarray(M(0.0, t2), float)) for t2 in _THETA2_G],
    }


def _lambda_rp() -> Any:
    sp, _ = _sym()
    s = _rp()
    J = sp.Matrix([s["x2"], s["y2"]]).jacobian(s["q"])  # (dx2, dy2) = J dtheta
    Jinv = J.inv()
    return sp.simplify(Jinv.T * _rp_eom().M * Jinv), J


@part(
    "8.1h",
    "RP robot: end-effector mass matrix Lambda = J^-T M J^-1 at theta1 = 0",
    book=_printed(Lambda=[["m2", "0"], ["0", "(I1 + I2 + m1*L1**2 + m2*theta2**2)/theta2**2"]]),
)
def ex_8_1h() -> Answer:
    sp, _ = _sym()
    s = _rp()
    Lam, J = _lambda_rp()
    t1, t2 = s["q"]
    Lam0 = sp.simplify(Lam.subs(t1, 0))
    # As theta2 -> oo the tangential apparent mass tends to m2: the ellipse becomes a circle.
    return {"J": J, "Lambda": Lam0, "Lambda_22_limit": sp.limit(Lam0[1, 1], t2, sp.oo)}


def _ellipse_axes(ax: Any, A: np.ndarray, label: str) -> None:
    """Draw the image of the unit circle under the symmetric matrix A."""
    u = np.linspace(0, 2 * np.pi, 200)
    pts = A @ np.vstack([np.cos(u), np.sin(u)])
    ax.plot(pts[0], pts[1], label=label)


@plot("8.1g", "8.1g_mass_matrix_ellipses.png")
def plot_8_1g() -> Any:
    from matplotlib.figure import Figure

    M = _rp_numeric(_rp_eom().M)
    fig = Figure(figsize=(8, 4.5))
    ax = fig.add_subplot()
    for t2 in _THETA2_G:
        _ellipse_axes(ax, np.asarray(M(0.0, t2), float), f"theta2 = {t2}")
    ax.set(
        xlabel="tau1",
        ylabel="tau2",
        title="8.1(g): M(theta) ddtheta for |ddtheta| = 1\n(all parameters 1; axes not to scale)",
    )
    return _finish(fig, ax)


@plot("8.1h", "8.1h_end_effector_mass_ellipses.png")
def plot_8_1h() -> Any:
    from matplotlib.figure import Figure

    Lam = _rp_numeric(_lambda_rp()[0])
    fig = Figure(figsize=(8, 4.5))
    ax = fig.add_subplot()
    for t2 in (0.75, 1.0, 2.0, 4.0):
        _ellipse_axes(ax, np.asarray(Lam(0.0, t2), float), f"theta2 = {t2}")
    ax.set(
        xlabel="f_x",
        ylabel="f_y",
        title="8.1(h): Lambda(theta) (ddx2, ddy2) for unit accelerations, theta1 = 0\n(all parameters 1; axes not to scale)",
    )
    return _finish(fig, ax)


def _finish(fig: Any, ax: Any) -> Any:
    ax.axhline(0, color="k", lw=0.5)
    ax.axvline(0, color="k", lw=0.5)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0))
    fig.tight_layout()
    return fig


omit("8.2", "an explanation of the 2R mass matrix's entries (checked numerically in 8.11)")


@cache
def _eom_of(lagrangian: str, m: bool) -> Any:
    sp, ms = _sym()
    q, dq, ddq = ms.joint_symbols(2)
    names = {str(v): v for v in (*q, *dq, *ddq)}
    if m:
        names["m"] = sp.Symbol("m")
    return ms.lagrangian_dynamics(sp.sympify(lagrangian, locals=names), q, dq, ddq)


def _S83(expr: str) -> Any:
    sp, ms = _sym()
    q, dq, ddq = ms.joint_symbols(2)
    return sp.sympify(expr, locals={**{str(v): v for v in (*q, *dq, *ddq)}, "m": sp.Symbol("m")})


_L83 = "m*dtheta1*dtheta2*cos(theta2)"


@part(
    "8.3a",
    "Torques of the Lagrangian component L1 = m dtheta1 dtheta2 cos(theta2)",
    book=_printed(
        _S83,
        tau1="m*ddtheta2*cos(theta2) - m*dtheta2**2*sin(theta2)",
        tau2="m*ddtheta1*cos(theta2)",
    ),
)
def ex_8_3a() -> Answer:
    eom = _eom_of(_L83, True)
    return {"tau1": eom.tau[0], "tau2": eom.tau[1]}


@part(
    "8.3b",
    "M1, c1, g1 of the component L1",
    book=_printed(
        _S83,
        M=[["0", "m*cos(theta2)"], ["m*cos(theta2)", "0"]],
        c=[["-m*dtheta2**2*sin(theta2)"], ["0"]],
        g=[["0"], ["0"]],
    ),
)
def ex_8_3b() -> Answer:
    eom = _eom_of(_L83, True)
    return {"M": eom.M, "c": eom.c, "g": eom.g}


omit("8.4", "a condition on symbols (a = b, |a| < sqrt 6), derived by hand")
omit("8.5", "a symbolic expression (tau_i = F_b^T [Ad_T_ba] S), no numbers")


@part(
    "8.6",
    "Spatial inertia of a ring (m = 10, r = 3) in the y_b-z_b plane",
    book={"G_b": np.diag([90.0, 45, 45, 10, 10, 10]).tolist()},
    rtol=0,
    atol=1e-12,
)
def ex_8_6() -> Answer:
    # All mass 3 from x_b: I_xx = m r^2; I_yy = I_zz = m r^2 / 2 (perpendicular axes).
    return {"G_b": inertia.spatial_inertia(10.0, (0, 0, 0), inertia.ring(10.0, 3.0, axis="x"))}


_L87 = "dtheta1*dtheta2 + dtheta2**2*cos(theta2)"


@part(
    "8.7a",
    "tau1 of L1 = dtheta1 dtheta2 + dtheta2^2 cos(theta2), labelled",
    book=_printed(_S83, tau1="ddtheta2"),
)
def ex_8_7a() -> Answer:
    eom = _eom_of(_L87, False)
    return {"tau1": eom.tau[0], "terms": _labelled(eom, 0)}


@part(
    "8.7b",
    "tau2 of the same component, labelled",
    book=_printed(_S83, tau2="ddtheta1 + 2*ddtheta2*cos(theta2) - dtheta2**2*sin(theta2)"),
)
def ex_8_7b() -> Answer:
    eom = _eom_of(_L87, False)
    return {"tau2": eom.tau[1], "terms": _labelled(eom, 1)}


omit("8.8", "a description of the variables of four forms of the dynamics, no numbers")


def _S89(expr: str) -> Any:
    sp, _ = _sym()
    return sp.sympify(expr, locals=_s89())


@cache
def _s89() -> dict[str, Any]:
    sp, _ = _sym()
    names = "x_q y_q theta_q theta_r dx_q dy_q dtheta_q dtheta_r m_q m_r I_q I_r l g"
    return {str(v): v for v in sp.symbols(names, real=True)}


_K89 = (
    "m_q*(dx_q**2 + dy_q**2)/2 + I_q*dtheta_q**2/2"
    " + m_r*((dx_q - l*sin(theta_r)*dtheta_r)**2 + (dy_q + l*cos(theta_r)*dtheta_r)**2)/2 + I_r*dtheta_r**2/2"
)


@part(
    "8.9",
    "Quadcopter with a pendulum: kinetic and potential energy, Lagrangian",
    book=_printed(
        _S89,
        K=_K89,
        P="m_q*y_q/2 + m_r*(y_q + l*sin(theta_r))/2",
        L=_K89 + " - m_q*y_q/2 + m_r*(y_q + l*sin(theta_r))/2",
    ),
    note="The printed P = (1/2) m_q y_q + (1/2) m_r (y_q + l sin theta_r) has 1/2 where g belongs: "
    "P = m_q g y_q + m_r g (y_q + l sin theta_r). The printed L then adds the rod's potential "
    "instead of subtracting it; L = K - P. The printed K is right.",
)
def ex_8_9() -> Answer:
    sp, _ = _sym()
    s = _s89()
    xq, yq, thr = s["x_q"], s["y_q"], s["theta_r"]
    dxq, dyq, dthq, dthr = s["dx_q"], s["dy_q"], s["dtheta_q"], s["dtheta_r"]
    mq, mr, Iq, Ir, l, g = s["m_q"], s["m_r"], s["I_q"], s["I_r"], s["l"], s["g"]
    # The rod's centre is l from the joint at the quadcopter's centre, at angle theta_r.
    xr, yr = xq + l * sp.cos(thr), yq + l * sp.sin(thr)
    dxr = sp.diff(xr, xq) * dxq + sp.diff(xr, thr) * dthr
    dyr = sp.diff(yr, yq) * dyq + sp.diff(yr, thr) * dthr
    K = (
        mq * (dxq**2 + dyq**2) / 2
        + Iq * dthq**2 / 2
        + mr * (dxr**2 + dyr**2) / 2
        + Ir * dthr**2 / 2
    )
    P = mq * g * yq + mr * g * yr
    return {"K": K, "P": P, "L": K - P}


@part(
    "8.10",
    "Cube (m = 2, l = 2) with a sphere (m = 1, r = 1) on top: G_b at the centre of mass",
    book={"G_b": np.diag([6.48, 6.48, 1.73, 3, 3, 3]).tolist()},
    rtol=0,
    atol=5e-3,
    note="The printed solution locates the centre of mass at (1*3 + 2*1)/2 = 2.5, dividing by 2 "
    "instead of the total mass 3; the centre of mass is at z = 5/3, where "
    "I_xx = I_yy = 4/3 + 2 (2/3)^2 + 2/5 + (4/3)^2 = 4.4. I_zz = 1.73 is right.",
)
def ex_8_10() -> Answer:
    # {c} at the cube's centre (z = 1), {s} at the sphere's (z = 3): the sphere rests on the cube.
    G_cube = inertia.spatial_inertia(2.0, inertia=inertia.cube(2.0, 2.0))  # m l^2 / 6 I
    G_sphere = inertia.spatial_inertia(1.0, inertia=inertia.solid_sphere(1.0, 1.0))  # 2 m r^2 / 5 I
    G, com = inertia.combine([G_cube, G_sphere], [np.eye(4) + _pz(1.0), np.eye(4) + _pz(3.0)])
    return {"G_b": G, "com": com}


def _pz(h: float) -> np.ndarray:
    D = np.zeros((4, 4))
    D[2, 3] = h
    return D


def _S2R(expr: str) -> Any:
    sp, ms = _sym()
    q, dq, ddq = ms.joint_symbols(2)
    names = {str(v): v for v in (*q, *dq, *ddq)}
    names.update({n: sp.Symbol(n, positive=True) for n in ("L1", "L2", "m1", "m2", "g")})
    return sp.sympify(expr, locals=names)


@cache
def _2r() -> Any:
    _, ms = _sym()
    return ms.planar_2r()


@part(
    "8.11",
    "Newton-Euler on the 2R arm with point masses: tau1, tau2 (gravity g along -y)",
    book=_printed(
        lambda e: _S2R(e),
        tau1="g*L1*(m1 + m2)*cos(theta1) + ddtheta2*L2*m2*(L2 + L1*cos(theta2))"
        " + dtheta1*(L2**2*m2 + L1**2*(m1 + m2) + 2*L1*L2*m2*cos(theta2)) + g*L2*m2*cos(theta1 + theta2)"
        " - 2*dtheta1*dtheta2*L1*L2*m2*sin(theta2) - dtheta2**2*L1*L2*m2*sin(theta2)",
        tau2="L2*m2*(ddtheta2*L2 + dtheta1*(L2 + L1*cos(theta2)) + g*cos(theta1 + theta2)"
        " + dtheta1**2*L1*sin(theta2))",
    ),
    note="The printed step-by-step solution has dtheta1 where ddtheta1 belongs in both torques "
    "(tau1's 'dtheta1 (L2^2 m2 + ...)' and tau2's 'dtheta1 (L2 + L1 cos theta2)', and in its "
    "twist derivatives); with ddtheta1 there it is the Lagrangian result of book section 8.1.1, "
    "which mrkit's symbolic Newton-Euler reproduces exactly.",
)
def ex_8_11() -> Answer:
    sp, ms = _sym()
    arm = _2r()
    g = sp.Symbol("g", positive=True)
    tau = arm.rnea((0, -g, 0))  # the backward-forward recursion on symbols
    return {"tau1": tau[0], "tau2": tau[1], "M": arm.mass_matrix()}
