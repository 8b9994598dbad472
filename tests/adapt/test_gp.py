"""The Gaussian process of M-BOA (ite.adapt.gp, eq 1-5): kernel, posterior, incremental updates."""

from __future__ import annotations

import math

import numpy as np
import pytest
from sklearn.gaussian_process import GaussianProcessRegressor
from sklearn.gaussian_process.kernels import Matern

from ite.adapt import gp


def test_matern52_closed_form_and_sklearn() -> None:
    kernel = gp.Matern52(0.1)
    assert kernel.of_distance(0.0) == 1.0
    s = math.sqrt(5.0)
    assert kernel.of_distance(0.1) == pytest.approx((1 + s + 5 / 3) * math.exp(-s), rel=1e-14)
    rng = np.random.default_rng(1)
    a, b = rng.random((7, 6)), rng.random((5, 6))
    expected = Matern(length_scale=0.1, nu=2.5)(a, b)
    np.testing.assert_allclose(kernel(a, b), expected, rtol=0, atol=1e-14)
    with pytest.raises(ValueError, match="length scale"):
        gp.Matern52(0.0)


@pytest.mark.parametrize(("t", "length_scale", "noise"), [(1, 0.1, 0.01), (8, 0.4, 0.001), (30, 0.1, 0.01)])
def test_gp_posterior_matches_sklearn_on_residuals(t: int, length_scale: float, noise: float) -> None:
    rng = np.random.default_rng(t)
    X = rng.random((400, 6))
    prior = rng.normal(0.3, 0.2, 400)
    tried = rng.choice(400, t, replace=False)
    y = prior[tried] + rng.normal(0, 0.3, t)
    mu, sigma = gp.gp_posterior(X, prior, X[tried], y, prior[tried], length_scale, noise)

    kernel = Matern(length_scale=length_scale, length_scale_bounds="fixed", nu=2.5)
    reference = GaussianProcessRegressor(kernel=kernel, alpha=noise, optimizer=None, normalize_y=False)
    reference.fit(X[tried], y - prior[tried])
    residual, std = reference.predict(X, return_std=True)
    np.testing.assert_allclose(mu, prior + residual, rtol=0, atol=1e-8)
    np.testing.assert_allclose(sigma, std, rtol=0, atol=1e-8)


def test_gp_posterior_without_trials_is_the_prior() -> None:
    rng = np.random.default_rng(2)
    X, prior = rng.random((50, 6)), rng.normal(size=50)
    mu, sigma = gp.gp_posterior(X, prior, np.empty((0, 6)), np.empty(0), np.empty(0))
    np.testing.assert_array_equal(mu, prior)
    np.testing.assert_array_equal(sigma, np.ones(50))


def test_gp_posterior_rejects_bad_input() -> None:
    X, prior = np.zeros((3, 6)), np.zeros(3)
    with pytest.raises(ValueError, match="prior_mean"):
        gp.gp_posterior(X, np.zeros(4), X[:1], np.zeros(1), np.zeros(1))
    with pytest.raises(ValueError, match="X_obs"):
        gp.gp_posterior(X, prior, np.zeros((1, 5)), np.zeros(1), np.zeros(1))
    with pytest.raises(ValueError, match="y_obs"):
        gp.gp_posterior(X, prior, X[:2], np.zeros(1), np.zeros(2))
    with pytest.raises(ValueError, match="NaN"):
        gp.gp_posterior(X, prior, X[:1], np.array([np.nan]), np.zeros(1))
    with pytest.raises(ValueError, match="noise"):
        gp.gp_posterior(X, prior, X[:1], np.zeros(1), np.zeros(1), noise=0.0)


def test_incremental_gp_equals_gp_posterior_with_repeated_trials() -> None:
    rng = np.random.default_rng(3)
    X, prior = rng.random((300, 6)), rng.normal(size=300)
    model = gp.GaussianProcess(gp.Matern52(0.3), gp.MapPrior(X, prior), noise=0.01, capacity=2)
    tried = [5, 17, 5, 200, 17, 42]  # repeats, and more trials than the capacity
    y = rng.normal(size=len(tried))
    for elite, value in zip(tried, y, strict=True):
        model.add(elite, float(value))
    mu, sigma = gp.gp_posterior(X, prior, X[tried], y, prior[tried], 0.3, 0.01)
    np.testing.assert_allclose(model.mean, mu, rtol=0, atol=1e-10)
    np.testing.assert_allclose(model.sigma, sigma, rtol=0, atol=1e-10)
    np.testing.assert_array_equal(model.observed, tried)
