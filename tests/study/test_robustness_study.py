"""A tiny robustness study end to end: scenarios, map replicates, shared maps, the claims and S3/S4."""

import json

import numpy as np
import pandas as pd
import pytest
from conftest import ROOT, SMOKE, STUDY_TABLES, run_to_the_end

from ite.study import analysis, map_sharing, robustness

TINY = ROOT / "tests" / "data" / "robustness-tiny.yaml"
SCENARIOS = ["base", "unit-cm", "rho-0.4", "base-pareto", "unit-cm-pareto"]


@pytest.fixture(scope="module")
def tiny(tmp_path_factory):
    """tests/data/robustness-tiny.yaml on the smoke config, run once; returns its results/ folder."""
    return run_to_the_end(tmp_path_factory.mktemp("robustness"), SMOKE, TINY)


def test_each_scenario_is_a_complete_study(tiny):
    for name in SCENARIOS:
        root = tiny / "scenarios" / name
        for table in STUDY_TABLES:
            assert (root / table).stat().st_size > 0, (name, table)
        for figure in ("fig5_iterations", "fig6_distance", "fig7_variance"):
            assert (root / "figures" / f"{figure}.png").exists()
    assert not (tiny / "summary.csv").exists()  # with scenarios, the base is not a study of its own


def test_replicates_are_paired_and_kept_apart(tiny):
    summary = pd.read_csv(tiny / "scenarios" / "rho-0.4" / "summary.csv")
    assert list(summary.columns) == list(analysis.SUMMARY_COLUMNS)
    assert len(summary) == 2 * 2 * 1 * 3  # variants x map seeds x damages x seeds
    assert sorted(set(summary.map_seed)) == [0, 1]
    assert len(analysis.paired(summary, "iterations")) == 2 * 3
    baselines = pd.read_csv(tiny / "scenarios" / "rho-0.4" / "baselines.csv")
    assert set(baselines.method) == {"map-best"} and sorted(set(baselines.map_seed)) == [0, 1]


def test_scenarios_layer_on_the_base_without_defaults(tiny):
    # The base (smoke + tiny) sets max_trials 5 and kappa 0.07; rho-0.4 sets only the length scale.
    path = tiny / "scenarios" / "rho-0.4" / "adaptation" / "map-seed1" / "modified" / "leg-1" / "seed2.json"
    document = json.loads(path.read_text())
    assert document["adaptation"]["length_scale"] == 0.4
    assert (document["adaptation"]["kappa"], document["adaptation"]["max_trials"]) == (0.07, 5)
    assert document["map_seed"] == 1 and len(document["map_checksum"]) == 64
    base = json.loads(
        (tiny / "scenarios" / "base" / "adaptation" / "modified" / "leg-1" / "seed0.json").read_text()
    )
    assert base["adaptation"]["length_scale"] == 0.1 and base["map_seed"] == 0


def test_maps_are_built_once_and_shared(tiny):
    maps = pd.read_csv(tiny / "robustness" / "maps.csv")
    assert list(maps.columns) == list(robustness.MAP_COLUMNS)
    # Original maps, stored in metres, serve every unit: 2 of them and 4 modified ones; the Pareto
    # scenarios' 6 maps (2 original, 2 in metres, 2 in centimetres) are extracted from 2 Pareto maps,
    # which maps.csv leaves out (no map of one fitness).
    assert len(maps) == 12 and len(list((tiny / "maps").iterdir())) == 14
    extracted = maps[maps.source.fillna("") != ""]
    assert len(extracted) == 6
    assert set(extracted[extracted.variant == "original"].scenarios) == {"base-pareto;unit-cm-pareto"}
    assert all(name.startswith("pareto-seed") for name in extracted.source)
    maps = maps[maps.source.fillna("") == ""]
    original = maps[maps.variant == "original"]
    assert set(original.scenarios) == {"base;unit-cm;rho-0.4"} and set(original.length_unit) == {"m"}
    modified = maps[maps.variant == "modified"]
    assert set(modified[modified.length_unit == "m"].scenarios) == {"base;rho-0.4"}
    assert set(modified[modified.length_unit == "cm"].scenarios) == {"unit-cm"}
    assert (maps.best_max_forward > 0).all() and (maps.coverage > 0).all()
    # A map of the base's settings and first map seed keeps its plain name.
    assert {"original", "modified"} <= set(maps["map"])


