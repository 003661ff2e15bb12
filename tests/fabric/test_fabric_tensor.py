import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

import naive
from contactnet import Box, Contacts, Snapshot
from contactnet.errors import ValidationError
from contactnet.fabric import _kernels, anisotropy, fabric_eigen, fabric_tensor, normal_anisotropies
from contactnet.generators import jittered_lattice_network, triangular_lattice


def lattice_snapshot(nx=12, ny=12, **contact_kw):
    pos, box, i, j = triangular_lattice(nx, ny, 0.5)
    return Snapshot(pos, np.full(len(pos), 0.5), box, Contacts(i, j, **contact_kw))


def chain_snapshot(n=10, forces=None):
    pos = np.stack([np.arange(n, dtype=float), np.full(n, 5.0)], axis=1)
    c = Contacts(np.arange(n - 1), np.arange(1, n), state=np.full(n - 1, 2), normal_force=forces)
    return Snapshot(pos, np.full(n, 0.5), Box([n + 5.0, 10.0]), c)


def test_triangular_lattice_is_isotropic():
    snap = lattice_snapshot()
    R = fabric_tensor(snap)
    np.testing.assert_allclose(R, 0.5 * np.eye(2), atol=1e-14)
    assert anisotropy(R) == pytest.approx(0.0, abs=1e-13)


def test_chain_along_x_is_maximally_anisotropic():
    snap = chain_snapshot()
    R = fabric_tensor(snap)
    np.testing.assert_allclose(R, [[1.0, 0.0], [0.0, 0.0]], atol=1e-15)
    e = fabric_eigen(R)
    assert e.anisotropy == 1.0
    assert e.angle == 0.0
    np.testing.assert_allclose(e.eigenvalues, [1.0, 0.0])


def test_weighted_with_equal_forces_equals_plain():
    snap = jittered_lattice_network(500, 0.5, seed=3)
    n_c = len(snap.contacts)
    forced = snap.replace(contacts=snap.contacts.replace(normal_force=np.full(n_c, 2.5)))
    np.testing.assert_allclose(fabric_tensor(forced, weighted=True), fabric_tensor(forced), atol=1e-14)
    # unequal forces weight the contacts: a strong x contact tilts the fabric towards x
    f = np.full(len(snap.contacts), 1.0)
    f[np.abs(snap.branch_vectors()[:, 1]) < 0.1] = 10.0
    strong = snap.replace(contacts=snap.contacts.replace(normal_force=f))
    assert fabric_tensor(strong, weighted=True)[0, 0] > fabric_tensor(strong)[0, 0] + 0.1


def test_particle_normalization_trace_is_mean_contact_number():
    snap = jittered_lattice_network(800, 0.5, z_target=4.0, seed=4)
    n_c = len(snap.contacts)
    R = fabric_tensor(snap, normalization="particle")
    assert np.trace(R) == pytest.approx(2 * n_c / snap.n_particles)
    np.testing.assert_allclose(R, fabric_tensor(snap) * 2 * n_c / snap.n_particles)


def test_lubricated_pairs_are_left_out():
    snap = chain_snapshot(6)
    # add a lubricated vertical pair: must not change the fabric
    pos = np.vstack([snap.positions, [[0.0, 6.0]]])
    c = Contacts(np.r_[snap.contacts.i, 0], np.r_[snap.contacts.j, 6], state=np.r_[snap.contacts.state, 0])
    s2 = Snapshot(pos, np.full(7, 0.5), snap.box, c)
    np.testing.assert_allclose(fabric_tensor(s2), [[1.0, 0.0], [0.0, 0.0]], atol=1e-15)
    # with state unknown every listed pair counts
    s3 = s2.replace(contacts=Contacts(c.i, c.j))
    assert fabric_tensor(s3)[1, 1] == pytest.approx(1 / 6)


def test_errors():
    snap = chain_snapshot()
    with pytest.raises(ValidationError, match="normal_force"):
        fabric_tensor(snap, weighted=True)
    with pytest.raises(ValidationError, match="normalization"):
        fabric_tensor(snap, normalization="bogus")
    zero = chain_snapshot(forces=np.zeros(9))
    with pytest.raises(ValidationError, match="sum to zero"):
        fabric_tensor(zero, weighted=True)
    with pytest.raises(ValidationError, match="no contacts"):
        fabric_tensor(Snapshot([[0.0, 0.0]], [1.0], Box([5.0, 5.0])))
    with pytest.raises(ValidationError, match="shape"):
        anisotropy(np.eye(4))


@settings(max_examples=30, deadline=None)
@given(st.integers(0, 10**6), st.sampled_from([2, 3]), st.booleans())
def test_fabric_kernel_matches_naive(seed, d, weighted):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(1, 40))
    branch = rng.normal(size=(n, d))
    w = rng.uniform(0.1, 3.0, n) if weighted else np.ones(n)
    state = rng.integers(0, 4, n)
    state[0] = 2
    use = state != 0
    out = np.empty((d, d))
    total, count = _kernels.fabric_sum(branch, w, weighted, state, True, out)
    assert count == use.sum()
    np.testing.assert_allclose(out / total, naive.fabric_naive(branch, w, use), atol=1e-12)
    total, count = _kernels.fabric_sum(branch, w, weighted, state, False, out)     # state unknown: all touch
    assert count == n
    np.testing.assert_allclose(out / total, naive.fabric_naive(branch, w, np.ones(n, bool)), atol=1e-12)


def test_eigen_angle_of_rotated_tensor():
    for angle in (0.3, -0.7, np.pi / 2, 1.2):
        u = np.array([np.cos(angle), np.sin(angle)])
        v = np.array([-u[1], u[0]])
        t = 0.8 * np.outer(u, u) + 0.2 * np.outer(v, v)
        e = fabric_eigen(t)
        expected = angle if angle <= np.pi / 2 else angle - np.pi
        assert e.angle == pytest.approx(expected)
        assert e.anisotropy == pytest.approx(0.75)
        np.testing.assert_allclose(e.eigenvectors @ np.diag(e.eigenvalues) @ e.eigenvectors.T, t, atol=1e-14)


def test_normal_anisotropies():
    r = normal_anisotropies(np.diag([-3.0, -2.0, -2.5]), np.diag([0.5, 0.25, 0.25]))
    assert r.eps_x == pytest.approx(0.25)
    assert r.rho_x == pytest.approx(0.5)
    assert r.eps_z == pytest.approx(0.125)
    assert r.rho_z == pytest.approx(0.0)
    r2 = normal_anisotropies(np.diag([1.0, 2.0]), np.diag([1.0, 1.0]))
    assert np.isnan(r2.eps_z) and r2.eps_x == pytest.approx(-0.25)


@pytest.mark.parametrize("lattice", ["fcc", "bcc"])
def test_cubic_crystals_are_isotropic_in_3d(lattice):
    import fabric_lattices
    from contactnet import find_contacts

    snap = getattr(fabric_lattices, lattice)()
    snap = snap.replace(contacts=find_contacts(snap, tol=1e-9))
    z = 12 if lattice == "fcc" else 8
    assert len(snap.contacts) == z * snap.n_particles // 2
    np.testing.assert_allclose(fabric_tensor(snap), np.eye(3) / 3, atol=1e-14)
    np.testing.assert_allclose(fabric_tensor(snap, normalization="particle"), z * np.eye(3) / 3, atol=1e-12)
    assert anisotropy(fabric_tensor(snap)) == pytest.approx(0.0, abs=1e-13)
