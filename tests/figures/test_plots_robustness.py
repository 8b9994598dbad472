"""Figures S3 and S4 on constructed data: what each panel holds, not only that a file was written."""

import runpy
import sys
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pandas as pd
from matplotlib.backends.backend_agg import FigureCanvasAgg

from ite.figures import plots_robustness
from ite.qd import maps
from ite.study import analysis


def map_frame(variant, unit="m", weights=(0.6, 0.4), lateral=1e-3, n=50, seed=0):
    rng = np.random.default_rng(seed)
    frame = pd.DataFrame(
        {"lateral_variance": rng.uniform(0.5, 1.5, n) * lateral, "max_forward": rng.uniform(0.0, 0.6, n)}
    )
    frame.attrs.update(
        fitness=variant,
        length_unit=unit,
        fitness_weights={"w_distance": weights[0], "w_variance": weights[1]},
    )
    return frame


def legend_texts(figure):
    (legend,) = figure.legends
    return [text.get_text() for text in legend.get_texts()]


def counts(ax):
    (text,) = [t for t in ax.texts if t.get_gid() == plots_robustness.S3_COUNTS_GID]
    return text.get_text().splitlines()


def test_figure_s3_puts_the_shared_original_maps_in_every_unit():
    frames = [
        map_frame("original", seed=1),
        map_frame("original", seed=2),
        map_frame("modified", "m"),
        map_frame("modified", "cm", lateral=1e-4),
        map_frame("modified", "m", weights=(0.8, 0.2)),
    ]
    figure = plots_robustness.plot_map_measures(frames)
    axes = np.array(figure.axes).reshape(2, 2)  # a row per unit: lateral variance, then distance
    assert [ax.get_title(loc="left") for ax in axes[:, 0]] == [
        "eq 7 at m (lambda 0.667), the default reading",
        "eq 7 at cm (lambda 66.7)",
    ]
    metres, centimetres = counts(axes[0, 1]), counts(axes[1, 1])
    assert (
        "original IT&E: 2 maps, 100 elites" in metres and "original IT&E: 2 maps, 100 elites" in centimetres
    )
    assert any("weights 0.8 / 0.2" in t for t in metres) and len(metres) == 3 and len(centimetres) == 2
    # One step histogram per series in each panel, and the cm row's modified elites
    # sit an order of magnitude lower in lateral variance.
    assert len(axes[0, 0].patches) == 3 and len(axes[1, 0].patches) == 2
    medians = {line.get_color(): line.get_xdata()[0] for line in axes[1, 0].lines}
    assert min(medians.values()) < max(medians.values()) / 5


def test_figure_s3_has_one_legend_shared_scales_per_measure_and_a_readable_shape():
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    frames = [map_frame("original", seed=1)]
    frames += [
        map_frame("modified", unit, lateral=1e-3 / k, seed=k)
        for k, unit in enumerate(("m", "dm", "cm", "mm"), 1)
    ]
    figure = plots_robustness.plot_map_measures(frames)
    axes = np.array(figure.axes).reshape(4, 2)
    # The original maps are named once, in the one legend, not once per panel.
    assert all(ax.get_legend() is None for ax in figure.axes)
    texts = legend_texts(figure)
    assert texts.count("original IT&E") == 1 and "median" in texts
    # Each measure on one scale down its column, and every curve below the top of its panel.
    for column in (0, 1):
        assert len({ax.get_ylim() for ax in axes[:, column]}) == 1
        assert len({ax.get_xlim() for ax in axes[:, column]}) == 1
        top = axes[0, column].get_ylim()[1]
        assert all(max(step.get_data()[0]) < top for ax in axes[:, column] for step in ax.patches)
    # Readable at the README's width: never wider than 1.6:1, a row more making it taller, not wider.
    width, height = figure.get_size_inches()
    small_width, small_height = plots_robustness.plot_map_measures(frames[:2]).get_size_inches()
    assert width / height <= 1.6 and small_width / small_height <= 1.6
    assert width == small_width and height > small_height
    # The legend sits below every panel, where it covers no data.
    renderer = FigureCanvasAgg(figure).get_renderer()
    figure.draw(renderer)
    legend_top = figure.legends[0].get_window_extent(renderer).y1
    assert all(legend_top <= ax.get_window_extent(renderer).y0 for ax in figure.axes)


def test_figure_s3_names_the_weights_that_differ_from_the_studys_base():
    # A study whose base weights are 0.8 / 0.2: its own modified maps are plain "modified", and
    # a map of the main config's 0.6 / 0.4 is the one drawn apart, named by its weights.
    frames = [
        map_frame("original", seed=1),
        map_frame("modified", "m", weights=(0.8, 0.2), seed=2),
        map_frame("modified", "m", weights=(0.6, 0.4), seed=3),
    ]
    figure = plots_robustness.plot_map_measures(frames, base_weights=(0.8, 0.2))
    texts = legend_texts(figure)
    plain = [t for t in texts if t.startswith("modified") and "weights" not in t]
    named = [t for t in texts if "weights" in t]
    assert len(texts) == 4 and len(plain) == 1 and len(named) == 1
    assert "weights 0.6 / 0.4" in named[0] and "0.8 / 0.2" not in " ".join(texts)
    colours = {line.get_color() for line in figure.axes[0].lines}
    assert plots_robustness.OTHER_WEIGHTS_COLOUR in colours
    # Without base weights, the settings' defaults (0.6 / 0.4) are the base.
    default = legend_texts(plots_robustness.plot_map_measures(frames))
    (named_default,) = [t for t in default if "weights" in t]
    assert "weights 0.8 / 0.2" in named_default