def test_the_shipped_map_is_restored_not_built(tiny):
    from ite.qd import shipped

    (entry,) = shipped.read_manifest(ROOT / "tests" / "data" / "shipped-maps").values()
    assert (tiny / "logs" / "restore_map" / f"{entry.name}.log").exists()
    assert not (tiny / "logs" / "build_map" / f"{entry.name}.log").exists()
    assert (tiny / "maps" / entry.name / "map.csv").read_bytes() == __import__("gzip").decompress(
        (ROOT / "tests" / "data" / "shipped-maps" / entry.map_archive).read_bytes()
    )


def checksums(root, variant):
    """Map seed -> the checksum of the map each experiment of a study's variant adapted with."""
    found = {}
    for path in (root / "adaptation").rglob("*.json"):
        document = json.loads(path.read_text())
        if document["fitness"]["name"] == variant:
            found.setdefault(document["map_seed"], set()).add(document["map_checksum"])
    assert all(len(values) == 1 for values in found.values())
    return {seed: values.pop() for seed, values in found.items()}


def test_each_scenario_adapts_with_its_own_maps(tiny):
    from ite.qd.maps import load_map

    maps = pd.read_csv(tiny / "robustness" / "maps.csv")
    for scenario in SCENARIOS:
        root = tiny / "scenarios" / scenario
        for variant in ("original", "modified"):
            for seed, checksum in checksums(root, variant).items():
                (name,) = maps[
                    (maps.variant == variant)
                    & (maps.map_seed == seed)
                    & maps.scenarios.str.split(";").apply(lambda users, s=scenario: s in users)
                ]["map"]
                assert load_map(tiny / "maps" / name).attrs["checksum"] == checksum, (scenario, variant, seed)
    base, cm = tiny / "scenarios" / "base", tiny / "scenarios" / "unit-cm"
    assert checksums(base, "modified") != checksums(cm, "modified")
    assert checksums(base, "original") == checksums(cm, "original")
    assert checksums(base, "modified") == checksums(tiny / "scenarios" / "rho-0.4", "modified")


def test_the_original_map_read_in_centimetres_adapts_as_in_metres(tiny):
    summary = {s: pd.read_csv(tiny / "scenarios" / s / "summary.csv") for s in ("base", "unit-cm")}
    base, cm = (
        summary[s][summary[s].variant == "original"].reset_index(drop=True) for s in ("base", "unit-cm")
    )
    same = ["map_seed", "damage", "seed", "iterations", "stopped_by", "max_forward", "lateral_variance"]
    pd.testing.assert_frame_equal(base[same], cm[same])
    # The performance is read in the study's unit: 100 times the metres.
    assert np.allclose(cm.best_performance, 100 * base.best_performance)


def welch_by_hand(log_original, log_modified, level=0.95):
    """exp of the Welch t interval on two samples of log means, written out without ite.study."""
    n = len(log_original)
    a, b = np.var(log_original, ddof=1), np.var(log_modified, ddof=1)
    estimate = np.mean(log_original) - np.mean(log_modified)
    se = np.sqrt((a + b) / n)
    if se == 0:
        return np.exp(estimate), np.exp(estimate), np.exp(estimate), np.nan
    df = (n - 1) * (a + b) ** 2 / (a**2 + b**2)
    t = __import__("scipy").stats.t
    half = t.ppf(0.5 + level / 2, df) * se
    p = 2 * t.sf(abs(estimate) / se, df)
    return np.exp(estimate), np.exp(estimate - half), np.exp(estimate + half), p


def verdict_by_hand(metric, ratio, low, high, eq_low, eq_high, p_primary):
    """The three rules of the report's Methods, restated here as a second reading of them."""
    shown = np.isfinite(p_primary) and p_primary < 0.05
    if not np.isfinite(ratio):
        return "inconclusive"
    if metric == "lateral_variance":
        if shown and ratio < 1:
            return "opposite"
        if shown and 3 <= ratio <= 5:
            return "reproduced"
        return "not reproduced" if high < 3 or low > 5 else "inconclusive"
    if metric == "iterations":
        if 0.8 <= eq_low and eq_high <= 1.25:
            return "reproduced"
        return "not reproduced" if shown else "inconclusive"
    if shown:
        return "reproduced" if ratio < 1 else "opposite"
    return "not reproduced" if eq_low >= 0.8 else "inconclusive"


