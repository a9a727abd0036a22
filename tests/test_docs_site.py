"""The documentation site (mkdocs.yml, issue 22): it builds with --strict, and its API reference
lists every public name of mrkit.

The site's objects inventory (``objects.inv``, the Sphinx format mkdocstrings writes) holds one
line per documented object. Every name of ``mrkit.__all__`` and of each public submodule's
``__all__`` must be in it, under the module that exports it or, for a submodule whose names its
package re-exports (``mrkit.control.analysis`` through ``mrkit.control``), under the package.
The build needs the ``docs`` extra (``pip install "mrkit[docs]"``); without it the tests skip.
"""

from __future__ import annotations

import importlib
import os
import pkgutil
import subprocess
import sys
import zlib
from pathlib import Path

import pytest

import mrkit

ROOT = Path(__file__).resolve().parent.parent
DOCS_EXTRA = ("mkdocs", "material", "mkdocstrings", "mkdocstrings_handlers.python", "griffe")


def _missing_docs_extra() -> list[str]:
    missing = []
    for name in DOCS_EXTRA:
        try:
            importlib.import_module(name)
        except ImportError:
            missing.append(name)
    return missing


pytestmark = pytest.mark.skipif(
    bool(_missing_docs_extra()),
    reason=f'the docs extra is not installed (pip install ".[docs]"): {_missing_docs_extra()}',
)


@pytest.fixture(scope="module")
def site(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The site built from mkdocs.yml with --strict into a temporary directory."""
    out = tmp_path_factory.mktemp("site")
    env = dict(os.environ, NO_MKDOCS_2_WARNING="1")
    # The package being tested first: the API reference imports mrkit._core for its docstrings.
    env["PYTHONPATH"] = os.pathsep.join(
        [str(Path(mrkit.__file__).parent.parent), *filter(None, [env.get("PYTHONPATH")])]
    )
    run = subprocess.run(
        [sys.executable, "-m", "mkdocs", "build", "--strict", "--site-dir", str(out)],
        cwd=ROOT,
        env=env,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert run.returncode == 0, f"mkdocs build --strict failed:\n{run.stdout}\n{run.stderr}"
    return out


def _inventory(path: Path) -> set[str]:
    """The object names of a version-2 objects inventory."""
    data = path.read_bytes()
    header_lines = 4
    parts = data.split(b"\n", header_lines)
    assert parts[0] == b"# Sphinx inventory version 2", parts[0]
    lines = zlib.decompress(parts[header_lines]).decode("utf-8").splitlines()
    return {line.split(" ", 1)[0] for line in lines if line.strip()}


def _public_modules() -> list[str]:
    """``mrkit`` and every importable submodule with no private part in its name."""
    names = ["mrkit"]
    for info in pkgutil.walk_packages(mrkit.__path__, "mrkit."):
        if not any(part.startswith("_") for part in info.name.split(".")[1:]):
            names.append(info.name)
    return names


def _expected_names() -> dict[str, list[str]]:
    """For each public name, the qualified names under which the reference may list it."""
    expected: dict[str, list[str]] = {}
    for module_name in _public_modules():
        module = importlib.import_module(module_name)
        parent_name = module_name.rpartition(".")[0]
        parent_all = (
            getattr(importlib.import_module(parent_name), "__all__", []) if parent_name else []
        )
        for name in getattr(module, "__all__", []):
            where = [f"{module_name}.{name}"]
            if name in parent_all:
                where.append(f"{parent_name}.{name}")
            expected[f"{module_name}.{name}"] = where
    return expected


def test_site_builds_strict_with_an_inventory(site: Path) -> None:
    assert (site / "index.html").is_file()
    names = _inventory(site / "objects.inv")
    assert "mrkit" in names and "mrkit.OpenChain.fk" in names


def test_every_public_name_is_in_the_api_reference(site: Path) -> None:
    names = _inventory(site / "objects.inv")
    expected = _expected_names()
    assert len(expected) > 300, "the public API is far larger: was mrkit imported?"
    missing = sorted(q for q, where in expected.items() if not any(w in names for w in where))
    assert not missing, f"public names missing from the API reference (docs/api/): {missing}"


def test_compiled_methods_have_their_runtime_docstrings(site: Path) -> None:
    """OpenChain's compiled methods show the text of the Rust doc comments (docs/_ext)."""
    page = (site / "api" / "mrkit.html").read_text(encoding="utf-8")
    first_line = mrkit.OpenChain.jacobian_space.__doc__.splitlines()[0]
    assert "Space Jacobian" in first_line
    assert "Space Jacobian" in page
