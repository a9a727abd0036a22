"""The exercise registry: every exercise part is a small function computing its answer.

A part is registered with :func:`part`. Its function builds the inputs from the text of the
exercise and returns a dict ``{name: value}`` computed with mrkit's public API. The printed
solution, when there is one, is given separately as ``book`` and is used only to compare: the
status is ``"agrees"`` when every printed value matches the computed one within the part's
tolerance, ``"differs"`` otherwise (the part must then carry a ``note`` saying which value is
right and why), and ``"no printed value"`` when the book prints none.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

Answer = dict[str, Any]

STATUS_AGREES = "agrees"
STATUS_DIFFERS = "differs"
STATUS_NO_BOOK = "no printed value"


@dataclass
class Part:
    """One exercise part: ``id`` like ``"3.4d"``, its function and the printed solution."""

    id: str
    title: str
    compute: Callable[[], Answer]
    book_source: Answer | Callable[[], Answer] | None = None
    note: str = ""
    rtol: float = 1e-2
    atol: float = 1e-2
    plots: list[tuple[str, Callable[[], Any]]] = field(default_factory=list)
    _book: Answer | None = field(default=None, repr=False)

    @property
    def chapter(self) -> int:
        return int(self.id.split(".")[0])

    @property
    def book(self) -> Answer | None:
        """The printed solution (a callable ``book=`` is built on first use: SymPy stays lazy)."""
        if self._book is None and self.book_source is not None:
            src = self.book_source
            self._book = src() if callable(src) else src
        return self._book


@dataclass
class Result:
    part: Part
    answer: Answer
    status: str


@dataclass
class Omitted:
    """An exercise left out of the book: not computable from the text (with the reason)."""

    id: str
    reason: str

    @property
    def chapter(self) -> int:
        return int(self.id.split(".")[0])


PARTS: dict[str, Part] = {}
OMITTED: dict[str, Omitted] = {}


def part(
    id: str,
    title: str,
    *,
    book: Answer | Callable[[], Answer] | None = None,
    note: str = "",
    rtol: float = 1e-2,
    atol: float = 1e-2,
) -> Callable[[Callable[[], Answer]], Callable[[], Answer]]:
    """Register an exercise part. ``rtol``/``atol`` state how many digits the book prints.

    ``book`` holds the printed values exactly as printed (or a function returning them, for
    symbolic values built with SymPy on first use); it is only ever compared with, never used.
    """

    def register(fn: Callable[[], Answer]) -> Callable[[], Answer]:
        if id in PARTS:
            raise ValueError(f"exercise part {id} registered twice")
        PARTS[id] = Part(id, title, fn, book, note, rtol, atol)
        return fn

    return register


def plot(id: str, filename: str) -> Callable[[Callable[[], Any]], Callable[[], Any]]:
    """Register a figure of part ``id`` (a function returning a matplotlib figure)."""

    def register(fn: Callable[[], Any]) -> Callable[[], Any]:
        PARTS[id].plots.append((filename, fn))
        return fn

    return register


def omit(id: str, reason: str) -> None:
    """Record an exercise that cannot be computed from the text, with the reason."""
    OMITTED[id] = Omitted(id, reason)


def _is_symbolic(x: Any) -> bool:
    return type(x).__module__.startswith("sympy")


def values_agree(computed: Any, printed: Any, rtol: float, atol: float) -> bool:
    """Whether a computed value matches a printed one (numbers, arrays, booleans, strings, SymPy)."""
    if isinstance(printed, bool) or isinstance(computed, bool):
        return bool(computed) == bool(printed)
    if isinstance(printed, str) and isinstance(computed, str) and computed == printed:
        return True
    if isinstance(printed, str) or _is_symbolic(printed) or _is_symbolic(computed):
        import sympy

        try:
            diff = sympy.simplify(sympy.sympify(computed) - sympy.sympify(printed))
        except (sympy.SympifyError, TypeError):
            return str(computed) == str(printed)
        if diff == 0:
            return True
        return bool(getattr(diff, "is_Matrix", False) and diff.is_zero_matrix)
    try:
        a = np.asarray(computed, dtype=complex)
        b = np.asarray(printed, dtype=complex)
    except (TypeError, ValueError):
        return bool(computed == printed)
    if a.shape != b.shape:
        return False
    return bool(np.allclose(a, b, rtol=rtol, atol=atol))


def evaluate(p: Part) -> Result:
    """Run a part and compare its answer with the printed solution."""
    answer = p.compute()
    if p.book is None:
        return Result(p, answer, STATUS_NO_BOOK)
    ok = all(
        name in answer and values_agree(answer[name], printed, p.rtol, p.atol)
        for name, printed in p.book.items()
    )
    return Result(p, answer, STATUS_AGREES if ok else STATUS_DIFFERS)


def to_json_value(x: Any) -> Any:
    """Numbers as numbers, arrays as nested lists (rows), complex as [re, im], SymPy as str."""
    if isinstance(x, (bool, np.bool_)):
        return bool(x)
    if _is_symbolic(x):
        if getattr(x, "is_Matrix", False):
            return [[str(e) for e in x.row(i)] for i in range(x.rows)]
        return str(x)
    if isinstance(x, str) or x is None:
        return x
    if isinstance(x, dict):
        return {str(k): to_json_value(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [to_json_value(v) for v in x]
    if isinstance(x, (complex, np.complexfloating)):
        return [float(x.real), float(x.imag)]
    if isinstance(x, (int, np.integer)):
        return int(x)
    if isinstance(x, (float, np.floating)):
        f = float(x)
        return f if math.isfinite(f) else str(f)
    if isinstance(x, np.ndarray):
        return [to_json_value(v) for v in x] if x.ndim else to_json_value(x.item())
    return str(x)
