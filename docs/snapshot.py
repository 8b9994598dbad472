"""Regenerate docs/results/ and the README's Results section from finished results/.

    python docs/snapshot.py --results results --runs .snakemake/log/*.snakemake.log

copies the base study's per-experiment summaries, statistics, verdict and
Figures 3-7, the robustness study's claims, per-map, per-damage, per-map
quality and sweep tables, each scenario's summary and Figures S3-S5, turns
the first video of Figures 3-4's damages into a small animated GIF, writes
docs/results/SNAPSHOT.md (the commit, the runs with their commands and
configs, the machine; the runs' elapsed times are printed for
docs/performance.md, the one page that states durations) and rewrites the README's and the report's results
blocks, and the finding in both, from those files. The scale of each study is
read from the results themselves. A run whose command or configs name a file
outside the repository is refused: the snapshot must be rerunnable from the
repository alone. tests/system/test_snapshot.py checks that the README's
blocks are what this script makes of the committed CSVs, and that every
file it links exists.
"""

from __future__ import annotations

import argparse
import os
import platform
import re
import shutil
import subprocess
from collections.abc import Mapping
from pathlib import Path

import pandas as pd

from ite.study.sweep import lambda_text, point_label, point_name, study_star

ROOT = Path(__file__).resolve().parents[1]
SNAPSHOT = ROOT / "docs" / "results"
REPORT = ROOT / "docs" / "report.md"
START, END = "<!-- results: start (docs/snapshot.py writes this block) -->", "<!-- results: end -->"
FINDING_START, FINDING_END = (
    "<!-- finding: start (docs/snapshot.py writes this block) -->",
    "<!-- finding: end -->",
)
FIRST_START = "<!-- first screen: start (docs/snapshot.py writes this block) -->"
FIRST_END = "<!-- first screen: end -->"
#: The grid's symbol for each verdict.
SYMBOLS = {"reproduced": "✓", "not reproduced": "✗", "opposite": "⇄", "inconclusive": "?"}
#: What each claim's verdict says, in the first screen's words.
VERDICT_WORDS = {
    "lateral_variance": {
        "reproduced": "four-fold shown",
        "not reproduced": "four-fold ruled out",
        "inconclusive": "four-fold neither shown nor ruled out",
        "opposite": "higher with the modification",
    },
    "iterations": {
        "reproduced": "the same number of trials shown",
        "not reproduced": "the number of trials changed",
        "inconclusive": "whether the trials change undecided",
        "opposite": "the number of trials changed",
    },
    "max_forward": {
        "reproduced": "the modification walks farther",
        "not reproduced": "a gain above 25 % ruled out",
        "inconclusive": "a gain neither shown nor ruled out",
        "opposite": "the original walks farther",
    },
}
SUPPLEMENT_START = "<!-- supplement: start (docs/snapshot.py writes this block) -->"
SUPPLEMENT_END = "<!-- supplement: end -->"
FIGURES = ("fig5_iterations", "fig6_distance", "fig7_variance")
#: The base study's figures that exist only where it ran the baselines.
BASELINE_FIGURES = ("figS2_baselines",)
#: The robustness study's tables copied as they are (claims.csv is copied too).
ROBUSTNESS_TABLES = (
    "replicates.csv",
    "damages.csv",
    "maps.csv",
    "sweep.csv",
    "lambda_star.csv",
    "zero_dose.csv",
    "sources.csv",
    "pareto_sweep.csv",
)
ROBUSTNESS_FIGURES = ("figS5_sweep", "figS4_robustness", "figS3_map_measures")
#: What the robustness study writes only where it has scenarios of maps extracted from Pareto maps
#: beside dedicated twins: copied where the run made them.
SOURCE_OUTPUTS = ("map_sources.csv", "figS6_sources.png")
CLAIM_NAMES = {
    "lateral_variance": "lateral variance about 4x lower with the modification",
    "iterations": "iterations not significantly affected",
    "max_forward": "farther forward with the modification",
}
SHORT_NAMES = {
    "lateral_variance": "lateral variance 4x lower",
    "iterations": "trials about the same",
    "max_forward": "farther with the modification",
}
#: The finding's word for each claim's measure, in the claims' order.
MEASURE_WORDS = {"lateral_variance": "lateral variance", "iterations": "trials", "max_forward": "distance"}
#: A map-level interval's method, as claims.csv and lambda_star.csv name it, in words.
METHOD_WORDS = {"t-welch": "Welch t", "t-paired": "paired t", "t-unpaired": "pooled two-sample t"}
#: What the paper reports for each claim, as a ratio original / modified.
PAPER_SAYS = {
    "lateral_variance": "about 4 (the project's band 3-5)",
    "iterations": "about 1 (no significant change)",
    "max_forward": 'below 1 ("better results")',
}
#: The commands that make this snapshot in a fresh clone, from the repository's files alone.
REGENERATE = (
    "In a fresh clone of the commit named above, from its root (every file named is in the repository):",
    "",
    "```bash",
    "python3 -m venv .venv && .venv/bin/pip install -e .",
    ".venv/bin/snakemake --cores 2 --configfile config/snapshot-main.yaml",
    ".venv/bin/snakemake --cores 2 --configfile config/robustness-shared-maps.yaml \\",
    "    config/robustness-units.yaml config/robustness-snapshot.yaml config/robustness-pareto.yaml",
    ".venv/bin/python docs/snapshot.py --results results --runs .snakemake/log/*.snakemake.log",
    "```",
    "",
    "Both runs restore the maps the project ships (`maps/`) and build none. The tables and the "
    "per-experiment summaries come out the same bytes on the kind of CPU that made them; on another, "
    "their numbers may differ in the last bits, every trial count and verdict the same "
    "([replication-notes.md](../replication-notes.md#so-is-the-cpu-in-the-last-bits)). The figures' "
    "PNGs and the GIF may differ in their last bits with the matplotlib and ffmpeg releases.",
)
#: The snapshot's data dictionary (every column of every table), which a regeneration keeps.
DICTIONARY = "README.md"
GIF_WIDTH = 480
GIF_FPS = 10


def _listed(words: list[str], conjunction: str) -> str:
    """Words as a list in prose: ``a``, ``a and b``, ``a, b and c`` (or ``or``)."""
    return words[0] if len(words) == 1 else f"{', '.join(words[:-1])} {conjunction} {words[-1]}"


def _either(values) -> str:
    """Distinct numbers in words, smallest first: ``5``, ``5 or 10``, ``5, 7 or 10``."""
    return _listed([str(value) for value in sorted(set(values))], "or")


def _map_counts(table: pd.DataFrame) -> str:
    """The numbers of maps per fitness a table's rows rest on, in words (:func:`_either`)."""
    return _either(table["n_maps"])


def _number(value: float) -> str:
    # Two decimals near 1, three significant digits for the millimetre reading's tens.
    return f"{value:.2f}" if abs(value) < 10 else f"{value:#.3g}".rstrip(".")


def _ratio(ratio: float, low: float, high: float) -> str:
    return f"{_number(ratio)} [{_number(low)}, {_number(high)}]"


def base_rows(snapshot: Path) -> list[str]:
    """The base study's table: one map per fitness, so every interval is conditional on it."""
    from ite.study.claims import assess, verdict_note

    statistics = pd.read_csv(snapshot / "statistics.csv")
    summary = pd.read_csv(snapshot / "summary.csv")
    rows = []
    for assessment in assess(summary, statistics):
        note = verdict_note(assessment)
        rows.append(
            f"| {CLAIM_NAMES[assessment.metric]} | {PAPER_SAYS[assessment.metric]} | "
            f"{assessment.mean_original:.4g} | {assessment.mean_modified:.4g} | "
            f"{_ratio(assessment.pooled_ratio, assessment.within_low, assessment.within_high)} | "
            f"{assessment.p_experiments:.2g} | {assessment.verdict}{f' ({note})' if note else ''} |"
        )
    return rows


