"""Figure functions on small constructed data (the smoke workflow draws them on real runs)."""

import mujoco
import numpy as np
import pandas as pd
import pytest
from conftest import ROOT
from matplotlib.collections import LineCollection
from matplotlib.container import BarContainer, ErrorbarContainer

from ite.adapt.result import AdaptationResult
from ite.figures import plots, plots_supplementary, rendering
from ite.figures.rendering import RenderingError
from ite.sim.robot import build_model


def test_figure_1_falls_back_to_the_drawing_without_gl(monkeypatch):
    def no_gl(*args, **kwargs):
        raise RuntimeError("no OpenGL context")

    monkeypatch.setattr(mujoco, "Renderer", no_gl)
    model = build_model()
    with pytest.raises(RenderingError, match=r"cannot render offscreen with MUJOCO_GL=.*no OpenGL context"):
        rendering.render_robot(model)
    monkeypatch.setenv("MUJOCO_GL", "egl")
    with pytest.raises(
        RenderingError, match=r"Not tried \(one backend per process\): osmesa; to try, set MUJOCO_GL=osmesa"
    ):
        rendering.render_robot(model)
    figure = plots.plot_robot(model, None)
    top = figure.axes[0]
    assert len(figure.axes) == 2
    labels = sorted(text.get_text() for text in top.texts if text.get_text())
    assert labels == ["1", "2", "3", "4", "5", "6", "forward"]


def test_this_machine_renders_the_robot_offscreen():
    image = rendering.render_robot(build_model(), 320, 240)
    assert image.shape == (240, 320, 3)
    # The robot and the floor, not a blank frame: many distinct colours.
    assert len(np.unique(image.reshape(-1, 3), axis=0)) > 100


def test_the_backend_choice_respects_the_user_and_a_display():
    from ite.figures.rendering import select_backend

    user = {"MUJOCO_GL": "osmesa"}
    assert select_backend(user).backend == "osmesa" and user == {"MUJOCO_GL": "osmesa"}
    shown = {"DISPLAY": ":0"}
    assert select_backend(shown).backend is None and "MUJOCO_GL" not in shown
    platform = {"PYOPENGL_PLATFORM": "egl"}
    assert "user's setting" in select_backend(platform).reason and "MUJOCO_GL" not in platform


def test_figure_1_shows_a_rendering_beside_the_drawing():
    figure = plots.plot_robot(build_model("leg-2"), np.zeros((48, 64, 3), np.uint8))
    assert len(figure.axes) == 3
    assert sorted(t.get_text() for t in figure.axes[1].texts if t.get_text().isdigit()) == [
        "1",
        "3",
        "4",
        "5",
        "6",
    ]


def summary_frame():
    rows = []
    for variant, scale in (("original", 1.0), ("modified", 0.5)):
        for damage in ("leg-1", "leg-2"):
            for seed in range(3):
                rows.append(
                    {
                        "variant": variant,
                        "map_seed": 0,
                        "damage": damage,
                        "seed": seed,
                        "iterations": 3 + seed,
                        "max_forward": 0.4 + 0.1 * seed,
                        "lateral_variance": scale * 0.01,
                        "valid": seed != 2,
                    }
                )
    return pd.DataFrame(rows)


#: The committed snapshot's base study (one map per fitness, map seed 0, eq 7 in metres) and a
#: scenario of the robustness study (map seeds 0-4, eq 7 in centimetres).
BASE_SUMMARY = ROOT / "docs" / "results" / "summary.csv"
CM_SUMMARY = ROOT / "docs" / "results" / "scenarios" / "unit-cm" / "summary.csv"
BY_DAMAGE = [("iterations", 5), ("max_forward", 6), ("lateral_variance", 7)]


def by_damage(summary, metric, number, unit="m"):
    return plots.plot_metric_by_damage(summary, metric, number, metric, unit=unit).axes[0]


