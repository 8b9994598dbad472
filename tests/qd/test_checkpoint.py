"""Checkpoints (ite.qd.checkpoint): the file, refusals, and a real SIGKILL and resume of `ite build-map`."""

from dataclasses import replace

import numpy as np
import pandas as pd
import pytest
from helpers import build_args, cli, killed_and_resumed, quick, run_fake

from ite.qd import maps
from ite.qd.checkpoint import CHECKPOINT_FILE, checkpoint_dir, read_checkpoint, write_checkpoint
from ite.qd.identity import MapIdentity
from ite.qd.map_build import build_map
from ite.qd.map_elites import MapElites
from ite.settings import MapElitesSettings, Settings


def test_checkpoints_hold_the_state_and_refuse_damage_and_other_runs(tmp_path):
    m = MapElites("original", seed=2, settings=quick())
    run_fake(m, [32, 32, 32])
    identity = MapIdentity.of(quick(evaluations=500), "original", 2)
    path = tmp_path / "checkpoint.npz"
    log = np.arange(3 * len(maps.LOG_COLUMNS), dtype=float).reshape(3, -1)
    write_checkpoint(path, identity, m.state(), log)
    state, log_back = read_checkpoint(path, identity)
    np.testing.assert_array_equal(log_back, log)
    resumed = MapElites("original", seed=2, settings=quick())
    resumed.restore(state)
    assert resumed.evaluations == 96
    np.testing.assert_array_equal(resumed.ask(32), m.ask(32))

    with pytest.raises(maps.MapError, match="another run"):
        read_checkpoint(path, replace(identity, seed=3))
    raw = bytearray(path.read_bytes())
    raw[len(raw) // 2] ^= 0xFF
    path.write_bytes(bytes(raw))
    with pytest.raises(maps.MapError, match="damaged"):
        read_checkpoint(path, identity)


def test_resume_after_sigkill_ends_with_the_same_map(tmp_path):
    reference = tmp_path / "reference"
    build_map("modified", 1200, 9, reference, quick(), threads=1, progress=False)
    out, _, _ = killed_and_resumed(tmp_path, "modified", 1200, 9)
    assert (out / maps.MAP_FILE).read_bytes() == (reference / maps.MAP_FILE).read_bytes()
    log = pd.read_csv(out / maps.LOG_FILE)
    assert log["evaluations"].tolist() == pd.read_csv(reference / maps.LOG_FILE)["evaluations"].tolist()


def test_a_damaged_checkpoint_is_refused_and_the_map_kept(finished, capsys):
    out, config, before = finished
    checkpoint = checkpoint_dir(out)
    checkpoint.mkdir()
    (checkpoint / CHECKPOINT_FILE).write_bytes(b"PK\x03\x04 not a zip")
    assert cli(*build_args(out, "--config", str(config), "--overwrite")) == 1
    err = capsys.readouterr().err
    assert "damaged" in err and err.count("\n") == 1
    assert (out / maps.MAP_FILE).read_bytes() == before


def test_a_checkpoint_of_another_run_is_refused(tmp_path, capsys):
    out = tmp_path / "map"
    checkpoint = checkpoint_dir(out)
    checkpoint.mkdir()
    m = MapElites("original", seed=1, settings=Settings())
    seed_1 = MapIdentity.of(Settings(map_elites=MapElitesSettings(evaluations=300)), "original", 1)
    write_checkpoint(checkpoint / CHECKPOINT_FILE, seed_1, m.state(), [])
    assert cli(*build_args(out, seed="2")) == 1
    assert "another run (seed = 1, not 2)" in capsys.readouterr().err
    assert not out.exists()