def _method_words(snapshot: Path) -> str:
    """The primary interval, in words, as claims.csv records it."""
    method = pd.read_csv(snapshot / "claims.csv")["ci_method"].iloc[0]
    return f"{METHOD_WORDS.get(method, method)} on the per-map log means"


def base_table(snapshot: Path) -> list[str]:
    """The base study's table with its header."""
    return [
        "| claim | the paper: ratio original / modified | this replication: original | modified "
        "| ratio of means [95 % CI, conditional on the maps] | p (paired Wilcoxon) "
        "| verdict, conditional on one map |",
        "| --- | --- | --- | --- | --- | --- | --- |",
        *base_rows(snapshot),
    ]


def _cell(row: pd.Series) -> str:
    from ite.study.robustness import headline

    return f"**{row['verdict']}**, {_ratio(row['ratio'], row['ci_low'], row['ci_high'])}: {headline(row)}"


#: The points of the sweep added after seeing the first points' results (metres, centimetres and
#: millimetres, and the weights 0.8 / 0.2, came first, in 8db5876), with the commit that added each:
#: they locate the curve and test no hypothesis fixed in advance, and the report's Table 1 says so.
EXPLORATORY = {"unit-dm": "294b08b", "unit-3.16": "294b08b", "unit-31.6": "294b08b", "unit-24": "64f32f7"}


def sweep_rows(snapshot: Path, mark_exploratory: bool = False) -> list[str]:
    """The headline table: one row per point of the sweep, one cell per claim (at most ten words each).

    With ``mark_exploratory`` (the report's Table 1) a point of :data:`EXPLORATORY` is marked so
    after its name.
    """
    from ite.study.analysis import CLAIMS

    sweep = pd.read_csv(snapshot / "sweep.csv")
    claims = pd.read_csv(snapshot / "claims.csv").set_index(["scenario", "metric"], drop=False)
    lines = [
        "| point of eq 7 | maps | " + " | ".join(SHORT_NAMES[c["metric"]] for c in CLAIMS) + " |",
        "| --- | --- |" + " --- |" * len(CLAIMS),
    ]
    for _, point in sweep.drop_duplicates("scenario").iterrows():
        cells = [_cell(claims.loc[(point["scenario"], c["metric"])]) for c in CLAIMS]
        maps = int(claims.loc[(point["scenario"], "lateral_variance"), "n_maps"])
        name = point_name(point)
        if mark_exploratory and point["scenario"] in EXPLORATORY:
            name += ", exploratory"
        lines.append(f"| {name} | {maps} | " + " | ".join(cells) + " |")
    return lines


def placebos(snapshot: Path) -> list[str]:
    """The scenarios that compare the original fitness with itself: those that adapt no modified map
    (``maps.csv`` lists each map's scenarios)."""
    from ite.study.map_sharing import maps_by_scenario

    users = maps_by_scenario(pd.read_csv(snapshot / "maps.csv"))
    return [scenario for scenario, variants in users.items() if set(variants) == {"original"}]


def _dedicated(maps: pd.DataFrame) -> pd.DataFrame:
    """The maps MAP-Elites built for their fitness: ``maps.csv`` without those extracted from Pareto maps."""
    return maps[maps["source"].isna()] if "source" in maps else maps


def check_scenarios(snapshot: Path) -> list[str]:
    """The scenarios that adapt maps extracted from Pareto maps: a check of that method, whose claims
    rows are no evidence on the paper's claims beside the study's dedicated maps (``maps.csv``)."""
    from ite.study.map_sharing import maps_by_scenario

    maps = pd.read_csv(snapshot / "maps.csv")
    if "source" not in maps:
        return []
    dedicated = maps_by_scenario(_dedicated(maps))
    return [name for name in maps_by_scenario(maps[maps["source"].notna()]) if name not in dedicated]


def study_claims(snapshot: Path, checks: list[str] | None = None) -> pd.DataFrame:
    """``claims.csv`` without the rows of ``checks`` (:func:`check_scenarios` unless given): the study of
    the paper's claims."""
    claims = pd.read_csv(snapshot / "claims.csv")
    return claims[~claims["scenario"].isin(check_scenarios(snapshot) if checks is None else checks)]


def other_rows(snapshot: Path) -> list[str]:
    """The scenarios that are no point of the sweep, in the same short form; a placebo named so."""
    from ite.study.analysis import CLAIMS

    claims = pd.read_csv(snapshot / "claims.csv")
    points = set(pd.read_csv(snapshot / "sweep.csv")["scenario"])
    # The scenarios of extracted maps belong with the Pareto check, not with the study's other choices.
    for name, column in (("pareto_sweep.csv", "scenario"), ("sources.csv", "scenario")):
        if (snapshot / name).exists():
            points |= set(pd.read_csv(snapshot / name)[column])
    lines = [
        "| scenario | maps | " + " | ".join(SHORT_NAMES[c["metric"]] for c in CLAIMS) + " |",
        "| --- | --- |" + " --- |" * len(CLAIMS),
    ]
    control = set(placebos(snapshot))
    for scenario, part in claims.groupby("scenario", sort=False):
        if scenario in points:
            continue
        part = part.set_index("metric", drop=False)
        cells = [_cell(part.loc[c["metric"]]) for c in CLAIMS]
        name = (
            f"{scenario} (original against original: no true difference)" if scenario in control else scenario
        )
        lines.append(f"| {name} | {int(part['n_maps'].iloc[0])} | " + " | ".join(cells) + " |")
    return lines


def claims_held_words(verdicts: Mapping[str, str]) -> str:
    """Which of the three claims hold at a point, which fail and which stay undecided, in words.

    ``verdicts``: metric -> verdict, for the metrics of :data:`MEASURE_WORDS`.
    """
    from ite.study.analysis import REPRODUCED

    held = [name for metric, name in MEASURE_WORDS.items() if verdicts[metric] == REPRODUCED]
    missing = [name for name in MEASURE_WORDS.values() if name not in held]
    if len(held) == len(MEASURE_WORDS):
        together = "all three claims hold there"
    elif not held:
        together = "none of the three claims holds there"
    elif len(held) == 1:
        together = f"only the {held[0]} claim holds there"
    else:
        together = f"the {held[0]} and {held[1]} claims hold there, not the {missing[0]} one"
    # Which of the others fail and which stay undecided: "not held" alone hides that difference.
    fates = []
    for fate, kinds in (("fail", ("not reproduced", "opposite")), ("undecided", ("inconclusive",))):
        names = [name for metric, name in MEASURE_WORDS.items() if verdicts[metric] in kinds]
        if names:
            listed = _listed(names, "and")
            plural = len(names) > 1
            if fate == "fail":
                verb = "fail" if plural else "fails"
            else:
                verb = "are undecided" if plural else "is undecided"
            fates.append(f"the {listed} claim{'s' if plural else ''} {verb}")
    return together + (f" ({'; '.join(fates)})" if fates else "")


