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
# .rst: the API pages (docs/_ext/apiref.py writes them).
source_suffix = {".rst": "restructuredtext", ".md": "myst-nb", ".ipynb": "myst-nb"}
exclude_patterns = ["_build", "results/*_answer.md"]  # *_answer.md: a fragment the results pages include

# Notebooks: their stored outputs; the tests run them.
nb_execution_mode = "off"
myst_enable_extensions = ["dollarmath", "amsmath", "colon_fence"]
myst_heading_anchors = 3

# API reference: one page per public module (docs/api/<module>.rst, written by _ext/apiref.py
# when the build starts), every public name documented once, where it is defined (the compiled
# core's classes where the package exports them); references to a name's other places (a
# re-export, snaphover._core.X in a signature) lead there.
sys.path.insert(0, str(pathlib.Path(__file__).parent / "_ext"))
import apiref  # noqa: E402

API_DIR = "api"
autosummary_generate = False  # the pages are apiref's; autosummary only draws their tables
autodoc_member_order = "bysource"
# A class's signature from its __init__ too (the compiled classes' only one is __init__'s
# docstring, pybind11's), its text from the class docstring (no __init__ has one of its own).
autoclass_content = "both"
autodoc_typehints = "signature"
python_use_unqualified_type_names = True
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
numpydoc_validation_checks: set = set()
# Parameter types link where they name a snaphover object (its short name, when only one
# object has it) and stay plain text otherwise ("float, optional", "(n, 3) ndarray").
numpydoc_xref_param_type = True
numpydoc_xref_ignore = "all"
numpydoc_xref_aliases = apiref.xref_aliases()

# Types of other packages and of the standard library: without network there is no
# intersphinx inventory to link them to, so their (unlinked) names are not reported.
_THIRD_PARTY = r"numpy|np|npt|pandas|pd|matplotlib|mpl|scipy|dask|distributed|gymnasium|tqdm|imageio|pybind11_builtins"
nitpick_ignore_regex = [
    ("py:.*", rf"({_THIRD_PARTY})(\..*)?"),
    ("py:.*", rf"({'|'.join(sorted(sys.stdlib_module_names))})\..*"),
    ("py:class", r"(Path|PathLike|ArrayLike|NDArray|DTypeLike|Figure|SubFigure|Axes|DataFrame|Series|Env|Space)"),
    ("py:class", r"(typing\.)?(SupportsInt|SupportsFloat|SupportsIndex|Buffer)"),
    # Internals that public signatures name without documenting: the compiled objects behind the
    # Python wrappers (Helicopter.core, I2A.core) and the tuner's private cache of loop matrices.
    ("py:class", r"snaphover\._core\.(Helicopter|I2ACore)|snaphover\.tuning\.loop\._LoopMatrices"),
]

html_theme = "pydata_sphinx_theme"
# selfcheck.js marks each page with what the browser made of it (images loaded, equations
# typeset), which scripts/check_docs_browser.py reads from headless Chromium.
html_static_path = ["_static"]
html_js_files = ["selfcheck.js"]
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
    # MyST marks its pages tex2jax_ignore and its equations "math" (MathJax 3's way, which it
    # configures); MathJax 2 is told the same: typeset inside the math classes only.
    mathjax2_config = {"tex2jax": {"processClass": "tex2jax_process|mathjax_process|math|output_area",
                                   "ignoreClass": "tex2jax_ignore|mathjax_ignore|document",
                                   "processEscapes": True}}


def setup(app):  # type: ignore[no-untyped-def]
    app.connect("builder-inited", lambda app: apiref.write_pages(pathlib.Path(app.srcdir) / API_DIR))
    apiref.connect(app)
