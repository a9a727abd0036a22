"""mrkit.grasp: grasping and manipulation (book chapter 12).

Contacts are plain arrays: ``points`` and ``normals`` (pointing into the body) of shape
``(k, 2)`` for planar and ``(k, 3)`` for spatial bodies. Planar twists are
``(omega_z, v_x, v_y)`` and wrenches ``(m_z, f_x, f_y)``; spatial ones ``(omega, v)`` and
``(m, f)``. The linear programs run on SciPy's HiGHS (``scipy.optimize.linprog``), imported on
first use.

>>> import numpy as np
>>> from mrkit import grasp
>>> # a unit square held by four frictionless fingers (book section 12.1.7)
>>> pts = [[0.3, 0.0], [1.0, 0.7], [0.7, 1.0], [0.0, 0.3]]
>>> nrm = [[0, 1], [-1, 0], [0, -1], [1, 0]]
>>> r = grasp.form_closure(pts, nrm)
>>> bool(r), bool(np.all(r.coefficients >= 1))
(True, True)
>>> # three of them leave a motion free; the certificate is that twist (no contact penetrated)
>>> r3 = grasp.form_closure(pts[:3], nrm[:3])
>>> bool(r3), bool(np.all(r3.wrenches @ r3.twist >= 0)), "P" in grasp.contact_mode(pts[:3], nrm[:3], r3.twist)
(False, True, False)
>>> # a triangle pinched by two frictional fingers (section 12.2): closes iff mu > tan 30 deg
>>> tri_p = [[0.25, np.sqrt(3) / 4], [0.75, np.sqrt(3) / 4]]
>>> tri_n = [[np.sqrt(3) / 2, -0.5], [-np.sqrt(3) / 2, -0.5]]
>>> bool(grasp.force_closure(tri_p, tri_n, mu=0.7)), bool(grasp.force_closure(tri_p, tri_n, mu=0.5))
(True, False)
>>> round(grasp.epsilon_metric(tri_p, tri_n, mu=0.7), 4) > 0
True

Modules: :mod:`~mrkit.grasp.contacts` (contact wrenches, labels B/S/R, modes, feasible twist
cones), :mod:`~mrkit.grasp.closure` (form and force closure LPs), :mod:`~mrkit.grasp.friction`
(friction cones), :mod:`~mrkit.grasp.quality` (epsilon-metric),
:mod:`~mrkit.grasp.moment_labels` (planar graphical methods), :mod:`~mrkit.grasp.assembly`
(quasistatic assemblies), :mod:`~mrkit.grasp.pushing` (motion cones), :mod:`~mrkit.grasp.plot`.
"""

from __future__ import annotations

from .assembly import Assembly, AssemblyContact, AssemblyMode, Body
from .closure import ClosureResult, force_closure, form_closure, positively_spans
from .contacts import (
    ContactMode,
    TwistCone,
    classify_contact,
    contact_mode,
    contact_modes,
    contact_wrenches,
    feasible_twists,
    point_velocity,
    point_velocity_matrix,
)
from .friction import cone_angle_gap, friction_cone, primitive_wrenches, tangent_basis
from .moment_labels import labelled_regions, moment_labels, moments_about, rotation_centers
from .plot import plot_grasp
from .pushing import MotionCone, PushResult, motion_cone, push
from .quality import epsilon_metric, epsilon_metric_wrenches

__all__ = [
    "Assembly",
    "AssemblyContact",
    "AssemblyMode",
    "Body",
    "ClosureResult",
    "ContactMode",
    "MotionCone",
    "PushResult",
    "TwistCone",
    "classify_contact",
    "cone_angle_gap",
    "contact_mode",
    "contact_modes",
    "contact_wrenches",
    "epsilon_metric",
    "epsilon_metric_wrenches",
    "feasible_twists",
    "force_closure",
    "form_closure",
    "friction_cone",
    "labelled_regions",
    "moment_labels",
    "moments_about",
    "motion_cone",
    "plot_grasp",
    "point_velocity",
    "point_velocity_matrix",
    "positively_spans",
    "primitive_wrenches",
    "push",
    "rotation_centers",
    "tangent_basis",
]