def test_the_figure_job_gives_figure_s3_the_rules_base_weights(tmp_path, monkeypatch):
    # workflow/scripts/figure.py, run as Snakemake runs it, passes params.base_weights on.
    scripts = Path(__file__).resolve().parents[2] / "workflow" / "scripts"
    seen = []

    def drawn(frames, base_weights=None):
        seen.append(base_weights)
        return plot_map_measures(frames, base_weights)

    plot_map_measures = plots_robustness.plot_map_measures
    monkeypatch.setattr(plots_robustness, "plot_map_measures", drawn)
    monkeypatch.setattr(maps, "load_map", lambda path: map_frame("modified", weights=(0.6, 0.4)))
    monkeypatch.syspath_prepend(str(scripts))
    monkeypatch.setattr(sys, "argv", ["figure.py"])
    job = SimpleNamespace(
        input=SimpleNamespace(maps=["a/map.csv"]),
        output=[str(tmp_path / "figS3_map_measures.png"), str(tmp_path / "figS3_map_measures.pdf")],
        params=SimpleNamespace(base_weights=[0.8, 0.2]),
        log=[str(tmp_path / "figure.log")],
    )
    runpy.run_path(str(scripts / "figure.py"), init_globals={"snakemake": job}, run_name="__main__")
    assert seen == [(0.8, 0.2)]
    assert (tmp_path / "figS3_map_measures.png").stat().st_size > 0


VERDICTS = {  # scenario -> the verdicts of its three claims, set by hand
    "paper": ("not reproduced", "inconclusive", "not reproduced"),
    "unit-cm": ("reproduced", "reproduced", "opposite"),
    "rho-0.4": ("inconclusive", "reproduced", "not reproduced"),
}


def claims_frame():
    rows = []
    ratios = {"paper": (1.9, 1.0, 1.03), "unit-cm": (4.2, 0.95, 1.14), "rho-0.4": (1.6, 1.02, 1.05)}
    for scenario, values in ratios.items():
        for claim, ratio, verdict in zip(analysis.CLAIMS, values, VERDICTS[scenario], strict=True):
            low, high = ratio / 1.3, ratio * 1.3
            rows.append(
                {
                    "scenario": scenario,
                    "claim": claim["claim"],
                    "metric": claim["metric"],
                    "ratio": ratio,
                    "ci_low": low,
                    "ci_high": high,
                    "verdict": verdict,
                    "agrees": verdict == "reproduced",
                    "pooled_ratio": ratio * 1.05,
                    "ci_low_within": ratio,
                    "ci_high_within": ratio * 1.1,
                }
            )
    return pd.DataFrame(rows)


def replicates_frame(claims):
    rows = []
    for row in claims.itertuples():
        for seed, factor in enumerate((0.9, 1.0, 1.1)):
            rows.append(
                {
                    "scenario": row.scenario,
                    "metric": row.metric,
                    "map_seed": seed,
                    "ratio": row.ratio * factor,
                }
            )
    return pd.DataFrame(rows)


POINTS = pd.DataFrame(
    {"scenario": ["unit-cm", "paper"], "length_unit": ["cm", "m"], "unit_scale": [100.0, 1.0],
     "w_distance": [0.6, 0.6], "w_variance": [0.4, 0.4], "penalty_weight": [66.7, 0.667],
     "on_curve": [True, True]}
)  # fmt: skip


def test_figure_s4_marks_each_verdict_draws_the_maps_and_groups_the_readings():
    from ite.figures.plots_sweep import VERDICT_COLOURS

    claims = claims_frame()
    figure = plots_robustness.plot_robustness(claims, replicates_frame(claims), POINTS)
    assert len(figure.axes) == 3
    # The readings of eq 7 first, by lambda, then the other choices, a line between the groups.
    # Each point of the sweep by its one name, the other scenarios by their config name.
    assert [t.get_text() for t in figure.axes[0].get_yticklabels()] == [
        "m (lambda 0.667), the default reading",
        "cm (lambda 66.7)",
        "rho-0.4",
    ]
    groups = [a.get_text() for a in figure.axes[0].texts if a.get_gid() == plots_robustness.S4_GROUP_GID]
    assert groups == ["readings of eq 7", "other choices"]
    assert all(
        any(line.get_gid() == plots_robustness.S4_GROUP_GID for line in ax.lines) for ax in figure.axes
    )
    for ax, claim in zip(figure.axes, analysis.CLAIMS, strict=True):
        part = claims[claims.claim == claim["claim"]]
        for verdict, colour in VERDICT_COLOURS.items():
            (marker,) = [line for line in ax.lines if line.get_label().startswith(f"{verdict} (")]
            assert marker.get_marker() == "o" and marker.get_markerfacecolor() == matplotlib_colour(colour)
            assert sorted(marker.get_xdata()) == sorted(part[part.verdict == verdict].ratio)
        (dots,) = [line for line in ax.lines if line.get_gid() == plots_robustness.S4_DOTS_GID]
        assert len(dots.get_xdata()) == 3 * len(part)
        # The legend shows each marker as drawn: its handles are the plotted lines themselves.
        handles, _ = ax.get_legend_handles_labels()
        for handle in handles:
            if hasattr(handle, "get_marker"):
                drawn = [line for line in ax.lines if line.get_label() == handle.get_label()]
                assert drawn and drawn[0].get_marker() == handle.get_marker()
        assert ax.get_title().replace("\n", " ") == claim["title"]


