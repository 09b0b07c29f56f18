"""The HTML report (rtlab.report) as a reader meets it, in headless
Chromium: it loads with no console error and no failed request, its images
have all loaded, its tables sort and show the CSV's numbers, the gate's
failures are marked, and a comparison flips and slides between render,
reference and difference. The report is `make report`'s where
$RTLAB_REPORT names it, else one made here from a small ablation. The
browser parts skip by name where Chromium, its driver or Selenium is
absent (make deps installs them)."""
import csv
import json
import os
import re
import shutil
import subprocess
from pathlib import Path

import pytest

from rtlab import ablate, config, report

ROOT = Path(__file__).resolve().parents[2]

SMALL = """
name = "small"
title = "Three structures and a classic mistake on rtlab's small scene"
scenes = ["demo_small.json"]
repetitions = 1
reference = "variant:naive"
[[variant]]
name = "naive"
accel = "naive"
[[variant]]
name = "bvh-sah"
accel = "bvh-sah"
[[variant]]
name = "grid"
accel = "grid"
[[variant]]
name = "no shadow epsilon"
accel = "bvh-sah"
bug = "no-shadow-epsilon"
"""


@pytest.fixture(scope="module")
def made(tmp_path_factory):
    """The report's folder (and the results folder, where made here)."""
    given = os.environ.get("RTLAB_REPORT")
    if given and (Path(given) / "index.html").is_file():
        return Path(given), None
    tmp = tmp_path_factory.mktemp("report")
    (tmp / "small.toml").write_text(SMALL)
    assert ablate.main([str(tmp / "small.toml"), "--out", str(tmp / "small"), "--quiet"]) == 2  # the bug fails
    report.write([tmp / "small"], tmp / "out")
    return tmp / "out", [tmp / "small"]


def test_a_folder_without_results_is_refused_by_name(tmp_path, capsys):
    assert report.main([str(tmp_path), "-o", str(tmp_path / "out")]) == 1
    assert f"{tmp_path}: not a results folder" in capsys.readouterr().err


def test_make_report_makes_the_smoke_runs_it_lacks(tmp_path):
    # As on a fresh clone: no smoke run yet, so make report makes them first.
    build = Path(os.environ.get("RTLAB_BUILD_DIR", ROOT / "build"))
    done = subprocess.run(["make", "--no-print-directory", "-C", str(ROOT), "report", f"BUILD={build}",
                           f"SMOKE_RESULTS={tmp_path / 'in'}", f"REPORT_OUT={tmp_path / 'out'}"],
                          capture_output=True, text=True)
    assert done.returncode == 0, done.stdout + done.stderr
    assert "report: making the smoke runs (absent: smoke smoke-cheapest smoke-convergence)" in done.stdout
    assert (tmp_path / "out" / "index.html").is_file()


def test_a_stability_runs_rows_make_a_section_of_their_own(tmp_path):
    # rtlab.stability writes its rows as a list, without the machine.
    (tmp_path / "st").mkdir()
    (tmp_path / "st" / "results.json").write_text(json.dumps([{"scene": "grazing", "accel": "bvh-sah"}]))
    (tmp_path / "st" / "results.csv").write_text("scene,accel,wrong_pct\ngrazing,bvh-sah,0.25\n")
    html = report.write([tmp_path / "st"], tmp_path / "out").read_text()
    assert 'data-kind="stability"' in html and '<td class="num" data-value="0.25">0.25</td>' in html


def test_the_report_fetches_nothing_from_the_network(made):
    html = (made[0] / "index.html").read_text()
    assert not re.search(r"""(src|href)=["']?(https?:)?//""", html)


@pytest.fixture(scope="module")
def browser():
    missing = [n for n in ("chromium", "chromedriver") if not shutil.which(n)]
    try:
        from selenium import webdriver
        from selenium.webdriver.chrome.options import Options
        from selenium.webdriver.chrome.service import Service
    except ImportError:
        missing.append("python3-selenium")
    if missing:
        pytest.skip(f"the report's browser test needs {', '.join(missing)} (Debian: chromium, chromium-driver, "
                    f"python3-selenium; make deps installs them)")
    opts = Options()
    opts.binary_location = shutil.which("chromium")
    for a in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage", "--window-size=1400,1000"):
        opts.add_argument(a)
    opts.set_capability("goog:loggingPrefs", {"browser": "ALL", "performance": "ALL"})
    driver = webdriver.Chrome(service=Service(shutil.which("chromedriver")), options=opts)
    yield driver
    driver.quit()


