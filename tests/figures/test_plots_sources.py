"""Figure S6 on constructed data: one column per reading, the map level, the verdicts' colours."""

import numpy as np
import pandas as pd
import pytest
from matplotlib.colors import to_hex

from ite.figures import plots_sources


def tables():
    rows, maps = [], []
    readings = (("paper-pareto", 2 / 3), ("none-pareto", 0.0), ("cm-pareto", 200 / 3))
    verdicts = {"lateral_variance": "as good", "iterations": "undecided", "max_forward": "worse"}
    for scenario, weight in readings:
        for arm in ("original", "modified"):
            for metric, verdict in verdicts.items():
                ratio = 1.1 if arm == "modified" else 1.0
                rows.append(
                    {"scenario": scenario, "dedicated": scenario.removesuffix("-pareto"), "arm": arm,
                     "metric": metric, "n_extracted": 5, "n_dedicated": 5, "ratio": ratio,
                     "ci_low": ratio / 1.3, "ci_high": ratio * 1.3, "eq_low": ratio / 1.2,
                     "eq_high": ratio * 1.2, "verdict": verdict, "level": 0.95}
                )  # fmt: skip
        for seed in range(3):
            maps.append(
                {"scenario": scenario, "arm": "modified", "map_seed": seed, "penalty_weight": weight,
                 "coverage_extracted": 0.4, "coverage_dedicated": 0.5, "qd_score_extracted": 90.0,
                 "qd_score_dedicated": 100.0, "shared_cells": 0.7 + 0.1 * seed,
                 "forward_distance_median_extracted": 0.3, "forward_distance_median_dedicated": 0.4,
                 "max_forward_median_extracted": 0.4, "max_forward_median_dedicated": 0.4,
                 "lateral_variance_median_extracted": 4e-3, "lateral_variance_median_dedicated": 2e-3}
            )  # fmt: skip
    for seed in range(3):
        maps.append(
            {"scenario": "paper-pareto", "arm": "original", "map_seed": seed, "penalty_weight": np.nan,
             "coverage_extracted": 0.5, "coverage_dedicated": 0.5, "qd_score_extracted": 100.0,
             "qd_score_dedicated": 100.0, "shared_cells": 0.9,
             "forward_distance_median_extracted": 0.4, "forward_distance_median_dedicated": 0.4,
             "max_forward_median_extracted": 0.4, "max_forward_median_dedicated": 0.4,
             "lateral_variance_median_extracted": 2e-3, "lateral_variance_median_dedicated": 2e-3}
        )  # fmt: skip
    points = pd.DataFrame(
        {"scenario": ["none-pareto", "paper-pareto", "cm-pareto"], "length_unit": ["m", "m", "cm"],
         "w_distance": 0.6, "w_variance": [0.0, 0.4, 0.4], "penalty_weight": [0.0, 2 / 3, 200 / 3],
         "on_curve": [False, True, True]}
    )  # fmt: skip
    maps = pd.DataFrame(maps)
    # The elites' quartiles: y at 5 s 0.05, 0.1 and 0.15 either side of the median for seeds 0, 1 and 2,
    # 0.1 on average (the extracted maps' 0.2-0.4, the dedicated ones' 0.3-0.5); the other two measures
    # a tenth either side of their medians.
    for measure in ("forward_distance", "max_forward", "lateral_variance"):
        for side in ("extracted", "dedicated"):
            median = maps[f"{measure}_median_{side}"]
            spread = 0.1 + 0.05 * (maps["map_seed"] - 1) if measure == "forward_distance" else median / 10
            maps[f"{measure}_q1_{side}"], maps[f"{measure}_q3_{side}"] = median - spread, median + spread
    return pd.DataFrame(rows), maps, points


def test_one_column_per_reading_the_original_first_then_by_lambda_named_as_every_page_names_it():
    sources, maps, points = tables()
    figure = plots_sources.plot_sources(sources, maps, points)
    labels = [t.get_text() for t in figure.axes[-1].get_xticklabels()]
    assert labels == ["original fitness", "no penalty", "m\n(lambda 0.667)", "cm\n(lambda 66.7)"]
    # Other weights are named by them, not taken for the curve's point of the same lambda.
    weights = points.assign(w_distance=[0.6, 0.8, 0.6], w_variance=[0.0, 0.2, 0.4],
                            penalty_weight=[0, 0.25, 66.7], on_curve=[False, False, True])  # fmt: skip
    labels = [label for label, _, _ in plots_sources.readings(sources, weights)]
    assert labels[2] == "weights 0.8 / 0.2\n(lambda 0.250)"


