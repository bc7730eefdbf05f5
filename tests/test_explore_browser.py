"""``lipsl explore`` in a real headless Chromium (Debian's ``chromium``, driven by Playwright).

Skips with one line when Chromium or Playwright is missing; ``.ci/run`` installs Chromium so
CI runs it. Set ``LIPSL_EXPLORE_SCREENSHOT=docs/explore.png`` to also write the README's
screenshot (it is always written to the test's temporary folder).
"""

import json
import os
import shutil
import threading
import urllib.request
from pathlib import Path

import pytest

from lipsl.cli._server import make_server

CHROMIUM = os.environ.get("LIPSL_CHROMIUM", "/usr/bin/chromium")
ARGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
]

if not (Path(CHROMIUM).exists() or shutil.which(CHROMIUM)):
    pytest.skip(f"no Chromium at {CHROMIUM} (apt-get install chromium)", allow_module_level=True)
sync_api = pytest.importorskip(
    "playwright.sync_api", reason="playwright is not installed (pip install playwright)"
)


@pytest.fixture(scope="module")
def server():
    srv = make_server("127.0.0.1", 0)
    threading.Thread(target=srv.serve_forever, daemon=True).start()
    yield srv
    srv.shutdown()
    srv.server_close()


@pytest.fixture(scope="module")
def browser():
    with sync_api.sync_playwright() as p:
        b = p.chromium.launch(executable_path=CHROMIUM, args=ARGS)
        yield b
        b.close()


def api(server, query):
    with urllib.request.urlopen(server.url + "api/predict?" + query, timeout=30) as r:
        return json.loads(r.read())


def paused_screenshot(page, ms, path):
    """Pause the animation at ``ms`` milliseconds and write a full-page screenshot."""
    page.click("#play")
    page.fill("#anim-time", str(ms))
    page.dispatch_event("#anim-time", "input")
    page.wait_for_timeout(200)
    page.screenshot(path=str(path), full_page=True)
    assert path.stat().st_size > 20_000
    return path


def open_page(browser, url):
    page = browser.new_page(viewport={"width": 1440, "height": 1000})
    problems = []
    page.on("console", lambda m: problems.append(m.text) if m.type == "error" else None)
    page.on("pageerror", lambda e: problems.append(str(e)))
    # a request the page itself aborts (a newer slider position superseded it) is no failure
    page.on(
        "requestfailed",
        lambda r: None if "ERR_ABORTED" in (r.failure or "") else problems.append(r.url),
    )
    page.goto(url)
    return page, problems


def wait_shown(page, query):
    page.wait_for_function("q => document.body.dataset.shownQuery === q", arg=query, timeout=20_000)


def test_moving_v0_updates_duration_and_position(server, browser, tmp_path):
    page, problems = open_page(browser, server.url)
    wait_shown(page, "")
    assert page.get_attribute("body", "data-state") == "ready"
    assert page.input_value("#num-v0") == "0.4"
    # every default lies inside its slider's range (standing height 1.75 m once sat on a 1 m end)
    ranges = page.eval_on_selector_all(
        'input[type="range"]',
        "els => els.map(e => [e.id, +e.min, +e.max,"
        " (document.getElementById(e.id.replace('ctl-', 'num-')) || {}).value])",
    )
    for ident, lo, hi, shown in ranges:
        if shown not in (None, ""):
            assert lo <= float(shown) <= hi, (ident, lo, hi, shown)
    # move the v0 slider as a user does with the keyboard: 15 steps of 0.01 m/s
    slider = page.locator("#ctl-v0")
    slider.focus()
    for _ in range(15):
        slider.press("ArrowRight")
    assert page.input_value("#num-v0") == "0.55"
    wait_shown(page, "v0=0.55")
    want = api(server, "v0=0.55")
    for element, key in (("#out-duration", "step_duration"), ("#out-position", "step_position")):
        assert float(page.get_attribute(element, "data-value")) == want[key]
        assert float(page.inner_text(element).replace("\u2212", "-")) == round(want[key], 4)
    assert page.inner_text("#out-duration") == f"{want['step_duration']:.4f}"
    # the state is in the URL, the command line and the JSON download follow it
    assert page.url.endswith("/?v0=0.55")
    assert page.inner_text("#command") == "lipsl predict --v0 0.55"
    assert page.get_attribute("#download", "href") == "/api/predict?v0=0.55"
    # the table shows predict's fields
    keys = page.eval_on_selector_all("#numbers tr", "rows => rows.map(r => r.dataset.key)")
    assert keys == [k for k in want if k != "inputs"]

    # the drawings are there: J(T) curve with its optimum, histories, baselines
    def count(selector):
        return page.locator(selector).count()

    assert count('#chart-cost circle[r="5"]') == 1  # the optimum on J(T)
    assert count('#chart-torque path[stroke="#9467bd"]') == 1  # torque history
    assert count('#chart-positions path[stroke-width="2"]') == 3  # pelvis, xi, swing foot
    assert count("#chart-baselines circle") == 5  # LIPSL and four baselines
    shot = paused_screenshot(page, 450, tmp_path / "explore.png")  # half-way
    target = os.environ.get("LIPSL_EXPLORE_SCREENSHOT")
    if target:
        shutil.copyfile(shot, target)
    assert problems == []
    page.close()


