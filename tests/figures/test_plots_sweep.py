"""Figure S5 on constructed data: the bands, the per-map dots, the verdicts, the curve and lambda*."""

import numpy as np
import pandas as pd
import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.colors import to_hex

from ite.figures import panels, plots_sweep
from ite.study.analysis import CLAIMS

POINTS = [  # scenario, unit, w_d, w_v, lambda, on the curve
    ("weights-0.8-0.2", "m", 0.8, 0.2, 0.25, False),
    ("paper", "m", 0.6, 0.4, 0.667, True),
    ("unit-dm", "dm", 0.6, 0.4, 6.67, True),
    ("unit-cm", "cm", 0.6, 0.4, 66.7, True),
]
RATIOS = {
    "lateral_variance": (1.3, 1.55, 4.1, 8.6),
    "iterations": (1.0, 0.93, 0.9, 0.8),
    "max_forward": (1.0, 1.04, 1.1, 1.22),
}
VERDICTS = {"lateral_variance": ("not reproduced", "not reproduced", "reproduced", "not reproduced"),
            "iterations": ("reproduced", "inconclusive", "inconclusive", "inconclusive"),
            "max_forward": ("not reproduced", "not reproduced", "not reproduced", "opposite")}  # fmt: skip


def tables():
    sweep, replicates = [], []
    for metric, ratios in RATIOS.items():
        for (scenario, unit, wd, wv, weight, on_curve), ratio, verdict in zip(
            POINTS, ratios, VERDICTS[metric], strict=True
        ):
            sweep.append(
                {"scenario": scenario, "length_unit": unit, "unit_scale": 1.0, "w_distance": wd,
                 "w_variance": wv, "penalty_weight": weight, "on_curve": on_curve, "metric": metric,
                 "ratio": ratio,
                 "ci_low": ratio / 1.2, "ci_high": ratio * 1.2, "verdict": verdict, "n_maps": 5}
            )  # fmt: skip
            for seed in range(5):
                per_map = ratio * (0.9 + 0.05 * seed)
                replicates.append(
                    {"scenario": scenario, "metric": metric, "map_seed": seed, "ratio": per_map}
                )
    star = pd.DataFrame([{"estimate": 3.9, "ci_low": 2.5, "ci_high": 6.0}])
    return pd.DataFrame(sweep), pd.DataFrame(replicates), star


def by_gid(ax, gid, kind="lines"):
    return [artist for artist in getattr(ax, kind) if artist.get_gid() == gid]


def test_each_panel_shades_its_claims_region():
    figure = plots_sweep.plot_sweep(*tables())
    axes = figure.axes[:3]
    spans = []
    for ax in axes:
        (band,) = by_gid(ax, plots_sweep.BAND_GID, "patches")
        spans.append((band.get_y(), band.get_y() + band.get_height()))
    assert spans[0] == pytest.approx((3.0, 5.0)) and spans[1] == pytest.approx((0.8, 1.25))
    assert spans[2][1] == pytest.approx(1.0)  # the side where the modification walks farther
    assert all(ax.get_xscale() == "log" and ax.get_yscale() == "log" for ax in axes)


def test_each_point_has_its_map_dots_and_an_interval_coloured_by_its_verdict():
    sweep, replicates, star = tables()
    figure = plots_sweep.plot_sweep(sweep, replicates, star)
    for ax, (metric, _) in zip(figure.axes[:3], plots_sweep.PANELS, strict=True):
        dots = by_gid(ax, plots_sweep.DOTS_GID, "collections")
        assert len(dots) == 4 and all(len(d.get_offsets()) == 5 for d in dots)
        intervals = by_gid(ax, plots_sweep.INTERVAL_GID)
        rows = sweep[sweep.metric == metric].sort_values("penalty_weight")
        assert [to_hex(line.get_color()) for line in intervals] == [
            plots_sweep.VERDICT_COLOURS[v] for v in rows.verdict
        ]
        ends = [end for line in intervals for end in line.get_ydata()]
        assert ends == pytest.approx([end for r in rows.ratio for end in (r / 1.2, r * 1.2)])


def test_only_the_points_that_keep_w_d_are_joined_and_lambda_star_is_marked():
    figure = plots_sweep.plot_sweep(*tables())
    (curve,) = by_gid(figure.axes[0], plots_sweep.CURVE_GID)
    assert list(curve.get_xdata()) == [0.667, 6.67, 66.7]  # not the weights-0.8-0.2 point
    lines = by_gid(figure.axes[0], plots_sweep.STAR_GID)
    assert any(np.allclose(line.get_xdata(), 3.9) for line in lines)
    assert not by_gid(figure.axes[1], plots_sweep.STAR_GID)  # only on the lateral-variance panel
    (top,) = figure.axes[0].child_axes  # the named readings above the first panel
    names = [t.get_text() for t in top.get_xticklabels()]
    assert names == ["weights 0.8 / 0.2", "m", "dm", "cm"]