def test_the_claims_table_agrees_with_each_scenarios_statistics(tiny):
    claims = pd.read_csv(tiny / "robustness" / "claims.csv")
    assert list(claims.columns) == list(robustness.CLAIM_COLUMNS)
    assert claims[["scenario", "claim"]].values.tolist() == [
        [s, c["claim"]] for s in SCENARIOS for c in analysis.CLAIMS
    ]
    assert (claims.n_maps == 2).all() and (claims.ci_method == "t-welch").all()
    assert claims.set_index("scenario").loc["rho-0.4", "n_experiments"].tolist() == [6, 6, 6]
    replicates = pd.read_csv(tiny / "robustness" / "replicates.csv")
    assert list(replicates.columns) == list(robustness.REPLICATE_COLUMNS) and len(replicates) == 5 * 3 * 2
    for scenario, part in claims.groupby("scenario"):
        stats = pd.read_csv(tiny / "scenarios" / scenario / "statistics.csv")
        summary = pd.read_csv(tiny / "scenarios" / scenario / "summary.csv")
        overall = stats[stats.damage == "all"].set_index("metric")
        raw = {}
        for row in part.itertuples():
            assert row.ci_low_within == overall.loc[row.metric, "ratio_ci_low"]
            assert row.pooled_ratio == overall.loc[row.metric, "ratio"]
            # The map-level ratio by hand: per map seed, the ratio of the variants' means.
            pair = analysis.paired(summary, row.metric)
            means = pair.groupby("map_seed")[["original", "modified"]].mean()
            logs_o, logs_m = np.log(means.original.to_numpy()), np.log(means.modified.to_numpy())
            ratio, low, high, p = welch_by_hand(logs_o, logs_m)
            assert row.ratio == pytest.approx(ratio)
            # A zero spread gives an interval of one point, checked too: nothing is skipped.
            assert (row.ci_low, row.ci_high) == (pytest.approx(low), pytest.approx(high))
            assert (row.ci_low_welch, row.ci_high_welch) == (pytest.approx(low), pytest.approx(high))
            assert np.isnan(row.p_replicates) if np.isnan(p) else row.p_replicates == pytest.approx(p)
            raw[row.metric] = p
            per_map = replicates[(replicates.scenario == scenario) & (replicates.metric == row.metric)]
            assert per_map.ratio.to_numpy() == pytest.approx((means.original / means.modified).to_numpy())
        # Holm over the scenario's three claims, by hand, and each verdict by its rule.
        finite = sorted((p, m) for m, p in raw.items() if np.isfinite(p))
        adjusted, running = {}, 0.0
        for k, (p, m) in enumerate(finite):
            running = max(running, min(1.0, (len(finite) - k) * p))
            adjusted[m] = running
        for row in part.itertuples():
            expected = adjusted.get(row.metric, np.nan)
            assert (
                np.isnan(row.p_holm_scenario)
                if np.isnan(expected)
                else row.p_holm_scenario == pytest.approx(expected)
            )
            verdict = verdict_by_hand(
                row.metric, row.ratio, row.ci_low, row.ci_high, row.eq_low, row.eq_high, expected
            )
            assert row.verdict == verdict and bool(row.agrees) == (verdict == "reproduced"), row
    assert (tiny / "robustness" / "damages.csv").stat().st_size > 0
    verdict = (tiny / "robustness" / "verdict.md").read_text()
    # One section per claim, and one naming the maps base and rho-0.4 share.
    headings = [line for line in verdict.splitlines() if line.startswith("## ")]
    assert headings == [
        "## lateral variance",
        "## iterations",
        "## max forward",
        "## Maps shared between scenarios",
    ]
    assert "improved by four times" in verdict and "**Primary p**" in verdict
    # base is a point of the sweep (it changes no fitness setting): named by its unit and lambda.
    shared = (
        "serve m (lambda 0.667), the default reading; rho-0.4: across these scenarios they are the same maps"
    )
    assert shared in verdict


