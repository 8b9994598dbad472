"""The Snakemake workflow: the smoke configuration end to end, dry runs, config checks.

The smoke run happens once per test session, in a temporary directory, and
every test that inspects its outputs shares it.
"""

import json
import os
import re
import shutil
import subprocess
import sys

import numpy as np
import pandas as pd
import pytest
from conftest import ROOT, SMOKE, STUDY_TABLES, job_counts, snakemake
from conftest import SNAKEMAKE as SNAKEMAKE_CMD

from ite.study import analysis


def test_summary_has_a_row_per_variant_damage_seed(smoke_run):
    summary = pd.read_csv(smoke_run / "summary.csv")
    assert list(summary.columns) == list(analysis.SUMMARY_COLUMNS)
    assert len(summary) == 2 * 2 * 2
    assert set(summary.damage) == {"leg-1", "leg-3"} and set(summary.seed) == {0, 1}
    numeric = summary[["iterations", "best_performance", "forward_distance", "max_forward"]]
    assert np.all(np.isfinite(numeric.to_numpy(float))) and (summary.lateral_variance >= 0).all()
    assert summary.valid.dtype == bool
    assert summary.iterations.between(1, 8).all()
    assert set(summary.stopped_by) <= {"ratio", "max_trials"}


def test_baselines_table_has_every_method(smoke_run):
    baselines = pd.read_csv(smoke_run / "baselines.csv")
    assert list(baselines.columns) == ["method", *analysis.SUMMARY_COLUMNS]
    assert len(baselines) == 3 * 8
    assert set(baselines.method) == {"none", "map-best", "random-map"}
    single = baselines[baselines.method != "random-map"]
    assert (single.iterations == 1).all() and (single.stopped_by == "single").all()


def test_statistics_rows_and_columns(smoke_run):
    table = pd.read_csv(smoke_run / "statistics.csv")
    assert list(table.columns) == list(analysis.STATISTICS_COLUMNS)
    assert len(table) == 3 * 4
    assert set(table.damage) == {"leg-1", "leg-3", "all"}
    assert np.all(np.isfinite(table[["mean_original", "mean_modified"]].to_numpy(float)))


def test_verdict_quotes_each_claim_and_decides(smoke_run):
    text = (smoke_run / "verdict.md").read_text()
    assert text.count("## Claim") == 3
    # One map per variant: every verdict line says it is conditional on it.
    assert (
        len(
            re.findall(
                r"^\*\*(Reproduced|Inconclusive|Not reproduced|Opposite), "
                r"conditional on one map per variant\.\*\*",
                text,
                re.M,
            )
        )
        == 3
    )
    assert "four times" in text


FIGURES = [
    "fig1_robot",
    "fig2_map",
    "fig3_paths_leg1",
    "fig4_paths_leg3",
    "fig5_iterations",
    "fig6_distance",
    "fig7_variance",
    "figS1_map_progress",
    "figS2_baselines",
]


@pytest.mark.parametrize("name", FIGURES)
def test_every_figure_is_written_as_png_and_pdf(smoke_run, name):
    png = smoke_run / "figures" / f"{name}.png"
    pdf = smoke_run / "figures" / f"{name}.pdf"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 20_000
    assert pdf.read_bytes()[:5] == b"%PDF-" and pdf.stat().st_size > 5_000
    width, height = (int.from_bytes(png.read_bytes()[16 + 4 * i : 20 + 4 * i], "big") for i in range(2))
    assert width >= 600 and height >= 400


def test_figure_1_is_the_drawing_when_rendering_is_off(smoke_run):
    log = (smoke_run / "logs" / "figures" / "fig1_robot.log").read_text()
    assert "figures.render is false: drawing the geoms only" in log
    assert not (smoke_run / "videos").exists()
    assert not (smoke_run / "robustness").exists()  # a study without scenarios has no robustness part


def test_rendering_on_gives_figure_1_its_mujoco_panel_and_the_videos(rendered_smoke_run):
    # The smoke run copied with rendering on (conftest.py): nothing upstream reran.
    output = rendered_smoke_run.output
    assert "Job stats" in output
    jobs = job_counts(output)
    assert set(jobs) - {"total", "all"} == {"figure_robot", "video_paths", "video_tripod"}, jobs
    assert jobs["video_paths"] == 2
    results = rendered_smoke_run.results
    log = (results / "logs" / "figures" / "fig1_robot.log").read_text()
    assert "MuJoCo rendering beside the drawing" in log
    for name in ("leg1", "leg3", "intact_tripod"):
        mp4 = (results / "videos" / f"{name}.mp4").read_bytes()
        assert mp4[4:8] == b"ftyp" and b"avc1" in mp4
        assert "data:video/mp4;base64," in (results / "videos" / f"{name}.html").read_text()
    assert "seed 1" in (results / "videos" / "leg1.html").read_text()


def test_rendering_on_without_a_backend_stops_the_workflow_at_the_start(tmp_path):
    env = {**os.environ, "MUJOCO_GL": "disable"}  # the user's setting is respected, and fails
    result = snakemake(tmp_path, "-n", "--cores", "1", check=False, env=env)
    assert result.returncode != 0
    assert "figures.render is true, but cannot render offscreen" in result.stdout + result.stderr
    assert not (tmp_path / "results").exists()


