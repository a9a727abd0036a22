"""mrkit's exception classes, each a subclass of the standard exception it refines, so
``except ValueError`` keeps working and ``except mrkit.InfeasibleError`` catches precisely.

==========================  ================  ==================================================
class                       base              raised for
==========================  ================  ==================================================
``InvalidInputError``       ``ValueError``    an argument mrkit refuses: a wrong shape, NaN or
                                              infinite entries, a value out of range
``InfeasibleError``         ``ValueError``    a well-formed problem with no solution: limits no
                                              time scaling of the path respects, a trapezoid
                                              that cannot last ``T``
``NumericalError``          ``RuntimeError``  a computation that cannot proceed: a diverged
                                              simulation, values that overflowed
``numpy.linalg.LinAlgError``  ``ValueError``  a singular mass matrix of the user's model
==========================  ================  ==================================================

``InfeasibleError`` is a ``ValueError``: the problem as posed (its limits, its target) has no
answer, a fault of the input that no retry fixes. ``RuntimeError`` is kept for computations that
fail on a problem that has an answer. Wrong types are ``TypeError``. An unreachable IK target is
not an error: :meth:`mrkit.OpenChain.ik` returns a result with ``success`` False.

The classes are created once, in the compiled module, and raised by Rust and Python code alike.

Examples
--------
>>> import mrkit
>>> import mrkit.trajectory as tr
>>> try:
...     tr.trapezoidal(v_max=0.1, T=5.0)
... except mrkit.InfeasibleError as e:
...     print(type(e).__name__, isinstance(e, ValueError))
InfeasibleError True
>>> try:
...     mrkit.so3.exp([1.0, 2.0])
... except mrkit.InvalidInputError as e:
...     print(e)
omega: expected (..., 3) vectors, got (2,)
"""

from ._core import InfeasibleError, InvalidInputError, NumericalError

__all__ = ["InfeasibleError", "InvalidInputError", "NumericalError"]
