"""Maps extracted from a Pareto map (ite.qd.extraction): best members, identities, the CLI, shipping."""

import gzip

import numpy as np
import pytest
from helpers import quick

import ite
from ite.cli import main
from ite.qd import maps, pareto, pareto_maps, shipped
from ite.qd.extraction import ExtractionError, extract_map, extracted_identity
from ite.qd.identity import MapIdentity
from ite.qd.map_build import build_map
from ite.settings import FitnessSettings, MapElitesSettings, Settings
from ite.study.design import plan


def hand_pareto(null_performance="empty"):
    """Three cells of members whose elites for each fitness are worked out by hand below."""
    settings = Settings(map_elites=MapElitesSettings(null_performance=null_performance))
    identity = MapIdentity.of(settings, "pareto", 0)
    k = 36
    descriptor = np.zeros((6, 6))
    descriptor[3, 0] = 0.25  # cell 3125
    descriptor[4:, 0] = 0.5  # cell 6250
    # (y_T, max_t y_t, v) per member; cell 0: a, b, c; cell 3125: one member; cell 6250: f, g.
    measures = np.array(
        [
            [1.0, 1.2, 0.01],  # a: the farthest at the end
            [0.5, 2.0, 0.05],  # b: the farthest at some time, at a price in v
            [0.2, 0.8, 0.0],  # c: dead straight
            [-0.1, 0.1, 0.02],  # ends behind its start, was ahead for a while
            [0.5, 1.0, 0.01],  # f
            [0.5, 0.9, 0.0],  # g: ties f on y_T, older
        ]
    )
    frame = pareto.pareto_frame(
        cell=np.array([0, 0, 0, 3125, 6250, 6250]),
        birth=np.array([0, 1, 2, 6, 7, 4]),
        descriptor=descriptor,
        measures=measures,
        params=np.linspace(0, 1, 6)[:, None].repeat(k, axis=1),
    )
    # Sorted by cell, then birth, as the archive keeps them.
    frame = frame.sort_values(["cell", "birth"], kind="stable").reset_index(drop=True)
    frame["member"] = pareto.member_index(frame["cell"].to_numpy())
    frame.attrs.update(pareto_maps.pareto_metadata(identity))
    return frame


def elites(frame):
    """cell -> (y_T, fitness) of each elite."""
    return {
        int(c): (round(y, 9), round(f, 9))
        for c, y, f in frame[["cell", "forward_distance", "fitness"]].values
    }


def test_the_original_fitness_takes_each_cells_farthest_at_the_end_the_oldest_of_equals():
    got = elites(extract_map(hand_pareto(), "original"))
    assert got == {0: (1.0, 1.0), 3125: (-0.1, -0.1), 6250: (0.5, 0.5)}
    # Of f and g (both 0.5 m), g is the older.
    frame = extract_map(hand_pareto(), "original")
    assert frame.loc[frame["cell"] == 6250, "max_forward"].item() == 0.9


@pytest.mark.parametrize(
    ("unit", "cell_0", "cell_6250"),
    [
        # metres, lambda 0.667: a 0.716, b 1.18, c 0.48; f 0.596, g 0.54.
        ("m", (0.5, 1.18), (0.5, 0.596)),
        # 24 per metre, lambda 16: a 14.976, b 17.28, c 11.52; f 14.4 - 2.304 = 12.096, g 12.96.
        (24, (0.5, 17.28), (0.5, 12.96)),
        # mm, lambda 667: a 720 - 4000, b 1200 - 20000, c 480; g 540.
        ("mm", (0.2, 480.0), (0.5, 540.0)),
    ],
)
def test_eq7_takes_each_cells_best_at_its_weight(unit, cell_0, cell_6250):
    got = elites(extract_map(hand_pareto(), "modified", FitnessSettings(length_unit=unit)))
    assert got[0] == cell_0 and got[6250] == cell_6250


def test_the_zero_null_performance_keeps_a_member_out_of_the_maps_of_the_fitness_it_fails():
    # The member of cell 3125 ends behind its start (y_T -0.1) but scores 0.06 - 0.008 on eq 7 in metres.
    assert 3125 not in elites(extract_map(hand_pareto("zero"), "original"))
    assert elites(extract_map(hand_pareto("zero"), "modified"))[3125] == (-0.1, 0.052)


def test_an_extracted_maps_identity_names_its_pareto_map_and_is_never_the_dedicated_one():
    source = pareto_maps.pareto_identity(hand_pareto())
    modified = extracted_identity(source, "modified", FitnessSettings(length_unit="cm"))
    dedicated = MapIdentity.of(Settings(fitness=FitnessSettings(length_unit="cm")), "modified", 0)
    assert modified.source == source.name() and modified.source.startswith("pareto-seed0-")
    assert modified != dedicated and modified.digest != dedicated.digest
    assert replace_source(modified) == dedicated
    frame = extract_map(hand_pareto(), "modified", FitnessSettings(length_unit="cm"))
    assert frame.attrs["source"] == source.name()
    with pytest.raises(maps.MapError, match="its source"):
        maps.check_identity(frame.attrs, dedicated)


