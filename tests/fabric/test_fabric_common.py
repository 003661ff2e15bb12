"""Shared input checks and geometry helpers of contactnet.fabric."""

import numpy as np
import pytest

from contactnet import Box
from contactnet.errors import ValidationError
from contactnet.fabric._common import check_bins, check_integer, half_box, shell_volumes, square_tensor


def test_half_box_uses_periodic_plane_spacings_only():
    assert half_box(Box([10.0, 6.0])) == pytest.approx(3.0)
    # a sheared box: the y planes are L_y apart, the x planes closer than L_x
    sheared = Box([10.0, 10.0], tilt=5.0)
    assert half_box(sheared) == pytest.approx(0.5 * sheared.plane_spacings().min())
    assert half_box(sheared) < 5.0
    assert half_box(Box([10.0, 6.0], periodic=[False, True])) == pytest.approx(3.0)
    assert half_box(Box([10.0, 6.0, 4.0], periodic=[True, True, False])) == pytest.approx(3.0)
    assert half_box(Box([10.0, 6.0], periodic=False)) == pytest.approx(10.0)


def test_shell_volumes_sum_to_disk_and_ball():
    edges = np.array([0.0, 1.0, 2.0])
    np.testing.assert_allclose(shell_volumes(edges, 2), [np.pi, 3 * np.pi])
    np.testing.assert_allclose(shell_volumes(edges, 3), [4 / 3 * np.pi, 28 / 3 * np.pi])


def test_integer_and_bin_checks():
    assert check_integer(6, "l", 0) == 6 and check_integer(0, "l", 0) == 0 and check_integer(4.0, "k", 1) == 4
    with pytest.raises(ValidationError, match="'l' must be a non-negative integer"):
        check_integer(-1, "l", 0)
    with pytest.raises(ValidationError, match="'k' must be a positive integer"):
        check_integer(0, "k", 1)
    with pytest.raises(ValidationError, match="'k'"):
        check_integer(2.5, "k", 1)
    with pytest.raises(ValidationError, match="'k'"):
        check_integer(True, "k", 1)
    assert check_bins(3, 1) == (3, 1)
    with pytest.raises(ValidationError, match="n_r and n_theta"):
        check_bins(4, 0)


def test_square_tensor():
    np.testing.assert_array_equal(square_tensor([[1, 2], [3, 4]], "sigma"), [[1.0, 2.0], [3.0, 4.0]])
    for bad in ([[1.0, 2.0, 3.0]], np.eye(4), [1.0, 2.0]):
        with pytest.raises(ValidationError, match="sigma"):
            square_tensor(bad, "sigma")
    with pytest.raises(ValidationError, match="non-finite"):
        square_tensor([[np.nan, 0.0], [0.0, 1.0]], "sigma")