def bar_sets(ax):
    """Per variant's legend label, its bars in group order."""
    return {c.get_label(): list(c) for c in ax.containers if isinstance(c, BarContainer)}


def bar_heights(ax):
    """Per variant's legend label, its means in group order: bar heights, or the points of Figure 7."""
    heights = {label: [bar.get_height() for bar in bars] for label, bars in bar_sets(ax).items()}
    for container in ax.containers:
        if (
            isinstance(container, ErrorbarContainer)
            and container.get_label() in plots.VARIANT_LABELS.values()
        ):
            heights[container.get_label()] = list(container.lines[0].get_ydata())
    return heights


def mark_spans(ax):
    """Per variant's legend label, the x extent of its mark in each group (a bar, or a point's slot)."""
    spans = {
        label: [(b.get_x(), b.get_x() + b.get_width()) for b in bars] for label, bars in bar_sets(ax).items()
    }
    points = [c for c in ax.containers if isinstance(c, ErrorbarContainer) and c.lines[0] is not None]
    if points:
        width = 0.8 / len(points)
        for container in points:
            xs = container.lines[0].get_xdata()
            spans[container.get_label()] = [(x - width / 2, x + width / 2) for x in xs]
    return spans


@pytest.mark.parametrize(("metric", "number"), BY_DAMAGE)
def test_figures_5_to_7_show_every_damage_then_all_damages(metric, number):
    summary = pd.read_csv(BASE_SUMMARY)
    ax = by_damage(summary, metric, number)
    damages = sorted(summary.damage.unique())
    assert len(damages) == 6
    assert [t.get_text() for t in ax.get_xticklabels()] == [*damages, "all damages"]
    heights = bar_heights(ax)
    for variant, label in plots.VARIANT_LABELS.items():
        rows = summary[summary.variant == variant]
        expected = [*rows.groupby("damage")[metric].mean().loc[damages], rows[metric].mean()]
        assert heights[label] == pytest.approx(expected)
    dots = sum(len(line.get_xdata()) for line in ax.get_lines() if line.get_marker() == ".")
    assert dots == 2 * len(summary)  # each experiment once in its damage, once in all damages


#: Where the paper's claim puts the modified mean of all damages, as a factor on the original's.
PAPER_LEVELS = {"lateral_variance": 1 / 4, "iterations": 1.0, "max_forward": 1.0}


@pytest.mark.parametrize(("metric", "number"), BY_DAMAGE)
def test_figures_5_to_7_mark_the_papers_claim_on_the_modified_bar_of_all_damages(metric, number):
    summary = pd.read_csv(BASE_SUMMARY)
    ax = by_damage(summary, metric, number)
    marks = [line for line in ax.get_lines() if line.get_gid() == plots.PAPER_GID]
    assert len(marks) == 1
    original = summary.loc[summary.variant == "original", metric].mean()
    assert marks[0].get_ydata() == pytest.approx([PAPER_LEVELS[metric] * original] * 2)
    # Over the modified mark of the last group, all damages.
    assert marks[0].get_xdata() == pytest.approx(list(mark_spans(ax)["modified IT&E"][-1]))
    assert any(text.get_text().startswith("the paper: ") for text in ax.get_legend().get_texts())
    if metric == "lateral_variance":
        # The band the project reads as "about four times": the original mean / 5 to / 3.
        (band,) = [c for c in ax.collections if c.get_gid() == plots.PAPER_GID]
        ys = np.concatenate([path.vertices[:, 1] for path in band.get_paths()])
        assert (ys.min(), ys.max()) == pytest.approx((original / 5, original / 3))


def test_figure_7_has_a_log_axis_and_figures_5_and_6_linear_ones():
    summary = pd.read_csv(BASE_SUMMARY)
    scales = {metric: by_damage(summary, metric, number).get_yscale() for metric, number in BY_DAMAGE}
    assert scales == {"iterations": "linear", "max_forward": "linear", "lateral_variance": "log"}
    ax = by_damage(summary, "lateral_variance", 7)
    # Every experiment inside the axis, leg 6's and the smallest alike.
    low, high = ax.get_ylim()
    assert 0 < low < summary.lateral_variance.min() and high > summary.lateral_variance.max()


