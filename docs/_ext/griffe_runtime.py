"""Griffe extension for the API reference: make griffe's static view agree with the package.

Two places where reading the source is not what ``import mrkit`` gives:

- ``mrkit._core`` is compiled (PyO3). Griffe reads its signatures and types from the
  hand-written stubs ``python/mrkit/_core.pyi``, which carry no docstrings; the docstrings are
  the Rust doc comments, available only at run time as ``__doc__``. Every stub object that lacks
  a docstring gets the runtime one, so the Python subclasses (``mrkit.OpenChain`` over
  ``mrkit._core.OpenChain``) show inherited methods with their typed signatures and their text.
- ``from .simulate import simulate`` in ``mrkit/control/__init__.py`` rebinds the name
  ``simulate`` to the function, but griffe lets the submodule shadow it. Where the runtime
  attribute is not a module but griffe holds the submodule, the member becomes an alias of the
  object the runtime holds.

Used by ``mkdocs.yml`` (``extensions: - docs/_ext/griffe_runtime.py:Runtime``).
"""

from __future__ import annotations

import importlib
import inspect
from types import ModuleType
from typing import Any

import griffe


class Runtime(griffe.Extension):
    """Runtime docstrings for compiled modules; runtime bindings for shadowed names."""

    def __init__(self, compiled: list[str] | None = None) -> None:
        super().__init__()
        self.compiled = compiled or ["mrkit._core"]

    def on_package(self, *, pkg: griffe.Module, loader: griffe.GriffeLoader, **kwargs: Any) -> None:
        self._parser = loader.docstring_parser
        self._options = loader.docstring_options
        for path in self.compiled:
            package, _, rest = path.partition(".")
            if package == pkg.path:
                stub = pkg.get_member(rest) if rest else pkg
                self._fill_docstrings(stub, importlib.import_module(path))
        self._unshadow(pkg)

    def _fill_docstrings(self, obj: griffe.Object, runtime: Any) -> None:
        for name, member in obj.members.items():
            if member.is_alias:
                continue
            value = inspect.getattr_static(runtime, name, None)
            if value is None:
                continue
            doc = getattr(value, "__doc__", None)
            if isinstance(value, (classmethod, staticmethod)):
                doc = value.__func__.__doc__
            if doc and not member.docstring and not _is_generic_doc(value, doc):
                member.docstring = griffe.Docstring(
                    inspect.cleandoc(doc),
                    parent=member,
                    parser=self._parser,
                    parser_options=self._options,
                )
            if member.is_class:
                self._fill_docstrings(member, value)

    def _unshadow(self, module: griffe.Module) -> None:
        if module.name.startswith("_"):  # private modules; __main__ would run the CLI
            return
        try:
            runtime = importlib.import_module(module.path)
        except ImportError:  # an optional dependency missing: nothing to compare with
            return
        for name, member in list(module.members.items()):
            if member.is_alias or not member.is_module:
                continue
            if not isinstance(getattr(runtime, name, None), ModuleType) and name in member.members:
                module.set_member(name, griffe.Alias(name, member.members[name], parent=module))
            else:
                self._unshadow(member)


def _is_generic_doc(value: Any, doc: str) -> bool:
    """True for the docstring an object only inherits from its type (``int``, ``object``)."""
    return not isinstance(value, type) and doc == type(value).__doc__
