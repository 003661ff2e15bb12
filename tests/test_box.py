import numpy as np
import pytest
from hypothesis import given, strategies as st

from contactnet import Box
from contactnet.errors import ContactnetError, ValidationError

import naive


def test_orthogonal_minimum_image():
    box = Box([10.0, 8.0])
    out = box.minimum_image([[9.0, -7.0], [4.9, 3.9], [-5.1, 0.0]])
    np.testing.assert_allclose(out, [[-1.0, 1.0], [4.9, 3.9], [4.9, 0.0]])


def test_tilt_shifts_x_when_wrapping_y():
    box = Box([10.0, 10.0], tilt=3.0)
    # dy = 9 wraps to -1 and dx shifts by -tilt
    np.testing.assert_allclose(box.minimum_image([0.0, 9.0]), [-3.0, -1.0])


def test_lammps_flip_gives_same_images():
    # LAMMPS flips xy from +Lx/2 to -Lx/2: the same lattice of images
    a = Box([10.0, 10.0], tilt=5.0)
    b = Box([10.0, 10.0], tilt=-5.0)
    rng = np.random.default_rng(0)
    dr = rng.uniform(-3, 3, (200, 2))
    np.testing.assert_allclose(a.minimum_image(dr), b.minimum_image(dr))
    assert a.tilt == 5.0 and b.tilt == -5.0  # the header value is kept


def test_non_periodic_axis_untouched():
    box = Box([10.0, 10.0], periodic=[True, False])
    np.testing.assert_allclose(box.minimum_image([9.0, 9.0]), [-1.0, 9.0])


@given(st.floats(-40, 40), st.lists(st.floats(-30, 30), min_size=2, max_size=2))
def test_rule_matches_naive_2d(tilt, dr):
    box = Box([10.0, 7.0], tilt=tilt)
    got = box.minimum_image(dr)
    np.testing.assert_allclose(got, naive.minimum_image_rule(dr, box.cell, box.periodic), atol=1e-9)
    # the image is a lattice translate of the input
    n = np.linalg.solve(box.matrix, got - np.asarray(dr))
    np.testing.assert_allclose(n, np.round(n), atol=1e-8)


@given(st.floats(-5, 5), st.lists(st.floats(-2.0, 2.0), min_size=2, max_size=2))
def test_short_vectors_are_shortest_image(tilt, dr):
    # for vectors shorter than half the smallest plane spacing the rule gives the true minimum image
    box = Box([10.0, 10.0], tilt=tilt)
    got = box.minimum_image(dr)
    best = naive.minimum_image_bruteforce(dr, box.matrix, box.periodic)
    assert np.isclose(got @ got, best @ best)


def test_3d_tilts():
    box = Box([10.0, 10.0, 10.0], tilt=2.0, tilt_xz=1.0, tilt_yz=-3.0)
    rng = np.random.default_rng(1)
    dr = rng.uniform(-2, 2, (100, 3))
    shifted = dr + (box.matrix @ rng.integers(-2, 3, (100, 3)).T).T
    np.testing.assert_allclose(box.minimum_image(shifted), dr, atol=1e-9)


def test_wrap_and_fractional():
    box = Box([10.0, 10.0], tilt=2.0, origin=[-5.0, -5.0])
    pos = np.array([[12.0, 7.0], [-6.0, -6.0]])
    w = box.wrap(pos)
    s = box.fractional(w)
    assert np.all((s >= 0) & (s < 1))
    np.testing.assert_allclose(box.minimum_image(w - pos), 0.0, atol=1e-12)


@pytest.mark.parametrize("kwargs, match", [
    (dict(lengths=[10.0, -1.0]), "lengths"),
    (dict(lengths=[10.0]), "lengths"),
    (dict(lengths=[10.0, np.nan]), "lengths"),
    (dict(lengths=[10.0, 10.0], tilt_xz=1.0), "tilt_xz"),
    (dict(lengths=[10.0, 10.0], periodic=[True]), "periodic"),
])
def test_bad_boxes(kwargs, match):
    with pytest.raises(ValidationError, match=match):
        Box(**kwargs)
    assert issubclass(ValidationError, ContactnetError)


def test_plane_spacing_under_tilt():
    box = Box([10.0, 10.0], tilt=4.0)
    np.testing.assert_allclose(box.plane_spacings(), [100 / np.hypot(4, 10), 10.0])
    # a tilt of a whole Lx is the same lattice as no tilt
    np.testing.assert_allclose(Box([10.0, 10.0], tilt=10.0).plane_spacings(), [10.0, 10.0])