def matplotlib_colour(colour):
    from matplotlib.colors import to_hex

    return colour if colour.startswith("#") else to_hex(colour)


def test_figure_s4_shades_each_claims_region_and_the_trials_margin():
    claims = claims_frame()
    figure = plots_robustness.plot_robustness(claims, replicates_frame(claims), POINTS)
    bands = []
    for ax in figure.axes:
        (band,) = [patch for patch in ax.patches if patch.get_gid() == plots_robustness.S4_BAND_GID]
        bands.append((band.get_x(), band.get_x() + band.get_width()))
    assert bands[0] == (3.0, 5.0)
    assert bands[1] == (0.8, 1.25)  # the equivalence margin on the trials' panel
    assert bands[2][1] == 1.0  # below 1: the modification walks farther


def test_figure_s4_labels_each_side_of_1_on_that_side_above_its_panel():
    from ite.figures import panels

    claims = claims_frame()
    figure = plots_robustness.plot_robustness(claims, replicates_frame(claims), POINTS)
    renderer = FigureCanvasAgg(figure).get_renderer()
    figure.draw(renderer)
    for ax, claim in zip(figure.axes, analysis.CLAIMS, strict=True):
        below, above = panels.SIDES[claim["metric"]]
        sides = {t.get_text().replace("\n", " "): t for t in ax.texts if t.get_gid() == panels.SIDE_GID}
        assert set(sides) == {f"< {below}", f"{above} >"}
        one = ax.transData.transform((1.0, 1.0))[0]
        assert sides[f"< {below}"].get_window_extent(renderer).x1 <= one
        assert sides[f"{above} >"].get_window_extent(renderer).x0 >= one
        assert sides[f"{above} >"].get_window_extent(renderer).y0 >= ax.get_window_extent(renderer).y1


def test_figure_s4_has_one_legend_for_its_three_panels():
    claims = claims_frame()
    claims["eq_low"], claims["eq_high"] = claims["ratio"] / 1.2, claims["ratio"] * 1.2
    figure = plots_robustness.plot_robustness(claims, replicates_frame(claims), POINTS)
    assert all(ax.get_legend() is None for ax in figure.axes)
    (legend,) = figure.legends
    texts = [t.get_text() for t in legend.get_texts()]
    assert len(texts) == len(set(texts))
    assert {
        "about four times (3-5)",
        "equivalence margin (0.8-1.25)",
        "the modification walks farther",
    } <= set(texts)
    assert {f"{verdict} (the rule's verdict)" for verdict in analysis.VERDICTS} <= set(texts)


def test_figure_s4_labels_ratios_just_above_one_on_narrow_panels():
    figure = plots_robustness.plot_robustness(claims_frame())
    for ax in figure.axes[1:]:  # iterations and max forward span less than a factor of 4
        low, high = ax.get_xlim()
        assert high / low < 4
        figure.canvas.draw()
        labelled = [
            float(t.get_text())
            for t in ax.get_xticklabels()
            if t.get_text() and low <= t.get_position()[0] <= high
        ]
        assert any(1 < value < 2 for value in labelled), labelled
        assert 1.0 in labelled and any(value < 1 for value in labelled), labelled


def test_figure_s4_draws_the_90_interval_where_the_rule_reads_it():
    claims = claims_frame()
    claims["eq_low"], claims["eq_high"] = claims["ratio"] / 1.2, claims["ratio"] * 1.2
    figure = plots_robustness.plot_robustness(claims, replicates_frame(claims), POINTS)
    for ax, claim in zip(figure.axes, analysis.CLAIMS, strict=True):
        drawn = [c for c in ax.collections if c.get_gid() == plots_robustness.S4_TOST_GID]
        if claim["metric"] == "max_forward":
            assert not drawn  # claim 3's rule reads the effect and the 95 % interval
            continue
        (bars,) = drawn
        ends = sorted(tuple(np.round(segment[:, 0], 6)) for segment in bars.get_segments())
        part = claims[claims.claim == claim["claim"]]
        assert ends == sorted(zip(np.round(part.eq_low, 6), np.round(part.eq_high, 6), strict=True))
