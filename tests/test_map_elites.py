"""MAP-Elites: cells, insertion rules, the loop's phases, variation, determinism,
map files, checkpoints (a real SIGKILL and resume) and `ite build-map`'s bad input."""

import os
import signal
import subprocess
import sys
import time

import numpy as np
import pandas as pd
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ite import map_elites as me
from ite.cli import main
from ite.controller import GRID, random_gaits, tripod
from ite.settings import MapElitesSettings, RealityGap, Settings, SimulationSettings
from ite.simulation import VALID, Evaluation, make_evaluator

# 1 s walks (100 samples: never a rounding tie) keep every build here short;
# the rules under test do not depend on the duration.
SHORT = SimulationSettings(duration=1.0)


def quick(**map_elites) -> Settings:
    options = {"batch_size": 32, "random_init": 40, **map_elites}
    return Settings(simulation=SHORT, map_elites=MapElitesSettings(**options))


def fake_evaluation(descriptor, fitness, valid=None, samples: int = 100) -> Evaluation:
    """An Evaluation whose descriptor and original fitness (y at the end) are the given ones."""
    descriptor = np.atleast_2d(descriptor)
    n = len(descriptor)
    touching = np.rint(descriptor * samples).astype(int)
    contacts = np.arange(samples)[None, :, None] < touching[:, None, :]
    path = np.zeros((n, samples, 2))
    path[:, -1, 1] = fitness
    status = np.full(n, VALID, np.int8) if valid is None else np.where(valid, VALID, 1).astype(np.int8)
    return Evaluation(path=path, contacts=contacts, status=status)


def cli(*argv: str) -> int:
    return main(["build-map", *argv])


# --- cells --------------------------------------------------------------------------------


def test_cell_index_is_the_nearest_centre_raveled_with_leg_1_most_significant():
    rng = np.random.default_rng(0)
    d = rng.integers(0, 501, size=(2000, 6)) / 500
    nearest = np.argmin(np.abs(d[..., None] - me.CENTRES), axis=-1)
    expected = np.ravel_multi_index(tuple(nearest.T), (5,) * 6)
    np.testing.assert_array_equal(me.cell_index(d), expected)
    assert me.cell_index([1, 0, 0, 0, 0, 0]) == 4 * 5**5
    assert me.cell_index([0, 0, 0, 0, 0, 0.8]) == 3
    np.testing.assert_array_equal(me.cell_bins(me.cell_index(d)), nearest)


@pytest.mark.parametrize("samples", [500, 100, 200, 8])
def test_gridarchive_puts_every_descriptor_in_our_cell(samples):
    # 200 and 8 samples give exact ties (d = 0.125, 0.375, ...): both round up.
    d = np.random.default_rng(1).integers(0, samples + 1, size=(3000, 6)) / samples
    archive = me._make_archive(36, -1.0)
    np.testing.assert_array_equal(archive.index_of(d), me.cell_index(d))
    assert me.cell_index([0.125, 0.375, 0.625, 0.875, 0.0, 1.0]) == np.ravel_multi_index(
        (1, 2, 3, 4, 0, 4), (5,) * 6
    )


def test_cell_index_rejects_bad_descriptors():
    with pytest.raises(ValueError, match="6 values"):
        me.cell_index(np.zeros((3, 5)))
    with pytest.raises(ValueError, match=r"\[0, 1\]"):
        me.cell_index([0, 0, 0, 0, 0, 1.5])


# --- insertion rules -------------------------------------------------------------------------


def gaits(n: int, seed: int = 0) -> np.ndarray:
    return random_gaits(np.random.default_rng(seed), n)


def only_elite(archive_owner: me.MapElites) -> tuple[np.ndarray, float]:
    elites = archive_owner.elites()
    assert len(elites["cell"]) == 1
    return elites["params"][0], float(elites["fitness"][0])


