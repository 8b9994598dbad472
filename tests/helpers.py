"""Helpers shared by the tests of maps, MAP-Elites, checkpoints and adaptation, and the benchmarks' loader."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path
from types import ModuleType

import numpy as np
import pandas as pd

from ite.adapt import mboa
from ite.cli import main
from ite.qd.elites import ElitesMap
from ite.qd.map_elites import MapElites
from ite.settings import MapElitesSettings, Settings, SimulationSettings
from ite.sim.controller import GRID, tripod
from ite.sim.simulation import VALID, Evaluation, make_evaluator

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
    """`ite build-map` with these arguments; returns its exit status."""
    return main(["build-map", *argv])


def build_args(out, *extra: str, seed: str = "4") -> list[str]:
    """Arguments of `ite build-map` for a 300-evaluation original map in `out`."""
    return ["--fitness", "original", "--evaluations", "300", "--seed", seed, "--out", str(out), *extra]


def run_fake(m: MapElites, batches: list[int], seed: int = 5):
    """Ask and tell with made-up results; returns each batch's params, origins and elites before it."""
    rng = np.random.default_rng(seed)
    record = []
    for n in batches:
        before = m.elites()["params"].copy()
        params = m.ask(n)
        record.append((params, m.last_origins, before))
        m.tell(fake_evaluation(rng.integers(0, 101, (n, 6)) / 100, rng.normal(size=n)))
    return record


def nearest_cell(descriptor: np.ndarray) -> np.ndarray:
    return np.ravel_multi_index(np.rint(descriptor * 4).astype(int).T, (5,) * 6)


def grown_map(fitness: str = "original", evaluations: int = 1500, seed: int = 0) -> ElitesMap:
    """A small map grown on the intact robot from the tripod by one-parameter mutations.

    Random gaits alone give maps whose elites are far worse than the tripod;
    mutations of stored elites fill the tripod's neighbourhood, which is what
    the paper's MAP-Elites does after its random phase.
    """
    rng = np.random.default_rng(seed)
    elites: dict[int, tuple[float, np.ndarray, np.ndarray]] = {}
    batch = 250
    with make_evaluator(threads=2) as evaluator:
        gaits = tripod()[None, :]
        done = 0
        while True:
            result = evaluator.evaluate(gaits)
            done += len(gaits)
            score = result.fitness(fitness)
            cells = nearest_cell(result.descriptor)
            for i in np.flatnonzero(result.valid):
                cell = int(cells[i])
                if cell not in elites or score[i] > elites[cell][0]:
                    elites[cell] = (float(score[i]), result.descriptor[i], gaits[i])
            size = min(batch, evaluations - done)
            if size == 0:
                break
            keys = sorted(elites)
            gaits = np.array([elites[keys[k]][2] for k in rng.integers(len(keys), size=size)])
            columns = rng.integers(gaits.shape[1], size=size)
            gaits[np.arange(size), columns] = GRID[rng.integers(len(GRID), size=size)]
    cells = np.array(sorted(elites))
    return ElitesMap(
        cells=cells,
        descriptors=np.array([elites[c][1] for c in cells]),
        performance=np.array([elites[c][0] for c in cells]),
        params=np.array([elites[c][2] for c in cells]),
        fitness=fitness,
    )


def corner_map(performance: np.ndarray) -> ElitesMap:
    """Elites on corners of the unit 6-cube: >= 1 apart, so with rho 0.1 their covariance is < 1e-7."""
    n = len(performance)
    corners = (np.arange(n)[:, None] >> np.arange(6)[None, :]) & 1
    return ElitesMap(
        cells=np.arange(n),
        descriptors=corners.astype(float),
        performance=np.asarray(performance, float),
        params=np.full((n, 36), 0.5),
    )


class Scripted:
    """A fake robot that returns a scripted performance for each successive trial."""

    def __init__(self, performance: list[float], valid: list[bool] | None = None) -> None:
        self.performance = list(performance)
        self.valid = list(valid) if valid is not None else [True] * len(performance)
        self.calls = 0

    def __call__(self, params: np.ndarray) -> mboa.Measurement:
        i = self.calls
        self.calls += 1
        return mboa.Measurement(
            performance=float(self.performance[i]),
            valid=bool(self.valid[i]),
            descriptor=np.zeros(6),
            path=np.zeros((500, 2)),
            forward_distance=0.0,
            max_forward=0.0,
            lateral_variance=0.0,
        )


def made_trial(index: int, performance: float, valid: bool = True) -> mboa.Trial:
    measurement = mboa.Measurement(performance, valid, np.zeros(6), np.zeros((1, 2)), 0.0, 0.0, 0.0)
    return mboa.Trial(index, 0, 0, np.zeros(6), 0.0, 1.0, measurement)


