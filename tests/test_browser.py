"""A real browser: JupyterLab serves lecture 02, headless Chromium runs it and moves a slider,
and opens its live-lecture path as RISE slides (``/rise/<path>``).

The test starts its own JupyterLab (``python -m jupyterlab``) on a free port of 127.0.0.1
with a random token, ``root_dir`` = ``lectures/``, and every Jupyter/IPython/matplotlib
directory in a temporary folder (the kernel spec and the ipywidgets lab extension are still
found in the venv's ``share/jupyter``, which is on Jupyter's path through ``sys.prefix``).
Chromium (Debian's, driven by Playwright's Python API; never ``playwright install``) opens the
notebook, runs all cells, presses ArrowRight on the first slider and waits for the figure in
the first ``Output`` widget to be redrawn. A second test checks that the server refuses
requests without the token.

Skipped when Chromium or playwright is missing, unless ``NVLIB_REQUIRE_BROWSER=1`` (CI), which
turns the skip into a failure. ``NVLIB_LECTURES_DIR`` points the server at another folder laid
out like ``lectures/``.
"""

from __future__ import annotations

import contextlib
import http.client
import json
import os
import secrets
import shutil
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

pytestmark = pytest.mark.browser

REPO = Path(__file__).resolve().parents[1]
LECTURES = Path(os.environ.get("NVLIB_LECTURES_DIR", REPO / "lectures")).resolve()
# The notebook under test, relative to LECTURES, and what it must contain: a slider whose
# change redraws a matplotlib figure shown as a PNG inside an ipywidgets Output widget.
NOTEBOOK = "m1-introduction/l02-linear-systems-review.ipynb"

SERVER_START_TIMEOUT = 60  # s
KERNEL_IDLE_TIMEOUT = 90  # s
RUN_ALL_TIMEOUT = 240  # s
REDRAW_TIMEOUT = 30  # s
CHROMIUM_ARGS = [
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
    "--disable-quic",
]
# JupyterLab user settings for the throwaway profile: never autosave (the executed notebook
# must not be written back into lectures/), keep every cell in the DOM (no windowing, so
# selectors find widgets below the fold), no news/update checks.
LAB_SETTINGS = {
    "@jupyterlab/docmanager-extension/plugin.jupyterlab-settings": {"autosave": False},
    "@jupyterlab/notebook-extension/tracker.jupyterlab-settings": {"windowingMode": "none"},
    "@jupyterlab/apputils-extension/notification.jupyterlab-settings": {
        "fetchNews": "false",
        "checkForUpdates": False,
    },
}


def _unavailable(reason: str):
    if os.environ.get("NVLIB_REQUIRE_BROWSER") == "1":
        pytest.fail(f"{reason} (NVLIB_REQUIRE_BROWSER=1, so this is a failure, not a skip)")
    pytest.skip(reason)


def _chromium() -> str:
    path = shutil.which("chromium")
    if not path:
        _unavailable("Chromium not found on PATH (Debian: apt-get install chromium chromium-driver)")
    try:
        import playwright.sync_api  # noqa: F401
    except ImportError:
        _unavailable("the Python package playwright is not installed (pip install -e '.[test]')")
    return path


def _free_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _request(port: int, method: str, path: str, token: str | None = None):
    """One HTTP request to the server, redirects not followed: (status, headers, body)."""
    conn = http.client.HTTPConnection("127.0.0.1", port, timeout=10)
    try:
        headers = {"Authorization": f"token {token}"} if token else {}
        conn.request(method, path, headers=headers)
        resp = conn.getresponse()
        return resp.status, dict(resp.getheaders()), resp.read()
    finally:
        conn.close()


