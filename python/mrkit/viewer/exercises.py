"""The robots of the exercise book's parts, for ``mrkit exercises --id 4.2 --view``.

An exercise part is a function computing its answer (``mrkit.exercises``); the robot it works on
is whatever :class:`mrkit.OpenChain` the part builds. It is found by running the part once with
a profiler hook that keeps every OpenChain a Python function returns (``robots.kinova4()``,
``OpenChain.from_mr(...)``, a chapter's helper): no part has to declare its robot. The chains
handed to the part's own function are its robots (a helper's intermediate chains, such as the
robot in metres that ``kinova4()`` rescales to millimetres, are not); failing those, every chain
built. A robot built by a cached helper on an earlier run is not seen.
"""

from __future__ import annotations

import sys
from collections.abc import Iterable
from typing import Any, TextIO

from ..chain import OpenChain

__all__ = ["robots_of", "view_parts"]


def robots_of(part: Any) -> list[OpenChain]:
    """The distinct open chains built while computing ``part`` (an ``mrkit.exercises.Part``),
    in the order they were first built.

    Examples
    --------
    >>> from mrkit import exercises
    >>> from mrkit.viewer.exercises import robots_of
    >>> [c.dof for c in robots_of(exercises.load()["4.2a"])]     # the KINOVA arm of figure 4.2
    [4]
    """
    found: list[OpenChain] = []  # every chain returned by a Python function
    direct: list[OpenChain] = []  # those returned to the part's own function
    code = getattr(part.compute, "__code__", None)

    def hook(frame: Any, event: str, arg: Any) -> None:
        if event == "return" and isinstance(arg, OpenChain):
            if not any(arg is c for c in found):
                found.append(arg)
            caller = frame.f_back
            if caller is not None and caller.f_code is code and not any(arg is c for c in direct):
                direct.append(arg)

    previous = sys.getprofile()
    sys.setprofile(hook)
    try:
        part.compute()
    finally:
        sys.setprofile(previous)
    distinct: list[OpenChain] = []
    for c in direct or found:
        if not any(c == d for d in distinct):
            distinct.append(c)
    return distinct


def view_parts(
    parts: Iterable[Any], *, block: bool = True, out: TextIO | None = None, **options: Any
) -> list[Any]:
    """Open one viewer per distinct robot of ``parts`` and print to ``out`` (default stdout)
    the URL of each, titled with the parts that use it; with ``block``, wait for Ctrl-C and
    close them."""
    from .viewer import Viewer

    robots: list[tuple[OpenChain, list[str]]] = []
    for p in parts:
        for c in robots_of(p):
            for known, ids in robots:
                if c == known:
                    ids.append(p.id)
                    break
            else:
                robots.append((c, [p.id]))
    viewers = []
    for chain, ids in robots:
        title = "exercise " + ", ".join(ids)
        v = Viewer(chain, title=title, **(options | {"verbose": False}))
        viewers.append(v)
        if options.get("verbose", True):
            print(f"{title}: mrkit viewer: {v.url}", file=out or sys.stdout, flush=True)
    if block and viewers:
        try:
            viewers[0].wait()
        finally:
            for v in viewers:
                v.close()
    return viewers
