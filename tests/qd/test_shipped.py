"""Shipped maps: restored only when whole, of the identity asked for; rebuilt, the same elites."""

import gzip
import hashlib
import json
import re
import runpy
import shutil
import warnings
from dataclasses import replace

import numpy as np
import pandas as pd
import pytest
import yaml
from conftest import ROOT, SMOKE, snakemake
from helpers import quick

from ite.cli import main
from ite.qd import shipped
from ite.qd.identity import MapIdentity
from ite.qd.map_build import REPRODUCE_RTOL, build_map
from ite.qd.maps import MAP_FILE, MEASURE_COLUMNS, MapError, load_map, map_bytes, map_from_bytes
from ite.settings import FitnessSettings, Settings

FOLDER = ROOT / "tests" / "data" / "shipped-maps"
TINY = ROOT / "tests" / "data" / "robustness-tiny.yaml"
#: The configs behind the committed snapshot's robustness study, in their order.
SNAPSHOT_CONFIGS = ("robustness-shared-maps.yaml", "robustness-units.yaml", "robustness-snapshot.yaml")


@pytest.fixture
def folder(tmp_path):
    copy = tmp_path / "shipped"
    shutil.copytree(FOLDER, copy)
    return copy


def only_entry(folder):
    (entry,) = shipped.read_manifest(folder).values()
    return entry


def test_a_small_shipped_map_rebuilds_to_the_same_elites_and_numbers(tmp_path):
    entry = only_entry(FOLDER)
    identity = entry.identity
    settings = Settings(
        simulation=identity.simulation, fitness=identity.fitness_settings(), map_elites=identity.map_elites
    )
    out = tmp_path / "rebuilt"
    build_map(identity.variant, identity.map_elites.evaluations, identity.seed, out, settings, progress=False)
    shipped_bytes = gzip.decompress((FOLDER / entry.map_archive).read_bytes())
    rebuilt, original = load_map(out), map_from_bytes(shipped_bytes, "the shipped map")
    exact = [c for c in original.columns if c not in ("fitness", *MEASURE_COLUMNS)]
    pd.testing.assert_frame_equal(rebuilt[exact], original[exact])  # cells, descriptors, gaits
    for column in ("fitness", *MEASURE_COLUMNS):
        np.testing.assert_allclose(rebuilt[column], original[column], rtol=REPRODUCE_RTOL, atol=0.0)
    if (out / MAP_FILE).read_bytes() != shipped_bytes:
        # Byte for byte on the kind of CPU that built it; elsewhere MuJoCo's last bits differ.
        drift = np.max(np.abs(rebuilt["fitness"] / original["fitness"] - 1.0))
        warnings.warn(f"the rebuilt map differs in the last bits (relative {drift:.1e})", stacklevel=1)
    else:
        assert rebuilt.attrs["checksum"] == entry.map_sha256


def test_restore_writes_the_map_and_its_log(folder, tmp_path):
    entry = only_entry(folder)
    path = shipped.restore(folder, entry, tmp_path / "maps" / "m")
    assert load_map(path).attrs["checksum"] == entry.map_sha256
    assert (path.parent / "log.csv").read_text().startswith("batch,evaluations,")