def test_figure_7_draws_its_means_as_points_with_intervals_not_bars_on_its_log_axis():
    summary = pd.read_csv(BASE_SUMMARY)
    ax = by_damage(summary, "lateral_variance", 7)
    assert ax.get_yscale() == "log" and not bar_sets(ax) and not ax.patches
    points = {c.get_label(): c for c in ax.containers if isinstance(c, ErrorbarContainer) and c.lines[0]}
    assert set(points) == set(plots.VARIANT_LABELS.values())
    damages = sorted(summary.damage.unique())
    for variant, label in plots.VARIANT_LABELS.items():
        rows = summary[summary.variant == variant]
        groups = [
            *(rows.loc[rows.damage == d, "lateral_variance"] for d in damages),
            rows["lateral_variance"],
        ]
        (bars,) = points[label].lines[2]
        for segment, values in zip(bars.get_segments(), groups, strict=True):
            low, high = sorted(segment[:, 1])
            # Each interval holds its mean and stays inside its experiments' range, above zero.
            assert values.min() <= low <= values.mean() <= high <= values.max() and low > 0
    assert "markers: means" in ax.figure.get_suptitle()
    # Figures 5 and 6, on linear axes, keep their bars.
    assert bar_sets(by_damage(summary, "iterations", 5)) and bar_sets(by_damage(summary, "max_forward", 6))


def test_figures_5_to_7_say_which_maps_and_unit_they_rest_on():
    base = pd.read_csv(BASE_SUMMARY)
    title = by_damage(base, "lateral_variance", 7).figure.get_suptitle()
    assert "map seed 0, eq 7's lengths in m; conditional on one map per fitness" in title
    scenario = pd.read_csv(CM_SUMMARY)
    title = by_damage(scenario, "iterations", 5, unit="cm").figure.get_suptitle()
    assert "map seeds 0-4 pooled (5 maps per fitness), eq 7's lengths in cm" in title
    assert "one map per fitness" not in title
    # The map seed is the data's, not a default.
    one = scenario[scenario.map_seed == 3]
    title = by_damage(one, "max_forward", 6, unit="cm").figure.get_suptitle()
    assert "map seed 3, eq 7's lengths in cm; conditional on one map per fitness" in title


def test_the_intervals_of_figure_7_stay_above_zero_and_every_experiment_is_drawn():
    # Lateral variance is skewed: most experiments near 0, a few large. Mean
    # minus one standard deviation would fall below 0; the bootstrap interval
    # of the mean does not.
    rng = np.random.default_rng(4)
    rows = [
        {"variant": v, "map_seed": 0, "damage": "leg-1", "seed": s, "lateral_variance": value}
        for v in ("original", "modified")
        for s, value in enumerate(rng.exponential(0.002, 12) ** 2 * 1e3)
    ]
    summary = pd.DataFrame(rows)
    values = summary["lateral_variance"]
    assert (values.mean() - values.std()) < 0
    figure = plots.plot_metric_by_damage(summary, "lateral_variance", 7, "m^2", unit="m", log=False)
    ax = figure.axes[0]
    intervals = [c for c in ax.collections if isinstance(c, LineCollection)]
    lows = [segment[0][1] for collection in intervals for segment in collection.get_segments()]
    assert min(lows) >= 0 and ax.get_ylim()[0] == 0
    dots = sum(len(line.get_xdata()) for line in ax.get_lines() if line.get_marker() == ".")
    assert dots == 2 * (12 + 12)  # each experiment once per damage and once in all damages