def test_the_sweep_has_the_points_that_change_only_eq_7(tiny):
    sweep = pd.read_csv(tiny / "robustness" / "sweep.csv")
    # base (no overrides) and unit-cm are points; rho-0.4 changes the GP and the seeds.
    assert sweep.drop_duplicates("scenario").scenario.tolist() == ["base", "unit-cm"]
    assert sweep.drop_duplicates("scenario").penalty_weight.tolist() == pytest.approx([2 / 3, 200 / 3])
    claims = pd.read_csv(tiny / "robustness" / "claims.csv").set_index(["scenario", "metric"])
    for row in sweep.itertuples():
        assert row.verdict == claims.loc[(row.scenario, row.metric), "verdict"]
    star = pd.read_csv(tiny / "robustness" / "lambda_star.csv")
    # The study's own curve first; a second row is the curve of extracted maps (the test below).
    assert star.points[0] == "base;unit-cm" and star.method[0] == "t-welch" and star.maps[0] == "dedicated"


def test_figures_s3_s4_and_s5(tiny):
    for name in ("figS3_map_measures", "figS4_robustness", "figS5_sweep"):
        png = tiny / "figures" / f"{name}.png"
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 20_000
        assert (tiny / "figures" / f"{name}.pdf").read_bytes()[:5] == b"%PDF-"


def test_the_new_map_columns_are_in_every_map(tiny):
    from ite.qd.maps import MEASURE_COLUMNS, load_map

    for directory in (tiny / "maps").iterdir():
        if directory.name.startswith("pareto-seed"):
            continue  # a Pareto map has its own format (tests/qd/test_pareto_maps.py)
        frame = load_map(directory)
        assert all(np.isfinite(frame[c]).all() for c in MEASURE_COLUMNS)


def test_maps_by_scenario_reads_each_maps_scenarios_by_variant():
    maps = pd.DataFrame(
        {
            "map": ["o0", "o5", "m0"],
            "variant": ["original", "original", "modified"],
            "scenarios": ["paper;placebo", "placebo", "paper"],
        }
    )
    assert map_sharing.maps_by_scenario(maps) == {
        "paper": {"original": {"o0"}, "modified": {"m0"}},
        "placebo": {"original": {"o0", "o5"}},
    }


def test_a_scenario_of_extracted_maps_is_set_beside_its_dedicated_twin_and_is_no_point(tiny):
    table = pd.read_csv(tiny / "robustness" / "sources.csv")
    pairs = table.drop_duplicates("scenario").set_index("scenario")["dedicated"].to_dict()
    assert pairs == {"base-pareto": "base", "unit-cm-pareto": "unit-cm"}
    # Per pair, two arms x three measures, each over the two map seeds of each side.
    assert len(table) == 12 and set(table["n_extracted"]) == {2} and set(table["n_dedicated"]) == {2}
    assert set(table["verdict"]) <= {"as good", "worse", "better", "undecided"}
    replicates = pd.read_csv(tiny / "robustness" / "replicates.csv")
    replicates = replicates.set_index(["scenario", "metric", "map_seed"]).sort_index()
    row = table[(table["scenario"] == "base-pareto") & (table["arm"] == "modified")]
    row = row[row["metric"] == "lateral_variance"].iloc[0]
    by_hand = np.exp(
        np.mean(np.log(replicates.loc[("base-pareto", "lateral_variance"), "mean_modified"]))
        - np.mean(np.log(replicates.loc[("base", "lateral_variance"), "mean_modified"]))
    )
    assert row["ratio"] == pytest.approx(by_hand)
    assert "base-pareto" not in set(pd.read_csv(tiny / "robustness" / "sweep.csv")["scenario"])


def test_the_scenarios_of_extracted_maps_are_a_holm_family_of_their_own(tiny):
    from ite.study.inference import holm

    claims = pd.read_csv(tiny / "robustness" / "claims.csv")
    checks = claims["scenario"].isin(["base-pareto", "unit-cm-pareto"])
    assert checks.sum() == 6 and (~checks).sum() > 6
    for family in (checks, ~checks):
        part = claims[family]
        assert part["p_replicates_holm"].tolist() == pytest.approx(
            holm(part["p_replicates"]).tolist(), nan_ok=True
        )
    page = (tiny / "robustness" / "verdict.md").read_text()
    assert "of the 2 scenarios of maps extracted from Pareto maps" in page


