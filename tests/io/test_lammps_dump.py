"""read_lammps_dump on the LAMMPS-written fixtures and on hand-made variants."""

import bz2
import gzip
import shutil

import numpy as np
import pytest
from _lammps_util import data, frame_text, write

import naive
from contactnet.errors import FormatError
from contactnet.io import read_lammps_dump
from contactnet.io.lammps_header import box_from_bounds

SHEAR = data("shear2d.atoms.dump")


def _naive_frames(path):
    """Every frame of a dump as (timestep, header lines, columns, rows) by plain Python."""
    lines = open(path).read().splitlines()
    out = []
    k = 0
    while k < len(lines):
        assert lines[k] == "ITEM: TIMESTEP"
        ts = int(lines[k + 1])
        n = int(lines[k + 3])
        bounds = [[float(v) for v in lines[k + 5 + a].split()] for a in range(3)]
        cols = lines[k + 8].split()[2:]
        ints = [c for c, name in enumerate(cols) if name in ("id", "type", "ix", "iy", "iz")]
        rows = naive.lammps_table("\n".join(lines[k + 9:k + 9 + n]), n, ints)
        out.append((ts, bounds, cols, rows))
        k += 9 + n
    return out


def test_shear2d_matches_naive_parse_bit_for_bit():
    ref = _naive_frames(SHEAR)
    snaps = list(read_lammps_dump(SHEAR))
    assert [s.timestep for s in snaps] == [26000, 27000, 28000]
    for snap, (ts, bounds, cols, rows) in zip(snaps, ref):
        table = {c: np.array([r[k] for r in rows]) for k, c in enumerate(cols)}
        assert snap.timestep == ts and snap.dim == 2 and snap.n_particles == 200
        np.testing.assert_array_equal(snap.ids, table["id"])      # file order kept
        np.testing.assert_array_equal(snap.positions, np.stack([table["x"], table["y"]], 1))
        np.testing.assert_array_equal(snap.radii, table["radius"])
        np.testing.assert_array_equal(snap.velocities, np.stack([table["vx"], table["vy"]], 1))
        np.testing.assert_array_equal(snap.angular_velocities, table["omegaz"])
        np.testing.assert_array_equal(snap.species, table["type"] - 1)
        for name in ("fx", "fy", "fz", "type"):
            np.testing.assert_array_equal(snap.properties[name], table[name])
        assert "z" not in snap.properties and "vz" not in snap.properties
        # orthogonal-in-z triclinic header: box.tilt is the header's xy, lengths of the cell (not bounding box)
        xy = bounds[0][2]
        assert snap.box.tilt == xy
        np.testing.assert_allclose(snap.box.lengths, [bounds[0][1] - bounds[0][0] - xy, bounds[1][1] - bounds[1][0]])
        np.testing.assert_array_equal(snap.box.origin, [0.0, 0.0])
        assert snap.box.periodic.all()


def test_ids_with_gaps_and_unsorted():
    snap = next(iter(read_lammps_dump(SHEAR)))
    assert snap.ids.max() > snap.n_particles        # make_initial.py skips ids
    assert len(np.unique(snap.ids)) == snap.n_particles


@pytest.mark.parametrize("name", ["shear2d.atoms.dump.gz", "shear2d.atoms.dump.bz2"])
def test_compressed_by_suffix_and_by_magic(name, tmp_path):
    plain = list(read_lammps_dump(SHEAR))
    nosuffix = tmp_path / "atoms_without_suffix"
    shutil.copy(data(name), nosuffix)
    for path in (data(name), nosuffix):
        snaps = list(read_lammps_dump(path))
        assert len(snaps) == 3
        for a, b in zip(plain, snaps):
            np.testing.assert_array_equal(a.positions, b.positions)
            np.testing.assert_array_equal(a.ids, b.ids)


def test_suffix_that_lies_is_an_error(tmp_path):
    fake = tmp_path / "plain.dump.gz"
    shutil.copy(SHEAR, fake)
    with pytest.raises(FormatError, match="not compressed"):
        list(read_lammps_dump(fake))


