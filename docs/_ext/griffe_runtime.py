"""Griffe extension for the API reference: make griffe's static view agree with the package.

Where reading the source is not what ``import mrkit`` gives:

- ``mrkit._core`` is compiled (PyO3). Griffe reads its signatures and types from the
  hand-written stubs ``python/mrkit/_core.pyi``, which carry no docstrings; the docstrings are
  the Rust doc comments, available only at run time as ``__doc__``. Every stub object that lacks
  a docstring gets the runtime one, so the Python subclasses (``mrkit.OpenChain`` over
  ``mrkit._core.OpenChain``) show inherited methods with their typed signatures and their text.
- ``from .simulate import simulate`` in ``mrkit/control/__init__.py`` rebinds the name
  ``simulate`` to the function, but griffe lets the submodule shadow it. Where the runtime
  attribute is not a module but griffe holds the submodule, the member becomes an alias of the
  object the runtime holds.
- ``CarPath = _core.CarPath`` is an attribute to griffe; it becomes an alias of the compiled
  class, so the page shows the class with its methods; ``ur5 = _ready(_ur5)`` (a
  ``functools.wraps`` factory) becomes the function it wraps.

And the docstrings' Sphinx roles (``:func:`hat```, ``:class:`~mrkit.OpenChain```), which Markdown
would print as written, become code that links to the object's entry when the reference lists it
(optional cross-references: an object not on the pages is plain code, not a broken link).

Used by ``mkdocs.yml`` (``extensions: - docs/_ext/griffe_runtime.py:Runtime``).
"""

from __future__ import annotations

import importlib
import inspect
import re
from types import ModuleType
from typing import Any

import griffe


class Runtime(griffe.Extension):
    """Stubs with runtime docstrings for compiled modules, runtime bindings, linked roles."""

    def __init__(self, compiled: list[str] | None = None) -> None:
        super().__init__()
        self.compiled = compiled or ["mrkit._core"]

    def on_package(self, *, pkg: griffe.Module, loader: griffe.GriffeLoader, **kwargs: Any) -> None:
        self._parser = loader.docstring_parser
        self._options = loader.docstring_options
        for path in self.compiled:
            package, _, rest = path.partition(".")
            if package == pkg.path and rest:
                stub = self._stub_module(pkg.get_member(rest), loader)
                self._fill_docstrings(stub, importlib.import_module(path))
        self._link_roles(pkg)  # first: unshadowing detaches modules from the tree
        self._unshadow(pkg)

    def _stub_module(self, module: griffe.Module, loader: griffe.GriffeLoader) -> griffe.Module:
        """The module as read from its stubs alone.

        Griffe finds both ``_core.abi3.so`` and ``_core.pyi``; depending on the order it lists
        them it keeps the stubs, or the inspected module with the stubs merged in (labelled
        "method descriptor"). The stubs alone give the same pages whatever that order.
        """
        if module.filepath.suffix == ".pyi":
            return module
        stub_path = module.filepath.parent / f"{module.name}.pyi"
        stub = griffe.visit(
            module.name,
            filepath=stub_path,
            code=stub_path.read_text(encoding="utf-8"),
            parent=module.parent,
            docstring_parser=loader.docstring_parser,
            docstring_options=loader.docstring_options,
            lines_collection=loader.lines_collection,
            modules_collection=loader.modules_collection,
        )
        # Not set_member: it would merge the two again.
        module.parent.members[module.name] = stub
        for alias in module.aliases.values():
            alias.target = stub
        return stub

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
        if module.name == "__main__":  # importing it would run the command line
            return
        try:
            runtime = importlib.import_module(module.path)
        except ImportError:  # an optional dependency missing: nothing to compare with
            return
        for name, member in list(module.members.items()):
            if member.is_alias:
                continue
            value = getattr(runtime, name, None)
            if member.is_module:
                # (a submodule not imported by its parent has no runtime attribute: keep it)
                if (
                    value is not None
                    and not isinstance(value, ModuleType)
                    and name in member.members
                ):
                    module.set_member(name, griffe.Alias(name, member.members[name], parent=module))
                else:
                    self._unshadow(member)
            elif member.is_attribute and getattr(value, "__module__", None) in self.compiled:
                # ``CarPath = _core.CarPath``: document the compiled class, not an attribute.
                target = f"{value.__module__}.{value.__qualname__}"
                module.set_member(name, griffe.Alias(name, target, parent=module))
            elif member.is_attribute and inspect.isfunction(getattr(value, "__wrapped__", None)):
                # ``ur5 = _ready(_ur5)``: a functools.wraps factory is the function it wraps,
                # with the wrapper's return annotation.
                wrapped = module.members.get(value.__wrapped__.__name__)
                if wrapped is not None and wrapped.is_function and not wrapped.is_alias:
                    module.set_member(name, _renamed_function(wrapped, name, value))

    def _link_roles(self, obj: griffe.Object) -> None:
        if obj.docstring is not None and ":" in obj.docstring.value:
            lines = obj.docstring.value.split("\n")
            for i, line in enumerate(lines):
                if head := _PARAMETER.match(line):
                    # ``name : type``: the type is shown as code, so the role becomes its name.
                    kind = _ROLE.sub(lambda m: m.group(2).rsplit(".", 1)[-1], head.group(2))
                    lines[i] = head.group(1) + kind
                else:
                    lines[i] = _ROLE.sub(lambda m: _role_link(obj, m), line)
            obj.docstring.value = "\n".join(lines)
        for member in obj.members.values():
            if not member.is_alias:
                self._link_roles(member)


#: ``:func:`name```, ``:py:meth:`~a.b```: the role, an optional ``~`` and the target.
_ROLE = re.compile(r":(?:py:)?(?:func|meth|class|mod|attr|data|exc|obj):`(~?)\.?([\w.]+)(?:\(\))?`")


#: A NumPy-style ``name : type`` line (parameters, attributes, returns).
_PARAMETER = re.compile(r"^(\s*[\w*][\w*, ]* : )(.*)$")


def _role_link(obj: griffe.Object, match: re.Match[str]) -> str:
    tilde, target = match.group(1), match.group(2)
    shown = target.rsplit(".", 1)[-1] if tilde else target
    scopes = []
    scope: Any = obj
    while scope is not None:
        scopes.append(scope.path)
        scope = scope.parent
    candidates = [target] + [f"{path}.{target}" for path in scopes]
    for path in candidates:
        try:
            obj.modules_collection.get_member(path)
        except (KeyError, griffe.AliasResolutionError, griffe.CyclicAliasError):
            continue
        return f'<autoref identifier="{path}" optional><code>{shown}</code></autoref>'
    return f"`{shown}`"


def _renamed_function(source: griffe.Function, name: str, runtime: Any) -> griffe.Function:
    """A copy of ``source`` named ``name``, returning what ``runtime`` is annotated with."""
    returns = runtime.__annotations__.get("return", source.returns)
    return griffe.Function(
        name,
        lineno=source.lineno,
        endlineno=source.endlineno,
        parameters=source.parameters,
        returns=returns.__name__ if isinstance(returns, type) else returns,
        docstring=source.docstring,
        parent=source.parent,
    )


def _is_generic_doc(value: Any, doc: str) -> bool:
    """True for the docstring an object only inherits from its type (``int``, ``object``)."""
    return not isinstance(value, type) and doc == type(value).__doc__