def finding(snapshot: Path) -> str:
    """Where four-fold lies along eq 7's penalty weight, and what the other claims do there, in words."""
    from ite.study.analysis import REPRODUCED
    from ite.study.sweep import nearest_point

    sweep = pd.read_csv(snapshot / "sweep.csv")
    star = study_star(pd.read_csv(snapshot / "lambda_star.csv"))
    points = sweep.drop_duplicates("scenario")
    on_curve = sweep[sweep["on_curve"].astype(bool)]
    curve = on_curve.drop_duplicates("scenario")
    maps = _map_counts(sweep)
    # "at" keeps a numeric unit's label (1/31.6 m) apart from its lambda.
    named = ", ".join(f"{point_label(p)} at {lambda_text(p.penalty_weight)}" for _, p in curve.iterrows())
    scale = (
        f"Along eq 7's penalty weight lambda = s w_v / w_d ({len(curve)} points: {named}; {maps} maps of "
        "300,000 evaluations per fitness at each)"
    )
    if pd.isna(star["estimate"]):
        return (
            f"**Where four-fold lies.** {scale}, the lateral-variance ratio crosses 4 at no measured point."
        )
    low = f"below {lambda_text(star['lambda_min'])}" if star["below_range"] else lambda_text(star["ci_low"])
    high = f"above {lambda_text(star['lambda_max'])}" if star["above_range"] else lambda_text(star["ci_high"])
    metre = curve[curve["scenario"] == "paper"]
    times = ""
    if len(metre):
        factor = star["estimate"] / float(metre["penalty_weight"].iloc[0])
        times = f", {factor:.3g} times the metre reading's"
    method = METHOD_WORDS.get(star["method"], star["method"])
    labels = {p["scenario"]: point_label(p) for _, p in curve.iterrows()}
    bracket = [labels.get(star[end], star[end]) for end in ("bracket_low", "bracket_high")]
    nearest = nearest_point(points, float(star["estimate"]))
    rows = sweep[sweep["scenario"] == nearest].set_index("metric")
    point = points[points["scenario"] == nearest].iloc[0]
    parts = []
    for metric, name in MEASURE_WORDS.items():
        row = rows.loc[metric]
        parts.append(f"{name} {_ratio(row['ratio'], row['ci_low'], row['ci_high'])} ({row['verdict']})")
    together = claims_held_words(rows["verdict"].to_dict())
    readings = ", ".join(
        f"{_ratio(p['ratio'], p['ci_low'], p['ci_high'])} ({point_label(p)})"
        for _, p in on_curve[on_curve["metric"] == "lateral_variance"].iterrows()
    )
    counts = []
    for number, metric in enumerate(MEASURE_WORDS, start=1):
        of_claim = on_curve[on_curve["metric"] == metric]
        units = [point_label(p) for _, p in of_claim[of_claim["verdict"] == REPRODUCED].iterrows()]
        counts.append(f"claim {number} at {', '.join(units) if units else 'none'}")
    summary = (
        f" The lateral-variance ratio original / modified at each point is {readings}; reproduced along the "
        f"curve: {'; '.join(counts)}."
    )
    return (
        f"**Where four-fold lies.** {scale}, the lateral-variance ratio original / modified reaches the "
        f"paper's four at **lambda = {lambda_text(star['estimate'])} [95 % interval {low}, {high}]**{times} "
        f"(interpolated between {bracket[0]} and {bracket[1]}; {method}). At the measured "
        f"point nearest it, {point_name(point)}: "
        f"{'; '.join(parts)}: {together}.{summary}"
    )


def _zero_dose_lateral(snapshot: Path) -> pd.DataFrame:
    """``zero_dose.csv``'s lateral-variance rows, by the point's lambda (none without the file)."""
    path = snapshot / "zero_dose.csv"
    if not path.exists():
        return pd.DataFrame(columns=["point", "metric", "penalty_weight"])
    table = pd.read_csv(path)
    return table[table["metric"] == "lateral_variance"].sort_values("penalty_weight", kind="stable")


def zero_dose_rows(snapshot: Path) -> list[str]:
    """The zero dose against each point of the curve, lateral variance: how much of each point's
    effect comes without the penalty, and what the penalty adds (``zero_dose.csv``); none without it."""
    table = _zero_dose_lateral(snapshot)
    if table.empty:
        return []
    points = pd.read_csv(snapshot / "sweep.csv").drop_duplicates("scenario").set_index("scenario")
    lines = [
        "| curve point | original maps | lateral-variance ratio original / modified: no penalty | "
        "at the point | share without the penalty | the penalty's own effect, no penalty / point "
        "[95 % CI, Welch] |",
        "| --- | --- | --- | --- | --- | --- |",
    ]
    for row in table.itertuples():
        lines.append(
            f"| {point_label(points.loc[row.point])} (lambda {lambda_text(row.penalty_weight)}) | "
            f"{row.n_original} | {_number(row.ratio_zero)} | {_number(row.ratio_point)} | "
            f"{100 * row.share:.0f} % | {_ratio(row.penalty_ratio, row.penalty_low, row.penalty_high)} |"
        )
    return lines


def zero_dose_words(snapshot: Path) -> str:
    """The zero dose at the curve's lowest point, in one sentence (empty without a zero dose)."""
    table = _zero_dose_lateral(snapshot)
    if table.empty:
        return ""
    first = table.iloc[0]
    points = pd.read_csv(snapshot / "sweep.csv").drop_duplicates("scenario").set_index("scenario")
    name = point_name(points.loc[first["point"]])
    low, high = first["penalty_low"], first["penalty_high"]
    if low > 1:
        penalty = "the penalty itself lowers the lateral variance further, the interval wholly above 1"
    elif high < 1:
        penalty = "with the penalty the lateral variance is higher, the interval wholly below 1"
    else:
        penalty = "the penalty's own effect is not shown: its interval holds 1"
    share = f"{100 * first['share']:.0f} % of the point's log ratio"
    # The share is a point estimate: above 100 % it says "more" only where the penalty's own interval
    # lies wholly below 1, and "about the same" where that interval holds 1.
    if first["share"] < 1 or low > 1:
        gives = f"already gives {share}"
    elif high < 1:
        gives = f"lowers the lateral variance more ({share})"
    else:
        gives = f"gives about the same lateral-variance ratio ({share})"
    return (
        f"At the curve's lowest point, {name}, eq 7 without its penalty {gives}: the ratio original / "
        f"modified is {_number(first['ratio_zero'])} without the penalty and {_number(first['ratio_point'])} "
        f"with it, over the {int(first['n_original'])} original maps both adapt. What it has comes from "
        "taking the maximum forward position instead of the position at 5 s. No penalty / "
        f"{point_label(points.loc[first['point']])}: {_ratio(first['penalty_ratio'], low, high)}, {penalty}."
    )


def _percent_farther(ratio: float) -> str:
    """How much farther one fitness's answers walk, from a distance ratio original / modified."""
    if ratio >= 1:
        return f"the original fitness's answers walk {100 * (ratio - 1):.0f} % farther"
    return f"the modification's answers walk {100 * (1 / ratio - 1):.0f} % farther"


def zero_dose_clause(snapshot: Path, point: str) -> str:
    """What eq 7 without its penalty does at ``point``'s lateral variance, in a sentence led by a space
    (empty without ``zero_dose.csv`` or a row for the point)."""
    table = _zero_dose_lateral(snapshot)
    rows = table[table["point"] == point]
    if rows.empty:
        return ""
    row = rows.iloc[0]
    own = _ratio(row["penalty_ratio"], row["penalty_low"], row["penalty_high"])
    # Both ratios over the original maps the two share: the zero dose may have fewer maps than the reading.
    over = (
        f"{_number(row['ratio_zero'])} against this reading's {_number(row['ratio_point'])}, over the "
        f"{int(row['n_original'])} original maps the two share"
    )
    if row["penalty_low"] <= 1 <= row["penalty_high"]:
        return (
            f" Eq 7 without its penalty gives about the same ratio ({over}); the penalty's own effect, no "
            f"penalty / this reading, is {own}, none shown: here the penalty adds nothing shown to what "
            "scoring the farthest point reached, instead of the position at 5 s, already does."
        )
    side = "lowers it further" if row["penalty_low"] > 1 else "raises it"
    return (
        f" Eq 7 without its penalty gives a ratio of {over}; the penalty itself {side}: no penalty / "
        f"this reading {own}."
    )


