"""The report page in a real browser: headless Chromium opens the smoke study's report.html.

Snakemake's report is one self-contained page whose content JavaScript
draws: a menu of categories, in each a table of results, and an eye button
per result that shows it, an image as an ``<img>``, an HTML page (each video
is one) in an ``<iframe>``, both from data: URLs. The test clicks its way to
every result as a reader would, and checks that every image loads (natural
width > 0) and that every video plays (its current time advances after
``play()``). Chromium opens no frame from a data: URL of more than 2 MiB (it
shows about:blank#blocked instead), so a video page must stay below that.

Skipped, with the reason, where Chromium, its driver or selenium is
missing (Debian: ``apt-get install chromium chromium-driver``; selenium is in
the test extra). `.ci/run` installs them and runs the tests with
ITE_REQUIRE_BROWSER=1, under which a missing one fails instead of skipping.
"""

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from test_readme import readme_commands

ROOT = Path(__file__).resolve().parents[2]

REQUIRED = os.environ.get("ITE_REQUIRE_BROWSER") == "1"
#: How long the page gets to draw a view, and a video to start.
WAIT = 30.0


def _missing() -> str | None:
    """Why no browser can run here, or None."""
    for program, package in (("chromium", "chromium"), ("chromedriver", "chromium-driver")):
        if shutil.which(program) is None:
            return f"{program} is not installed (apt-get install {package})"
    try:
        import selenium  # noqa: F401
    except ImportError:
        return "selenium is not installed (pip install -e '.[test]')"
    return None


@pytest.fixture(scope="session")
def browser():
    """Headless Chromium under chromedriver (session-scoped, and first: a skip costs no workflow run)."""
    missing = _missing()
    if missing is not None:
        if REQUIRED:
            pytest.fail(f"ITE_REQUIRE_BROWSER=1, but {missing}")
        pytest.skip(missing)
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    options = webdriver.ChromeOptions()
    options.binary_location = shutil.which("chromium")
    for argument in (
        "--headless=new",
        "--no-sandbox",
        "--disable-gpu",
        "--autoplay-policy=no-user-gesture-required",
        "--window-size=1400,1000",
    ):
        options.add_argument(argument)
    driver = webdriver.Chrome(options=options, service=Service(shutil.which("chromedriver")))
    yield driver
    driver.quit()


def wait_for(driver, script: str, *args, what: str):
    """The first truthy value of ``script`` within :data:`WAIT` seconds; fails naming ``what``."""
    from selenium.webdriver.support.ui import WebDriverWait

    try:
        return WebDriverWait(driver, WAIT, poll_frequency=0.1).until(
            lambda d: d.execute_script(script, *args)
        )
    except Exception as error:  # selenium's TimeoutException, or a script error
        pytest.fail(f"{what} within {WAIT:g} s: {type(error).__name__} {error}")


def go_home(driver) -> None:
    from selenium.webdriver.common.by import By

    driver.find_element(By.CSS_SELECTOR, "nav ol li:first-child a").click()  # the breadcrumbs' house


def views(driver):
    """Click through the menu to each table of results; yields once per table shown."""
    from selenium.webdriver.common.by import By

    categories = driver.execute_script("return categories")
    for category in sorted(categories):
        go_home(driver)
        driver.find_element(By.LINK_TEXT, category).click()
        subcategories = sorted(categories[category])
        if len(subcategories) == 1:  # shown at once (the report's isSingleSubcategory)
            yield category
            continue
        for subcategory in subcategories:
            go_home(driver)
            driver.find_element(By.LINK_TEXT, category).click()
            driver.find_element(By.LINK_TEXT, subcategory).click()
            yield f"{category} / {subcategory}"


def image_width(driver, path: str, uri: str) -> int:
    """The natural width of the ``<img>`` showing ``uri``, once it has loaded."""
    state = wait_for(
        driver,
        "const img = Array.from(document.images).find(i => i.src === arguments[0]);"
        "return img && img.complete ? [img.naturalWidth] : null;",
        uri,
        what=f"{path}: no loaded <img> showed it",
    )
    return state[0]