class LabServer:
    def __init__(self, root: Path, tmp: Path):
        self.root = root
        self.port = _free_port()
        self.token = secrets.token_hex(24)
        self.log_path = tmp / "jupyterlab.log"
        env = {k: v for k, v in os.environ.items() if not k.startswith(("JUPYTER", "JPY_"))}
        env.pop("MPLBACKEND", None)  # figures must use the inline backend, as for a student
        for var, sub in [
            ("JUPYTER_RUNTIME_DIR", "runtime"),
            ("JUPYTER_DATA_DIR", "data"),
            ("JUPYTER_CONFIG_DIR", "config"),
            ("IPYTHONDIR", "ipython"),
            ("MPLCONFIGDIR", "matplotlib"),
        ]:
            env[var] = str(tmp / sub)
            (tmp / sub).mkdir(parents=True, exist_ok=True)
        settings = tmp / "config" / "lab" / "user-settings"
        for rel, value in LAB_SETTINGS.items():
            f = settings / rel
            f.parent.mkdir(parents=True, exist_ok=True)
            f.write_text(json.dumps(value))
        cmd = [
            sys.executable, "-m", "jupyterlab",
            "--no-browser",
            "--ServerApp.ip=127.0.0.1",
            f"--ServerApp.port={self.port}",
            "--ServerApp.port_retries=0",
            f"--ServerApp.token={self.token}",
            f"--ServerApp.root_dir={root}",
            # Lab checkpoints every notebook it opens: keep those out of lectures/ too.
            f"--FileCheckpoints.checkpoint_dir={tmp / 'checkpoints'}",
        ]
        if os.geteuid() == 0:
            cmd.append("--allow-root")
        self._log = open(self.log_path, "wb")
        self.proc = subprocess.Popen(
            cmd, env=env, cwd=root, stdin=subprocess.DEVNULL,
            stdout=self._log, stderr=subprocess.STDOUT,
        )
        self.pid = self.proc.pid  # the server's own PID: stop() signals exactly this process

    @property
    def base(self) -> str:
        return f"http://127.0.0.1:{self.port}"

    def log_tail(self, n: int = 40) -> str:
        try:
            lines = self.log_path.read_text(errors="replace").splitlines()
        except OSError:
            return ""
        return "\n".join(lines[-n:])

    def wait_ready(self) -> None:
        deadline = time.monotonic() + SERVER_START_TIMEOUT
        while time.monotonic() < deadline:
            if self.proc.poll() is not None:
                pytest.fail(f"JupyterLab exited with code {self.proc.returncode}:\n{self.log_tail()}")
            try:
                status, _, _ = _request(self.port, "GET", "/api/status", self.token)
                if status == 200:
                    return
            except OSError:
                pass
            time.sleep(0.3)
        pytest.fail(f"JupyterLab not ready after {SERVER_START_TIMEOUT} s:\n{self.log_tail()}")

    def stop(self) -> None:
        if self.proc.poll() is None:
            # Shut the kernels down first, so that none outlives the server.
            try:
                status, _, body = _request(self.port, "GET", "/api/kernels", self.token)
                if status == 200:
                    for k in json.loads(body):
                        _request(self.port, "DELETE", f"/api/kernels/{k['id']}", self.token)
            except (OSError, ValueError):
                pass
            os.kill(self.pid, signal.SIGTERM)
            try:
                self.proc.wait(timeout=15)
            except subprocess.TimeoutExpired:
                os.kill(self.pid, signal.SIGKILL)
                self.proc.wait(timeout=5)
        self._log.close()


@pytest.fixture(scope="module")
def chromium() -> str:
    return _chromium()


@pytest.fixture(scope="module")
def lab(tmp_path_factory) -> LabServer:
    if not (LECTURES / NOTEBOOK).is_file():
        pytest.fail(f"the notebook under test does not exist: {LECTURES / NOTEBOOK}")
    server = LabServer(LECTURES, tmp_path_factory.mktemp("jupyterlab"))
    try:
        server.wait_ready()
        yield server
    finally:
        server.stop()