@pytest.fixture
def page(browser, made):
    browser.get((made[0] / "index.html").resolve().as_uri())
    return browser


def test_the_report_loads_with_no_console_error_and_no_failed_request(page, made):
    errors = [e["message"] for e in page.get_log("browser") if e["level"] == "SEVERE"]
    failed = [json.loads(e["message"])["message"]["params"] for e in page.get_log("performance")
              if json.loads(e["message"])["message"]["method"] == "Network.loadingFailed"]
    assert errors == [] and failed == []
    # The docs' screenshot (docs/img/report.png) is this page as the test sees it.
    page.save_screenshot(str(made[0] / "screenshot.png"))


def test_every_image_in_the_report_has_loaded(page):
    broken = page.execute_script(
        "return Array.from(document.images).filter(i => !i.complete || i.naturalWidth === 0).map(i => i.src)")
    count = page.execute_script("return document.images.length")
    assert count > 3 and broken == []


def _column(page, table, header):
    th = table.find_element("xpath", f".//th[normalize-space(text())='{header}']")
    col = int(th.get_attribute("data-column"))
    return th, lambda: [float(r.find_elements("tag name", "td")[col].get_attribute("data-value"))
                        for r in table.find_elements("css selector", "tbody tr")]


def test_a_table_sorted_by_a_column_is_in_order(page):
    table = page.find_element("css selector", "table.results")
    th, values = _column(page, table, "render_ms_median")
    th.click()
    assert values() == sorted(values()) and th.get_attribute("aria-sort") == "ascending"
    th.click()
    assert values() == sorted(values(), reverse=True) and th.get_attribute("aria-sort") == "descending"


def test_the_numbers_in_a_table_are_those_of_its_csv(page, made):
    for table in page.find_elements("css selector", "table.results"):
        section = table.find_element("xpath", "./ancestor::section")
        folder = Path(section.find_element("css selector", ".machine code").text)
        with open(folder / "results.csv", newline="") as f:
            rows = list(csv.reader(f))
        keep = [i for i, h in enumerate(rows[0]) if h not in report.MACHINE_COLUMNS]
        shown = [[td.text for td in tr.find_elements("tag name", "td")]
                 for tr in table.find_elements("css selector", "tbody tr")]
        assert [h.text.strip() for h in table.find_elements("tag name", "th")] == [rows[0][i] for i in keep]
        assert shown == [[r[i] for i in keep] for r in rows[1:]]


def test_a_row_that_failed_the_gate_is_marked(page):
    failed = page.find_elements("css selector", "tr.failed")
    assert failed and all("✗" in page.execute_script(
        "return getComputedStyle(arguments[0], '::before').content", r.find_element("tag name", "td")) for r in failed)


def test_the_flip_control_changes_the_image_shown(page):
    from selenium.webdriver.support.ui import WebDriverWait
    box = page.find_element("css selector", ".compare")
    view = box.find_element("css selector", "img.view")
    assert view.get_attribute("src").endswith("-render.png")
    for show in ("reference", "difference", "render"):
        box.find_element("css selector", f"button[data-show='{show}']").click()
        assert view.get_attribute("src").endswith(f"-{show}.png")
        # The new image loads after the click returns (a missing file
        # completes too, with no width): read its width once it has.
        WebDriverWait(page, 10).until(lambda d: d.execute_script("return arguments[0].complete", view))
        assert page.execute_script("return arguments[0].naturalWidth", view) > 0


def test_the_slider_uncovers_the_reference_under_the_render(page):
    box = page.find_element("css selector", ".compare")
    box.find_element("css selector", "button[data-show='slide']").click()
    top = box.find_element("css selector", ".slide img.top")
    slider = box.find_element("css selector", ".slide input")
    page.execute_script("arguments[0].value = 20; arguments[0].dispatchEvent(new Event('input'))", slider)
    assert top.value_of_css_property("clip-path") == "inset(0px 80% 0px 0px)"
    assert box.find_element("css selector", "img.view").get_attribute("hidden") == "true"
