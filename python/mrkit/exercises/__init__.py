"""The exercise book: every computational practice exercise of the *Modern Robotics* practice
exercises (chapters 2 to 11) solved with mrkit's public API.

Each chapter module (``ch02`` ... ``ch11``) holds one small function per exercise part; the code is
the worked example. ``mrkit exercises`` runs them and prints each answer next to the printed
solution. Answers are computed from first principles; where the printed solution is wrong the
status is ``differs`` and the note says why.
"""

from __future__ import annotations

import importlib

from ._registry import OMITTED, PARTS, Omitted, Part, Result, evaluate, to_json_value

CHAPTERS = (2, 3, 4, 5, 6, 8, 9, 11)

__all__ = [
    "CHAPTERS",
    "OMITTED",
    "PARTS",
    "Omitted",
    "Part",
    "Result",
    "evaluate",
    "load",
    "to_json_value",
]


def load() -> dict[str, Part]:
    """Import every chapter module (registering its parts) and return the registry."""
    for ch in CHAPTERS:
        try:
            importlib.import_module(f"{__name__}.ch{ch:02d}")
        except ModuleNotFoundError as e:
            if e.name != f"{__name__}.ch{ch:02d}":
                raise
    return PARTS
