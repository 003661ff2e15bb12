import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

import naive
from contactnet import Box, Contacts, Snapshot
from contactnet.errors import ValidationError
from contactnet.fabric import (_kernels, particle_stress_values, particle_stresslets, stress_correlation,
                               stress_correlation_from_arrays, velocity_correlation)
from contactnet.fabric._common import pair_grid


def _random_frame(seed, d, tilt, n):
    """A random generator, box lengths, a sheared periodic box and n uniform positions in it."""
    rng = np.random.default_rng(seed)
    L = np.array([9.0, 8.0] if d == 2 else [7.0, 6.0, 6.5])
    return rng, L, Box(L, tilt=tilt), rng.uniform(0, 1, (n, d)) * L


@settings(max_examples=20, deadline=None)
@given(st.integers(0, 10**6), st.sampled_from([2, 3]), st.floats(-6.0, 6.0))
def test_pair_product_kernel_matches_naive(seed, d, tilt):
    rng, L, box, pos = _random_frame(seed, d, tilt, 60)
    n = 60
    fluct, mean = rng.normal(size=n), rng.uniform(0.5, 2.0, n)
    r_max = 0.5 * box.plane_spacings().min()
    num, den, cnt = (np.zeros((6, 1)) for _ in range(3))
    _kernels.pair_product_sums(*pair_grid(box, pos, r_max), fluct, mean, r_max, 6, 1, num, den, cnt)
    wn, wd, wc = naive.pair_product_sums_naive(pos, box.cell, box.periodic, fluct, mean, r_max, 6)
    np.testing.assert_allclose(num[:, 0], wn, atol=1e-10)
    np.testing.assert_allclose(den[:, 0], wd, atol=1e-10)
    np.testing.assert_array_equal(cnt[:, 0], wc)
    # the angle-resolved sums add up to the angular average
    num4, den4, cnt4 = (np.zeros((6, 4)) for _ in range(3))
    _kernels.pair_product_sums(*pair_grid(box, pos, r_max), fluct, mean, r_max, 6, 4, num4, den4, cnt4)
    np.testing.assert_allclose(num4.sum(1), wn, atol=1e-10)
    np.testing.assert_array_equal(cnt4.sum(1), wc)


def test_coherent_fluctuations_give_constant_correlation():
    rng = np.random.default_rng(3)
    t, n = 12, 150
    box = Box([10.0, 10.0], tilt=2.0)
    pos = np.broadcast_to(rng.uniform(0, 10, (n, 2)), (t, n, 2))   # same pairs in every frame: S is exact
    m = rng.uniform(1.0, 2.0, n)
    a = rng.normal(size=t)
    a -= a.mean()
    values = m[None, :] * (1.0 + a[:, None])
    c = stress_correlation_from_arrays(pos, values, box, n_r=10, n_theta=3, r_min=0.5)
    np.testing.assert_allclose(c.s, np.mean(a ** 2), rtol=1e-12)
    ok = c.pair_counts > 0
    np.testing.assert_allclose(c.s_theta[ok], np.mean(a ** 2), rtol=1e-12)
    assert c.susceptibility == pytest.approx(np.mean(a ** 2))
    np.testing.assert_allclose(c.mean, m, rtol=1e-12)


def test_independent_fluctuations_are_uncorrelated():
    rng = np.random.default_rng(4)
    t, n = 40, 200
    box = Box([12.0, 12.0])
    pos = np.broadcast_to(rng.uniform(0, 12, (n, 2)), (t, n, 2))
    values = 1.0 + 0.5 * rng.normal(size=(t, n))
    c = stress_correlation_from_arrays(pos, values, [box] * t, n_r=6, r_min=1.0)
    assert np.all(np.abs(c.s) < 0.01)
    assert abs(c.susceptibility) < 0.005


def test_stress_correlation_from_snapshots():
    rng = np.random.default_rng(5)
    n = 40
    pos = rng.uniform(0, 8, (n, 2))
    i = np.arange(n - 1)
    j = i + 1
    frames = [Snapshot(pos + rng.normal(scale=0.01, size=pos.shape), np.full(n, 0.3), Box([8.0, 8.0], tilt=0.5 * k),
                       Contacts(i, j, normal_force=rng.uniform(1, 2, n - 1), tangential_force=rng.normal(size=(n - 1, 2))))
              for k in range(5)]
    c = stress_correlation(frames, "xy", n_r=8, n_theta=2)
    values = np.stack([0.5 * (particle_stresslets(f)[:, 0, 1] + particle_stresslets(f)[:, 1, 0]) for f in frames])
    np.testing.assert_allclose(values, np.stack([particle_stress_values(f) for f in frames]))
    ref = stress_correlation_from_arrays(np.stack([f.positions for f in frames]), values, [f.box for f in frames],
                                         n_r=8, n_theta=2, r_min=0.6)
    np.testing.assert_allclose(c.s, ref.s, equal_nan=True)
    assert c.susceptibility == pytest.approx(ref.susceptibility)
    with pytest.raises(ValidationError, match="particles"):
        stress_correlation([frames[0], Snapshot(pos[:5], np.full(5, 0.3), Box([8.0, 8.0]))])
    with pytest.raises(ValidationError, match="component"):
        stress_correlation(frames, "bogus")


