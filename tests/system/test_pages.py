"""What no page a reader opens may hold: issue numbers (a reader cannot see the tracker)."""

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
