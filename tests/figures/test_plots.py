"""Figure functions on small constructed data (the smoke workflow draws them on real runs)."""

import mujoco
import numpy as np
import pandas as pd
import pytest

from ite.figures import plots
from ite.figures.rendering import RenderingError
from ite.sim.robot import build_model


def test_figure_1_falls_back_to_the_drawing_without_gl(monkeypatch):
    def no_gl(*args, **kwargs):
        raise RuntimeError("no OpenGL context")

    monkeypatch.setattr(mujoco, "Renderer", no_gl)
    model = build_model()
    with pytest.raises(RenderingError, match=r"cannot render offscreen with MUJOCO_GL=.*no OpenGL context"):
        plots.render_robot(model)
    monkeypatch.setenv("MUJOCO_GL", "egl")
    with pytest.raises(
        RenderingError, match=r"Not tried \(one backend per process\): osmesa; to try, set MUJOCO_GL=osmesa"
    ):
        plots.render_robot(model)
    figure = plots.plot_robot(model, None)
    top = figure.axes[0]
    assert len(figure.axes) == 2
    labels = sorted(text.get_text() for text in top.texts if text.get_text())
    assert labels == ["1", "2", "3", "4", "5", "6", "forward"]


def test_this_machine_renders_the_robot_offscreen():
    image = plots.render_robot(build_model(), 320, 240)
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
                        "damage": damage,
                        "seed": seed,
                        "iterations": 3 + seed,
                        "max_forward": 0.4 + 0.1 * seed,
                        "lateral_variance": scale * 0.01,
                        "valid": seed != 2,
                    }
                )
    return pd.DataFrame(rows)


def test_bar_figures_have_one_group_per_damage_and_all_for_figure_7():
    summary = summary_frame()
    figure = plots.plot_metric_by_damage(summary, "lateral_variance", 7, "lateral variance", include_all=True)
    ax = figure.axes[0]
    assert [t.get_text() for t in ax.get_xticklabels()] == ["leg-1", "leg-2", "all"]
    heights = sorted({round(bar.get_height(), 6) for bar in ax.patches})
    assert heights == [0.005, 0.01]


def test_the_intervals_of_figure_7_stay_above_zero_and_every_experiment_is_drawn():
    # Lateral variance is skewed: most experiments near 0, a few large. Mean
    # minus one standard deviation would fall below 0; the bootstrap interval
    # of the mean does not.
    rng = np.random.default_rng(4)
    rows = [
        {"variant": v, "damage": "leg-1", "seed": s, "lateral_variance": value}
        for v in ("original", "modified")
        for s, value in enumerate(rng.exponential(0.002, 12) ** 2 * 1e3)
    ]
    summary = pd.DataFrame(rows)
    values = summary["lateral_variance"]
    assert (values.mean() - values.std()) < 0
    ax = plots.plot_metric_by_damage(summary, "lateral_variance", 7, "m^2", include_all=True).axes[0]
    lows = [segment[0][1] for collection in ax.collections for segment in collection.get_segments()]
    assert min(lows) >= 0 and ax.get_ylim()[0] == 0
    dots = sum(len(line.get_xdata()) for line in ax.get_lines() if line.get_marker() == ".")
    assert dots == 2 * (12 + 12)  # each experiment once per damage and once in "all"


def test_baseline_figure_hatches_methods_whose_answer_fell():
    results = summary_frame().assign(method="mboa")
    fallen = results.assign(method="none")
    fallen["valid"] = False
    figure = plots.plot_baselines(pd.concat([results, fallen]))
    hatches = [bar.get_hatch() for bar in figure.axes[0].patches]
    # mboa's bars: seed 2 fell in each damage too, so every bar is hatched.
    assert hatches.count("///") == 4


def test_path_figure_draws_every_seed_in_both_panels():
    paths = {
        "modified": [np.c_[np.zeros(5), np.arange(5.0)]] * 3,
        "original": [np.c_[np.arange(5.0), np.arange(5.0)]] * 2,
    }
    figure = plots.plot_paths(paths, "leg-1", 3)
    a, b = figure.axes
    assert a.get_title().startswith("(a) modified") and b.get_title().startswith("(b) original")
    # One line and one end marker per seed, plus the x = 0 reference line.
    assert len(a.get_lines()) == 2 * 3 + 1 and len(b.get_lines()) == 2 * 2 + 1


def test_map_progress_has_three_panels():
    log = pd.DataFrame(
        {
            "evaluations": [256, 512],
            "coverage": [0.01, 0.02],
            "qd_score": [1.0, 2.0],
            "best_fitness": [0.1, 0.2],
        }
    )
    figure = plots.plot_map_progress({"original": log, "modified": log})
    assert len(figure.axes) == 3 and all(len(ax.get_lines()) == 2 for ax in figure.axes)


@pytest.mark.parametrize("metric", ["iterations", "max_forward"])
def test_bar_figures_render_to_png(tmp_path, metric):
    figure = plots.plot_metric_by_damage(summary_frame(), metric, 5, metric)
    figure.savefig(tmp_path / "f.png")
    assert (tmp_path / "f.png").stat().st_size > 10_000
