"""Maron–Pierce-type fit (seed 002 eqs 16-17) on synthetic data with planted parameters."""

import warnings

import numpy as np
import pytest

from contactnet.errors import ValidationError
from contactnet.rheology import fit_maron_pierce, maron_pierce

PHI = np.linspace(0.50, 0.75, 12)


@pytest.mark.parametrize("phi_m,k,alpha", [(0.787, 0.607, 2.42), (0.826, 0.941, 1.71), (0.64, 1.0, 2.0)])
@pytest.mark.parametrize("criterion", ["log", "linearised"])
def test_exact_data_recovers_planted_parameters(phi_m, k, alpha, criterion):
    phi = np.linspace(0.45, phi_m - 0.03, 10)
    fit = fit_maron_pierce(phi, maron_pierce(phi, phi_m, k, alpha), criterion=criterion)
    assert fit.phi_m == pytest.approx(phi_m, abs=1e-7)
    assert fit.k == pytest.approx(k, rel=1e-6)
    assert fit.alpha == pytest.approx(alpha, abs=1e-6)
    assert fit.log_rms < 1e-8
    assert np.argmin(fit.mse_grid) in np.searchsorted(fit.alpha_grid, [alpha - 0.01, alpha])


def test_fixed_alpha_is_the_linear_fit_of_eq17():
    eta = maron_pierce(PHI, 0.8, 0.7, 2.0)
    fit = fit_maron_pierce(PHI, eta, alpha=2.0)
    assert fit.alpha_fixed and fit.alpha == 2.0 and fit.alpha_err == 0.0
    assert fit.phi_m == pytest.approx(0.8, abs=1e-12) and fit.k == pytest.approx(0.7, rel=1e-10)
    # by hand: the line eta^-1/2 = A + B phi
    b, a = np.polyfit(PHI, eta ** -0.5, 1)
    assert fit.phi_m == pytest.approx(-a / b, rel=1e-12)
    # a wrong exponent gives a different, worse description
    wrong = fit_maron_pierce(PHI, maron_pierce(PHI, 0.787, 0.607, 2.42), alpha=2.0)
    assert wrong.phi_m < 0.787 - 0.01 and wrong.log_rms > 1e-3


def test_noise_estimates_are_unbiased_and_errors_calibrated():
    rng = np.random.default_rng(42)
    truth = dict(phi_m=0.787, k=0.607, alpha=2.42)
    eta = maron_pierce(PHI, **truth)
    est, err = [], []
    for _ in range(150):
        fit = fit_maron_pierce(PHI, eta * np.exp(0.03 * rng.standard_normal(PHI.size)))
        est.append((fit.phi_m, fit.k, fit.alpha))
        err.append((fit.phi_m_err, fit.k_err, fit.alpha_err))
    est, err = np.array(est), np.array(err)
    scatter = est.std(axis=0)
    for j, name in enumerate(("phi_m", "k", "alpha")):
        # bias well inside the scatter
        assert abs(est[:, j].mean() - truth[name]) < 0.3 * scatter[j] + 1e-12, name
        # the reported error describes the realisation-to-realisation scatter
        assert 0.7 < err[:, j].mean() / scatter[j] < 1.4, name
    # 3% noise on 12 points pins phi_m to a few 1e-3
    assert 5e-4 < scatter[0] < 5e-3


def test_optimum_at_range_end_warns():
    eta = maron_pierce(PHI, 0.8, 1.0, 5.0)
    with pytest.warns(RuntimeWarning, match="alpha_range"):
        fit = fit_maron_pierce(PHI, eta, alpha_range=(1.0, 4.0))
    assert fit.alpha == 4.0
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert fit_maron_pierce(PHI, eta, alpha_range=(1.0, 6.0)).alpha == pytest.approx(5.0, abs=1e-6)


def test_model_function():
    assert maron_pierce(0.4, 0.8) == pytest.approx(4.0)
    assert np.isinf(maron_pierce(0.9, 0.8))
    fit = fit_maron_pierce(PHI, maron_pierce(PHI, 0.8, 0.7, 2.2))
    np.testing.assert_allclose(fit.predict(PHI), maron_pierce(PHI, 0.8, 0.7, 2.2), rtol=1e-6)


def test_validation():
    with pytest.raises(ValidationError, match="eta_r"):
        fit_maron_pierce(PHI, np.ones(3))
    with pytest.raises(ValidationError, match="eta_r"):
        fit_maron_pierce(PHI, -np.ones(PHI.size))
    with pytest.raises(ValidationError, match="at least"):
        fit_maron_pierce(PHI[:3], np.ones(3) * 2)
    with pytest.raises(ValidationError, match="distinct"):
        fit_maron_pierce(np.full(5, 0.5), np.arange(1.0, 6.0))
    with pytest.raises(ValidationError, match="criterion"):
        fit_maron_pierce(PHI, maron_pierce(PHI, 0.8), criterion="r2")
