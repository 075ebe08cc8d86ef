"""The explorer in a real browser: headless Chromium driven over WebDriver (Selenium).

The server is the real binary (`jaggies explore --port 0`, on an ephemeral loopback port); the
pointer events are real (WebDriver actions, dispatched by the browser as a user's would be). Each
check compares the page with an independent source: the command line's `jaggies discrepancy` of
the set the page exports, exact rational arithmetic here for the witness's dual vertex and its
level, the server's job count for Stop, and the command line's message for a bad import.

Screenshots of each view go to `target/explorer-screenshots/`; the drag's round trips to
`target/explorer-screenshots/round-trips.json` (and are printed).

Run: `python -m pytest crates/explorer/browser` with JAGGIES_CLI naming the binary (default
`target/debug/jaggies`), CHROMIUM and CHROMEDRIVER naming the browser and its driver (default
Debian's `/usr/bin/chromium` and `/usr/bin/chromedriver`).
"""

from __future__ import annotations

import json
import os
import statistics
import subprocess
import time
import urllib.request
from fractions import Fraction
from pathlib import Path

import pytest
from selenium import webdriver
from selenium.webdriver.chrome.service import Service
from selenium.webdriver.common.action_chains import ActionChains
from selenium.webdriver.common.by import By
from selenium.webdriver.support.ui import Select

ROOT = Path(__file__).resolve().parents[3]
CLI = os.environ.get("JAGGIES_CLI", str(ROOT / "target" / "debug" / "jaggies"))
SHOTS = ROOT / "target" / "explorer-screenshots"
HIGHLIGHT = (228, 0, 43)  # the page's witness colour


# ------------------------------------------------------------------ fixtures


@pytest.fixture(scope="module")
def server():
    process = subprocess.Popen([CLI, "explore", "--port", "0"], stdout=subprocess.PIPE, text=True)
    line = process.stdout.readline()
    assert line.startswith("jaggies explorer: http://127.0.0.1:"), line
    yield line.split(": ", 1)[1].strip()
    process.terminate()
    process.wait(timeout=10)


@pytest.fixture(scope="module")
def browser():
    options = webdriver.ChromeOptions()
    options.binary_location = os.environ.get("CHROMIUM", "/usr/bin/chromium")
    for argument in ["--headless=new", "--window-size=1600,1100", "--no-sandbox", "--disable-gpu",
                     "--disable-dev-shm-usage", "--force-device-scale-factor=1"]:
        options.add_argument(argument)
    service = Service(executable_path=os.environ.get("CHROMEDRIVER", "/usr/bin/chromedriver"))
    driver = webdriver.Chrome(options=options, service=service)
    driver.set_script_timeout(30)
    yield driver
    driver.quit()


@pytest.fixture(scope="module")
def page(server, browser):
    SHOTS.mkdir(parents=True, exist_ok=True)
    browser.get(server)
    wait_idle(browser)
    return browser


# ------------------------------------------------------------------ helpers


def wait_for(predicate, what, timeout=20.0):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        value = predicate()
        if value:
            return value
        time.sleep(0.02)
    raise AssertionError(f"timed out waiting for {what}")


def wait_idle(driver):
    wait_for(lambda: driver.execute_script("return window.explorer && window.explorer.idle()"), "the page to settle")


def api(server, path, body=None):
    data = None if body is None else json.dumps(body).encode()
    request = urllib.request.Request(server.rstrip("/") + path, data=data, headers={"content-type": "application/json"})
    with urllib.request.urlopen(request, timeout=30) as response:
        return json.load(response)