def test_small_block_size_gives_same_frames():
    a = list(read_lammps_dump(SHEAR))
    b = list(read_lammps_dump(SHEAR, block_size=997))   # rows straddle every block boundary
    for x, y in zip(a, b):
        np.testing.assert_array_equal(x.positions, y.positions)
        np.testing.assert_array_equal(x.properties["fx"], y.properties["fx"])


def test_triclinic_3d_x_xs_xsu_and_dump_atom():
    x = list(read_lammps_dump(data("tri3d.x.dump")))
    xs = list(read_lammps_dump(data("tri3d.xs.dump")))
    xsu = list(read_lammps_dump(data("tri3d.xsu.dump")))
    atom = list(read_lammps_dump(data("tri3d.atom.dump"), radius=0.5))
    assert len(x) == len(xs) == len(xsu) == len(atom) == 3
    for a, b, c, d in zip(x, xs, xsu, atom):
        assert a.dim == 3
        np.testing.assert_allclose(a.box.lengths, [6.0, 5.0, 4.0], rtol=1e-14)
        assert (a.box.tilt, a.box.tilt_xz, a.box.tilt_yz) == pytest.approx((1.2, -0.8, 0.6), rel=1e-14)
        np.testing.assert_allclose(a.box.origin, 0.0, atol=1e-15)
        assert a.box == b.box == c.box
        np.testing.assert_array_equal(a.ids, b.ids)
        # scaled coordinates mapped through the tilted cell: 6 significant digits of s times L ~ 7 => 5e-5
        np.testing.assert_allclose(b.positions, a.positions, atol=6e-5)
        image = np.stack([a.properties[k] for k in ("ix", "iy", "iz")], 1)
        assert a.properties["ix"].dtype == np.int64
        unwrapped = a.positions + image @ a.box.matrix.T
        np.testing.assert_allclose(c.positions, unwrapped, atol=6e-5)
        np.testing.assert_array_equal(d.positions, a.positions)
        np.testing.assert_array_equal(d.radii, 0.5)
        assert a.angular_velocities.shape == (a.n_particles, 3)
        assert a.velocities.shape == (a.n_particles, 3)
    assert (image != 0).any(), "the fixture should exercise image flags"


def test_box_flip_tilt_jump():
    snaps = list(read_lammps_dump(data("shear2d.flip.dump"), radius={1: 0.5, 2: 0.7}))
    tilts = np.array([s.box.tilt for s in snaps])
    lx = snaps[0].box.lengths[0]
    np.testing.assert_allclose(tilts, [7.56, 7.98, 8.4, -7.98, -7.56], atol=1e-12)
    steps = np.diff(tilts)
    np.testing.assert_allclose(np.mod(steps, lx), 0.42, atol=1e-9)     # the jump is exactly -Lx
    # the lattice of images is unchanged by the flip: same reduced cell modulo Lx
    a, b = snaps[2].box, snaps[3].box
    np.testing.assert_allclose(a.cell[:, 0], b.cell[:, 0])
    types = snaps[0].properties["type"]
    np.testing.assert_array_equal(snaps[0].radii, np.where(types == 1, 0.5, 0.7))


def test_radius_required_and_type_mapping(tmp_path):
    with pytest.raises(FormatError, match="radius"):
        list(read_lammps_dump(data("shear2d.flip.dump")))
    with pytest.raises(FormatError, match="type 2"):
        list(read_lammps_dump(data("shear2d.flip.dump"), radius={1: 0.5}))
    snap = next(iter(read_lammps_dump(data("shear2d.flip.dump"), radius=0.25)))
    np.testing.assert_array_equal(snap.radii, 0.25)
    path = write(tmp_path / "d.dump", frame_text(5, [[1, 1, 2.0, 1, 1, 0], [2, 1, 3.0, 4, 4, 0]],
                                                 columns="id type diameter x y z"))
    snap = next(iter(read_lammps_dump(path)))
    np.testing.assert_array_equal(snap.radii, [1.0, 1.5])
    assert snap.timestep == 5


