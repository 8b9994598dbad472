"""Adaptation experiments (ite.adapt.experiments): baselines, the damaged robot, and `ite adapt`."""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from helpers import Scripted, corner_map, grown_map

from ite import cli
from ite.adapt import experiments
from ite.adapt.result import AdaptationResult
from ite.qd import maps
from ite.qd.elites import ElitesMap
from ite.settings import AdaptationSettings, FitnessSettings, Settings

TRIAL_KEYS = {
    "index",
    "cell",
    "descriptor",
    "measured_descriptor",
    "mu",
    "sigma",
    "performance",
    "forward_distance",
    "lateral_variance",
    "valid",
}


def document(run, elites: ElitesMap) -> str:
    """The run's result document, as the bytes a file of it would hold."""
    return AdaptationResult.of(run, elites, "leg-1", 0, Settings()).to_json()


RESULT_KEYS = {
    "trials",
    "iterations",
    "stopped_by",
    "best_cell",
    "best_performance",
    "forward_distance",
    "max_forward",
    "lateral_variance",
    "path",
}


# --- baselines ----------------------------------------------------------------------------


def test_random_map_baseline_uses_the_stop_rule_and_the_seed() -> None:
    elites = corner_map(np.linspace(1.0, 0.5, 40))
    runs = [
        experiments.run_method("random-map", elites, Scripted([0.0] * 40), AdaptationSettings(), seed=s)
        for s in (0, 0, 1)
    ]
    assert all(r.stopped_by == "max_trials" and len(r.trials) == 30 for r in runs)
    order = [[t.elite for t in r.trials] for r in runs]
    assert order[0] == order[1] != order[2]
    assert len(set(order[0])) == 30
    # A good first draw stops it at once: 0.95 >= 0.9 x max mu (<= 1.0).
    quick = experiments.run_method("random-map", elites, Scripted([0.95]), AdaptationSettings(), seed=0)
    assert (len(quick.trials), quick.stopped_by) == (1, "ratio")


def test_single_trial_baselines() -> None:
    elites = corner_map(np.array([0.2, 0.9, 0.4]))
    best = experiments.run_method("map-best", elites, Scripted([0.5]), AdaptationSettings())
    assert best.stopped_by == "single" and best.trials[0].elite == 1
    assert (best.trials[0].mu, best.trials[0].sigma) == (0.9, 1.0)
    robot = Scripted([0.3])
    none = experiments.run_method("none", elites, robot, AdaptationSettings())
    assert none.stopped_by == "single" and none.trials[0].cell is None and robot.calls == 1
    with pytest.raises(ValueError, match="unknown method"):
        experiments.run_method("bayes", elites, robot, AdaptationSettings())


# --- end to end on the simulated robot ----------------------------------------------------


@pytest.fixture(scope="module")
def small_map() -> ElitesMap:
    return grown_map()


def test_adaptation_after_losing_leg_1_beats_no_adaptation(small_map: ElitesMap) -> None:
    settings = Settings()
    adapted = experiments.run_experiment(small_map, "leg-1", 0, settings, "mboa")
    untouched = experiments.run_experiment(small_map, "leg-1", 0, settings, "none")
    assert adapted.best.valid
    assert adapted.best.performance > untouched.best.performance
    assert 1 <= len(adapted.trials) <= settings.adaptation.max_trials
    # Each trial's performance is the map's fitness of its own path.
    assert adapted.best.performance == pytest.approx(adapted.best.measurement.forward_distance, abs=1e-12)
    assert adapted.trials[0].elite == int(np.argmax(small_map.performance))
    again = experiments.run_experiment(small_map, "leg-1", 0, settings, "mboa")
    assert document(again, small_map) == document(adapted, small_map)


# --- the CLI ------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def built_map(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("maps") / "original"
    argv = ["build-map", "--fitness", "original", "--evaluations", "1500", "--seed", "0", "--out", str(out)]
    assert cli.main([*argv, "--threads", "2"]) == 0
    return out


def _adapt(map_dir: Path, out: Path, *extra: str, damage: str = "leg-1", seed: str = "0") -> list[str]:
    return ["adapt", "--map", str(map_dir), "--damage", damage, "--seed", seed, "--out", str(out), *extra]


