"""Looks at the built docs in a real browser (headless Chromium) and fails on what a reader would see broken.

For each page checked (the home page, the model page and one API page by default):

* the equations rendered: MathJax typeset the page (``selfcheck.js`` marks it) and no raw TeX
  is left in the DOM after the scripts ran (``\\(``, ``\\[`` or ``$$`` outside a MathJax script);
* the images loaded: no ``<img>`` the browser could not load (``selfcheck.js`` counts them);
* the navigation links resolve: every link to a page of the site points at a file that exists,
  and its ``#fragment`` at an element of that page;

and saves a screenshot of each page under ``docs/_build/screenshots/``.

Usage: python3 scripts/check_docs_browser.py [--html docs/_build/html] [--pages index.html ...]
Needs Debian's ``chromium`` and a site built by ``python -m sphinx -b html docs docs/_build/html``.
"""
from __future__ import annotations

import argparse
import html.parser
import pathlib
import re
import shutil
import subprocess
import sys
import urllib.parse
from typing import Dict, List, Optional, Set, Tuple

ROOT = pathlib.Path(__file__).resolve().parents[1]
DEFAULT_PAGES = ("index.html", "model.html", "api/snaphover.html")
# Time the page's scripts get to run (MathJax typesets the model page in about a second).
VIRTUAL_TIME_MS = 30000
RAW_TEX = re.compile(r"\\\(|\\\[|\$\$")


class _Page(html.parser.HTMLParser):
    """The parts of a DOM dump the checks read: root attributes, links, ids and the text
    outside MathJax's own script elements."""

    def __init__(self) -> None:
        super().__init__(convert_charrefs=True)
        self.root_attrs: Dict[str, str] = {}
        self.links: List[str] = []
        self.ids: Set[str] = set()
        self.text: List[str] = []
        self._skip = 0  # inside <script> or <style>

    def handle_starttag(self, tag: str, attrs: List[Tuple[str, Optional[str]]]) -> None:
        a = {k: v or "" for k, v in attrs}
        if tag == "html":
            self.root_attrs = a
        if "id" in a:
            self.ids.add(a["id"])
        if tag == "a" and "href" in a:
            self.links.append(a["href"])
        if tag in ("script", "style"):
            self._skip += 1

    def handle_endtag(self, tag: str) -> None:
        if tag in ("script", "style") and self._skip:
            self._skip -= 1

    def handle_data(self, data: str) -> None:
        if not self._skip:
            self.text.append(data)


def _chromium() -> str:
    for name in ("chromium", "chromium-browser", "google-chrome"):
        path = shutil.which(name)
        if path:
            return path
    sys.exit("check_docs_browser: no chromium found (apt-get install chromium)")


def _browser(chromium: str, *args: str) -> subprocess.CompletedProcess[str]:
    # --no-sandbox: CI runs as root, where Chromium's sandbox refuses to start.
    command = [chromium, "--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars",
               "--allow-file-access-from-files", f"--virtual-time-budget={VIRTUAL_TIME_MS}", *args]
    return subprocess.run(command, capture_output=True, text=True, timeout=180, check=False)


def _parse(path: pathlib.Path, cache: Dict[pathlib.Path, _Page]) -> _Page:
    if path not in cache:
        page = _Page()
        page.feed(path.read_text(encoding="utf-8", errors="replace"))
        cache[path] = page
    return cache[path]


def check_page(chromium: str, html_root: pathlib.Path, name: str, shots: pathlib.Path,
               files: Dict[pathlib.Path, _Page]) -> List[str]:
    """The problems a reader would meet on page ``name`` (empty if none)."""
    path = html_root / name
    if not path.is_file():
        return [f"{name}: not built ({path} missing)"]
    url = path.as_uri()
    dump = _browser(chromium, "--dump-dom", url)
    if dump.returncode != 0 or "<html" not in dump.stdout:
        return [f"{name}: chromium failed ({dump.returncode}): {dump.stderr.strip()[-500:]}"]
    page = _Page()
    page.feed(dump.stdout)
    problems: List[str] = []

    marks = page.root_attrs
    if "data-broken-images" not in marks:
        problems.append(f"{name}: selfcheck.js did not run (no data-broken-images on <html>)")
    elif marks["data-broken-images"] != "0":
        problems.append(f"{name}: {marks['data-broken-images']} of {marks.get('data-images')} images did not load")
    text = "".join(page.text)
    has_math = 'class="math' in path.read_text(encoding="utf-8", errors="replace")
    if has_math and marks.get("data-mathjax") != "done":
        problems.append(f"{name}: MathJax did not finish typesetting (data-mathjax={marks.get('data-mathjax')!r})")
    raw = RAW_TEX.findall(text)
    if raw:
        where = RAW_TEX.search(text)
        context = text[max(0, where.start() - 60):where.start() + 60] if where else ""
        problems.append(f"{name}: {len(raw)} pieces of raw TeX left after the scripts ran, e.g. {context!r}")

    for href in page.links:
        target = urllib.parse.urlsplit(href)
        if target.scheme and target.scheme != "file":
            continue  # an external link: not followed (the site must work offline)
        if not target.path and not target.fragment:
            continue
        file = path if not target.path else (path.parent / urllib.parse.unquote(target.path)).resolve()
        if file.is_dir():
            file = file / "index.html"
        if not file.is_file():
            problems.append(f"{name}: link {href!r} points at a missing file")
            continue
        if target.fragment and file.suffix == ".html":
            ids = page.ids if file == path else _parse(file, files).ids
            if urllib.parse.unquote(target.fragment) not in ids:
                problems.append(f"{name}: link {href!r}: no element #{target.fragment} in {file.name}")

    shot = shots / (name.replace("/", "_").removesuffix(".html") + ".png")
    result = _browser(chromium, f"--screenshot={shot}", "--window-size=1280,1600", url)
    if result.returncode != 0 or not shot.is_file():
        problems.append(f"{name}: no screenshot ({result.stderr.strip()[-300:]})")
    print(f"{name}: {len(page.links)} links, images {marks.get('data-images', '?')} "
          f"(broken {marks.get('data-broken-images', '?')}), mathjax {marks.get('data-mathjax', '?')}, "
          f"screenshot {shot.relative_to(ROOT) if shot.is_relative_to(ROOT) else shot}")
    return problems


def main(argv: Optional[List[str]] = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--html", type=pathlib.Path, default=ROOT / "docs/_build/html",
                        help="the built site (default: docs/_build/html)")
    parser.add_argument("--pages", nargs="+", default=list(DEFAULT_PAGES),
                        help=f"pages to check, relative to the site (default: {' '.join(DEFAULT_PAGES)})")
    parser.add_argument("--screenshots", type=pathlib.Path, default=ROOT / "docs/_build/screenshots",
                        help="where the screenshots go (default: docs/_build/screenshots)")
    args = parser.parse_args(argv)
    chromium = _chromium()
    args.screenshots.mkdir(parents=True, exist_ok=True)
    files: Dict[pathlib.Path, _Page] = {}
    problems = [p for name in args.pages
                for p in check_page(chromium, args.html.resolve(), name, args.screenshots, files)]
    for problem in problems:
        print("FAIL", problem, file=sys.stderr)
    if not problems:
        print(f"docs look right in Chromium: {len(args.pages)} pages")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