def test_the_map_level_panel_joins_each_measures_means_over_the_map_seeds():
    figure = plots_sources.plot_sources(*tables())
    lines = [line for line in figure.axes[0].lines if line.get_gid() == plots_sources.MAP_GID]
    joined = {line.get_label(): line for line in lines if not line.get_label().startswith("_")}
    # The readings of eq 7 joined (columns 1-3), the original fitness's mean alone (column 0).
    share = joined["share of the dedicated map's cells filled"]
    assert list(share.get_xdata()) == [1, 2, 3] and list(share.get_ydata()) == pytest.approx([0.8] * 3)
    assert list(joined["coverage, extracted / dedicated"].get_ydata()) == pytest.approx([0.8] * 3)
    assert list(joined["QD-score, extracted / dedicated"].get_ydata()) == pytest.approx([0.9] * 3)
    alone = [line for line in lines if line.get_label().startswith("_") and list(line.get_xdata()) == [0]]
    assert sorted(float(line.get_ydata()[0]) for line in alone) == pytest.approx([0.9, 1.0, 1.0])


def test_each_interval_is_coloured_by_its_verdict_over_the_shaded_margin():
    figure = plots_sources.plot_sources(*tables())
    expected = (("lateral_variance", "as good"), ("iterations", "undecided"), ("max_forward", "worse"))
    for ax, (metric, verdict) in zip(figure.axes[-3:], expected, strict=True):
        intervals = [line for line in ax.lines if line.get_gid() == plots_sources.INTERVAL_GID]
        assert len(intervals) == 2 * 4  # the 95 % and the 90 % interval of each column
        colours = {to_hex(line.get_color()) for line in intervals}
        assert colours == {plots_sources.SOURCE_COLOURS[verdict]}, metric
        (margin,) = [p for p in ax.patches if p.get_gid() == plots_sources.MARGIN_GID]
        assert margin.get_label() == "margin (0.8-1.25)"


def test_the_second_panel_is_what_the_elites_do_each_median_extracted_over_dedicated():
    figure = plots_sources.plot_sources(*tables())
    lines = [line for line in figure.axes[1].lines if line.get_gid() == plots_sources.MAP_GID]
    joined = {line.get_label(): line for line in lines if not line.get_label().startswith("_")}
    # The eq 7 columns: y at 5 s 0.3 / 0.4, max forward 1, lateral variance twice the dedicated maps'.
    y_end = joined["elites' median y at 5 s, extracted / dedicated"]
    assert list(y_end.get_ydata()) == pytest.approx([0.75] * 3)
    furthest = joined["elites' median max forward, extracted / dedicated"]
    assert list(furthest.get_ydata()) == pytest.approx([1.0] * 3)
    lateral = joined["elites' median lateral variance, extracted / dedicated"]
    assert list(lateral.get_ydata()) == pytest.approx([2.0] * 3)
    assert figure.axes[1].get_yscale() == "log"


def test_the_thin_intervals_legend_names_the_level_the_table_was_written_at():
    sources, maps, points = tables()

    def legend_texts(figure):
        return [text.get_text() for legend in figure.legends for text in legend.get_texts()]

    default = legend_texts(plots_sources.plot_sources(sources, maps, points))
    assert "95 % interval, map level (Welch)" in default
    # A study run with alpha 0.1 writes level 0.9: the legend follows it.
    texts = legend_texts(plots_sources.plot_sources(sources.assign(level=0.9), maps, points))
    assert "90 % interval, map level (Welch)" in texts and "95 % interval, map level (Welch)" not in texts
    mixed = sources.assign(level=np.where(sources.index % 2, 0.9, 0.95))
    with pytest.raises(ValueError, match="mixes interval levels"):
        plots_sources.plot_sources(mixed, maps, points)


def test_the_distributions_panels_draw_each_sides_quartiles_averaged_over_the_seeds():
    figure = plots_sources.plot_sources(*tables())
    panel = figure.axes[2]  # y at 5 s, after the map level and the medians
    boxes = [p for p in panel.patches if p.get_gid() == plots_sources.DISTRIBUTION_GID]
    assert len(boxes) == 2 * 4  # extracted and dedicated in each of the four columns
    spans = sorted((round(box.get_x(), 2), box.get_y(), box.get_y() + box.get_height()) for box in boxes)
    # Column 1 (no penalty): extracted 0.2-0.4 left of dedicated 0.3-0.5.
    assert spans[2][1:] == pytest.approx((0.2, 0.4)) and spans[3][1:] == pytest.approx((0.3, 0.5))
    assert spans[2][0] < spans[3][0]
    assert figure.axes[4].get_yscale() == "log"  # the lateral variance
    # A map_sources.csv from before the quartiles draws no boxes, and no error.
    sources, maps, points = tables()
    old = maps.drop(columns=[c for c in maps if "_q1_" in c or "_q3_" in c])
    figure = plots_sources.plot_sources(sources, old, points)
    assert not [p for p in figure.axes[2].patches if p.get_gid() == plots_sources.DISTRIBUTION_GID]