def first_screen(snapshot: Path, links: str = "docs/results") -> str:
    """The README's first screen: the finding in three sentences, then one grid of the sweep's verdicts."""
    from ite.study.analysis import CLAIMS, REPRODUCED
    from ite.study.sweep import nearest_point

    sweep = pd.read_csv(snapshot / "sweep.csv")
    claims = study_claims(snapshot)
    star = study_star(pd.read_csv(snapshot / "lambda_star.csv"))
    by = claims.set_index(["scenario", "metric"])
    points = sweep.drop_duplicates("scenario")

    def reading(scenario: str, metric: str) -> str:
        row = by.loc[(scenario, metric)]
        words = VERDICT_WORDS[metric][row["verdict"]]
        if metric == "iterations" and bool(row["effect_shown"]):
            # Ratios original / modified below 1: the modified map needs more trials.
            words = (
                "more trials with the modification"
                if row["ratio"] < 1
                else "fewer trials with the modification"
            )
        return f"{_ratio(row['ratio'], row['ci_low'], row['ci_high'])}, {words}"

    maps = _map_counts(claims)
    sentences = []
    if "paper" in set(points["scenario"]):
        weight = lambda_text(points.loc[points["scenario"] == "paper", "penalty_weight"].iloc[0])
        lateral = by.loc[("paper", "lateral_variance")]
        count = int(lateral["n_maps"])
        # "Lowers" only where the effect against 1 is shown; a ratio above 1 alone may be noise.
        if not bool(lateral["effect_shown"]):
            change = "the lateral-variance ratio original / modified is, with no effect shown,"
        elif lateral["ratio"] > 1:
            change = "the modification lowers the lateral variance by a ratio of"
        else:
            change = "the modification raises the lateral variance, a ratio original / modified of"
        sentences.append(
            f"**In metres, this study's default reading of eq 7** (lambda {weight}; {count} maps of 300,000 "
            f"evaluations per fitness), {change} "
            f"{reading('paper', 'lateral_variance')}; trials {reading('paper', 'iterations')}; distance "
            f"{reading('paper', 'max_forward')}.{zero_dose_clause(snapshot, 'paper')}"
        )
    if pd.notna(star["estimate"]):
        nearest = nearest_point(points, float(star["estimate"]))
        point = points[points["scenario"] == nearest].iloc[0]
        distance = by.loc[(nearest, "max_forward")]
        labels = {p["scenario"]: point_label(p) for _, p in points.iterrows()}
        factor = ""
        if "paper" in labels:
            weight = float(points.loc[points["scenario"] == "paper", "penalty_weight"].iloc[0])
            factor = f", {star['estimate'] / weight:.3g} times the metre reading's"
        sentences.append(
            "**Four-fold needs a heavier penalty**: the ratio reaches 4 at lambda "
            f"{lambda_text(star['estimate'])} [95 % interval {lambda_text(star['ci_low'])}, "
            f"{lambda_text(star['ci_high'])}]{factor}, interpolated between "
            f"{labels.get(star['bracket_low'], star['bracket_low'])} and "
            f"{labels.get(star['bracket_high'], star['bracket_high'])}; at the measured point nearest it, "
            f"{point_name(point)}, the lateral variance is {reading(nearest, 'lateral_variance')}; trials "
            f"{reading(nearest, 'iterations')}; and {_percent_farther(float(distance['ratio']))} "
            f"({_ratio(distance['ratio'], distance['ci_low'], distance['ci_high'])}): "
            f"{claims_held_words(by.loc[nearest]['verdict'].to_dict())}."
        )
    # A placebo compares the original fitness with itself: no claim of the paper's is about it.
    claims = claims[~claims["scenario"].isin(placebos(snapshot))]
    held = claims[claims["verdict"] == REPRODUCED].groupby("scenario")["claim"].count()
    together = sorted(held[held >= 2].index)
    scenarios = claims["scenario"].nunique()
    if together:
        both = f"two or more of the paper's three claims hold together in {', '.join(together)}"
    else:
        both = (
            f"in none of the {scenarios} scenarios measured do two of the paper's three claims hold together"
        )
    sentences.append(
        f"**{both[0].upper() + both[1:]}** ({maps} maps per fitness each). The paper's are eq 7's weights "
        "0.6 / 0.4, the 300,000 evaluations, 10 experiments per lost leg and M-BOA's settings; the unit of "
        'length (the paper gives none), the bands 3-5 for "four times" and 0.8-1.25 for "about the same", '
        "the simulated robot and its reality gap are this study's."
    )
    header = "| point of eq 7 | maps | " + " | ".join(SHORT_NAMES[c["metric"]] for c in CLAIMS) + " |"
    lines = [FIRST_START, "## The finding", ""]
    for sentence in sentences:
        lines += [sentence, ""]
    lines += [header, "| --- | --- |" + " --- |" * len(CLAIMS)]
    for _, point in points.sort_values("penalty_weight").iterrows():
        cells = []
        for claim in CLAIMS:
            row = by.loc[(point["scenario"], claim["metric"])]
            cells.append(f"{SYMBOLS[row['verdict']]} {_number(row['ratio'])}")
        maps_here = int(by.loc[(point["scenario"], "lateral_variance"), "n_maps"])
        lines.append(f"| {point_name(point)} | {maps_here} | " + " | ".join(cells) + " |")
    legend = ", ".join(f"{symbol} {verdict}" for verdict, symbol in SYMBOLS.items())
    lines += [
        "",
        f"Each cell: the verdict ({legend}) and the map-level ratio original / modified. The rule of each "
        f"claim, every interval and p: [robustness-verdict.md]({links}/robustness-verdict.md); the other "
        "scenarios and the details: [Results](#results) below.",
        "",
        f"![figS5_sweep]({links}/figS5_sweep.png)",
        readme_caption("figS5_sweep", snapshot),
        FIRST_END,
    ]
    return "\n".join(lines)


def results_block(snapshot: Path = SNAPSHOT, links: str = "docs/results") -> str:
    """The README's Results section, made from the snapshot's own files only.

    ``links`` is the snapshot folder as the page that holds the block sees it
    (``results`` from docs/report.md).
    """
    scale = (snapshot / "scale.txt").read_text().strip()
    lines = [START, "## Results", ""]
    if (snapshot / "claims.csv").exists():
        robustness_scale = (snapshot / "robustness-scale.txt").read_text().strip()
        lines += [
            f"**Eq 7's penalty weight is one knob.** {robustness_scale} Each cell: the verdict by the "
            "claim's rule, the map-level ratio original / modified with its 95 % interval "
            f"({_method_words(snapshot)}), and what it rests on. The rules, the primary p and every "
            f"scenario's explanation: [robustness-verdict.md]({links}/robustness-verdict.md); every "
            f"number: [claims.csv]({links}/claims.csv).",
            "",
        ]
        if (snapshot / "sweep.csv").exists():
            lines += [*sweep_rows(snapshot), "", f"![figS5_sweep]({links}/figS5_sweep.png)"]
            lines += [readme_caption("figS5_sweep", snapshot), ""]
            lines += [finding(snapshot), ""]
        lines += [
            "**The study's other choices** (eq 7 in metres unless the name says otherwise):",
            "",
            *other_rows(snapshot),
            "",
        ]
    lines += [
        f"**One map per fitness.** From the committed snapshot in [docs/results/]({links}/SNAPSHOT.md). "
        f"{scale} With one map per fitness no map-level interval exists: each interval below is "
        "conditional on these two maps (experiments resampled within each damage) and says nothing "
        "of another map seed. The paired Wilcoxon test tests the median of the paired differences, "
        "not the ratio of the means, so it can call significant what the interval does not, or the "
        "reverse.",
        "",
        *base_table(snapshot),
        "",
        "The full verdict, with the paper's words, per damage and leaving one damage out: "
        f"[verdict.md]({links}/verdict.md); every experiment: [summary.csv]({links}/summary.csv).",
        "",
    ]
    names = [*sorted(p.stem for p in snapshot.glob("fig[34]_paths_*.png")), *FIGURES]
    names += [n for n in BASELINE_FIGURES + ROBUSTNESS_FIGURES[1:] if (snapshot / f"{n}.png").exists()]
    for name in names:
        # The caption on the line below its image: one paragraph, so the caption sits under it.
        lines += [f"![{name}]({links}/{name}.png)", readme_caption(name, snapshot), ""]
    gifs = sorted(snapshot.glob("*.gif"))
    if gifs:
        lines += [
            "",
            f"![{gifs[0].stem}]({links}/{gifs[0].name})",
            "",
            (snapshot / "gif.txt").read_text().strip(),
        ]
    lines.append(END)
    return "\n".join(lines)