def test_the_zero_dose_sits_left_of_the_curve_past_a_break_labelled_no_penalty():
    sweep, replicates, star = tables()
    zero = sweep[sweep.scenario == "weights-0.8-0.2"].assign(
        scenario="no-penalty", w_distance=0.6, w_variance=0.0, penalty_weight=0.0
    )
    replicates = pd.concat(
        [replicates, replicates[replicates.scenario == "weights-0.8-0.2"].assign(scenario="no-penalty")]
    )
    figure = plots_sweep.plot_sweep(pd.concat([sweep, zero]), replicates, star)
    (top,) = figure.axes[0].child_axes
    assert [t.get_text() for t in top.get_xticklabels()] == [
        "no penalty",
        "weights 0.8 / 0.2",
        "m",
        "dm",
        "cm",
    ]
    # Half a decade below the smallest lambda (0.25), the break between it and the rest.
    ticks = top.get_xticks()
    assert ticks[0] == pytest.approx(0.25 / 10**0.5) and ticks[1] == pytest.approx(0.25)
    for ax in figure.axes[:3]:
        (gap,) = by_gid(ax, plots_sweep.BREAK_GID)
        assert ticks[0] < gap.get_xdata()[0] < ticks[1]
        (curve,) = by_gid(ax, plots_sweep.CURVE_GID)
        assert min(curve.get_xdata()) == pytest.approx(0.667)  # not joined to the curve
    intervals = by_gid(figure.axes[0], plots_sweep.INTERVAL_GID)
    assert any(np.allclose(line.get_xdata(), ticks[0]) for line in intervals)
    assert "square: no penalty" in " ".join(figure._suptitle.get_text().split())  # however it wraps
    # Without a zero dose there is no break.
    assert not by_gid(plots_sweep.plot_sweep(*tables()).axes[0], plots_sweep.BREAK_GID)


def test_the_intervals_claims_1_and_2_read_are_drawn_thick_inside_the_95_ones():
    sweep, replicates, star = tables()
    sweep["eq_low"], sweep["eq_high"] = sweep["ratio"] / 1.1, sweep["ratio"] * 1.1
    figure = plots_sweep.plot_sweep(sweep, replicates, star)
    for ax, (metric, _) in zip(figure.axes[:3], plots_sweep.PANELS, strict=True):
        thick = by_gid(ax, plots_sweep.TOST_GID)
        if metric not in plots_sweep.TOST_METRICS:
            assert not thick
            continue
        rows = sweep[sweep.metric == metric]
        assert sorted(tuple(np.round(line.get_ydata(), 6)) for line in thick) == sorted(
            zip(np.round(rows.eq_low, 6), np.round(rows.eq_high, 6), strict=True)
        )
        assert all(
            line.get_linewidth() > thin.get_linewidth()
            for line in thick
            for thin in by_gid(ax, plots_sweep.INTERVAL_GID)
        )


def test_each_panel_is_titled_with_its_claim_and_labels_each_side_of_1_on_that_side():
    figure = plots_sweep.plot_sweep(*tables())
    renderer = FigureCanvasAgg(figure).get_renderer()
    figure.draw(renderer)
    for ax, claim in zip(figure.axes[:3], CLAIMS, strict=True):
        assert ax.get_title(loc="left") == claim["title"]
        below, above = panels.SIDES[claim["metric"]]
        sides = {t.get_text(): t for t in ax.texts if t.get_gid() == panels.SIDE_GID}
        assert set(sides) == {f"{above} (above 1)", f"{below} (below 1)"}
        # Each label's box lies wholly on its own side of the line at 1, in the panel's pixels.
        one = ax.transData.transform((1.0, 1.0))[1]
        assert sides[f"{above} (above 1)"].get_window_extent(renderer).y0 >= one
        assert sides[f"{below} (below 1)"].get_window_extent(renderer).y1 <= one


def test_figure_s5_has_one_legend_that_names_every_region_and_interval_once():
    sweep, replicates, star = tables()
    sweep["eq_low"], sweep["eq_high"] = sweep["ratio"] / 1.1, sweep["ratio"] * 1.1
    figure = plots_sweep.plot_sweep(sweep, replicates, star)
    assert all(ax.get_legend() is None for ax in figure.axes)
    (legend,) = figure.legends
    texts = [t.get_text() for t in legend.get_texts()]
    assert len(texts) == len(set(texts))
    assert {"about four times (3-5)", "equivalence margin (0.8-1.25)"} <= set(texts)
    assert any(t.startswith("the modification walks farther") for t in texts)
    assert {"reproduced", "inconclusive", "not reproduced", "opposite"} <= set(texts)
    assert any(t.startswith("90 % interval") for t in texts) and any(t.startswith("95 %") for t in texts)


