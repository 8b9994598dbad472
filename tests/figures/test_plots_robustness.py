"""Figures S3 and S4 on constructed data: what each panel holds, not only that a file was written."""

import numpy as np
import pandas as pd

from ite.figures import plots_robustness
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


def legend_texts(ax):
    return [text.get_text() for text in ax.get_legend().get_texts()]


def test_figure_s3_puts_the_shared_original_maps_in_every_unit():
    frames = [
        map_frame("original", seed=1),
        map_frame("original", seed=2),
        map_frame("modified", "m"),
        map_frame("modified", "cm", lateral=1e-4),
        map_frame("modified", "m", weights=(0.8, 0.2)),
    ]
    figure = plots_robustness.plot_map_measures(frames)
    axes = np.array(figure.axes).reshape(2, 2)
    assert [ax.get_title() for ax in axes[0]] == ["fitness lengths in m", "fitness lengths in cm"]
    metres, centimetres = legend_texts(axes[1, 0]), legend_texts(axes[1, 1])
    assert any(t.startswith("original") and "(2 maps, 100 elites)" in t for t in metres)
    assert any(t.startswith("original") and "(2 maps, 100 elites)" in t for t in centimetres)
    assert any("weights 0.8 / 0.2" in t for t in metres) and len(metres) == 3 and len(centimetres) == 2
    # One step histogram per series in each panel, and the cm column's modified elites
    # sit an order of magnitude lower in lateral variance.
    assert len(axes[0, 0].patches) == 3 and len(axes[0, 1].patches) == 2
    medians = {line.get_color(): line.get_xdata()[0] for line in axes[0, 1].lines}
    assert min(medians.values()) < max(medians.values()) / 5


def claims_frame():
    rows = []
    for scenario, ratios in (("paper", (1.9, 1.0, 1.03)), ("unit-cm", (4.2, 0.95, 1.14))):
        for claim, ratio in zip(analysis.CLAIMS, ratios, strict=True):
            low, high = ratio / 1.3, ratio * 1.3
            rows.append(
                {
                    "scenario": scenario,
                    "claim": claim["claim"],
                    "metric": claim["metric"],
                    "ratio": ratio,
                    "ci_low": low,
                    "ci_high": high,
                    "agrees": analysis.agrees(claim["metric"], low, high),
                    "pooled_ratio": ratio * 1.05,
                    "ci_low_within": ratio,
                    "ci_high_within": ratio * 1.1,
                }
            )
    return pd.DataFrame(rows)


def test_figure_s4_draws_each_scenarios_interval_and_its_verdict():
    claims = claims_frame()
    figure = plots_robustness.plot_robustness(claims)
    assert len(figure.axes) == 3
    assert [t.get_text() for t in figure.axes[0].get_yticklabels()] == ["paper", "unit-cm"]
    for ax, claim in zip(figure.axes, analysis.CLAIMS, strict=True):
        part = claims[claims.claim == claim["claim"]]
        filled = [
            line for line in ax.lines if line.get_marker() == "o" and line.get_markerfacecolor() != "white"
        ]
        hollow = [
            line for line in ax.lines if line.get_marker() == "o" and line.get_markerfacecolor() == "white"
        ]
        assert sorted(filled[0].get_xdata()) == sorted(part[part.agrees].ratio)
        assert sorted(hollow[0].get_xdata()) == sorted(part[~part.agrees].ratio)
        # The map-level intervals, then the conditional ones below them.
        segments = [c for c in ax.collections if c.get_segments()]
        ends = sorted(tuple(np.round(s[:, 0], 6)) for c in segments for s in c.get_segments())
        expected = [(r / 1.3, r * 1.3) for r in part.ratio] + [(r, r * 1.1) for r in part.ratio]
        assert ends == sorted(tuple(np.round(e, 6)) for e in expected)
    lateral = claims[claims.metric == "lateral_variance"].set_index("scenario")
    assert bool(lateral.loc["unit-cm", "agrees"]) and not bool(lateral.loc["paper", "agrees"])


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
