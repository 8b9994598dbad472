"""The README's and the report's results, the committed snapshot in docs/results/, and how it is made."""

import importlib.util
import math
import re
import shutil
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from scipy import stats

ROOT = Path(__file__).resolve().parents[2]
RESULTS = ROOT / "docs" / "results"
README = (ROOT / "README.md").read_text()
REPORT = (ROOT / "docs" / "report.md").read_text()


def snapshot_module():
    spec = importlib.util.spec_from_file_location("snapshot", ROOT / "docs" / "snapshot.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def block(text, start, end):
    found = re.search(re.escape(start) + ".*?" + re.escape(end), text, flags=re.S)
    assert found, f"no block {start}"
    return found[0]


def tables(text):
    """Every markdown table of ``text``: a list of rows, each a list of cells, the header first."""
    out, current = [], []
    for line in [*text.splitlines(), ""]:
        if line.startswith("| "):
            if "---" not in line:
                current.append([cell.strip() for cell in line.strip().strip("|").split(" | ")])
        elif current:
            out.append(current)
            current = []
    return out


def table_with(text, header_cell):
    (found,) = [t for t in tables(text) if header_cell in t[0]]
    return found


def test_every_file_the_readme_links_exists():
    links = re.findall(r"\]\(([^)#\s]+)\)", README)
    local = [link for link in links if not link.startswith("http")]
    missing = [link for link in local if not (ROOT / link).exists()]
    assert local and not missing, missing


def test_the_readmes_and_the_reports_blocks_are_the_snapshots_own_numbers():
    snapshot = snapshot_module()
    assert block(README, snapshot.START, snapshot.END) == snapshot.results_block(), "run docs/snapshot.py"
    assert block(REPORT, snapshot.START, snapshot.END) == snapshot.report_results_block()
    assert (
        block(REPORT, snapshot.SUPPLEMENT_START, snapshot.SUPPLEMENT_END)
        == snapshot.report_supplement_block()
    )
    assert block(REPORT, snapshot.FINDING_START, snapshot.FINDING_END) == snapshot.finding_block()
    assert snapshot.finding(RESULTS) in README
    assert block(README, snapshot.FIRST_START, snapshot.FIRST_END) == snapshot.first_screen(RESULTS)


def test_the_first_screen_is_the_finding_in_three_sentences_and_a_grid_within_60_lines():
    snapshot = snapshot_module()
    lines = README.splitlines()
    start, end = lines.index(snapshot.FIRST_START), lines.index(snapshot.FIRST_END)
    assert end < 60  # a newcomer reads the finding on the first screen, after the two commands
    screen = lines[start:end]
    sentences = [line for line in screen if line.startswith("**")]
    assert len(sentences) == 3 and "default reading of eq 7" in sentences[0]
    claims = pd.read_csv(RESULTS / "claims.csv").set_index(["scenario", "metric"])
    sweep = pd.read_csv(RESULTS / "sweep.csv").drop_duplicates("scenario")
    rows = [line for line in screen if line.startswith("| ") and "(lambda" in line]
    assert len(rows) == len(sweep)
    # Each cell is its claims.csv row: the verdict's symbol and the ratio.
    for (_, point), row in zip(sweep.sort_values("penalty_weight").iterrows(), rows, strict=True):
        cells = [cell.strip() for cell in row.strip("|").split("|")][2:]
        for cell, metric in zip(cells, ("lateral_variance", "iterations", "max_forward"), strict=True):
            expected = claims.loc[(point["scenario"], metric)]
            assert cell == f"{snapshot.SYMBOLS[expected['verdict']]} {snapshot._number(expected['ratio'])}"
    # One name per point: the unit and lambda; the metre reading marked as this study's default.
    assert any("m (lambda 0.667), the default reading" in row for row in rows)


def finding_with_a_point_at_lambda_star(tmp_path, verdicts):
    """The snapshot's finding with one point added at lambda* itself (so the nearest), its verdicts given."""
    snapshot = snapshot_module()
    sweep = pd.read_csv(RESULTS / "sweep.csv").assign(verdict="inconclusive")
    star = pd.read_csv(RESULTS / "lambda_star.csv").iloc[0]["estimate"]
    point = sweep[sweep["scenario"] == "unit-dm"].copy()
    point["scenario"], point["length_unit"], point["penalty_weight"] = "unit-x", "1/23.7 m", star
    point["verdict"] = point["metric"].map(verdicts)
    pd.concat([sweep, point]).to_csv(tmp_path / "sweep.csv", index=False)
    shutil.copy(RESULTS / "lambda_star.csv", tmp_path)
    return snapshot.finding(tmp_path), point.set_index("metric"), star


def test_the_finding_keeps_a_numeric_units_label_apart_from_its_numbers(tmp_path):
    snapshot = snapshot_module()
    verdicts = {"lateral_variance": "reproduced", "iterations": "opposite", "max_forward": "opposite"}
    finding, point, star = finding_with_a_point_at_lambda_star(tmp_path, verdicts)
    assert f"1/23.7 m at {snapshot.lambda_text(star)}" in finding and "m at 0.667" in finding
    lateral = point.loc["lateral_variance"]
    assert f"{snapshot._ratio(lateral['ratio'], lateral['ci_low'], lateral['ci_high'])} (1/23.7 m)" in finding
    assert "claim 1 at 1/23.7 m; claim 2 at none" in finding
    assert f"At the measured point nearest it, 1/23.7 m (lambda {snapshot.lambda_text(star)}): " in finding
    assert "unit-x" not in finding  # the config name is where a reader types it, not in the prose
    # The bracketing points by their labels, as the rest of the sentence names them.
    assert re.search(r"\(interpolated between [^;]* and [^;]*; ", finding) and "between unit-" not in finding


@pytest.mark.parametrize(
    ("held", "words"),
    [
        ((), "none of the three claims holds there (the lateral variance, trials and distance claims fail)"),
        (
            ("iterations",),
            "only the trials claim holds there (the lateral variance and distance claims fail)",
        ),
        (
            ("lateral_variance", "max_forward"),
            "the lateral variance and distance claims hold there, not the trials one "
            "(the trials claim fails)",
        ),
        (("lateral_variance", "iterations", "max_forward"), "all three claims hold there"),
    ],
)
def test_the_finding_names_the_claims_that_hold_at_the_nearest_point(tmp_path, held, words):
    metrics = ("lateral_variance", "iterations", "max_forward")
    verdicts = {m: "reproduced" if m in held else "not reproduced" for m in metrics}
    finding, _, _ = finding_with_a_point_at_lambda_star(tmp_path, verdicts)
    assert f": {words}." in finding


def test_the_reports_abstract_states_the_finding_with_numbers():
    snapshot = snapshot_module()
    abstract = REPORT.split("## Abstract", 1)[1].split("\n## ", 1)[0]
    assert snapshot.FINDING_START in abstract
    finding = snapshot.finding(RESULTS)
    assert re.search(r"lambda = [\d.]+ \[95 % interval", finding) and finding in abstract
    # One heading per section.
    headings = re.findall(r"^## (.+)$", REPORT, flags=re.M)
    assert len(headings) == len(set(headings)), headings


def test_the_base_table_quotes_the_statistics_csv_in_its_own_rows():
    statistics = pd.read_csv(RESULTS / "statistics.csv")
    overall = statistics[statistics.damage == "all"].set_index("metric")
    snapshot = snapshot_module()
    base = table_with(block(README, snapshot.START, snapshot.END), "this replication: original")
    rows = {row[0]: row for row in base[1:]}
    for metric, name in snapshot.CLAIM_NAMES.items():
        row = overall.loc[metric]
        cell = f"{row['ratio']:.2f} [{row['ratio_ci_low']:.2f}, {row['ratio_ci_high']:.2f}]"
        assert rows[name][4] == cell, metric


def test_the_headline_table_has_each_points_three_verdicts_in_its_own_cells():
    snapshot = snapshot_module()
    claims = pd.read_csv(RESULTS / "claims.csv").set_index(["scenario", "metric"])
    sweep = pd.read_csv(RESULTS / "sweep.csv").drop_duplicates("scenario")
    headline = table_with(block(README, snapshot.START, snapshot.END), "point of eq 7")
    assert len(headline) - 1 == len(sweep) >= 3
    for row, point in zip(headline[1:], sweep.itertuples(), strict=True):
        # One name per point: its unit and lambda, never the config's scenario name.
        assert row[0] == snapshot.point_name(point._asdict()) and point.scenario not in row[0]
        weight = snapshot.lambda_text(point.penalty_weight) if point.penalty_weight else "0"
        assert f"(lambda {weight})" in row[0]
        for cell, metric in zip(row[2:], ("lateral_variance", "iterations", "max_forward"), strict=True):
            claim = claims.loc[(point.scenario, metric)]
            assert cell.startswith(f"**{claim['verdict']}**, "), (point.scenario, metric)
            assert snapshot._ratio(claim["ratio"], claim["ci_low"], claim["ci_high"]) in cell
            assert len(cell.split(": ", 1)[1].split()) <= 10  # at most about ten words


def test_ratios_keep_three_significant_digits_from_one_to_the_millimetre_readings_tens():
    snapshot = snapshot_module()
    assert snapshot._ratio(1.5499, 1.0458, 2.2971) == "1.55 [1.05, 2.30]"
    assert snapshot._ratio(68.26, 53.31, 87.41) == "68.3 [53.3, 87.4]"
    assert snapshot._ratio(63.9, 9.97, 110.4) == "63.9 [9.97, 110]"
    assert snapshot._ratio(68.26, 58.2, 80.0) == "68.3 [58.2, 80.0]"
    # lambda, from the weights point's 0.25 to millimetres' 667 and the Pareto curve's 1000: three
    # significant digits each, never an exponent.
    assert [snapshot.lambda_text(x) for x in (0.25, 2 / 3, 21.07, 2000 / 3, 999.6, 1000.0, 1523.4)] == [
        "0.250",
        "0.667",
        "21.1",
        "667",
        "1000",
        "1000",
        "1520",
    ]


def test_the_snapshot_names_its_commit_runs_and_machine():
    text = (RESULTS / "SNAPSHOT.md").read_text()
    assert re.search(r"made at commit `[0-9a-f]{7,40}`", text) and "cores" in text and "snakemake" in text
    gifs = list(RESULTS.glob("*.gif"))
    assert gifs and all(g.stat().st_size < 5 * 2**20 for g in gifs)


MACHINE_PATH = re.compile(r"(?<![\w.])/(?:work|tmp|root|home|mnt|srv|opt)/[\w./-]+")


def test_no_document_or_config_names_a_path_of_the_machine_that_made_it():
    files = [ROOT / "README.md", *sorted((ROOT / "docs").rglob("*.md")), *sorted((ROOT / "config").iterdir())]
    files += [ROOT / "maps" / "README.md", ROOT / "maps" / "manifest.json"]
    found = {
        str(path.relative_to(ROOT)): MACHINE_PATH.findall(path.read_text())
        for path in files
        if path.is_file()
    }
    assert not {name: paths for name, paths in found.items() if paths}


def test_the_snapshots_commands_use_the_repositorys_files_only():
    text = (RESULTS / "SNAPSHOT.md").read_text()
    commands = re.findall(r"`([^`]*snakemake[^`]*)`", text)
    assert commands
    for command in commands:
        for config in re.findall(r"--configfile ((?:\S+\.yaml ?)+)", command):
            for name in config.split():
                assert (ROOT / name).is_file(), name
    assert "config/snapshot-main.yaml" in text


def test_run_record_writes_paths_inside_the_checkout_relative_and_refuses_others(tmp_path):
    checkout = tmp_path / "clone"
    (checkout / ".snakemake" / "log").mkdir(parents=True)
    log = checkout / ".snakemake" / "log" / "run.snakemake.log"
    log.write_text(
        f"Config file(s): [PosixPath('{checkout}/config/config.yaml'), '{checkout}/config/smoke.yaml']\n"
        "Date: 2026-12-15 21:00:00\nCommand: .venv/bin/snakemake --cores 2\n3 of 7 steps (43%) done\n"
        "7 of 7 steps (100%) done\nElapsed time: 0:10:00.5\n"
    )
    snapshot = snapshot_module()
    record = snapshot.run_record(log)
    assert record["command"] == ".venv/bin/snakemake --cores 2" and record["elapsed"] == "0:10:00.5"
    assert record["done"] == ["7 of 7 steps (100%) done"] and record["date"] == "2026-12-15 21:00:00"
    assert record["configs"] == "config/config.yaml, config/smoke.yaml"
    log.write_text(log.read_text().replace("--cores 2", "--cores 2 --configfile /srv/overlay.yaml"))
    with pytest.raises(snapshot.SnapshotError, match=r"names /srv/overlay\.yaml in its command"):
        snapshot.run_record(log)


def welch(log_original, log_modified, level):
    """The Welch t interval and p on log means, written out here (no ite.study)."""
    n = len(log_original)
    a, b = np.var(log_original, ddof=1), np.var(log_modified, ddof=1)
    estimate, se = np.mean(log_original) - np.mean(log_modified), math.sqrt((a + b) / n)
    df = (n - 1) * (a + b) ** 2 / (a**2 + b**2)
    half = stats.t.ppf(0.5 + level / 2, df) * se
    return (
        math.exp(estimate),
        math.exp(estimate - half),
        math.exp(estimate + half),
        2 * stats.t.sf(abs(estimate) / se, df),
    )


def holm_by_hand(values):
    order = sorted(range(len(values)), key=lambda k: values[k])
    adjusted, running = [0.0] * len(values), 0.0
    for rank, k in enumerate(order):
        running = max(running, min(1.0, (len(values) - rank) * values[k]))
        adjusted[k] = running
    return adjusted


def within_interval(pair, rng, resamples=10_000, level=0.95):
    """The interval conditional on the maps: pairs resampled within each map seed and damage, as the
    study's statistics job draws them (one Generator, strata in sorted order)."""
    original, modified = pair["original"].to_numpy(float), pair["modified"].to_numpy(float)
    labels = (pair["map_seed"].astype(str) + "/" + pair["damage"]).to_numpy()
    numerator, denominator = np.zeros(resamples), np.zeros(resamples)
    for label in sorted(set(labels)):
        rows = np.flatnonzero(labels == label)
        index = rows[rng.integers(0, len(rows), size=(resamples, len(rows)))]
        numerator += original[index].sum(axis=1)
        denominator += modified[index].sum(axis=1)
    tail = 50 * (1 - level)
    return tuple(np.percentile(numerator / denominator, [tail, 100 - tail]))


def test_claims_csv_recomputes_from_the_committed_per_experiment_summaries():
    claims = pd.read_csv(RESULTS / "claims.csv")
    assert (claims.ci_method == "t-welch").all()
    metrics = ("iterations", "max_forward", "forward_distance", "lateral_variance")
    for scenario, part in claims.groupby("scenario", sort=False):
        summary = pd.read_csv(RESULTS / "scenarios" / scenario / "summary.csv")
        wide = {
            m: summary.pivot_table(index=["map_seed", "damage", "seed"], columns="variant", values=m)
            .dropna()
            .reset_index()
            for m in metrics
        }
        # The statistics job's bootstrap: one Generator (statistics.seed 0), damages then all, every metric.
        rng = np.random.default_rng(0)
        within = {}
        for damage in [*sorted(summary.damage.unique()), "all"]:
            for metric in metrics:
                pair = wide[metric] if damage == "all" else wide[metric][wide[metric].damage == damage]
                ends = within_interval(pair, rng)
                if damage == "all":
                    within[metric] = ends
        part = part.set_index("metric")
        raw = {}
        for metric, row in part.iterrows():
            means = wide[metric].groupby("map_seed")[["original", "modified"]].mean()
            logs_o, logs_m = np.log(means.original.to_numpy()), np.log(means.modified.to_numpy())
            ratio, low, high, p = welch(logs_o, logs_m, 0.95)
            _, eq_low, eq_high, _ = welch(logs_o, logs_m, 0.90)
            got = row[["ratio", "ci_low", "ci_high", "p_replicates", "eq_low", "eq_high"]].to_numpy(float)
            assert got == pytest.approx([ratio, low, high, p, eq_low, eq_high], rel=1e-9), (scenario, metric)
            assert (row.ci_low_within, row.ci_high_within) == pytest.approx(within[metric], rel=1e-12)
            pooled = wide[metric].original.mean() / wide[metric].modified.mean()
            assert row.pooled_ratio == pytest.approx(pooled, rel=1e-12)
            assert row.n_maps == len(means) and row.n_experiments == len(wide[metric])
            raw[metric] = p
        names = list(raw)
        for metric, adjusted in zip(names, holm_by_hand([raw[m] for m in names]), strict=True):
            assert part.loc[metric, "p_holm_scenario"] == pytest.approx(adjusted, rel=1e-9)
    # The study-wide Holm, by hand over every row of the dedicated maps, and apart over the Pareto check's.
    checks = claims.scenario.isin(snapshot_module().check_scenarios(RESULTS))
    assert checks.any() and (~checks).sum() == 45
    for family in (~checks, checks):
        part = claims[family]
        assert part.p_replicates_holm.tolist() == pytest.approx(
            holm_by_hand(part.p_replicates.tolist()), rel=1e-9
        )


def test_the_verdicts_say_what_their_csvs_say():
    from ite.study.analysis import CLAIMS
    from ite.study.claims import assess
    from ite.study.sweep import scenario_names

    statistics = pd.read_csv(RESULTS / "statistics.csv")
    summary = pd.read_csv(RESULTS / "summary.csv")
    overall = statistics[statistics.damage == "all"].set_index("metric")
    verdict = (RESULTS / "verdict.md").read_text()
    sections = re.split(r"^## Claim \d+: ", verdict, flags=re.M)[1:]
    assert len(sections) == len(CLAIMS)
    for assessment, section in zip(assess(summary, statistics), sections, strict=True):
        said = re.search(r"\*\*(Reproduced|Inconclusive|Not reproduced|Opposite)[.,]", section)[1]
        assert said.lower() == assessment.verdict, assessment.metric
        row = overall.loc[assessment.metric]
        ratio = re.search(r"ratio original / modified: (\S+) \[95 % CI conditional on one map per variant "
                          r"\[(\S+), (\S+)\]\]", section)  # fmt: skip
        measured = [float(value) for value in ratio.groups()]
        expected = [row["ratio"], row["ratio_ci_low"], row["ratio_ci_high"]]
        assert measured == [float(f"{value:.3g}") for value in expected], assessment.metric
    claims = pd.read_csv(RESULTS / "claims.csv")
    robustness = (RESULTS / "robustness-verdict.md").read_text()
    # The page names each point of the sweep by its unit and lambda, the other scenarios by their name.
    names = scenario_names(pd.read_csv(RESULTS / "sweep.csv"))
    # As a table cell or a list item, where a scenario's name stands (the paper's words name "the paper").
    config_name = re.compile(
        "|".join(rf"(?:^- [^\n]*|\| ){re.escape(name)}(?: \||,|$)" for name in names), re.M
    )
    assert names and not config_name.search(robustness)
    for claim in CLAIMS:
        section = robustness.split(f"> {claim['quote']}")[1].split("\n## ")[0]
        rows = claims[claims.metric == claim["metric"]]
        for verdict_word in ("reproduced", "inconclusive", "not reproduced", "opposite"):
            named = re.search(rf"^- {verdict_word}: (.*)$", section, flags=re.M)
            held = [names.get(s, s) for s in rows[rows.verdict == verdict_word].scenario]
            assert (named[1] if named else "") == "; ".join(held), (claim["metric"], verdict_word)


def test_the_snapshot_holds_every_experiment_behind_its_numbers():
    from ite.study import analysis

    summary = pd.read_csv(RESULTS / "summary.csv")
    recomputed = analysis.statistics_table(summary, resamples=200)
    committed = pd.read_csv(RESULTS / "statistics.csv")
    columns = ["mean_original", "mean_modified", "ratio", "p_wilcoxon", "p_mannwhitney"]
    pd.testing.assert_frame_equal(recomputed[columns], committed[columns])
    for scenario in (RESULTS / "scenarios").glob("*/summary.csv"):
        assert set(pd.read_csv(scenario).variant) == {"original", "modified"}, scenario


def test_the_report_links_exist_and_its_prose_is_short():
    snapshot = snapshot_module()
    links = [link for link in re.findall(r"\]\(([^)#\s]+)", REPORT) if not link.startswith("http")]
    missing = [link for link in links if not (ROOT / "docs" / link).exists()]
    assert links and not missing, missing
    for heading in ("## Abstract", "## Introduction", "## Methods", "## Results", "## Discussion"):
        assert heading in REPORT, heading
    prose = REPORT
    for start, end in (
        (snapshot.START, snapshot.END),
        (snapshot.SUPPLEMENT_START, snapshot.SUPPLEMENT_END),
        (snapshot.FINDING_START, snapshot.FINDING_END),
    ):
        prose = prose.replace(block(REPORT, start, end), "")
    assert len(prose.split()) < 3500  # about seven pages of text


def test_every_ratio_the_reports_prose_quotes_is_one_the_snapshot_prints():
    snapshot = snapshot_module()
    generated = "\n".join(
        block(REPORT, start, end)
        for start, end in (
            (snapshot.START, snapshot.END),
            (snapshot.SUPPLEMENT_START, snapshot.SUPPLEMENT_END),
            (snapshot.FINDING_START, snapshot.FINDING_END),
        )
    )
    prose = REPORT
    for start, end in ((snapshot.START, snapshot.END), (snapshot.SUPPLEMENT_START, snapshot.SUPPLEMENT_END)):
        prose = prose.replace(block(REPORT, start, end), "")
    quoted = re.findall(r"\d+(?:\.\d+)? \[\d+(?:\.\d+)?, \d+(?:\.\d+)?\]", prose)
    assert quoted
    assert [q for q in quoted if q not in generated] == []


def test_replace_block_swaps_the_block_or_adds_it_after_the_first_section():
    snapshot = snapshot_module()
    new = f"{snapshot.START}\nnew\n{snapshot.END}"
    old = f"# T\n\nintro\n\n{snapshot.START}\nold\n{snapshot.END}\n\n## Next\n"
    assert snapshot.replace_block(old, new) == f"# T\n\nintro\n\n{new}\n\n## Next\n"
    assert (
        snapshot.replace_block("# T\n\nintro\n\n## Next\nrest\n", new)
        == f"# T\n\nintro\n\n{new}\n\n## Next\nrest\n"
    )
    assert snapshot.replace_block("# T only\n", new) == f"# T only\n\n{new}\n"


def test_main_rewrites_a_copy_of_the_snapshot_and_leaves_no_stale_file(tmp_path):
    # A results folder rebuilt from the snapshot's own files, the way the workflow lays them out.
    snapshot = snapshot_module()
    results = tmp_path / "results"
    (results / "figures").mkdir(parents=True)
    (results / "robustness").mkdir()
    for name in ("summary.csv", "baselines.csv", "statistics.csv", "verdict.md"):
        shutil.copy(RESULTS / name, results / name)
    for png in RESULTS.glob("fig*.png"):
        shutil.copy(png, results / "figures" / png.name)
    for name in ("claims.csv", *snapshot.ROBUSTNESS_TABLES):
        shutil.copy(RESULTS / name, results / "robustness" / name)
    shutil.copy(RESULTS / "robustness-verdict.md", results / "robustness" / "verdict.md")
    for summary in (RESULTS / "scenarios").glob("*/summary.csv"):
        (results / "scenarios" / summary.parent.name).mkdir(parents=True)
        shutil.copy(summary, results / "scenarios" / summary.parent.name / "summary.csv")
    maps = results / "maps"
    for variant, name in (
        ("original", "original-seed0-5497c6cac210056e"),
        ("modified", "modified-seed0-b1b50b564941ece4"),
    ):
        (maps / variant).mkdir(parents=True)
        (maps / variant / "map.csv").write_bytes(
            __import__("gzip").decompress((ROOT / "maps" / f"{name}.map.csv.gz").read_bytes())
        )
    copy = tmp_path / "docs-results"
    shutil.copytree(RESULTS, copy)
    (copy / "stale.csv").write_text("a file the snapshot no longer makes\n")
    readme, report = tmp_path / "README.md", tmp_path / "report.md"
    shutil.copy(ROOT / "README.md", readme)
    shutil.copy(ROOT / "docs" / "report.md", report)
    snapshot.main(["--results", str(results), "--readme", str(readme)], snapshot=copy, report=report)
    assert not (copy / "stale.csv").exists()
    for name in (
        "claims.csv",
        "sweep.csv",
        "lambda_star.csv",
        "replicates.csv",
        "summary.csv",
        "figS5_sweep.png",
    ):
        assert (copy / name).read_bytes() == (RESULTS / name).read_bytes(), name
    assert block(readme.read_text(), snapshot.START, snapshot.END) == snapshot.results_block(copy)
    assert snapshot.finding(copy) in report.read_text()
    assert "stale.csv" not in (copy / "SNAPSHOT.md").read_text()


def test_make_gif_keeps_ten_frames_a_second_at_its_width(tmp_path):
    from PIL import Image

    from ite.figures.video import write_mp4

    frames = np.zeros((25, 64, 96, 3), np.uint8)
    frames[:, :, :, 0] = np.arange(25)[:, None, None] * 10  # each frame its own red
    write_mp4(frames, tmp_path / "v.mp4", fps=25)
    snapshot = snapshot_module()
    count, size = snapshot.make_gif(tmp_path / "v.mp4", tmp_path / "v.gif")
    gif = Image.open(tmp_path / "v.gif")
    assert count == 13 and gif.n_frames == 13 and size == (tmp_path / "v.gif").stat().st_size
    assert gif.size == (snapshot.GIF_WIDTH, round(64 * snapshot.GIF_WIDTH / 96))


def test_the_snapshot_config_names_the_maps_behind_the_claims():
    import yaml

    config = yaml.safe_load((ROOT / "config" / "robustness-snapshot.yaml").read_text())
    claims = pd.read_csv(RESULTS / "claims.csv")
    maps = claims.groupby("scenario")["n_maps"].unique()
    for scenario, counts in maps.items():
        wanted = (config["scenarios"].get(scenario) or {}).get("map_seeds", config["map_seeds"])
        assert list(counts) == [wanted], scenario


def test_every_figure_of_the_readme_has_a_one_line_caption_with_its_scale():
    lines = README.splitlines()
    figures = [number for number, line in enumerate(lines) if line.startswith("![")]
    assert len(figures) >= 9
    for number in figures:
        if lines[number].endswith(".gif)"):
            continue  # the GIF's line is gif.txt's own, below it
        caption = next(line for line in lines[number + 1 :] if line.strip())
        assert caption.startswith("*Figure ") and caption.endswith(".*"), lines[number]
        # Its scale: how many maps (or which map seed) and, for the robustness figures, over what.
        assert re.search(r"map seeds? \d|\d+ maps", caption), caption
        # Its own figure's number: fig3_paths_leg1.png is Figure 3, figS5_sweep.png Figure S5.
        figure = lines[number].split("/")[-1].split("_")[0].removeprefix("fig")
        assert caption.startswith(f"*Figure {figure}. "), (figure, caption)


def test_the_reports_table_1_marks_the_points_added_after_seeing_results():
    snapshot = snapshot_module()
    table = table_with(block(REPORT, snapshot.START, snapshot.END), "point of eq 7")
    sweep = pd.read_csv(RESULTS / "sweep.csv").drop_duplicates("scenario")
    assert len(table) - 1 == len(sweep)
    for row, point in zip(table[1:], sweep.itertuples(), strict=True):
        assert row[0].endswith(", exploratory") == (point.scenario in snapshot.EXPLORATORY), row[0]
    # The README's grid names the points plainly.
    readme = table_with(block(README, snapshot.START, snapshot.END), "point of eq 7")
    assert not any("exploratory" in row[0] for row in readme)


def test_a_placebo_is_named_so_and_left_out_of_the_claims_that_hold_together(tmp_path):
    snapshot = snapshot_module()
    for name in ("claims.csv", "sweep.csv", "lambda_star.csv", "maps.csv"):
        shutil.copy(RESULTS / name, tmp_path / name)
    maps = pd.read_csv(RESULTS / "maps.csv")
    originals = maps[maps["variant"] == "original"].copy()
    # The placebo adapts original maps in both arms; give it two claims "reproduced".
    originals["scenarios"] = originals["scenarios"].astype(str) + ";placebo-x"
    pd.concat([maps[maps["variant"] != "original"], originals]).to_csv(tmp_path / "maps.csv", index=False)
    claims = pd.read_csv(RESULTS / "claims.csv")
    placebo = claims[claims["scenario"] == "rho-0.4"].assign(scenario="placebo-x", verdict="reproduced")
    pd.concat([claims, placebo]).to_csv(tmp_path / "claims.csv", index=False)
    assert "placebo-x" in snapshot.placebos(tmp_path)
    rows = [line for line in snapshot.other_rows(tmp_path) if line.startswith("| placebo-x")]
    assert rows and rows[0].startswith("| placebo-x (original against original: no true difference) |")
    screen = snapshot.first_screen(tmp_path)
    assert "hold together in placebo" not in screen and "do two of the paper's three claims hold" in screen
    # The committed snapshot's placebo is found the same way, and no other scenario is taken for one.
    assert snapshot.placebos(RESULTS) == ["placebo"]


def test_the_zero_dose_says_its_share_and_the_penalty_s_own_effect_from_its_table(tmp_path):
    snapshot = snapshot_module()
    shutil.copy(RESULTS / "sweep.csv", tmp_path / "sweep.csv")
    assert snapshot.zero_dose_section(tmp_path, "results") == []  # no zero_dose.csv: no section
    from ite.study.sweep import ZERO_DOSE_COLUMNS as columns

    rows = [
        # The share and the ratios are read from their columns (0.6 is not log 1.3 / log 1.55).
        ["none", "paper", 2 / 3, "lateral_variance", 5, 5, 5, 1.3, 1.55, 0.6, 1.19, 0.8, 1.7, 0.95],
        ["none", "unit-dm", 20 / 3, "lateral_variance", 5, 5, 5, 1.3, 3.0, 0.24, 2.3, 1.4, 3.9, 0.95],
        ["none", "paper", 2 / 3, "iterations", 5, 5, 5, 1.0, 1.1, 0.0, 1.1, 0.9, 1.3, 0.95],
    ]
    pd.DataFrame(rows, columns=list(columns)).to_csv(tmp_path / "zero_dose.csv", index=False)
    section = snapshot.zero_dose_section(tmp_path, "results")
    words = snapshot.zero_dose_words(tmp_path)
    assert words in section and "[zero_dose.csv](results/zero_dose.csv)" in "\n".join(section)
    assert "m (lambda 0.667), the default reading" in words
    expected = (
        "without its penalty already gives 60 % of the point's log ratio: the ratio original / modified is "
        "1.30 without the penalty and 1.55 with it, over the 5 original maps"
    )
    assert expected in words
    assert "1.19 [0.80, 1.70], the penalty's own effect is not shown: its interval holds 1" in words
    # One row per curve point, lateral variance only.
    table = table_with("\n".join(section), "share without the penalty")
    assert [row[0] for row in table[1:]] == ["m (lambda 0.667)", "dm (lambda 6.67)"]
    assert table[2][3:] == ["3.00", "24 %", "2.30 [1.40, 3.90]"]
    # An interval wholly above 1 says the penalty lowers the variance further.
    frame = pd.read_csv(tmp_path / "zero_dose.csv")
    frame.loc[0, ["penalty_low", "penalty_high"]] = [1.05, 1.4]
    frame.to_csv(tmp_path / "zero_dose.csv", index=False)
    words = snapshot.zero_dose_words(tmp_path)
    assert "lowers the lateral variance further, the interval wholly above 1" in words
    assert "already gives" in words
    # The penalty's own interval holding 1: about the same, whatever the share's point estimate.
    frame.loc[0, ["penalty_low", "penalty_high", "share"]] = [0.7, 1.4, 1.04]
    frame.to_csv(tmp_path / "zero_dose.csv", index=False)
    words = snapshot.zero_dose_words(tmp_path)
    assert "gives about the same lateral-variance ratio (104 % of the point's log ratio)" in words
    assert "not shown: its interval holds 1" in words
    # Wholly below 1: without the penalty the variance is lower still.
    frame.loc[0, ["penalty_low", "penalty_high"]] = [0.5, 0.9]
    frame.to_csv(tmp_path / "zero_dose.csv", index=False)
    assert "lowers the lateral variance more (104 %" in snapshot.zero_dose_words(tmp_path)


def test_the_scenarios_of_extracted_maps_are_left_out_of_the_other_choices_table(tmp_path):
    snapshot = snapshot_module()
    for name in ("claims.csv", "sweep.csv", "maps.csv"):
        shutil.copy(RESULTS / name, tmp_path / name)
    claims = pd.read_csv(RESULTS / "claims.csv")
    twin = claims[claims["scenario"] == "rho-0.4"].assign(scenario="rho-0.4-pareto")
    pd.concat([claims, twin]).to_csv(tmp_path / "claims.csv", index=False)
    assert any(line.startswith("| rho-0.4-pareto |") for line in snapshot.other_rows(tmp_path))
    pd.DataFrame({"scenario": ["rho-0.4-pareto"], "dedicated": ["rho-0.4"]}).to_csv(
        tmp_path / "sources.csv", index=False
    )
    rows = snapshot.other_rows(tmp_path)
    assert not any(line.startswith("| rho-0.4-pareto |") for line in rows)
    assert any(line.startswith("| rho-0.4 |") for line in rows)


def test_the_first_screen_says_what_the_zero_dose_does_at_the_metre_reading(tmp_path):
    snapshot = snapshot_module()
    row = pd.read_csv(RESULTS / "zero_dose.csv").query("point == 'paper' and metric == 'lateral_variance'")
    own = snapshot._ratio(*row[["penalty_ratio", "penalty_low", "penalty_high"]].iloc[0])
    first = next(line for line in README.splitlines() if line.startswith("**In metres"))
    assert f"the penalty's own effect, no penalty / this reading, is {own}, none shown" in first
    # Without the zero dose's table, nothing is said of it.
    for name in ("claims.csv", "sweep.csv", "lambda_star.csv", "maps.csv", "robustness-verdict.md"):
        shutil.copy(RESULTS / name, tmp_path / name)
    assert "without its penalty" not in snapshot.first_screen(tmp_path)
    # An effect of the penalty shown is said so.
    table = pd.read_csv(RESULTS / "zero_dose.csv")
    table.loc[:, ["penalty_low", "penalty_high"]] = [1.1, 1.9]
    table.to_csv(tmp_path / "zero_dose.csv", index=False)
    assert "the penalty itself lowers it further" in snapshot.first_screen(tmp_path)


def test_the_pareto_check_is_a_section_of_the_report_only_where_the_snapshot_has_one(tmp_path):
    snapshot = snapshot_module()
    for name in ("sources.csv", "pareto_sweep.csv", "lambda_star.csv"):
        shutil.copy(RESULTS / name, tmp_path / name)
    from ite.study.sources import SOURCE_COLUMNS

    # The committed snapshot has the check; a snapshot without one (no rows) has no section.
    assert snapshot.pareto_section(tmp_path, "results")[1] == "### One map for every weight"
    pd.DataFrame(columns=list(SOURCE_COLUMNS)).to_csv(tmp_path / "sources.csv", index=False)
    assert snapshot.pareto_section(tmp_path, "results") == []

    rows = []
    for scenario, verdicts in (("paper-pareto", ("as good", "undecided", "worse")),
                               ("cm-pareto", ("as good", "as good", "better"))):  # fmt: skip
        for arm in ("original", "modified"):
            for metric, verdict in zip(
                ("lateral_variance", "iterations", "max_forward"), verdicts, strict=True
            ):
                verdict = "as good" if arm == "original" else verdict
                rows.append([scenario, scenario.removesuffix("-pareto"), arm, metric, 5, 5, 1.1, 0.9, 1.3,
                             0.95, 1.2, verdict, 0.95])  # fmt: skip
    pd.DataFrame(rows, columns=list(SOURCE_COLUMNS)).to_csv(tmp_path / "sources.csv", index=False)
    sweep = pd.read_csv(RESULTS / "sweep.csv")
    twins = sweep[sweep["scenario"].isin(["paper", "unit-cm"])].copy()
    twins["scenario"] = twins["scenario"].map({"paper": "paper-pareto", "unit-cm": "cm-pareto"})
    twins.to_csv(tmp_path / "pareto_sweep.csv", index=False)
    star = pd.read_csv(RESULTS / "lambda_star.csv")
    star = star[star["maps"].fillna("dedicated") != "pareto"]  # the committed snapshot's own curve
    pd.concat([star, star.assign(maps="pareto", estimate=12.5, ci_low=9.0, ci_high=20.0)]).to_csv(
        tmp_path / "lambda_star.csv", index=False
    )
    section = "\n".join(snapshot.pareto_section(tmp_path, "results"))
    # The original arm once (3 ratios), each twin's modified arm (3 each): 9 ratios.
    assert "of 9 ratios extracted / dedicated, 6 as good, 1 worse, 1 better, 1 undecided" in section
    own = snapshot.study_star(star)
    against = f"{snapshot.lambda_text(own['estimate'])} [{snapshot.lambda_text(own['ci_low'])}, "
    assert f"reaches 4 at lambda 12.5 [9.00, 20.0] (paired by map seed), against {against}" in section
    table = table_with(section, "maps of")
    assert [row[0] for row in table[1:]] == [
        "the original fitness",
        "m (lambda 0.667), the default reading",
        "cm (lambda 66.7)",
    ]
    assert table[2][1:] == [
        "as good, 1.10 [0.90, 1.30]",
        "undecided, 1.10 [0.90, 1.30]",
        "worse, 1.10 [0.90, 1.30]",
    ]
    assert "Figure S6" not in section  # no figure in this snapshot, no link to one


def test_the_zero_dose_clause_gives_both_ratios_over_the_original_maps_they_share(tmp_path):
    from ite.study.sweep import ZERO_DOSE_COLUMNS as columns

    snapshot = snapshot_module()
    assert snapshot.zero_dose_clause(tmp_path, "paper") == ""  # no zero_dose.csv: no clause
    rows = [
        ["none", "paper", 2 / 3, "lateral_variance", 5, 10, 5, 1.58, 1.42, 1.3, 0.9, 0.62, 1.31, 0.95],
        ["none", "unit-24", 16.0, "lateral_variance", 5, 7, 5, 1.58, 4.05, 0.33, 2.57, 1.79, 3.69, 0.95],
    ]
    pd.DataFrame(rows, columns=list(columns)).to_csv(tmp_path / "zero_dose.csv", index=False)
    clause = snapshot.zero_dose_clause(tmp_path, "paper")
    shared = "over the 5 original maps the two share"
    assert f"about the same ratio (1.58 against this reading's 1.42, {shared})" in clause
    assert "0.90 [0.62, 1.31], none shown" in clause
    clause = snapshot.zero_dose_clause(tmp_path, "unit-24")
    assert f"gives a ratio of 1.58 against this reading's 4.05, {shared}" in clause
    assert "the penalty itself lowers it further: no penalty / this reading 2.57 [1.79, 3.69]" in clause
    assert snapshot.zero_dose_clause(tmp_path, "unit-cm") == ""  # no row for the reading


def test_numbers_in_words_are_listed_smallest_first_the_last_after_or():
    snapshot = snapshot_module()
    assert snapshot._either([5]) == "5"
    assert snapshot._either([10, 5, 5]) == "5 or 10"
    assert snapshot._either([10, 7, 5]) == "5, 7 or 10"


def test_the_first_screen_says_lowers_only_where_the_metre_readings_effect_is_shown(tmp_path):
    snapshot = snapshot_module()
    for name in ("claims.csv", "sweep.csv", "lambda_star.csv", "maps.csv", "robustness-verdict.md"):
        shutil.copy(RESULTS / name, tmp_path / name)
    claims = pd.read_csv(RESULTS / "claims.csv")
    lateral = (claims["scenario"] == "paper") & (claims["metric"] == "lateral_variance")

    def first_sentence(effect_shown: bool, ratio: float) -> str:
        claims.loc[lateral, ["effect_shown", "ratio"]] = [effect_shown, ratio]
        claims.to_csv(tmp_path / "claims.csv", index=False)
        return next(line for line in snapshot.first_screen(tmp_path).splitlines() if "In metres" in line)

    assert "is, with no effect shown, 1.20 [" in first_sentence(False, 1.2)
    assert "the modification lowers the lateral variance by a ratio of 1.50 [" in first_sentence(True, 1.5)
    assert "the modification raises the lateral variance" in first_sentence(True, 0.6)


def test_table_2s_caption_names_every_scenario_that_adapts_a_points_modified_maps_again():
    from ite.study.map_sharing import maps_by_scenario
    from ite.study.sweep import point_name

    snapshot = snapshot_module()
    words = snapshot.shared_words(RESULTS)
    sweep = pd.read_csv(RESULTS / "sweep.csv").drop_duplicates("scenario").set_index("scenario")
    owners = {
        name: of.get("modified") for name, of in maps_by_scenario(pd.read_csv(RESULTS / "maps.csv")).items()
    }
    others = set(pd.read_csv(RESULTS / "claims.csv")["scenario"]) - set(sweep.index)
    found = 0
    for point in sweep.index:
        for other in others:
            if owners.get(other) and owners.get(point) and owners[other] <= owners[point]:
                found += 1
                name = point_name({**sweep.loc[point], "scenario": point})
                which = (
                    "the maps of"
                    if owners[other] == owners[point]
                    else f"of the {len(owners[point])} maps of"
                )
                sentence = next(s for s in words.split("not replications.") if other in s)
                assert f"{which} {name}" in sentence, (other, point)
    # rho-0.4 and its kin adapt five of the metre reading's maps; unit-cm-raw-gp the centimetre point's.
    assert found >= 2 and words.count("re-adaptations of the same maps") >= 2


def test_the_report_checks_the_curve_on_the_point_nearest_four_fold_left_out():
    from ite.study.sweep import held_out_point, nearest_point, study_star

    snapshot = snapshot_module()
    points = pd.read_csv(RESULTS / "sweep.csv").drop_duplicates("scenario")
    star = study_star(pd.read_csv(RESULTS / "lambda_star.csv"))
    nearest = nearest_point(points, float(star["estimate"]))
    held = held_out_point(pd.read_csv(RESULTS / "replicates.csv"), points, nearest, method=star["method"])
    words = snapshot.held_out_words(RESULTS)
    measured = snapshot._ratio(held["measured"], held["measured_low"], held["measured_high"])
    interpolated = snapshot._ratio(held["interpolated"], held["interpolated_low"], held["interpolated_high"])
    assert f"it measures {measured}, {'inside' if held['measured_inside'] else 'outside'}" in words
    assert f"interpolate a lateral-variance ratio of {interpolated}" in words
    # The measured ratio is the sweep's own, the same test at the point itself.
    own = (
        pd.read_csv(RESULTS / "sweep.csv")
        .set_index(["scenario", "metric"])
        .loc[(nearest, "lateral_variance")]
    )
    assert held["measured"] == pytest.approx(own["ratio"]) and held["measured_low"] == pytest.approx(
        own["ci_low"]
    )
    assert words in block(REPORT, snapshot.START, snapshot.END)


def test_the_claims_that_do_not_hold_are_told_apart_as_failed_or_undecided():
    snapshot = snapshot_module()
    words = snapshot.claims_held_words(
        {"lateral_variance": "inconclusive", "iterations": "not reproduced", "max_forward": "opposite"}
    )
    assert words == (
        "none of the three claims holds there (the trials and distance claims fail; "
        "the lateral variance claim is undecided)"
    )
    both_open = snapshot.claims_held_words(
        {"lateral_variance": "reproduced", "iterations": "inconclusive", "max_forward": "inconclusive"}
    )
    assert (
        both_open
        == "only the lateral variance claim holds there (the trials and distance claims are undecided)"
    )


def test_the_first_screen_gives_the_nearest_points_three_claims_and_the_trials_direction():
    snapshot = snapshot_module()
    from ite.study.sweep import nearest_point, study_star

    points = pd.read_csv(RESULTS / "sweep.csv").drop_duplicates("scenario")
    nearest = nearest_point(points, float(study_star(pd.read_csv(RESULTS / "lambda_star.csv"))["estimate"]))
    claims = pd.read_csv(RESULTS / "claims.csv").set_index(["scenario", "metric"]).loc[nearest]
    (sentence,) = [line for line in README.splitlines() if line.startswith("**Four-fold needs")]
    trials = claims.loc["iterations"]
    assert f"trials {snapshot._ratio(trials['ratio'], trials['ci_low'], trials['ci_high'])}, " in sentence
    if trials["effect_shown"]:
        side = "more" if trials["ratio"] < 1 else "fewer"
        assert f"{side} trials with the modification" in sentence
    assert snapshot.claims_held_words(claims["verdict"].to_dict()) in sentence


def test_the_scenarios_of_extracted_maps_are_kept_out_of_the_study_of_the_claims(tmp_path):
    snapshot = snapshot_module()
    maps = pd.DataFrame(
        [
            {"map": "o0", "variant": "original", "map_seed": 0, "scenarios": "paper;unit-24", "source": None},
            {"map": "m0", "variant": "modified", "map_seed": 0, "scenarios": "paper", "source": None},
            {"map": "x0", "variant": "original", "map_seed": 0, "scenarios": "paper-pareto", "source": "p0"},
            {"map": "y0", "variant": "modified", "map_seed": 0, "scenarios": "paper-pareto", "source": "p0"},
        ]
    )
    maps.to_csv(tmp_path / "maps.csv", index=False)
    claims = pd.DataFrame({"scenario": ["paper", "unit-24", "paper-pareto"], "verdict": ["a", "b", "c"]})
    claims.to_csv(tmp_path / "claims.csv", index=False)
    assert snapshot.check_scenarios(tmp_path) == ["paper-pareto"]
    assert snapshot.study_claims(tmp_path)["scenario"].tolist() == ["paper", "unit-24"]
    assert snapshot._dedicated(maps)["map"].tolist() == ["o0", "m0"]
    # A snapshot from before the source column has no check.
    maps.drop(columns="source").to_csv(tmp_path / "maps.csv", index=False)
    assert snapshot.check_scenarios(tmp_path) == []
