"""M-BOA (eq 1-6 and 11): the Gaussian process, UCB, the stop rule, the loop, baselines and ``ite adapt``."""

from __future__ import annotations

import json
import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from sklearn.gaussian_process import GaussianProcessRegressor
from sklearn.gaussian_process.kernels import Matern

from ite import cli, mboa
from ite.controller import GRID, tripod
from ite.settings import AdaptationSettings, Settings
from ite.simulation import make_evaluator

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


# --- helpers ----------------------------------------------------------------------


def _cell(descriptor: np.ndarray) -> np.ndarray:
    return np.ravel_multi_index(np.rint(descriptor * 4).astype(int).T, (5,) * 6)


def _small_map(fitness: str = "original", evaluations: int = 1500, seed: int = 0) -> mboa.ElitesMap:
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
            cells = _cell(result.descriptor)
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
    return mboa.ElitesMap(
        cells=cells,
        descriptors=np.array([elites[c][1] for c in cells]),
        performance=np.array([elites[c][0] for c in cells]),
        params=np.array([elites[c][2] for c in cells]),
        fitness=fitness,
    )


def _corner_map(performance: np.ndarray) -> mboa.ElitesMap:
    """Elites on corners of the unit 6-cube: >= 1 apart, so with rho 0.1 their covariance is < 1e-7."""
    n = len(performance)
    corners = (np.arange(n)[:, None] >> np.arange(6)[None, :]) & 1
    return mboa.ElitesMap(
        cells=np.arange(n),
        descriptors=corners.astype(float),
        performance=np.asarray(performance, float),
        params=np.full((n, 36), 0.5),
    )


class _Scripted:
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


def _trial(index: int, performance: float, valid: bool = True) -> mboa.Trial:
    measurement = mboa.Measurement(performance, valid, np.zeros(6), np.zeros((1, 2)), 0.0, 0.0, 0.0)
    return mboa.Trial(index, 0, 0, np.zeros(6), 0.0, 1.0, measurement)


# --- kernel and Gaussian process -------------------------------------------------


def test_matern52_closed_form_and_sklearn() -> None:
    kernel = mboa.Matern52(0.1)
    assert kernel.of_distance(0.0) == 1.0
    s = math.sqrt(5.0)
    assert kernel.of_distance(0.1) == pytest.approx((1 + s + 5 / 3) * math.exp(-s), rel=1e-14)
    rng = np.random.default_rng(1)
    a, b = rng.random((7, 6)), rng.random((5, 6))
    expected = Matern(length_scale=0.1, nu=2.5)(a, b)
    np.testing.assert_allclose(kernel(a, b), expected, rtol=0, atol=1e-14)
    with pytest.raises(ValueError, match="length scale"):
        mboa.Matern52(0.0)


@pytest.mark.parametrize(("t", "length_scale", "noise"), [(1, 0.1, 0.01), (8, 0.4, 0.001), (30, 0.1, 0.01)])
def test_gp_posterior_matches_sklearn_on_residuals(t: int, length_scale: float, noise: float) -> None:
    rng = np.random.default_rng(t)
    X = rng.random((400, 6))
    prior = rng.normal(0.3, 0.2, 400)
    tried = rng.choice(400, t, replace=False)
    y = prior[tried] + rng.normal(0, 0.3, t)
    mu, sigma = mboa.gp_posterior(X, prior, X[tried], y, prior[tried], length_scale, noise)

    kernel = Matern(length_scale=length_scale, length_scale_bounds="fixed", nu=2.5)
    reference = GaussianProcessRegressor(kernel=kernel, alpha=noise, optimizer=None, normalize_y=False)
    reference.fit(X[tried], y - prior[tried])
    residual, std = reference.predict(X, return_std=True)
    np.testing.assert_allclose(mu, prior + residual, rtol=0, atol=1e-8)
    np.testing.assert_allclose(sigma, std, rtol=0, atol=1e-8)