def test_frames_selection_skips_without_parsing(tmp_path):
    good = [[1, 1, 0.5, 1.0, 2.0, 0.0], [2, 1, 0.5, 3.0, 4.0, 0.0]]
    bad = [[1, 1, 0.5, "garbage", 2.0, 0.0], [2, 1, 0.5, 3.0, 4.0, 0.0]]
    text = frame_text(0, good) + frame_text(10, bad) + frame_text(20, good) + frame_text(30, good)
    path = write(tmp_path / "sel.dump", text)
    with pytest.raises(FormatError):
        list(read_lammps_dump(path))
    assert [s.timestep for s in read_lammps_dump(path, frames=2)] == [20]
    assert [s.timestep for s in read_lammps_dump(path, frames=slice(2, None))] == [20, 30]
    assert [s.timestep for s in read_lammps_dump(path, frames=slice(0, None, 2))] == [0, 20]
    assert [s.timestep for s in read_lammps_dump(path, frames=-1)] == [30]
    assert [s.timestep for s in read_lammps_dump(path, frames=slice(-2, None))] == [20, 30]
    assert list(read_lammps_dump(path, frames=slice(5, 9))) == []
    full = list(read_lammps_dump(SHEAR))
    one = list(read_lammps_dump(SHEAR, frames=1))
    assert len(one) == 1
    np.testing.assert_array_equal(one[0].positions, full[1].positions)


def test_changing_atom_counts_and_column_order(tmp_path):
    a = frame_text(0, [[3, 1, 1.1, 0.2, 0.5, 0.0], [7, 2, 2.2, 0.3, 0.5, 0.0]], columns="id type x y radius z")
    b = frame_text(1, [[9, 1, 0.4, 4.0, 5.0], [3, 1, 0.5, 1.0, 1.0], [1, 2, 0.6, 2.0, 2.0]],
                   columns="id type radius y x")
    snaps = list(read_lammps_dump(write(tmp_path / "n.dump", a + b)))
    assert [s.n_particles for s in snaps] == [2, 3]
    np.testing.assert_array_equal(snaps[0].positions, [[1.1, 0.2], [2.2, 0.3]])
    np.testing.assert_array_equal(snaps[0].radii, [0.5, 0.5])
    np.testing.assert_array_equal(snaps[1].positions, [[5.0, 4.0], [1.0, 1.0], [2.0, 2.0]])
    np.testing.assert_array_equal(snaps[1].ids, [9, 3, 1])


def test_dimension_detection(tmp_path):
    rows3 = [[1, 1, 0.5, 1.0, 1.0, 0.5], [2, 1, 0.5, 2.0, 2.0, 1.5]]
    rows2 = [[1, 1, 0.5, 1.0, 1.0, 0.0], [2, 1, 0.5, 2.0, 2.0, 0.0]]
    p3 = write(tmp_path / "a.dump", frame_text(0, rows3))
    p2 = write(tmp_path / "b.dump", frame_text(0, rows2))
    assert next(iter(read_lammps_dump(p3))).dim == 3
    assert next(iter(read_lammps_dump(p2))).dim == 2
    assert next(iter(read_lammps_dump(p2, dim=3))).dim == 3
    with pytest.raises(FormatError, match="same z"):
        list(read_lammps_dump(p3, dim=2))
    noz = write(tmp_path / "c.dump", frame_text(0, [[1, 1, 0.5, 1.0, 1.0]], columns="id type radius x y"))
    assert next(iter(read_lammps_dump(noz))).dim == 2
    with pytest.raises(FormatError, match="no z"):
        list(read_lammps_dump(noz, dim=3))
    # the first frame fixes the dimension: a later frame with varying z is an error in a 2D file
    mixed = write(tmp_path / "m.dump", frame_text(0, rows2) + frame_text(1, rows3))
    with pytest.raises(FormatError, match="same z"):
        list(read_lammps_dump(mixed))
    # vz must vanish in 2D
    vz = write(tmp_path / "v.dump", frame_text(0, [[1, 1, 0.5, 1.0, 1.0, 0.0, 0.1, 0.2, 0.3]],
                                               columns="id type radius x y z vx vy vz"))
    assert next(iter(read_lammps_dump(vz))).dim == 3
    with pytest.raises(FormatError, match="vz"):
        list(read_lammps_dump(vz, dim=2))


