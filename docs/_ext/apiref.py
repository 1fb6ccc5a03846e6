"""The API reference's inventory and pages: one page per public module of snaphover.

A module is public when no part of its dotted name starts with ``_``; its public names are its
``__all__`` (or, without one, the classes and functions it defines and the data it assigns,
whose names do not start with ``_``). Every public name is documented exactly once, at its
*canonical* place:

* a class or function defined in a public module, there (``snaphover.results.SimResult``);
* one defined in a private module (the compiled core ``snaphover._core``, ``snaphover._checks``),
  at the first public module that exports it, the package first (``snaphover.ClosedLoop``,
  ``snaphover.control.GustFeedforward``);
* data, where it is assigned (``snaphover.model.STATE_NAMES``), else at its first exporter.

Every other module exporting the name lists it in its summary table with a link to that place.
``docs/conf.py`` writes the pages (:func:`write_pages`) before Sphinx reads the sources and
resolves references to the other names of an object (:data:`Inventory.aliases`: where it is
re-exported, where it was defined) to its canonical one; ``tests/test_docs.py`` holds every
public name to a docstring and a place in these pages. Needs only the package, not Sphinx.
"""
from __future__ import annotations

import ast
import dataclasses
import functools
import importlib
import inspect
import pathlib
import pkgutil
import re
import textwrap
import types
import typing
from typing import Any, Dict, Iterator, List, Optional, Sequence, Tuple

PACKAGE = "snaphover"

#: Entry kinds, in the order of the page's sections.
KINDS = ("module", "class", "exception", "function", "data")
_SECTION_TITLES = {"class": "Classes", "exception": "Exceptions", "function": "Functions", "data": "Data"}


def is_private(dotted: str) -> bool:
    """Whether a dotted module name has a part starting with ``_``."""
    return any(part.startswith("_") for part in dotted.split("."))


def kind_of(obj: Any) -> str:
    """``module``, ``class``, ``exception``, ``function`` or ``data``."""
    if inspect.ismodule(obj):
        return "module"
    if inspect.isclass(obj):
        return "exception" if issubclass(obj, BaseException) else "class"
    if inspect.isroutine(obj):
        return "function"
    return "data"


def _source_tree(module: types.ModuleType) -> Optional[ast.Module]:
    try:
        source = inspect.getsource(module)
    except (OSError, TypeError):  # an extension module
        return None
    return ast.parse(source)


def _assigned_names(tree: Optional[ast.Module]) -> List[str]:
    """Names bound by top-level assignments (``X = ...``, ``X: T = ...``)."""
    names: List[str] = []
    for node in tree.body if tree is not None else ():
        targets: Sequence[ast.expr] = ()
        if isinstance(node, ast.Assign):
            targets = node.targets
        elif isinstance(node, ast.AnnAssign) and node.value is not None:
            targets = (node.target,)
        names += [t.id for t in targets if isinstance(t, ast.Name)]
    return names


def attribute_docs(module: types.ModuleType) -> Dict[str, str]:
    """The documentation of a module's top-level assignments, as Sphinx's autodoc reads it: the
    ``#:`` comment lines just above the assignment (or after it on its line), or a string
    literal just below it."""
    tree = _source_tree(module)
    if tree is None:
        return {}
    return _assignment_docs(tree.body, inspect.getsource(module).splitlines())


def _assignment_docs(body: Sequence[ast.stmt], lines: Sequence[str]) -> Dict[str, str]:
    docs: Dict[str, str] = {}
    for i, node in enumerate(body):
        if isinstance(node, ast.Assign):
            targets: Sequence[ast.expr] = node.targets
        elif isinstance(node, ast.AnnAssign):
            targets = (node.target,)
        else:
            continue
        comment: List[str] = []
        k = node.lineno - 2  # the line above, 0-based
        while k >= 0 and lines[k].lstrip().startswith("#:"):
            comment.insert(0, lines[k].lstrip()[2:].strip())
            k -= 1
        inline = re.search(r"#:(.*)$", lines[node.lineno - 1])
        if inline:
            comment.append(inline.group(1).strip())
        following = body[i + 1] if i + 1 < len(body) else None
        if (not comment and isinstance(following, ast.Expr) and isinstance(following.value, ast.Constant)
                and isinstance(following.value.value, str)):
            comment = [following.value.value.strip()]
        text = "\n".join(comment).strip()
        for target in targets:
            if isinstance(target, ast.Name) and text:
                docs[target.id] = text
    return docs


