"""`plan serve`'s page in a real browser: Debian's chromium driven headless by Selenium.

The map loads its tiles from the server; two clicks on the map (start, goal) draw a route
whose vertices are `plan route`'s waypoints for the same positions and vessel; the GPX
download parses with gpxpy and holds the same points; a start on land shows the command
line's sentence and marks the nearest water. A screenshot goes into the test output
(target/serve-test/serve.png), and to ENCROUTE_SERVE_SCREENSHOT when that is set (the
README's docs/serve.png is made so).
"""

from __future__ import annotations

import os
import shutil
import time
from pathlib import Path

import gpxpy
import pytest

from serve_server import ROOT, VESSEL, Server, plan_route_error, plan_route_json, vessel_args

webdriver = pytest.importorskip("selenium.webdriver")
from selenium.webdriver.chrome.options import Options  # noqa: E402
from selenium.webdriver.chrome.service import Service  # noqa: E402
from selenium.webdriver.common.action_chains import ActionChains  # noqa: E402
from selenium.webdriver.common.by import By  # noqa: E402
from selenium.webdriver.support.ui import WebDriverWait  # noqa: E402

OUT = ROOT / "target/serve-test"


def chromium() -> tuple[str, str]:
    browser = shutil.which("chromium") or shutil.which("chromium-browser")
    driver = shutil.which("chromedriver")
    if not (browser and driver):
        pytest.skip("chromium and chromium-driver are not installed (.ci/run installs them)")
    return browser, driver


@pytest.fixture(scope="module")
def server():
    s = Server()
    yield s
    assert s.stop() == 0


@pytest.fixture(scope="module")
def browser(tmp_path_factory):
    binary, driver = chromium()
    downloads = tmp_path_factory.mktemp("downloads")
    options = Options()
    options.binary_location = binary
    for arg in ("--headless=new", "--no-sandbox", "--disable-gpu", "--window-size=1400,900",
                "--disable-dev-shm-usage", "--no-first-run"):
        options.add_argument(arg)
    options.add_experimental_option("prefs", {
        "download.default_directory": str(downloads),
        "download.prompt_for_download": False,
    })
    b = webdriver.Chrome(service=Service(driver), options=options)
    b.downloads = downloads
    yield b
    b.quit()


def wait_for(browser, condition, timeout=180):
    return WebDriverWait(browser, timeout, poll_frequency=0.2).until(lambda b: condition(b))


def status(browser):
    return browser.execute_script("return document.body.dataset.status || ''")


def click_at(browser, lat, lon):
    """Clicks the map where (lat, lon) is drawn; returns the position the page read."""
    element = browser.find_element(By.ID, "map")
    x, y = browser.execute_script(
        "const p = encroute.map.latLngToContainerPoint([arguments[0], arguments[1]]); return [p.x, p.y];",
        lat, lon,
    )
    size = element.size
    ActionChains(browser).move_to_element_with_offset(
        element, int(round(x - size["width"] / 2)), int(round(y - size["height"] / 2))
    ).click().perform()


def set_vessel(browser, vessel):
    for name, value in [("draft", vessel["draft"]), ("ukc", vessel["ukc"]), ("cell_m", vessel["cell_m"])]:
        browser.execute_script(
            "const el = document.querySelector(`#vessel [name=${arguments[0]}]`); el.value = arguments[1];"
            "el.dispatchEvent(new Event('change', {bubbles: true}));",
            name, value,
        )


def typed(browser, which):
    return browser.find_element(By.ID, which).get_attribute("value")