def test_the_named_readings_never_print_over_each_other_even_where_two_points_lie_close():
    # 1/24 m, 1/31.6 m and 1/36 m lie within 0.18 decades, as do m, 1/1.2 m and 1/1.5 m: runs of three.
    sweep, replicates, star = tables()
    close = []
    for scenario, unit, weight in (("unit-24", "1/24 m", 16.0), ("unit-31.6", "1/31.6 m", 21.1),
                                   ("unit-1.2", "1/1.2 m", 0.8), ("unit-1.5", "1/1.5 m", 1.0),
                                   ("unit-36", "1/36 m", 24.0)):  # fmt: skip
        close.append(sweep[sweep.scenario == "unit-dm"].assign(scenario=scenario, length_unit=unit,
                                                                 penalty_weight=weight))  # fmt: skip
        replicates = pd.concat(
            [replicates, replicates[replicates.scenario == "unit-dm"].assign(scenario=scenario)]
        )
    figure = plots_sweep.plot_sweep(pd.concat([sweep, *close]), replicates, star)
    FigureCanvasAgg(figure).draw()
    (top,) = figure.axes[0].child_axes
    labels = top.get_xticklabels()
    assert {"1/24 m", "1/31.6 m", "1/36 m", "1/1.2 m", "1/1.5 m", "m"} <= {t.get_text() for t in labels}
    boxes = [t.get_window_extent() for t in labels if t.get_text()]
    for k, box in enumerate(boxes):
        for other in boxes[k + 1 :]:
            assert not box.overlaps(other), "two named readings overlap"


def test_the_curve_of_extracted_maps_is_a_line_and_band_over_the_points_with_its_own_lambda_star():
    sweep, replicates, star = tables()
    assert not by_gid(plots_sweep.plot_sweep(sweep, replicates, star).axes[0], plots_sweep.PARETO_GID)
    # The same points from extracted maps, 10 % lower, with their zero dose and lambda* 5.5.
    pareto = sweep[sweep.on_curve].assign(scenario=lambda f: f.scenario + "-pareto")
    pareto = pareto.assign(ratio=pareto.ratio * 0.9, ci_low=pareto.ci_low * 0.9, ci_high=pareto.ci_high * 0.9)
    zero = pareto[pareto.scenario == "paper-pareto"].assign(scenario="none-pareto", penalty_weight=0.0,
                                                           on_curve=False)  # fmt: skip
    stars = pd.concat([star.assign(maps="dedicated"), star.assign(maps="pareto", estimate=5.5)])
    figure = plots_sweep.plot_sweep(sweep, replicates, stars, pareto=pd.concat([zero, pareto]))
    for ax, (metric, _) in zip(figure.axes[:3], plots_sweep.PANELS, strict=True):
        drawn = by_gid(ax, plots_sweep.PARETO_GID)
        lines = [a for a in drawn if hasattr(a, "get_xdata") and a.get_linestyle() != "None"]
        (line,) = lines
        expected = pareto[pareto.metric == metric].sort_values("penalty_weight")
        assert list(line.get_xdata()) == pytest.approx(expected.penalty_weight.tolist())
        assert list(line.get_ydata()) == pytest.approx(expected.ratio.tolist())
        (band,) = by_gid(ax, plots_sweep.PARETO_GID, "collections")
        assert band.get_paths()[0].vertices[:, 1].max() == pytest.approx(expected.ci_high.max())
        # The zero dose of the extracted maps sits where the dedicated one would, left of the curve.
        (square,) = [a for a in drawn if hasattr(a, "get_xdata") and a.get_linestyle() == "None"]
        assert square.get_xdata()[0] == pytest.approx(0.25 / 10**plots_sweep.ZERO_DOSE_OFFSET)
    (dotted,) = by_gid(figure.axes[0], plots_sweep.PARETO_STAR_GID)
    assert dotted.get_xdata()[0] == pytest.approx(5.5)
    assert not by_gid(figure.axes[1], plots_sweep.PARETO_STAR_GID)
    # The study's own lambda* is still the dedicated row's.
    assert any(np.allclose(line.get_xdata(), 3.9) for line in by_gid(figure.axes[0], plots_sweep.STAR_GID))
    legend = [t.get_text() for t in figure.legends[0].get_texts()]
    assert "maps extracted from Pareto maps, 95 % band" in legend


def test_the_title_stays_inside_the_figure_however_many_shapes_its_key_names():
    sweep, replicates, star = tables()
    zero = sweep[sweep.scenario == "weights-0.8-0.2"].assign(
        scenario="no-penalty", w_distance=0.6, w_variance=0.0, penalty_weight=0.0
    )
    pareto = sweep[sweep.on_curve].assign(scenario=lambda f: f.scenario + "-pareto")
    figure = plots_sweep.plot_sweep(pd.concat([sweep, zero]), replicates, star, pareto=pareto)
    canvas = FigureCanvasAgg(figure)
    canvas.draw()
    box = figure._suptitle.get_window_extent(canvas.get_renderer())
    assert box.x0 >= 0 and box.x1 <= figure.bbox.width
    assert "purple" in figure._suptitle.get_text() and "no penalty" in figure._suptitle.get_text()
