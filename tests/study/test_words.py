"""Words that cannot contradict the numbers: no page reads an unadjusted interval as an effect the
adjusted test does not show."""

import itertools
import re
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from ite.study import robustness

ROOT = Path(__file__).resolve().parents[2]
#: Phrases that read an interval as an effect, which a line saying "no effect shown" must not hold.
EFFECT_WORDS = (
    "the whole interval lies above 1",
    "the whole interval lies below 1",
    "lower with the modification:",
    "higher with the modification:",
    "walks farther:",
    "needs more trials:",
    "needs fewer trials:",
)


def contradictions(text: str) -> list[str]:
    """The lines (table rows, bullets) that say "no effect shown" beside words that read an effect."""
    return [
        line
        for line in text.splitlines()
        if re.search(r"no effect (is )?shown", line) and any(words in line for words in EFFECT_WORDS)
    ]


def test_the_check_finds_the_contradiction_it_is_for():
    old = (
        "| unit-dm | **not reproduced** (the original fitness walks farther: the whole interval lies "
        "above 1; no effect shown (p 0.08)) |"
    )
    assert contradictions(old) == [old]
    assert contradictions("lower with the modification: x; an effect shown against 1") == []


#: Every page a reader meets: the README, the hand-written docs and every generated page of the snapshot.
PAGES = sorted(
    str(path.relative_to(ROOT))
    for path in [
        ROOT / "README.md",
        *(ROOT / "docs").glob("*.md"),
        *(ROOT / "docs" / "results").rglob("*.md"),
    ]
)


def test_the_pages_checked_hold_the_generated_verdict_pages():
    assert {"docs/results/verdict.md", "docs/results/robustness-verdict.md", "docs/report.md"} <= set(PAGES)


@pytest.mark.parametrize("page", PAGES)
def test_no_committed_page_reads_an_interval_as_an_effect_the_test_does_not_show(page):
    assert contradictions((ROOT / page).read_text()) == []


def test_no_generated_row_reads_an_interval_as_an_effect_the_test_does_not_show():
    # Every kind of interval against every primary p, on each claim: the verdict page's rows and the
    # headline never pair an effect read off the unadjusted interval with "no effect shown".
    ends = [0.3, 0.7, 0.95, 1.05, 1.5, 2.5, 3.5, 4.5, 5.5, 8.0]
    rows = []
    for metric, (low, high), p in itertools.product(
        ("lateral_variance", "iterations", "max_forward"),
        [(a, b) for a, b in itertools.combinations(ends, 2)],
        (0.001, 0.04, 0.2),
    ):
        rows.append(
            {"scenario": "s", "claim": metric, "metric": metric, "ratio": float(np.sqrt(low * high)),
             "ci_low": low, "ci_high": high, "eq_low": low * 1.05, "eq_high": high / 1.05,
             "verdict": "inconclusive", "verdict_study_wide": "inconclusive", "p_holm_scenario": p,
             "p_replicates": p / 3, "p_replicates_holm": p, "p_signflip": 0.06, "equivalent": False,
             "carried_by": "", "n_maps": 5}
        )  # fmt: skip
    for _, row in pd.DataFrame(rows).iterrows():
        line = f"{robustness.headline(row)} | {robustness.row_note(row)}"
        assert contradictions(line) == [], line
