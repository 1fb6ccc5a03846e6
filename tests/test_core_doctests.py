"""The Examples in the compiled core's docstrings (cpp/bindings/*.cpp), run as doctests.

pytest's --doctest-modules collects Python modules only, so the bindings' examples would never
run without this: a changed signature, default or behaviour that an example shows fails here."""
from __future__ import annotations

import doctest

import pytest

import snaphover as sh
from snaphover import _core


def _core_doctests() -> list[doctest.DocTest]:
    finder = doctest.DocTestFinder(exclude_empty=True)
    tests: list[doctest.DocTest] = []
    for module in (_core, _core.stages):
        # The finder skips objects it thinks belong to another module: look at every class and
        # function of the compiled module by hand.
        for name in sorted(dir(module)):
            obj = getattr(module, name)
            if name.startswith("_") or not callable(obj):
                continue
            for test in finder.find(obj, f"{module.__name__}.{name}", globs={"sh": sh, "np": __import__("numpy")}):
                if test.examples:
                    tests.append(test)
    return tests


TESTS = _core_doctests()


def test_the_core_has_examples() -> None:
    assert len(TESTS) >= 5, "the bindings' docstrings lost their Examples"


@pytest.mark.parametrize("test", TESTS, ids=[t.name for t in TESTS])
def test_core_docstring_example(test: doctest.DocTest) -> None:
    runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    result = runner.run(test, out=lambda text: None)
    if result.failed:
        report: list[str] = []
        doctest.DocTestRunner(optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE).run(
            test, out=report.append)
        pytest.fail("".join(report))