def test_cli_adapt_on_a_built_map_writes_the_documented_json(built_map: Path, tmp_path: Path) -> None:
    out = tmp_path / "mboa.json"
    assert cli.main(_adapt(built_map, out)) == 0
    first = out.read_bytes()
    document = json.loads(first)
    assert RESULT_KEYS <= set(document)
    assert document["method"] == "mboa" and document["stopped_by"] in ("ratio", "max_trials")
    assert document["iterations"] == len(document["trials"]) >= 1
    assert all(set(t) == TRIAL_KEYS for t in document["trials"])
    assert [t["index"] for t in document["trials"]] == list(range(1, document["iterations"] + 1))
    valid = [t for t in document["trials"] if t["valid"]] or document["trials"]
    best = max(valid, key=lambda t: t["performance"])
    assert (document["best_cell"], document["best_performance"]) == (best["cell"], best["performance"])
    assert np.asarray(document["path"]).shape == (500, 2)
    # The map's fitness is "original": a trial's performance is its final forward position.
    assert document["best_performance"] == document["forward_distance"] == document["path"][-1][1]
    assert document["fitness"] == {
        "name": "original",
        "w_distance": 0.6,
        "w_variance": 0.4,
        "length_unit": "m",
    }
    assert cli.main(_adapt(built_map, out)) == 0
    assert out.read_bytes() == first


@pytest.mark.parametrize("method", ["none", "map-best", "random-map"])
def test_cli_baselines_have_the_same_keys(built_map: Path, tmp_path: Path, method: str) -> None:
    out = tmp_path / f"{method}.json"
    assert cli.main(_adapt(built_map, out, "--method", method)) == 0
    document = json.loads(out.read_text())
    assert RESULT_KEYS <= set(document) and document["method"] == method
    assert all(set(t) == TRIAL_KEYS for t in document["trials"])
    if method == "random-map":
        assert document["stopped_by"] in ("ratio", "max_trials")
    else:
        assert document["stopped_by"] == "single" and document["iterations"] == 1
    assert (document["best_cell"] is None) == (method == "none")


def _frame(elites: ElitesMap, fitness: str = "original", unit: str = "m") -> pd.DataFrame:
    frame = pd.DataFrame({"cell": elites.cells})
    for i in range(6):
        frame[f"d{i + 1}"] = elites.descriptors[:, i]
    frame["fitness"] = elites.performance
    for i in range(elites.params.shape[1]):
        frame[f"p{i + 1}"] = elites.params[:, i]
    frame.attrs = {
        "fitness": fitness,
        "fitness_weights": {"w_distance": 0.6, "w_variance": 0.4},
        "length_unit": unit,
    }
    return frame


@pytest.fixture
def fake_maps(monkeypatch: pytest.MonkeyPatch) -> dict[str, pd.DataFrame]:
    """Serve load_map from a dict of directory name -> DataFrame, to reach cases build-map never writes."""
    served: dict[str, pd.DataFrame] = {}

    def load_map(path: Path, settings: Settings | None = None) -> pd.DataFrame:
        if Path(path).name not in served:
            raise FileNotFoundError(f"no fake map {path}")
        return served[Path(path).name].copy()

    monkeypatch.setattr("ite.qd.elites.load_map", load_map)
    return served


def test_cli_adapt_scores_trials_with_the_maps_fitness(
    tmp_path: Path, fake_maps: dict, small_map: ElitesMap
) -> None:
    # The map's own fitness, weights and unit score the trials, not the config's defaults.
    fake_maps["cm"] = _frame(small_map, fitness="modified", unit="cm")
    out = tmp_path / "out.json"
    assert cli.main(_adapt(tmp_path / "cm", out, "--method", "map-best")) == 0
    document = json.loads(out.read_text())
    expected = 0.6 * 100 * document["max_forward"] - 0.4 * 100**2 * document["lateral_variance"]
    assert document["best_performance"] == pytest.approx(expected, rel=1e-12)
    assert document["fitness"] == {
        "name": "modified",
        "w_distance": 0.6,
        "w_variance": 0.4,
        "length_unit": "cm",
    }
    assert document["trials"][0]["cell"] == int(small_map.cells[np.argmax(small_map.performance)])


def test_cli_methods_match_the_library() -> None:
    assert cli.ADAPT_METHODS == experiments.METHODS


def _corrupt(built_map: Path, tmp_path: Path) -> Path:
    copy = tmp_path / "corrupted"
    copy.mkdir()
    data = bytearray((built_map / "map.csv").read_bytes())
    data[-20] = ord("7") if data[-20] != ord("7") else ord("3")
    (copy / "map.csv").write_bytes(bytes(data))
    return copy