def test_baseline_figure_hatches_methods_whose_answer_fell():
    results = summary_frame().assign(method="mboa")
    fallen = results.assign(method="none")
    fallen["valid"] = False
    figure = plots_supplementary.plot_baselines(pd.concat([results, fallen]))
    hatches = [bar.get_hatch() for bar in figure.axes[0].patches]
    # mboa's bars: seed 2 fell in each damage too, so every bar is hatched.
    assert hatches.count("///") == 4


def test_baseline_figure_gives_hatching_one_meaning_in_its_legend():
    # The tripod falls in one damage only: its first bar is hatched, its legend entry must not be.
    results = summary_frame().assign(method="mboa", valid=True)
    tripod = results.assign(method="none")
    tripod["valid"] = tripod["damage"] != sorted(tripod["damage"].unique())[0]
    figure = plots_supplementary.plot_baselines(pd.concat([results, tripod]))
    (legend,) = figure.legends
    entries = dict(zip([t.get_text() for t in legend.get_texts()], legend.legend_handles, strict=True))
    hatched = [text for text, handle in entries.items() if handle.get_hatch()]
    assert hatched == ["hatched: the answer fell in at least one seed"]
    assert entries[plots_supplementary.METHOD_LABELS["none"]].get_hatch() in (None, "")
    assert sum(bool(bar.get_hatch()) for bar in figure.axes[0].patches) == 1


def test_path_figures_put_the_original_first_and_explain_the_end_dots():
    # A real answer's path (the smoke workflow's, original map, leg 1 lost),
    # and beside it the same walk four times straighter for the modified panel.
    walk = AdaptationResult.read(ROOT / "tests" / "data" / "results" / "mboa-original-leg-1-seed0.json")
    original = walk.path_array()
    assert original.shape == (500, 2)
    straighter = original * [0.25, 1.0]
    paths = {"modified": [straighter] * 3, "original": [original] * 2}
    figure = plots.plot_paths(paths, "leg-1", 3)
    a, b = figure.axes[:2]
    assert a.get_title() == "(a) original IT&E" and b.get_title() == "(b) modified IT&E"
    for ax, variant, seeds in ((a, "original", 2), (b, "modified", 3)):
        lines = [line for line in ax.get_lines() if line.get_marker() != "o" and line.get_linestyle() == "-"]
        dots = [line for line in ax.get_lines() if line.get_marker() == "o"]
        assert len(lines) == len(dots) == seeds
        assert {line.get_color() for line in lines + dots} == {plots.VARIANT_COLOURS[variant]}
        # Each dot at its walk's last position: x and the forward distance at the end.
        end = paths[variant][0][-1]
        assert all(tuple(np.ravel(dot.get_data())) == pytest.approx(tuple(end)) for dot in dots)
    assert end[1] == pytest.approx(paths["modified"][0][-1, 1])
    assert original[-1, 1] == pytest.approx(walk.forward_distance)
    legend = [text.get_text() for text in figure.legends[0].get_texts()]
    assert "dot: where the walk ended (t = 5 s)" in legend
    assert "straight line x = 0" in legend and "one line per seed" in legend


def test_map_progress_has_three_panels():
    log = pd.DataFrame(
        {
            "evaluations": [256, 512],
            "coverage": [0.01, 0.02],
            "qd_score": [1.0, 2.0],
            "best_fitness": [0.1, 0.2],
        }
    )
    figure = plots_supplementary.plot_map_progress({"original": log, "modified": log})
    assert len(figure.axes) == 3 and all(len(ax.get_lines()) == 2 for ax in figure.axes)


@pytest.mark.parametrize("metric", ["iterations", "max_forward", "lateral_variance"])
def test_bar_figures_render_to_png(tmp_path, metric):
    figure = plots.plot_metric_by_damage(summary_frame(), metric, 5, metric, unit="m")
    figure.savefig(tmp_path / "f.png")
    assert (tmp_path / "f.png").stat().st_size > 10_000
