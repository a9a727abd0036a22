"""Every ``>>>`` example of docs/grasping.md runs, and it opens with the package docstring's."""

from __future__ import annotations

import doctest
from pathlib import Path

import mrkit.grasp

DOC = Path(__file__).resolve().parents[1] / "docs" / "grasping.md"


def test_grasping_page_examples_run():
    result = doctest.testfile(str(DOC), module_relative=False, optionflags=doctest.ELLIPSIS)
    assert result.attempted > 10 and result.failed == 0


def test_page_opens_with_the_package_example():
    page = DOC.read_text()
    first = page.split("```python\n", 1)[1].split("```", 1)[0]
    doc = mrkit.grasp.__doc__ or ""
    lines = [ln for ln in first.splitlines() if ln.startswith((">>>", "..."))]
    assert lines and all(ln in doc for ln in lines)


def test_import_is_lazy():
    """``import mrkit`` (which imports mrkit.grasp) loads neither SciPy nor matplotlib."""
    import subprocess
    import sys

    code = (
        "import sys, mrkit, mrkit.grasp; "
        "print(sorted(m for m in ('scipy', 'matplotlib') if m in sys.modules))"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True
    ).stdout
    assert out.strip() == "[]"
