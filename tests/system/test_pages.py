"""What the pages a reader opens may hold, and where it leads.

No page names an issue number (a reader cannot see the tracker); no page
but docs/performance.md states how long a build or a test run took (one
place for each time, with its machine); docs/performance.md is one table
whose rows name their machine, date and command; and every relative link
leads to a file, and its anchor to a heading of that file.
"""

import re

from conftest import ROOT

#: The pages and scripts a reader of a clone opens.
PAGES = [
    ROOT / "README.md",
    ROOT / "config" / "README.md",
    ROOT / "maps" / "README.md",
    *sorted((ROOT / "docs").rglob("*.md")),
    *sorted((ROOT / "workflow" / "report").glob("*.rst")),
    *sorted((ROOT / "benchmarks").glob("*.py")),
]
ISSUE_NUMBER = re.compile(r"\bissues?\s+#?\d+|(?<![\w&/])#\d+\b", re.IGNORECASE)


def test_no_page_names_an_issue_number():
    found = [
        f"{page.relative_to(ROOT)}:{number}: {match.group(0)}"
        for page in PAGES
        for number, line in enumerate(page.read_text().splitlines(), 1)
        for match in ISSUE_NUMBER.finditer(line)
    ]
    assert len(PAGES) > 20
    assert not found, found


def test_the_pattern_finds_the_ways_an_issue_is_cited():
    for cited in ("see issue 36", "Issues 26-27", "(#40)", "issue #7"):
        assert ISSUE_NUMBER.search(cited), cited
    for other in ("docs/usage.md#running-the-tests", "colour #1f77b4", "300,000 evaluations", "&#8212;"):
        assert not ISSUE_NUMBER.search(other), other


#: The pages a reader reads: PAGES less the benchmark scripts.
DOCUMENTS = [page for page in PAGES if page.suffix != ".py"]
#: The one page that states how long things took.
PERFORMANCE = ROOT / "docs" / "performance.md"

_NUMBER = r"\d+(?:,\d{3})*(?:\.\d+)?"
#: A duration of a build or a test run: minutes or hours (a range too), a clock
#: reading h:mm:ss, or ten seconds and more. Simulated time is 5 s at most (an
#: evaluation, a 2 s period, dt 0.01 s), so seconds below ten are left alone, and
#: a rate per second (420 eval/s) is no duration.
DURATION = re.compile(
    rf"\b{_NUMBER}(?:\s*(?:-|to)\s*{_NUMBER})?\s*(?:min(?:utes?)?|h(?:ours?)?|hrs?)\b"
    # A clock reading after a date (a run's start, 2026-12-18 16:58:26) is a time of day, not a duration.
    r"|(?<!\d{4}-\d{2}-\d{2} )\b\d{1,2}:\d{2}:\d{2}\b"
    rf"|(?<![\d.,])(?:[1-9]\d+|\d{{1,3}}(?:,\d{{3}})+)(?:\.\d+)?(?:\s*-\s*{_NUMBER})?\s*(?:s|secs?|seconds?)\b",
    re.IGNORECASE,
)


def test_no_page_but_the_performance_page_states_a_duration():
    found = []
    for page in DOCUMENTS:
        if page == PERFORMANCE:
            continue
        text = page.read_text()
        for match in DURATION.finditer(text):
            line = text.count("\n", 0, match.start()) + 1
            found.append(f"{page.relative_to(ROOT)}:{line}: {match.group(0)}")
    assert PERFORMANCE in DOCUMENTS and len(DOCUMENTS) > 20
    assert not found, "state it in docs/performance.md and link there: " + "; ".join(found)


