"""stress_parts(source=...): pair-force split vs the source's own stresslet split."""

import numpy as np
import pytest

from contactnet import Box, Contacts, Snapshot
from contactnet.errors import ValidationError
from contactnet.fabric import stress_parts


def _snapshot():
    # one compressed pair along x with a lubrication force; stresslets split the same total differently
    c = Contacts([0], [1], state=[2], normal_force=[2.0], tangential_force=[[0.0, 0.0]],
                 lubrication_force=[[-1.0, 0.0]])
    # pair moments: contact r (x) F = (1,0) (x) (-2,0); lubrication (1,0) (x) (-1,0)
    contact = np.zeros((2, 2, 2))
    contact[:, 0, 0] = -1.25          # LF-DEM-like: contact part includes part of the lubrication
    hydro = np.zeros((2, 2, 2))
    hydro[:, 0, 0] = -0.25
    return Snapshot([[0.0, 0.0], [1.0, 0.0]], [0.5, 0.5], Box([10.0, 10.0]), c,
                    stresslets={"contact": contact, "hydrodynamic": hydro})


def test_sources_select_the_split_and_totals_agree():
    snap = _snapshot()
    pairs = stress_parts(snap, source="pairs")
    slets = stress_parts(snap, source="stresslets")
    auto = stress_parts(snap)
    np.testing.assert_allclose(pairs.contact[0, 0], -2.0 / 100)
    np.testing.assert_allclose(pairs.hydrodynamic[0, 0], -1.0 / 100)
    np.testing.assert_allclose(slets.contact[0, 0], -2.5 / 100)
    np.testing.assert_allclose(slets.hydrodynamic[0, 0], -0.5 / 100)
    np.testing.assert_allclose(pairs.total, slets.total)
    assert set(slets.sources.values()) == {"stresslets"} and set(pairs.sources.values()) == {"pairs"}
    assert auto.sources == pairs.sources


def test_bad_source():
    with pytest.raises(ValidationError, match="'source'"):
        stress_parts(_snapshot(), source="both")