@settings(max_examples=15, deadline=None)
@given(st.integers(0, 10**6), st.sampled_from([2, 3]), st.floats(-6.0, 6.0))
def test_layer_kernel_matches_naive(seed, d, tilt):
    rng, L, box, pos = _random_frame(seed, d, tilt, 80)
    n = 80
    vals = rng.normal(size=n)
    band = 1.1
    num, cnt = np.zeros(7), np.zeros(7)
    _kernels.layer_pair_sums(*pair_grid(box, pos, band, single_x=True), vals, band, L[0] / 2, 7, num, cnt)
    wn, wc = naive.layer_pair_sums_naive(pos, box.cell, box.periodic, vals, band, L[0] / 2, 7)
    np.testing.assert_allclose(num, wn, atol=1e-10)
    np.testing.assert_array_equal(cnt, wc)


def test_velocity_correlation_of_a_wave_and_affine_removal():
    rng = np.random.default_rng(6)
    n, L = 3000, 30.0
    pos = rng.uniform(0, L, (n, 2))
    k = 2 * np.pi / L
    vel = np.stack([0.7 * (pos[:, 1] - L / 2) + 0.1 * rng.normal(size=n), np.cos(k * pos[:, 0])], axis=1)
    snap = Snapshot(pos, np.full(n, 0.5), Box([L, L], tilt=3.0), velocities=vel)
    cv = velocity_correlation(snap, n_x=15)
    np.testing.assert_allclose(cv.c, 0.5 * np.cos(k * cv.x_centres), atol=0.03)
    assert cv.c0 == pytest.approx(0.5, abs=0.02)
    # x component: the affine shear is removed (fitted or given), leaving the white noise
    for rate in (None, 0.7):
        cx = velocity_correlation(snap, "x", shear_rate=rate, n_x=5)
        assert cx.c0 == pytest.approx(0.01, rel=0.1)
        assert np.all(np.abs(cx.normalized[1:]) < 0.1)
    with pytest.raises(ValidationError, match="velocities"):
        velocity_correlation(snap.replace(velocities=None))
    with pytest.raises(ValidationError, match="component"):
        velocity_correlation(snap, "z")


@settings(max_examples=10, deadline=None)
@given(st.integers(0, 10**6), st.sampled_from([2, 3]), st.integers(-3, 3), st.sampled_from([1, 3]))
def test_fft_binning_equals_direct_on_grid_nodes(seed, d, tilt_steps, n_theta):
    # particles on the nodes of the FFT grid (all shifted by a quarter step): the grid rounds nothing
    rng = np.random.default_rng(seed)
    G = 16 if d == 2 else 8
    L = np.full(d, 8.0)
    h = L[0] / G
    box = Box(L, tilt=tilt_steps * h)
    t, n = 3, 50
    nodes = rng.integers(0, G, (t, n, d)) + 0.25
    pos = np.einsum("ab,tnb->tna", box.cell, nodes / G)
    values = rng.uniform(0.5, 1.5, (t, n))
    r_max = 0.49 * box.plane_spacings().min()
    kw = dict(r_max=r_max, n_r=7, n_theta=n_theta, r_min=0.3)
    direct = stress_correlation_from_arrays(pos, values, box, method="direct", **kw)
    fft = stress_correlation_from_arrays(pos, values, box, method="fft", grid_spacing=h, **kw)
    np.testing.assert_allclose(fft.pair_counts, direct.pair_counts, atol=1e-8)
    np.testing.assert_allclose(fft.s_theta, direct.s_theta, atol=1e-9, equal_nan=True)
    np.testing.assert_allclose(fft.s, direct.s, atol=1e-9)
    with pytest.raises(ValidationError, match="method"):
        stress_correlation_from_arrays(pos, values, box, method="bogus")
    walls = Box(L, periodic=False)
    with pytest.raises(ValidationError, match="periodic"):
        stress_correlation_from_arrays(pos, values, walls, method="fft", **kw)


def test_fft_close_to_direct_off_grid():
    rng = np.random.default_rng(8)
    t, n, L = 4, 800, 30.0
    box = Box([L, L], tilt=4.0)
    pos = rng.uniform(0, L, (t, n, 2))
    # a smooth spatial pattern in the fluctuations: cos(2 pi x / L) times a random amplitude per frame
    amp = rng.normal(size=t)
    values = 2.0 + amp[:, None] * np.cos(2 * np.pi * pos[..., 0] / L)
    kw = dict(r_max=14.0, n_r=7)
    direct = stress_correlation_from_arrays(pos, values, box, method="direct", **kw)
    fft = stress_correlation_from_arrays(pos, values, box, method="fft", **kw)
    np.testing.assert_allclose(fft.s, direct.s, atol=0.02 * np.abs(direct.s).max())
