"""The viewer in a real browser: headless Chromium (Debian's, found by path) driven by Playwright.

One viewer (the Puma 560) and one browser serve the whole module. The browser
is never downloaded: it is ``/usr/bin/chromium`` (``apt-get install chromium``;
``.ci/run`` installs it when missing), started with a fresh user data dir and
without any of its own network traffic. Without the browser or the
``playwright`` package the tests are skipped with a message saying how to
install them; under ``CI=true`` they fail instead.

With ``KINEDYN_WRITE_FIGURES=1`` the wrist-singularity test writes the
screenshot shown in the README and docs/viewer.md to docs/figures/viewer-puma.png.
"""

import io
import os
import re
import shutil
import tempfile
import time
from pathlib import Path
from urllib.parse import urlparse

import numpy as np
import pytest

import kinedyn as kd

CHROMIUM = "/usr/bin/chromium"
ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
        "--disable-background-networking", "--disable-component-update", "--disable-sync"]
LOCAL = {"127.0.0.1", "localhost", "::1", "[::1]"}
FIGURE = Path(__file__).resolve().parent.parent / "docs" / "figures" / "viewer-puma.png"
HOW = ("the browser tests need Debian's chromium at /usr/bin/chromium (apt-get install chromium) and the"
       " playwright package (pip install -e \".[test]\"); no browser is ever downloaded")


def _need_browser():
    missing = []
    if not (os.path.isfile(CHROMIUM) and os.access(CHROMIUM, os.X_OK)):
        missing.append(CHROMIUM)
    try:
        import playwright.sync_api  # noqa: F401
    except ImportError:
        missing.append("the playwright package")
    if missing:
        message = f"missing {' and '.join(missing)}: {HOW}"
        if os.environ.get("CI") == "true":
            pytest.fail(message)
        pytest.skip(message)


class Page:
    """The viewer's page in the browser, with every request and console error it made."""

    def __init__(self, viewer, pw, profile):
        self.viewer = viewer
        self.outside, self.requests, self.errors = [], [], []
        self.context = pw.chromium.launch_persistent_context(
            profile, executable_path=CHROMIUM, args=ARGS, headless=True, viewport={"width": 1400, "height": 900})
        self.context.route("**/*", self._route)
        self.page = self.context.pages[0] if self.context.pages else self.context.new_page()
        self.page.on("console", lambda m: self.errors.append(m.text) if m.type == "error" else None)
        self.page.on("pageerror", lambda e: self.errors.append(f"page error: {e}"))
        self.page.on("websocket", lambda ws: self._seen(ws.url))
        self.page.goto(viewer.url)
        self.page.wait_for_selector(".kd-headline", timeout=60_000)

    def _seen(self, url: str) -> bool:
        self.requests.append(url)
        host = urlparse(url).hostname or ""
        if urlparse(url).scheme in ("http", "https", "ws", "wss") and host not in LOCAL:
            self.outside.append(url)
            return False
        return True

    def _route(self, route):
        if self._seen(route.request.url):
            route.continue_()
        else:
            route.abort()

    def texts(self, selector: str) -> list:
        return self.page.locator(selector).all_inner_texts()

    def slider_values(self) -> np.ndarray:
        return np.array([float(x.get_attribute("aria-valuenow")) for x in self.page.locator("[role=slider]").all()])

    def wait_for(self, predicate, timeout: float = 30.0):
        end = time.monotonic() + timeout
        while True:
            value = predicate()
            if value or time.monotonic() > end:
                return value
            time.sleep(0.1)


@pytest.fixture(scope="module")
def browser_page():
    """The Puma 560 at its nominal configuration, open in headless Chromium (closed at the end)."""
    _need_browser()
    from playwright.sync_api import sync_playwright

    viewer = kd.viz.view("puma560", q="nominal")
    profile = tempfile.mkdtemp(prefix="kinedyn-chromium-")
    pw = sync_playwright().start()
    try:
        page = Page(viewer, pw, profile)
        yield page
        page.context.close()
    finally:
        pw.stop()
        viewer.close()
        shutil.rmtree(profile, ignore_errors=True)


def _shown_singular_values(page) -> np.ndarray:
    return np.array([float(t) for t in page.texts(".kd-sv .kd-value")])


def _matches(shown, expected) -> bool:
    """The read-out shows each value to 4 significant digits."""
    return shown.shape == expected.shape and bool(np.all(np.abs(shown - expected) <= 6e-4 * np.abs(expected) + 1e-12))


def test_canvas_renders_the_arm(browser_page):
    """The 3-D canvas is drawn: its screenshot is not blank (many colours, real contrast)."""
    import matplotlib.image

    canvas = browser_page.page.locator("canvas").first
    img = matplotlib.image.imread(io.BytesIO(canvas.screenshot(timeout=60_000)), format="png")
    rgb = (img[..., :3] * 255).astype(np.uint8).reshape(-1, 3)
    assert rgb.std() > 10 and len(np.unique(rgb, axis=0)) > 100


