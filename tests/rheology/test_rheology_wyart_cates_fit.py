"""Fitting Wyart–Cates to (phi, sigma, eta_r) data: planted parameters, noise, f(sigma)."""

import numpy as np
import pytest

from contactnet.errors import ValidationError
from contactnet.rheology import ExponentialFraction, WyartCates, fit_frictional_fraction, fit_wyart_cates

TRUE = WyartCates(0.2205, 0.4850, 0.6470, 0.5815, 1.87)
PHI, SIG = (a.ravel() for a in np.meshgrid(np.linspace(0.40, 0.55, 7), [0.005, 0.5, 1.5, 3.0, 6.0, 1e4]))


def test_exact_data_with_measured_fraction():
    fit = fit_wyart_cates(PHI, SIG, TRUE.viscosity(PHI, SIG), low_stress_max=0.01, high_stress_min=1e3,
                          frictional_fraction=TRUE.frictional_fraction(SIG))
    assert fit.n_low == 7 and fit.n_high == 7 and fit.sigma_star_source == "frictional_fraction"
    assert fit.alpha_0 == pytest.approx(0.2205, rel=1e-9) and fit.phi_j0 == pytest.approx(0.647, abs=1e-12)
    # f(1e4) = 0.99981 leaves a 1e-5 bias on the frictional branch
    assert fit.phi_jmu == pytest.approx(0.5815, abs=3e-5) and fit.alpha_mu == pytest.approx(0.485, rel=1e-3)
    assert fit.sigma_star == pytest.approx(1.87, rel=1e-9)
    model = fit.model
    assert model.critical_point().phi_c == pytest.approx(TRUE.critical_point().phi_c, abs=1e-4)


def test_sigma_star_from_viscosities_alone():
    fit = fit_wyart_cates(PHI, SIG, TRUE.viscosity(PHI, SIG), low_stress_max=0.01, high_stress_min=1e3)
    assert fit.sigma_star_source == "viscosity"
    assert fit.sigma_star == pytest.approx(1.87, rel=2e-3)
    assert fit.log_rms < 2e-3


def test_noisy_data_recovers_parameters_within_errors():
    rng = np.random.default_rng(7)
    eta = TRUE.viscosity(PHI, SIG) * np.exp(0.02 * rng.standard_normal(PHI.size))
    f = np.clip(TRUE.frictional_fraction(SIG) + 0.01 * rng.standard_normal(PHI.size), 0, 1)
    fit = fit_wyart_cates(PHI, SIG, eta, low_stress_max=0.01, high_stress_min=1e3, frictional_fraction=f)
    for name, true in [("alpha_0", 0.2205), ("phi_j0", 0.647), ("alpha_mu", 0.485), ("phi_jmu", 0.5815),
                       ("sigma_star", 1.87)]:
        value, err = getattr(fit, name), getattr(fit, name + "_err")
        assert 0 < err < 0.05 * true, name
        assert abs(value - true) < 4 * err + 3e-5, name


def test_fit_frictional_fraction_with_stretching():
    s = np.geomspace(0.1, 100, 40)
    f = ExponentialFraction(1.2, beta=0.7)(s)
    res = fit_frictional_fraction(s, f, fit_beta=True)
    assert res.sigma_star == pytest.approx(1.2, rel=1e-7) and res.beta == pytest.approx(0.7, rel=1e-7)
    plain = fit_frictional_fraction(s, f)
    assert plain.beta == 1.0 and plain.rms > 1e-3


def test_errors():
    eta = TRUE.viscosity(PHI, SIG)
    with pytest.raises(ValidationError, match="low"):
        fit_wyart_cates(PHI, SIG, eta, low_stress_max=1e-4, high_stress_min=1e3)
    with pytest.raises(ValidationError, match="below"):
        fit_wyart_cates(PHI, SIG, eta, low_stress_max=10.0, high_stress_min=1.0)
    with pytest.raises(ValidationError, match="sigma"):
        fit_wyart_cates(PHI, SIG[:-1], eta, low_stress_max=0.01, high_stress_min=1e3)
    with pytest.raises(ValidationError, match="fraction"):
        fit_frictional_fraction([1.0, 2.0], [0.0, 1.0])
