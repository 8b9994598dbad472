"""Maps as data (ite.qd.maps): cells, the map file and its checks, compatibility, ElitesMap."""

from dataclasses import replace

import numpy as np
import pandas as pd
import pytest
from helpers import SHORT, corner_map, quick

from ite.qd import elites, maps
from ite.qd import map_elites as me
from ite.qd.identity import MapIdentity
from ite.qd.map_elites import MapElites
from ite.settings import FitnessSettings, RealityGap, Settings, SimulationSettings
from ite.sim.controller import GRID

# --- cells --------------------------------------------------------------------------------


def test_cell_index_is_the_nearest_centre_raveled_with_leg_1_most_significant():
    rng = np.random.default_rng(0)
    d = rng.integers(0, 501, size=(2000, 6)) / 500
    nearest = np.argmin(np.abs(d[..., None] - maps.CENTRES), axis=-1)
    expected = np.ravel_multi_index(tuple(nearest.T), (5,) * 6)
    np.testing.assert_array_equal(maps.cell_index(d), expected)
    assert maps.cell_index([1, 0, 0, 0, 0, 0]) == 4 * 5**5
    assert maps.cell_index([0, 0, 0, 0, 0, 0.8]) == 3
    np.testing.assert_array_equal(maps.cell_bins(maps.cell_index(d)), nearest)


@pytest.mark.parametrize("samples", [500, 100, 200, 8])
def test_gridarchive_puts_every_descriptor_in_our_cell(samples):
    # 200 and 8 samples give exact ties (d = 0.125, 0.375, ...): both round up.
    d = np.random.default_rng(1).integers(0, samples + 1, size=(3000, 6)) / samples
    archive = me._make_archive(36, -1.0)
    np.testing.assert_array_equal(archive.index_of(d), maps.cell_index(d))
    assert maps.cell_index([0.125, 0.375, 0.625, 0.875, 0.0, 1.0]) == np.ravel_multi_index(
        (1, 2, 3, 4, 0, 4), (5,) * 6
    )


def test_cell_index_rejects_bad_descriptors():
    with pytest.raises(ValueError, match="6 values"):
        maps.cell_index(np.zeros((3, 5)))
    with pytest.raises(ValueError, match=r"\[0, 1\]"):
        maps.cell_index([0, 0, 0, 0, 0, 1.5])


# --- the map file -------------------------------------------------------------------------


def test_map_file_reads_back_exactly_with_its_metadata(short_map):
    out, built = short_map
    frame = maps.load_map(out, quick())
    assert list(frame.columns) == ["cell", *(f"d{i}" for i in range(1, 7)), "fitness"] + [
        "forward_distance",
        "max_forward",
        "lateral_variance",
    ] + [f"p{j}" for j in range(1, 37)]
    # The original fitness is the forward distance: the measures are the map's own.
    assert frame["fitness"].tolist() == frame["forward_distance"].tolist()
    assert (frame["max_forward"] >= frame["forward_distance"]).all() and (
        frame["lateral_variance"] >= 0
    ).all()
    assert frame["cell"].dtype == np.int64 and frame["cell"].is_monotonic_increasing
    pd.testing.assert_frame_equal(frame, built)
    attrs = frame.attrs
    assert attrs == built.attrs
    assert attrs["fitness"] == "original" and attrs["seed"] == 4 and attrs["evaluations"] == 300
    assert attrs["fitness_weights"] == {"w_distance": 0.6, "w_variance": 0.4}
    assert attrs["length_unit"] == "m" and attrs["simulation"]["duration"] == 1.0
    assert attrs["package_version"] and len(attrs["checksum"]) == 64
    assert attrs["elites"] == len(frame) and attrs["best_fitness"] == frame["fitness"].max()
    np.testing.assert_array_equal(frame["cell"], maps.cell_index(frame[[f"d{i}" for i in range(1, 7)]]))
    assert np.all(np.isin(frame[[f"p{j}" for j in range(1, 37)]], GRID))
    plain = pd.read_csv(out / maps.MAP_FILE, comment="#")
    pd.testing.assert_frame_equal(plain, frame.reset_index(drop=True), check_flags=False)


def damaged(src, tmp_path, edit):
    path = tmp_path / "map.csv"
    path.write_bytes(edit((src / maps.MAP_FILE).read_bytes()))
    return path


@pytest.mark.parametrize(
    "edit",
    [
        lambda b: b[:-40],  # truncated
        lambda b: b[:-2] + (b"3" if b[-2:-1] == b"7" else b"7") + b"\n",  # a digit of the last row
        lambda b: b.replace(b'"seed": 4', b'"seed": 5'),  # metadata edited
    ],
    ids=["truncated", "table", "metadata"],
)
def test_damaged_map_is_detected(short_map, tmp_path, edit):
    with pytest.raises(maps.MapError, match="damaged"):
        maps.load_map(damaged(short_map[0], tmp_path, edit))


def test_an_empty_map_keeps_its_columns_and_dtypes(tmp_path):
    m = MapElites("original", seed=0, settings=quick())
    frame = m.to_frame()
    identity = MapIdentity.of(quick(evaluations=1), "original", 0)
    frame.attrs.update({**maps.map_metadata(identity), **m.summary()})
    maps.save_map(frame, tmp_path / "map.csv")
    back = maps.load_map(tmp_path, quick())
    assert back.shape == (0, 47) and back["cell"].dtype == np.int64 and back["fitness"].dtype == float