def test_gp_posterior_without_trials_is_the_prior() -> None:
    rng = np.random.default_rng(2)
    X, prior = rng.random((50, 6)), rng.normal(size=50)
    mu, sigma = mboa.gp_posterior(X, prior, np.empty((0, 6)), np.empty(0), np.empty(0))
    np.testing.assert_array_equal(mu, prior)
    np.testing.assert_array_equal(sigma, np.ones(50))


def test_gp_posterior_rejects_bad_input() -> None:
    X, prior = np.zeros((3, 6)), np.zeros(3)
    with pytest.raises(ValueError, match="prior_mean"):
        mboa.gp_posterior(X, np.zeros(4), X[:1], np.zeros(1), np.zeros(1))
    with pytest.raises(ValueError, match="X_obs"):
        mboa.gp_posterior(X, prior, np.zeros((1, 5)), np.zeros(1), np.zeros(1))
    with pytest.raises(ValueError, match="y_obs"):
        mboa.gp_posterior(X, prior, X[:2], np.zeros(1), np.zeros(2))
    with pytest.raises(ValueError, match="NaN"):
        mboa.gp_posterior(X, prior, X[:1], np.array([np.nan]), np.zeros(1))
    with pytest.raises(ValueError, match="noise"):
        mboa.gp_posterior(X, prior, X[:1], np.zeros(1), np.zeros(1), noise=0.0)


def test_incremental_gp_equals_gp_posterior_with_repeated_trials() -> None:
    rng = np.random.default_rng(3)
    X, prior = rng.random((300, 6)), rng.normal(size=300)
    gp = mboa.GaussianProcess(mboa.Matern52(0.3), mboa.MapPrior(X, prior), noise=0.01, capacity=2)
    tried = [5, 17, 5, 200, 17, 42]  # repeats, and more trials than the capacity
    y = rng.normal(size=len(tried))
    for elite, value in zip(tried, y, strict=True):
        gp.add(elite, float(value))
    mu, sigma = mboa.gp_posterior(X, prior, X[tried], y, prior[tried], 0.3, 0.01)
    np.testing.assert_allclose(gp.mean, mu, rtol=0, atol=1e-10)
    np.testing.assert_allclose(gp.sigma, sigma, rtol=0, atol=1e-10)
    np.testing.assert_array_equal(gp.observed, tried)


# --- acquisition ---------------------------------------------------------------------


def test_ucb_picks_the_right_cell_on_a_toy_map() -> None:
    elites = _corner_map(np.array([1.0, 0.9, 0.5, 0.95]))
    prior = mboa.MapPrior(elites.descriptors, elites.performance)
    gp = mboa.GaussianProcess(mboa.Matern52(0.1), prior, noise=0.01)
    ucb = mboa.UCB(0.05)
    assert ucb(gp.mean, gp.sigma) == 0  # over the prior, the map's best
    gp.add(0, 0.2)  # the best elite disappoints: the next best unobserved one follows
    assert ucb(gp.mean, gp.sigma) == 3
    gp.add(3, 0.92)
    # Elite 3 now has mu 0.9203 and sigma 0.0995, untried elite 1 mu 0.9 and sigma 1: the
    # exploration bonus (0.05 against 0.005) outweighs elite 3's 0.0203 lead in mu.
    assert ucb(gp.mean, gp.sigma) == 1
    assert mboa.UCB(0.0)(gp.mean, gp.sigma) == 3


def test_ucb_weighs_the_standard_deviation_not_the_variance() -> None:
    elites = _corner_map(np.array([1.0, 0.0]))
    gp = mboa.GaussianProcess(
        mboa.Matern52(0.1), mboa.MapPrior(elites.descriptors, elites.performance), noise=0.01
    )
    gp.add(0, 0.92)
    # Eq 6 with kappa 1: elite 0 scores 0.9203 + 0.0995 = 1.0198 > 0 + 1; weighing the
    # variance (0.0099) instead would pick elite 1.
    assert mboa.UCB(1.0)(gp.mean, gp.sigma) == 0


def test_random_elites_draws_without_replacement_and_is_seeded() -> None:
    def draws(seed: int, n: int = 12) -> list[int]:
        pick = mboa.RandomElites(np.random.default_rng(seed), 5)
        return [pick(np.zeros(5), np.ones(5)) for _ in range(n)]

    first = draws(0)
    assert sorted(first[:5]) == list(range(5)) and sorted(first[5:10]) == list(range(5))
    assert first == draws(0)
    assert first != draws(1)


