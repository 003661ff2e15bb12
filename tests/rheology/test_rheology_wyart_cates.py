"""Wyart–Cates model: seed 001 known answers, fold analysis, limits and derivatives."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from contactnet.errors import ValidationError
from contactnet.rheology import CallableFraction, ExponentialFraction, Regime, WyartCates

SEED001 = dict(alpha_0=0.2205, alpha_mu=0.4850, phi_j0=0.6470, phi_jmu=0.5815, sigma_star=1.87)


@pytest.fixture(scope="module")
def wc():
    return WyartCates(**SEED001)


def test_critical_point_matches_seed001(wc):
    phi_c, sigma_c, rate_c = wc.critical_point()
    # seed 001 section II: phi_c^MF ~ 0.552, rate_c^MF ~ 0.0296
    assert abs(phi_c - 0.552) < 5e-4
    assert abs(rate_c - 0.0296) < 2e-4
    # regression against the converged values of this implementation
    assert phi_c == pytest.approx(0.5521233051, abs=1e-9)
    assert sigma_c == pytest.approx(2.26783929, rel=1e-7)
    assert rate_c == pytest.approx(0.0295030683, rel=1e-8)


def test_critical_point_is_a_double_root(wc):
    phi_c, sigma_c, _ = wc.critical_point()
    assert abs(wc.log_slope(phi_c, sigma_c)) < 1e-12
    h = 1e-4 * sigma_c
    second = (wc.rate_derivative(phi_c, sigma_c + h) - wc.rate_derivative(phi_c, sigma_c - h)) / (2 * h)
    assert abs(second) < 1e-8
    sig = np.geomspace(1e-2, 1e3, 5000)
    assert np.all(wc.rate_derivative(phi_c, sig) >= -1e-14)
    assert wc.fixed_points(phi_c - 1e-5).size == 0
    fp = wc.fixed_points(phi_c + 1e-5)
    assert fp.size == 2 and fp[0] < sigma_c < fp[1]


def test_bisection_agrees_with_fold(wc):
    a = wc.critical_point()
    b = wc.critical_point(tol=1e-10, method="bisection")
    assert b.phi_c == pytest.approx(a.phi_c, abs=1e-9)
    assert b.sigma_c == pytest.approx(a.sigma_c, rel=1e-3)
    assert b.rate_c == pytest.approx(a.rate_c, rel=1e-7)


def test_rate_derivative_against_finite_differences(wc):
    rng = np.random.default_rng(3)
    phi = rng.uniform(0.45, 0.57, 50)
    sig = np.exp(rng.uniform(np.log(0.05), np.log(50.0), 50))
    h = 1e-6 * sig
    fd = (wc.rate(phi, sig + h) - wc.rate(phi, sig - h)) / (2 * h)
    np.testing.assert_allclose(wc.rate_derivative(phi, sig), fd, rtol=1e-6, atol=1e-12)
    np.testing.assert_allclose(wc.rate(phi, sig) * wc.viscosity(phi, sig), sig, rtol=1e-12)


def test_rate_independent_limits(wc):
    phi = np.array([0.40, 0.50, 0.55])
    np.testing.assert_allclose(wc.viscosity(phi, 1e-3), 0.2205 / (0.647 - phi) ** 2, rtol=1e-12)
    np.testing.assert_allclose(wc.viscosity(phi, 1e7), 0.4850 / (0.5815 - phi) ** 2, rtol=1e-5)
    assert np.isinf(wc.viscosity(0.60, 1e3)) and wc.rate(0.60, 1e3) == 0.0
    assert np.isinf(wc.viscosity(0.65, 1e-3))


def test_scalars_stay_scalars(wc):
    assert np.ndim(wc.viscosity(0.5, 1.0)) == 0
    assert np.shape(wc.rate([0.5, 0.52], 1.0)) == (2,)


def test_regimes(wc):
    assert wc.regime(0.54) == Regime.CST == "CST"
    assert wc.regime(0.552) == "CST"
    assert wc.regime(0.56) == "DST"
    assert wc.regime(0.58) == "DST"
    assert wc.regime(0.60) == "shear jamming"
    assert wc.regime(0.65) == Regime.JAMMED


def test_fixed_points_are_turning_points(wc):
    for phi in (0.555, 0.57, 0.58):
        fp = wc.fixed_points(phi)
        assert fp.size == 2
        np.testing.assert_allclose(wc.log_slope(phi, fp), 0.0, atol=1e-10)
        np.testing.assert_allclose(wc.fold_fraction(fp), phi, atol=1e-12)
    # shear jamming: one maximum of the rate before it falls to zero
    assert wc.fixed_points(0.60).size == 1


def test_s_shaped_flow_curve_and_multiple_stresses(wc):
    fc = wc.flow_curve(0.56)
    assert fc.unstable.any() and fc.stable.any() and not fc.jammed.any()
    lo, hi = wc.fixed_points(0.56)
    assert np.all((fc.sigma[fc.unstable] > lo) & (fc.sigma[fc.unstable] < hi))
    r_top, r_bottom = wc.rate(0.56, lo), wc.rate(0.56, hi)  # local max and min of the rate
    roots = wc.stress_at_rate(0.56, 0.5 * (r_top + r_bottom))
    assert roots.size == 3
    np.testing.assert_allclose(wc.rate(0.56, roots), 0.5 * (r_top + r_bottom), rtol=1e-10)
    chi = wc.susceptibility(0.56, roots)
    assert chi[0] > 0 and chi[1] < 0 and chi[2] > 0
    assert wc.stress_at_rate(0.54, 0.02).size == 1
    sj = wc.flow_curve(0.60)
    assert sj.jammed[-1] and not sj.jammed[0]


def test_susceptibility_exponents_tend_to_two_thirds(wc):
    tiny = wc.susceptibility_fit(window=(1e-11, 1e-9))
    assert abs(tiny.above - 2 / 3) < 2e-3 and abs(tiny.below - 2 / 3) < 2e-3
    # finite windows: above < 2/3 < below, the gap growing with the window
    gaps = []
    for w in [(1e-9, 1e-7), (1e-7, 1e-5), (1e-5, 1e-3)]:
        fit = wc.susceptibility_fit(window=w, n=20)
        assert fit.above < 2 / 3 < fit.below
        gaps.append(fit.below - fit.above)
    assert gaps[0] < gaps[1] < gaps[2]


def test_susceptibility_exponents_near_seed001(wc):
    b = wc.susceptibility_exponents()
    above, below = b
    # seed 001: 0.680 above, 0.653 below (finite-range fit); both within 0.02 of ours
    assert abs(above - 0.680) < 0.02 and abs(below - 0.653) < 0.02
    assert above == b.above and below == b.below


def test_user_supplied_fraction_gives_same_critical_point(wc):
    numeric = WyartCates(**SEED001, f=lambda s: np.exp(-1.87 / s))
    assert isinstance(numeric.f, CallableFraction)
    a, b = wc.critical_point(), numeric.critical_point()
    assert b.phi_c == pytest.approx(a.phi_c, abs=1e-7)
    assert b.rate_c == pytest.approx(a.rate_c, rel=1e-5)


def test_stretched_fraction_derivatives():
    f = ExponentialFraction(2.0, beta=1.7)
    s = np.geomspace(0.3, 30, 20)
    num = CallableFraction(lambda x: np.exp(-(2.0 / x) ** 1.7))
    for exact, approx in zip(f.log_derivatives(s), num.log_derivatives(s)):
        np.testing.assert_allclose(exact, approx, atol=1e-7)


def test_frictional_fraction_changes_the_critical_point():
    steep = WyartCates(**{**SEED001}, f=ExponentialFraction(1.87, beta=2.0))
    assert steep.critical_point().phi_c < WyartCates(**SEED001).critical_point().phi_c


def test_validation_errors():
    with pytest.raises(ValidationError, match="phi_jmu"):
        WyartCates(0.2, 0.5, 0.58, 0.65, 1.0)
    with pytest.raises(ValidationError, match="sigma_star"):
        WyartCates(0.2, 0.5, 0.65, 0.58, -1.0)
    wc = WyartCates(**SEED001)
    with pytest.raises(ValidationError, match="sigma"):
        wc.viscosity(0.5, -1.0)
    with pytest.raises(ValidationError, match="method"):
        wc.critical_point(method="newton")
    with pytest.raises(ValidationError, match="window"):
        wc.susceptibility_fit(window=(1e-3, 1e-5))


@settings(max_examples=15, deadline=None)
@given(alpha_0=st.floats(0.1, 1.0), ratio=st.floats(1.0, 4.0), phi_j0=st.floats(0.6, 0.7),
       gap=st.floats(0.03, 0.1), sigma_star=st.floats(0.1, 10.0))
def test_fold_and_bisection_agree_for_random_parameters(alpha_0, ratio, phi_j0, gap, sigma_star):
    wc = WyartCates(alpha_0, alpha_0 * ratio, phi_j0, phi_j0 - gap, sigma_star)
    fold = wc.critical_point()
    bis = wc.critical_point(tol=1e-10, method="bisection")
    assert abs(fold.phi_c - bis.phi_c) < 1e-8
    assert fold.phi_c < wc.phi_jmu
    assert abs(wc.log_slope(fold.phi_c, fold.sigma_c)) < 1e-9
    assert wc.fixed_points(fold.phi_c - 1e-4).size == 0
    assert wc.fixed_points(fold.phi_c + 1e-4).size == 2


def test_no_critical_point_when_friction_thickens_at_every_phi():
    from contactnet.errors import ContactnetError

    # alpha_mu >> alpha_0: the rate decreases with stress near sigma* whatever phi is
    wc = WyartCates(0.01, 10.0, 0.647, 0.58, 1.0)
    assert np.all(wc.log_slope(0.1, np.array([0.4, 0.5, 0.6])) < 0)
    with pytest.raises(ContactnetError, match="every phi"):
        wc.critical_point()