def test_a_file_that_is_no_map_is_refused(tmp_path):
    (tmp_path / "map.csv").write_text("cell,fitness\n1,2\n")
    with pytest.raises(maps.MapError, match="not an ite map"):
        maps.load_map(tmp_path)
    with pytest.raises(maps.MapError, match="cannot read"):
        maps.load_map(tmp_path / "missing.csv")


# --- compatibility ------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("simulation", "key"),
    [
        (SimulationSettings(duration=2.0), "duration"),
        (SimulationSettings(duration=1.0, timestep=0.005), "timestep"),
        (SimulationSettings(duration=1.0, layout="54"), "layout"),
    ],
)
def test_a_map_of_other_simulation_settings_is_refused(short_map, simulation, key):
    with pytest.raises(maps.MapError, match=f"simulation.{key}"):
        maps.load_map(short_map[0], simulation)
    with pytest.raises(maps.MapError, match=f"simulation.{key}"):
        maps.load_map(short_map[0], Settings(simulation=simulation))


def test_damage_and_reality_gap_are_not_part_of_a_map_but_the_model_is(short_map, monkeypatch):
    maps.load_map(short_map[0], Settings(simulation=SHORT, reality_gap=RealityGap.nominal()))
    monkeypatch.setattr(maps, "model_fingerprint", lambda: "0" * 64)
    with pytest.raises(maps.MapError, match="robot model"):
        maps.load_map(short_map[0], SHORT)
    assert len(maps.load_map(short_map[0])) > 0  # without settings nothing is compared


# --- the map as arrays --------------------------------------------------------------------


def test_elites_map_rejects_bad_arrays() -> None:
    good = corner_map(np.array([0.1, 0.2]))
    with pytest.raises(ValueError, match="no elites"):
        replace(
            good,
            cells=np.zeros(0, int),
            descriptors=np.zeros((0, 6)),
            performance=np.zeros(0),
            params=np.zeros((0, 36)),
        )
    with pytest.raises(ValueError, match="performance"):
        replace(good, performance=np.array([0.1, np.nan]))
    with pytest.raises(ValueError, match=r"\[0, 1\]"):
        replace(good, params=np.full((2, 36), 1.5))
    with pytest.raises(ValueError, match="unknown map fitness"):
        replace(good, fitness="speed")


def test_the_physics_backend_is_part_of_a_maps_identity(short_map):
    # Needs no Warp: the settings alone disagree with what the map records.
    settings = Settings(simulation=replace(SHORT, backend="warp"))
    with pytest.raises(maps.MapError, match=r"simulation\.backend = 'mujoco', not 'warp'"):
        maps.load_map(short_map[0], settings)


def test_load_map_refuses_a_map_that_is_not_the_identity_asked_for(short_map):
    built = quick(evaluations=300)
    identity = MapIdentity.of(built, "original", 4)
    assert maps.load_map(short_map[0], identity=identity).attrs["seed"] == 4
    # An original map serves every unit: the unit is no part of its identity.
    in_cm = replace(built, fitness=FitnessSettings(length_unit="cm"))
    maps.load_map(short_map[0], identity=MapIdentity.of(in_cm, "original", 4))
    other_seed = r"was built as original-seed4-.*not as the map asked for.*seed is 4, not 5"
    with pytest.raises(maps.MapError, match=other_seed):
        maps.load_map(short_map[0], identity=replace(identity, seed=5))
    longer = replace(built, map_elites=replace(built.map_elites, evaluations=600))
    with pytest.raises(maps.MapError, match=r"its map_elites\.evaluations is 300, not 600"):
        maps.load_map(short_map[0], identity=MapIdentity.of(longer, "original", 4))
    with pytest.raises(maps.MapError, match=r"its variant is 'original', not 'modified'"):
        maps.load_map(short_map[0], identity=MapIdentity.of(built, "modified", 4))


def test_an_original_map_is_read_in_the_unit_a_study_asks_for(short_map):
    from ite.settings import FitnessSettings

    out, _ = short_map
    settings = quick()
    metres = elites.load_elites(out, settings)
    centimetres = elites.load_elites(out, settings, FitnessSettings(length_unit="cm"))
    millimetres = elites.load_elites(out, settings, FitnessSettings(w_distance=0.9, length_unit="mm"))
    np.testing.assert_array_equal(centimetres.performance, metres.performance * 100.0)
    np.testing.assert_array_equal(millimetres.performance, metres.performance * 1000.0)
    assert centimetres.fitness_settings.length_unit == "cm" and centimetres.checksum == metres.checksum
    np.testing.assert_array_equal(centimetres.params, metres.params)
    same = elites.load_elites(out, settings, FitnessSettings())
    assert same.performance.tolist() == metres.performance.tolist()


def test_a_modified_map_serves_only_its_own_weights_and_unit(short_map, tmp_path):
    from ite.settings import FitnessSettings

    _, built = short_map
    frame = built.copy()
    frame.attrs = {**built.attrs, "fitness": "modified"}
    maps.save_map(frame, tmp_path / "modified" / maps.MAP_FILE)
    settings = quick()
    assert len(elites.load_elites(tmp_path / "modified", settings, FitnessSettings())) == len(built)
    with pytest.raises(maps.MapError, match="a modified map serves only its own weights and unit"):
        elites.load_elites(tmp_path / "modified", settings, FitnessSettings(length_unit="cm"))
    with pytest.raises(maps.MapError, match="only the original fitness scales"):
        elites.load_elites(tmp_path / "modified", settings).in_unit("cm")
