"""Building a map (ite.qd.map_build): determinism, the log, and `ite build-map`'s refusals."""

import shutil
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from helpers import build_args, cli, quick

from ite.cli import main
from ite.qd import maps
from ite.qd.checkpoint import checkpoint_dir
from ite.qd.map_build import build_map


def test_same_arguments_give_the_same_bytes_whatever_the_threads(short_map, tmp_path):
    out, _ = short_map
    again = tmp_path / "again"
    build_map("original", 300, 4, again, quick(), threads=2, checkpoint_every=64, progress=False)
    assert (again / maps.MAP_FILE).read_bytes() == (out / maps.MAP_FILE).read_bytes()
    other = tmp_path / "other"
    build_map("original", 300, 5, other, quick(), threads=2, progress=False)
    assert (other / maps.MAP_FILE).read_bytes() != (out / maps.MAP_FILE).read_bytes()


def test_log_has_one_row_per_batch_and_matches_the_map(short_map):
    out, frame = short_map
    log = pd.read_csv(out / maps.LOG_FILE)
    assert tuple(log.columns) == maps.LOG_COLUMNS
    assert log["evaluations"].tolist() == [*range(32, 300, 32), 300]
    last = log.iloc[-1]
    assert last["elites"] == len(frame) and last["coverage"] == len(frame) / 15625
    assert last["qd_score"] == pytest.approx(np.sum(frame["fitness"] + 1.0))  # qd_offset -1
    assert last["best_fitness"] == frame["fitness"].max()
    assert np.all(np.diff(log["elites"]) >= 0) and np.all(log["evaluations_per_s"] > 0)
    assert np.all(log["evaluate_s"] <= log["batch_s"])
    assert not checkpoint_dir(out).exists()


# --- refusals that leave everything in place ----------------------------------------------


def test_a_finished_map_is_kept_unless_overwrite_is_given(finished, capsys):
    out, config, before = finished
    assert cli(*build_args(out, "--config", str(config), seed="6")) == 1
    assert "--overwrite" in capsys.readouterr().err
    assert (out / maps.MAP_FILE).read_bytes() == before
    assert cli(*build_args(out, "--config", str(config), "--overwrite", seed="6")) == 0
    assert "map written" in capsys.readouterr().out
    assert maps.load_map(out).attrs["seed"] == 6


def test_foreign_and_unwritable_outputs_are_refused(tmp_path, capsys):
    foreign = tmp_path / "foreign"
    foreign.mkdir()
    (foreign / "notes.txt").write_text("mine")
    assert cli(*build_args(foreign)) == 1
    assert "not a map's (notes.txt)" in capsys.readouterr().err
    assert sorted(p.name for p in foreign.iterdir()) == ["notes.txt"]

    (foreign / "map.csv").write_text("someone else's table\n")
    (foreign / "notes.txt").unlink()
    assert cli(*build_args(foreign, "--overwrite")) == 1
    assert "not an ite map" in capsys.readouterr().err
    assert (foreign / "map.csv").read_text() == "someone else's table\n"

    blocker = tmp_path / "a_file"
    blocker.write_text("")
    assert cli(*build_args(blocker / "sub")) == 1
    assert "cannot write" in capsys.readouterr().err
    assert cli(*build_args(blocker)) == 1
    assert "not a directory" in capsys.readouterr().err
    assert not checkpoint_dir(blocker).exists()


@pytest.mark.parametrize(
    "bad",
    [
        ["--fitness", "fastest"],
        ["--evaluations", "0"],
        ["--evaluations", "-5"],
        ["--threads", "0"],
        ["--checkpoint-every", "0"],
        ["--seed", "-1"],
    ],
)
def test_bad_arguments_exit_with_a_one_line_usage_error(tmp_path, capsys, bad):
    base = dict(zip(build_args(tmp_path / "m")[::2], build_args(tmp_path / "m")[1::2], strict=True))
    base.update({bad[0]: bad[1]})
    with pytest.raises(SystemExit) as exit_info:
        cli(*[x for pair in base.items() for x in pair])
    assert exit_info.value.code == 2
    assert capsys.readouterr().err.count("\n") == 1
    assert not (tmp_path / "m").exists()


def test_library_arguments_are_checked_before_anything_is_written(tmp_path):
    with pytest.raises(maps.MapError, match="unknown fitness"):
        build_map("fastest", 10, 0, tmp_path / "m", progress=False)
    with pytest.raises(maps.MapError, match="evaluations"):
        build_map("original", 0, 0, tmp_path / "m", progress=False)
    with pytest.raises(maps.MapError, match="seed"):
        build_map("original", 10, -1, tmp_path / "m", progress=False)
    assert list(tmp_path.iterdir()) == []


# --- maps of the older format --------------------------------------------------------------------


