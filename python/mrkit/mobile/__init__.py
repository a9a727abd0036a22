"""mrkit.mobile: wheeled mobile robots and mobile manipulation (book chapter 13).

Kinematic models of wheeled bases from their geometry (``H(0)``, ``H(phi)``, ``F = H(0)^+``,
section 13.2), exact odometry (13.4), canonical nonholonomic models and Lie brackets (13.3),
Dubins and Reeds-Shepp shortest paths (13.3.3), mobile manipulators with the task-space feedback
controller (13.5), trajectory tracking for the unicycle (13.5), drawings, and the youBot
pick-and-place pipeline of the book's capstone project (:mod:`mrkit.mobile.pick_place`, the
``mrkit youbot`` command).
Configurations of a chassis are ``(phi, x, y)`` and planar body twists
``(omega_bz, v_bx, v_by)``, in the book's order.

Examples
--------
>>> import numpy as np, mrkit.mobile as mob
>>> base = mob.youbot_base()                          # r = 0.0475, l = 0.235, w = 0.15, mecanum
>>> bool(np.allclose(base.F @ base.H0, np.eye(3)))
True
>>> (base.odometry([0, 0, 0], [1.0, 1.0, 1.0, 1.0]).round(6) + 0.0).tolist()   # 1 rad each: forward r
[0.0, 0.0475, 0.0]
>>> yb = mob.youbot()                                 # 12-vector configs, 9-vector controls
>>> q = np.zeros(12)
>>> for _ in range(100):
...     q = yb.next_state(q, [-10, 10, 10, -10, 0, 0, 0, 0, 0], 0.01)
>>> round(float(q[0]), 9)                             # turns by 10 r / (l + w)
1.233766234
>>> X = yb.T_se(q); Xd = X.copy(); Xd[0, 3] += 0.01
>>> r = mob.feedback_control(X, Xd, Xd, 1.0, 0.0, 0.01, robot=yb, config=q)
>>> r.controls.shape
(9,)
>>> p = mob.reeds_shepp([0, 0, 0], [np.pi / 2, 1, 1], 1.0)   # a quarter turn to the left
>>> p.word, round(p.length, 9), p.sample(0.1).shape
('LSL', 1.570796327, (17, 3))
"""

from __future__ import annotations

from . import pick_place
from .bases import WheeledBase, diff_drive, mecanum_base, omni_base, three_omni_base, youbot_base
from .manipulator import FeedbackResult, MobileManipulator, feedback_control, gain_matrix, youbot
from .nonholonomic import (
    canonical_velocity,
    car_to_canonical,
    diff_drive_to_canonical,
    lie_bracket,
    lie_bracket_symbolic,
)
from .paths import CarPath, dubins, dubins_length, reeds_shepp, reeds_shepp_length
from .plot import animate_base, plot_base, plot_car_path
from .tracking import TrackingLog, circle_reference, simulate_tracking, tracking_control

__all__ = [
    "CarPath",
    "FeedbackResult",
    "MobileManipulator",
    "TrackingLog",
    "WheeledBase",
    "animate_base",
    "canonical_velocity",
    "car_to_canonical",
    "circle_reference",
    "diff_drive",
    "diff_drive_to_canonical",
    "dubins",
    "dubins_length",
    "feedback_control",
    "gain_matrix",
    "lie_bracket",
    "lie_bracket_symbolic",
    "mecanum_base",
    "omni_base",
    "pick_place",
    "plot_base",
    "plot_car_path",
    "reeds_shepp",
    "reeds_shepp_length",
    "simulate_tracking",
    "three_omni_base",
    "tracking_control",
    "youbot",
    "youbot_base",
]