def class_attribute_docs(cls: type) -> Dict[str, str]:
    """The ``#:`` documentation of a Python class's attributes (as :func:`attribute_docs` for a
    module); empty for a compiled class."""
    try:
        source = inspect.getsource(cls)
    except (OSError, TypeError):
        return {}
    source = textwrap.dedent(source)
    tree = ast.parse(source)
    body = tree.body[0].body if tree.body and isinstance(tree.body[0], ast.ClassDef) else []
    return _assignment_docs(body, source.splitlines())


def public_names(module: types.ModuleType) -> List[str]:
    """A module's public names: its ``__all__``; without one, the public classes and functions
    it defines and the public data it assigns."""
    names = getattr(module, "__all__", None)
    if names is not None:
        return list(names)
    assigned = set(_assigned_names(_source_tree(module)))
    out = []
    for name, value in vars(module).items():
        if name.startswith("_"):
            continue
        kind = kind_of(value)
        if kind in ("class", "exception", "function") and getattr(value, "__module__", None) == module.__name__:
            out.append(name)
        elif kind == "data" and name in assigned:
            out.append(name)
    return out


@dataclasses.dataclass(frozen=True)
class Entry:
    """One public name of one public module."""

    module: str     #: the module exporting it
    name: str       #: its name there
    kind: str       #: one of KINDS
    canonical: str  #: the dotted name under which it is documented

    @property
    def full(self) -> str:
        return f"{self.module}.{self.name}"

    @property
    def documented_here(self) -> bool:
        return self.kind != "module" and self.canonical == self.full


@dataclasses.dataclass
class Inventory:
    """The public modules, their public names and where each is documented."""

    modules: List[str]
    entries: Dict[str, List[Entry]]
    #: Other dotted names of documented objects (re-exports, the defining private module's
    #: name) -> the canonical name.
    aliases: Dict[str, str]

    def documented(self) -> Iterator[Entry]:
        """The entries documented on their own page, each object once."""
        for module in self.modules:
            yield from (e for e in self.entries[module] if e.documented_here)

    def submodules(self, module: str) -> List[str]:
        """The public modules directly under ``module``."""
        depth = module.count(".") + 1
        return [m for m in self.modules if m.startswith(module + ".") and m.count(".") == depth]

    def canonical(self, dotted: str) -> Optional[str]:
        """The canonical name of ``dotted`` or of a member of it (``snaphover._core.Pid.reset``
        -> ``snaphover.Pid.reset``); None if it is no alias."""
        parts = dotted.split(".")
        for n in range(len(parts), 0, -1):
            head = ".".join(parts[:n])
            if head in self.aliases:
                return ".".join([self.aliases[head], *parts[n:]])
        return None


def public_modules(package: str = PACKAGE) -> List[str]:
    """The package and its public submodules, sorted (the package first)."""
    root = importlib.import_module(package)
    found = [info.name for info in pkgutil.walk_packages(root.__path__, package + ".")
             if not is_private(info.name)]
    return [package, *sorted(found)]


@functools.lru_cache(maxsize=None)
def inventory(package: str = PACKAGE) -> Inventory:
    """The inventory of ``package`` (imports every public module)."""
    modules = public_modules(package)
    mods = {m: importlib.import_module(m) for m in modules}
    names = {m: public_names(mods[m]) for m in modules}
    assigned = {m: set(_assigned_names(_source_tree(mods[m]))) for m in modules}

    def exporters(obj: Any) -> Iterator[Tuple[str, str]]:
        for m in modules:
            for n in names[m]:
                if getattr(mods[m], n, None) is obj:
                    yield m, n

    def canonical(module: str, name: str, obj: Any, kind: str) -> str:
        if kind == "module":
            return str(obj.__name__)
        if kind == "data":
            if name in assigned[module]:
                return f"{module}.{name}"
            for m, n in exporters(obj):
                if n == name and name in assigned[m]:
                    return f"{m}.{n}"
            return next(f"{m}.{n}" for m, n in exporters(obj))
        owner, qualname = getattr(obj, "__module__", None), getattr(obj, "__qualname__", name)
        if owner in names and qualname in names[owner] and getattr(mods[owner], qualname) is obj:
            return f"{owner}.{qualname}"
        candidates = list(exporters(obj))
        same_name = [c for c in candidates if c[1] == getattr(obj, "__name__", name)]
        m, n = (same_name or candidates)[0]
        return f"{m}.{n}"

    entries: Dict[str, List[Entry]] = {}
    aliases: Dict[str, str] = {}
    for m in modules:
        entries[m] = []
        for n in names[m]:
            if not hasattr(mods[m], n):
                raise AttributeError(f"{m}.__all__ names {n!r}, which {m} does not have")
            obj = getattr(mods[m], n)
            kind = kind_of(obj)
            entry = Entry(m, n, kind, canonical(m, n, obj, kind))
            entries[m].append(entry)
            if kind != "module" and entry.full != entry.canonical:
                aliases[entry.full] = entry.canonical
            origin = f"{getattr(obj, '__module__', '')}.{getattr(obj, '__qualname__', '')}"
            if kind in ("class", "exception", "function") and origin != entry.canonical:
                aliases.setdefault(origin, entry.canonical)
    return Inventory(modules, entries, aliases)