def test_adaptation_results_hold_paths(smoke_run):
    document = json.loads((smoke_run / "adaptation" / "modified" / "leg-1" / "seed0.json").read_text())
    path = np.asarray(document["path"])
    assert path.shape == (500, 2)
    assert document["forward_distance"] == pytest.approx(path[-1, 1])


def test_report_is_self_contained_with_every_figure(smoke_run):
    html = (smoke_run / "report.html").read_text()
    assert len(html) > 100_000
    for name in FIGURES:
        assert f"{name}.png" in html
    assert not re.search(r'<script[^>]+src="http', html)
    # The captions of Figures 5-7 say what they rest on, from the config; those of 3-4 the map seed.
    assert html.count("map seed 0, eq 7's lengths in m; conditional on one map per fitness") >= 3
    assert html.count("), map seed 0, one line per") == 2


def test_map_jobs_log_progress_and_benchmarks(smoke_run):
    log = pd.read_csv(smoke_run / "maps" / "original" / "log.csv")
    assert log.evaluations.iloc[-1] == 2500
    assert (smoke_run / "benchmarks" / "build_map" / "original.tsv").exists()


def test_paper_config_dry_run_has_2_maps_and_a_job_per_variant_and_method(tmp_path):
    result = snakemake(tmp_path, "-n", "--cores", "2")
    counts = job_counts(result.stdout)
    assert counts["build_map"] == 2
    assert counts["adapt"] == 2  # each runs 6 damages x 10 seeds
    assert counts["baseline"] == 6
    assert "robustness" not in counts


def test_workflow_profile_sets_the_cores(tmp_path):
    profile = ROOT / "workflow" / "profiles" / "default"
    result = snakemake(tmp_path, "-n", "--workflow-profile", str(profile))
    assert "Using workflow specific profile" in result.stdout + result.stderr
    assert job_counts(result.stdout)["build_map"] == 2


def test_quick_config_layers_on_the_main_one(tmp_path):
    result = snakemake(tmp_path, "-n", "--cores", "2", "--configfile", str(ROOT / "config" / "quick.yaml"))
    counts = job_counts(result.stdout)
    assert (counts["build_map"], counts["adapt"], counts["baseline"]) == (2, 2, 6)


def test_the_robustness_study_builds_each_distinct_map_once(tmp_path):
    config = ROOT / "config" / "robustness.yaml"
    counts = job_counts(snakemake(tmp_path, "-n", "--cores", "2", "--configfile", str(config)).stdout)
    # Original maps for every unit (seeds 0-9), modified at the 9 points of eq 7 (m and 24 units
    # per metre at ten maps; dm, cm, mm, 3.16, 31.6, weights 0.8 / 0.2 and no penalty at five), the
    # placebo's second arm the original seeds 5-9; the shipped ones restored, the rest built (maps/
    # may come to hold all 65, so a dry run may plan no build at all).
    assert counts.get("build_map", 0) + counts.get("restore_map", 0) == 65
    replicates = 13 * 5 + 2 * 10  # paper and unit-24 at ten maps, the other 13 scenarios at five
    assert counts["adapt"] == 2 * replicates and counts["baseline"] == 2 * replicates * 3
    assert counts["statistics"] == 15 and counts["robustness"] == 1 and counts["figure_sweep"] == 1
    quick = ROOT / "config" / "robustness-quick.yaml"
    counts = job_counts(snakemake(tmp_path, "-n", "--cores", "2", "--configfile", str(quick)).stdout)
    # 3 maps at each of 9 points of eq 7, 3 original maps and the placebo's 3; 15 scenarios.
    assert counts["build_map"] == 11 * 3 and counts["adapt"] == 15 * 2 * 3


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("seeds: 3\ncolour: red\n", "colour"),
        ("map_elites:\n  evalutions: 10\n", "evalutions"),
        ("seeds: three\n", "seeds"),
        ("damages: [leg-9]\n", "leg-9"),
        ("figures:\n  paths: [leg-2, leg-5]\ndamages: [leg-1, leg-2]\n", "figures.paths"),
        ("map_seeds: 0\n", "map_seeds"),
        ("figures:\n  video_seed: 10\n", "figures.video_seed is 10"),
        ("simulation:\n  backend: gpu\n", "backend"),
        ("adaptation:\n  gp_units: furlongs\n", "gp_units"),
        ("scenarios:\n  Paper: {}\n", "Paper"),
        ("scenarios:\n  a: {}\n  a: {seeds: 2}\n", "key 'a' appears twice"),
        ("scenarios:\n  a:\n    variants: [original]\n", "scenario 'a' changes variants"),
        ("simulation:\n  backend: warp\n", "the videos replay walks on MuJoCo's C library"),
        ("scenarios:\n  a:\n    adaptation: {kapa: 1}\n", "kapa"),
        ("scenarios:\n  a:\n    statistics: {alpha: 0.1}\n", "statistics"),
        ("scenarios:\n  a:\n    simulation: {timestep: 0.003}\n", "scenario 'a': simulation.timestep"),
        ("scenarios:\n  a:\n    damages: [wing-2]\n", "wing-2"),
        # A point of eq 7's penalty-weight sweep given as zero, a negative number, text or a non-unit.
        ("scenarios:\n  a:\n    fitness: {length_unit: 0}\n", "fitness.length_unit must be one of m, dm"),
        ("scenarios:\n  a:\n    fitness: {length_unit: -3.16}\n", "units per metre > 0, got -3.16"),
        ("scenarios:\n  a:\n    fitness: {length_unit: ten}\n", "scenario 'a': fitness.length_unit"),
        ("fitness:\n  length_unit: furlong\n", "or a number of units per metre > 0, got 'furlong'"),
        # Map seeds per scenario: bad values, a placebo compared with itself, more maps than exist.
        ("scenarios:\n  a: {map_seeds: 0}\n", "map_seeds"),
        ("scenarios:\n  a: {map_seed: -1}\n", "map_seed"),
        ("scenarios:\n  a: {map_seeds: 2.5}\n", "map_seeds"),
        (
            "scenarios:\n  a: {placebo: {map_seed: 0}}\n",
            "the placebo's original maps (map seeds 0-0) overlap",
        ),
        (
            "scenarios:\n  a: {map_seeds: 30}\nshipped_maps: {restore: true, build: false}\n",
            "shipped_maps.build is false, but a (map seeds 0-29) lacks modified seed",
        ),
    ],
)
def test_bad_config_fails_before_any_job_naming_the_key(tmp_path, text, message):
    extra = tmp_path / "extra.yaml"
    extra.write_text(text)
    result = snakemake(tmp_path, "-n", "--cores", "1", "--configfile", str(extra), check=False)
    assert result.returncode != 0
    assert message in result.stdout + result.stderr
    assert not (tmp_path / "results").exists()