def test_one_slider_per_joint_with_its_limits(browser_page):
    """Six sliders, labelled with the joint names, ranging over the joint limits in degrees."""
    page, puma = browser_page, kd.load("puma560")
    thumbs = page.page.locator("[role=slider]").all()
    assert len(thumbs) == puma.n
    for i, (thumb, name) in enumerate(zip(thumbs, puma.joint_names)):
        assert page.page.locator("label").filter(has_text=re.compile(f"^{i + 1} {re.escape(name)}$")).count() == 1
        lo, hi = float(thumb.get_attribute("aria-valuemin")), float(thumb.get_attribute("aria-valuemax"))
        assert np.allclose([lo, hi], np.degrees(puma.qlim[:, i]), atol=1e-6)
    assert np.allclose(np.radians(page.slider_values()), puma.configs["nominal"], atol=1e-3)


def test_dragging_a_slider_updates_the_singular_values(browser_page):
    """Drag joint 5's slider with the mouse: the read-out becomes kinedyn's singular values at the new q."""
    page, puma = browser_page, kd.load("puma560")
    before = page.slider_values()
    track = page.page.locator(".mantine-Slider-root").nth(4)
    box = track.bounding_box()
    thumb = page.page.locator("[role=slider]").nth(4).bounding_box()
    page.page.mouse.move(thumb["x"] + thumb["width"] / 2, thumb["y"] + thumb["height"] / 2)
    page.page.mouse.down()
    page.page.mouse.move(box["x"] + 0.8 * box["width"], box["y"] + box["height"] / 2, steps=8)
    page.page.mouse.up()
    moved = page.wait_for(lambda: page.slider_values()[4] != before[4])
    after = page.slider_values()
    assert moved and abs(after[4] - before[4]) > 5.0          # degrees
    assert np.allclose(np.delete(after, 4), np.delete(before, 4))

    def settled():
        q = np.radians(page.slider_values())
        return _matches(_shown_singular_values(page), puma.singularity(q).singular_values)

    assert page.wait_for(settled), (_shown_singular_values(page), page.slider_values())
    before_values = kd.load("puma560").singularity(np.radians(before)).singular_values
    assert not _matches(_shown_singular_values(page), before_values)   # the read-out did change


def test_wrist_singular_button_shows_the_wrist_singularity(browser_page):
    """The `wrist_singular` button: joint 5 at 0, sigma_6 = 0, the report says the wrist is singular."""
    page, puma = browser_page, kd.load("puma560")
    page.page.get_by_role("button", name="wrist_singular", exact=True).click()
    assert page.wait_for(lambda: "SINGULAR (wrist)" in page.texts(".kd-headline")[0])
    assert abs(page.slider_values()[4]) < 1e-9
    shown = _shown_singular_values(page)
    expected = puma.singularity("wrist_singular").singular_values
    assert _matches(shown[:5], expected[:5]) and shown[5] < 1e-12 * shown[0]
    words = " ".join(page.texts(".kd-explain"))
    assert re.search(r"Wrist \(orientation, joints 4-6\): singular", words) and "Arm (position, joints 1-3): regular" in words
    assert any("lost" in t and "wrist" in t for t in page.texts(".kd-lost"))
    if os.environ.get("KINEDYN_WRITE_FIGURES") == "1":
        _write_figure(page)


def _write_figure(page) -> None:
    """The page as the README shows it (the notice about software rendering closed), as a 128-colour PNG."""
    from PIL import Image

    from kinedyn._io import atomic_path

    for button in page.page.locator(".mantine-Notification-root button").all():
        button.click()
    puma = kd.load("puma560")
    centre = puma.singularity("wrist_singular").wrist_centre
    for client in page.viewer.server.get_clients().values():   # closer, on the wrist
        client.camera.look_at = tuple(centre - [0.25, 0.2, 0.1])
        client.camera.position = tuple(centre + [1.05, -1.15, 0.55])
    time.sleep(1.5)
    png = page.page.screenshot(timeout=60_000)
    with Image.open(io.BytesIO(png)) as im:
        small = im.convert("RGB").quantize(colors=256, method=Image.Quantize.FASTOCTREE, dither=Image.Dither.NONE)
    with atomic_path(FIGURE) as tmp:
        small.save(tmp, format="PNG", optimize=True)


def test_page_stays_on_this_machine_and_logs_no_error(browser_page):
    """Every request went to localhost (none was let out), and the console logged no error."""
    page = browser_page
    assert page.requests and page.outside == [], page.outside
    assert page.errors == [], page.errors
    assert page.viewer.session.worker.errors == []


def test_without_a_browser_the_tests_skip_or_fail_under_ci(monkeypatch):
    """No chromium: a skip that says how to install it; with CI=true a failure instead."""
    import test_view_browser as me

    monkeypatch.setattr(me, "CHROMIUM", "/nonexistent/chromium")
    monkeypatch.delenv("CI", raising=False)
    with pytest.raises(pytest.skip.Exception, match="apt-get install chromium"):
        me._need_browser()
    monkeypatch.setenv("CI", "true")
    with pytest.raises(pytest.fail.Exception, match="apt-get install chromium"):
        me._need_browser()
