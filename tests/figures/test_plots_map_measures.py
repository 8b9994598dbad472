"""Figure S3 on the shipped maps: each kind's lateral variance drawn as a density per decade,
its hump where its elites are, its median line on the hump."""

import dataclasses

import numpy as np
import pandas as pd
import pytest
from conftest import ROOT

from ite.figures.plots_robustness import plot_map_measures
from ite.qd import shipped
from ite.qd.identity import MapIdentity
from ite.qd.maps import load_map
from ite.settings import FitnessSettings, Settings

SHIPPED = ROOT / "maps"


def shipped_map(tmp_path, variant: str, seed: int = 0, unit: str = "m") -> pd.DataFrame:
    """A paper-scale map the project ships, restored as the workflow restores it."""
    settings = dataclasses.replace(Settings(), fitness=FitnessSettings(length_unit=unit))
    identity = MapIdentity.of(settings, variant, seed)
    entry = shipped.find(shipped.read_manifest(SHIPPED), identity)
    assert entry is not None, f"no shipped {variant} map of seed {seed} in {unit}"
    return load_map(shipped.restore(SHIPPED, entry, tmp_path / entry.name))


def lateral_series(ax):
    """Each series of a lateral-variance panel: (colour, densities, edges, median)."""
    medians = {line.get_color(): line.get_xdata()[0] for line in ax.lines}
    series = []
    for step in ax.patches:
        values, edges, _ = step.get_data()
        colour = next(c for c in medians if np.allclose(step.get_edgecolor()[:3], _rgb(c)))
        series.append((colour, np.asarray(values), np.asarray(edges), medians[colour]))
    return series


def _rgb(colour):
    from matplotlib.colors import to_rgb

    return to_rgb(colour)


def density_at(values, edges, x):
    return values[np.searchsorted(edges, x, side="right") - 1]


@pytest.fixture(scope="module")
def metre_maps(tmp_path_factory):
    folder = tmp_path_factory.mktemp("maps")
    return [shipped_map(folder, "original"), shipped_map(folder, "modified")]


def test_each_median_line_of_figure_s3_falls_on_its_hump(metre_maps):
    figure = plot_map_measures(metre_maps)
    top = figure.axes[0]
    assert top.get_xscale() == "log" and "per decade" in top.get_ylabel()
    series = lateral_series(top)
    assert len(series) == 2
    for colour, values, edges, median in series:
        # A density per decade: the steps' area over log10 of the variance is 1.
        assert np.sum(values * np.diff(np.log10(edges))) == pytest.approx(1.0)
        # The median sits on the hump, not in its tail: the density there is
        # most of the hump's height, and the hump's top within half a decade.
        assert density_at(values, edges, median) >= 0.6 * values.max(), colour
        mode = np.sqrt(edges[:-1] * edges[1:])[np.argmax(values)]
        assert abs(np.log10(mode / median)) < 0.5, colour


def test_figure_s3_puts_each_hump_at_its_elites_on_the_shipped_map(metre_maps):
    # The reading of original-seed0: most elites near 1e-3 m^2, nearly half above it.
    original = metre_maps[0]
    lateral = original["lateral_variance"].to_numpy(float)
    assert 0.3 < np.mean(lateral > 1e-3) < 0.6
    figure = plot_map_measures([original])
    ((_, values, edges, _),) = lateral_series(figure.axes[0])
    above = edges[:-1] >= 1e-3
    # The drawn area above 1e-3 is the share of elites there.
    drawn = np.sum(values[above] * np.diff(np.log10(edges))[above])
    assert drawn == pytest.approx(np.mean(lateral >= edges[np.argmax(above)]), abs=1e-9)
    assert 1e-4 < np.sqrt(edges[:-1] * edges[1:])[np.argmax(values)] < 1e-2


def test_figure_s3_draws_kinds_a_decade_apart_a_decade_apart():
    rng = np.random.default_rng(3)
    frames = []
    for variant, unit, centre in (("original", "m", -3.0), ("modified", "cm", -4.0)):
        frame = pd.DataFrame(
            {
                "lateral_variance": 10 ** rng.normal(centre, 0.7, 4000),
                "max_forward": rng.uniform(0.0, 0.6, 4000),
            }
        )
        frame.attrs.update(
            fitness=variant, length_unit=unit, fitness_weights={"w_distance": 0.6, "w_variance": 0.4}
        )
        frames.append(frame)
    figure = plot_map_measures(frames)
    top = figure.axes[0]  # one row, cm, the original map in it too
    assert top.get_title(loc="left") == "eq 7 at cm (lambda 66.7)"
    modes = {}
    for colour, values, edges, median in lateral_series(top):
        modes[colour] = np.log10(np.sqrt(edges[:-1] * edges[1:])[np.argmax(values)])
        assert density_at(values, edges, median) >= 0.8 * values.max()
    assert sorted(modes.values()) == pytest.approx([-4.0, -3.0], abs=0.3)


def test_figure_s3_orders_its_rows_by_units_per_metre_and_names_each_point_one_way():
    rng = np.random.default_rng(4)
    frames = []
    for variant, unit in (("original", "m"), ("modified", "cm"), ("modified", 31.6), ("modified", 3.16)):
        frame = pd.DataFrame(
            {"lateral_variance": 10 ** rng.normal(-3.0, 0.5, 200), "max_forward": rng.uniform(0.0, 0.6, 200)}
        )
        frame.attrs.update(
            fitness=variant, length_unit=unit, fitness_weights={"w_distance": 0.6, "w_variance": 0.4}
        )
        frames.append(frame)
    figure = plot_map_measures(frames)
    titles = [ax.get_title(loc="left") for ax in figure.axes[0::2]]
    assert titles == [
        "eq 7 at 1/3.16 m (lambda 2.11)",
        "eq 7 at 1/31.6 m (lambda 21.1)",
        "eq 7 at cm (lambda 66.7)",
    ]
