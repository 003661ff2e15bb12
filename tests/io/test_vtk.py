"""VTK export: read the VTU files and the .pvd collection back with meshio."""

import os
import xml.etree.ElementTree as ET

import numpy as np
import pytest

import contactnet as cn
from contactnet.errors import ValidationError
from contactnet.io import SnapshotStore, write_vtk, read_lfdem

meshio = pytest.importorskip("meshio")
DATA = os.path.join(os.path.dirname(__file__), "..", "data", "lfdem")


def lfdem_frames():
    return list(read_lfdem(os.path.join(DATA, "par_stress.dat"), os.path.join(DATA, "int_stress.dat")))


def pvd_entries(path):
    root = ET.parse(path).getroot()
    assert root.get("type") == "Collection"
    return [(float(d.get("timestep")), int(d.get("part")), d.get("file")) for d in root.iter("DataSet")]


def test_frames_round_trip_through_meshio(tmp_path):
    snaps = lfdem_frames()
    labels = [np.arange(s.n_particles) % 2 for s in snaps]
    stress = [np.arange(s.n_particles * 4, dtype=float).reshape(-1, 2, 2) for s in snaps]
    pvd = write_vtk(snaps, tmp_path / "out" / "run", point_data={"rigid_cluster": labels, "stress": stress})
    assert pvd.endswith("run.pvd")
    entries = pvd_entries(pvd)
    assert [t for t, part, _ in entries if part == 0] == [0.0, 0.24, 0.41]      # the snapshots' times
    assert sorted({part for _, part, _ in entries}) == [0, 1, 2]
    folder = os.path.dirname(pvd)
    for k, s in enumerate(snaps):
        files = {part: f for t, part, f in entries if t == [0.0, 0.24, 0.41][k]}
        m = meshio.read(os.path.join(folder, files[0]))
        np.testing.assert_allclose(m.points[:, :2], s.positions)
        np.testing.assert_array_equal(m.points[:, 2], 0.0)
        np.testing.assert_array_equal(m.point_data["radius"], s.radii)
        np.testing.assert_array_equal(m.point_data["species"], s.species)
        np.testing.assert_array_equal(m.point_data["velocity"][:, :2], s.velocities)
        np.testing.assert_array_equal(m.point_data["angular_velocity"], s.angular_velocities)
        np.testing.assert_array_equal(m.point_data["rigid_cluster"], labels[k])
        t9 = m.point_data["stress"].reshape(-1, 3, 3)
        np.testing.assert_array_equal(t9[:, :2, :2], stress[k])
        np.testing.assert_array_equal(t9[:, 2, :], 0.0)
        np.testing.assert_array_equal(m.point_data["property_angle"], s.properties["angle"])
        c = s.contacts
        if len(c) == 0:
            text = open(os.path.join(folder, files[1])).read()
            assert 'NumberOfPoints="0"' in text and 'NumberOfCells="0"' in text
            continue
        mc = meshio.read(os.path.join(folder, files[1]))
        lines = mc.cells_dict["line"]
        assert lines.shape == (len(c), 2)
        start, end = mc.points[lines[:, 0], :2], mc.points[lines[:, 1], :2]
        np.testing.assert_allclose(start, s.positions[c.i])
        np.testing.assert_allclose(end - start, c.branch)          # drawn across the sheared boundary
        cd = {key: v[0] for key, v in mc.cell_data.items()}
        np.testing.assert_array_equal(cd["state"], c.state)
        np.testing.assert_array_equal(cd["normal_force"], c.normal_force)
        np.testing.assert_array_equal(cd["tangential_force"][:, :2], c.tangential_force)
        np.testing.assert_allclose(cd["force"][:, :2], s.contact_forces())
        np.testing.assert_array_equal(cd["i"], c.i)
        mb = meshio.read(os.path.join(folder, files[2]))
        corners = mb.points[:, :2]
        np.testing.assert_allclose(corners[2] - corners[1], [s.box.tilt, 10.0])   # the sheared cell edge


def test_store_source_callable_data_and_3d(tmp_path):
    rng = np.random.default_rng(0)
    snaps = [cn.Snapshot(rng.random((5, 3)) * 4, np.full(5, 0.5), cn.Box([4.0, 4.0, 4.0]), strain=0.1 * k,
                         contacts=cn.Contacts([0, 1], [1, 2], state=[2, 1], normal_force=[1.0, 2.0]),
                         angular_velocities=rng.random((5, 3)),
                         stresslets={"contact": rng.random((5, 3, 3))}) for k in range(3)]
    with SnapshotStore(tmp_path / "s.h5", "w") as store:
        for s in snaps:
            store.append(s)
    with SnapshotStore(tmp_path / "s.h5") as store:
        pvd = write_vtk(store, tmp_path / "v.pvd", frames=slice(1, None),
                        point_data=lambda k, s: {"frame": np.full(s.n_particles, k)},
                        contact_data=lambda k, s: {"weight": np.ones(len(s.contacts))}, box=False)
    entries = pvd_entries(pvd)
    assert [t for t, p, _ in entries if p == 0] == pytest.approx([0.1, 0.2])
    assert {p for _, p, _ in entries} == {0, 1}
    m = meshio.read(tmp_path / entries[0][2])
    np.testing.assert_allclose(m.points, snaps[1].positions)
    np.testing.assert_allclose(m.point_data["angular_velocity"], snaps[1].angular_velocities)
    np.testing.assert_allclose(m.point_data["stresslet_contact"].reshape(-1, 3, 3), snaps[1].stresslets["contact"])
    np.testing.assert_array_equal(m.point_data["frame"], 0)
    mc = meshio.read(tmp_path / entries[1][2])
    np.testing.assert_array_equal(mc.cell_data["weight"][0], [1.0, 1.0])


def test_single_snapshot_and_errors(tmp_path):
    s = lfdem_frames()[1]
    pvd = write_vtk(s, tmp_path / "one.pvd", point_data={"z": np.zeros(6)}, time="index", binary=False)
    assert [e[0] for e in pvd_entries(pvd)] == [0.0, 0.0, 0.0]
    with pytest.raises(ValidationError, match="one entry per particle"):
        write_vtk(s, tmp_path / "bad.pvd", point_data={"z": np.zeros(5)})
    with pytest.raises(ValidationError, match="list with one array per frame"):
        write_vtk([s, s], tmp_path / "bad.pvd", point_data={"z": np.zeros(6)})
    with pytest.raises(ValidationError, match="not a Snapshot"):
        write_vtk([s, 3], tmp_path / "bad.pvd")
    with pytest.raises(ValidationError, match="source must be"):
        write_vtk(3, tmp_path / "bad.pvd")
    with pytest.raises(ValidationError, match="has no time"):
        write_vtk(s.replace(time=None), tmp_path / "bad.pvd", time="time")