@contextlib.contextmanager
def _browser_page(chromium: str, server: LabServer, shot: Path, timeout_ms: int | None = None):
    """A headless Chromium page (1400 x 1000); on any failure inside the block, a full-page
    screenshot at ``shot`` and the tail of the server's log are printed, then it re-raises."""
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=chromium, args=CHROMIUM_ARGS, headless=True)
        try:
            page = browser.new_context(viewport={"width": 1400, "height": 1000}).new_page()
            if timeout_ms is not None:
                page.set_default_timeout(timeout_ms)
            try:
                yield page
            except BaseException:
                page.screenshot(path=str(shot), full_page=True)
                print(f"screenshot of the failure: {shot}\nserver log:\n{server.log_tail()}")
                raise
        finally:
            browser.close()


def test_server_requires_token(lab: LabServer):
    status, _, _ = _request(lab.port, "GET", "/api/contents", lab.token)
    assert status == 200, f"GET /api/contents with the token gave {status}"

    status, _, _ = _request(lab.port, "GET", "/api/contents")
    assert status == 403, f"GET /api/contents without a token gave {status}, expected 403"

    status, _, _ = _request(lab.port, "GET", "/api/contents", "not-the-token")
    assert status == 403, f"GET /api/contents with a wrong token gave {status}, expected 403"

    status, headers, body = _request(lab.port, "GET", "/lab")
    location = headers.get("Location", "")
    assert status in (302, 303, 403), (
        f"GET /lab without a token gave {status}; expected a redirect to the login page or 403"
    )
    if status in (302, 303):
        assert "/login" in location, f"GET /lab redirected to {location!r}, not to /login"
    assert lab.token.encode() not in body


def test_slider_redraws_figure(chromium: str, lab: LabServer, tmp_path: Path):
    url = f"{lab.base}/lab/tree/{NOTEBOOK}?reset&token={lab.token}"
    with _browser_page(chromium, lab, tmp_path / "failure.png", timeout_ms=60_000) as page:
        _run_notebook_and_move_slider(page, url, lab)


# Run All is over when no prompt shows "[*]", at least one shows a count, the kernel is idle.
_EXECUTION_DONE = """() => {
  const ind = document.querySelector(".jp-Notebook-ExecutionIndicator");
  if (!ind || ind.getAttribute("data-status") !== "idle") return false;
  const prompts = [...document.querySelectorAll(".jp-CodeCell .jp-InputPrompt")]
    .map(e => e.textContent);
  return !prompts.some(t => t.includes("*")) && prompts.some(t => /\\[\\d+\\]/.test(t));
}"""
_EXECUTION_STARTED = """() => [...document.querySelectorAll(".jp-CodeCell .jp-InputPrompt")]
  .some(e => /\\[(\\*|\\d+)\\]/.test(e.textContent))"""
_SRC_CHANGED = """([sel, old]) => {
  const img = document.querySelector(sel);
  const src = img && img.getAttribute("src");
  return !!src && src !== old;
}"""
# JupyterLab renders a cell's exception as stderr text with a traceback.
_ERRORS = """() => [...document.querySelectorAll(
  ".jp-OutputArea-output[data-mime-type='application/vnd.jupyter.stderr']")]
  .map(e => e.textContent).filter(t => t.includes("Traceback (most recent call last)"))
  .map(t => t.slice(0, 2000))"""


def _wait_kernel_ready(page, lab: LabServer) -> None:
    """Wait until the notebook's kernel is really up and connected to this page.

    Lab shows the execution indicator as 'idle' for a moment before any kernel exists
    ("No Kernel | Initializing"); a Run All sent then is lost. So also ask the server for a
    kernel that is idle and has a websocket connection.
    """
    deadline = time.monotonic() + KERNEL_IDLE_TIMEOUT
    page.wait_for_selector(
        ".jp-Notebook-ExecutionIndicator[data-status='idle']", timeout=KERNEL_IDLE_TIMEOUT * 1000
    )
    while time.monotonic() < deadline:
        status, _, body = _request(lab.port, "GET", "/api/kernels", lab.token)
        kernels = json.loads(body) if status == 200 else []
        ready = any(k.get("execution_state") == "idle" and k.get("connections", 0) >= 1
                    for k in kernels)
        if ready and page.locator(
                ".jp-Notebook-ExecutionIndicator[data-status='idle']").count():
            return
        page.wait_for_timeout(250)
    pytest.fail(f"the kernel of {NOTEBOOK} was not idle and connected after "
                f"{KERNEL_IDLE_TIMEOUT} s:\n{lab.log_tail()}")