def test_the_sweep_from_extracted_maps_is_a_second_curve_with_its_own_lambda_star(tiny):
    pareto = pd.read_csv(tiny / "robustness" / "pareto_sweep.csv")
    assert pareto.drop_duplicates("scenario").scenario.tolist() == ["base-pareto", "unit-cm-pareto"]
    claims = pd.read_csv(tiny / "robustness" / "claims.csv").set_index(["scenario", "metric"])
    for row in pareto.itertuples():
        assert row.ratio == claims.loc[(row.scenario, row.metric), "ratio"]
    star = pd.read_csv(tiny / "robustness" / "lambda_star.csv")
    assert star["maps"].tolist() == ["dedicated", "pareto"]
    # Both of a seed's points come from its one Pareto map: paired by map seed, not Welch.
    assert star["method"].tolist() == ["t-welch", "t-paired"]
    assert star["points"].tolist() == ["base;unit-cm", "base-pareto;unit-cm-pareto"]


def test_each_extracted_map_is_set_beside_its_dedicated_twin_at_the_map_level_and_drawn(tiny):
    table = pd.read_csv(tiny / "robustness" / "map_sources.csv")
    # The original arm's extracted maps once per seed, each modified arm's per twin and seed.
    expected = [("original", "base-pareto"), ("modified", "base-pareto"), ("modified", "unit-cm-pareto")]
    assert sorted(zip(table.arm, table.scenario, strict=True)) == sorted(expected * 2)
    maps = pd.read_csv(tiny / "robustness" / "maps.csv").set_index("map")
    for row in table.itertuples():
        assert maps.loc[row.extracted_map, "source"].startswith("pareto-seed")
        assert row.coverage_dedicated == pytest.approx(maps.loc[row.dedicated_map, "coverage"])
        assert row.coverage_extracted == pytest.approx(maps.loc[row.extracted_map, "coverage"])
        assert 0 <= row.shared_cells <= 1
    assert (tiny / "figures" / "figS6_sources.png").stat().st_size > 0


def _sharing_table() -> pd.DataFrame:
    """paper and placebo adapt original seeds 0-9, rho and cully 0-4 of them and of paper's modified 0-9."""
    rows = []
    for seed in range(10):
        scenarios = ["paper", "placebo"] + (["rho", "cully"] if seed < 5 else [])
        rows.append(
            {"map": f"o{seed}", "variant": "original", "map_seed": seed, "scenarios": ";".join(scenarios)}
        )
        modified = ["paper"] + (["rho", "cully"] if seed < 5 else [])
        rows.append(
            {"map": f"m{seed}", "variant": "modified", "map_seed": seed, "scenarios": ";".join(modified)}
        )
    rows.append({"map": "u0", "variant": "modified", "map_seed": 0, "scenarios": "unit-24"})
    return pd.DataFrame(rows)


def test_shared_maps_names_equal_sets_and_sets_that_are_some_of_anothers():
    lines = map_sharing.shared_maps(_sharing_table(), {"paper": "m (lambda 0.667)"})
    assert lines == [
        "- The same 10 original maps (map seeds 0-9) serve m (lambda 0.667); placebo: across these "
        "scenarios they are the same maps adapted again, not independent replications.",
        "- The same 5 original maps (map seeds 0-4) serve rho; cully: across these scenarios they are "
        "the same maps adapted again, not independent replications.",
        "- The 5 original maps of rho; cully (map seeds 0-4) are 5 of the 10 that m (lambda 0.667); placebo "
        "adapt (map seeds 0-9): those 5 are the same maps adapted again, not independent replications.",
        "- The same 5 modified maps (map seeds 0-4) serve rho; cully: across these scenarios they are "
        "the same maps adapted again, not independent replications.",
        "- The 5 modified maps of rho; cully (map seeds 0-4) are 5 of the 10 that m (lambda 0.667) adapts "
        "(map seeds 0-9): those 5 are the same maps adapted again, not independent replications.",
    ]


def test_shared_maps_ties_a_set_only_to_the_smallest_sets_that_hold_it():
    table = _sharing_table()
    # A middle set: unit-24 adapts original seeds 0-6, between rho's 0-4 and paper's 0-9.
    extra = [
        {"map": f"o{seed}", "variant": "original", "map_seed": seed, "scenarios": "unit-24"}
        for seed in range(7)
    ]
    table = pd.concat([table, pd.DataFrame(extra)], ignore_index=True)
    lines = [line for line in map_sharing.shared_maps(table) if " of the " in line and "original" in line]
    assert [line.split(" are ")[1].split(" (map seeds")[0] for line in lines] == [
        "5 of the 7 that unit-24 adapts",
        "7 of the 10 that paper; placebo adapt",
    ]