def test_a_damaged_archive_is_refused_and_nothing_written(folder, tmp_path):
    entry = only_entry(folder)
    archive = folder / entry.map_archive
    data = bytearray(archive.read_bytes())
    data[len(data) // 2] ^= 0xFF
    archive.write_bytes(bytes(data))
    target = tmp_path / "restored"
    with pytest.raises(shipped.ShippedMapError, match=r"archive .* is damaged: its SHA-256 does not match"):
        shipped.restore(folder, entry, target)
    assert not target.exists()


def test_a_damaged_map_inside_a_matching_archive_is_refused_and_named(folder, tmp_path):
    # The archive's SHA-256 was recomputed after its map file was edited: the file's own checksum catches it.
    entry = only_entry(folder)
    text = gzip.decompress((folder / entry.map_archive).read_bytes())
    edited = gzip.compress(text.rstrip(b"\n") + b"1\n", mtime=0)  # one more digit in the last elite
    (folder / entry.map_archive).write_bytes(edited)
    forged = shipped.ShippedMap(
        entry.identity, entry.map_sha256, hashlib.sha256(edited).hexdigest(), entry.log_sha256, entry.summary
    )
    target = tmp_path / "restored"
    with pytest.raises(shipped.ShippedMapError, match=f"map file of shipped map {entry.name} is damaged"):
        shipped.restore(folder, forged, target)
    assert not target.exists()


def test_a_map_file_of_another_identity_is_refused(folder, tmp_path):
    # The manifest says seed 7 (its name and checksums consistent), the file inside is the seed-1 map.
    entry = only_entry(folder)
    other = MapIdentity.from_dict({**entry.identity.as_dict(), "seed": 7})
    for suffix in (shipped.MAP_SUFFIX, shipped.LOG_SUFFIX):
        shutil.copy(folder / (entry.name + suffix), folder / (other.name() + suffix))
    forged = shipped.ShippedMap(
        other, entry.map_sha256, entry.archive_sha256, entry.log_sha256, entry.summary
    )
    shipped.write_manifest(folder, {forged.name: forged})
    with pytest.raises(shipped.ShippedMapError, match=r"was built as original-seed1-.*not as the manifest's"):
        shipped.restore(folder, forged, tmp_path / "restored")
    assert not (tmp_path / "restored").exists()


def test_a_manifest_entry_named_for_another_identity_is_refused(folder):
    manifest = json.loads((folder / shipped.MANIFEST).read_text())
    manifest["maps"][0]["identity"]["seed"] = 3
    (folder / shipped.MANIFEST).write_text(json.dumps(manifest))
    with pytest.raises(shipped.ShippedMapError, match="has the identity of 'original-seed3-"):
        shipped.read_manifest(folder)


def changed(identity: MapIdentity, field: str, value) -> MapIdentity:
    """``identity`` with one field (``seed`` or ``section.key``) set to ``value``."""
    data = identity.as_dict()
    if "." in field:
        section, key = field.split(".")
        data[section] = {**data[section], key: value}
    else:
        data[field] = value
    return MapIdentity.from_dict(data)


def test_another_identity_has_another_name_and_is_not_found():
    entries = shipped.read_manifest(FOLDER)
    entry = only_entry(FOLDER)
    assert shipped.find(entries, entry.identity) == entry
    longer = changed(entry.identity, "simulation.duration", 4.0)
    assert longer.name() != entry.name and shipped.find(entries, longer) is None


@pytest.mark.parametrize(
    ("field", "value"), [("seed", 2), ("simulation.duration", 4.0), ("map_elites.batch_size", 128)]
)
def test_only_the_whole_identity_finds_a_map(field, value):
    # An entry filed under the name asked for (a digest collision, a mapping
    # built by hand) whose identity differs in one field is no match: find()
    # compares the identities, not only the names.
    entry = only_entry(FOLDER)
    asked = changed(entry.identity, field, value)
    assert asked != entry.identity
    assert shipped.find({asked.name(): entry}, asked) is None
    equal = replace(entry, identity=asked)
    assert shipped.find({asked.name(): equal}, asked) is equal


def rewrite_map(folder, entry, edit, record_new_checksum: bool):
    """Edit the map file in ``entry``'s archive, keeping it a valid map file; the new entry and file.

    ``edit(frame, metadata)`` changes them in place; the file's own checksum
    is computed anew, and so is the archive's. The entry records the new
    file's checksum where ``record_new_checksum``, the old one otherwise. The
    manifest is rewritten to hold the new entry.
    """
    raw = gzip.decompress((folder / entry.map_archive).read_bytes())
    frame = map_from_bytes(raw, "the shipped map")
    metadata = {key: value for key, value in frame.attrs.items() if key != "checksum"}
    edit(frame, metadata)
    data, digest = map_bytes(frame, metadata)
    archive = gzip.compress(data, mtime=0)
    (folder / entry.map_archive).write_bytes(archive)
    recorded = digest if record_new_checksum else entry.map_sha256
    forged = replace(entry, map_sha256=recorded, archive_sha256=hashlib.sha256(archive).hexdigest())
    shipped.write_manifest(folder, {forged.name: forged})
    return forged, data


def test_a_valid_map_of_the_right_identity_that_is_not_the_recorded_one_is_refused(folder, tmp_path):
    # Another gait in the first elite: a map file whose checksum, table and
    # identity all check out, in an archive whose checksum is the manifest's,
    # but whose own checksum is not the one the manifest records.
    entry = only_entry(folder)

    def other_gait(frame, metadata):
        frame.loc[0, "p1"] = 1.0 - frame.loc[0, "p1"]

    forged, data = rewrite_map(folder, entry, other_gait, record_new_checksum=False)
    valid = map_from_bytes(data, "the forged map", entry.identity.simulation, entry.identity)
    assert valid.attrs["checksum"] != entry.map_sha256
    assert shipped.read_manifest(folder) == {forged.name: forged}
    target = tmp_path / "restored"
    with pytest.raises(
        shipped.ShippedMapError,
        match=f"shipped map {entry.name}: its map file is not the one the manifest records",
    ):
        shipped.restore(folder, forged, target)
    assert not target.exists()


def test_a_map_built_for_another_robot_model_is_refused_before_anything_is_written(folder, tmp_path):
    # The manifest is consistent throughout (identity, both checksums): only
    # the robot model's fingerprint the map file records is not this model's.
    entry = only_entry(folder)

    def other_model(frame, metadata):
        metadata["model_fingerprint"] = hashlib.sha256(b"another robot").hexdigest()

    forged, data = rewrite_map(folder, entry, other_model, record_new_checksum=True)
    assert (
        map_from_bytes(data, "the forged map", identity=entry.identity).attrs["checksum"] == forged.map_sha256
    )
    reason = f"map of shipped map {entry.name} was built for another robot model"
    target = tmp_path / "restored"
    with pytest.raises(shipped.ShippedMapError, match=reason):
        shipped.restore(folder, forged, target)
    assert not target.exists()
    # The workflow, asked for that very map, refuses it when it starts: no job
    # runs, so not even the map's directory is made under results/maps/.
    work = tmp_path / "work"
    config = tmp_path / "restore.yaml"
    config.write_text(f"shipped_maps: {{restore: true, folder: {folder}}}\n")
    target_file = f"results/maps/{entry.name}/{MAP_FILE}"
    result = snakemake(
        work,
        "--configfile",
        str(SMOKE),
        str(TINY),
        str(config),
        "--cores",
        "1",
        "--",
        target_file,
        check=False,
    )
    said = result.stdout + result.stderr
    assert result.returncode != 0
    assert "was built for another robot model" in said and "shipped_maps.restore: false" in said, said[-3000:]
    assert "Traceback" not in said and not (work / "results").exists()


def test_a_modified_map_of_its_own_weights_and_unit_ships_under_its_own_identity(tmp_path):
    # ship() reads the identity back from the map file's metadata: the eq 7
    # weights and the length unit are part of it, and find it again.
    fitness = FitnessSettings(w_distance=0.8, w_variance=0.2, length_unit="cm")
    settings = replace(quick(evaluations=300), fitness=fitness)
    build_map("modified", 300, 4, tmp_path / "built", settings, progress=False)
    entry = shipped.ship(tmp_path / "built", tmp_path / "shipped")
    identity = MapIdentity.of(settings, "modified", 4)
    assert entry.identity == identity and entry.name == identity.name()
    assert shipped.find(shipped.read_manifest(tmp_path / "shipped"), identity) == entry
    path = shipped.restore(tmp_path / "shipped", entry, tmp_path / "restored")
    assert load_map(path, identity=identity).attrs["checksum"] == entry.map_sha256


def test_shipping_a_map_twice_gives_the_same_bytes(tmp_path):
    entry = only_entry(FOLDER)
    restored = shipped.restore(FOLDER, entry, tmp_path / "map").parent
    shipped.ship(restored, tmp_path / "again", entry.summary["built_by"])
    for name in (entry.map_archive, entry.log_archive, shipped.MANIFEST):
        assert (tmp_path / "again" / name).read_bytes() == (FOLDER / name).read_bytes(), name


def test_ship_map_rewrites_the_folders_table_and_the_committed_one_is_the_manifests(tmp_path, capsys):
    entry = only_entry(FOLDER)
    restored = shipped.restore(FOLDER, entry, tmp_path / "map").parent
    folder = tmp_path / "shipped"
    folder.mkdir()
    (folder / "README.md").write_text(f"# Maps\n\n{shipped.TABLE_START}\nstale\n{shipped.TABLE_END}\nafter\n")
    assert main(["ship-map", str(restored), "--folder", str(folder)]) == 0
    text = (folder / "README.md").read_text()
    assert "stale" not in text and text.startswith("# Maps\n\n") and text.endswith("after\n")
    row = next(line for line in text.splitlines() if line.startswith(f"| `{entry.name}` |"))
    cells = [cell.strip() for cell in row.strip("|").split("|")]
    assert cells[1:5] == [entry.identity.variant, str(entry.identity.seed), "m (any)", "any"]
    assert cells[5] == f"{entry.summary['elites']:,}"
    # The committed maps/ folder's table lists exactly its manifest's maps.
    committed = (ROOT / "maps" / "README.md").read_text()
    block = committed.split(shipped.TABLE_START, 1)[1].split(shipped.TABLE_END, 1)[0]
    assert block.strip() == shipped.manifest_table(shipped.read_manifest(ROOT / "maps")).strip()


def test_a_map_that_is_no_map_cannot_be_shipped(tmp_path):
    (tmp_path / "m").mkdir()
    (tmp_path / "m" / MAP_FILE).write_text("cell,d1\n")
    with pytest.raises(MapError, match="not an ite map file"):
        shipped.ship(tmp_path / "m", tmp_path / "out")
    assert not (tmp_path / "out").exists()


def test_the_workflow_refuses_a_damaged_shipped_map_before_any_job(folder, tmp_path):
    entry = only_entry(folder)
    (folder / entry.log_archive).write_bytes(b"not gzip")
    config = tmp_path / "restore.yaml"
    config.write_text(f"shipped_maps: {{restore: true, folder: {folder}}}\n")
    result = snakemake(tmp_path, "--configfile", str(SMOKE), str(TINY), str(config), "-n", check=False)
    said = result.stdout + result.stderr
    assert result.returncode != 0
    assert "build log" in said and "is damaged" in said and "shipped_maps.restore: false" in said
    assert not (tmp_path / "results").exists()


def test_the_workflow_restores_instead_of_building_only_when_asked(tmp_path):
    on = snakemake(tmp_path, "--configfile", str(SMOKE), str(TINY), "-n", check=False)
    assert on.returncode == 0, on.stderr[-3000:]
    name = only_entry(FOLDER).name
    assert f"results/maps/{name}/map.csv" in on.stdout and on.stdout.count("rule restore_map:") == 1
    # Six maps of one fitness (one of them restored) and the Pareto scenarios' two Pareto maps.
    assert on.stdout.count("rule build_map:") == 5 + 2
    off = tmp_path / "off.yaml"
    off.write_text("shipped_maps: {restore: false}\n")
    built = snakemake(tmp_path, "--configfile", str(SMOKE), str(TINY), str(off), "-n", check=False)
    assert built.stdout.count("rule build_map:") == 6 + 2 and "restore_map" not in built.stdout


@pytest.mark.parametrize(
    ("config", "maps"),
    [("robustness.yaml", 65), ("robustness-quick.yaml", 33), ("robustness-shared-maps.yaml", 4)],
)
def test_the_robustness_configs_plan_each_distinct_map_once(tmp_path, config, maps):
    # Original maps serve every length unit: 10 original maps (seeds 0-9), 10 modified maps in
    # metres and at s = 24, and 5 at each other point of eq 7 (dm, cm, mm, s = 3.16 and 31.6,
    # weights 0.8 / 0.2, no penalty).
    path = str(ROOT / "config" / config)
    planned = snakemake(tmp_path, "--configfile", path, "-n", check=False)
    assert planned.returncode == 0, planned.stdout[-3000:]
    restored = planned.stdout.count("rule restore_map:")
    assert planned.stdout.count("rule build_map:") + restored == maps
    if config == "robustness.yaml":  # every dedicated map the project ships belongs to the whole study
        # (the Pareto maps belong to config/robustness-pareto.yaml).
        dedicated = [e for e in shipped.read_manifest(ROOT / "maps").values() if not e.identity.is_pareto]
        assert restored == len(dedicated)
        # The throughput benchmark projects the study's build time from the same count.
        assert runpy.run_path(str(ROOT / "benchmarks" / "throughput.py"))["ROBUSTNESS_MAPS"] == maps
    off = tmp_path / "off.yaml"
    off.write_text("shipped_maps: {restore: false}\n")
    built = snakemake(tmp_path, "--configfile", path, str(off), "-n", check=False)
    assert built.stdout.count("rule build_map:") == maps and "restore_map" not in built.stdout


def test_the_snapshot_config_needs_no_map_beyond_the_shipped_ones(tmp_path):
    layered = [str(ROOT / "config" / name) for name in SNAPSHOT_CONFIGS]
    planned = snakemake(tmp_path, "--configfile", *layered, "-n", check=False)
    assert planned.returncode == 0, planned.stdout[-3000:]
    assert "rule build_map:" not in planned.stdout
    # One modified map per reading of eq 7 (length unit and weights) and map
    # seed; the original maps, stored in metres, serve every reading.
    layers = [yaml.safe_load((ROOT / "config" / name).read_text()) for name in SNAPSHOT_CONFIGS]
    map_seeds = next(layer["map_seeds"] for layer in reversed(layers) if "map_seeds" in layer)
    scenarios: dict = {}
    for layer in layers:
        for name, override in (layer.get("scenarios") or {}).items():
            scenarios[name] = {**scenarios.get(name, {}), **(override or {})}
    readings: dict = {}
    original_seeds: set[int] = set()
    for override in scenarios.values():
        count = override.get("map_seeds", map_seeds)
        original_seeds |= set(range(count))
        if "placebo" in override:
            # A placebo's second arm adapts original maps of its own seeds, no modified map.
            first = override["placebo"]["map_seed"]
            original_seeds |= set(range(first, first + count))
            continue
        fitness = override.get("fitness", {})
        reading = (fitness.get("length_unit", "m"), fitness.get("w_distance"), fitness.get("w_variance"))
        readings[reading] = max(readings.get(reading, 0), count)
    assert planned.stdout.count("rule restore_map:") == len(original_seeds) + sum(readings.values())


def test_a_map_built_with_another_mujoco_is_refused(folder, tmp_path):
    entry = only_entry(folder)
    other = shipped.ShippedMap(
        entry.identity,
        entry.map_sha256,
        entry.archive_sha256,
        entry.log_sha256,
        {**entry.summary, "mujoco": "4.1.0"},
    )
    with pytest.raises(
        shipped.ShippedMapError, match=r"built with MuJoCo 4\.1\.0, and this is MuJoCo 4\.0\.1"
    ):
        shipped.restore(folder, other, tmp_path / "restored")
    assert not (tmp_path / "restored").exists()


def test_a_shipped_map_is_found_by_what_it_is_and_read_from_its_archive():
    import ite
    from ite.qd.elites import load_elites
    from ite.qd.identity import MapIdentity
    from ite.settings import Settings

    entries = shipped.read_manifest(ROOT / "maps")
    elites = ite.shipped_map("modified", 0, folder=ROOT / "maps")
    entry = shipped.find(entries, MapIdentity.of(Settings(), "modified", 0))
    # The same map load_elites reads straight from the .map.csv.gz archive.
    direct = load_elites(ROOT / "maps" / entry.map_archive, Settings())
    assert (
        elites.checksum == direct.checksum == entry.map_sha256
        and len(elites.cells) == entry.summary["elites"]
    )
    # An original map, stored in metres, read in the unit asked for: its performance scaled.
    metres = ite.shipped_map("original", 1, folder=ROOT / "maps")
    centimetres = ite.shipped_map("original", 1, folder=ROOT / "maps", length_unit="cm")
    np.testing.assert_allclose(centimetres.performance, 100 * metres.performance)
    assert (
        ite.shipped_map("modified", 2, folder=ROOT / "maps", length_unit=31.6).fitness_settings.length_unit
        == 31.6
    )


def test_a_map_that_is_not_shipped_names_the_nearest_identities():
    import ite

    with pytest.raises(shipped.ShippedMapError) as error:
        ite.shipped_map("modified", 0, folder=ROOT / "maps", length_unit=5)
    message = str(error.value)
    assert "no map in" in message and "modified map of seed 0" in message
    nearest = message.split("the nearest: ")[1].split("; ")
    assert len(nearest) == 3 and all("fitness.length_unit" in words for words in nearest)
    with pytest.raises(
        shipped.ShippedMapError, match="the fitness keywords are function, length_unit, params"
    ):
        ite.shipped_map("modified", 0, folder=ROOT / "maps", unit="cm")
    # A map of a user's fitness function is looked up by it too: none is shipped, the nearest named.
    with pytest.raises(shipped.ShippedMapError, match=r"the nearest: .*fitness\.function None"):
        ite.shipped_map(
            "modified",
            0,
            folder=ROOT / "maps",
            function="docs/examples/heading.py:heading_penalty",
            version="1",
        )


def test_a_damaged_archive_read_directly_is_refused_naming_it(tmp_path):
    from ite.qd.maps import MapError, load_map

    bad = tmp_path / "x.map.csv.gz"
    bad.write_bytes(b"not gzip")
    with pytest.raises(MapError, match=f"map archive {re.escape(str(bad))} is damaged"):
        load_map(bad)


def test_the_shipped_command_lists_the_maps_a_filter_leaves(capsys):
    from ite.cli import main

    assert main(["shipped", "--folder", str(ROOT / "maps"), "--variant", "modified", "--map-seed", "0"]) == 0
    out = capsys.readouterr().out
    rows = [line for line in out.splitlines() if line.startswith("| `")]
    entries = shipped.read_manifest(ROOT / "maps")
    expected = [n for n, e in entries.items() if e.identity.variant == "modified" and e.identity.seed == 0]
    assert sorted(row.split("`")[1] for row in rows) == sorted(expected)
    assert f"{len(expected)} of {len(entries)} shipped maps" in out
    # A unit: the modified maps of that unit, every original map and every Pareto map, which serve any unit.
    assert main(["shipped", "--folder", str(ROOT / "maps"), "--length-unit", "dm"]) == 0
    rows = [line for line in capsys.readouterr().out.splitlines() if line.startswith("| `")]
    units = {row.split("`")[1]: row.split("|")[4].strip() for row in rows}
    paretos = {name for name, e in entries.items() if e.identity.is_pareto}
    originals = {name for name, e in entries.items() if e.identity.variant == "original"}
    assert {name for name, unit in units.items() if unit == "any"} == paretos
    assert {name for name, unit in units.items() if unit == "m (any)"} == originals
    assert set(units.values()) <= {"dm", "m (any)", "any"} and "dm" in units.values()
    assert main(["shipped", "--folder", str(ROOT / "maps"), "--map-seed", "99"]) == 1
    assert "no map of" in capsys.readouterr().err


def test_the_pareto_config_needs_five_pareto_maps_and_names_them_until_they_are_shipped(tmp_path):
    layered = [str(ROOT / "config" / name) for name in (*SNAPSHOT_CONFIGS, "robustness-pareto.yaml")]
    scenarios = yaml.safe_load((ROOT / "config" / "robustness-pareto.yaml").read_text())["scenarios"]
    # The twins of the sweep's nine points and the curve's 21 lambdas, every one from Pareto maps.
    assert len(scenarios) == 30 and all(s["maps"] == {"source": "pareto"} for s in scenarios.values())
    lambdas = [name.removeprefix("pareto-lambda-") for name in scenarios if name.startswith("pareto-lambda-")]
    assert lambdas[0] == "0.100" and lambdas[-1] == "1000" and len(lambdas) == 21
    shipped_paretos = {
        e.identity.seed for e in shipped.read_manifest(ROOT / "maps").values() if e.identity.is_pareto
    }
    planned = snakemake(tmp_path, "--configfile", *layered, "-n", check=False)
    lacking = [seed for seed in range(5) if seed not in shipped_paretos]
    if lacking:
        # With shipped_maps.build false the run stops before any job, naming each Pareto map it lacks.
        assert planned.returncode != 0
        assert f"paper-pareto (map seeds 0-4) lacks {', '.join(f'pareto seed {s}' for s in lacking)}" in (
            planned.stdout + planned.stderr
        )
    else:
        assert planned.returncode == 0, planned.stdout[-3000:]
        assert "rule build_map:" not in planned.stdout