# --- stopping criteria ---------------------------------------------------------------


def test_ratio_stop_on_constructed_trials() -> None:
    stop = mboa.RatioStop(0.9)
    mu = np.array([0.5, 1.0, 0.2])
    assert not stop([], mu)
    assert not stop([_trial(1, 0.8999)], mu)
    assert stop([_trial(1, 0.3), _trial(2, 0.9)], mu)
    assert not stop([_trial(1, 0.95, valid=False)], mu)  # a fallen gait cannot be the answer
    assert mboa.MaxTrials(3)([_trial(i, 0.0) for i in range(1, 4)], mu)
    assert not mboa.MaxTrials(3)([_trial(i, 0.0) for i in range(1, 3)], mu)


def test_loop_stops_exactly_when_the_ratio_is_reached() -> None:
    # Priors 1.00, 0.99, ...: UCB walks down the map. Trial 4 (elite 3, prior 0.97) gives
    # 0.86 < 0.9 x 0.96; trial 5 gives 0.1 but moves max mu down to 0.95, and
    # 0.86 >= 0.9 x 0.95: the rule must fire on mu after the update, at trial 5.
    elites = _corner_map(1.0 - 0.01 * np.arange(40))
    robot = _Scripted([0.1, 0.1, 0.1, 0.86, 0.1, 5.0])
    result = mboa.adapt(elites, robot, AdaptationSettings())
    assert (len(result.trials), result.stopped_by) == (5, "ratio")
    assert [t.elite for t in result.trials] == [0, 1, 2, 3, 4]
    assert result.best.index == 4 and result.best.performance == 0.86
    # Checked independently: eq 11 with the from-scratch posterior after each prefix.
    tried = np.array([t.elite for t in result.trials])
    y = np.array([t.performance for t in result.trials])
    holds = []
    for k in range(1, 6):
        mu, _ = mboa.gp_posterior(
            elites.descriptors,
            elites.performance,
            elites.descriptors[tried[:k]],
            y[:k],
            elites.performance[tried[:k]],
        )
        holds.append(bool(y[:k].max() >= 0.9 * mu.max()))
    assert holds == [False, False, False, False, True]


def test_loop_stops_at_the_trial_cap_otherwise() -> None:
    elites = _corner_map(1.0 - 0.01 * np.arange(40))
    result = mboa.adapt(elites, _Scripted([0.0] * 40), AdaptationSettings())
    assert (len(result.trials), result.stopped_by) == (30, "max_trials")
    assert [t.elite for t in result.trials] == list(range(30))
    result = mboa.adapt(elites, _Scripted([0.0] * 40), AdaptationSettings(max_trials=7))
    assert (len(result.trials), result.stopped_by) == (7, "max_trials")


def test_fallen_trials_are_recorded_but_never_the_answer() -> None:
    elites = _corner_map(np.array([1.0, 0.8, 0.7, 0.6]))
    # Trial 1 falls after a great distance: recorded as measured, entered into the
    # model as 0, so UCB moves on instead of retrying it, and it cannot stop the run.
    robot = _Scripted([3.0, 0.75], valid=[False, True])
    result = mboa.adapt(elites, robot, AdaptationSettings())
    assert [t.elite for t in result.trials] == [0, 1]
    assert result.trials[0].performance == 3.0 and not result.trials[0].valid
    assert result.stopped_by == "ratio" and result.best.index == 2
    # Entering falls as measured instead traps the loop on the fallen elite until the cap.
    trapped = mboa.adapt(
        elites, _Scripted([3.0] * 30, valid=[False] * 30), AdaptationSettings(fall_performance=1e9)
    )
    assert [t.elite for t in trapped.trials] == [0] * 30 and trapped.stopped_by == "max_trials"
    # With every trial fallen, the best of them is the answer.
    assert mboa.best_trial([_trial(1, 0.1, False), _trial(2, 0.4, False)]).index == 2
    assert mboa.best_trial([_trial(1, 0.9, False), _trial(2, -0.1, True)]).index == 2


