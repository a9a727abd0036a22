"""Motion planning (book chapter 10): collision checking, C-space tools, grid and sampling
planners, potential fields and path smoothing."""

from __future__ import annotations

__all__: list[str] = []