def finding_block(snapshot: Path = SNAPSHOT) -> str:
    """The finding, between its markers (empty of words where the snapshot has no sweep)."""
    text = finding(snapshot) if (snapshot / "lambda_star.csv").exists() else ""
    return "\n".join([FINDING_START, text, FINDING_END])


def _base_scope(snapshot: Path) -> str:
    from ite.figures.captions import map_scope

    return map_scope(pd.read_csv(snapshot / "summary.csv")["map_seed"], "m")


#: What each figure of the README shows, before its scale (:func:`readme_caption`).
README_WORDS = {
    "fig3": "Figure 3. The paths of M-BOA's answers after losing {damage}, original (a) and modified (b)",
    "fig4": "Figure 4. The paths of M-BOA's answers after losing {damage}, original (a) and modified (b)",
    "fig5_iterations": "Figure 5. Trials to adapt, per damage and over all damages",
    "fig6_distance": "Figure 6. Maximum distance forward, per damage and over all damages",
    "fig7_variance": "Figure 7. Lateral variance (mean x^2), per damage and over all damages",
    "figS2_baselines": "Figure S2. M-BOA against the tripod, the map's best gait and random elites",
    "figS5_sweep": "Figure S5. The three claims along eq 7's penalty weight lambda",
    "figS4_robustness": "Figure S4. The three claims in every scenario",
    "figS3_map_measures": "Figure S3. The elites' lateral variance and forward distance per reading of eq 7",
}


def readme_caption(name: str, snapshot: Path) -> str:
    """One line under a README figure: what it shows and its scale (maps, map seeds, reading of eq 7)."""
    if name == "figS5_sweep":
        sweep = pd.read_csv(snapshot / "sweep.csv")
        maps = _map_counts(sweep)
        points = sweep["scenario"].nunique()
        return f"*{README_WORDS[name]}: {points} points of eq 7, {maps} maps per fitness at each.*"
    if name == "figS4_robustness":
        claims = study_claims(snapshot)
        maps = _map_counts(claims)
        return (
            f"*{README_WORDS[name]}: {claims['scenario'].nunique()} scenarios, {maps} maps per fitness each.*"
        )
    if name == "figS3_map_measures":
        maps = _dedicated(pd.read_csv(snapshot / "maps.csv"))
        seeds = _seeds(maps["map_seed"])
        return (
            f"*{README_WORDS[name]}: {len(maps)} maps of 300,000 evaluations ({seeds}), each kind "
            "pooled over its seeds.*"
        )
    key = name[:4] if name.startswith(("fig3", "fig4")) else name
    damage = name.rsplit("_", 1)[-1].replace("leg", "leg ")
    words = README_WORDS[key].format(damage=damage)
    return f"*{words}: {_base_scope(snapshot)}.*"


def shared_words(snapshot: Path) -> str:
    """Which of Table 2's scenarios adapt a sweep point's maps again, in a sentence each ('' if none)."""
    from ite.study.map_sharing import maps_by_scenario

    maps = pd.read_csv(snapshot / "maps.csv")
    sweep = pd.read_csv(snapshot / "sweep.csv")
    points = list(dict.fromkeys(sweep["scenario"]))
    owners = {scenario: of.get("modified") for scenario, of in maps_by_scenario(maps).items()}
    claims = pd.read_csv(snapshot / "claims.csv")
    others = [name for name in dict.fromkeys(claims["scenario"]) if name not in points]
    words = []
    for point in points:
        mine = owners.get(point) or set()
        name = point_name(sweep[sweep["scenario"] == point].iloc[0])
        # Equal sets first, then sets that are some of the point's maps (five map seeds of its ten).
        for equal in (True, False):
            again = [
                other
                for other in others
                if owners.get(other) and (owners[other] == mine if equal else owners[other] < mine)
            ]
            if not again:
                continue
            verb = "adapts" if len(again) == 1 else "adapt"
            if equal:
                which = f"the maps of {name}"
            else:
                which = f"{_either(len(owners[other]) for other in again)} of the {len(mine)} maps of {name}"
            words.append(
                f"{', '.join(again)} {verb} again, under other settings, {which}: re-adaptations of the "
                "same maps, not replications."
            )
    return " ".join(words) + (" " if words else "")


def held_out_words(snapshot: Path) -> str:
    """Whether the curve without the measured point nearest four-fold foresaw that point, in a
    paragraph ('' where lambda* has no estimate or its nearest point is an end of the curve)."""
    from ite.study.sweep import held_out_point, nearest_point

    sweep = pd.read_csv(snapshot / "sweep.csv")
    star = study_star(pd.read_csv(snapshot / "lambda_star.csv"))
    if pd.isna(star["estimate"]):
        return ""
    points = sweep.drop_duplicates("scenario")
    nearest = nearest_point(points, float(star["estimate"]))
    replicates = pd.read_csv(snapshot / "replicates.csv")
    held = held_out_point(replicates, points, nearest, method=star["method"], level=float(star["level"]))
    if held is None:
        return ""
    names = {p["scenario"]: point_name(p) for _, p in points.iterrows()}
    before, after = held["between"].split(";")
    inside = "inside" if held["measured_inside"] else "outside"
    holds = "holds" if held["lambda_inside"] else "does not hold"
    if pd.isna(held["star_without"]):
        without = "without it the curve does not cross 4"
    else:
        without = (
            f"without it, lambda* is {lambda_text(held['star_without'])} "
            f"[{lambda_text(held['star_without_low'])}, {lambda_text(held['star_without_high'])}], "
            f"an interval that {holds} its lambda {lambda_text(held['penalty_weight'])}"
        )
    return (
        f"The curve's check on a point it did not see: with {names[nearest]} left out, its neighbours "
        f"{names[before]} and {names[after]} interpolate a lateral-variance ratio of "
        f"{_ratio(held['interpolated'], held['interpolated_low'], held['interpolated_high'])} at its lambda, "
        f"and it measures {_ratio(held['measured'], held['measured_low'], held['measured_high'])}, {inside} "
        f"that interval; {without} ({METHOD_WORDS.get(held['method'], held['method'])}, "
        f"{100 * held['level']:.0f} % intervals)."
    )


def zero_dose_section(snapshot: Path, links: str) -> list[str]:
    """The report's zero dose: its sentence and Table 1b, each followed by a blank line; none without it."""
    rows = zero_dose_rows(snapshot)
    if not rows:
        return []
    return [
        "### The zero dose",
        "",
        zero_dose_words(snapshot),
        "",
        "Table 1b. Eq 7 without its penalty (`lambda` 0) against each point of the curve, lateral variance, "
        "over the original maps both adapt: the ratios original / modified, the share of the point's log "
        "ratio that the zero dose already gives, and the penalty's own effect, the zero dose's modified maps "
        f"over the point's ([zero_dose.csv]({links}/zero_dose.csv)).",
        "",
        *rows,
        "",
    ]