# --- class members ---------------------------------------------------------------------------------
def _is_enum(cls: type) -> bool:
    return isinstance(getattr(cls, "__members__", None), dict) and hasattr(cls, "value")


def class_members(cls: type) -> List[str]:
    """The public members a class's page documents: those it defines, and those it inherits
    from a private snaphover class (e.g. a Python class over a compiled one); members of
    public bases are documented there, those of other packages' bases (``Mapping``,
    ``gymnasium.Env``, ``Exception``) in those packages. Dataclass fields are documented in
    the class docstring; an enumeration's members are its values."""
    if _is_enum(cls):
        return list(cls.__members__)
    fields = {f.name for f in dataclasses.fields(cls)} if dataclasses.is_dataclass(cls) else set()
    out: List[str] = []
    for klass in cls.__mro__:
        module = getattr(klass, "__module__", "")
        if klass is not cls and not (module.startswith(PACKAGE + ".") and is_private(module)):
            continue
        for name in vars(klass):
            if name.startswith("_") or name in fields or name in out:
                continue
            out.append(name)
    return out


def shown_bases(cls: type) -> List[type]:
    """The bases a class's page names: neither ``object``, pybind11's base class nor a private
    snaphover class (a private base's members are documented on the class itself)."""
    return [b for b in cls.__bases__ if b is not object and b.__module__ != "pybind11_builtins"
            and not is_private(b.__module__) and b is not typing.Generic]


def enum_docs(cls: type) -> Dict[str, str]:
    """The descriptions of a pybind11 enumeration's values, from the ``Members:`` list pybind11
    appends to its docstring (``name : description``; values without one are absent)."""
    doc = cls.__doc__
    docs: Dict[str, str] = {}
    if not isinstance(doc, str) or "\nMembers:" not in doc:
        return docs
    current = None
    for line in doc.split("\nMembers:", 1)[1].splitlines():
        match = re.match(r"^  (\w+)(?: : (.*))?$", line)
        if match:
            current = match.group(1)
            if match.group(2):
                docs[current] = match.group(2).strip()
        elif line.startswith("    ") and current is not None:
            docs[current] = f"{docs.get(current, '')} {line.strip()}".strip()
    return docs


def member_doc(cls: type, name: str) -> str:
    """The docstring of a member, as autodoc finds it (a pybind11 signature line not counted)."""
    if _is_enum(cls):
        return ""
    for klass in cls.__mro__:
        if name in vars(klass):
            raw = vars(klass)[name]
            break
    else:
        return ""
    target = raw.__func__ if isinstance(raw, (staticmethod, classmethod)) else raw
    if isinstance(target, property):
        target = target.fget if target.__doc__ is None else target
    doc = getattr(target, "__doc__", None)
    if doc is None or (not callable(target) and not isinstance(target, property)
                       and doc == type(target).__doc__):
        return ""  # a plain class attribute: its type's docstring is not its own
    return _strip_signature(name, inspect.cleandoc(doc))


def _strip_signature(name: str, doc: str) -> str:
    """A pybind11 docstring without its signature lines (``name(self: ...) -> ...``, and the
    overload numbering)."""
    lines = [line for line in doc.splitlines()
             if not re.match(rf"^(\d+\. )?{re.escape(name)}\(.*\)( -> .*)?$", line.strip())
             and line.strip() != "Overloaded function."]
    return "\n".join(lines).strip()


def object_doc(obj: Any) -> str:
    """An object's own docstring (not a base class's), without pybind11 signature lines."""
    doc = getattr(obj, "__doc__", None)  # (a class's own: Python does not inherit it)
    if not isinstance(doc, str):
        return ""
    name = getattr(obj, "__name__", "")
    return _strip_signature(name, inspect.cleandoc(doc)) if name else inspect.cleandoc(doc).strip()


# --- pages -----------------------------------------------------------------------------------------
def _title(text: str, underline: str) -> List[str]:
    return [text, underline * len(text), ""]