def result_document(**change) -> dict:
    """A complete adaptation result document (the tripod after losing leg 1), with ``change`` applied.

    ``drop`` names keys to leave out: ``result_document(drop=("max_forward",))``.
    """
    drop = change.pop("drop", ())
    document = {
        "method": "mboa",
        "damage": "leg-1",
        "seed": 0,
        "fitness": {"name": "modified", "w_distance": 0.6, "w_variance": 0.4, "length_unit": "m"},
        "adaptation": {},
        "simulation": {"duration": 1.0},
        "reality_gap": {},
        "map_seed": 0,
        "map_checksum": None,
        "map_size": 1,
        "map_best_performance": 0.1,
        "trials": [],
        "iterations": 1,
        "stopped_by": "single",
        "best_trial": 1,
        "best_cell": None,
        "best_performance": 0.1,
        "best_valid": True,
        "best_params": tripod().tolist(),
        "forward_distance": 0.1,
        "max_forward": 0.1,
        "lateral_variance": 0.0,
        "path": [[0.0, 0.0]],
        **change,
    }
    for key in drop:
        del document[key]
    return document


def stand_in_map(path: str, evaluations: int = 300_000) -> pd.DataFrame:
    """A one-elite map with the metadata :func:`ite.study.robustness.maps_table` reads (``path`` unused)."""
    frame = pd.DataFrame({"max_forward": [1.0]})
    frame.attrs.update(
        fitness="original",
        seed=0,
        length_unit="m",
        fitness_weights={},
        evaluations=evaluations,
        elites=1,
        coverage=0.0,
        qd_score=0.0,
        best_fitness=1.0,
    )
    return frame


def killed_and_resumed(tmp_path, fitness: str, evaluations: int, seed: int) -> tuple[object, object, int]:
    """`ite build-map` SIGKILLed once its first checkpoint exists, then rerun to the end.

    Both runs build ``fitness`` with 1 s walks, batches of 32 and a
    checkpoint every 100 evaluations (two threads, then one). Returns the
    output directory, the finished rerun and the evaluations the checkpoint
    held when the first run was killed.
    """
    import os
    import signal
    import subprocess
    import sys
    import time

    from ite.qd.checkpoint import CHECKPOINT_FILE, checkpoint_dir
    from ite.qd.maps import MAP_FILE

    config = tmp_path / "quick.yaml"
    config.write_text("simulation: {duration: 1.0}\nmap_elites: {batch_size: 32, random_init: 40}\n")
    out = tmp_path / "killed"
    argv = [sys.executable, "-m", "ite.cli", "build-map", "--fitness", fitness]
    argv += ["--evaluations", str(evaluations), "--seed", str(seed), "--out", str(out)]
    argv += ["--checkpoint-every", "100", "--config", str(config)]
    checkpoint = checkpoint_dir(out) / CHECKPOINT_FILE
    process = subprocess.Popen(
        [*argv, "--threads", "2"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL
    )
    deadline = time.monotonic() + 120
    while not checkpoint.exists() and process.poll() is None and time.monotonic() < deadline:
        time.sleep(0.01)
    os.kill(process.pid, signal.SIGKILL)
    assert process.wait() == -signal.SIGKILL
    assert not (out / MAP_FILE).exists()
    with np.load(checkpoint) as saved:
        resumed_at = int(saved["evaluations"])
        assert "measures" in saved.files and ("birth" in saved.files) == (fitness == "pareto")
    assert 0 < resumed_at < evaluations
    done = subprocess.run([*argv, "--threads", "1"], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    assert f"at {resumed_at} evaluations" in done.stderr
    assert not checkpoint.parent.exists()
    return out, done, resumed_at


def per_map_rows(scenario, original, modified, metric="lateral_variance") -> pd.DataFrame:
    """``replicates.csv`` rows of one scenario: per map seed (0, 1, ...) each arm's mean and their ratio."""
    return pd.DataFrame(
        {
            "scenario": scenario,
            "metric": metric,
            "map_seed": range(len(original)),
            "mean_original": original,
            "mean_modified": modified,
            "ratio": np.asarray(original) / np.asarray(modified),
        }
    )


def load_benchmark(script: str, module_name: str) -> ModuleType:
    """``benchmarks/{script}.py`` imported as module ``module_name``, registered in ``sys.modules``
    while it runs (a dataclass there looks its module up) and removed after."""
    path = Path(__file__).resolve().parents[1] / "benchmarks" / f"{script}.py"
    spec = importlib.util.spec_from_file_location(module_name, path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[module_name] = module
    try:
        spec.loader.exec_module(module)
    finally:
        del sys.modules[module_name]
    return module
