"""Open every page of the built book offline in headless Chromium and check what a reader sees.

For each page: no JavaScript error (uncaught exceptions and console errors), no request to
anything outside the book (the book must work offline, from ``file://``), no broken image,
the maths typeset by MathJax, and no raw TeX left in the text outside code (``$…$``,
``\\(…\\)``, ``\\begin{…}``: a formula written outside math delimiters or printed by a code
cell as plain text)::

    python tools/check_book.py [book/_build/html]      # exit 1 if a page has a problem

``make book`` runs it after the build. Needs Chromium (Debian: ``apt-get install chromium``)
and playwright (in the test extra); without Chromium it says so and exits 0.
"""
from __future__ import annotations

import shutil
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
DEFAULT = REPO / "book" / "_build" / "html"
CHROMIUM_ARGS = ["--no-sandbox", "--disable-gpu", "--allow-file-access-from-files"]
#: How long raw TeX may stay on a page after its load event (widgets typeset late), ms.
RAW_TEX_GRACE_MS = 5000

# Text nodes outside code, scripts and typeset maths; raw TeX in them is a problem.
RAW_TEX_JS = r"""
() => {
  const root = document.querySelector('main') || document.body;
  const skip = 'pre, code, script, style, mjx-container, .MathJax, .math, textarea, .output_stderr, .highlight';
  const walker = document.createTreeWalker(root, NodeFilter.SHOW_TEXT);
  const found = [];
  const pat = /\$[^$\s][^$]{0,80}\$|\\\(|\\\[|\\begin\{|\\frac\{|\\omega\b|\\varepsilon\b/;
  for (let n = walker.nextNode(); n; n = walker.nextNode()) {
    if (n.parentElement && n.parentElement.closest(skip)) continue;
    const t = n.textContent;
    const m = t.match(pat);
    if (m) found.push(t.slice(Math.max(0, m.index - 30), m.index + 50).replace(/\s+/g, ' '));
    if (found.length >= 5) break;
  }
  return found;
}
"""
BROKEN_IMAGES_JS = """
() => Array.from(document.images)
        .filter(i => i.complete && i.naturalWidth === 0)
        .map(i => i.getAttribute('src'))
"""


def pages(root):
    root = Path(root)
    out = [root / "intro.html"]
    out += sorted((root / "modules").glob("*.html"))
    out += sorted((root / "lectures").rglob("*.html"))
    return [p for p in out if p.exists()]


def check_page(page, path):
    """Problems of one page (a list of strings)."""
    from playwright.sync_api import TimeoutError as PlaywrightTimeout
    errors, outside = [], []
    page.on("pageerror", lambda exc: errors.append(f"JavaScript error: {exc}"))
    page.on("console", lambda msg: errors.append(f"console error: {msg.text}")
            if msg.type == "error" else None)
    page.on("request", lambda req: outside.append(req.url)
            if not req.url.startswith(("file://", "data:", "blob:", "about:")) else None)
    page.goto(path.as_uri(), wait_until="load")
    typeset = page.evaluate(
        "() => window.MathJax && MathJax.startup && MathJax.startup.promise"
        " ? MathJax.startup.promise.then(() => true) : false")
    problems = list(errors)
    problems += [f"outside request: {u}" for u in outside]
    problems += [f"broken image: {src}" for src in page.evaluate(BROKEN_IMAGES_JS)]
    has_math = page.evaluate("() => document.querySelectorAll('.math, mjx-container').length")
    if has_math and not typeset:
        problems.append("maths on the page but MathJax did not load")
    raw = page.evaluate(RAW_TEX_JS)
    if raw:
        # Widgets render after the page's load event and typeset their labels then (HTMLMath
        # through MathJax); count only raw TeX that is still there once that has happened.
        try:
            page.wait_for_function(f"() => ({RAW_TEX_JS})().length === 0",
                                   timeout=RAW_TEX_GRACE_MS)
            raw = []
        except PlaywrightTimeout:
            raw = page.evaluate(RAW_TEX_JS)
    problems += [f"raw TeX: …{snippet}…" for snippet in raw]
    return problems


def main(argv):
    root = (Path(argv[0]) if argv else DEFAULT).resolve()
    if not (root / "intro.html").exists():
        print(f"check_book: no built book in {root} (run make book first)")
        return 1
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    if chromium is None:
        print("check_book: Chromium not found; the browser check of the book is skipped")
        return 0
    from playwright.sync_api import sync_playwright
    bad = 0
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=chromium, args=CHROMIUM_ARGS, headless=True)
        for path in pages(root):
            page = browser.new_page()
            try:
                problems = check_page(page, path)
            finally:
                page.close()
            rel = path.relative_to(root)
            if problems:
                bad += 1
                print(f"FAIL {rel}")
                for pr in problems[:8]:
                    print(f"     {pr}")
            else:
                print(f"ok   {rel}")
        browser.close()
    n = len(pages(root))
    print(f"check_book: {n - bad} of {n} pages clean")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
