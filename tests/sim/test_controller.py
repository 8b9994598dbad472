"""Eq 9: square wave, duty cycle, phase shift, smoothing, layouts, tripod."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from ite.sim import controller
from ite.sim.controller import GRID, joint_signals, joint_targets, smooth, square_wave, tripod

grid_values = st.sampled_from(list(GRID))


def test_grid_is_twenty_one_steps_of_005():
    assert len(GRID) == 21
    assert GRID[0] == 0.0 and GRID[-1] == 1.0
    np.testing.assert_allclose(np.diff(GRID), 0.05)


def test_square_wave_duty_half_is_high_for_first_100_samples():
    wave = square_wave(0.8, 0.0, 0.5)
    assert wave.shape == (200,)
    np.testing.assert_array_equal(wave[:100], 0.8)
    np.testing.assert_array_equal(wave[100:], -0.8)


@pytest.mark.parametrize(("duty", "high"), [(0.0, 0), (0.05, 10), (0.35, 70), (0.25, 50), (1.0, 200)])
def test_duty_cycle_sets_the_number_of_high_samples(duty, high):
    wave = square_wave(1.0, 0.0, duty)
    assert np.count_nonzero(wave > 0) == high
    # The high part comes first when the phase is zero.
    assert np.all(wave[:high] == 1.0)


def test_phase_advances_the_wave_as_in_eq_9():
    # Eq 9 with phi = 0.25 T, tau = 0.5: high when m(t) > 0.75 T or m(t) < 0.25 T.
    wave = square_wave(1.0, 0.25, 0.5)
    t = np.arange(200)
    expected = np.where((t >= 150) | (t < 50), 1.0, -1.0)
    np.testing.assert_array_equal(wave, expected)


def test_phase_is_floored_to_whole_samples():
    # floor(200 * 0.05) = 10 samples: the rising edge moves from 0 to 190.
    wave = square_wave(1.0, 0.05, 0.5)
    assert wave[189] == -1.0 and wave[190] == 1.0 and wave[89] == 1.0 and wave[90] == -1.0


def test_zero_amplitude_is_a_flat_signal():
    np.testing.assert_array_equal(square_wave(0.0, 0.3, 0.7), 0.0)


def test_smoothing_kernel_value_at_an_edge_by_hand():
    # At the first high sample of a long high run, the 20 low samples to the
    # left cancel 20 of the 21 high ones: what remains is the kernel's centre
    # weight, 1 / sum_k exp(-k^2 / (2 sigma^2)) over k = -20..20.
    k = np.arange(-20, 21)
    centre = 1.0 / np.exp(-(k**2) / (2 * 6.6**2)).sum()
    smoothed = smooth(square_wave(1.0, 0.0, 0.5))
    assert smoothed[0] == pytest.approx(centre, rel=1e-12)
    assert smoothed[50] == pytest.approx(1.0, abs=1e-12)  # more than 20 samples from either edge
    assert smoothed[150] == pytest.approx(-1.0, abs=1e-12)


@given(amplitude=grid_values, phase=grid_values, duty=grid_values, shift=st.integers(0, 199))
def test_smoothing_keeps_the_period_bounds_and_mean(amplitude, phase, duty, shift):
    wave = square_wave(amplitude, phase, duty)
    smoothed = smooth(wave)
    # Circular: smoothing commutes with a rotation of the period.
    np.testing.assert_allclose(smooth(np.roll(wave, shift)), np.roll(smoothed, shift), atol=1e-12)
    assert np.all(smoothed <= amplitude + 1e-12) and np.all(smoothed >= -amplitude - 1e-12)
    assert smoothed.mean() == pytest.approx(wave.mean(), abs=1e-12)


def test_tripod_alternates_odd_and_even_legs_half_a_period_apart():
    signals = joint_signals(tripod()[None])[0]  # (6 legs, 3 joints, 200)
    for leg in range(6):
        partner = (leg + 1) % 6
        np.testing.assert_allclose(signals[leg], np.roll(signals[partner], 100, axis=-1), atol=1e-12)
    np.testing.assert_allclose(signals[0], signals[2])
    np.testing.assert_allclose(signals[0], signals[4])


def test_36_layout_ankle_mirrors_knee_with_opposite_sign():
    params = controller.random_gaits(np.random.default_rng(3), 4)
    targets = joint_targets(params, "36").reshape(4, 200, 6, 3)
    np.testing.assert_allclose(targets[..., 2], -targets[..., 1])
    # Hips reach at most pi/8, knees pi/4.
    assert np.abs(targets[..., 0]).max() <= np.pi / 8 + 1e-12
    assert np.abs(targets[..., 1]).max() <= np.pi / 4 + 1e-12


def test_54_layout_drives_every_joint_on_its_own():
    params = np.zeros((1, 54))
    params[0, 3 * 2 : 3 * 2 + 3] = (1.0, 0.0, 0.5)  # leg 1's ankle only
    targets = joint_targets(params, "54")[0]
    assert np.abs(targets[:, 2]).max() > 0.7
    assert np.all(targets[:, [0, 1]] == 0) and np.all(targets[:, 3:] == 0)


def test_tripod_in_54_layout_matches_36():
    in_54 = joint_targets(tripod("54")[None], "54")
    np.testing.assert_allclose(in_54, joint_targets(tripod("36")[None], "36"))


def test_random_gaits_lie_on_the_grid():
    gaits = controller.random_gaits(np.random.default_rng(0), 100, "54")
    assert gaits.shape == (100, 54)
    assert np.all(np.isin(gaits, GRID))


@pytest.mark.parametrize(
    ("params", "message"),
    [
        (np.zeros((2, 35)), "36 parameters"),
        (np.full((1, 36), np.nan), "NaN"),
        (np.full((1, 36), 1.5), "outside"),
        (np.full((1, 36), -0.1), "outside"),
    ],
)
def test_check_params_names_the_problem(params, message):
    with pytest.raises(ValueError, match=message):
        controller.check_params(params)


def test_unknown_layout_is_rejected():
    with pytest.raises(ValueError, match="layout"):
        controller.n_params("48")


@given(st.lists(st.tuples(grid_values, grid_values, grid_values), min_size=12, max_size=12))
def test_joint_signals_equal_smoothing_each_square_wave(triples):
    params = np.array(triples).reshape(1, 36)
    grouped = params.reshape(6, 2, 3)
    direct = smooth(square_wave(grouped[..., 0], grouped[..., 1], grouped[..., 2]))
    np.testing.assert_allclose(joint_signals(params)[0, :, :2], direct, atol=1e-12)