def test_random_map_baseline_uses_the_stop_rule_and_the_seed() -> None:
    elites = _corner_map(np.linspace(1.0, 0.5, 40))
    runs = [
        mboa.run_method("random-map", elites, _Scripted([0.0] * 40), AdaptationSettings(), seed=s)
        for s in (0, 0, 1)
    ]
    assert all(r.stopped_by == "max_trials" and len(r.trials) == 30 for r in runs)
    order = [[t.elite for t in r.trials] for r in runs]
    assert order[0] == order[1] != order[2]
    assert len(set(order[0])) == 30
    # A good first draw stops it at once: 0.95 >= 0.9 x max mu (<= 1.0).
    quick = mboa.run_method("random-map", elites, _Scripted([0.95]), AdaptationSettings(), seed=0)
    assert (len(quick.trials), quick.stopped_by) == (1, "ratio")


def test_single_trial_baselines() -> None:
    elites = _corner_map(np.array([0.2, 0.9, 0.4]))
    best = mboa.run_method("map-best", elites, _Scripted([0.5]), AdaptationSettings())
    assert best.stopped_by == "single" and best.trials[0].elite == 1
    assert (best.trials[0].mu, best.trials[0].sigma) == (0.9, 1.0)
    robot = _Scripted([0.3])
    none = mboa.run_method("none", elites, robot, AdaptationSettings())
    assert none.stopped_by == "single" and none.trials[0].cell is None and robot.calls == 1
    with pytest.raises(ValueError, match="unknown method"):
        mboa.run_method("bayes", elites, robot, AdaptationSettings())


def test_elites_map_rejects_bad_arrays() -> None:
    good = _corner_map(np.array([0.1, 0.2]))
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


# --- end to end on the simulated robot -----------------------------------------------


@pytest.fixture(scope="module")
def small_map() -> mboa.ElitesMap:
    return _small_map()


def test_adaptation_after_losing_leg_1_beats_no_adaptation(small_map: mboa.ElitesMap) -> None:
    settings = Settings()
    adapted = mboa.run_experiment(small_map, "leg-1", 0, settings, "mboa")
    untouched = mboa.run_experiment(small_map, "leg-1", 0, settings, "none")
    assert adapted.best.valid
    assert adapted.best.performance > untouched.best.performance
    assert 1 <= len(adapted.trials) <= settings.adaptation.max_trials
    # Each trial's performance is the map's fitness of its own path.
    assert adapted.best.performance == pytest.approx(adapted.best.measurement.forward_distance, abs=1e-12)
    assert adapted.trials[0].elite == int(np.argmax(small_map.performance))
    again = mboa.run_experiment(small_map, "leg-1", 0, settings, "mboa")
    assert json.dumps(again.as_dict()) == json.dumps(adapted.as_dict())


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


def _frame(elites: mboa.ElitesMap, fitness: str = "original", unit: str = "m") -> pd.DataFrame:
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
    from ite import map_elites

    maps: dict[str, pd.DataFrame] = {}

    def load_map(path: Path, settings: Settings | None = None) -> pd.DataFrame:
        if Path(path).name not in maps:
            raise FileNotFoundError(f"no fake map {path}")
        return maps[Path(path).name].copy()

    monkeypatch.setattr(map_elites, "load_map", load_map)
    return maps


def test_cli_adapt_scores_trials_with_the_maps_fitness(
    tmp_path: Path, fake_maps: dict, small_map: mboa.ElitesMap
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
    assert cli.ADAPT_METHODS == mboa.METHODS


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
        from ite import map_elites

        frame = map_elites.load_map(built_map)
        if case == "no fitness metadata":
            frame.attrs = {k: v for k, v in frame.attrs.items() if k != "fitness"}
        elif case == "wrong parameter count":
            frame = frame.drop(columns=["p36"])
        else:
            frame = frame.iloc[:0]
        monkeypatch.setattr(map_elites, "load_map", lambda path, settings=None: frame)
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
