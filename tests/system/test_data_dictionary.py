"""docs/results/README.md documents every column the writers write and the snapshot holds, and no other."""

import re
from pathlib import Path

import pandas as pd
import pytest

from ite.study.analysis import STATISTICS_COLUMNS, SUMMARY_COLUMNS
from ite.study.map_comparison import COMPARISON_COLUMNS
from ite.study.robustness import CLAIM_COLUMNS, DAMAGE_COLUMNS, MAP_COLUMNS, REPLICATE_COLUMNS
from ite.study.sources import MAP_PAIR_COLUMNS, SOURCE_COLUMNS
from ite.study.sweep import LAMBDA_STAR_COLUMNS, SWEEP_COLUMNS, ZERO_DOSE_COLUMNS

ROOT = Path(__file__).resolve().parents[2]
RESULTS = ROOT / "docs" / "results"
DICTIONARY = RESULTS / "README.md"
SCENARIO_SUMMARY = "scenarios/*/summary.csv"

#: Each table of the snapshot (its path under docs/results) and the columns its writer writes.
WRITERS: dict[str, tuple[str, ...]] = {
    "summary.csv": SUMMARY_COLUMNS,
    SCENARIO_SUMMARY: SUMMARY_COLUMNS,
    # workflow/scripts/summarize.py inserts ``method`` first for every method other than M-BOA.
    "baselines.csv": ("method", *SUMMARY_COLUMNS),
    "statistics.csv": STATISTICS_COLUMNS,
    "claims.csv": CLAIM_COLUMNS,
    "replicates.csv": REPLICATE_COLUMNS,
    "damages.csv": DAMAGE_COLUMNS,
    "maps.csv": MAP_COLUMNS,
    "sweep.csv": SWEEP_COLUMNS,
    "lambda_star.csv": LAMBDA_STAR_COLUMNS,
    "zero_dose.csv": ZERO_DOSE_COLUMNS,
    "sources.csv": SOURCE_COLUMNS,
    "pareto_sweep.csv": SWEEP_COLUMNS,
    "map_sources.csv": (*MAP_PAIR_COLUMNS, *COMPARISON_COLUMNS),
}
#: Sections that document only what they add: the rest of their columns are in the section named.
INHERITS = {SCENARIO_SUMMARY: "summary.csv", "baselines.csv": "summary.csv", "pareto_sweep.csv": "sweep.csv"}
#: Legacy columns that the dictionary must mark as deprecated.
DEPRECATED = {"claims.csv": ("agrees", "agrees_within")}

HEADING = re.compile(r"^## `([^`]+)`\s*$")
ROW = re.compile(r"^\| `([^`]+)` \|")


def sections(text: str) -> dict[str, list[list[str]]]:
    """File name -> its section's column rows, each a list of cells (column, unit, level, meaning)."""
    out: dict[str, list[list[str]]] = {}
    current = None
    for line in text.splitlines():
        if heading := HEADING.match(line):
            current = heading[1]
            assert current not in out, f"two sections for {current}"
            out[current] = []
        elif line.startswith("## "):
            current = None
        elif current is not None and ROW.match(line):
            cells = [cell.strip() for cell in line.strip().strip("|").split(" | ")]
            out[current].append(cells)
    return out


@pytest.fixture(scope="module")
def dictionary() -> dict[str, list[list[str]]]:
    return sections(DICTIONARY.read_text())


def own_columns(rows: list[list[str]]) -> list[str]:
    return [row[0].strip("`") for row in rows]


def documented(dictionary: dict[str, list[list[str]]], name: str) -> set[str]:
    """The columns documented for the file ``name``: its section's rows and those it inherits."""
    columns = set(own_columns(dictionary[name]))
    if name in INHERITS:
        columns |= documented(dictionary, INHERITS[name])
    return columns


def section_of(path: Path) -> str:
    """The dictionary section of a CSV under docs/results."""
    relative = path.relative_to(RESULTS).as_posix()
    if re.fullmatch(r"scenarios/[^/]+/summary\.csv", relative):
        return SCENARIO_SUMMARY
    return relative


def test_every_section_is_a_table_that_a_writer_writes(dictionary):
    assert set(dictionary) == set(WRITERS)


def test_every_written_column_is_documented(dictionary):
    missing = {}
    for name, columns in WRITERS.items():
        if lacking := [c for c in columns if c not in documented(dictionary, name)]:
            missing[name] = lacking
    assert not missing


def test_no_stale_or_repeated_entry(dictionary):
    for name, rows in dictionary.items():
        columns = own_columns(rows)
        assert len(columns) == len(set(columns)), f"{name}: a column documented twice"
        stale = [c for c in columns if c not in WRITERS[name]]
        assert not stale, f"{name} documents columns no writer writes: {stale}"
        inherited = INHERITS.get(name)
        if inherited is not None:
            twice = set(columns) & documented(dictionary, inherited)
            assert not twice, f"{name} repeats {sorted(twice)} of {inherited}"


def test_every_row_gives_unit_level_and_rule(dictionary):
    for name, rows in dictionary.items():
        for row in rows:
            assert len(row) == 4 and all(row), f"{name}: row {row} is not column | unit | level | meaning"


def test_deprecated_columns_are_marked_and_name_their_replacement(dictionary):
    for name, columns in DEPRECATED.items():
        rows = {row[0].strip("`"): row for row in dictionary[name]}
        for column in columns:
            meaning = rows[column][3]
            assert "**Deprecated**" in meaning, f"{name} {column} is not marked deprecated"
            assert "instead" in meaning, f"{name} {column} names no replacement"


def test_every_committed_csv_column_is_documented(dictionary):
    paths = sorted(RESULTS.rglob("*.csv"))
    assert paths, "no CSV under docs/results"
    for path in paths:
        name = section_of(path)
        assert name in dictionary, f"{path.relative_to(RESULTS)} has no section in the dictionary"
        header = pd.read_csv(path, nrows=0).columns
        missing = [c for c in header if c not in documented(dictionary, name)]
        assert not missing, f"{path.relative_to(RESULTS)}: {missing} not documented"