def report_results_block(snapshot: Path = SNAPSHOT) -> str:
    """The report's Results: the sweep, the other choices and the maps, each table and figure captioned."""
    links = "results"
    robustness_scale = (snapshot / "robustness-scale.txt").read_text().strip()
    lines = [
        START,
        f"Scale: {robustness_scale}",
        "",
        "### The sweep of eq 7's penalty weight",
        "",
        "Table 1. Each point of the sweep and claim: the verdict by the claim's rule (Methods), the "
        f"map-level ratio original / modified with its 95 % interval ({_method_words(snapshot)}), "
        f"and what it rests on ([sweep.csv]({links}/sweep.csv), [claims.csv]({links}/claims.csv)). "
        "Points marked exploratory were added after seeing the first points' results (Discussion).",
        "",
        *sweep_rows(snapshot, mark_exploratory=True),
        "",
        f"![Figure S5]({links}/figS5_sweep.png)",
        "",
        "Figure S5, the price of straightness. The three claims along `lambda` (log axis): "
        "lateral-variance ratio (the band 3-5 shaded), trials ratio (the margin 0.8-1.25 shaded), distance "
        "ratio (the side where the modification walks farther shaded). Dots: each map seed's ratio; bars: "
        "the map-level 95 % interval, coloured by verdict, and on the first two panels, thick inside it, "
        "the 90 % interval that the rules of claims 1 and 2 read; circles joined by straight lines: the "
        "points with `w_d = 0.6` (no curve fitted); diamond: eq 7 with weights 0.8 / 0.2; square, left of "
        "a dotted break where the snapshot has it: eq 7 without its penalty (`lambda` 0); dashed line and "
        "band: the `lambda` of four-fold with its 95 % interval.",
        "",
        *([words, ""] if (words := held_out_words(snapshot)) else []),
        *zero_dose_section(snapshot, links),
        "### The study's other choices",
        "",
        "Table 2. The scenarios that change something else than eq 7 (its Gaussian process, the reality "
        f"gap, the damages), in the same form. {shared_words(snapshot)}Each scenario's explanation is in "
        f"[robustness-verdict.md]({links}/robustness-verdict.md).",
        "",
        *other_rows(snapshot),
        "",
        f"![Figure S4]({links}/figS4_robustness.png)",
        "",
        "Figure S4. Every scenario's three ratios original / modified: the map-level estimate with its "
        "95 % interval (thick: the 90 % interval that the rules of claims 1 and 2 read), marked by verdict, "
        "each map seed's ratio as a dot, the ratio of pooled means with "
        "its interval conditional on the maps below it; the readings of eq 7 grouped apart from the other "
        "choices; the side each claim favours shaded.",
        "",
        f"![Figure S3]({links}/figS3_map_measures.png)",
        "",
        "Figure S3. What each fitness does to the map itself: the elites' lateral variance (density per "
        "decade) and maximum forward distance, original against modified maps, one column per unit, "
        "ordered by units per metre.",
        *pareto_section(snapshot, links),
        END,
    ]
    return "\n".join(lines)


#: The verdicts of ``sources.csv``, in the order the report counts them.
SOURCE_VERDICTS = ("as good", "worse", "better", "undecided")


def _pareto_star_words(snapshot: Path) -> str:
    """The Pareto curve's lambda* beside the study's, in a sentence led by a space ('' without it)."""
    star = pd.read_csv(snapshot / "lambda_star.csv")
    if "maps" not in star.columns or not (star["maps"] == "pareto").any():
        return ""
    pareto, own = star[star["maps"] == "pareto"].iloc[0], study_star(star)

    def words(row) -> str:
        if pd.isna(row["estimate"]):
            return "no crossing of 4 within its points"
        return f"{lambda_text(row['estimate'])} [{lambda_text(row['ci_low'])}, {lambda_text(row['ci_high'])}]"

    return (
        f" Along the curve of extracted maps the lateral-variance ratio reaches 4 at lambda {words(pareto)} "
        f"(paired by map seed), against {words(own)} along the dedicated points."
    )


def _readings(first: pd.DataFrame, order: list[str], named: Mapping) -> list[tuple[str, str, str]]:
    """Table 3's rows, ``(label, scenario, arm)``: the original fitness once, then eq 7 by lambda."""
    rows = [("the original fitness", first["scenario"].iloc[0], "original")] if len(first) else []
    return rows + [(named.get(scenario, (0.0, scenario))[1], scenario, "modified") for scenario in order]


def _mean_ratio(pairs: pd.DataFrame, measure: str) -> str:
    """The mean over ``map_sources.csv``'s rows of ``measure``, extracted / dedicated."""
    return f"{(pairs[f'{measure}_extracted'] / pairs[f'{measure}_dedicated']).mean():.3g}"


def map_level_rows(snapshot: Path, readings: list[tuple[str, str, str]]) -> list[str]:
    """Table 3a, the maps themselves (``map_sources.csv``), each line led by a blank one: per reading
    of Table 3, the means over its map seeds of each extracted map against its dedicated twin."""
    from ite.study.sources import reading_rows

    path = snapshot / "map_sources.csv"
    if not path.exists():
        return []
    pairs = pd.read_csv(path)
    header = (
        "| maps of | seeds | dedicated cells filled | coverage | QD-score | fitness difference in shared "
        "cells, median [quartiles] | elites' median y at 5 s |"
    )
    rows = [header, "| --- |" + " --- |" * 6]
    for label, scenario, arm in readings:
        part = reading_rows(pairs, scenario, arm)
        if part.empty:
            continue
        mean = part.mean(numeric_only=True)
        difference = (
            f"{mean['difference_median']:.3g} [{mean['difference_q1']:.3g}, {mean['difference_q3']:.3g}]"
        )
        cells = [
            str(len(part)),
            f"{100 * part['shared_cells'].mean():.1f} %",
            *(_mean_ratio(part, measure) for measure in ("coverage", "qd_score")),
            difference,
            _mean_ratio(part, "forward_distance_median"),
        ]
        rows.append(f"| {label} | " + " | ".join(cells) + " |")
    return [
        "",
        "Table 3a. The maps themselves, extracted against dedicated, as means over the map seeds: the share "
        "of the dedicated map's cells the extracted map fills; coverage, QD-score and the elites' median "
        "forward distance as ratios extracted / dedicated; the fitness difference extracted - dedicated in "
        "the cells both fill, in the reading's own unit (the per-seed median and quartiles, averaged).",
        "",
        *rows,
    ]


def pareto_section(snapshot: Path, links: str) -> list[str]:
    """The report's check of maps extracted from Pareto maps (``sources.csv``), each line led by a blank
    one: a sentence, Table 3 and Figure S6; nothing where the snapshot has no such scenario."""
    path = snapshot / "sources.csv"
    if not path.exists():
        return []
    sources = pd.read_csv(path)
    if sources.empty:
        return []
    from ite.study.sources import MARGIN

    points = snapshot / "pareto_sweep.csv"
    named = {}
    if points.exists():
        for _, row in pd.read_csv(points).drop_duplicates("scenario").iterrows():
            named[row["scenario"]] = (float(row["penalty_weight"]), point_name(row))
    order = sorted(
        sources.loc[sources["arm"] == "modified", "scenario"].drop_duplicates(),
        key=lambda name: named.get(name, (float("inf"), name))[0],
    )
    cells = sources.set_index(["scenario", "arm", "metric"])
    header = "| maps of | " + " | ".join(MEASURE_WORDS.values()) + " |"
    rows = [header, "| --- |" + " --- |" * len(MEASURE_WORDS)]

    def cell(key) -> str:
        if key not in cells.index:
            return "n/a"
        row = cells.loc[key]
        return f"{row['verdict']}, {_ratio(row['ratio'], row['ci_low'], row['ci_high'])}"

    def line(label: str, scenario: str, arm: str) -> str:
        return f"| {label} | " + " | ".join(cell((scenario, arm, metric)) for metric in MEASURE_WORDS) + " |"

    first = sources[sources["arm"] == "original"]
    rows += [line(*reading) for reading in _readings(first, order, named)]
    # The original arm's extracted maps are the same for every twin: counted once, as the table shows them.
    judged = pd.concat(
        [first[first["scenario"] == first["scenario"].iloc[0]] if len(first) else first,
         sources[sources["arm"] == "modified"]]
    )  # fmt: skip
    counts = judged["verdict"].value_counts()
    tally = ", ".join(f"{int(counts.get(v, 0))} {v}" for v in SOURCE_VERDICTS)
    n_maps = int(sources["n_extracted"].max())
    low, high = MARGIN
    lines = [
        "",
        "### One map for every weight",
        "",
        f"Each reading's maps extracted from the Pareto maps of the same {n_maps} map seeds, against the "
        f"maps MAP-Elites built for it, after adaptation: of {len(judged)} ratios extracted / dedicated, "
        f"{tally} (as good: the 90 % interval inside {low:g}-{high:g}; worse or better: the 95 % interval "
        f"wholly beyond it).{_pareto_star_words(snapshot)}",
        "",
        "Table 3. Extracted / dedicated, per reading and claim's measure: the verdict and the map-level "
        f"ratio with its 95 % Welch interval ([sources.csv]({links}/sources.csv), "
        f"[map_sources.csv]({links}/map_sources.csv)).",
        "",
        *rows,
    ]
    lines += map_level_rows(snapshot, _readings(first, order, named))
    if (snapshot / "figS6_sources.png").exists():
        lines += [
            "",
            f"![Figure S6]({links}/figS6_sources.png)",
            "",
            "Figure S6, one map for every weight: the maps themselves and their elites' medians (top), the "
            "elites' distributions of the three measures, extracted beside dedicated, then each claim's "
            "measure extracted / dedicated with its 95 % and 90 % intervals, coloured by verdict.",
        ]
    return lines


