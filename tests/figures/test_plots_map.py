"""Figure 2: a map drawn as a 125 x 125 nested image."""

import io

import numpy as np
import pandas as pd
import pytest
from matplotlib.figure import Figure

from ite.figures.plots import plot_map, plot_maps
from ite.qd import maps
from ite.qd.map_build import build_map
from ite.settings import MapElitesSettings, Settings, SimulationSettings


def synthetic_map(bins: list[tuple[int, ...]], fitness: list[float]) -> pd.DataFrame:
    descriptor = np.array(bins, float) / 4
    params = np.full((len(bins), 36), 0.5)
    frame = maps.map_frame(
        maps.cell_index(descriptor), descriptor, fitness, np.zeros((len(fitness), 3)), params
    )
    frame.attrs.update({"fitness": "original", "length_unit": "m"})
    return frame


def image_of(fig: Figure) -> np.ma.MaskedArray:
    (ax,) = [a for a in fig.axes if a.images]
    return ax.images[0].get_array()


def test_cells_land_where_the_nesting_puts_them_and_empty_cells_stay_blank():
    bins = [(1, 2, 3, 4, 0, 2), (0, 0, 0, 0, 0, 0), (4, 4, 4, 4, 4, 4)]
    fig = plot_map(synthetic_map(bins, [0.7, -0.1, 0.3]))
    image = image_of(fig)
    assert image.shape == (125, 125)
    # Column 25 b1 + 5 b2 + b3, row 25 b4 + 5 b5 + b6.
    assert image[4 * 25 + 0 + 2, 25 + 10 + 3] == 0.7
    assert image[0, 0] == -0.1
    assert image[124, 124] == 0.3
    assert image.mask.sum() == 125 * 125 - 3
    ax = fig.axes[0]
    assert "leg 1" in ax.get_xlabel() and "leg 4" in ax.get_ylabel()
    assert "leg 3" in ax.get_xlabel() and "leg 6" in ax.get_ylabel()
    assert [t.get_text() for t in ax.get_xticklabels()] == ["0", "0.25", "0.5", "0.75", "1"]


def test_figure_2_renders_from_a_small_built_map(tmp_path):
    settings = Settings(
        simulation=SimulationSettings(duration=1.0),
        map_elites=MapElitesSettings(batch_size=32, random_init=40),
    )
    build_map("modified", 96, 0, tmp_path / "m", settings, progress=False)
    frame = maps.load_map(tmp_path / "m")
    fig = plot_map(frame)
    assert isinstance(fig, Figure)
    png = io.BytesIO()
    fig.savefig(png, format="png", dpi=60)
    assert png.getvalue().startswith(b"\x89PNG") and len(png.getvalue()) > 5000
    image = image_of(fig)
    assert int((~image.mask).sum()) == len(frame)
    assert np.nanmax(image.filled(np.nan)) == frame["fitness"].max()
    assert "modified" in fig.axes[0].get_title()


def test_a_table_without_cells_or_fitness_is_refused():
    with pytest.raises(ValueError, match="cell and fitness"):
        plot_map(pd.DataFrame({"cell": [1, 2]}))
    with pytest.raises(ValueError, match="cell indices"):
        plot_map(pd.DataFrame({"cell": [15625], "fitness": [1.0]}))


def test_several_maps_are_drawn_side_by_side_each_with_its_own_scale():
    a = synthetic_map([(0, 0, 0, 0, 0, 0)], [0.5])
    b = synthetic_map([(4, 4, 4, 4, 4, 4), (1, 1, 1, 1, 1, 1)], [0.01, 0.02])
    fig = plot_maps({"original": a, "modified": b})
    panels = [ax for ax in fig.axes if ax.images]
    assert [ax.get_title().split(":")[0] for ax in panels] == ["original", "modified"]
    assert [int((~ax.images[0].get_array().mask).sum()) for ax in panels] == [1, 2]
    assert panels[1].images[0].get_clim() == (0.01, 0.02)
    with pytest.raises(ValueError, match="at least one"):
        plot_maps({})