def test_the_page_plans_what_plan_route_plans(server, browser):
    browser.get(server.url)
    wait_for(browser, lambda b: status(b) == "ready")
    wait_for(browser, lambda b: b.execute_script(
        "return document.querySelectorAll('img.leaflet-tile-loaded').length") >= 4)
    set_vessel(browser, VESSEL)
    # Zoom to the middle of the bay, then click start and goal.
    browser.execute_script("encroute.map.setView([38.70, -76.40], 10, {animate: false});")
    time.sleep(0.5)
    click_at(browser, 38.990, -76.370)
    click_at(browser, 38.410, -76.349)
    wait_for(browser, lambda b: status(b) in ("route", "error"))
    assert status(browser) == "route", browser.find_element(By.ID, "error").text
    frm, to = typed(browser, "from"), typed(browser, "to")
    drawn = browser.execute_script(
        "return encroute.routeLayer.getLatLngs().map(p => [p.lat, p.lng]);")
    cli = plan_route_json("--from", frm, "--to", to, *vessel_args(VESSEL))
    assert drawn == [[w["lat"], w["lon"]] for w in cli["waypoints"]]
    table = browser.find_elements(By.CSS_SELECTOR, "#waypoints tbody tr")
    assert len(table) == len(cli["waypoints"])
    assert table[0].text.startswith("WP001")

    # The GPX download, read by gpxpy.
    for old in browser.downloads.glob("*"):
        old.unlink()
    browser.find_element(By.CSS_SELECTOR, "#downloads button[data-format=gpx]").click()
    gpx_file = browser.downloads / "route.gpx"
    wait_for(browser, lambda b: gpx_file.exists() and gpx_file.stat().st_size > 0, timeout=60)
    gpx = gpxpy.parse(gpx_file.read_text())
    points = [(p.latitude, p.longitude) for p in gpx.routes[0].points]
    assert points == [(w["lat"], w["lon"]) for w in cli["waypoints"]]

    # Table 1 on request.
    browser.find_element(By.ID, "compare").click()
    wait_for(browser, lambda b: b.execute_script("return document.body.dataset.table1 || ''") == "shown")
    assert len(browser.find_elements(By.CSS_SELECTOR, "#table1-rows tr")) == 11

    OUT.mkdir(parents=True, exist_ok=True)
    browser.save_screenshot(str(OUT / "serve.png"))
    if os.environ.get("ENCROUTE_SERVE_SCREENSHOT"):
        browser.save_screenshot(os.environ["ENCROUTE_SERVE_SCREENSHOT"])


def test_a_start_on_land_shows_the_command_lines_sentence(server, browser):
    browser.find_element(By.ID, "clear").click()
    browser.execute_script("encroute.map.setView([38.90, -76.45], 11, {animate: false});")
    time.sleep(0.5)
    click_at(browser, 38.990, -76.500)
    click_at(browser, 38.850, -76.400)
    wait_for(browser, lambda b: status(b) in ("route", "error"))
    assert status(browser) == "error"
    shown = browser.find_element(By.ID, "error").text
    code, sentence = plan_route_error("--from", typed(browser, "from"), "--to", typed(browser, "to"),
                                      *vessel_args(VESSEL))
    assert code == 5 and shown == sentence
    assert "lies on land" in shown
    # The nearest navigable water is marked on the map.
    assert "nearest navigable water" in browser.find_element(By.CSS_SELECTOR, ".leaflet-tooltip-pane").text
    browser.save_screenshot(str(OUT / "serve-error.png"))


def test_separate_waters_draw_the_way_nearest_to_open(server, browser):
    # Up the Choptank to a creek behind a 1.8 m bar, for 1.5 m + 0.5 m.
    shallow = {**VESSEL, "draft": 1.5}
    browser.find_element(By.ID, "clear").click()
    set_vessel(browser, shallow)
    browser.execute_script("encroute.map.setView([38.990, -76.370], 12, {animate: false});")
    time.sleep(0.5)
    click_at(browser, 38.990, -76.370)
    browser.execute_script("encroute.map.setView([38.5348, -76.2305], 14, {animate: false});")
    time.sleep(0.5)
    click_at(browser, 38.5348, -76.2305)
    wait_for(browser, lambda b: status(b) in ("route", "error"))
    assert status(browser) == "error"
    shown = browser.find_element(By.ID, "error").text
    code, sentence = plan_route_error("--from", typed(browser, "from"), "--to", typed(browser, "to"),
                                      *vessel_args(shallow))
    assert code == 5 and shown == sentence
    assert "A draft of at most 1.3 m" in shown
    # The blocked stretch is marked with its cause and what opens it.
    tips = browser.find_element(By.CSS_SELECTOR, ".leaflet-tooltip-pane").text
    assert "depth area DRVAL1 1.8 m" in tips and "opens with a draft of at most 1.3 m" in tips
    browser.execute_script("encroute.map.setView([38.60, -76.30], 11, {animate: false});")
    time.sleep(0.5)
    browser.save_screenshot(str(OUT / "serve-no-route.png"))
    set_vessel(browser, VESSEL)