def test_orthogonal_header_nonperiodic_flags_and_time_units(tmp_path):
    text = frame_text(7, [[1, 1, 0.5, 1.0, 1.0, 0.0]], bounds=((-1, 9), (2, 12), (-0.5, 0.5)), flags="pp fs pp",
                      extra_items="ITEM: UNITS\nlj\nITEM: TIME\n0.125")
    snap = next(iter(read_lammps_dump(write(tmp_path / "o.dump", text))))
    assert snap.time == 0.125 and snap.timestep == 7
    np.testing.assert_array_equal(snap.box.periodic, [True, False])
    np.testing.assert_array_equal(snap.box.origin, [-1.0, 2.0])
    np.testing.assert_array_equal(snap.box.lengths, [10.0, 10.0])
    assert snap.box.tilt == 0.0


def test_bare_old_dump_atom_header(tmp_path):
    text = frame_text(0, [[1, 1, 0.1, 0.2, 0.5], [2, 1, 0.6, 0.7, 0.5]], columns="")
    snap = next(iter(read_lammps_dump(write(tmp_path / "old.dump", text), radius=0.5)))
    np.testing.assert_allclose(snap.positions, [[1.0, 2.0], [6.0, 7.0]])   # constant zs: 2D


@pytest.mark.parametrize("seed", range(4))
def test_bounding_box_inverse(seed):
    rng = np.random.default_rng(seed)
    lo = rng.uniform(-5, 5, 3)
    length = rng.uniform(1, 10, 3)
    xy, xz, yz = rng.uniform(-0.5, 0.5, 3) * length[[0, 0, 1]]
    hi = lo + length
    # LAMMPS's forward relations (Howto triclinic)
    lines = [[lo[0] + min(0, xy, xz, xy + xz), hi[0] + max(0, xy, xz, xy + xz), xy],
             [lo[1] + min(0, yz), hi[1] + max(0, yz), xz],
             [lo[2], hi[2], yz]]
    bounds, tilt = box_from_bounds(lines, True)
    np.testing.assert_allclose(bounds, np.stack([lo, hi], 1), atol=1e-12)
    np.testing.assert_allclose(tilt, [xy, xz, yz])


def test_compressed_truncated_stream_warns(tmp_path):
    raw = open(SHEAR, "rb").read()
    blob = gzip.compress(raw)
    cut = tmp_path / "cut.dump.gz"
    cut.write_bytes(blob[: int(len(blob) * 0.8)])
    from contactnet.errors import TruncatedFileWarning
    with pytest.warns(TruncatedFileWarning):
        snaps = list(read_lammps_dump(cut))
    assert 1 <= len(snaps) < 3
    cut2 = tmp_path / "cut.dump.bz2"
    blob = bz2.compress(raw)
    cut2.write_bytes(blob[: int(len(blob) * 0.5)])
    with pytest.warns(TruncatedFileWarning):
        list(read_lammps_dump(cut2))


def test_text_element_column_is_skipped(tmp_path):
    text = frame_text(0, [[1, 1, "Fe", 0.5, 1.0, 2.0, 0.0], [2, 1, "Cu", 0.5, 3.0, 4.0, 0.0]],
                      columns="id type element radius x y z")
    snap = next(iter(read_lammps_dump(write(tmp_path / "el.dump", text))))
    np.testing.assert_array_equal(snap.positions, [[1.0, 2.0], [3.0, 4.0]])
    assert "element" not in snap.properties