def _relative(name: str, module: str) -> str:
    """``name`` relative to ``module`` where it is inside it (autosummary asks for that)."""
    return name[len(module) + 1:] if name.startswith(module + ".") else name


def _autosummary(items: Sequence[str], module: str, short: bool = False) -> List[str]:
    """An autosummary table (a link and the summary line) of dotted names."""
    names = [("~" if short else "") + _relative(item, module) for item in items]
    return [".. autosummary::", "   :nosignatures:", "", *(f"   {name}" for name in names), ""]


def module_page(inv: Inventory, module: str) -> str:
    """The reStructuredText of one module's page."""
    obj = importlib.import_module(module)
    lines = _title(module, "=")
    lines += [f".. automodule:: {module}", ""]
    entries = inv.entries[module]
    submodules = inv.submodules(module)
    listed = [e.canonical for e in entries if e.kind == "module"]
    submodules += [m for m in listed if m not in submodules]
    if submodules:
        lines += _title("Modules", "-") + _autosummary(submodules, module)
    here = [e for e in entries if e.documented_here]
    elsewhere = [e for e in entries if e.kind != "module" and not e.documented_here]
    if here:
        lines += _title("Summary", "-") + _autosummary([e.canonical for e in here], module, short=True)
    if elsewhere:
        lines += _title("Also exported here", "-")
        lines += ["Names this module exports that are documented where they are defined (or, for the",
                  "compiled core's, where the package exports them):", ""]
        lines += _autosummary([e.canonical for e in elsewhere], module)
    for kind in ("class", "exception", "function", "data"):
        group = [e for e in here if e.kind == kind]
        if not group:
            continue
        lines += _title(_SECTION_TITLES[kind], "-")
        for entry in group:
            value = getattr(obj, entry.name)
            if kind in ("class", "exception") and _is_enum(value):
                # A pybind11 enumeration: its values in their order, with pybind11's
                # descriptions of them (the docstring's Members: list, which is dropped).
                lines += [f".. autoclass:: {entry.canonical}", ""]
                descriptions = enum_docs(value)
                for name, member in value.__members__.items():
                    lines += [f"   .. attribute:: {name}", f"      :value: {int(member)}", ""]
                    lines += [f"      {descriptions[name]}", ""] if name in descriptions else []
            elif kind in ("class", "exception"):
                members = class_members(value)
                lines += [f".. autoclass:: {entry.canonical}"]
                lines += [f"   :members: {', '.join(members)}"] if members else []
                lines += ["   :undoc-members:"] + (["   :show-inheritance:"] if shown_bases(value) else []) + [""]
            elif kind == "function":
                lines += [f".. autofunction:: {entry.canonical}", ""]
            else:
                # A type alias shows its documentation, not its typing expansion.
                alias = typing.get_origin(value) is not None
                lines += [f".. autodata:: {entry.canonical}"] + (["   :no-value:"] if alias else []) + [""]
    return "\n".join(lines).rstrip() + "\n"


def pages(inv: Optional[Inventory] = None) -> Dict[str, str]:
    """``{file name: text}`` of every page (``snaphover.results.rst``, ...)."""
    inv = inv or inventory()
    return {f"{module}.rst": module_page(inv, module) for module in inv.modules}


def write_pages(directory: pathlib.Path, inv: Optional[Inventory] = None) -> List[pathlib.Path]:
    """Write the pages into ``directory`` (only those whose text changed, so that Sphinx
    rereads only those) and remove pages of modules that are gone. Returns the changed files."""
    directory.mkdir(parents=True, exist_ok=True)
    wanted = pages(inv)
    changed = []
    for name, text in wanted.items():
        path = directory / name
        if not path.is_file() or path.read_text(encoding="utf-8") != text:
            path.write_text(text, encoding="utf-8")
            changed.append(path)
    for path in directory.glob("*.rst"):
        if path.name not in wanted:
            path.unlink()
    return changed


# --- Sphinx ----------------------------------------------------------------------------------------
def xref_aliases(inv: Optional[Inventory] = None) -> Dict[str, str]:
    """numpydoc's type aliases: each documented object's short name (where only one object has
    it) -> its canonical name, and the few other packages' types docstrings name."""
    inv = inv or inventory()
    by_name: Dict[str, List[str]] = {}
    for entry in inv.documented():
        by_name.setdefault(entry.name, []).append(entry.canonical)
    # numpydoc's own aliases point into the Python and NumPy inventories (python:float), which
    # an offline build does not have: those words stay plain text.
    from numpydoc.xref import DEFAULT_LINKS

    out = {word: word for word in DEFAULT_LINKS}
    out.update({name: targets[0] for name, targets in by_name.items() if len(targets) == 1})
    return out