def test_insertion_empty_cell_better_worse_equal_and_invalid():
    m = me.MapElites("original", seed=0, settings=quick())
    d = np.full(6, 0.5)
    a, b, c, e, bad = gaits(5)
    assert m.insert(a[None], [0.2], d[None], [True]).tolist() == [2]  # empty cell: taken
    assert m.insert(b[None], [0.3], d[None], [True]).tolist() == [1]  # better: replaces
    np.testing.assert_array_equal(only_elite(m)[0], b)
    assert m.insert(c[None], [0.1], d[None], [True]).tolist() == [0]  # worse: rejected
    assert m.insert(e[None], [0.3], d[None], [True]).tolist() == [0]  # equal: the occupant stays
    np.testing.assert_array_equal(only_elite(m)[0], b)
    assert m.insert(bad[None], [9.0], d[None], [False]).tolist() == [-1]  # invalid: never enters
    assert m.insert(bad[None], [9.0], np.zeros((1, 6)), [False]).tolist() == [-1]  # not even an empty cell
    assert m.insert(bad[None], [np.nan], np.zeros((1, 6)), [True]).tolist() == [-1]
    assert only_elite(m) == (pytest.approx(b), 0.3)
    assert m.summary()["elites"] == 1


def test_a_batch_inserts_as_if_one_at_a_time_in_order():
    m = me.MapElites("original", seed=0, settings=quick())
    params = gaits(4)
    d = np.tile(np.full(6, 0.25), (4, 1))
    m.insert(params, [0.1, 0.4, 0.4, 0.2], d, np.ones(4, bool))
    best, fitness = only_elite(m)
    np.testing.assert_array_equal(best, params[1])  # the best; the first of two equals
    assert fitness == 0.4


def test_null_performance_zero_keeps_non_positive_fitness_out():
    d = np.vstack([np.zeros(6), np.ones(6), np.full(6, 0.5)])
    for reading, expected in (("empty", [2, 2, 2]), ("zero", [-1, -1, 2])):
        m = me.MapElites("original", seed=0, settings=quick(null_performance=reading))
        assert m.insert(gaits(3), [-0.1, 0.0, 0.1], d, np.ones(3, bool)).tolist() == expected


def test_tell_uses_validity_descriptor_and_the_named_fitness():
    m = me.MapElites("original", seed=0, settings=quick(random_init=2))
    params = m.ask(3)
    d = np.array([[0.0] * 6, [0.5] * 6, [1.0] * 6])
    status = m.tell(fake_evaluation(d, [0.3, -0.2, 0.5], valid=[True, True, False]))
    assert status.tolist() == [2, 2, -1] and m.evaluations == 3
    elites = m.elites()
    np.testing.assert_array_equal(elites["cell"], me.cell_index(d[:2]))
    np.testing.assert_array_equal(elites["params"], params[:2])
    np.testing.assert_array_equal(elites["fitness"], [0.3, -0.2])


# --- the loop's phases ---------------------------------------------------------------------


def hamming_to_nearest(params: np.ndarray, elites: np.ndarray) -> np.ndarray:
    return np.min(np.sum(params[:, None, :] != elites[None, :, :], axis=-1), axis=1)


def run_fake(m: me.MapElites, batches: list[int], seed: int = 5):
    """Ask and tell with made-up results; returns each batch's params, origins and elites before it."""
    rng = np.random.default_rng(seed)
    record = []
    for n in batches:
        before = m.elites()["params"].copy()
        params = m.ask(n)
        record.append((params, m.last_origins, before))
        m.tell(fake_evaluation(rng.integers(0, 101, (n, 6)) / 100, rng.normal(size=n)))
    return record