def replace_source(identity):
    from dataclasses import replace

    return replace(identity, source=None)


def pareto_study(**keys):
    """A study config of one damage and seed whose maps come from Pareto maps, with ``keys`` on top."""
    base = {"variants": ["original", "modified"], "damages": ["leg-1"], "seeds": 1, "map_seed": 0}
    return {**base, "map_seeds": 1, "maps": {"source": "pareto"}, **keys}


def test_a_fitness_function_of_the_whole_path_cannot_be_extracted_and_a_study_asking_for_it_stops():
    function = FitnessSettings(function="tests/data/heading.py:f", version="1")
    with pytest.raises(ExtractionError, match="cannot serve fitness function"):
        extract_map(hand_pareto(), "modified", function)
    config = pareto_study(fitness={"function": "tests/data/heading.py:f", "version": "1"})
    with pytest.raises(ite.ConfigError, match=r"maps\.source is pareto, but a Pareto map cannot serve"):
        plan(config)


def test_one_pareto_map_per_seed_serves_both_variants_and_every_unit_of_a_study():
    study = plan(
        pareto_study(map_seeds=2, scenarios={"unit-m": {}, "unit-cm": {"fitness": {"length_unit": "cm"}}})
    )
    kinds = sorted(spec.variant for spec in study.maps.values())
    # Two Pareto maps (seeds 0, 1); the original maps are one per seed; eq 7 two units x two seeds.
    assert kinds.count("pareto") == 2 and kinds.count("original") == 2 and kinds.count("modified") == 4
    for spec in study.maps.values():
        if spec.variant != "pareto":
            assert study.maps[spec.source].seed == spec.seed
    assert (
        sorted(study.maps[n].studies for n in study.maps if n.startswith("pareto"))
        == [("unit-m", "unit-cm")] * 2
    )


@pytest.fixture(scope="module")
def tiny(tmp_path_factory):
    """A real Pareto map of 400 evaluations (1 s walks)."""
    folder = tmp_path_factory.mktemp("pareto")
    build_map("pareto", 400, 5, folder / "pareto", quick(), threads=2, progress=False)
    return folder / "pareto"


def test_extract_map_writes_a_map_directory_that_adapts_like_any_map(tiny, tmp_path, capsys):
    out = tmp_path / "cm"
    argv = ["extract-map", str(tiny), "--fitness", "modified", "--length-unit", "cm", "-o", str(out)]
    assert main(argv) == 0
    assert "modified map extracted from pareto-seed5-" in capsys.readouterr().out
    frame = maps.load_map(out)
    assert (out / maps.LOG_FILE).read_bytes() == (tiny / maps.LOG_FILE).read_bytes()
    in_memory = extract_map(tiny, "modified", FitnessSettings(length_unit="cm"))
    assert frame.attrs["checksum"] == in_memory.attrs["checksum"]
    settings = quick()
    loaded = ite.load_elites(out, settings, FitnessSettings(length_unit="cm"))
    assert len(loaded) == len(frame) == frame.attrs["elites"]
    # A second run refuses to overwrite; a map given as the Pareto map is refused naming both kinds.
    assert main(argv) == 1
    assert main(["extract-map", str(out), "--fitness", "original", "-o", str(tmp_path / "o")]) == 1
    err = capsys.readouterr().err
    assert "already holds a map" in err and "not a Pareto map but a map of one fitness" in err
    assert not (tmp_path / "o").exists()


def test_a_shipped_pareto_map_is_verified_and_serves_shipped_map_with_source_pareto(tiny, tmp_path):
    folder = tmp_path / "maps"
    entry = shipped.ship(tiny, folder, built_by="test")
    assert entry.identity.is_pareto
    row = shipped.manifest_table(shipped.read_manifest(folder)).splitlines()[-1]
    assert f"| pareto | 5 | any | any (a front per cell) | {entry.summary['elites']:,} members |" in row
    settings = quick(evaluations=400)
    got = ite.shipped_map("modified", 5, settings, folder=folder, source="pareto", length_unit=24)
    expected = extract_map(tiny, "modified", FitnessSettings(length_unit=24))
    np.testing.assert_array_equal(got.performance, expected["fitness"].to_numpy())
    original = ite.shipped_map("original", 5, settings, folder=folder, source="pareto", length_unit="cm")
    np.testing.assert_allclose(
        original.performance, 100 * extract_map(tiny, "original")["fitness"].to_numpy()
    )
    with pytest.raises(shipped.ShippedMapError, match=r"no map in .* is the Pareto map of seed 6"):
        ite.shipped_map("modified", 6, settings, folder=folder, source="pareto")
    archive = folder / entry.map_archive
    archive.write_bytes(gzip.compress(gzip.decompress(archive.read_bytes()) + b"\n"))
    with pytest.raises(shipped.ShippedMapError, match="damaged"):
        shipped.verify(folder, entry)