def video_times(driver, path: str, uri: str) -> list[tuple[float, float]]:
    """Per video of the page the ``<iframe>`` showing ``uri`` holds: its time before and after play()."""
    from selenium.webdriver.common.by import By

    wait_for(
        driver,
        "return Array.from(document.querySelectorAll('iframe')).some(f => f.src === arguments[0]);",
        uri,
        what=f"{path}: no <iframe> showed it",
    )
    (frame,) = [f for f in driver.find_elements(By.TAG_NAME, "iframe") if f.get_attribute("src") == uri]
    driver.switch_to.frame(frame)
    try:
        url = wait_for(
            driver,
            "return document.readyState === 'complete' ? document.URL.slice(0, 40) : null;",
            what=f"{path}: its page did not load",
        )
        assert url.startswith("data:text/html"), (
            f"{path}: Chromium did not open the page ({url}); it refuses a data: URL longer "
            f"than 2 MiB, and this one is {len(uri) / 2**20:.2f} MiB"
        )
        count = driver.execute_script("return document.querySelectorAll('video').length;")
        assert count >= 1, f"{path}: its page holds no <video>"
        times = []
        for index in range(count):
            start = driver.execute_script(
                "const v = document.querySelectorAll('video')[arguments[0]];"
                "v.muted = true; v.play(); return v.currentTime;",
                index,
            )
            now = wait_for(
                driver,
                "const v = document.querySelectorAll('video')[arguments[0]];"
                "if (v.error) throw new Error('media error ' + v.error.code + ': ' + v.error.message);"
                "return v.currentTime > arguments[1] + 0.2 && v.videoWidth > 0 ? v.currentTime : null;",
                index,
                start,
                what=f"{path}: video {index} did not play",
            )
            times.append((start, now))
        return times
    finally:
        driver.switch_to.default_content()


def test_every_image_loads_and_every_video_plays_in_chromium(browser, rendered_smoke_run):
    from selenium.webdriver.common.by import By

    report = rendered_smoke_run.results / "report.html"
    browser.get(report.as_uri())
    wait_for(
        browser,
        "return typeof results === 'object' && document.querySelector('nav ol');",
        what="the report drew no menu",
    )
    results = browser.execute_script("return results")
    images = {p for p, r in results.items() if r["mime_type"].startswith("image/")}
    pages = {p for p, r in results.items() if r["mime_type"] == "text/html"}
    assert {p.rsplit("/", 1)[-1] for p in pages} == {"leg1.html", "leg3.html", "intact_tripod.html"}
    assert len(images) >= 9  # Figures 1-7, S1 and S2

    seen, widths, played = set(), {}, {}
    for view in views(browser):
        rows = browser.find_elements(By.CSS_SELECTOR, "tbody tr")
        assert rows, f"{view}: no results shown"
        for row in range(len(rows)):
            cells = browser.find_elements(By.CSS_SELECTOR, "tbody tr")[row].find_elements(By.TAG_NAME, "td")
            path = cells[0].text.strip()
            assert path in results, f"{view}: a row names {path!r}, not a result of the report"
            seen.add(path)
            if path not in images | pages:
                continue  # a table or text: the button downloads it
            cells[-1].find_element(By.CSS_SELECTOR, "a[iconname='eye']").click()
            uri = results[path]["data_uri"]
            if path in images:
                widths[path] = image_width(browser, path, uri)
            else:
                played[path] = video_times(browser, path, uri)
            # Every image the view shows (the menu's logo too) has loaded.
            broken = browser.execute_script(
                "return Array.from(document.images).filter(i => i.complete && i.naturalWidth === 0)"
                ".map(i => i.src.slice(0, 80));"
            )
            assert not broken, f"{path}: images that did not load: {broken}"

    assert seen == set(results), f"results the menu never reached: {sorted(set(results) - seen)}"
    assert {p for p, w in widths.items() if w > 0} == images, widths
    assert set(played) == pages
    for path, times in played.items():
        for start, now in times:
            assert now > start, f"{path}: {times}"


def test_ci_installs_chromium_and_does_not_let_the_browser_test_skip():
    ci = (ROOT / ".ci" / "run").read_text().splitlines()
    tests = ci.index(readme_commands()[1])  # the README's test command
    before = ci[:tests]
    assert "apt-get install -y -q chromium chromium-driver >/dev/null" in before
    assert "export ITE_REQUIRE_BROWSER=1" in before


@pytest.mark.parametrize(("required", "outcome"), [("0", "1 skipped"), ("1", "1 error")])
def test_without_chromium_the_test_skips_with_the_reason_and_fails_where_required(
    tmp_path, required, outcome
):
    # No chromium on the PATH (only the interpreter's folder): the browser fixture, set up
    # first, skips or fails before the workflow runs.
    env = {**os.environ, "PATH": str(Path(sys.executable).parent), "ITE_REQUIRE_BROWSER": required}
    result = subprocess.run(
        [
            sys.executable,
            "-m",
            "pytest",
            "-p",
            "no:cacheprovider",
            "-n",
            "0",
            "-rs",
            "--basetemp",
            str(tmp_path / "t"),
            f"{__file__}::test_every_image_loads_and_every_video_plays_in_chromium",
        ],
        capture_output=True,
        text=True,
        env=env,
        cwd=ROOT,
        timeout=120,
    )
    assert outcome in result.stdout, result.stdout[-3000:]
    assert "chromium is not installed (apt-get install chromium)" in result.stdout
    assert not (tmp_path / "t" / "smoke0").exists()  # the smoke workflow never started
