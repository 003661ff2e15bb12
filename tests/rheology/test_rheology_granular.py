"""S-shaped granular constitutive model (seed 000): critical point, unstable and jammed regions."""

import numpy as np
import pytest

from contactnet.errors import ValidationError
from contactnet.rheology import GranularFlowCurve, GranularPhaseDiagram

B, C = 1.3, 0.7


def test_critical_point_is_a_vertical_inflection():
    a_c, sigma_c, rate_c = GranularFlowCurve.critical_point_for(B, C)
    assert sigma_c == pytest.approx(B / (6 * C))
    m = GranularFlowCurve(a_c, B, C)
    assert m.rate(sigma_c) == pytest.approx(rate_c, rel=1e-14)
    assert abs(m.rate_derivative(sigma_c)) < 1e-14
    assert abs(m.rate_second_derivative(sigma_c)) < 1e-12
    sig = np.geomspace(1e-4, 10, 2000)
    assert np.all(m.rate_derivative(sig) >= -1e-12)
    assert m.is_monotonic and m.unstable_region() is None
    below = GranularFlowCurve(a_c * (1 - 1e-6), B, C)
    assert not below.is_monotonic and below.unstable_region() is not None


def test_unstable_region_bounds():
    a_c = GranularFlowCurve.critical_point_for(B, C).a_c
    widths = []
    for a in (0.5 * a_c, 0.9 * a_c, 0.99 * a_c):
        m = GranularFlowCurve(a, B, C)
        lo, hi = m.unstable_region()
        np.testing.assert_allclose(m.rate_derivative([lo, hi]), 0.0, atol=1e-12)
        inside = np.linspace(lo, hi, 50)[1:-1]
        assert np.all(m.rate_derivative(inside) < 0)
        assert m.rate_derivative(0.5 * lo) > 0 and m.rate_derivative(2 * hi) > 0
        widths.append(hi - lo)
    assert widths[0] > widths[1] > widths[2] > 0


def test_yield_stress_between_phi_sigma_and_phi_eta():
    a_sigma = GranularFlowCurve.yield_threshold_for(B, C)
    a_c = GranularFlowCurve.critical_point_for(B, C).a_c
    assert 0 < a_sigma < a_c
    assert GranularFlowCurve(a_sigma * 1.001, B, C).jammed_region() is None
    assert GranularFlowCurve(a_sigma * 1.001, B, C).yield_stress == 0.0
    near = GranularFlowCurve(a_sigma * (1 - 1e-8), B, C)
    assert near.yield_stress == pytest.approx(B / (3 * C), rel=1e-3)
    assert GranularFlowCurve(0.0, B, C).yield_stress == pytest.approx(B / C, rel=1e-12)
    m = GranularFlowCurve(0.5 * a_sigma, B, C)
    s1, s2 = m.jammed_region()
    np.testing.assert_allclose(m.rate([s1, s2]), 0.0, atol=1e-12)
    assert m.rate(0.5 * (s1 + s2)) < 0 and m.rate(0.5 * s1) > 0
    ys = [GranularFlowCurve(a, B, C).yield_stress for a in np.linspace(0.9 * a_sigma, 0.0, 5)]
    assert np.all(np.diff(ys) > 0)


def test_viscosity_divergence_at_phi_eta():
    sig = 1e-12  # Bagnold regime: b sqrt(sigma) << a
    etas = [GranularFlowCurve(a, B, C).viscosity(sig) for a in (1e-1, 1e-2, 1e-3)]
    np.testing.assert_allclose(np.array(etas) * np.array([1e-1, 1e-2, 1e-3]), np.sqrt(sig), rtol=1e-2)
    assert np.isinf(GranularFlowCurve(0.0, B, C).viscosity(0.5 * B / C))


def test_stress_at_rate_roots():
    a_c = GranularFlowCurve.critical_point_for(B, C).a_c
    m = GranularFlowCurve(0.8 * a_c, B, C)
    lo, hi = m.unstable_region()
    r = 0.5 * (m.rate(lo) + m.rate(hi))
    roots = m.stress_at_rate(r)
    assert roots.size == 3 and roots[0] < lo < roots[1] < hi < roots[2]
    np.testing.assert_allclose(m.rate(roots), r, rtol=1e-10)
    assert GranularFlowCurve(2 * a_c, B, C).stress_at_rate(r).size == 1


def test_phase_diagram_ordering_and_regimes():
    d = GranularPhaseDiagram(b=B, c=C, phi_eta=0.84, a_slope=5.0)
    assert d.phi_c < d.phi_sigma < d.phi_eta
    assert d.flow_curve(d.phi_c).a == pytest.approx(d.critical_point.a_c)
    assert d.regime(d.phi_c - 0.01) == "continuous"
    assert d.regime(0.5 * (d.phi_c + d.phi_sigma)) == "discontinuous"
    assert d.regime(0.5 * (d.phi_sigma + d.phi_eta)) == "yield stress"
    assert d.regime(0.85) == "jammed"
    assert d.spinodal(d.phi_c - 0.01) is None and d.spinodal(d.phi_c + 0.01) is not None
    frictionless = GranularPhaseDiagram(b=0.0, c=C, phi_eta=0.84)
    assert frictionless.regime(0.83) == "continuous"
    assert GranularFlowCurve(0.1, 0.0, C).is_monotonic


def test_validation():
    with pytest.raises(ValidationError, match="'c'"):
        GranularFlowCurve(0.1, 1.0, 0.0)
    with pytest.raises(ValidationError, match="'b'"):
        GranularFlowCurve(0.1, -1.0, 1.0)
    with pytest.raises(ValidationError, match="sigma"):
        GranularFlowCurve(0.1, 1.0, 1.0).rate(-1.0)
