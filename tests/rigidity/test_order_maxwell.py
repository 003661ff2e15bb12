"""Order parameters over a time series (seed 002 eqs 18-20), Maxwell counting, and the percolation trend."""

import numpy as np
import pytest

from contactnet import Box, Contacts, Snapshot
from contactnet.errors import ValidationError
from contactnet.generators import jittered_lattice_network
from contactnet.rigidity import maxwell_count, order_parameters, rigid_clusters

H = np.sqrt(3) / 2
OPEN = Box([100.0, 100.0], periodic=False)
TRI_POS = [[0, 0], [1, 0], [0.5, H]]


def snap(pos, pairs, state):
    pairs = np.asarray(pairs, dtype=np.int64).reshape(-1, 2)
    return Snapshot(np.asarray(pos, float), np.full(len(pos), 0.5), OPEN,
                    Contacts(pairs[:, 0], pairs[:, 1], state=state))


@pytest.fixture
def series():
    tri = rigid_clusters(snap(TRI_POS, [(0, 1), (1, 2), (2, 0)], [2, 2, 2]))                 # m_rig = 1
    pair = rigid_clusters(snap([[0, 0], [1, 0]], [(0, 1)], [2]))                              # m_rig = 0
    half = rigid_clusters(snap(TRI_POS + [[5, 5], [7, 7], [9, 9]], [(0, 1), (1, 2), (2, 0)], [2, 2, 2]))  # 0.5
    return [tri, pair, half]


def test_order_parameters_by_hand(series):
    op = order_parameters(series, bins=4)
    assert op.n_samples == 3
    assert op.m_rig.tolist() == [1.0, 0.0, 0.5]
    assert op.f_rig == pytest.approx(0.5)                       # eq 19
    assert op.var_m_rig == pytest.approx(1 / 6)                 # ((1/2)^2 + (1/2)^2 + 0) / 3
    # one sample each in bins [0, .25), [.5, .75), [.75, 1]; density = 1 / (3 * 0.25)
    assert op.p_m_rig.tolist() == pytest.approx([4 / 3, 0, 4 / 3, 4 / 3])
    assert np.sum(op.p_m_rig * np.diff(op.bin_edges)) == pytest.approx(1.0)
    # Z_net per configuration: 2 (triangle), 1 (pair), 2 (triangle; free particles not counted)
    assert op.z_net_series.tolist() == pytest.approx([2.0, 1.0, 2.0])
    assert op.z_net == pytest.approx(5 / 3)                     # eq 20
    assert op.percolating_fraction == 0.0


def test_order_parameters_bad_input(series):
    with pytest.raises(ValidationError, match="at least one"):
        order_parameters([])
    with pytest.raises(ValidationError, match=r"results\[1\] is a str"):
        order_parameters([series[0], "x"])
    with pytest.raises(ValidationError, match="bins"):
        order_parameters(series, bins=0)


def test_maxwell_count_by_hand():
    tri = maxwell_count(snap(TRI_POS, [(0, 1), (1, 2), (2, 0)], [2, 2, 2]))
    assert (tri.n_dof, tri.n_constraints, tri.excess) == (9, 6, -3)
    assert tri.mean_z == pytest.approx(2.0) and tri.z_net == pytest.approx(2.0)
    assert tri.isostatic_z == 3.0 and not tri.is_isostatic_or_above
    mixed = maxwell_count(snap(TRI_POS, [(0, 1), (1, 2), (2, 0)], [2, 1, 0]))
    # touching: one non-sliding (2 bars) and one sliding (1 bar): <multiplicity> = 1.5, Z_iso = 2*3/1.5
    assert (mixed.n_constraints, mixed.isostatic_z) == (3, 4.0)
    assert mixed.mean_z == pytest.approx(4 / 3)
    central = maxwell_count(snap(TRI_POS, [(0, 1), (1, 2), (2, 0)], [2, 2, 2]), model="central")
    assert (central.n_dof, central.n_constraints, central.isostatic_z) == (6, 3, 4.0)


def test_maxwell_count_on_lattice_networks():
    dense = maxwell_count(jittered_lattice_network(900, 1.0, z_target=4.0, seed=2))
    assert dense.is_isostatic_or_above and dense.mean_z == pytest.approx(4.0, abs=0.15)
    sparse = maxwell_count(jittered_lattice_network(900, 1.0, z_target=2.5, seed=2))
    assert not sparse.is_isostatic_or_above and sparse.excess < 0


def test_rigid_fraction_rises_through_the_transition():
    """Below p ~ 0.45 only small clusters; well above, one cluster spans the periodic box both ways."""
    low = [rigid_clusters(jittered_lattice_network(2500, 0.3, seed=s)) for s in range(3)]
    high = [rigid_clusters(jittered_lattice_network(2500, 0.7, seed=s)) for s in range(3)]
    assert max(r.largest_cluster_fraction for r in low) < 0.05
    assert not any(r.wraps.any() for r in low)
    assert all(r.largest_cluster_fraction > 0.85 and r.percolates.all() for r in high)
    op_low, op_high = order_parameters(low), order_parameters(high)
    assert op_low.f_rig < 0.2 < 0.9 < op_high.f_rig
    assert op_high.percolating_fraction == 1.0