def _run_all(page) -> None:
    """Run ▸ Run All Cells; retried once if no cell starts."""
    for attempt in range(2):
        page.click(".lm-MenuBar-itemLabel:text-is('Run')")
        page.click(".lm-Menu-item[data-command='runmenu:run-all']")
        try:
            page.wait_for_function(_EXECUTION_STARTED, timeout=15_000, polling=200)
            return
        except Exception:
            if attempt:
                raise
            page.keyboard.press("Escape")


def _run_notebook_and_move_slider(page, url: str, lab: LabServer) -> None:
    page.goto(url)
    _wait_kernel_ready(page, lab)
    _run_all(page)
    page.wait_for_function(_EXECUTION_DONE, timeout=RUN_ALL_TIMEOUT * 1000, polling=500)
    errors = page.evaluate(_ERRORS)
    assert not errors, f"{NOTEBOOK} raised while running all cells:\n" + "\n---\n".join(errors)

    slider = page.locator(".widget-slider").first
    slider.wait_for(state="visible", timeout=30_000)
    img_sel = ".widget-output img"
    page.wait_for_selector(img_sel, state="attached", timeout=30_000)
    before = page.locator(img_sel).first.get_attribute("src")
    assert before, "the first Output widget's <img> has no src"
    readout = page.locator(".widget-slider .widget-readout").first
    value_before = readout.text_content() if readout.count() else None

    handle = page.locator(".widget-slider .noUi-handle").first
    handle.scroll_into_view_if_needed()
    handle.focus()
    for _ in range(3):
        page.keyboard.press("ArrowRight")
    page.wait_for_timeout(300)
    if value_before is not None and readout.text_content() == value_before:
        # The slider was already at its maximum: move it the other way.
        for _ in range(3):
            page.keyboard.press("ArrowLeft")

    from playwright.sync_api import TimeoutError as PlaywrightTimeout

    try:
        page.wait_for_function(_SRC_CHANGED, arg=[img_sel, before], timeout=REDRAW_TIMEOUT * 1000)
    except PlaywrightTimeout:
        pytest.fail(f"moving the first slider of {NOTEBOOK} did not redraw the figure of the "
                    f"first Output widget within {REDRAW_TIMEOUT} s")
    after = page.locator(img_sel).first.get_attribute("src")
    assert after and after != before, "moving the slider did not redraw the figure"


# ---------------------------------------------------------------------------------------------
# The module dashboards (tools/make_dashboards.py, `make dashboards`): Voila as an extension of
# the same token-protected server renders a dashboard without code; a slider redraws.

DASHBOARDS = REPO / "dashboards"
DASHBOARD = "m1-introduction.ipynb"
DASHBOARD_LOAD_TIMEOUT = 240  # s: Voila runs the whole notebook before the page is complete


@pytest.fixture(scope="module")
def dashboard_server(tmp_path_factory) -> LabServer:
    if not (DASHBOARDS / DASHBOARD).is_file():
        pytest.fail(f"the dashboard under test does not exist: {DASHBOARDS / DASHBOARD} "
                    "(python tools/make_dashboards.py)")
    server = LabServer(DASHBOARDS, tmp_path_factory.mktemp("voila"))
    try:
        server.wait_ready()
        yield server
    finally:
        server.stop()


def test_dashboard_requires_token(dashboard_server: LabServer):
    status, headers, _ = _request(dashboard_server.port, "GET", f"/voila/render/{DASHBOARD}")
    assert status in (302, 403), status
    if status == 302:
        assert "login" in headers.get("Location", "")
    status, _, body = _request(dashboard_server.port, "GET", f"/voila/render/{DASHBOARD}",
                               dashboard_server.token)
    assert status == 200 and b"voila" in body.lower()


