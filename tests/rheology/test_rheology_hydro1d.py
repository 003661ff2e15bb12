"""1D hydrodynamic model (seed 000): growth of small perturbations against linear stability."""

import numpy as np
import pytest

from contactnet.errors import ValidationError
from contactnet.rheology import GranularFlowCurve, linear_growth_rates, simulate_hydrodynamic_1d

MODEL = GranularFlowCurve(0.4, 1.0, 1.0)  # a < a_c = 0.544: unstable for 0.0492 < sigma < 0.3244


def measured_rate(res, mode=1):
    amp = res.mode_amplitude(mode)
    assert np.all(amp * amp[0] > 0), "mode amplitude changed sign: not a pure exponential"
    return np.polyfit(res.t, np.log(np.abs(amp)), 1)[0]


@pytest.mark.parametrize("boundary,length", [("stress", 400.0), ("periodic", 800.0)])
def test_unstable_growth_matches_linear_stability(boundary, length):
    sigma0 = 0.15
    assert MODEL.rate_derivative(sigma0) < 0
    res = simulate_hydrodynamic_1d(MODEL, sigma0, 600.0, length=length, n=64, boundary=boundary)
    omega = linear_growth_rates(MODEL, sigma0, res.wavenumber(1))[0]
    assert omega.imag == 0 and omega.real > 0
    got = measured_rate(res)
    assert got == pytest.approx(omega.real, rel=1e-3)
    # continuum wavenumber: the discretisation error is small but visible
    assert got == pytest.approx(linear_growth_rates(MODEL, sigma0, res.wavenumber(1, discrete=False))[0].real,
                                rel=1e-2)
    assert abs(res.mode_amplitude()[-1]) > 20 * abs(res.mode_amplitude()[0])


def test_stable_branch_decays_at_the_predicted_rate():
    sigma0 = 0.5
    assert MODEL.rate_derivative(sigma0) > 0
    res = simulate_hydrodynamic_1d(MODEL, sigma0, 2000.0, length=400.0, n=64)
    omega = linear_growth_rates(MODEL, sigma0, res.wavenumber(1))[0]
    assert omega.real < 0 and omega.imag == 0
    assert measured_rate(res) == pytest.approx(omega.real, rel=1e-2)


def test_short_waves_are_stable_even_on_the_unstable_branch():
    sigma0 = 0.15
    R, D = MODEL.rate(sigma0), MODEL.rate_derivative(sigma0)
    k_cut = np.sqrt(-R * D)
    k = np.array([0.5, 0.99, 1.01, 2.0]) * k_cut
    growth = linear_growth_rates(MODEL, sigma0, k)[:, 0].real
    assert growth[0] > 0 and growth[1] > 0 and growth[2] < 0 and growth[3] < 0


def test_growth_rates_solve_the_dispersion_relation():
    rng = np.random.default_rng(5)
    for _ in range(20):
        sigma0, k = rng.uniform(0.02, 1.0), rng.uniform(0.001, 0.3)
        r0p = MODEL.unperturbed_rate_derivative(sigma0)
        R, D = MODEL.rate(sigma0), MODEL.rate_derivative(sigma0)
        for om in linear_growth_rates(MODEL, sigma0, k):
            assert abs(r0p * om**2 + (R * D + k * k) * om + k * k * R) < 1e-12
        lead = linear_growth_rates(MODEL, sigma0, k)[0].real
        assert (lead > 0) == (R * D + k * k < 0)


def test_stationary_flow_stays_put_and_large_perturbations_leave_it():
    flat = simulate_hydrodynamic_1d(MODEL, 0.5, 50.0, length=50.0, n=16, amplitude=0.0)
    np.testing.assert_allclose(flat.sigma, 0.5, rtol=1e-10)
    np.testing.assert_allclose(flat.mean_rate, MODEL.rate(0.5), rtol=1e-9)
    big = simulate_hydrodynamic_1d(MODEL, 0.15, 1500.0, length=400.0, n=32, amplitude=1e-3)
    assert np.max(np.abs(big.sigma[-1] - 0.15)) > 0.02


def test_validation():
    with pytest.raises(ValidationError, match="a > 0"):
        simulate_hydrodynamic_1d(GranularFlowCurve(0.0, 1.0, 1.0), 0.2, 1.0)
    with pytest.raises(ValidationError, match="boundary"):
        simulate_hydrodynamic_1d(MODEL, 0.2, 1.0, boundary="wall")
    with pytest.raises(ValidationError, match="initial"):
        simulate_hydrodynamic_1d(MODEL, 0.2, 1.0, n=8, initial=(np.ones(3), np.ones(3)))


def test_nonlinear_unstable_run_jams_locally_and_stops_on_runaway():
    from contactnet.rheology import jamming_events

    res = simulate_hydrodynamic_1d(MODEL, 0.15, 3000.0, length=400.0, n=32, amplitude=1e-3)
    assert not res.completed and 1500.0 < res.t_stop < 3000.0
    assert res.rate[-1].min() > -10 * MODEL.rate(0.15) - 1e-12  # stopped at the runaway floor
    node = int(np.argmin(res.rate[-1]))
    ev = jamming_events(res.rate[:, node], time=res.t)
    assert ev.n_events == 1 and ev.censored[0]  # jammed from some time on, up to the stop
    assert res.mean_rate[-1] < res.mean_rate[0]  # the jammed band slows the macroscopic flow
    flowing = simulate_hydrodynamic_1d(MODEL, 0.5, 100.0, length=400.0, n=16)
    assert flowing.completed and flowing.t_stop == 100.0
