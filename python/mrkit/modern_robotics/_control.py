"""Drop-in functions of chapter 11 (robot control).

Same names, argument order, defaults and return types as the reference ``modern_robotics``.
"""

from __future__ import annotations

__all__ = ['ComputedTorque', 'SimulateControl']

def ComputedTorque(thetalist, dthetalist, eint, g, Mlist, Glist, Slist, thetalistd, dthetalistd, ddthetalistd, Kp, Ki, Kd):  # type: ignore[no-untyped-def]
    raise NotImplementedError("ComputedTorque is not implemented yet")

def SimulateControl(thetalist, dthetalist, g, Ftipmat, Mlist, Glist, Slist, thetamatd, dthetamatd, ddthetamatd, gtilde, Mtildelist, Gtildelist, Kp, Ki, Kd, dt, intRes):  # type: ignore[no-untyped-def]
    raise NotImplementedError("SimulateControl is not implemented yet")