def format_1_copy(short_map, directory, edit=None):
    """The short map rewritten as format 1 (no path measures) in ``directory``; returns its bytes."""
    out, frame = short_map
    directory.mkdir()
    old = frame.drop(columns=list(maps.MEASURE_COLUMNS))
    if edit is not None:
        edit(old)
    metadata = {k: v for k, v in frame.attrs.items() if k != "checksum"}
    # Format 1 predates the backend setting.
    metadata["simulation"] = {k: v for k, v in metadata["simulation"].items() if k != "backend"}
    data, _ = maps.map_bytes(old, metadata, version=1)
    (directory / maps.MAP_FILE).write_bytes(data)
    (directory / maps.LOG_FILE).write_bytes((out / maps.LOG_FILE).read_bytes())
    return data


def test_an_old_format_map_is_refused_with_the_upgrade_command(short_map, tmp_path):
    old = tmp_path / "old"
    format_1_copy(short_map, old)
    assert maps.map_format(old / maps.MAP_FILE) == 1 and maps.map_format(short_map[0]) == 2
    with pytest.raises(maps.MapError, match=rf"format 1, older than .* run `ite upgrade-map {old}`"):
        maps.load_map(old)


def test_upgrade_map_re_evaluates_to_the_bytes_of_a_fresh_build(short_map, tmp_path, capsys):
    old = tmp_path / "old"
    format_1_copy(short_map, old)
    log_before = (old / maps.LOG_FILE).stat().st_mtime_ns
    assert main(["upgrade-map", str(old), "--threads", "2"]) == 0
    assert "format 1 -> 2" in capsys.readouterr().out
    assert (old / maps.MAP_FILE).read_bytes() == (short_map[0] / maps.MAP_FILE).read_bytes()
    assert (old / maps.LOG_FILE).read_bytes() == (short_map[0] / maps.LOG_FILE).read_bytes()
    assert (old / maps.LOG_FILE).stat().st_mtime_ns >= log_before
    assert main(["upgrade-map", str(old)]) == 0
    assert "already has format 2" in capsys.readouterr().out


def test_upgrade_map_refuses_a_map_it_cannot_reproduce(short_map, tmp_path, capsys):
    def nudge(frame):
        frame.loc[0, "fitness"] += 1e-3

    old = tmp_path / "old"
    data = format_1_copy(short_map, old, nudge)
    assert main(["upgrade-map", str(old)]) == 1
    err = capsys.readouterr().err
    assert "does not reproduce 1 of" in err and "rebuild the map" in err and err.count("\n") == 1
    assert (old / maps.MAP_FILE).read_bytes() == data
    assert main(["upgrade-map", str(tmp_path / "nowhere")]) == 1
    assert "cannot read map file" in capsys.readouterr().err


def test_upgrade_map_accepts_fitness_that_differs_only_in_the_last_bits(short_map, tmp_path):
    # What another CPU's arithmetic does to a stored fitness: 2.3e-12 at most, measured.
    def last_bits(frame):
        frame.loc[0, "fitness"] *= 1.0 + 1e-11

    old = tmp_path / "old"
    format_1_copy(short_map, old, last_bits)
    stored = pd.read_csv(old / maps.MAP_FILE, comment="#").loc[0, "fitness"]
    assert stored != short_map[1].loc[0, "fitness"]
    assert main(["upgrade-map", str(old)]) == 0
    assert maps.load_map(old).loc[0, "fitness"] == stored  # the map keeps its own values


FORMAT_1 = Path(__file__).parents[1] / "data" / "format1-map" / "modified-cm"


def test_a_format_1_map_of_the_old_version_upgrades_in_place_of_a_rebuild(tmp_path, capsys):
    # tests/data/format1-map: the tiny robustness study's modified map in centimetres
    # (map seed 0), written by the version before format 2 (commit e20e9ad).
    from conftest import ROOT, SMOKE, snakemake

    tiny = ROOT / "tests" / "data" / "robustness-tiny.yaml"
    name = "modified-seed0-244f5a4fe5fc69f8"
    target = tmp_path / "results" / "maps" / name
    shutil.copytree(FORMAT_1, target)
    assert maps.map_format(target) == 1
    refused = snakemake(tmp_path, "--configfile", str(SMOKE), str(tiny), "-n", check=False)
    assert (
        refused.returncode != 0 and f"ite upgrade-map results/maps/{name}" in refused.stdout + refused.stderr
    )

    assert main(["upgrade-map", str(target), "--threads", "2"]) == 0
    assert "format 1 -> 2, 339 elites re-evaluated" in capsys.readouterr().out
    upgraded = maps.load_map(target)
    old = pd.read_csv(FORMAT_1 / maps.MAP_FILE, comment="#")
    pd.testing.assert_frame_equal(upgraded[old.columns], old)  # same elites, same numbers
    assert upgraded.attrs["length_unit"] == "cm" and np.all(upgraded["lateral_variance"] >= 0)

    planned = snakemake(tmp_path, "--configfile", str(SMOKE), str(tiny), "-n", check=False)
    assert planned.returncode == 0, planned.stdout[-3000:]
    assert f"output: results/maps/{name}/map.csv" not in planned.stdout  # upgraded, not rebuilt
    # The study's other maps (one is shipped) and the Pareto scenarios' two Pareto maps.
    assert planned.stdout.count("rule build_map:") == 4 + 2