def test_tripod_first_then_exactly_random_init_random_controllers_then_mutants():
    random_init = 50
    m = me.MapElites("original", seed=3, settings=quick(random_init=random_init))
    record = run_fake(m, [7] * 12)
    params = np.vstack([r[0] for r in record])
    origins = np.concatenate([r[1] for r in record])
    np.testing.assert_array_equal(params[0], tripod())
    assert origins[0] == me.TRIPOD
    assert np.all(origins[1 : 1 + random_init] == me.RANDOM)
    assert np.all(origins[1 + random_init :] == me.MUTANT)
    # The labels match the content: a mutant is one parameter away from an
    # elite of the archive it was drawn from; a random controller is not.
    for batch_params, batch_origins, elites in record[1:]:
        distance = hamming_to_nearest(batch_params, elites)
        assert np.all(distance[batch_origins == me.MUTANT] == 1)
        assert np.all(distance[batch_origins == me.RANDOM] > 1)
    np.testing.assert_array_equal(me.batch_origins(0, 3, 0), [me.TRIPOD, me.MUTANT, me.MUTANT])


def test_mutants_wait_for_an_elite():
    m = me.MapElites("original", seed=0, settings=quick(random_init=0))
    m.ask(4)
    m.tell(fake_evaluation(np.zeros((4, 6)), np.zeros(4), valid=np.zeros(4, bool)))
    m.ask(3)
    assert np.all(m.last_origins == me.RANDOM)  # empty archive: random instead of mutants


def test_the_first_evaluation_of_a_real_map_is_the_tripod():
    m = me.MapElites("original", seed=0, settings=quick())
    params = m.ask(1)
    np.testing.assert_array_equal(params[0], tripod())
    with make_evaluator(settings=SHORT) as evaluator:
        result = evaluator.evaluate(params)
    assert result.valid[0]
    m.tell(result)
    elite, fitness = only_elite(m)
    np.testing.assert_array_equal(elite, tripod())
    assert fitness == result.forward_distance[0]


def test_ask_and_tell_must_alternate():
    m = me.MapElites("original", seed=0, settings=quick())
    with pytest.raises(RuntimeError, match="without ask"):
        m.tell(fake_evaluation(np.zeros((1, 6)), [0.0]))
    m.ask(2)
    with pytest.raises(RuntimeError, match="twice"):
        m.ask(2)
    with pytest.raises(ValueError, match="asked for 2"):
        m.tell(fake_evaluation(np.zeros((3, 6)), np.zeros(3)))


# --- variation -------------------------------------------------------------------------------


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), n=st.integers(1, 50))
def test_mutation_changes_exactly_one_parameter_and_stays_on_the_grid(seed, n):
    rng = np.random.default_rng(seed)
    parents = random_gaits(rng, n)
    children = me.mutate(rng, parents)
    changed = children != parents
    assert np.all(changed.sum(axis=1) == 1)
    assert np.all(np.isin(children, GRID))


def test_mutation_is_uniform_over_parameters_and_other_values():
    rng = np.random.default_rng(7)
    parents = np.tile(GRID[np.arange(36) % 21], (42_000, 1))
    children = me.mutate(rng, parents)
    rows, gene = np.nonzero(children != parents)
    per_gene = np.bincount(gene, minlength=36)
    assert per_gene.min() > 0.85 * len(rows) / 36 and per_gene.max() < 1.15 * len(rows) / 36
    # Parameter 1 starts at grid value 0: its new values cover the 20 others evenly.
    values = np.rint(children[rows[gene == 0], 0] / 0.05).astype(int)
    counts = np.bincount(values, minlength=21)
    assert counts[0] == 0 and counts[1:].min() > 0.6 * counts[1:].mean()


# --- determinism and the map file ---------------------------------------------------------


@pytest.fixture(scope="module")
def small_map(tmp_path_factory):
    out = tmp_path_factory.mktemp("maps") / "original"
    frame = me.build_map("original", 300, 4, out, quick(), threads=1, progress=False)
    return out, frame


def test_same_arguments_give_the_same_bytes_whatever_the_threads(small_map, tmp_path):
    out, _ = small_map
    again = tmp_path / "again"
    me.build_map("original", 300, 4, again, quick(), threads=2, checkpoint_every=64, progress=False)
    assert (again / me.MAP_FILE).read_bytes() == (out / me.MAP_FILE).read_bytes()
    other = tmp_path / "other"
    me.build_map("original", 300, 5, other, quick(), threads=2, progress=False)
    assert (other / me.MAP_FILE).read_bytes() != (out / me.MAP_FILE).read_bytes()


