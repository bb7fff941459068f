"""Calculation reports (issue 30): a check's report.html and a line's, read as HTML and
driven in a real browser (headless Chromium through Playwright): no console error, every
image decoded, the verdict table equal to summary.csv, the line table sortable and
filterable, links to the bridges' pages, printing to PDF a page per section. Screenshots
and PDFs go to results/browser/ for a person to look at.

The browser tests skip where no Chromium can be had (the reason is printed); CI
(.ci/run) installs Debian's chromium and sets TRAINBRIDGE_REQUIRE_BROWSER=1, so there they
must run."""

import csv
import os
import re
import shlex
import shutil
from html import unescape as html_unescape
from html.parser import HTMLParser
from pathlib import Path

import pytest
import yaml

from trainbridge.cli import main

REPO = Path(__file__).resolve().parents[1]
SHOTS = REPO / "results" / "browser"
SECTIONS = ("title", "inputs", "assumptions", "decision", "verdicts", "design-values",
            "permissible", "figures", "warnings")  # fmt: skip


def _chromium() -> str | None:
    for name in ("chromium", "chromium-browser", "google-chrome"):
        path = shutil.which(name)
        if path:
            return path
    return None


@pytest.fixture(scope="module")
def check_dir(tmp_path_factory) -> Path:
    root = tmp_path_factory.mktemp("report")
    path = root / "c.yaml"
    path.write_text(yaml.safe_dump({
        "bridge": str(REPO / "config/bridges/short_15m.yaml"), "name": "short_15m_report",
        "mass_factor": {"lower": 0.9, "upper": 1.1}, "track": "ballasted",
        "line_speed_kmh": 250, "trains": ["hslm-a1", "hslm-a5", "ice2"],
        "damping": {"en1991-2": "filler_beam"}}))  # fmt: skip
    out = root / "out"
    assert main(["check", str(path), "--out-dir", str(out)]) == 0
    return out


@pytest.fixture(scope="module")
def line_dir(tmp_path_factory) -> Path:
    """A four-bridge line in a folder with a space, run as its workflow jobs would be."""
    from trainbridge.eurocode.htmlreport import write_line_report
    from trainbridge.eurocode.line import read_line, write_line_summary
    from trainbridge.plots.lines import draw

    root = tmp_path_factory.mktemp("my line")
    rows = (REPO / "config/lines/example.csv").read_text().splitlines()[:5]
    (root / "l.csv").write_text("\n".join(rows) + "\n")
    (root / "l.yaml").write_text(
        "trains: [hslm-a1, hslm-a7]\nline_speed_kmh: 160\n"
        "target_speed_kmh: 230\nmass_factor: {lower: 1, upper: 1}\n"
    )
    line = read_line(root / "l.yaml", quiet=True)
    out = root / "out"
    for r in line.rows:
        assert main(["line", str(root / "l.yaml"), "--bridge", r.id, "--out-dir",
                     str(out / "bridges" / r.id)]) == 0  # fmt: skip
    write_line_summary(line, out)
    figures = {}
    for kind in ("permissible", "margins"):
        figures[kind] = out / "figures" / f"{kind}.png"
        draw(kind, out / "summary.csv", 160.0, {"png": str(figures[kind])}, kind)
    write_line_report(line, out, figures)
    return out


class _Cells(HTMLParser):
    """The rows of the table with `id` (each a list of (text, attrs) cells)."""

    def __init__(self, table_id: str) -> None:
        super().__init__()
        self.table_id, self.inside, self.rows, self.cell = table_id, False, [], None

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        if tag == "table":
            self.inside = attrs.get("id") == self.table_id
        elif self.inside and tag == "tr":
            self.rows.append([])
        elif self.inside and tag == "td":
            self.cell = ["", attrs]

    def handle_data(self, data):
        if self.cell is not None:
            self.cell[0] += data

    def handle_endtag(self, tag):
        if tag == "table":
            self.inside = False
        elif self.inside and tag == "td" and self.cell is not None:
            self.rows[-1].append((self.cell[0].strip(), self.cell[1]))
            self.cell = None


def _csv(folder: Path) -> list[dict[str, str]]:
    with open(folder / "summary.csv", newline="") as f:
        return list(csv.DictReader(f))


def test_a_checks_report_holds_summary_csvs_numbers_and_every_section(check_dir):
    html = (check_dir / "report.html").read_text()
    for section in SECTIONS:
        assert f'id="{section}"' in html, section
    assert "http://" not in html and "https://" not in html  # nothing fetched
    assert html.count('src="data:image/png;base64,') >= 4  # the figures, embedded
    for name in ("c.yaml", "short_15m.yaml", "SHA-256"):
        assert name in html
    parser = _Cells("verdict-table")
    parser.feed(html)
    rows = [r for r in _csv(check_dir) if r["verdict"] in ("PASS", "FAIL", "NOT CHECKED")]
    got = [(c[0][0], c[5][0], c[2][1]["data-value"], c[3][1]["data-value"])
           for c in parser.rows[1:]]  # fmt: skip
    assert got == [(r["criterion"], r["verdict"], r["value"], r["limit"]) for r in rows]
    everything = _Cells("permissible-table")
    everything.feed(html)
    speeds = [r for r in _csv(check_dir) if r["unit"] == "km h-1"]
    assert [c[2][1]["data-value"] for c in everything.rows[1:]] == [r["value"] for r in speeds]