def short_names(inv: Optional[Inventory] = None, modules: bool = False) -> Dict[str, str]:
    """Short names that only one documented object has -> its canonical name (``SimResult`` ->
    ``snaphover.results.SimResult``); with ``modules``, those of the public modules
    (``plotting`` -> ``snaphover.plotting``)."""
    inv = inv or inventory()
    found: Dict[str, List[str]] = {}
    if modules:
        for module in inv.modules:
            found.setdefault(module.rsplit(".", 1)[-1], []).append(module)
    else:
        for entry in inv.documented():
            found.setdefault(entry.name, []).append(entry.canonical)
    return {name: targets[0] for name, targets in found.items() if len(set(targets)) == 1}


@functools.lru_cache(maxsize=None)
def _short_names(modules: bool) -> Dict[str, str]:
    return short_names(modules=modules)


def _resolve(app: Any, env: Any, node: Any, contnode: Any) -> Any:
    """``missing-reference``: a Python reference that Sphinx's own rules do not resolve.

    * another name of a documented object (a re-export, ``snaphover._core.X`` in a
      signature), also relative to the current module or one of its parents, resolves to the
      canonical one;
    * a name whose first part is a short name only one documented object has (``SimResult``,
      ``Scenario.set``) or only one public module (``plotting.camera_video``) resolves to
      that object (or its member).

    Anything else stays unresolved (and is reported).
    """
    if node.get("refdomain") != "py":
        return None
    inv = inventory()
    domain = env.get_domain("py")
    target = node["reftarget"].lstrip(".~")
    module = node.get("py:module") or ""
    scopes = [".".join(module.split(".")[:n]) for n in range(module.count(".") + 1, 0, -1)] if module else []
    candidates = [inv.canonical(c) for c in [target, *(f"{scope}.{target}" for scope in scopes)]]
    head, _, rest = target.partition(".")
    # A module's short name only where it cannot be a word of another kind: before a dot, or
    # in a :mod: reference (``:attr:`loop``` is no link to snaphover.tuning.loop).
    for short in (_short_names(False), _short_names(True) if rest or node["reftype"] == "mod" else {}):
        if head in short:
            candidates.append(".".join(filter(None, [short[head], rest])))
    for full in candidates:
        if full and full != target and (full in domain.objects or full in domain.modules):
            return domain.resolve_xref(env, node["refdoc"], app.builder, node["reftype"], full, node, contnode)
    return None


def _bases(app: Any, name: str, obj: Any, options: Any, bases: List[type]) -> None:
    """``autodoc-process-bases``: the bases :func:`shown_bases` keeps."""
    def hidden(base: Any) -> bool:
        base = typing.get_origin(base) or base  # Mapping[str, ndarray]: Mapping
        module = getattr(base, "__module__", "")
        return base is object or module == "pybind11_builtins" or is_private(module)

    bases[:] = [b for b in bases if not hidden(b)]


def _enum_docstrings(app: Any, what: str, name: str, obj: Any, options: Any, lines: List[str]) -> None:
    """``autodoc-process-docstring``: no ``Members:`` list in a pybind11 enumeration's
    docstring (its page lists the values, with these descriptions: :func:`module_page`)."""
    if what == "class" and inspect.isclass(obj) and _is_enum(obj) and "Members:" in lines:
        del lines[lines.index("Members:"):]
        while lines and not lines[-1].strip():
            lines.pop()


def _signature(app: Any, what: str, name: str, obj: Any, options: Any, signature: Optional[str],
               annotation: Optional[str]) -> Optional[Tuple[Optional[str], Optional[str]]]:
    """``autodoc-process-signature``: no ``self`` in the signatures pybind11 writes for the
    compiled classes' constructors and methods (``(self: ClosedLoop, config: ...)``)."""
    if what in ("class", "method", "exception") and signature:
        stripped = re.sub(r"^\(self(?:: [\w.]+)?(?:, |(?=\)))", "(", signature)
        if stripped != signature:
            return stripped, annotation
    return None


def connect(app: Any) -> None:
    """Connect the reference's handlers to a Sphinx application."""
    app.connect("missing-reference", _resolve)
    app.connect("autodoc-process-bases", _bases)
    app.connect("autodoc-process-docstring", _enum_docstrings, priority=400)
    app.connect("autodoc-process-signature", _signature)