def test_map_file_reads_back_exactly_with_its_metadata(small_map):
    out, built = small_map
    frame = me.load_map(out, quick())
    assert list(frame.columns) == ["cell", *(f"d{i}" for i in range(1, 7)), "fitness"] + [
        f"p{j}" for j in range(1, 37)
    ]
    assert frame["cell"].dtype == np.int64 and frame["cell"].is_monotonic_increasing
    pd.testing.assert_frame_equal(frame, built)
    attrs = frame.attrs
    assert attrs == built.attrs
    assert attrs["fitness"] == "original" and attrs["seed"] == 4 and attrs["evaluations"] == 300
    assert attrs["fitness_weights"] == {"w_distance": 0.6, "w_variance": 0.4}
    assert attrs["length_unit"] == "m" and attrs["simulation"]["duration"] == 1.0
    assert attrs["package_version"] and len(attrs["checksum"]) == 64
    assert attrs["elites"] == len(frame) and attrs["best_fitness"] == frame["fitness"].max()
    np.testing.assert_array_equal(frame["cell"], me.cell_index(frame[[f"d{i}" for i in range(1, 7)]]))
    assert np.all(np.isin(frame[[f"p{j}" for j in range(1, 37)]], GRID))
    plain = pd.read_csv(out / me.MAP_FILE, comment="#")
    pd.testing.assert_frame_equal(plain, frame.reset_index(drop=True), check_flags=False)


def test_log_has_one_row_per_batch_and_matches_the_map(small_map):
    out, frame = small_map
    log = pd.read_csv(out / me.LOG_FILE)
    assert tuple(log.columns) == me.LOG_COLUMNS
    assert log["evaluations"].tolist() == [*range(32, 300, 32), 300]
    last = log.iloc[-1]
    assert last["elites"] == len(frame) and last["coverage"] == len(frame) / 15625
    assert last["qd_score"] == pytest.approx(np.sum(frame["fitness"] + 1.0))  # qd_offset -1
    assert last["best_fitness"] == frame["fitness"].max()
    assert np.all(np.diff(log["elites"]) >= 0) and np.all(log["evaluations_per_s"] > 0)
    assert np.all(log["evaluate_s"] <= log["batch_s"])
    assert not me.checkpoint_dir(out).exists()


def damaged(src, tmp_path, edit):
    path = tmp_path / "map.csv"
    path.write_bytes(edit((src / me.MAP_FILE).read_bytes()))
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
def test_damaged_map_is_detected(small_map, tmp_path, edit):
    with pytest.raises(me.MapError, match="damaged"):
        me.load_map(damaged(small_map[0], tmp_path, edit))


def test_an_empty_map_keeps_its_columns_and_dtypes(tmp_path):
    m = me.MapElites("original", seed=0, settings=quick())
    frame = m.to_frame()
    frame.attrs.update({**me.map_metadata("original", 1, 0, quick()), **m.summary()})
    me.save_map(frame, tmp_path / "map.csv")
    back = me.load_map(tmp_path, quick())
    assert back.shape == (0, 44) and back["cell"].dtype == np.int64 and back["fitness"].dtype == float


def test_a_file_that_is_no_map_is_refused(tmp_path):
    (tmp_path / "map.csv").write_text("cell,fitness\n1,2\n")
    with pytest.raises(me.MapError, match="not an ite map"):
        me.load_map(tmp_path)
    with pytest.raises(me.MapError, match="cannot read"):
        me.load_map(tmp_path / "missing.csv")


@pytest.mark.parametrize(
    ("simulation", "key"),
    [
        (SimulationSettings(duration=2.0), "duration"),
        (SimulationSettings(duration=1.0, timestep=0.005), "timestep"),
        (SimulationSettings(duration=1.0, layout="54"), "layout"),
    ],
)
def test_a_map_of_other_simulation_settings_is_refused(small_map, simulation, key):
    with pytest.raises(me.MapError, match=f"simulation.{key}"):
        me.load_map(small_map[0], simulation)
    with pytest.raises(me.MapError, match=f"simulation.{key}"):
        me.load_map(small_map[0], Settings(simulation=simulation))


