"""Stress statistics: P(sigma), bimodality (seed 001 fig. 3), state occupancy, jamming events."""

import numpy as np
import pytest

from contactnet.errors import ValidationError
from contactnet.rheology import detect_bimodality, jamming_events, state_occupancy, stress_distribution


def telegraph(rng, n, dwell_low, dwell_high, low=1.0, high=4.0, noise=0.1):
    """Two-state series with exponential dwell times (in samples) and Gaussian noise."""
    state, out, switches = 0, [], 0
    while len(out) < n:
        length = max(1, int(rng.exponential(dwell_high if state else dwell_low)))
        out.extend([state] * length)
        state = 1 - state
        switches += 1
    s = np.array(out[:n])
    return np.where(s, high, low) + noise * rng.standard_normal(n), s


def test_distribution_normalised_with_automatic_bins():
    x = np.random.default_rng(0).normal(5.0, 1.0, 20000)
    d = stress_distribution(x)
    assert np.sum(d.density * np.diff(d.edges)) == pytest.approx(1.0, abs=1e-12)
    assert d.counts.sum() == x.size and 20 < d.centers.size < 200
    assert d.mean == pytest.approx(5.0, abs=0.03) and d.std == pytest.approx(1.0, abs=0.02)
    peak = d.centers[np.argmax(d.density)]
    assert abs(peak - 5.0) < 0.3
    assert stress_distribution(x, bins=10).centers.size == 10


def test_two_separated_states_are_bimodal():
    rng = np.random.default_rng(1)
    x = np.concatenate([rng.normal(1.0, 0.1, 3000), rng.normal(3.0, 0.3, 2000)])
    b = detect_bimodality(x)
    assert b.is_bimodal and b.n_peaks == 2
    np.testing.assert_allclose(b.peaks, [1.0, 3.0], atol=0.1)
    assert 1.3 < b.threshold < 2.2 and b.dip_ratio < 0.01


@pytest.mark.parametrize("kind", ["normal", "flat", "tail", "overlap"])
def test_single_state_shapes_are_not_bimodal(kind):
    rng = np.random.default_rng(2)
    if kind == "normal":
        x = rng.normal(0, 1, 5000)
    elif kind == "flat":  # seed 001 near (phi_c, rate_c)
        x = rng.uniform(1, 3, 5000)
    elif kind == "tail":  # baseline with excursions to large stress
        x = np.concatenate([rng.normal(1.0, 0.1, 4000), 1.0 + rng.exponential(1.0, 1000)])
    else:  # two peaks two widths apart: a dip but no gap
        x = np.concatenate([rng.normal(0, 1, 3000), rng.normal(2.5, 1, 3000)])
    b = detect_bimodality(x)
    assert not b.is_bimodal
    if kind == "overlap" and b.n_peaks == 2:
        assert b.dip_ratio > 0.1


def test_state_occupancy_of_a_telegraph_process():
    rng = np.random.default_rng(3)
    x, s = telegraph(rng, 40000, dwell_low=300, dwell_high=100)
    occ = state_occupancy(x, dt=0.01)
    np.testing.assert_array_equal(occ.state, s)
    assert occ.fraction_high == pytest.approx(s.mean(), abs=1e-12)
    assert occ.time_high + occ.time_low == pytest.approx(400.0)
    true_switches = int(np.count_nonzero(np.diff(s)))
    assert occ.n_switches == true_switches
    assert occ.dwell_high.mean() == pytest.approx(1.0, rel=0.25)  # 100 samples of 0.01
    assert occ.dwell_low.mean() == pytest.approx(3.0, rel=0.25)


def test_hysteresis_suppresses_noise_crossings():
    rng = np.random.default_rng(4)
    x, s = telegraph(rng, 20000, 200, 200, noise=0.6)
    plain = state_occupancy(x, threshold=2.5)
    schmitt = state_occupancy(x, threshold=2.5, hysteresis=1.2)
    true_switches = int(np.count_nonzero(np.diff(s)))
    assert plain.n_switches > 1.5 * true_switches
    assert abs(schmitt.n_switches - true_switches) <= 0.1 * true_switches


def test_state_occupancy_nonuniform_time_and_errors():
    x = np.array([1.0, 1.0, 5.0, 5.0, 1.0])
    t = np.array([0.0, 1.0, 3.0, 6.0, 7.0])
    occ = state_occupancy(x, threshold=3.0, time=t)
    # durations 1, 2, 3, 1 and the median spacing 1.5 for the last sample
    assert occ.time_high == pytest.approx(4.0) and occ.time_low == pytest.approx(1.0 + 2.0 + 1.5)
    assert occ.dwell_high.tolist() == [4.0] and occ.dwell_low.size == 0
    with pytest.raises(ValidationError, match="single peak"):
        state_occupancy(np.random.default_rng(0).normal(0, 1, 500))
    with pytest.raises(ValidationError, match="time"):
        state_occupancy(x, threshold=3.0, time=[0, 1, 1, 2, 3])


def test_jamming_events():
    rate = np.array([-0.1, 0.2, -0.3, -0.1, 0.4, 0.5, -0.2, -0.2, -0.2, 0.1, -0.5])
    ev = jamming_events(rate)
    assert ev.n_events == 4
    assert ev.start_index.tolist() == [0, 2, 6, 10] and ev.stop_index.tolist() == [1, 4, 9, 11]
    assert ev.duration.tolist() == [1.0, 2.0, 3.0, 1.0]
    assert ev.censored.tolist() == [True, False, False, True]
    assert ev.fraction_jammed == pytest.approx(7 / 11)
    long = jamming_events(rate, dt=0.5, min_duration=1.0)
    assert long.start_index.tolist() == [2, 6] and long.duration.tolist() == [1.0, 1.5]
    timed = jamming_events(rate, time=10.0 + np.arange(11.0) ** 2 / 10)
    assert timed.start_time[1] == pytest.approx(10.4)
    assert jamming_events(np.ones(5)).n_events == 0
    assert jamming_events(rate, threshold=0.15).n_events == 3
