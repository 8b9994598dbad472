"""The README's Results section and the committed snapshot in docs/results/ agree."""

import importlib.util
import re
from pathlib import Path

import pandas as pd

ROOT = Path(__file__).resolve().parents[2]
README = (ROOT / "README.md").read_text()


def snapshot_module():
    spec = importlib.util.spec_from_file_location("snapshot", ROOT / "docs" / "snapshot.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_every_file_the_readme_links_exists():
    links = re.findall(r"\]\(([^)#\s]+)\)", README)
    local = [link for link in links if not link.startswith("http")]
    missing = [link for link in local if not (ROOT / link).exists()]
    assert local and not missing, missing


def test_the_readmes_results_are_the_snapshots_own_numbers():
    snapshot = snapshot_module()
    block = re.search(re.escape(snapshot.START) + ".*?" + re.escape(snapshot.END), README, flags=re.S)
    assert block, "README.md has no results block"
    assert block[0] == snapshot.results_block(), (
        "README's Results differ from docs/results/: run docs/snapshot.py"
    )


def test_the_verdict_table_quotes_the_statistics_csv():
    statistics = pd.read_csv(ROOT / "docs" / "results" / "statistics.csv")
    overall = statistics[statistics.damage == "all"].set_index("metric")
    for metric in ("lateral_variance", "iterations", "max_forward"):
        row = overall.loc[metric]
        cell = f"{row['ratio']:.2f} [{row['ratio_ci_low']:.2f}, {row['ratio_ci_high']:.2f}]"
        assert cell in README, metric


def test_ratios_keep_three_significant_digits_from_one_to_the_millimetre_readings_tens():
    snapshot = snapshot_module()
    assert snapshot._ratio(1.5499, 1.0458, 2.2971) == "1.55 [1.05, 2.30]"
    assert snapshot._ratio(68.26, 53.31, 87.41) == "68.3 [53.3, 87.4]"
    assert snapshot._ratio(63.9, 9.97, 110.4) == "63.9 [9.97, 110]"


def test_no_readme_line_says_agrees_beside_a_weak_test_without_a_reason():
    # The single-map table: claim | paper | original | modified | ratio | p (paired) | agrees.
    snapshot = snapshot_module()
    rows = [
        line for line in snapshot.results_block().splitlines() if line.startswith("| ") and "---" not in line
    ]
    base = [row.strip("| ").split(" | ") for row in rows if row.count(" | ") == 6 and "claim |" not in row]
    assert len(base) == 3
    for cells in base:
        if cells[6].startswith("yes") and float(cells[5]) >= 0.05:
            assert "(" in cells[6], f"a 'yes' beside a non-significant test, no reason given: {cells}"


def test_the_snapshot_names_its_commit_runs_and_machine():
    text = (ROOT / "docs" / "results" / "SNAPSHOT.md").read_text()
    assert re.search(r"made at commit `[0-9a-f]{7,40}`", text) and "cores" in text and "snakemake" in text
    gifs = list((ROOT / "docs" / "results").glob("*.gif"))
    assert gifs and all(g.stat().st_size < 5 * 2**20 for g in gifs)


def test_the_verdicts_say_what_their_csvs_say():
    from ite.study.analysis import CLAIMS
    from ite.study.claims import assess

    results = ROOT / "docs" / "results"
    statistics = pd.read_csv(results / "statistics.csv")
    summary = pd.read_csv(results / "summary.csv")
    overall = statistics[statistics.damage == "all"].set_index("metric")
    verdict = (results / "verdict.md").read_text()
    sections = re.split(r"^## Claim \d+: ", verdict, flags=re.M)[1:]
    assert len(sections) == len(CLAIMS)
    for assessment, section in zip(assess(summary, statistics), sections, strict=True):
        said = re.search(r"\*\*(Agrees|Does not agree)[.,]", section)[1] == "Agrees"
        assert said == assessment.agrees, assessment.metric
        row = overall.loc[assessment.metric]
        ratio = re.search(r"ratio original / modified: (\S+) \[95 % CI conditional on one map per variant "
                          r"\[(\S+), (\S+)\]\]", section)  # fmt: skip
        measured = [float(value) for value in ratio.groups()]
        expected = [row["ratio"], row["ratio_ci_low"], row["ratio_ci_high"]]
        assert measured == [float(f"{value:.3g}") for value in expected], assessment.metric

    if not (results / "claims.csv").exists():
        return
    claims = pd.read_csv(results / "claims.csv")
    robustness = (results / "robustness-verdict.md").read_text()
    for claim in CLAIMS:
        section = robustness.split(f"> {claim['quote']}")[1]
        named = re.search(r"^- reproduced: (.*)$", section, flags=re.M)[1]
        held = claims[(claims.metric == claim["metric"]) & claims.agrees].scenario.tolist()
        assert named == (", ".join(held) or "in no scenario"), claim["metric"]


def test_the_snapshot_holds_every_experiment_behind_its_numbers():
    from ite.study import analysis

    results = ROOT / "docs" / "results"
    summary = pd.read_csv(results / "summary.csv")
    recomputed = analysis.statistics_table(summary, resamples=200)
    committed = pd.read_csv(results / "statistics.csv")
    # Means, ratios and tests recompute exactly from the committed experiments (the
    # bootstrap's ends need the study's own resamples).
    columns = ["mean_original", "mean_modified", "ratio", "p_wilcoxon", "p_mannwhitney"]
    pd.testing.assert_frame_equal(recomputed[columns], committed[columns])
    for scenario in (results / "scenarios").glob("*/summary.csv"):
        assert set(pd.read_csv(scenario).variant) == {"original", "modified"}, scenario


def test_the_report_quotes_the_snapshot_and_its_links_exist():
    snapshot = snapshot_module()
    report = (ROOT / "docs" / "report.md").read_text()
    block = re.search(re.escape(snapshot.START) + ".*?" + re.escape(snapshot.END), report, flags=re.S)
    assert block and block[0] == snapshot.results_block(links="results"), "run docs/snapshot.py"
    links = [link for link in re.findall(r"\]\(([^)#\s]+)", report) if not link.startswith("http")]
    missing = [link for link in links if not (ROOT / "docs" / link).exists()]
    assert links and not missing, missing
    for heading in ("## Abstract", "## Introduction", "## Methods", "## Results", "## Discussion"):
        assert heading in report, heading
    prose = re.sub(re.escape(snapshot.START) + ".*?" + re.escape(snapshot.END), "", report, flags=re.S)
    assert len(prose.split()) < 3000  # about six pages of text


def test_replace_block_swaps_the_block_or_adds_it_after_the_first_section():
    snapshot = snapshot_module()
    block = f"{snapshot.START}\nnew\n{snapshot.END}"
    old = f"# T\n\nintro\n\n{snapshot.START}\nold\n{snapshot.END}\n\n## Next\n"
    assert snapshot.replace_block(old, block) == f"# T\n\nintro\n\n{block}\n\n## Next\n"
    assert (
        snapshot.replace_block("# T\n\nintro\n\n## Next\nrest\n", block)
        == f"# T\n\nintro\n\n{block}\n\n## Next\nrest\n"
    )
    assert snapshot.replace_block("# T only\n", block) == f"# T only\n\n{block}\n"


def test_run_record_reads_a_snakemake_log(tmp_path):
    log = tmp_path / "run.snakemake.log"
    log.write_text(
        "Config file(s): ['config/config.yaml']\nDate: 2026-12-15 21:00:00\n"
        "Command: snakemake --cores 2\n3 of 7 steps (43%) done\n7 of 7 steps (100%) done\n"
        "Elapsed time: 0:10:00.5\n"
    )
    record = snapshot_module().run_record(log)
    assert record["command"] == "snakemake --cores 2" and record["elapsed"] == "0:10:00.5"
    assert record["done"] == ["7 of 7 steps (100%) done"] and record["date"] == "2026-12-15 21:00:00"
    assert record["configs"] == "['config/config.yaml']"


def test_make_gif_keeps_ten_frames_a_second_at_its_width(tmp_path):
    import numpy as np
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
    claims = pd.read_csv(ROOT / "docs" / "results" / "claims.csv")
    maps = claims.groupby("scenario")["n_maps"].unique()
    for scenario, counts in maps.items():
        wanted = (config["scenarios"].get(scenario) or {}).get("map_seeds", config["map_seeds"])
        assert list(counts) == [wanted], scenario