def test_damage_and_reality_gap_are_not_part_of_a_map_but_the_model_is(small_map, monkeypatch):
    me.load_map(small_map[0], Settings(simulation=SHORT, reality_gap=RealityGap.nominal()))
    monkeypatch.setattr(me, "model_fingerprint", lambda: "0" * 64)
    with pytest.raises(me.MapError, match="robot model"):
        me.load_map(small_map[0], SHORT)
    assert len(me.load_map(small_map[0])) > 0  # without settings nothing is compared


# --- checkpoints and resume -------------------------------------------------------------------


def test_resume_after_sigkill_ends_with_the_same_map(tmp_path):
    config = tmp_path / "quick.yaml"
    config.write_text("simulation: {duration: 1.0}\nmap_elites: {batch_size: 32, random_init: 40}\n")
    reference = tmp_path / "reference"
    me.build_map("modified", 1200, 9, reference, quick(), threads=1, progress=False)

    out = tmp_path / "killed"
    argv = [sys.executable, "-m", "ite.cli", "build-map", "--fitness", "modified", "--evaluations", "1200"]
    argv += ["--seed", "9", "--out", str(out), "--checkpoint-every", "100", "--config", str(config)]
    checkpoint = me.checkpoint_dir(out) / me.CHECKPOINT_FILE
    process = subprocess.Popen(
        [*argv, "--threads", "2"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL
    )
    deadline = time.monotonic() + 120
    while not checkpoint.exists() and process.poll() is None and time.monotonic() < deadline:
        time.sleep(0.01)
    os.kill(process.pid, signal.SIGKILL)
    assert process.wait() == -signal.SIGKILL
    assert not (out / me.MAP_FILE).exists()
    with np.load(checkpoint) as saved:
        resumed_at = int(saved["evaluations"])
    assert 0 < resumed_at < 1200

    done = subprocess.run([*argv, "--threads", "1"], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    assert f"at {resumed_at} evaluations" in done.stderr
    assert (out / me.MAP_FILE).read_bytes() == (reference / me.MAP_FILE).read_bytes()
    log = pd.read_csv(out / me.LOG_FILE)
    assert log["evaluations"].tolist() == pd.read_csv(reference / me.LOG_FILE)["evaluations"].tolist()
    assert not checkpoint.parent.exists()


def test_checkpoints_hold_the_state_and_refuse_damage_and_other_runs(tmp_path):
    m = me.MapElites("original", seed=2, settings=quick())
    run_fake(m, [32, 32, 32])
    identity = me.map_metadata("original", 500, 2, quick())
    path = tmp_path / "checkpoint.npz"
    log = np.arange(3 * len(me.LOG_COLUMNS), dtype=float).reshape(3, -1)
    me.write_checkpoint(path, identity, m.state(), log)
    state, log_back = me.read_checkpoint(path, identity)
    np.testing.assert_array_equal(log_back, log)
    resumed = me.MapElites("original", seed=2, settings=quick())
    resumed.restore(state)
    assert resumed.evaluations == 96
    np.testing.assert_array_equal(resumed.ask(32), m.ask(32))

    with pytest.raises(me.MapError, match="another run"):
        me.read_checkpoint(path, {**identity, "seed": 3})
    raw = bytearray(path.read_bytes())
    raw[len(raw) // 2] ^= 0xFF
    path.write_bytes(bytes(raw))
    with pytest.raises(me.MapError, match="damaged"):
        me.read_checkpoint(path, identity)


# --- `ite build-map`: refusals that leave everything in place ------------------------------------


def args(out, *extra: str, seed: str = "4") -> list[str]:
    return ["--fitness", "original", "--evaluations", "300", "--seed", seed, "--out", str(out), *extra]


@pytest.fixture()
def finished(small_map, tmp_path):
    out = tmp_path / "map"
    out.mkdir()
    for name in (me.MAP_FILE, me.LOG_FILE):
        (out / name).write_bytes((small_map[0] / name).read_bytes())
    config = tmp_path / "quick.yaml"
    config.write_text("simulation: {duration: 1.0}\nmap_elites: {batch_size: 32, random_init: 40}\n")
    return out, config, (out / me.MAP_FILE).read_bytes()


def test_a_finished_map_is_kept_unless_overwrite_is_given(finished, capsys):
    out, config, before = finished
    assert cli(*args(out, "--config", str(config), seed="6")) == 1
    assert "--overwrite" in capsys.readouterr().err
    assert (out / me.MAP_FILE).read_bytes() == before
    assert cli(*args(out, "--config", str(config), "--overwrite", seed="6")) == 0
    assert "map written" in capsys.readouterr().out
    assert me.load_map(out).attrs["seed"] == 6


def test_a_damaged_checkpoint_is_refused_and_the_map_kept(finished, capsys):
    out, config, before = finished
    checkpoint = me.checkpoint_dir(out)
    checkpoint.mkdir()
    (checkpoint / me.CHECKPOINT_FILE).write_bytes(b"PK\x03\x04 not a zip")
    assert cli(*args(out, "--config", str(config), "--overwrite")) == 1
    err = capsys.readouterr().err
    assert "damaged" in err and err.count("\n") == 1
    assert (out / me.MAP_FILE).read_bytes() == before


def test_a_checkpoint_of_another_run_is_refused(tmp_path, capsys):
    out = tmp_path / "map"
    checkpoint = me.checkpoint_dir(out)
    checkpoint.mkdir()
    m = me.MapElites("original", seed=1, settings=Settings())
    me.write_checkpoint(
        checkpoint / me.CHECKPOINT_FILE, me.map_metadata("original", 300, 1, Settings()), m.state(), []
    )
    assert cli(*args(out, seed="2")) == 1
    assert "another run (seed = 1, not 2)" in capsys.readouterr().err
    assert not out.exists()


def test_foreign_and_unwritable_outputs_are_refused(tmp_path, capsys):
    foreign = tmp_path / "foreign"
    foreign.mkdir()
    (foreign / "notes.txt").write_text("mine")
    assert cli(*args(foreign)) == 1
    assert "not a map's (notes.txt)" in capsys.readouterr().err
    assert sorted(p.name for p in foreign.iterdir()) == ["notes.txt"]

    (foreign / "map.csv").write_text("someone else's table\n")
    (foreign / "notes.txt").unlink()
    assert cli(*args(foreign, "--overwrite")) == 1
    assert "not an ite map" in capsys.readouterr().err
    assert (foreign / "map.csv").read_text() == "someone else's table\n"

    blocker = tmp_path / "a_file"
    blocker.write_text("")
    assert cli(*args(blocker / "sub")) == 1
    assert "cannot write" in capsys.readouterr().err
    assert cli(*args(blocker)) == 1
    assert "not a directory" in capsys.readouterr().err
    assert not me.checkpoint_dir(blocker).exists()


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
    base = dict(zip(args(tmp_path / "m")[::2], args(tmp_path / "m")[1::2], strict=True))
    base.update({bad[0]: bad[1]})
    with pytest.raises(SystemExit) as exit_info:
        cli(*[x for pair in base.items() for x in pair])
    assert exit_info.value.code == 2
    assert capsys.readouterr().err.count("\n") == 1
    assert not (tmp_path / "m").exists()


def test_library_arguments_are_checked_before_anything_is_written(tmp_path):
    with pytest.raises(me.MapError, match="unknown fitness"):
        me.build_map("fastest", 10, 0, tmp_path / "m", progress=False)
    with pytest.raises(me.MapError, match="evaluations"):
        me.build_map("original", 0, 0, tmp_path / "m", progress=False)
    with pytest.raises(me.MapError, match="seed"):
        me.build_map("original", 10, -1, tmp_path / "m", progress=False)
    assert list(tmp_path.iterdir()) == []