def test_a_lines_report_links_every_bridge_to_its_own(line_dir):
    html = (line_dir / "report.html").read_text()
    parser = _Cells("line-table")
    parser.feed(html)
    ids = [r["id"] for r in _csv(line_dir)]
    assert len(parser.rows) - 1 == len(ids)  # one row per bridge (the head has no td)
    for i in ids:
        assert f'href="bridges/{i}/report.html"' in html
        assert (line_dir / "bridges" / i / "report.html").is_file()
    # a bridge page's reproduce line runs as it is pasted (before, the folder's space split
    # the path in two)
    bridge = (line_dir / "bridges" / ids[0] / "report.html").read_text()
    command = re.search(r"<dt>reproduce</dt><dd><code>(.*?)</code>", bridge).group(1)
    assert shlex.split(html_unescape(command))[2] == str(line_dir.parent / "l.yaml")


# --- in a real browser


@pytest.fixture(scope="module")
def browser():
    path = _chromium()
    required = os.environ.get("TRAINBRIDGE_REQUIRE_BROWSER") == "1"
    try:
        from playwright.sync_api import sync_playwright
    except ImportError as exc:
        if required:
            raise
        pytest.skip(f"no browser tests: playwright is not installed ({exc})")
    if path is None:
        if required:
            pytest.fail("TRAINBRIDGE_REQUIRE_BROWSER=1 but no chromium on PATH")
        pytest.skip("no browser tests: no chromium on PATH (apt-get install chromium)")
    with sync_playwright() as p:
        b = p.chromium.launch(
            executable_path=path,
            args=[
                "--no-sandbox",
                "--disable-gpu",
                "--disable-quic",
                "--no-first-run",
                "--disable-background-networking",
                "--disable-component-update",
                "--disable-sync",
            ],
        )
        yield b
        b.close()


def _open(browser, path: Path):
    page = browser.new_page(viewport={"width": 1280, "height": 900})
    problems = []
    page.on("console", lambda m: problems.append(m.text) if m.type == "error" else None)
    page.on("pageerror", lambda e: problems.append(str(e)))
    page.on("requestfailed", lambda r: problems.append(f"request failed: {r.url}"))
    page.goto(path.as_uri())
    page.wait_for_load_state("load")
    return page, problems


def _pdf_pages(page, path: Path) -> int:
    page.emulate_media(media="print")
    page.pdf(path=str(path), format="A4")
    return len(re.findall(rb"/Type\s*/Page[^s]", path.read_bytes()))


def test_the_check_page_in_a_browser(browser, check_dir):
    SHOTS.mkdir(parents=True, exist_ok=True)
    page, problems = _open(browser, check_dir / "report.html")
    widths = page.evaluate("Array.from(document.images).map(i => i.complete && i.naturalWidth)")
    assert widths and all(w > 0 for w in widths)  # every figure decoded
    cells = page.evaluate("""Array.from(document.querySelectorAll('#verdict-table tbody tr'))
        .map(r => [r.cells[0].innerText, r.cells[5].innerText,
                   r.cells[2].getAttribute('data-value')])""")
    rows = [r for r in _csv(check_dir) if r["verdict"] in ("PASS", "FAIL", "NOT CHECKED")]
    assert cells == [[r["criterion"], r["verdict"], r["value"]] for r in rows]
    page.screenshot(path=str(SHOTS / "check_report.png"), full_page=True)
    pages = _pdf_pages(page, SHOTS / "check_report.pdf")
    assert pages >= len(SECTIONS)  # a page break before each section
    assert not problems, problems
    page.close()


def test_the_line_page_sorts_filters_and_links_in_a_browser(browser, line_dir):
    from trainbridge.eurocode.line import line_counts, read_line, read_line_summary

    page, problems = _open(browser, line_dir / "report.html")
    rows = page.locator("#line-table tbody tr")
    assert rows.count() == len(_csv(line_dir))
    shown = page.evaluate("""Object.fromEntries(Array.from(document.querySelectorAll(
        '[data-count]')).map(e => [e.dataset.count, parseInt(e.innerText)]))""")
    counts = line_counts(read_line(line_dir.parent / "l.yaml", quiet=True),
                         read_line_summary(line_dir / "summary.csv"))  # fmt: skip
    assert len(shown) >= 8 and shown == {k: counts[k] for k in shown}  # from the rows
    assert all(w > 0 for w in page.evaluate("Array.from(document.images).map(i => i.naturalWidth)"))
    head = page.locator("#line-table th", has_text="permissible (km/h)")
    column = page.evaluate("""Array.from(document.querySelectorAll('#line-table th'))
        .findIndex(th => th.innerText.startsWith('permissible'))""")

    def speeds():
        return page.evaluate(f"""Array.from(document.querySelectorAll('#line-table tbody tr'))
            .map(r => parseFloat(r.cells[{column}].getAttribute('data-sort')))""")

    head.click()
    up = [-float("inf") if v != v else v for v in speeds()]
    assert up == sorted(up)
    head.click()
    down = [-float("inf") if v != v else v for v in speeds()]
    assert down == sorted(down, reverse=True)
    fails = sum(r["verdict"] == "FAIL" for r in _csv(line_dir))
    page.select_option("#filter-verdict", "FAIL")
    assert page.locator("#line-table tbody tr:visible").count() == fails
    page.select_option("#filter-verdict", "")
    page.screenshot(path=str(SHOTS / "line_report.png"), full_page=True)
    first = page.locator("#line-table tbody tr a").first
    bridge = first.inner_text()
    first.click()
    page.wait_for_load_state("load")
    assert page.url.endswith(f"bridges/{bridge}/report.html")
    assert bridge in page.title()
    page.screenshot(path=str(SHOTS / "line_bridge_report.png"), full_page=True)
    assert not problems, problems
    page.close()