def report_supplement_block(snapshot: Path = SNAPSHOT) -> str:
    """The report's supplement: the main config's single-map study, its table and Figures 3-7 and S2."""
    links = "results"
    scope = _base_scope(snapshot)
    scale = (snapshot / "scale.txt").read_text().strip()
    lines = [
        SUPPLEMENT_START,
        f"Scale: {scale} With one map per fitness no map-level interval exists: each interval below is "
        "conditional on these two maps and says nothing of another map seed.",
        "",
        "Table S1. The paper's claims on the main config's two maps.",
        "",
        *base_table(snapshot),
        "",
    ]
    for path in sorted(snapshot.glob("fig[34]_paths_*.png")):
        number, damage = path.stem[3], path.stem.rsplit("_", 1)[1].replace("leg", "leg ")
        lines += [
            f"![Figure {number}]({links}/{path.name})",
            "",
            f"Figure {number}. The paths of M-BOA's answers after losing {damage}, one line per seed: (a) "
            f"original fitness, (b) modified; the dot marks where each walk ended. {scope}.",
            "",
        ]
    words = {
        "fig5_iterations": "Figure 5. Trials to adapt",
        "fig6_distance": "Figure 6. Maximum distance forward",
        "fig7_variance": "Figure 7. Lateral variance (mean x^2, log axis)",
    }
    for name in FIGURES:
        lines += [
            f"![{words[name].split('.')[0]}]({links}/{name}.png)",
            "",
            f"{words[name]}, per damage and over all damages, original against modified; the paper's claim "
            f"marked in green. {scope}.",
            "",
        ]
    if (snapshot / "figS2_baselines.png").exists():
        lines += [
            f"![Figure S2]({links}/figS2_baselines.png)",
            "",
            "Figure S2. M-BOA against three baselines (the tripod, the map's best gait, random elites): "
            f"maximum distance forward per damage. {scope}.",
            "",
        ]
    lines.append(SUPPLEMENT_END)
    return "\n".join(lines)


def replace_block(readme: str, block: str, start: str = START, end: str = END) -> str:
    """``readme`` with the block from ``start`` to ``end`` replaced."""
    pattern = re.compile(re.escape(start) + ".*?" + re.escape(end), flags=re.S)
    if pattern.search(readme):
        return pattern.sub(lambda _: block, readme)
    head, sep, rest = readme.partition("\n## ")
    return f"{head}\n{block}\n{sep}{rest}" if sep else f"{readme}\n{block}\n"


def make_gif(mp4: Path, gif: Path) -> tuple[int, int]:
    """A small GIF of an MP4: every frame of 10 per second, GIF_WIDTH pixels wide. Returns (frames, bytes)."""
    import imageio.v2 as imageio
    from PIL import Image

    reader = imageio.get_reader(mp4, format="FFMPEG")
    fps = reader.get_meta_data()["fps"]
    step = max(1, round(fps / GIF_FPS))
    frames = []
    for index, frame in enumerate(reader):
        if index % step == 0:
            image = Image.fromarray(frame)
            height = round(image.height * GIF_WIDTH / image.width)
            frames.append(image.resize((GIF_WIDTH, height), Image.LANCZOS).quantize(colors=128))
    reader.close()
    frames[0].save(
        gif, save_all=True, append_images=frames[1:], duration=1000 // GIF_FPS, loop=0, optimize=True
    )
    return len(frames), gif.stat().st_size


class SnapshotError(ValueError):
    """Results the snapshot cannot be made from: a run that names files outside the repository."""


def _relative(text: str, root: Path) -> str:
    """``text`` with ``root``'s absolute path (the repository the runs ran in) written relative to it."""
    return text.replace(f"{root}/", "").replace(str(root), ".")


def run_record(log: Path, root: Path | None = None) -> dict[str, str]:
    """Date, command, config files and elapsed time of one Snakemake run, from its log.

    Paths inside ``root`` (the checkout the run ran in; by default the log's
    own, three levels up from ``.snakemake/log/``) are written relative to
    it. A command or config that still names an absolute path is refused: it
    names a file outside the repository, which a fresh clone does not have.
    """
    text = log.read_text()
    root = (root or log.resolve().parents[2]).resolve()

    def field(name: str) -> str:
        match = re.search(rf"^\s*{name}:\s*(.+)$", text, flags=re.M)
        return _relative(match[1].strip(), root) if match else "n/a"

    configs = re.findall(r"'([^']+)'", field(r"Config file\(s\)"))
    record = {
        "date": field("Date"),
        "command": field("Command"),
        "configs": ", ".join(dict.fromkeys(_relative(c, root) for c in configs)),
        "elapsed": field("Elapsed time"),
        "done": re.findall(r"(\d+ of \d+ steps \(\d+%\) done)", text)[-1:] or ["n/a"],
    }
    for key in ("command", "configs"):
        outside = re.search(r"(?<![\w.])/[\w.-]+(?:/[\w.-]+)+", record[key])
        if outside:
            raise SnapshotError(
                f"run {log} names {outside[0]} in its {key}, outside the repository at {root}: "
                "the snapshot must rerun from the repository's files alone"
            )
    return record


