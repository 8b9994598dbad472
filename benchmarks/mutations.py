"""Break the project on purpose, one realistic mistake at a time, and see whether the tests notice.

Each mutation replaces one exact piece of one file of a copy of the whole
checkout (less ``.venv``, ``results``, ``.snakemake``, ``.git`` and caches;
the checkout itself is never touched): the package under ``src/``, the
workflow's rules and scripts under ``workflow/``, the configs, the test
fixtures. It then runs the tests that concern it in that copy, with
``PYTHONPATH`` putting the copy's ``src`` first, so that the tests, the
workflow they start and the package they import are all the copy's. A
mutation the tests pass is a *survivor*: a behaviour no test holds. The
script prints one line per mutation and the score, and exits with status 1
if any survive.

    python benchmarks/mutations.py                 # every mutation (an hour or so on 2 cores)
    python benchmarks/mutations.py --only holm ci  # those whose name contains a word given
    python benchmarks/mutations.py --list          # their names, files and tests
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

#: Left out of the copy at the checkout's top level: environments, outputs, history.
TOP_LEVEL_SKIPPED = frozenset({".venv", "venv", "results", ".snakemake", ".git"})
#: Left out of the copy at any depth: caches and build metadata.
ANY_LEVEL_SKIPPED = (".pytest_cache", ".ruff_cache", ".hypothesis", "__pycache__", "*.egg-info")


@dataclass(frozen=True)
class Mutation:
    name: str
    path: str  # the file, relative to the checkout's root
    old: str
    new: str
    tests: tuple[str, ...]  # under tests/, with optional ::selection


MUTATIONS: tuple[Mutation, ...] = (
    Mutation(
        "eq 7 weights swapped",
        "src/ite/sim/fitness.py",
        "return w_distance * max_forward(xy) - w_variance * lateral_variance(xy)",
        "return w_variance * max_forward(xy) - w_distance * lateral_variance(xy)",
        ("sim/test_behaviour_fitness.py",),
    ),
    Mutation(
        "eq 8 as mean |x| instead of mean x^2",
        "src/ite/sim/behaviour.py",
        "return np.mean(x * x, axis=-1)",
        "return np.mean(np.abs(x), axis=-1)",
        ("sim/test_behaviour_fitness.py",),
    ),
    Mutation(
        "cell index off by half a bin",
        "src/ite/qd/maps.py",
        "np.floor(d * (N_BINS - 1) + 0.5 + _TIE_EPS)",
        "np.floor(d * (N_BINS - 1) + _TIE_EPS)",
        ("qd/test_maps.py",),
    ),
    Mutation(
        "eq 9 period halved",
        "src/ite/sim/controller.py",
        "SAMPLES_PER_PERIOD = 200",
        "SAMPLES_PER_PERIOD = 100",
        ("sim/test_controller.py",),
    ),
    Mutation(
        "UCB subtracts the uncertainty (eq 6)",
        "src/ite/adapt/mboa.py",
        "return int(np.argmax(mu + self.kappa * sigma))",
        "return int(np.argmax(mu - self.kappa * sigma))",
        ("adapt/test_mboa.py",),
    ),
    Mutation(
        "stop rule (eq 11) against the smallest prediction",
        "src/ite/adapt/mboa.py",
        "max(valid) >= self.ratio * float(np.max(mu))",
        "max(valid) >= self.ratio * float(np.min(mu))",
        ("adapt/test_mboa.py",),
    ),
    Mutation(
        "mutation may leave the gene unchanged",
        "src/ite/qd/map_elites.py",
        "shift = rng.integers(1, len(GRID), size=n)",
        "shift = rng.integers(0, len(GRID), size=n)",
        ("qd/test_map_elites.py",),
    ),
    Mutation(
        "ratio upside down (modified / original)",
        "src/ite/study/analysis.py",
        "return float(np.mean(original)) / denominator",
        "return denominator / float(np.mean(original))",
        ("study/test_analysis.py", "study/test_claims.py"),
    ),
    Mutation(
        "variants swapped in the summary",
        "src/ite/study/analysis.py",
        '"variant": result.variant if variant is None else variant,',
        '"variant": {"original": "modified", "modified": "original"}[result.variant] '
        "if variant is None else variant,",
        ("study/test_analysis.py",),
    ),
    Mutation(
        "map-level interval with too many degrees of freedom",
        "src/ite/study/inference.py",
        "        df = n - 1\n",
        "        df = 4 * n\n",
        ("study/test_inference.py", "study/test_claims.py"),
    ),
    Mutation(
        "Holm's multiplier off by one",
        "src/ite/study/inference.py",
        "scaled = np.minimum(1.0, (m - np.arange(m)) * p_values[order])",
        "scaled = np.minimum(1.0, (m - 1 - np.arange(m)) * p_values[order])",
        ("study/test_inference.py",),
    ),
    Mutation(
        "conditional interval ignores its strata",
        "src/ite/study/inference.py",
        "rows = np.flatnonzero(member == group)",
        "rows = np.arange(len(member))",
        ("study/test_inference.py",),
    ),
    Mutation(
        "original map read in centimetres left in metres",
        "src/ite/qd/elites.py",
        "factor = target.unit_scale / self.fitness_settings.unit_scale",
        "factor = 1.0",
        (
            "qd/test_maps.py",
            "study/test_robustness_study.py::test_the_original_map_read_in_centimetres_adapts_as_in_metres",
        ),
    ),
    Mutation(
        "original maps identified by their unit again",
        "src/ite/qd/identity.py",
        'fitness = settings.fitness if variant == "modified" else None',
        "fitness = settings.fitness",
        ("study/test_study.py",),
    ),
    Mutation(
        "shipped archive checksum not checked",
        "src/ite/qd/shipped.py",
        "if _sha256(data) != expected:",
        "if False:",
        ("qd/test_shipped.py",),
    ),
    Mutation(
        "atomic write drops its data",
        "src/ite/files.py",
        "handle.write(payload)",
        "handle.write(b'')",
        ("system/test_reliability.py", "qd/test_maps.py"),
    ),
    # --- shipped maps and their identity -----------------------------------------------------
    Mutation(
        "shipped map found by its name alone",
        "src/ite/qd/shipped.py",
        "return entry if entry is not None and entry.identity == identity else None",
        "return entry",
        ("qd/test_shipped.py::test_only_the_whole_identity_finds_a_map",),
    ),
    Mutation(
        "shipped map file not compared with the checksum the manifest records",
        "src/ite/qd/shipped.py",
        'if frame.attrs["checksum"] != entry.map_sha256:',
        "if False:",
        (
            "qd/test_shipped.py::test_a_valid_map_of_the_right_identity_that_is_not_the_recorded_one_is_refused",
        ),
    ),
    Mutation(
        "shipped map read without its simulation settings (robot model unchecked)",
        "src/ite/qd/shipped.py",
        'entry.identity, f"of shipped map {entry.name}", entry.identity.simulation)',
        'entry.identity, f"of shipped map {entry.name}")',
        (
            "qd/test_shipped.py::test_a_map_built_for_another_robot_model_is_refused_before_anything_is_written",
        ),
    ),
    Mutation(
        "restore makes the map directory before it checks the map",
        "src/ite/qd/shipped.py",
        "    map_bytes, log_bytes = verify(folder, entry)\n"
        "    directory = Path(directory)\n"
        "    directory.mkdir(parents=True, exist_ok=True)\n",
        "    directory = Path(directory)\n"
        "    directory.mkdir(parents=True, exist_ok=True)\n"
        "    map_bytes, log_bytes = verify(folder, entry)\n",
        ("qd/test_shipped.py::test_a_damaged_archive_is_refused_and_nothing_written",),
    ),
    Mutation(
        "the checkpoint interval made part of a map's identity",
        "src/ite/qd/identity.py",
        'budget = asdict(self.map_elites) | {"checkpoint_every": MapElitesSettings.checkpoint_every}',
        "budget = asdict(self.map_elites)",
        ("study/test_study.py::test_maps_are_shared_by_what_they_depend_on",),
    ),
    Mutation(
        "map identity digest of unsorted JSON",
        "src/ite/qd/identity.py",
        "text = json.dumps(self.as_dict(), sort_keys=True)",
        "text = json.dumps(self.as_dict())",
        (
            "study/test_study.py::test_map_names_are_pinned",
            "qd/test_shipped.py::test_restore_writes_the_map_and_its_log",
        ),
    ),
    Mutation(
        "a modified map's length unit not read back from its metadata",
        "src/ite/qd/identity.py",
        '                float(weights["w_variance"]),\n                unit,\n',
        '                float(weights["w_variance"]),\n',
        ("qd/test_shipped.py::test_a_modified_map_of_its_own_weights_and_unit_ships_under_its_own_identity",),
    ),
    # --- the Slurm fit check -----------------------------------------------------------------
    Mutation(
        "only the first node group sinfo lists for a partition counted",
        "src/ite/cluster.py",
        "if seen is None or count > seen.cpus:",
        "if seen is None:",
        ("system/test_cluster_fit.py",),
    ),
    Mutation(
        "the suggested --set-threads fix joins its rules with commas",
        "src/ite/cluster.py",
        'fixes = " ".join(f"{rule}={partition.cpus}" for rule in sorted(unfit))',
        'fixes = ",".join(f"{rule}={partition.cpus}" for rule in sorted(unfit))',
        ("system/test_cluster_fit.py",),
    ),
    Mutation(
        "the first partition sinfo lists taken for the default",
        "src/ite/cluster.py",
        "defaults = [p for p in found if p.default]",
        "defaults = found[:1]",
        ("system/test_cluster_fit.py",),
    ),
    Mutation(
        "the fit check sends every job to the default partition",
        "workflow/rules/common.smk",
        '_partition = _job.resources.get("slurm_partition") or None',
        "_partition = None",
        (
            "system/test_cluster_fit.py::test_a_job_with_its_own_slurm_partition_is_checked_against_that_partition",
        ),
    ),
    # --- the workflow: its start-up checks, rules and job scripts ------------------------------
    Mutation(
        "shipped maps not checked when the workflow starts",
        "workflow/rules/common.smk",
        "if workflow.exec_mode == ExecMode.DEFAULT:\n                ite_shipped.verify(",
        "if workflow.exec_mode != ExecMode.DEFAULT:\n                ite_shipped.verify(",
        (
            "qd/test_shipped.py::test_the_workflow_refuses_a_damaged_shipped_map_before_any_job",
            "qd/test_shipped.py::test_a_map_built_for_another_robot_model_is_refused_before_anything_is_written",
        ),
    ),
    Mutation(
        "an old-format map taken for a current one unless it is no map at all",
        "workflow/rules/common.smk",
        "if os.path.exists(_spec.path) and _format != ite_maps.FORMAT_VERSION:",
        "if os.path.exists(_spec.path) and _format is None:",
        ("system/test_workflow.py::test_an_old_format_map_stops_the_workflow_with_the_upgrade_command",),
    ),
    Mutation(
        "a shipped map built instead of restored",
        "workflow/rules/maps.smk",
        "ruleorder: restore_map > build_map",
        "ruleorder: build_map > restore_map",
        ("qd/test_shipped.py::test_the_workflow_restores_instead_of_building_only_when_asked",),
    ),
    Mutation(
        "baselines run M-BOA (the adapt rule's params copied)",
        "workflow/rules/adaptation.smk",
        "method=lambda wildcards: wildcards.method,",
        'method="mboa",',
        ("system/test_workflow.py::test_baselines_table_has_every_method",),
    ),
    Mutation(
        "an original map adapts in metres whatever the study's unit",
        "workflow/scripts/experiments.py",
        "elites = load_elites(snakemake.input.map, settings, settings.fitness)",
        "elites = load_elites(snakemake.input.map, settings)",
        ("study/test_robustness_study.py::test_the_original_map_read_in_centimetres_adapts_as_in_metres",),
    ),
    Mutation(
        "the baselines table keeps only its first method",
        "workflow/scripts/summarize.py",
        "table = pd.concat(tables, ignore_index=True)",
        "table = tables[0]",
        ("system/test_workflow.py::test_baselines_table_has_every_method",),
    ),
    Mutation(
        "the test profile runs its jobs on the login node",
        "tests/cluster/profile/config.yaml",
        "executor: slurm",
        "executor: local",
        ("system/test_cluster_fit.py",),
    ),
    Mutation(
        "the test profile's map jobs ask for the real profile's 32 threads",
        "tests/cluster/profile/config.yaml",
        "  build_map: 2\n",
        "  build_map: 32\n",
        ("system/test_cluster_fit.py",),
    ),
    # --- map-level statistics ------------------------------------------------------------------
    Mutation(
        "Holm counts the NaNs in its family",
        "src/ite/study/inference.py",
        "    m = len(finite)\n",
        "    m = len(p_values)\n",
        ("study/test_inference.py",),
    ),
    Mutation(
        "Holm without its step-down maximum",
        "src/ite/study/inference.py",
        "adjusted[order] = np.maximum.accumulate(scaled)",
        "adjusted[order] = scaled",
        ("study/test_inference.py",),
    ),
    Mutation(
        "the map-level interval at 95 % whatever its level",
        "src/ite/study/inference.py",
        "quantile = scipy_stats.t.ppf(0.5 + level / 2, df)",
        "quantile = scipy_stats.t.ppf(0.975, df)",
        ("study/test_inference.py",),
    ),
    Mutation(
        "the map-level p of a negative log ratio one-sided",
        "src/ite/study/inference.py",
        "p = 2 * scipy_stats.t.sf(np.abs(estimate) / spread, df)",
        "p = 2 * scipy_stats.t.sf(estimate / spread, df)",
        ("study/test_inference.py",),
    ),
    Mutation(
        "Welch's degrees of freedom with R in place of R - 1",
        "src/ite/study/inference.py",
        "df = (n - 1) * (var_original + var_modified) ** 2",
        "df = n * (var_original + var_modified) ** 2",
        (
            "study/test_inference.py",
            "study/test_claims.py::test_the_welch_interval_by_hand_beside_the_paired_one",
        ),
    ),
    # One rule per claim, the primary p, the sweep and the snapshot.
    Mutation(
        "claim 1's four-fold read on the 95 % interval, not the 90 % one",
        "src/ite/study/analysis.py",
        "        if four_times_shown(eq_low, eq_high):\n            return REPRODUCED",
        "        if four_times_shown(ci_low, ci_high):\n            return REPRODUCED",
        ("study/test_analysis.py",),
    ),
    Mutation(
        "the bands of claims 1 and 2 open at their ends",
        "src/ite/study/analysis.py",
        "    return bool(_finite(eq_low, eq_high) and low <= eq_low and eq_high <= high)",
        "    return bool(_finite(eq_low, eq_high) and low < eq_low and eq_high < high)",
        ("study/test_analysis.py",),
    ),
    Mutation(
        "claim 1 needs an effect against 1 again",
        "src/ite/study/analysis.py",
        "        if four_times_shown(eq_low, eq_high):\n            return REPRODUCED",
        "        if shown and four_times_shown(eq_low, eq_high):\n            return REPRODUCED",
        ("study/test_analysis.py",),
    ),
    Mutation(
        "claim 2 equivalence read on the 95 % interval",
        "src/ite/study/claims.py",
        "self.metric, self.ratio, self.ci_low, self.ci_high, self.eq_low, self.eq_high, self.shown",
        "self.metric, self.ratio, self.ci_low, self.ci_high, self.ci_low, self.ci_high, self.shown",
        ("study/test_claims.py",),
    ),
    Mutation(
        "an effect shown on the raw p, not the primary one",
        "src/ite/study/claims.py",
        "return bool(np.isfinite(self.p_holm) and self.p_holm < self.alpha)",
        "return bool(np.isfinite(self.p_maps) and self.p_maps < self.alpha)",
        ("study/test_analysis.py", "study/test_claims.py"),
    ),
    Mutation(
        "the primary p column takes the raw p",
        "src/ite/study/robustness.py",
        '"p_holm_scenario": assessment.p_holm,',
        '"p_holm_scenario": assessment.p_maps,',
        ("study/test_claims.py",),
    ),
    Mutation(
        "claim 3 not reproduced from the 90 % interval's upper end",
        "src/ite/study/analysis.py",
        "if _finite(eq_low) and eq_low >= EQUIVALENCE_BAND[0]:",
        "if _finite(eq_high) and eq_high <= EQUIVALENCE_BAND[1]:",
        ("study/test_analysis.py",),
    ),
    Mutation(
        "sign-flip p counts only strictly larger means",
        "src/ite/study/inference.py",
        "return float(np.mean(means >= observed - 1e-12 * max(1.0, observed)))",
        "return float(np.mean(means > observed + 1e-12 * max(1.0, observed)))",
        ("study/test_inference.py",),
    ),
    Mutation(
        "a named unit's scale not read as that unit",
        "src/ite/settings.py",
        "if math.isclose(scale, named, rel_tol=_UNIT_RTOL):",
        "if scale == named and False:",
        ("study/test_sweep.py",),
    ),
    Mutation(
        "lambda with the weights inverted",
        "src/ite/settings.py",
        "return self.unit_scale * self.w_variance / self.w_distance",
        "return self.unit_scale * self.w_distance / self.w_variance",
        ("study/test_sweep.py",),
    ),
    Mutation(
        "a scenario that changes the GP counted as a point of the sweep",
        "src/ite/study/sweep.py",
        "if not (same_rest and same_design) or study.placebo or own_function:",
        "if not same_design or study.placebo or own_function:",
        ("study/test_sweep.py::test_the_points_are_the_scenarios_that_change_only_the_fitness",),
    ),
    Mutation(
        "lambda* interval at the level, not its two-sided quantile",
        "src/ite/study/sweep.py",
        "quantile = scipy_stats.t.ppf(0.5 + level / 2, df)",
        "quantile = scipy_stats.t.ppf(level, df)",
        ("study/test_sweep.py",),
    ),
    Mutation(
        "lambda* ignores the original maps' spread",
        "src/ite/study/sweep.py",
        "(var_original / len(shared), len(shared) - 1),",
        "(0 * var_original, len(shared) - 1),",
        ("study/test_sweep.py",),
    ),
    Mutation(
        "lambda* takes the last crossing of four-fold, not the first",
        "src/ite/study/sweep.py",
        "        k = crossings[0]\n",
        "        k = crossings[-1]\n",
        ("study/test_sweep.py",),
    ),
    Mutation(
        "lambda* interpolates through the point of other weights",
        "src/ite/study/sweep.py",
        'curve = points[points["on_curve"].astype(bool)].sort_values("penalty_weight")',
        'curve = points.sort_values("penalty_weight")',
        ("study/test_sweep.py",),
    ),
    Mutation(
        "the point nearest lambda* found in lambda, not log lambda",
        "src/ite/study/sweep.py",
        'distance = np.abs(np.log(curve["penalty_weight"].to_numpy(float)) - math.log(penalty_weight))',
        'distance = np.abs(curve["penalty_weight"].to_numpy(float) - penalty_weight)',
        ("study/test_sweep.py",),
    ),
    Mutation(
        "the finding runs a numeric unit's label into its lambda",
        "docs/snapshot.py",
        'named = ", ".join(f"{point_label(p)} at {lambda_text(p.penalty_weight)}"',
        'named = ", ".join(f"{point_label(p)} {lambda_text(p.penalty_weight)}"',
        ("system/test_snapshot.py::test_the_finding_keeps_a_numeric_units_label_apart_from_its_numbers",),
    ),
    Mutation(
        "the verdict page puts every lateral-variance 90 % interval inside the band",
        "src/ite/study/robustness.py",
        'inside = "lies" if four_times_shown(row["eq_low"], row["eq_high"]) else "does not lie"',
        'inside = "lies"',
        ("study/test_claims.py",),
    ),
    Mutation(
        "Figure S5 joins the point of other weights to the curve",
        "src/ite/figures/plots_sweep.py",
        'curve = rows[rows["on_curve"].astype(bool)]',
        "curve = rows",
        ("figures/test_plots_sweep.py",),
    ),
    Mutation(
        "a point of the sweep is named by its config name",
        "src/ite/study/sweep.py",
        '    name = f"{point_label(point)} (lambda {lambda_text(weight)})"\n',
        '    name = str(point["scenario"])\n',
        (
            "system/test_snapshot.py::test_the_headline_table_has_each_points_three_verdicts_in_its_own_cells",
            "figures/test_plots_robustness.py::test_figure_s4_marks_each_verdict_draws_the_maps_and_groups_the_readings",
        ),
    ),
    Mutation(
        "Figure S4's label of the side below 1 sits on the side above it",
        "src/ite/figures/panels.py",
        'xytext=(-3, 2), textcoords="offset points",',
        'xytext=(60, 2), textcoords="offset points",',
        (
            "figures/test_plots_robustness.py::test_figure_s4_labels_each_side_of_1_on_that_side_above_its_panel",
        ),
    ),
    Mutation(
        "Figures S4 and S5 repeat a legend entry per panel",
        "src/ite/figures/panels.py",
        "handles.setdefault(label, handle)",
        'handles[f"{label}{len(handles)}"] = handle',
        (
            "figures/test_plots_robustness.py::test_figure_s4_has_one_legend_for_its_three_panels",
            "figures/test_plots_sweep.py::test_figure_s5_has_one_legend_that_names_every_region_and_interval_once",
        ),
    ),
    Mutation(
        "Figure 7 draws bars on its log axis",
        "src/ite/figures/plots.py",
        '    means_as = "points" if log else "bars"\n',
        '    means_as = "bars"\n',
        (
            "figures/test_plots.py::test_figure_7_draws_its_means_as_points_with_intervals_not_bars_on_its_log_axis",
        ),
    ),
    Mutation(
        "Figure S2's legend takes a method's first bar, hatching and all",
        "src/ite/figures/plots_supplementary.py",
        "    fig.legend(handles=handles, loc=",
        "    fig.legend(handles=axes[0].get_legend_handles_labels()[0], loc=",
        ("figures/test_plots.py::test_baseline_figure_gives_hatching_one_meaning_in_its_legend",),
    ),
    Mutation(
        "Figure S3 repeats the original maps' legend in every row",
        "src/ite/figures/plots_robustness.py",
        "    figure_legend(fig, axes[:, 0], ncol=4, last=[median])\n",
        "    figure_legend(fig, axes[:, 0], ncol=4, last=[median])\n    [ax.legend() for ax in axes[:, 1]]\n",
        (
            "figures/test_plots_robustness.py::test_figure_s3_has_one_legend_shared_scales_per_measure_and_a_readable_shape",
        ),
    ),
    Mutation(
        "Figure S3 scales each row's y axis to the first row's curves",
        "src/ite/figures/plots_robustness.py",
        "        axes[0, column].set_ylim(0, 1.45 * peak if peak > 0 else 1.0)",
        "        axes[0, column].set_ylim(0, 0.5 * peak if peak > 0 else 1.0)",
        (
            "figures/test_plots_robustness.py::test_figure_s3_has_one_legend_shared_scales_per_measure_and_a_readable_shape",
        ),
    ),
    Mutation(
        "Figure S4 draws no equivalence margin on the trials",
        "src/ite/figures/plots_robustness.py",
        'ax.axvspan(*EQUIVALENCE_BAND, **PAPER, gid=S4_BAND_GID, label="equivalence margin (0.8-1.25)")',
        'ax.axvline(1.0, color=PAPER["color"], gid=S4_BAND_GID, label="equivalence margin (0.8-1.25)")',
        ("figures/test_plots_robustness.py",),
    ),
    Mutation(
        "a video page too large for a browser's frame is written",
        "src/ite/figures/video.py",
        "    if url > DATA_URL_LIMIT:",
        "    if url > 100 * DATA_URL_LIMIT:",
        ("figures/test_video.py::test_a_video_page_too_large_for_a_browsers_frame_is_refused",),
    ),
    Mutation(
        "the snapshot writer leaves stale files",
        "docs/snapshot.py",
        "        if old.is_file() and old.name != DICTIONARY:\n            old.unlink()",
        "        if old.is_file() and False:\n            old.unlink()",
        ("system/test_snapshot.py::test_main_rewrites_a_copy_of_the_snapshot_and_leaves_no_stale_file",),
    ),
    Mutation(
        "the snapshot keeps a run that names a file outside the repository",
        "docs/snapshot.py",
        "        if outside:\n            raise SnapshotError(",
        "        if outside and False:\n            raise SnapshotError(",
        (
            "system/test_snapshot.py::test_run_record_writes_paths_inside_the_checkout_relative_and_refuses_others",
        ),
    ),
    # The decisive study: the placebo, map seeds per scenario, scenarios_only, the words, shipped maps.
    Mutation(
        "the placebo's second arm adapts with modified maps",
        "src/ite/study/design.py",
        'if second is not None and variant == "modified":',
        'if second is not None and variant == "original":',
        ("study/test_study.py",),
    ),
    Mutation(
        "a placebo may compare a map with itself",
        "src/ite/study/design.py",
        "    if set(seeds) & set(arm):",
        "    if False:",
        ("study/test_study.py",),
    ),
    Mutation(
        "a result filed under another arm passes unchecked",
        "src/ite/study/analysis.py",
        "    if result.variant != variant or result.map_seed not in (None, map_seed):",
        "    if False:",
        ("study/test_analysis.py",),
    ),
    Mutation(
        "a scenario's own map_seed ignored",
        "src/ite/study/design.py",
        '        first = study_config["map_seed"]',
        '        first = config["map_seed"]',
        ("study/test_study.py",),
    ),
    Mutation(
        "a negative map_seed accepted",
        "src/ite/study/design.py",
        '(("seeds", 1), ("map_seeds", 1), ("map_seed", 0))',
        '(("seeds", 1), ("map_seeds", 1))',
        ("study/test_study.py",),
    ),
    Mutation(
        "a map already built counted as missing where nothing may be built",
        "src/ite/study/design.py",
        "if name not in shipped and not exists(spec)",
        "if name not in shipped",
        ("study/test_study.py",),
    ),
    Mutation(
        "scenarios_only runs every scenario",
        "src/ite/study/design.py",
        "    return {name: overrides for name, overrides in scenarios.items() if name in names}",
        "    return scenarios",
        ("study/test_scenarios_only.py::test_scenarios_only_keeps_the_named_scenarios_in_the_configs_order",),
    ),
    Mutation(
        "scenarios_only accepts a name that is no scenario",
        "src/ite/study/design.py",
        "    unknown = [n for n in names if n not in scenarios]",
        "    unknown = []",
        ("study/test_scenarios_only.py::test_scenarios_only_keeps_the_named_scenarios_in_the_configs_order",),
    ),
    Mutation(
        "the study-wide verdict decided by the primary p",
        "src/ite/study/robustness.py",
        '    shown = _significant(row["p_replicates_holm"], alpha)',
        '    shown = _significant(row["p_holm_scenario"], alpha)',
        ("study/test_claims.py",),
    ),
    Mutation(
        "the headline reads the effect off the unadjusted interval",
        "src/ite/study/robustness.py",
        'effect = "effect shown" if effect_shown(row, alpha) else "no effect shown"',
        'effect = "effect shown" if row["ci_low"] > 1 else "no effect shown"',
        ("study/test_claims.py",),
    ),
    Mutation(
        "an interval that misses 1 read as an effect the adjusted test does not show",
        "src/ite/study/analysis.py",
        "    only_unadjusted = shown is False and misses_one",
        "    only_unadjusted = False",
        ("study/test_analysis.py", "study/test_words.py", "study/test_claims.py"),
    ),
    Mutation(
        "an original shipped map read in metres whatever the unit asked",
        "src/ite/qd/shipped.py",
        '    return elites.in_unit(wanted.length_unit) if variant == "original" else elites',
        "    return elites",
        ("qd/test_shipped.py::test_a_shipped_map_is_found_by_what_it_is_and_read_from_its_archive",),
    ),
    Mutation(
        "a .map.csv.gz read as it is, not decompressed",
        "src/ite/qd/maps.py",
        '    if path.suffix != ".gz":\n        return raw',
        "    if True:\n        return raw",
        ("qd/test_shipped.py::test_a_shipped_map_is_found_by_what_it_is_and_read_from_its_archive",),
    ),
    Mutation(
        "the zero dose joined to the curve",
        "src/ite/study/sweep.py",
        "on_curve=fitness.w_distance == base.fitness.w_distance and fitness.penalty_weight > 0,",
        "on_curve=fitness.w_distance == base.fitness.w_distance,",
        ("study/test_sweep.py::test_the_points_are_the_scenarios_that_change_only_the_fitness",),
    ),
    Mutation(
        "Figure S4 without claim 1's 90 % interval",
        "src/ite/figures/plots_robustness.py",
        'S4_TOST_METRICS: tuple[str, ...] = ("lateral_variance", "iterations")',
        'S4_TOST_METRICS: tuple[str, ...] = ("iterations",)',
        ("figures/test_plots_robustness.py",),
    ),
    Mutation(
        "the Pareto cap prunes eq 7's maximisers",
        "src/ite/qd/pareto.py",
        "    protected[eq7_maximisers(measures[:, 1], measures[:, 2], lambda_max)] = True\n",
        "",
        (
            "qd/test_pareto.py::test_pruning_never_loses_the_best_for_the_original_fitness_nor_for_eq7_up_to_lambda_1000",
        ),
    ),
    Mutation(
        "a Pareto tie kept twice",
        "src/ite/qd/pareto.py",
        "beats = at_least & (better | (b[j] < b[i]))",
        "beats = at_least & better",
        ("qd/test_pareto.py::test_the_vectorised_front_is_the_definition",),
    ),
    Mutation(
        "Pareto parents drawn by member, not by cell",
        "src/ite/qd/pareto.py",
        "cell = self._rng.integers(0, len(starts), size=n)",
        'cell = np.searchsorted(starts, self._rng.integers(0, sizes.sum(), size=n), side="right") - 1',
        ("qd/test_pareto.py::test_a_parent_is_a_uniform_cell_then_a_uniform_member",),
    ),
    Mutation(
        "an extracted map taken for the dedicated one",
        "src/ite/qd/identity.py",
        '        source = {} if self.source is None else {"source": self.source}',
        "        source = {}",
        (
            "qd/test_extraction.py::test_an_extracted_maps_identity_names_its_pareto_map_and_is_never_the_dedicated_one",
        ),
    ),
    Mutation(
        "the zero dose's share inverted",
        "src/ite/study/sweep.py",
        '"share": effect_zero / effect_point if effect_point else math.nan,',
        '"share": effect_point / effect_zero if effect_zero else math.nan,',
        ("study/test_sweep.py",),
    ),
    Mutation(
        "extracted maps judged better where they do worse",
        "src/ite/study/sources.py",
        'return "worse" if above == WORSE_ABOVE.get(metric, True) else "better"',
        'return "better" if above == WORSE_ABOVE.get(metric, True) else "worse"',
        ("study/test_sources.py",),
    ),
    Mutation(
        "a placebo taken for a dedicated twin",
        "src/ite/study/sources.py",
        'dedicated = [s for s in plan.studies if map_source(s.config) == "dedicated" and not s.placebo]',
        'dedicated = [s for s in plan.studies if map_source(s.config) == "dedicated"]',
        ("study/test_sources.py",),
    ),
    Mutation(
        "the Pareto curve's lambda* not paired",
        "src/ite/study/robustness.py",
        'star = sweep.lambda_star(replicates, pareto, method="t-paired")',
        "star = sweep.lambda_star(replicates, pareto, method=pairing)",
        (
            "study/test_robustness_study.py::test_the_sweep_from_extracted_maps_is_a_second_curve_with_its_own_lambda_star",
        ),
    ),
)


def _skipped(directory: str, names: list[str], root: str) -> set[str]:
    skipped = set(shutil.ignore_patterns(*ANY_LEVEL_SKIPPED)(directory, names))
    if Path(directory) == Path(root):
        skipped |= TOP_LEVEL_SKIPPED & set(names)
    return skipped


def copy_checkout(source: Path, target: Path) -> None:
    """The checkout at ``source`` copied to ``target``, less environments, outputs, history and caches.

    Only the top-level ``results`` is left out: ``docs/results`` (the
    committed snapshot) is copied like every other file.
    """
    shutil.copytree(source, target, ignore=lambda directory, names: _skipped(directory, names, str(source)))


def apply(checkout: Path, mutation: Mutation) -> None:
    if not mutation.old:
        return  # the control: nothing changed
    path = checkout / mutation.path
    text = path.read_text()
    if text.count(mutation.old) != 1:
        raise SystemExit(f"mutation {mutation.name!r}: its text is not found once in {mutation.path}")
    path.write_text(text.replace(mutation.old, mutation.new))


def run(mutation: Mutation, timeout: int) -> tuple[bool, float, str]:
    """True when the tests caught the mutation (they failed); the seconds they took; the first failure."""
    with tempfile.TemporaryDirectory() as scratch:
        checkout = Path(scratch) / "checkout"
        copy_checkout(ROOT, checkout)
        apply(checkout, mutation)
        source = checkout / "src"
        env = {**os.environ, "PYTHONPATH": f"{source}{os.pathsep}{os.environ.get('PYTHONPATH', '')}"}
        tests = [str(checkout / "tests" / t) for t in mutation.tests]
        # One process: the first failing test is then the first in file order.
        command = [sys.executable, "-m", "pytest", "-x", "-q", "-n", "0", "-p", "no:cacheprovider", *tests]
        started = time.monotonic()
        try:
            result = subprocess.run(
                command, cwd=checkout, env=env, capture_output=True, text=True, timeout=timeout
            )
            caught = result.returncode != 0
            failed = [line for line in result.stdout.splitlines() if line.startswith(("FAILED ", "ERROR "))]
            first = failed[0].split(" - ")[0] if failed else result.stdout.strip()[-200:]
        except subprocess.TimeoutExpired:
            caught, first = True, f"timed out after {timeout} s"  # a hang is noticed too
        return caught, time.monotonic() - started, first if caught else ""


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--only", nargs="*", default=[], help="run the mutations whose name contains a word")
    parser.add_argument("--timeout", type=int, default=900, help="seconds per mutation's tests")
    parser.add_argument("--list", action="store_true", help="list the mutations and run nothing")
    args = parser.parse_args()
    chosen = [m for m in MUTATIONS if not args.only or any(w in m.name for w in args.only)]
    if not chosen:
        parser.error("no mutation matches --only")
    if args.list:
        for mutation in chosen:
            print(f"{mutation.name}: {mutation.path}; {' '.join(mutation.tests)}")
        return
    # Unmutated, the chosen tests must pass, or every "caught" would mean nothing.
    control = Mutation(
        "none (the control)", "src/ite/files.py", "", "", tuple(sorted({t for m in chosen for t in m.tests}))
    )
    caught, seconds, failure = run(control, args.timeout)
    print(
        f"{'FAILED  ' if caught else 'passed  '} the unmutated tests ({seconds:.0f} s) {failure}", flush=True
    )
    if caught:
        sys.exit(2)
    survivors = []
    for mutation in chosen:
        caught, seconds, failure = run(mutation, args.timeout)
        verdict = (
            f"caught   {mutation.name} ({seconds:.0f} s): {failure}"
            if caught
            else (f"SURVIVED {mutation.name} ({seconds:.0f} s)")
        )
        print(verdict, flush=True)
        if not caught:
            survivors.append(mutation.name)
    print(f"{len(chosen) - len(survivors)} of {len(chosen)} mutations caught")
    sys.exit(1 if survivors else 0)


if __name__ == "__main__":
    main()