def cli_discrepancy(text, tmp_path, name="exported.txt"):
    path = tmp_path / name
    path.write_text(text)
    result = subprocess.run([CLI, "discrepancy", "--json", str(path)], capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    return json.loads(result.stdout)


def exported(driver):
    driver.find_element(By.ID, "export").click()
    text = driver.find_element(By.ID, "export-text").get_attribute("value")
    driver.find_element(By.ID, "export-close").click()
    return text


def parse_points(text):
    return [tuple(float(v) for v in line.split()) for line in text.splitlines() if line and not line.startswith("#")]


def drag(driver, index, dx, dy, steps=30):
    """Drags sample `index` by (dx, dy) canvas pixels in `steps` real pointer moves."""
    canvas = driver.find_element(By.ID, "pixel")
    x, y = driver.execute_script(
        "const p = explorer.state.points[arguments[0]]; return explorer.toPixelScreen(p[0], p[1]);", index)
    # WebDriver offsets are from the element's centre; the canvas is 480 × 480 inside a 1 px border.
    offset_x, offset_y = x - 240, y - 240
    actions = ActionChains(driver, duration=0)
    actions.move_to_element_with_offset(canvas, round(offset_x), round(offset_y)).click_and_hold()
    done_x = done_y = 0
    for k in range(1, steps + 1):
        # Whole pixels that add up to (dx, dy).
        step_x, step_y = round(dx * k / steps) - done_x, round(dy * k / steps) - done_y
        done_x, done_y = done_x + step_x, done_y + step_y
        actions.move_by_offset(step_x, step_y).pause(0.016)  # about 60 moves a second
    actions.release().perform()


def shown_value(driver):
    """The value shown, and the exact value the page holds (shown whole, or cut with its whole in the title)."""
    exact = driver.find_element(By.ID, "d-exact")
    assert exact.get_attribute("title") == "exact " + exact.get_attribute("data-exact")
    return driver.find_element(By.ID, "d-value").text, exact.get_attribute("title")


def generate(driver, kind, n, seed):
    Select(driver.find_element(By.ID, "kind")).select_by_value(kind)
    for field, value in (("n", n), ("seed", seed)):
        element = driver.find_element(By.ID, field)
        element.clear()
        element.send_keys(str(value))
    driver.find_element(By.ID, "generate").click()
    wait_for(lambda: driver.execute_script("return explorer.state.points.length") == n, f"{n} points")
    wait_idle(driver)


def dual_vertex(a, b):
    """The crossing of the dual lines of a and b (p* : y = px·x − py), exactly."""
    (ax, ay), (bx, by) = [(Fraction(x), Fraction(y)) for x, y in (a, b)]
    x = (ay - by) / (ax - bx)
    return x, ax * x - ay


# ------------------------------------------------------------------ the checks, in order


def test_a_drag_at_64_points_shows_the_command_lines_value(page, server, tmp_path):
    generate(page, "jittered", 64, 7)
    before = parse_points(exported(page))
    page.execute_script("explorer.stats.roundTrips.length = 0")
    drag(page, 10, 37, -23)
    wait_idle(page)
    text = exported(page)
    after = parse_points(text)
    assert len(after) == 64
    moved = [i for i in range(64) if before[i] != after[i]]
    assert moved == [10], f"the drag moved {moved}"
    assert after[10][0] == pytest.approx(before[10][0] + 37 / 440, abs=3 / 440)
    assert after[10][1] == pytest.approx(before[10][1] + 23 / 440, abs=3 / 440)
    value, exact = shown_value(page)
    cli = cli_discrepancy(text, tmp_path)
    assert float(value) == cli["discrepancy"], (value, cli["discrepancy"])
    assert exact == f"exact {cli['exact']}"
    assert page.find_element(By.ID, "witness-text").text == cli["witness"]["description"]

    trips = page.execute_script("return explorer.stats.roundTrips.filter(t => t.dragging && t.n === 64).map(t => t.ms)")
    assert len(trips) >= 10, f"only {len(trips)} values while dragging"
    trips.sort()
    report = {
        "n": 64, "requests": len(trips), "median_ms": statistics.median(trips),
        "p95_ms": trips[int(0.95 * (len(trips) - 1))], "max_ms": trips[-1],
    }
    (SHOTS / "round-trips.json").write_text(json.dumps(report, indent=2) + "\n")
    print(f"\nround trip for a new D while dragging at n = 64: median {report['median_ms']:.1f} ms, "
          f"95th percentile {report['p95_ms']:.1f} ms, max {report['max_ms']:.1f} ms over {len(trips)} requests")
    page.find_element(By.ID, "pixel-view").screenshot(str(SHOTS / "pixel.png"))
    page.find_element(By.ID, "render-view").screenshot(str(SHOTS / "render.png"))


def test_the_dual_view_highlights_the_witness_vertex_at_its_level(page, tmp_path):
    text = exported(page)
    cli = cli_discrepancy(text, tmp_path)
    a, b = cli["witness"]["through"]
    assert a[0] != b[0], "this set's witness line is not vertical"
    x, y = dual_vertex(a, b)
    page.execute_script("document.getElementById('dual').dispatchEvent(new MouseEvent('dblclick'))")
    dual = page.execute_script("return explorer.state.result.halfplane.dual")
    assert dual["vertex"][0] == pytest.approx(float(x), rel=1e-12, abs=1e-12)
    assert dual["vertex"][1] == pytest.approx(float(y), rel=1e-12, abs=1e-12)
    # The level, counted here exactly: samples strictly below the witness's line.
    points = [(Fraction(px), Fraction(py)) for px, py in parse_points(text)]
    below = sum(1 for px, py in points if py < x * px - y)
    assert dual["level"] == below
    info = page.find_element(By.ID, "dual-info").text
    assert f"level {below} ({below} of 64 samples strictly below the line" in info, info
    # The pixel drawn at the vertex is the highlight colour.
    sx, sy = page.execute_script("return explorer.toDualScreen(arguments[0], arguments[1])", float(x), float(y))
    assert 0 <= sx < 480 and 0 <= sy < 480, (sx, sy)
    rgba = page.execute_script(
        "return Array.from(document.getElementById('dual').getContext('2d').getImageData(arguments[0], arguments[1], 1, 1).data)",
        round(sx), round(sy))
    assert tuple(rgba[:3]) == HIGHLIGHT, rgba
    page.find_element(By.ID, "dual-view").screenshot(str(SHOTS / "dual.png"))


def test_a_permalink_brings_back_the_same_points_and_value(page):
    points = page.execute_script("return explorer.state.points")
    value = shown_value(page)
    page.find_element(By.ID, "permalink").click()
    link = wait_for(lambda: "#" in page.current_url and page.current_url, "the permalink")
    first = page.current_window_handle
    page.switch_to.new_window("tab")
    page.get(link)
    wait_idle(page)
    assert page.execute_script("return explorer.state.points") == points
    assert shown_value(page) == value
    page.close()
    page.switch_to.window(first)


def test_stop_cancels_an_optimisation(page, server):
    evaluations = page.find_element(By.ID, "evaluations")
    evaluations.clear()
    evaluations.send_keys("2000000")
    page.find_element(By.ID, "optimize").click()
    wait_for(lambda: "optimise: " in page.find_element(By.ID, "status").text and
             page.find_element(By.ID, "status").text != "optimise: 0 of 2,000,000", "progress")
    assert api(server, "/api/jobs")["running"] == 1
    page.find_element(By.ID, "toolbar").screenshot(str(SHOTS / "toolbar-optimising.png"))
    page.find_element(By.ID, "stop").click()
    wait_for(lambda: page.find_element(By.ID, "status").text == "optimise: stopped", "the page to say stopped")
    started = time.monotonic()
    wait_for(lambda: api(server, "/api/jobs")["running"] == 0, "the server's job to stop", timeout=10)
    print(f"\nthe optimisation stopped on the server {1000 * (time.monotonic() - started):.0f} ms after the page said so")
    assert page.find_element(By.ID, "optimize").is_enabled()


def test_closing_the_page_stops_its_optimisation(page, server):
    first = page.current_window_handle
    page.switch_to.new_window("tab")
    page.get(server)
    wait_idle(page)
    evaluations = page.find_element(By.ID, "evaluations")
    evaluations.clear()
    evaluations.send_keys("2000000")
    page.find_element(By.ID, "optimize").click()
    wait_for(lambda: api(server, "/api/jobs")["running"] == 1, "the optimisation to start")
    page.close()
    page.switch_to.window(first)
    wait_for(lambda: api(server, "/api/jobs")["running"] == 0, "the closed page's job to stop", timeout=10)


def test_a_bad_import_shows_the_command_lines_error_and_the_page_goes_on(page, tmp_path):
    bad = tmp_path / "bad.txt"
    bad.write_text("0.5 0.5\n1.5 0.2\n")
    result = subprocess.run([CLI, "discrepancy", str(bad)], capture_output=True, text=True)
    assert result.returncode == 2
    cli_message = result.stderr.strip().removeprefix("jaggies: ").replace(str(bad), "bad.txt")
    before = exported(page)
    page.find_element(By.ID, "import").click()
    page.find_element(By.ID, "import-file").send_keys(str(bad))
    error = wait_for(lambda: page.find_element(By.ID, "import-error").text, "the import's error")
    assert error == cli_message
    page.find_element(By.ID, "import-dialog").screenshot(str(SHOTS / "import-error.png"))
    page.find_element(By.ID, "import-close").click()
    assert exported(page) == before, "a failed import changed the points"
    # The page still works: another drag, another exact value equal to the command line's.
    drag(page, 3, -20, 15)
    wait_idle(page)
    text = exported(page)
    assert text != before
    value, exact = shown_value(page)
    cli = cli_discrepancy(text, tmp_path, "after.txt")
    assert float(value) == cli["discrepancy"] and exact == f"exact {cli['exact']}"


def test_the_atlas_generator_loads_the_best_known_set(page, tmp_path):
    Select(page.find_element(By.ID, "measure")).select_by_value("halfplane")
    generate(page, "atlas", 16, 0)
    entry = (ROOT / "atlas" / "halfplane" / "n016.txt").read_text()
    value = next(line.split(": ", 1)[1] for line in entry.splitlines() if line.startswith("# value: "))
    shown, _ = shown_value(page)
    assert shown == value
    cli = cli_discrepancy(exported(page), tmp_path, "atlas16.txt")
    assert repr(cli["discrepancy"]) == value


def test_teaching_mode_steps_through_the_zone_walks(page, server):
    generate(page, "jittered", 9, 2)
    page.find_element(By.ID, "teaching").click()
    wait_for(lambda: page.execute_script("return explorer.state.construction !== null"), "the construction")
    construction = api(server, "/api/construction", {"points": page.execute_script("return explorer.state.points")})
    for k in range(1, 6):
        page.find_element(By.ID, "step-next").click()
        info = page.find_element(By.ID, "zone-info").text
        visits = construction["steps"][k]["visits"]
        assert f"visited {visits} half-edges" in info and f"by {6 * k} edges" in info, info
    page.find_element(By.ID, "dual-view").screenshot(str(SHOTS / "teaching.png"))
    page.find_element(By.ID, "teaching").click()
    wait_idle(page)
    page.save_screenshot(str(SHOTS / "page.png"))
