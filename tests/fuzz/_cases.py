"""The public callables of mrkit with one set of valid base arguments each (the fuzz table).

Every entry is a :class:`Case`: a label, the callable, and its arguments in call order
(positional names first, then keyword-only ones). The fuzzer replaces one argument at a time
with a hostile value (``_hostile.py``); all other arguments keep their valid base values.
"""

from __future__ import annotations

import inspect
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import sympy as sp

import mrkit
import mrkit.modern_robotics as mr
from mrkit import control, cspace, inertia, robots, se3, so3, spatial, symbolic, trajectory, urdf
from mrkit.description import RobotDescription


@dataclass
class Case:
    label: str
    fn: Callable[..., Any]
    args: dict[str, Any]
    keyword: frozenset[str] = field(default_factory=frozenset)

    def call(self, args: dict[str, Any]) -> Any:
        pos = [v for k, v in args.items() if k not in self.keyword]
        kw = {k: v for k, v in args.items() if k in self.keyword}
        return self.fn(*pos, **kw)


R = so3.exp([0.1, 0.2, 0.3])
T = se3.exp([0.1, 0.2, 0.3, 0.4, 0.5, 0.6])
T2 = se3.exp([0.3, -0.2, 0.1, 1.0, 0.5, -0.6])
W3 = np.array([0.1, 0.2, 0.3])
V6 = np.array([0.1, 0.2, 0.3, 0.4, 0.5, 0.6])
TH = np.array([0.1, -0.2, 0.3, -0.4, 0.5, -0.6])
DTH = np.array([0.2, 0.1, -0.1, 0.3, 0.0, 0.1])
G = np.array([0.0, 0.0, -9.81])
G6 = np.diag([0.1, 0.2, 0.25, 2.0, 2.0, 2.0])
I3 = np.diag([1.0, 2.0, 2.5])