def test_link_reproduces_a_case_and_errors_are_shown(server, browser):
    query = "v0=1.0&max_step_length=0.45&max_steps=2"
    page, problems = open_page(browser, server.url + "?" + query)
    wait_shown(page, query)
    want = api(server, query)
    assert float(page.get_attribute("#out-position", "data-value")) == want["step_position"]
    assert "2 steps" in page.inner_text("#out-status")
    assert page.is_checked("#on-max_step_length")
    assert page.input_value("#num-max_steps") == "2"
    assert page.locator("#side-view text", has_text="step 2: +0.900 m").count() == 1
    assert problems == []
    # a bad value: the CLI's line in the banner, the last good drawing stays
    page.fill("#num-foot_mass", "90")
    page.dispatch_event("#num-foot_mass", "change")
    page.wait_for_function("document.body.dataset.state === 'error'", timeout=20_000)
    assert page.inner_text("#error") == "lipsl: error: --foot-mass must be below --body-mass"
    page.close()


def test_values_derived_from_height_and_mass_are_shown(server, browser):
    query = "body_height=1.9&body_mass=90"
    page, problems = open_page(browser, server.url + "?" + query)
    wait_shown(page, query)
    want = api(server, query)["inputs"]
    assert want["pelvis_height"] == round(0.530 * 1.9, 12)  # Winter 2009, independent of lipsl
    for key in ("pelvis_height", "foot_mass"):
        note = page.locator(f"#num-{key}").locator("xpath=ancestor::*[.//div[@class='note']][1]")
        text = note.locator("div.note").inner_text()
        assert text.startswith(f"used: {want[key]:g} = "), text
        assert want["derived"][key] in text
    assert problems == []
    page.close()


DIAGONAL = "v0=0.3&vy0=-0.25&swing_y0=-0.2&min_step_width=0.05"


def test_a_diagonal_push_is_shown_in_both_planes(server, browser, tmp_path):
    page, problems = open_page(browser, server.url + "?" + DIAGONAL)
    wait_shown(page, DIAGONAL)
    want = api(server, DIAGONAL)
    for element, key in (("#out-position", "step_position"), ("#out-position-y", "step_position_y"),
                         ("#out-duration", "step_duration")):  # fmt: skip
        assert float(page.get_attribute(element, "data-value")) == want[key], key
    # the lateral inputs come from the parser, in their own group
    assert page.input_value("#num-vy0") == "-0.25" and page.is_checked("#on-min_step_width")
    assert page.locator("fieldset legend", has_text="Sideways").count() == 1
    # the top view: the landing target with both coordinates, the side-rule band, baselines
    label = f"LIPSL ({want['step_position']:+.3f}, {want['step_position_y']:+.3f}) m"
    assert page.locator("#top-view text", has_text=label.replace("-", "\u2212")).count() == 1
    assert page.locator("#top-view text", has_text="may not land here").count() == 1
    assert page.locator("#top-view path.baseline-landing").count() == 4
    # J(T) with its two parts, the lateral torque and positions
    assert page.locator("#chart-cost text", has_text="J_x(T)").count() == 1
    assert page.locator("#chart-cost text", has_text="J_y(T)").count() == 1
    assert page.locator("#chart-torque text", has_text="\u03c4_y(t)").count() == 1
    assert page.is_visible("#card-lateral")
    assert page.locator('#chart-lateral path[stroke-width="2"]').count() == 3
    # the numbers table has the per-plane fields, the command line the lateral flags
    keys = page.eval_on_selector_all("#numbers tr", "rows => rows.map(r => r.dataset.key)")
    assert {"step_position_y", "cost_x", "cost_y", "step_width"} <= set(keys)
    assert page.inner_text("#command") == (
        "lipsl predict --v0 0.3 --vy0 -0.25 --swing-y0 -0.2 --min-step-width 0.05"
    )
    paused_screenshot(page, 600, tmp_path / "explore_diagonal.png")
    assert problems == []
    page.close()
