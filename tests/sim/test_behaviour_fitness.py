"""Eq 7, 8 and 10 against values computed by hand."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from ite.sim import behaviour, fitness

PATH = np.array([[1.0, 1.0], [-1.0, 3.0], [0.0, 2.0]])  # x lateral, y forward


def test_original_fitness_is_the_final_forward_displacement():
    assert fitness.original(PATH) == 2.0


def test_modified_fitness_by_hand():
    # 0.6 * max y - 0.4 * mean x^2 = 0.6 * 3 - 0.4 * (1 + 1 + 0) / 3
    assert fitness.modified(PATH) == pytest.approx(1.8 - 0.4 * 2 / 3)
    assert fitness.modified(PATH, w_distance=1.0, w_variance=0.0) == 3.0


def test_lateral_variance_is_mean_square_not_variance_around_the_mean():
    offset = np.array([[0.5, 0.0], [0.5, 1.0]])
    assert behaviour.lateral_variance(offset) == 0.25  # np.var would say 0
    assert behaviour.max_forward(offset) == 1.0
    assert behaviour.forward_distance(offset) == 1.0


def test_fitness_takes_batches_of_paths():
    batch = np.stack([PATH, PATH * 2])[None]  # (1, 2, T, 2)
    assert fitness.original(batch).shape == (1, 2)
    np.testing.assert_allclose(fitness.modified(batch)[0], [1.8 - 0.4 * 2 / 3, 3.6 - 0.4 * 8 / 3])


def test_descriptor_is_each_feet_contact_fraction():
    contacts = np.zeros((4, 6), bool)
    contacts[:, 0] = True  # always down
    contacts[:2, 1] = True  # half the time
    contacts[3, 2] = True  # a quarter
    np.testing.assert_array_equal(behaviour.descriptor(contacts), [1.0, 0.5, 0.25, 0, 0, 0])


def test_fitness_by_name_rejects_unknown_names():
    with pytest.raises(ValueError, match="unknown fitness"):
        fitness.evaluate("fastest", PATH)


paths = arrays(
    np.float64, st.tuples(st.integers(1, 4), st.integers(1, 30), st.just(2)), elements=st.floats(-10, 10)
)


@given(paths)
def test_modified_fitness_never_exceeds_its_distance_term(xy):
    values = fitness.modified(xy)
    assert np.all(values <= 0.6 * behaviour.max_forward(xy) + 1e-12)
    assert np.all(behaviour.lateral_variance(xy) >= 0)
    assert np.all(behaviour.max_forward(xy) >= behaviour.forward_distance(xy))


@given(paths, st.floats(-5, 5))
def test_shifting_sideways_changes_only_the_penalty(xy, dx):
    moved = xy + np.array([dx, 0.0])
    np.testing.assert_allclose(fitness.original(moved), fitness.original(xy))
    np.testing.assert_allclose(behaviour.max_forward(moved), behaviour.max_forward(xy))