def test_an_old_format_map_stops_the_workflow_with_the_upgrade_command(tmp_path):
    old = tmp_path / "results" / "maps" / "original"
    old.mkdir(parents=True)
    (old / "map.csv").write_text("# ite-map format 1\n# sha256 0\n")
    result = snakemake(tmp_path, "-n", "--cores", "1", check=False)
    assert result.returncode != 0
    assert "ite upgrade-map results/maps/original" in result.stdout + result.stderr
    assert sorted(p.name for p in old.iterdir()) == ["map.csv"]


def test_lint_and_format_are_clean():
    lint = subprocess.run([*SNAKEMAKE_CMD, "--lint"], capture_output=True, text=True, cwd=ROOT)
    assert lint.returncode == 0, lint.stdout + lint.stderr
    files = [str(ROOT / "Snakefile"), *map(str, sorted((ROOT / "workflow" / "rules").glob("*.smk")))]
    fmt = subprocess.run(
        [sys.executable, "-m", "snakefmt", "--check", *files], capture_output=True, text=True
    )
    assert fmt.returncode == 0, fmt.stderr


DEPLOYED = """\
configfile: "config/config.yaml"


module modified_ite:
    snakefile:
        "{snakefile}"
    config:
        config


use rule * from modified_ite
"""


def test_the_workflow_runs_as_a_module_of_another_project(smoke_run, tmp_path):
    # What `snakedeploy deploy-workflow` writes, with a local path: a Snakefile and a
    # config of the user's own, in a directory outside the repository.
    project = tmp_path / "my-project"
    (project / "config").mkdir(parents=True)
    (project / "Snakefile").write_text(DEPLOYED.format(snakefile=ROOT / "Snakefile"))
    (project / "config" / "config.yaml").write_text((ROOT / "config" / "config.yaml").read_text())
    # The original map copied from the smoke run, times kept, so that only one map is built
    # through the module: the module's build_map still runs, on half the evaluations.
    shutil.copytree(smoke_run / "maps" / "original", project / "results" / "maps" / "original")
    command = [
        sys.executable,
        "-m",
        "snakemake",
        "--cores",
        "2",
        "--configfile",
        "config/config.yaml",
        str(SMOKE),
    ]
    run = subprocess.run(command, cwd=project, capture_output=True, text=True)
    assert run.returncode == 0, run.stderr[-3000:]
    said = run.stdout + run.stderr
    built = re.findall(r"^(?:local)?rule build_map:\n(?:    .*\n)*?    wildcards: variant=(\w+)", said, re.M)
    assert built == ["modified"], built
    report = subprocess.run(
        [*command, "--report", "results/report.html"], cwd=project, capture_output=True, text=True
    )
    assert report.returncode == 0, report.stderr[-3000:]
    assert (project / "results" / "report.html").stat().st_size > 100_000
    for name in (*STUDY_TABLES, "maps/modified/map.csv"):
        assert (project / "results" / name).read_bytes() == (smoke_run / name).read_bytes(), name
    for name in ("fig2_map.png", "fig5_iterations.png"):
        assert (project / "results" / "figures" / name).exists()
