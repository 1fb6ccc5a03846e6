"""The API reference covers the package: every public name has a docstring and a page.

Public: a module none of whose dotted name's parts starts with ``_``, and the names in its
``__all__`` (without one: the classes and functions it defines and the data it assigns). The
reference's pages are those ``docs/_ext/apiref.py`` writes when the docs build starts (one
per public module, each public name documented once, where it is defined); these tests read
the same inventory and the pages' source, without a Sphinx build. A name missing from
``__all__`` is not public and not checked; the docs build (``-W -n``) checks the docstrings'
markup and references.
"""
from __future__ import annotations

import importlib
import importlib.util
import inspect
import pathlib
import re
import sys
import types
from typing import Dict, List

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"


def _load_apiref() -> types.ModuleType:
    spec = importlib.util.spec_from_file_location("apiref", DOCS / "_ext" / "apiref.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules.setdefault("apiref", module)
    spec.loader.exec_module(module)
    return module


apiref = _load_apiref()
INVENTORY = apiref.inventory()


def missing_docstrings(inv, module: str, members: bool = False) -> List[str]:
    """The public names documented on ``module``'s page without a docstring (with ``members``:
    instead, the members of its classes without one)."""
    mod = importlib.import_module(module)
    missing = []
    if not members and not (mod.__doc__ or "").strip():
        missing.append(f"{module} (the module)")
    data_docs = apiref.attribute_docs(mod)
    for entry in inv.entries[module]:
        if not entry.documented_here:
            continue
        obj = getattr(mod, entry.name)
        if members:
            if entry.kind in ("class", "exception"):
                missing += [f"{entry.full}.{name}" for name in undocumented_members(obj)]
        elif entry.kind == "data":
            if not data_docs.get(entry.name):
                missing.append(f"{entry.full} (data: a '#:' comment above its assignment)")
        elif not apiref.object_doc(obj):
            missing.append(entry.full)
    return missing


def undocumented_members(cls: type) -> List[str]:
    """The members the class's page documents that have no docstring (an enumeration's values
    are described in its docstring, by pybind11; a compiled class's plain class attributes
    cannot carry one)."""
    if apiref._is_enum(cls):
        return []
    attribute_docs: Dict[str, str] = {}
    for klass in cls.__mro__:
        if klass is cls or apiref.is_private(getattr(klass, "__module__", "")):
            attribute_docs = {**apiref.class_attribute_docs(klass), **attribute_docs}
    out = []
    for name in apiref.class_members(cls):
        raw = inspect.getattr_static(cls, name)
        plain = not (callable(raw) or isinstance(raw, (property, staticmethod, classmethod))
                     or hasattr(type(raw), "__get__"))
        if apiref.member_doc(cls, name) or attribute_docs.get(name):
            continue
        if plain and not attribute_docs and _compiled(cls, name):
            continue
        out.append(name)
    return out


def _compiled(cls: type, name: str) -> bool:
    owner = next(k for k in cls.__mro__ if name in vars(k))
    try:
        inspect.getsource(owner)
    except (OSError, TypeError):
        return True
    return False


def missing_from_reference(inv, pages: Dict[str, str], module: str) -> List[str]:
    """What of ``module``'s public names the pages leave out: the module's page, each name's
    entry in that page's tables, and one documenting directive per object (with its members)."""
    page = pages.get(f"{module}.rst")
    if page is None:
        return [f"{module} (no page)"]
    missing = []
    tables = set(re.findall(r"^   ~?([\w.]+)$", page, re.MULTILINE))
    for entry in inv.entries[module]:
        listed = {entry.canonical, apiref._relative(entry.canonical, module)}
        if entry.kind == "module":
            continue  # the package's modules: the Modules table, checked below
        if not listed & tables:
            missing.append(f"{entry.full} (not in {module}'s tables)")
        directives = [text for text in pages.values()
                      for text in re.findall(rf"^\.\. auto(?:class|function|data|exception):: "
                                             rf"{re.escape(entry.canonical)}\n(?:(?:   .*)?\n)*", text, re.MULTILINE)]
        if len(directives) != 1:
            missing.append(f"{entry.canonical} ({len(directives)} documenting directives, not 1)")
        elif entry.kind in ("class", "exception") and entry.documented_here:
            obj = getattr(importlib.import_module(module), entry.name)
            members = apiref.class_members(obj)
            if apiref._is_enum(obj):
                shown = re.findall(r"^   \.\. attribute:: (\w+)$", directives[0], re.MULTILINE)
            else:
                line = re.search(r"^   :members: (.*)$", directives[0], re.MULTILINE)
                shown = line.group(1).split(", ") if line else []
            missing += [f"{entry.canonical}.{name} (not on the page)" for name in members if name not in shown]
    for sub in inv.submodules(module):
        if not re.search(rf"^   {re.escape(apiref._relative(sub, module))}$", page, re.MULTILINE):
            missing.append(f"{sub} (not in {module}'s Modules table)")
    return missing


PAGES = apiref.pages(INVENTORY)


@pytest.mark.parametrize("module", INVENTORY.modules)
def test_every_public_name_has_a_docstring(module):
    assert missing_docstrings(INVENTORY, module) == []


@pytest.mark.parametrize("module", INVENTORY.modules)
def test_every_member_of_a_public_class_has_a_docstring(module):
    assert missing_docstrings(INVENTORY, module, members=True) == []


@pytest.mark.parametrize("module", INVENTORY.modules)
def test_every_public_name_is_in_the_api_reference(module):
    assert missing_from_reference(INVENTORY, PAGES, module) == []


def test_the_reference_has_one_page_per_public_module_and_the_toctree_takes_them_all():
    assert sorted(PAGES) == sorted(f"{m}.rst" for m in INVENTORY.modules)
    conf = (DOCS / "conf.py").read_text(encoding="utf-8")
    api_dir = re.search(r'^API_DIR = "(\w+)"', conf, re.MULTILINE)
    assert api_dir and "apiref.write_pages" in conf, "docs/conf.py no longer writes the API pages"
    toctree = re.search(r"```\{toctree\}\n(.*?)```", (DOCS / "api.md").read_text(encoding="utf-8"), re.DOTALL)
    assert toctree, "docs/api.md has no toctree"
    entries = [line.strip() for line in toctree.group(1).splitlines() if line.strip() and not line.startswith(":")]
    globbed = ":glob:" in toctree.group(1) and f"{api_dir.group(1)}/*" in entries
    listed = {f"{api_dir.group(1)}/{m}" for m in INVENTORY.modules} <= set(entries)
    assert globbed or listed, "docs/api.md's toctree leaves out module pages"


def test_the_compiled_core_classes_are_documented_under_the_package_once():
    import snaphover

    documented = {e.canonical for e in INVENTORY.documented()}
    for name in snaphover.__all__:
        obj = getattr(snaphover, name)
        if getattr(obj, "__module__", "").startswith("snaphover._core"):
            assert f"snaphover.{name}" in documented
            others = [e.full for m in INVENTORY.modules for e in INVENTORY.entries[m]
                      if e.canonical == f"snaphover.{name}" and e.documented_here and e.module != "snaphover"]
            assert others == []


def test_the_checks_catch_a_missing_docstring_and_a_missing_page(tmp_path, monkeypatch):
    """A package with an undocumented function, an undocumented datum and method, and a module
    left out of the pages: each is reported."""
    package = tmp_path / "apiref_probe"
    package.mkdir()
    (package / "__init__.py").write_text('"""A probe."""\nfrom .part import Thing, helper\n\n'
                                         '__all__ = ["Thing", "helper", "LIMIT"]\n\nLIMIT = 3\n')
    (package / "part.py").write_text('"""Its part."""\n__all__ = ["Thing", "helper"]\n\n\n'
                                     'class Thing:\n    """A thing."""\n\n    def size(self):\n        return 1\n\n\n'
                                     'def helper():\n    pass\n')
    monkeypatch.syspath_prepend(str(tmp_path))
    inv = apiref.inventory.__wrapped__("apiref_probe")
    assert inv.modules == ["apiref_probe", "apiref_probe.part"]
    assert missing_docstrings(inv, "apiref_probe") == ["apiref_probe.LIMIT (data: a '#:' comment above its assignment)"]
    assert missing_docstrings(inv, "apiref_probe.part") == ["apiref_probe.part.helper"]
    assert missing_docstrings(inv, "apiref_probe.part", members=True) == ["apiref_probe.part.Thing.size"]
    pages = apiref.pages(inv)
    assert missing_from_reference(inv, pages, "apiref_probe.part") == []
    del pages["apiref_probe.part.rst"]
    assert missing_from_reference(inv, pages, "apiref_probe.part") == ["apiref_probe.part (no page)"]
    assert "apiref_probe.part.Thing (0 documenting directives, not 1)" in missing_from_reference(inv, pages,
                                                                                                  "apiref_probe")