def test_the_duration_pattern_finds_build_and_test_times_not_simulated_ones():
    durations = ("32 min 30 s", "28 min", "40-50 minutes", "2.5 hours", "1 h 20 min", "0:09:56", "in 333 s")
    for duration in durations:
        assert DURATION.search(duration), duration
    for other in (
        "a 5 s evaluation",
        "period 2 s",
        "dt 0.01 s",
        "30 trials",
        "420 eval/s",
        "every 10 ms",
        "10 seeds",
        "16 hex digits",
        "300,000 evaluations",
        "2026-12-18 16:58:26",
    ):
        assert not DURATION.search(other), other


#: A fenced code block, whose lines are neither headings nor links.
FENCE = re.compile(r"^```.*?^```", re.MULTILINE | re.DOTALL)


def markdown_tables(text: str) -> list[list[list[str]]]:
    """Each table of a markdown text outside code blocks: its rows, each a list of cells."""
    tables, rows = [], []
    for line in [*FENCE.sub("", text).splitlines(), ""]:
        if line.startswith("|"):
            rows.append([cell.strip() for cell in line.strip().strip("|").split("|")])
        elif rows:
            tables.append(rows)
            rows = []
    return tables


def test_the_performance_page_is_one_table_whose_rows_give_machine_date_and_command():
    (table,) = markdown_tables(PERFORMANCE.read_text())
    header, rule, *rows = table
    assert set(rule) == {"---"}
    machine, date, command = (header.index(name) for name in ("machine", "date", "command"))
    assert len(rows) > 30
    for row in rows:
        assert len(row) == len(header), row
        assert "core" in row[machine], f"no machine named: {row}"
        assert re.fullmatch(r"\d{4}-\d{2}-\d{2}", row[date]), f"no date: {row}"
        assert re.search(r"`[^`]+`", row[command]), f"no command: {row}"


#: A markdown link or image and its target.
LINK = re.compile(r"!?\[[^\]]*\]\(([^)\s]+)\)")


def anchor(heading: str) -> str:
    """GitHub's anchor of a heading: lower case, punctuation but - and _ dropped, spaces to -."""
    text = re.sub(r"\[([^\]]*)\]\([^)]*\)", r"\1", heading.strip())
    return re.sub(r"[^\w\- ]", "", text.lower()).replace(" ", "-")


def anchors(text: str) -> set[str]:
    """The anchors of a markdown text's headings; a repeated one gets -1, -2, ... as on GitHub."""
    found, seen = set(), {}
    for line in FENCE.sub("", text).splitlines():
        if heading := re.match(r"#{1,6} (.+)", line):
            name = anchor(heading.group(1))
            found.add(f"{name}-{seen[name]}" if name in seen else name)
            seen[name] = seen.get(name, 0) + 1
    return found


def test_the_anchor_follows_githubs_rules():
    assert anchor("The robot (`src/ite/sim/assets/hexapod.xml`)") == "the-robot-srcitesimassetshexapodxml"
    assert anchor("Eq 7's penalty weight, one knob") == "eq-7s-penalty-weight-one-knob"
    assert anchor("Damage (`--damage`, config `damages`)") == "damage---damage-config-damages"
    assert anchor("The reality gap (config `reality_gap`)") == "the-reality-gap-config-reality_gap"
    assert anchors("# A\n```\n# not a heading\n```\n## A\n") == {"a", "a-1"}


def test_every_relative_link_leads_to_a_file_and_its_anchor_to_a_heading():
    broken, checked = [], 0
    for page in DOCUMENTS:
        for target in LINK.findall(FENCE.sub("", page.read_text())):
            if re.match(r"[a-z][a-z0-9+.-]*:", target):  # https:, mailto:
                continue
            path, _, fragment = target.partition("#")
            file = page.parent / path if path else page
            checked += 1
            if not file.exists():
                broken.append(f"{page.relative_to(ROOT)}: {target}: no such file")
            elif fragment and file.suffix == ".md" and fragment not in anchors(file.read_text()):
                broken.append(f"{page.relative_to(ROOT)}: {target}: no such heading in {path or 'the page'}")
    assert checked > 50
    assert not broken, broken