def test_dashboard_slider_redraws_without_code(chromium: str, dashboard_server: LabServer,
                                               tmp_path: Path):
    srv = dashboard_server
    url = f"{srv.base}/voila/render/{DASHBOARD}?token={srv.token}"
    with _browser_page(chromium, srv, tmp_path / "dashboard-failure.png") as page:
        page_errors = []
        page.on("pageerror", lambda e: page_errors.append(str(e)))
        page.goto(url, timeout=DASHBOARD_LOAD_TIMEOUT * 1000)
        page.wait_for_selector(".widget-slider", timeout=DASHBOARD_LOAD_TIMEOUT * 1000)
        img_sel = ".widget-output img"
        page.wait_for_selector(img_sel, state="attached", timeout=60_000)
        # no code on the page, no error output, every explorer drawn
        text = page.inner_text("body")
        assert "nv.widgets." not in text and "import nvlib" not in text, "code shows"
        errors = page.evaluate(_ERRORS)
        assert not errors, "the dashboard raised:\n" + "\n---\n".join(errors)
        n_explorers = json.loads((DASHBOARDS / DASHBOARD).read_text())["cells"]
        n_widgets = sum("widget()" in "".join(c["source"]) for c in n_explorers)
        page.wait_for_function(f"() => document.querySelectorAll('{img_sel}').length >= {n_widgets}",
                               timeout=60_000)
        before = page.locator(img_sel).first.get_attribute("src")
        handle = page.locator(".widget-slider .noUi-handle").first
        handle.scroll_into_view_if_needed()
        handle.focus()
        for _ in range(3):
            page.keyboard.press("ArrowRight")
        page.wait_for_function(_SRC_CHANGED, arg=[img_sel, before],
                               timeout=REDRAW_TIMEOUT * 1000)
        assert not page_errors, page_errors


# ---------------------------------------------------------------------------------------------
# The live-lecture path: the same server opens the lecture as RISE slides (jupyterlab-rise's
# /rise/<path> page); every slide of the path is a top-level reveal.js section, skipped cells
# (the checks) are not shown, and ArrowRight moves to the next slide.
_SLIDES = """() => {
  const top = [...document.querySelectorAll('.reveal .slides > section')];
  const present = document.querySelector('.reveal .slides > section.present');
  return {n: top.length, at: top.indexOf(present)};
}"""


def test_slide_path_opens_as_slides(chromium: str, lab: LabServer, tmp_path: Path):
    import nbformat

    nb = nbformat.read(LECTURES / NOTEBOOK, as_version=4)
    types = [c.get("metadata", {}).get("slideshow", {}).get("slide_type") for c in nb.cells]
    n_slides = types.count("slide")
    skipped = next(c for c, t in zip(nb.cells, types)
                   if t == "skip" and c.cell_type == "code" and "assert" in c.source)
    marker = next(line.strip() for line in skipped.source.splitlines()
                  if line.strip().startswith("assert"))
    url = f"{lab.base}/rise/{NOTEBOOK}?token={lab.token}"
    with _browser_page(chromium, lab, tmp_path / "slides-failure.png") as page:
        errors = []
        page.on("pageerror", lambda exc: errors.append(str(exc)))
        page.goto(url)
        page.wait_for_function(f"() => ({_SLIDES})().n >= {n_slides}", timeout=90_000)
        first = page.evaluate(_SLIDES)
        assert first["n"] == n_slides, f"{first['n']} slides, the path has {n_slides}"
        page.locator(".reveal").first.click()
        page.keyboard.press("ArrowRight")
        page.wait_for_function(f"() => ({_SLIDES})().at > {first['at']}", timeout=15_000)
        shown = page.evaluate(
            "() => [...document.querySelectorAll('.reveal .slides section')]"
            ".filter(s => getComputedStyle(s).display !== 'none')"
            ".map(s => s.innerText).join('\\n')")
        assert marker not in shown, f"a skipped check is on the slides: {marker!r}"
        assert not errors, f"JavaScript errors on the slides: {errors[:3]}"