def machine() -> str:
    lines = Path("/proc/meminfo").read_text().splitlines()
    memory = next((int(line.split()[1]) // 2**20 for line in lines if line.startswith("MemTotal")), 0)
    system = f"{platform.system()} {platform.machine()}"
    cpu = next(
        (
            ln.split(":", 1)[1].strip()
            for ln in Path("/proc/cpuinfo").read_text().splitlines()
            if ln.startswith("model name")
        ),
        "",
    )
    return f"{system}, {os.cpu_count()} cores ({cpu}), {memory} GiB, Python {platform.python_version()}"


def _seeds(values) -> str:
    values = sorted(set(int(v) for v in values))
    if len(values) > 1 and values == list(range(values[0], values[-1] + 1)):
        return f"map seeds {values[0]} to {values[-1]}"
    return "map seed" + ("s " if len(values) > 1 else " ") + ", ".join(map(str, values))


def base_scale(results: Path) -> str:
    """The base study's scale from its results: maps, damages, seeds, and whether the maps are shipped."""
    from ite.qd import shipped
    from ite.qd.maps import load_map

    summary = pd.read_csv(results / "summary.csv")
    frames = [load_map(results / "maps" / v / "map.csv") for v in ("original", "modified")]
    evaluations = {int(frame.attrs["evaluations"]) for frame in frames}
    recorded = {entry.map_sha256 for entry in shipped.read_manifest(ROOT / "maps").values()}
    restored = all(frame.attrs["checksum"] in recorded for frame in frames)
    made = "both maps the shipped ones (maps/, by checksum)" if restored else "both maps built by the run"
    pairs = len(summary) // 2
    n_maps = summary["map_seed"].nunique()
    budget = ", ".join(f"{e:,}" for e in sorted(evaluations))
    design = f"{summary['damage'].nunique()} damages x {summary['seed'].nunique()} seeds"
    return (
        f"The main config: {'one map' if n_maps == 1 else f'{n_maps} maps'} of {budget} evaluations per "
        f"fitness ({_seeds(summary['map_seed'])}), {design}, {pairs} paired experiments; {made}."
    )


def robustness_scale(robustness: Path) -> str:
    """The robustness study's scale, read from its tables."""
    checks = check_scenarios(robustness / "robustness")
    claims = study_claims(robustness / "robustness", checks)
    every = pd.read_csv(robustness / "robustness" / "maps.csv")
    maps = _dedicated(every)
    per = claims.drop_duplicates("scenario")
    originals = (maps["variant"] == "original").sum()
    scale = (
        f"{len(per)} scenarios, {_either(per['n_maps'])} maps per fitness in each "
        f"({_seeds(maps['map_seed'])}); {len(maps)} distinct maps of "
        f"{', '.join(f'{e:,}' for e in sorted(set(maps['evaluations'])))} evaluations ({originals} original, "
        f"stored in metres and shared by every scenario); {_either(per['n_experiments'])} paired "
        "experiments per scenario, M-BOA only."
    )
    if checks:
        extracted = every[every["source"].notna()]
        scale += (
            f" Beside them, the Pareto check: {len(checks)} scenarios whose {len(extracted)} maps are "
            f"extracted from {extracted['source'].nunique()} Pareto maps ({_seeds(extracted['map_seed'])})."
        )
    return scale


def main(
    argv: list[str] | None = None,
    snapshot: Path = SNAPSHOT,
    readme: Path | None = None,
    report: Path = REPORT,
) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--results", type=Path, default=Path("results"), help="the base study's results/")
    parser.add_argument("--robustness", type=Path, help="results/ of a robustness study (default: --results)")
    parser.add_argument("--runs", type=Path, nargs="*", default=[], help="Snakemake logs of the runs")
    parser.add_argument("--readme", type=Path, default=readme or ROOT / "README.md")
    parser.add_argument(
        "--commit", help="the commit that produced the results (default: this checkout's HEAD)"
    )
    parser.add_argument("--machine", help="the machine the runs were made on (default: this one, described)")
    parser.add_argument("--note", action="append", default=[], help="a line about how the results were made")
    parser.add_argument(
        "--blocks-only",
        action="store_true",
        help="only rewrite the README's and the report's blocks from the committed snapshot (after a change "
        "of their wording; no results needed, no snapshot file touched)",
    )
    args = parser.parse_args(argv)
    if args.blocks_only:
        write_blocks(snapshot, args.readme, report, (snapshot / "claims.csv").exists())
        print(f"rewrote the results blocks of {args.readme} and {report} from {snapshot}")
        return
    robustness = args.robustness or args.results
    # Everything is read and checked before docs/results/ is touched.
    records = [run_record(log) for log in args.runs]
    scale = base_scale(args.results)
    has_robustness = (robustness / "robustness" / "claims.csv").exists()
    rscale = robustness_scale(robustness) if has_robustness else ""
    snapshot.mkdir(parents=True, exist_ok=True)
    for old in snapshot.iterdir():
        # The data dictionary is written by hand and describes every run's tables: it stays.
        if old.is_file() and old.name != DICTIONARY:
            old.unlink()
    for name in ("summary.csv", "baselines.csv", "statistics.csv", "verdict.md"):
        shutil.copy(args.results / name, snapshot / name)
    for name in FIGURES:
        shutil.copy(args.results / "figures" / f"{name}.png", snapshot / f"{name}.png")
    for name in BASELINE_FIGURES:
        if (args.results / "figures" / f"{name}.png").exists():
            shutil.copy(args.results / "figures" / f"{name}.png", snapshot / f"{name}.png")
    for path in (args.results / "figures").glob("fig[34]_paths_*.png"):
        shutil.copy(path, snapshot / path.name)
    (snapshot / "scale.txt").write_text(scale + "\n")
    scenarios = snapshot / "scenarios"
    shutil.rmtree(scenarios, ignore_errors=True)
    if has_robustness:
        shutil.copy(robustness / "robustness" / "claims.csv", snapshot / "claims.csv")
        shutil.copy(robustness / "robustness" / "verdict.md", snapshot / "robustness-verdict.md")
        for name in ROBUSTNESS_TABLES:
            shutil.copy(robustness / "robustness" / name, snapshot / name)
        for summary in sorted((robustness / "scenarios").glob("*/summary.csv")):
            (scenarios / summary.parent.name).mkdir(parents=True)
            shutil.copy(summary, scenarios / summary.parent.name / "summary.csv")
        for name in ROBUSTNESS_FIGURES:
            shutil.copy(robustness / "figures" / f"{name}.png", snapshot / f"{name}.png")
        for name in SOURCE_OUTPUTS:
            made = robustness / ("figures" if name.endswith(".png") else "robustness") / name
            if made.exists():
                shutil.copy(made, snapshot / name)
        (snapshot / "robustness-scale.txt").write_text(rscale + "\n")
    videos = sorted(p for p in (args.results / "videos").glob("*.mp4") if p.stem != "intact_tripod")
    if videos:
        frames, size = make_gif(videos[0], snapshot / f"{videos[0].stem}.gif")
        caption = (args.results / "videos" / f"{videos[0].stem}.html").read_text()
        title = re.search(r"<h3>(.*?)</h3>", caption)
        gif_line = (
            f"*{title[1] if title else videos[0].stem}*: M-BOA's answer with the original map (left) and the "
            f"modified map (right), {frames} frames at {GIF_FPS} per second "
            f"({size / 2**20:.1f} MB; the MP4 is `results/videos/{videos[0].name}`)."
        )
        (snapshot / "gif.txt").write_text(gif_line + "\n")
    head = subprocess.run(
        ["git", "rev-parse", "HEAD"], cwd=ROOT, capture_output=True, text=True
    ).stdout.strip()
    lines = [
        "# Snapshot of results",
        "",
        f"Results made at commit `{args.commit or head}` on {args.machine or machine()}; this "
        f"snapshot written by `docs/snapshot.py` at commit `{head}`.",
        "",
        f"Base study: {scale}",
    ]
    if has_robustness:
        lines.append(f"Robustness study: {rscale}")
    lines += [f"- {note}" for note in args.note]
    lines += ["", "## How to regenerate it", "", *REGENERATE, "", "## The runs", ""]
    if records:
        # One place for every duration: the runs' elapsed times go to docs/performance.md, by hand.
        lines += ["How long each run took: [docs/performance.md](../performance.md).", ""]
    for record in records:
        lines += [
            f"- {record['date']} ({record['done'][0]}):",
            f"  `{record['command']}`; configs {record['configs']}",
        ]
        print(f"for docs/performance.md: {record['date']}, {record['elapsed']}: {record['command']}")
    lines += ["", "## Files", ""]
    lines += [f"- `{p.name}`" for p in sorted(snapshot.iterdir()) if p.is_file() and p.name != DICTIONARY]
    (snapshot / "SNAPSHOT.md").write_text("\n".join(lines) + "\n")
    write_blocks(snapshot, args.readme, report, has_robustness)
    print(f"wrote {snapshot} ({len(list(snapshot.iterdir()))} files) and the results blocks of {args.readme}")


def write_blocks(snapshot: Path, readme: Path, report: Path, has_robustness: bool) -> None:
    """Rewrite the README's and the report's generated blocks from the snapshot's files alone."""
    readme_text = replace_block(readme.read_text(), results_block(snapshot))
    if has_robustness:
        readme_text = replace_block(readme_text, first_screen(snapshot), FIRST_START, FIRST_END)
    text = replace_block(
        report.read_text(), report_supplement_block(snapshot), SUPPLEMENT_START, SUPPLEMENT_END
    )
    if has_robustness:
        text = replace_block(text, report_results_block(snapshot))
        text = replace_block(text, finding_block(snapshot), FINDING_START, FINDING_END)
    # Both made before either is written: a failure leaves both pages as they were.
    readme.write_text(readme_text)
    report.write_text(text)


if __name__ == "__main__":
    main()
