"""M-BOA (ite.adapt.mboa, eq 6 and 11): UCB, random elites, the stop rule and the adaptation loop."""

from __future__ import annotations

import numpy as np
from helpers import Scripted, corner_map, made_trial

from ite.adapt import mboa
from ite.adapt.gp import GaussianProcess, MapPrior, Matern52, gp_posterior
from ite.settings import AdaptationSettings

# --- acquisition --------------------------------------------------------------------------


def test_ucb_picks_the_right_cell_on_a_toy_map() -> None:
    elites = corner_map(np.array([1.0, 0.9, 0.5, 0.95]))
    prior = MapPrior(elites.descriptors, elites.performance)
    gp = GaussianProcess(Matern52(0.1), prior, noise=0.01)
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
    elites = corner_map(np.array([1.0, 0.0]))
    gp = GaussianProcess(Matern52(0.1), MapPrior(elites.descriptors, elites.performance), noise=0.01)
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


# --- stopping criteria and the loop -------------------------------------------------------


def test_ratio_stop_on_constructed_trials() -> None:
    stop = mboa.RatioStop(0.9)
    mu = np.array([0.5, 1.0, 0.2])
    assert not stop([], mu)
    assert not stop([made_trial(1, 0.8999)], mu)
    assert stop([made_trial(1, 0.3), made_trial(2, 0.9)], mu)
    assert not stop([made_trial(1, 0.95, valid=False)], mu)  # a fallen gait cannot be the answer
    assert mboa.MaxTrials(3)([made_trial(i, 0.0) for i in range(1, 4)], mu)
    assert not mboa.MaxTrials(3)([made_trial(i, 0.0) for i in range(1, 3)], mu)


def test_loop_stops_exactly_when_the_ratio_is_reached() -> None:
    # Priors 1.00, 0.99, ...: UCB walks down the map. Trial 4 (elite 3, prior 0.97) gives
    # 0.86 < 0.9 x 0.96; trial 5 gives 0.1 but moves max mu down to 0.95, and
    # 0.86 >= 0.9 x 0.95: the rule must fire on mu after the update, at trial 5.
    elites = corner_map(1.0 - 0.01 * np.arange(40))
    robot = Scripted([0.1, 0.1, 0.1, 0.86, 0.1, 5.0])
    result = mboa.adapt(elites, robot, AdaptationSettings())
    assert (len(result.trials), result.stopped_by) == (5, "ratio")
    assert [t.elite for t in result.trials] == [0, 1, 2, 3, 4]
    assert result.best.index == 4 and result.best.performance == 0.86
    # Checked independently: eq 11 with the from-scratch posterior after each prefix.
    tried = np.array([t.elite for t in result.trials])
    y = np.array([t.performance for t in result.trials])
    holds = []
    for k in range(1, 6):
        mu, _ = gp_posterior(
            elites.descriptors,
            elites.performance,
            elites.descriptors[tried[:k]],
            y[:k],
            elites.performance[tried[:k]],
        )
        holds.append(bool(y[:k].max() >= 0.9 * mu.max()))
    assert holds == [False, False, False, False, True]


def test_loop_stops_at_the_trial_cap_otherwise() -> None:
    elites = corner_map(1.0 - 0.01 * np.arange(40))
    result = mboa.adapt(elites, Scripted([0.0] * 40), AdaptationSettings())
    assert (len(result.trials), result.stopped_by) == (30, "max_trials")
    assert [t.elite for t in result.trials] == list(range(30))
    result = mboa.adapt(elites, Scripted([0.0] * 40), AdaptationSettings(max_trials=7))
    assert (len(result.trials), result.stopped_by) == (7, "max_trials")


def test_fallen_trials_are_recorded_but_never_the_answer() -> None:
    elites = corner_map(np.array([1.0, 0.8, 0.7, 0.6]))
    # Trial 1 falls after a great distance: recorded as measured, entered into the
    # model as 0, so UCB moves on instead of retrying it, and it cannot stop the run.
    robot = Scripted([3.0, 0.75], valid=[False, True])
    result = mboa.adapt(elites, robot, AdaptationSettings())
    assert [t.elite for t in result.trials] == [0, 1]
    assert result.trials[0].performance == 3.0 and not result.trials[0].valid
    assert result.stopped_by == "ratio" and result.best.index == 2
    # Entering falls as measured instead traps the loop on the fallen elite until the cap.
    trapped = mboa.adapt(
        elites, Scripted([3.0] * 30, valid=[False] * 30), AdaptationSettings(fall_performance=1e9)
    )
    assert [t.elite for t in trapped.trials] == [0] * 30 and trapped.stopped_by == "max_trials"
    # With every trial fallen, the best of them is the answer.
    assert mboa.best_trial([made_trial(1, 0.1, False), made_trial(2, 0.4, False)]).index == 2
    assert mboa.best_trial([made_trial(1, 0.9, False), made_trial(2, -0.1, True)]).index == 2
