"""Sphinx configuration of the snaphover docs.

Build: ``python -m sphinx -W --keep-going -n -b html docs docs/_build/html`` (what CI runs; a
warning or a broken reference fails). Nothing is fetched at build or view time: the notebooks
are shown with their stored outputs (the tests execute them), and equations render from a local
MathJax (Debian's ``libjs-mathjax``). ``SNAPHOVER_DOCS_PUBLISH=1`` uses MathJax's CDN instead,
for a site served from the web.
"""
from __future__ import annotations

import os
import pathlib
import sys

import snaphover

project = "snaphover"
author = "the snaphover authors"
copyright = "the snaphover authors"
release = snaphover.__version__
version = release

# docs/_ext/snaphover_docs.py: the tables generated from the code (settings, command line).
sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent / "_ext"))

extensions = [
    "myst_nb",  # MyST Markdown pages and notebooks
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
    "numpydoc",
    "snaphover_docs",
]
# .rst first: autosummary writes the API pages it generates with the first suffix.
source_suffix = {".rst": "restructuredtext", ".md": "myst-nb", ".ipynb": "myst-nb"}
exclude_patterns = ["_build", "results/*_answer.md"]
templates_path = ["_templates"]  # *_answer.md: a fragment the results pages include

# Notebooks: their stored outputs; the tests run them.
nb_execution_mode = "off"
myst_enable_extensions = ["dollarmath", "amsmath", "colon_fence"]
myst_heading_anchors = 3

# API reference: one page per module, generated from the docstrings.
autosummary_generate = True
autodoc_member_order = "bysource"
numpydoc_show_class_members = False
numpydoc_validation_checks: set = set()

# Types of other packages in signatures: without network there is no intersphinx inventory to
# link them to, so their (unlinked) names are not reported as broken references.
nitpick_ignore_regex = [
    ("py:.*", r"(numpy|np|pandas|pd|matplotlib|pathlib|os|dask|distributed|concurrent|argparse|typing|"
              r"collections|gymnasium|scipy)(\..*)?"),
    ("py:class", r"(Path|PathLike|ArrayLike|NDArray)"),
]

html_theme = "pydata_sphinx_theme"
html_static_path = ["_static"]
html_css_files = ["snaphover.css"]  # the generated tables' layout
html_title = f"snaphover {release}"
html_theme_options = {"navigation_with_keys": False, "show_toc_level": 2}

_LOCAL_MATHJAX = pathlib.Path("/usr/share/javascript/mathjax/MathJax.js")
if os.environ.get("SNAPHOVER_DOCS_PUBLISH") != "1":
    if not _LOCAL_MATHJAX.exists():
        raise RuntimeError(f"no local MathJax at {_LOCAL_MATHJAX}: apt-get install libjs-mathjax "
                           "(or SNAPHOVER_DOCS_PUBLISH=1 for the CDN)")
    # Debian's MathJax 2, read from the disk when the pages are viewed.
    mathjax_path = f"file://{_LOCAL_MATHJAX}?config=TeX-AMS-MML_HTMLorMML"