def _cases() -> list[Case]:
    ur5 = robots.ur5()
    d = robots.description("ur5")
    M, S, Ml, Gl = d.M, d.Slist, d.Mlist, d.Glist
    B = ur5.Blist
    cub = trajectory.cubic(2.0)
    tt = np.linspace(0.0, 2.0, 5)
    path = trajectory.JointPath.line(np.zeros(2), np.ones(2))
    p2r = robots.planar_2r_point_masses()
    N = 5
    thmat = np.tile(TH, (N, 1))
    ftmat = np.zeros((N, 6))
    ref = control.Reference.setpoint(TH, 5)
    pid = control.JointPID(ur5, 10.0, 0.0, 1.0)
    s, k = sp.symbols("s k")
    xml = urdf.to_urdf(p2r)
    out: list[Case] = []

    def c(label: str, fn: Callable[..., Any], *pos: tuple[str, Any], **kw: Any) -> None:
        args = dict(pos)
        args.update(kw)
        out.append(Case(label, fn, args, frozenset(kw)))

    # so3 / se3 / spatial
    for name, arg in [
        ("axis_angle", W3),
        ("distance", R),
        ("exp", W3),
        ("hat", W3),
        ("inverse", R),
        ("log", R),
        ("project", R),
        ("vee", so3.hat(W3)),
    ]:
        c(
            f"so3.{name}",
            getattr(so3, name),
            (next(iter(inspect.signature(getattr(so3, name)).parameters)), arg),
        )
    c("so3.is_member", so3.is_member, ("M", R), ("tol", 1e-3))
    for name, arg in [
        ("ad", V6),
        ("adjoint", T),
        ("axis_angle", V6),
        ("distance", T),
        ("exp", V6),
        ("hat", V6),
        ("inverse", T),
        ("log", T),
        ("project", T),
        ("to_rp", T),
        ("vee", se3.hat(V6)),
    ]:
        c(
            f"se3.{name}",
            getattr(se3, name),
            (next(iter(inspect.signature(getattr(se3, name)).parameters)), arg),
        )
    c("se3.bracket", se3.bracket, ("V1", V6), ("V2", V6[::-1].copy()))
    c("se3.from_rp", se3.from_rp, ("R", R), ("p", W3))
    c("se3.is_member", se3.is_member, ("M", T), ("tol", 1e-3))
    c("spatial.Twist", spatial.Twist, ("omega", W3), ("v", W3))
    c("spatial.Twist.from_vector", spatial.Twist.from_vector, ("V", V6))
    c("spatial.Twist.change_frame", spatial.Twist(W3, W3).change_frame, ("T_ab", T))
    c("spatial.Twist.power", spatial.Twist(W3, W3).power, ("F", spatial.Wrench(W3, W3)))
    c("spatial.Wrench", spatial.Wrench, ("m", W3), ("f", W3))
    c("spatial.Wrench.from_vector", spatial.Wrench.from_vector, ("F", V6))
    c("spatial.Wrench.change_frame", spatial.Wrench(W3, W3).change_frame, ("T_ab", T))
    c("spatial.power", spatial.power, ("V", V6), ("F", V6))
    c("spatial.screw_axis", spatial.screw_axis, ("q", W3), ("s", np.array([0.0, 0, 1])), ("h", 0.5))
    c("spatial.screw_parameters", spatial.screw_parameters, ("S", V6))
    c("spatial.twist_change_frame", spatial.twist_change_frame, ("T_ab", T), ("V_b", V6))
    c("spatial.wrench_change_frame", spatial.wrench_change_frame, ("T_ab", T), ("F_b", V6))
    c("spatial.wrench_from_force", spatial.wrench_from_force, ("f", W3), ("r", W3))

    # inertia
    c(
        "inertia.spatial_inertia",
        inertia.spatial_inertia,
        ("mass", 2.0),
        ("com", W3),
        ("inertia", I3),
    )
    c("inertia.change_frame", inertia.change_frame, ("G_b", G6), ("T_ba", T))
    c("inertia.combine", inertia.combine, ("inertias", [G6, G6]), ("frames", [T, T2]))
    c("inertia.validate", inertia.validate, ("G", G6), ("name", "G"))
    for name in ("is_valid", "mass", "center_of_mass", "rotational_inertia"):
        c(f"inertia.{name}", getattr(inertia, name), ("G", G6))
    c("inertia.principal_axes", inertia.principal_axes, ("inertia", I3))
    c(
        "inertia.moment_about",
        inertia.moment_about,
        ("inertia", I3),
        ("axis", W3),
        ("mass", 2.0),
        ("offset", W3),
    )
    c("inertia.point_mass", inertia.point_mass, ("mass", 2.0))
    for name in ("rod", "ring", "disc"):
        key = "length" if name == "rod" else "radius"
        c(f"inertia.{name}", getattr(inertia, name), ("mass", 2.0), (key, 0.5), ("axis", "x"))
    c(
        "inertia.cylinder",
        inertia.cylinder,
        ("mass", 2.0),
        ("radius", 0.5),
        ("height", 1.0),
        ("axis", W3),
    )
    c("inertia.box", inertia.box, ("mass", 2.0), ("a", 0.5), ("b", 1.0), ("c", 1.5))
    c("inertia.cube", inertia.cube, ("mass", 2.0), ("side", 0.5))
    c("inertia.solid_sphere", inertia.solid_sphere, ("mass", 2.0), ("radius", 0.5))
    c("inertia.hollow_sphere", inertia.hollow_sphere, ("mass", 2.0), ("radius", 0.5))

    # trajectory (time_optimal and its problem classes: see the skip list)
    c(
        "trajectory.PiecewisePolynomial",
        trajectory.PiecewisePolynomial,
        ("breaks", np.array([0.0, 1.0])),
        ("coefficients", np.array([[[0.0, 1.0]]])),
    )
    c("trajectory.TimeScaling", trajectory.TimeScaling, ("pp", cub.polynomial))
    c("trajectory.TimeScaling.evaluate", cub.evaluate, ("t", tt), ("order", 2))
    c("trajectory.cubic", trajectory.cubic, ("T", 2.0))
    c("trajectory.quintic", trajectory.quintic, ("T", 2.0))
    c("trajectory.trapezoidal", trajectory.trapezoidal, ("v_max", 0.8), ("a_max", 1.0))
    c("trajectory.s_curve", trajectory.s_curve, ("v_max", 1.0), ("a_max", 2.0), ("j_max", 10.0))
    c(
        "trajectory.polynomial",
        trajectory.polynomial,
        ("t0", 0.0),
        ("t1", 1.0),
        ("start", np.array([0.0, 0.0])),
        ("end", np.array([1.0, 0.0])),
    )
    c("trajectory.piecewise", trajectory.piecewise, ("scalings", cub))
    for name in ("joint_trajectory",):
        c(
            f"trajectory.{name}",
            trajectory.joint_trajectory,
            ("theta_start", TH),
            ("theta_end", TH + 1),
            ("scaling", cub),
            ("t", tt),
        )
    for name in ("screw_trajectory", "cartesian_trajectory"):
        c(
            f"trajectory.{name}",
            getattr(trajectory, name),
            ("X_start", T),
            ("X_end", T2),
            ("scaling", cub),
            ("t", tt),
        )
    c(
        "trajectory.via_points",
        trajectory.via_points,
        ("times", np.array([0.0, 1.0, 2.0])),
        ("points", np.array([[0.0, 1.0], [1.0, 0.0], [2.0, 1.0]])),
        ("velocities", "spline"),
        v_start=np.zeros(2),
        v_end=np.zeros(2),
        order=5,
        accelerations=None,
    )
    c("trajectory.JointPath", trajectory.JointPath, ("pp", path.polynomial))
    c(
        "trajectory.JointPath.line",
        trajectory.JointPath.line,
        ("theta_start", TH),
        ("theta_end", TH + 1),
    )
    c(
        "trajectory.JointPath.through",
        trajectory.JointPath.through,
        ("waypoints", np.array([[0.0, 1.0], [1.0, 0.0], [2.0, 1.0]])),
        ("knots", np.array([0.0, 0.4, 1.0])),
    )
    c("trajectory.JointPath.evaluate", path.evaluate, ("s", np.linspace(0, 1, 4)), ("order", 2))
    c(
        "trajectory.motion_cone",
        trajectory.motion_cone,
        ("m", np.array([1.0, 2.0])),
        ("c", np.array([0.5, 0.1])),
        ("g", np.array([1.0, 1.0])),
        ("tau_min", np.array([-5.0, -5.0])),
        ("tau_max", np.array([5.0, 5.0])),
        ("sdot", 1.0),
    )
    c(
        "trajectory.time_optimal",
        trajectory.time_optimal,
        ("chain", p2r),
        ("path", path),
        ("tau_max", np.array([50.0, 50.0])),
        grid=200,
    )
    c(
        "trajectory.TimeOptimalProblem.from_callable",
        trajectory.TimeOptimalProblem.from_callable,
        ("dynamics", lambda s_: (np.ones(1), np.zeros(1), np.zeros(1))),
        ("n", 1),
        ("tau_max", np.array([3.0])),
    )

    # control: analysis
    c("control.ErrorDynamics", control.ErrorDynamics, ("coeffs", [1.0, 2.0, 5.0]), ("forcing", 0.5))
    c(
        "control.ErrorDynamics.from_mass_spring_damper",
        control.ErrorDynamics.from_mass_spring_damper,
        ("m", 1.0),
        ("b", 2.0),
        ("k", 5.0),
        ("forcing", 0.0),
    )
    c(
        "control.ErrorDynamics.from_pid",
        control.ErrorDynamics.from_pid,
        ("kp", 4.0),
        ("ki", 0.0),
        ("kd", 2.0),
        mass=1.0,
        damping=0.1,
        disturbance=0.5,
    )
    c(
        "control.ErrorDynamics.from_velocity_control",
        control.ErrorDynamics.from_velocity_control,
        ("kp", 4.0),
        ("ki", 1.0),
        ("reference_velocity", 0.0),
    )
    c(
        "control.ErrorDynamics.from_polynomial",
        control.ErrorDynamics.from_polynomial,
        ("poly", s**2 + 2 * s + 5),
        ("s", s),
        ("forcing", 0.0),
    )
    ed = control.ErrorDynamics([1.0, 2.0, 5.0])
    c(
        "control.ErrorDynamics.response",
        ed.response,
        ("t", tt),
        ("initial", np.array([1.0, 0.0])),
        ("derivatives", 1),
    )
    c("control.ErrorDynamics.exact_settling_time", ed.exact_settling_time, ("fraction", 0.02))
    c(
        "control.critically_damped_gains",
        control.critically_damped_gains,
        ("settling_time", 0.5),
        ("mass", 1.0),
        ("damping", 0.0),
    )
    c(
        "control.damping_ratio_from_overshoot",
        control.damping_ratio_from_overshoot,
        ("overshoot", 0.1),
    )
    c(
        "control.pi_velocity_gains",
        control.pi_velocity_gains,
        ("settling_time", 0.5),
        ("damping_ratio", 0.7),
    )
    c(
        "control.pid_gains_from_poles",
        control.pid_gains_from_poles,
        ("poles", [-1.0, -2.0, -3.0]),
        ("mass", 1.0),
        ("damping", 0.0),
    )
    c(
        "control.second_order_gains",
        control.second_order_gains,
        settling_time=0.5,
        damping_ratio=0.7,
        mass=1.0,
        damping=0.0,
    )
    c(
        "control.root_locus",
        control.root_locus,
        ("char_poly", s**2 + 2 * s + k),
        ("gain", k),
        ("s", s),
        ("gains", np.linspace(0.0, 4.0, 5)),
    )
    c(
        "control.root_locus_events",
        control.root_locus_events,
        ("char_poly", s**3 + 8 * s**2 + 16 * s + k),
        ("gain", k),
        ("s", s),
        ("gain_range", (0, None)),
    )
    c("control.routh_hurwitz", control.routh_hurwitz, ("coeffs", [1, 2, 3, 4]), ("s", None))
    c(
        "control.stable_gain_range",
        control.stable_gain_range,
        ("char_poly", s**3 + 8 * s**2 + 16 * s + k),
        ("gain", k),
        ("s", s),
    )
    c(
        "control.step_metrics",
        control.step_metrics,
        ("t", tt),
        ("e", np.exp(-tt)),
        ("fraction", 0.02),
    )

    # control: controllers and simulation
    c(
        "control.ComputedTorque",
        control.ComputedTorque,
        ("model", ur5),
        ("kp", 10.0),
        ("ki", 0.0),
        ("kd", 2.0),
        ("g", G),
    )
    c("control.JointPID", control.JointPID, ("model", ur5), ("kp", 10.0), ("ki", 0.0), ("kd", 2.0))
    c(
        "control.PDGravity",
        control.PDGravity,
        ("model", ur5),
        ("kp", 10.0),
        ("kd", 2.0),
        ("ki", 0.0),
        ("g", G),
    )
    c(
        "control.JointVelocityPI",
        control.JointVelocityPI,
        ("kp", 2.0),
        ("ki", 0.5),
        n=6,
        feedforward=True,
    )
    c("control.TaskVelocityPI", control.TaskVelocityPI, ("chain", ur5), ("kp", 2.0), ("ki", 0.0))
    c(
        "control.TaskComputedTorque",
        control.TaskComputedTorque,
        ("model", ur5),
        ("kp", 10.0),
        ("ki", 0.0),
        ("kd", 2.0),
        ("g", G),
    )
    c(
        "control.ForceControl",
        control.ForceControl,
        ("model", ur5),
        ("kfp", 1.0),
        ("kfi", 0.0),
        ("kv", 0.5),
        ("g", G),
    )
    c(
        "control.HybridMotionForce",
        control.HybridMotionForce,
        ("model", ur5),
        ("constraints", [5]),
        ("kp", 10.0),
        ("ki", 0.0),
        ("kd", 2.0),
        ("kfp", 1.0),
        ("kfi", 0.0),
        ("g", G),
    )
    c(
        "control.Impedance",
        control.Impedance,
        ("model", ur5),
        ("stiffness", 10.0),
        ("damping", 2.0),
        ("g", G),
    )
    c(
        "control.Reference",
        control.Reference,
        ("theta", thmat),
        ("dtheta", thmat * 0),
        ("ddtheta", None),
    )
    c("control.Reference.joint", control.Reference.joint, ("theta", thmat), ("dt", 0.01))
    c("control.Reference.setpoint", control.Reference.setpoint, ("theta", TH), ("N", 5))
    c("control.Reference.sample", ref.sample, ("k", 2))
    c(
        "control.simulate",
        control.simulate,
        ("chain", ur5),
        ("controller", pid),
        ("reference", ref),
        ("dt", 0.01),
        theta0=TH,
        dtheta0=DTH,
        g=G,
        f_tip=ftmat,
        tau_limit=100.0,
        method="rk4",
        substeps=2,
    )
    c(
        "control.JointPID.__call__",
        pid,
        ("t", 0.0),
        ("state", control.State(TH, DTH)),
        ("ref", ref.sample(0)),
    )

    # robots, description, URDF, configuration space
    for name in ("ur5", "wam7", "iiwa"):
        fn = getattr(robots, name)
        c(
            f"robots.{name}",
            fn,
            *[(p.name, p.default) for p in inspect.signature(fn).parameters.values()],
        )
    c("robots.wam_dressing", robots.wam_dressing, ("arm", "left"), ("Dx", 0.3), ("Dz", 0.3))
    c(
        "robots.planar_2r_point_masses",
        robots.planar_2r_point_masses,
        ("L1", 1.0),
        ("L2", 1.0),
        ("m1", 1.0),
        ("m2", 1.0),
    )
    c(
        "robots.rp_robot",
        robots.rp_robot,
        ("m1", 1.0),
        ("L1", 1.0),
        ("I1", 0.1),
        ("m2", 1.0),
        ("I2", 0.1),
    )
    c("robots.description", robots.description, ("name", "ur5"))
    c(
        "description.RobotDescription",
        RobotDescription,
        ("name", "r"),
        ("M", M),
        ("Slist", S),
        ("Mlist", Ml),
        ("Glist", Gl),
    )
    c(
        "urdf.load_urdf",
        urdf.load_urdf,
        ("path_or_xml", xml),
        ("base_link", None),
        ("tip_link", None),
    )
    c("urdf.read_urdf_text", urdf.read_urdf_text, ("path_or_xml", xml))
    c(
        "urdf.to_urdf",
        urdf.to_urdf,
        ("robot", p2r),
        ("path", None),
        robot_name="r",
        base_link="base",
        tip_link="tip",
    )
    c("cspace.grubler", cspace.grubler, ("links", 4), ("joint_freedoms", [1, 1, 1, 1]), ("m", 3))

    # symbolic entry points
    c("symbolic.joint_symbols", symbolic.joint_symbols, ("n", 2), ("name", "theta"))
    c("symbolic.spatial_inertia", symbolic.spatial_inertia, ("m", sp.Symbol("m")), ("I", None))
    c(
        "symbolic.screw_exp",
        symbolic.screw_exp,
        ("S", [0, 0, 1, 0, 0, 0]),
        ("theta", sp.Symbol("q")),
    )

    # OpenChain: constructors and every method, on the UR5
    c(
        "OpenChain.from_mr",
        mrkit.OpenChain.from_mr,
        ("M", M),
        ("Slist", S),
        ("Mlist", Ml),
        ("Glist", Gl),
    )
    c(
        "OpenChain.from_body",
        mrkit.OpenChain.from_body,
        ("M", M),
        ("Blist", B),
        ("Mlist", Ml),
        ("Glist", Gl),
    )
    c(
        "OpenChain.from_axes",
        mrkit.OpenChain.from_axes,
        ("M", M),
        ("axes", S[:3].T.copy()),
        ("points", np.zeros((6, 3))),
        ("joint_types", "RRRRRR"),
    )
    c("OpenChain.from_urdf", mrkit.OpenChain.from_urdf, ("path_or_xml", xml))
    one = [("theta", TH)]
    for name in (
        "christoffel",
        "fk",
        "fk_body",
        "jacobian_body",
        "jacobian_position",
        "jacobian_space",
        "link_frames",
        "mass_matrix",
        "task_mass_matrix",
    ):
        c(f"OpenChain.{name}", getattr(ur5, name), *one)
    for name in ("coriolis_matrix", "kinetic_energy", "velocity_forces"):
        c(f"OpenChain.{name}", getattr(ur5, name), ("theta", TH), ("dtheta", DTH))
    c("OpenChain.end_effector_forces", ur5.end_effector_forces, ("theta", TH), ("f_tip", V6))
    c(
        "OpenChain.force_ellipsoid",
        ur5.force_ellipsoid,
        ("theta", TH),
        ("frame", "body"),
        ("part", "linear"),
    )
    c(
        "OpenChain.manipulability_ellipsoid",
        ur5.manipulability_ellipsoid,
        ("theta", TH),
        ("frame", "space"),
        ("part", "angular"),
    )
    c(
        "OpenChain.forward_dynamics",
        ur5.forward_dynamics,
        ("theta", TH),
        ("dtheta", DTH),
        ("tau", DTH),
        ("g", G),
        ("f_tip", V6),
    )
    c(
        "OpenChain.inverse_dynamics",
        ur5.inverse_dynamics,
        ("theta", TH),
        ("dtheta", DTH),
        ("ddtheta", DTH),
        ("g", G),
        ("f_tip", V6),
    )
    c(
        "OpenChain.rnea",
        ur5.rnea,
        ("theta", TH),
        ("dtheta", DTH),
        ("ddtheta", DTH),
        ("g", G),
        ("f_tip", V6),
    )
    c("OpenChain.gravity_forces", ur5.gravity_forces, ("theta", TH), ("g", G))
    c("OpenChain.potential_energy", ur5.potential_energy, ("theta", TH), ("g", G))
    c("OpenChain.is_singular", ur5.is_singular, ("theta", TH), ("tol", 1e-6))
    c("OpenChain.rank", ur5.rank, ("theta", TH), ("tol", 1e-6))
    c("OpenChain.singular_values", ur5.singular_values, ("theta", TH), ("frame", "body"))
    c("OpenChain.jacobian", ur5.jacobian, ("theta", TH), ("frame", "body"))
    c(
        "OpenChain.joint_torques",
        ur5.joint_torques,
        ("theta", TH),
        ("wrench", V6),
        ("frame", "body"),
    )
    c(
        "OpenChain.ik",
        ur5.ik,
        ("T_target", ur5.fk(TH)),
        ("theta0", TH * 0.9),
        tol_orientation=1e-6,
        tol_position=1e-6,
        max_iterations=200,
        max_restarts=2,
        seed=1,
        timeout=5.0,
    )
    c(
        "OpenChain.simulate",
        ur5.simulate,
        ("theta0", TH),
        ("dtheta0", DTH),
        ("tau", np.zeros((N, 6))),
        ("dt", 0.01),
        ("method", "rk4"),
        ("substeps", 1),
        ("g", G),
        ("f_tip", ftmat),
    )
    c(
        "OpenChain.to_urdf",
        ur5.to_urdf,
        ("robot_name", "ur5"),
        ("link_names", None),
        ("base_link", "base_link"),
        ("tip_link", "tip"),
    )

    # the drop-in: all 47 functions, on the UR5 model
    th3 = np.array([0.1, 0.2, 0.3])
    mrargs: dict[str, Any] = {
        "z": 1e-7,
        "V": V6,
        "R": R,
        "omg": W3,
        "so3mat": so3.hat(W3),
        "expc3": W3,
        "p": W3,
        "T": T,
        "se3mat": se3.hat(V6),
        "q": W3,
        "s": np.array([0.0, 0, 1]),
        "h": 0.5,
        "expc6": V6,
        "mat": T,
        "M": M,
        "Blist": B,
        "Slist": S,
        "thetalist": TH,
        "thetalist0": TH * 0.9,
        "eomg": 1e-3,
        "ev": 1e-3,
        "dthetalist": DTH,
        "ddthetalist": DTH,
        "g": G,
        "Ftip": V6,
        "Mlist": Ml,
        "Glist": Gl,
        "taulist": DTH,
        "dt": 0.01,
        "thetamat": thmat,
        "dthetamat": thmat * 0,
        "ddthetamat": thmat * 0,
        "Ftipmat": ftmat,
        "taumat": thmat * 0,
        "intRes": 2,
        "Tf": 2.0,
        "t": 1.0,
        "thetastart": th3,
        "thetaend": th3 + 1,
        "N": 5,
        "method": 5,
        "Xstart": T,
        "Xend": T2,
        "eint": TH * 0,
        "thetalistd": TH,
        "dthetalistd": DTH,
        "ddthetalistd": DTH,
        "Kp": 10.0,
        "Ki": 0.0,
        "Kd": 2.0,
        "thetamatd": thmat,
        "dthetamatd": thmat * 0,
        "ddthetamatd": thmat * 0,
        "gtilde": G,
        "Mtildelist": Ml,
        "Gtildelist": Gl,
        "plot": False,
    }
    for name in mr.__all__:
        fn = getattr(mr, name)
        params = list(inspect.signature(fn).parameters)
        args = [(p, mrargs[p]) for p in params]
        if name == "IKinBody" or name == "IKinSpace":
            args = [(p, (ur5.fk(TH) if p == "T" else v)) for p, v in args]
        if name == "MatrixLog3":
            args = [("R", R)]
        if name in ("ProjectToSO3", "DistanceToSO3", "TestIfSO3"):
            args = [("mat", R)]
        c(f"mr.{name}", fn, *args)
    return out


CASES: dict[str, Case] = {case.label: case for case in _cases()}
