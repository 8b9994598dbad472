"""MAP-Elites (ite.qd.map_elites): insertion rules, the loop's phases and variation."""

import numpy as np
import pytest
from helpers import SHORT, fake_evaluation, quick, run_fake
from hypothesis import given, settings
from hypothesis import strategies as st

from ite.qd import map_elites as me
from ite.qd.maps import cell_index
from ite.sim.controller import GRID, random_gaits, tripod
from ite.sim.simulation import make_evaluator

# --- insertion rules ----------------------------------------------------------------------


def offer(m: me.MapElites, params, fitness, descriptor, valid, measures=None) -> np.ndarray:
    """Insert with all-zero path measures unless given: the rules under test ignore them."""
    measures = np.zeros((len(params), 3)) if measures is None else measures
    return m.insert(params, fitness, descriptor, valid, measures)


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
    assert offer(m, a[None], [0.2], d[None], [True]).tolist() == [2]  # empty cell: taken
    assert offer(m, b[None], [0.3], d[None], [True]).tolist() == [1]  # better: replaces
    np.testing.assert_array_equal(only_elite(m)[0], b)
    assert offer(m, c[None], [0.1], d[None], [True]).tolist() == [0]  # worse: rejected
    assert offer(m, e[None], [0.3], d[None], [True]).tolist() == [0]  # equal: the occupant stays
    np.testing.assert_array_equal(only_elite(m)[0], b)
    assert offer(m, bad[None], [9.0], d[None], [False]).tolist() == [-1]  # invalid: never enters
    assert offer(m, bad[None], [9.0], np.zeros((1, 6)), [False]).tolist() == [-1]  # not even an empty cell
    assert offer(m, bad[None], [np.nan], np.zeros((1, 6)), [True]).tolist() == [-1]
    assert only_elite(m) == (pytest.approx(b), 0.3)
    assert m.summary()["elites"] == 1


def test_a_batch_inserts_as_if_one_at_a_time_in_order():
    m = me.MapElites("original", seed=0, settings=quick())
    params = gaits(4)
    d = np.tile(np.full(6, 0.25), (4, 1))
    offer(m, params, [0.1, 0.4, 0.4, 0.2], d, np.ones(4, bool))
    best, fitness = only_elite(m)
    np.testing.assert_array_equal(best, params[1])  # the best; the first of two equals
    assert fitness == 0.4


def test_the_path_measures_ride_with_their_elite():
    m = me.MapElites("original", seed=0, settings=quick())
    d = np.tile(np.full(6, 0.5), (3, 1))
    measures = np.array([[0.1, 0.2, 0.003], [0.4, 0.5, 0.006], [0.7, 0.8, 0.009]])
    offer(m, gaits(3), [0.1, 0.4, 0.2], d, np.ones(3, bool), measures)
    np.testing.assert_array_equal(m.elites()["measures"], measures[[1]])
    frame = m.to_frame()
    assert frame[["forward_distance", "max_forward", "lateral_variance"]].values.tolist() == [
        [0.4, 0.5, 0.006]
    ]
    with pytest.raises(ValueError, match="3 measures"):
        m.insert(gaits(1), [0.1], d[:1], [True], np.zeros((1, 2)))


def test_tell_records_the_measures_of_each_path():
    m = me.MapElites("original", seed=0, settings=quick(random_init=2))
    m.ask(2)
    result = fake_evaluation(np.array([[0.0] * 6, [1.0] * 6]), [0.3, 0.5])
    result.path[:, 10, 0] = [0.2, -0.1]  # some sideways drift in one sample of 100
    m.tell(result)
    np.testing.assert_array_equal(m.elites()["measures"][:, 0], [0.3, 0.5])
    np.testing.assert_allclose(m.elites()["measures"][:, 2], [0.04 / 100, 0.01 / 100])
    np.testing.assert_array_equal(me.path_measures(result), m.elites()["measures"])


def test_null_performance_zero_keeps_non_positive_fitness_out():
    d = np.vstack([np.zeros(6), np.ones(6), np.full(6, 0.5)])
    for reading, expected in (("empty", [2, 2, 2]), ("zero", [-1, -1, 2])):
        m = me.MapElites("original", seed=0, settings=quick(null_performance=reading))
        assert offer(m, gaits(3), [-0.1, 0.0, 0.1], d, np.ones(3, bool)).tolist() == expected


def test_tell_uses_validity_descriptor_and_the_named_fitness():
    m = me.MapElites("original", seed=0, settings=quick(random_init=2))
    params = m.ask(3)
    d = np.array([[0.0] * 6, [0.5] * 6, [1.0] * 6])
    status = m.tell(fake_evaluation(d, [0.3, -0.2, 0.5], valid=[True, True, False]))
    assert status.tolist() == [2, 2, -1] and m.evaluations == 3
    elites = m.elites()
    np.testing.assert_array_equal(elites["cell"], cell_index(d[:2]))
    np.testing.assert_array_equal(elites["params"], params[:2])
    np.testing.assert_array_equal(elites["fitness"], [0.3, -0.2])


# --- the loop's phases --------------------------------------------------------------------


def hamming_to_nearest(params: np.ndarray, elites: np.ndarray) -> np.ndarray:
    return np.min(np.sum(params[:, None, :] != elites[None, :, :], axis=-1), axis=1)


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


# --- variation ----------------------------------------------------------------------------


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
