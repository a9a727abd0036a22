"""Shared pytest configuration.

Hypothesis runs with the ``ci`` profile unless ``HYPOTHESIS_PROFILE`` names another: no example
database (nothing is written to ``.hypothesis/``, runs do not depend on earlier ones) and
derandomized, so every run draws the same examples. ``dev`` keeps random draws (still without a
database) for local bug hunting.
"""

from __future__ import annotations

import os

from hypothesis import settings

settings.register_profile("ci", database=None, derandomize=True, deadline=None, print_blob=True)
settings.register_profile("dev", database=None, deadline=None, print_blob=True)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))