@pytest.mark.parametrize(
    ("case", "status", "message"),
    [
        ("missing map", 1, "cannot read map"),
        ("corrupted map", 1, "damaged"),
        ("other settings", 1, "simulation.timestep"),
        ("no fitness metadata", 1, "fitness"),
        ("wrong parameter count", 1, "parameters"),
        ("empty map", 1, "no elites"),
        ("unknown damage", 1, "leg-9"),
        ("unwritable output", 1, "cannot write"),
        ("unknown method", 2, "invalid choice"),
        ("bad seed", 2, "integer"),
    ],
)
def test_cli_adapt_bad_input(
    built_map: Path,
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
    case: str,
    status: int,
    message: str,
) -> None:
    out = tmp_path / "out.json"
    fake = {"no fitness metadata", "wrong parameter count", "empty map"}
    if case in fake:
        frame = maps.load_map(built_map)
        if case == "no fitness metadata":
            frame.attrs = {k: v for k, v in frame.attrs.items() if k != "fitness"}
        elif case == "wrong parameter count":
            frame = frame.drop(columns=["p36"])
        else:
            frame = frame.iloc[:0]
        monkeypatch.setattr("ite.qd.elites.load_map", lambda path, settings=None: frame)
    config = tmp_path / "dt.yaml"
    config.write_text("simulation:\n  timestep: 0.005\n")
    blocker = tmp_path / "file"
    blocker.write_text("")
    argv = {
        "missing map": _adapt(tmp_path / "nowhere", out),
        "corrupted map": _adapt(_corrupt(built_map, tmp_path), out),
        "other settings": _adapt(built_map, out, "--config", str(config)),
        "unknown damage": _adapt(built_map, out, damage="leg-9"),
        "unwritable output": _adapt(built_map, blocker / "out.json", "--method", "none"),
        "unknown method": _adapt(built_map, out, "--method", "bayes"),
        "bad seed": _adapt(built_map, out, seed="-1"),
    }.get(case, _adapt(built_map, out))
    capsys.readouterr()
    if status == 2:
        with pytest.raises(SystemExit) as exit_info:
            cli.main(argv)
        assert exit_info.value.code == status
    else:
        assert cli.main(argv) == status
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1, err
    assert not out.exists() and not (blocker / "out.json").exists()


# --- the GP's units ----------------------------------------------------------------------------------


def _in_unit(elites: ElitesMap, unit: str) -> ElitesMap:
    factor = FitnessSettings(length_unit=unit).unit_scale
    return replace(
        elites, performance=elites.performance * factor, fitness_settings=FitnessSettings(length_unit=unit)
    )


def test_gp_units_metres_sees_metres_whatever_the_unit() -> None:
    # Metres: after trials 1 and 2, untried elite 1 (mu 0.9, sigma 1) beats tried
    # elite 3 (mu 0.9203, sigma 0.0995) by its exploration bonus, 0.05 against 0.005.
    metres = corner_map(np.array([1.0, 0.9, 0.5, 0.95]))
    centimetres = _in_unit(metres, "cm")
    settings = AdaptationSettings(stop_ratio=1.0, max_trials=3)
    in_m = experiments.run_method("mboa", metres, Scripted([0.2, 0.92, 0.5]), settings)
    in_cm = experiments.run_method("mboa", centimetres, Scripted([20.0, 92.0, 50.0]), settings)
    assert [t.elite for t in in_m.trials] == [t.elite for t in in_cm.trials] == [0, 3, 1]
    for a, b in zip(in_m.trials, in_cm.trials, strict=True):
        assert b.mu == pytest.approx(100 * a.mu, rel=1e-12) and b.sigma == pytest.approx(
            100 * a.sigma, rel=1e-12
        )
    # In metres both readings are one and the same run.
    raw_m = experiments.run_method("mboa", metres, Scripted([0.2, 0.92, 0.5]), replace_gp_units(settings))
    assert document(raw_m, metres) == document(in_m, metres)


def test_gp_units_fitness_sees_the_raw_values() -> None:
    # In centimetres on the raw scale the bonus (0.05) is nothing beside elite 3's
    # 2 cm lead: UCB tries elite 3 again, as the metre run does not.
    centimetres = _in_unit(corner_map(np.array([1.0, 0.9, 0.5, 0.95])), "cm")
    settings = replace_gp_units(AdaptationSettings(stop_ratio=1.0, max_trials=3))
    raw = experiments.run_method("mboa", centimetres, Scripted([20.0, 92.0, 92.0]), settings)
    assert [t.elite for t in raw.trials] == [0, 3, 3]
    assert raw.trials[1].sigma == 1.0  # no scaling: sigma as the process has it
    assert experiments.gp_scale(settings, centimetres.fitness_settings) == 1.0
    assert experiments.gp_scale(AdaptationSettings(), centimetres.fitness_settings) == 100.0


def replace_gp_units(settings: AdaptationSettings) -> AdaptationSettings:
    return replace(settings, gp_units="fitness")
