"""The simulation box: edge lengths, periodicity and shear tilt (SPEC.md section 1)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from . import _kernels
from ._validation import as_bool_array, as_float_array, check_scalar
from .errors import ValidationError

__all__ = ["Box"]


@dataclass(frozen=True, eq=False, init=False)
class Box:
    """A 2D or 3D simulation box, possibly sheared (triclinic).

    The cell matrix has the box vectors as columns::

        a = (Lx, 0, 0),  b = (xy, Ly, 0),  c = (xz, yz, Lz)

    ``xy`` is LAMMPS's triclinic tilt or the Lees–Edwards offset
    ``strain * Ly``; any value is accepted (it is reduced modulo ``Lx``
    internally, which leaves the lattice of images unchanged, so a LAMMPS box
    flip from ``+Lx/2`` to ``-Lx/2`` gives the same minimum images).

    Parameters
    ----------
    lengths : array_like, shape (d,)
        Edge lengths ``Lx, Ly[, Lz]`` (> 0), d = 2 or 3.
    periodic : bool or array_like of bool, shape (d,)
        Periodic flag for all axes or per axis.  Default True.
    tilt : float
        Shear tilt ``xy`` (flow x, gradient y).  Default 0.
    tilt_xz, tilt_yz : float
        The other two LAMMPS tilt factors (3D only).  Default 0.
    origin : array_like, shape (d,), optional
        Lower corner (LAMMPS ``xlo, ylo, zlo``).  Default zeros.

    Raises
    ------
    ValidationError
        Non-positive or non-finite lengths, wrong dimension, tilt in 2D for
        ``xz``/``yz``, or a tilt on a non-periodic gradient axis.

    Examples
    --------
    >>> box = Box([10.0, 10.0], tilt=2.5)
    >>> box.minimum_image([[1.0, 9.0]])
    array([[-1.5, -1. ]])
    """

    lengths: np.ndarray
    periodic: np.ndarray
    tilt: float
    tilt_xz: float
    tilt_yz: float
    origin: np.ndarray
    cell: np.ndarray = field(repr=False)

    def __init__(self, lengths, periodic=True, tilt=0.0, *, tilt_xz=0.0, tilt_yz=0.0, origin=None):
        lengths = as_float_array(lengths, "lengths", (None,), positive=True, copy=True)
        d = lengths.shape[0]
        if d not in (2, 3):
            raise ValidationError(f"array 'lengths' has {d} entries; expected 2 (2D) or 3 (3D)", name="lengths")
        if np.ndim(periodic) == 0:
            periodic = np.full(d, bool(periodic))
        periodic = as_bool_array(periodic, "periodic", (d,)).copy()
        tilt = check_scalar(tilt, "tilt")
        tilt_xz = check_scalar(tilt_xz, "tilt_xz")
        tilt_yz = check_scalar(tilt_yz, "tilt_yz")
        if d == 2 and (tilt_xz != 0.0 or tilt_yz != 0.0):
            raise ValidationError("tilt_xz and tilt_yz exist only in 3D; a 2D box has only 'tilt' (xy)")
        origin = np.zeros(d) if origin is None else as_float_array(origin, "origin", (d,), copy=True)
        cell = np.diag(lengths)
        cell[0, 1] = tilt
        if d == 3:
            cell[0, 2] = tilt_xz
            cell[1, 2] = tilt_yz
        lengths.flags.writeable = False
        periodic.flags.writeable = False
        origin.flags.writeable = False
        reduced = cell.copy()
        # Reduce the tilts: adding a lattice vector to another leaves the lattice unchanged.
        if periodic[0]:
            reduced[0, 1] -= np.floor(reduced[0, 1] / lengths[0] + 0.5) * lengths[0]
        if d == 3 and periodic[1]:
            n = np.floor(reduced[1, 2] / lengths[1] + 0.5)
            reduced[:, 2] -= n * reduced[:, 1]
        if d == 3 and periodic[0]:
            reduced[0, 2] -= np.floor(reduced[0, 2] / lengths[0] + 0.5) * lengths[0]
        reduced.flags.writeable = False
        for name, value in (("lengths", lengths), ("periodic", periodic), ("tilt", tilt),
                            ("tilt_xz", tilt_xz), ("tilt_yz", tilt_yz), ("origin", origin),
                            ("cell", reduced)):
            object.__setattr__(self, name, value)
        object.__setattr__(self, "_matrix", cell)

    # ------------------------------------------------------------------
    @property
    def dim(self) -> int:
        """Spatial dimension d (2 or 3)."""
        return int(self.lengths.shape[0])

    @property
    def volume(self) -> float:
        """Box volume (area in 2D): the product of the edge lengths."""
        return float(np.prod(self.lengths))

    @property
    def matrix(self) -> np.ndarray:
        """(d, d) cell matrix with the tilts as given (columns = box vectors)."""
        return self._matrix.copy()

    @property
    def strain(self) -> float:
        """Shear strain ``tilt / Ly`` implied by the tilt (modulo ``Lx / Ly``)."""
        return self.tilt / float(self.lengths[1])

    def __repr__(self) -> str:
        tilt = f", tilt={self.tilt:g}" if self.tilt else ""
        per = self.periodic.tolist()
        per = per[0] if all(p == per[0] for p in per) else per
        return f"Box(lengths={self.lengths.tolist()}, periodic={per}{tilt})"

    def __eq__(self, other) -> bool:
        if not isinstance(other, Box):
            return NotImplemented
        return (np.array_equal(self.lengths, other.lengths) and np.array_equal(self.periodic, other.periodic)
                and self.tilt == other.tilt and self.tilt_xz == other.tilt_xz and self.tilt_yz == other.tilt_yz
                and np.array_equal(self.origin, other.origin))

    __hash__ = None

    # ------------------------------------------------------------------
    def minimum_image(self, dr) -> np.ndarray:
        """Minimum-image pair vectors under periodicity and tilt.

        Wraps ``dz`` first (shifting by the third box vector), then ``dy``
        (shifting ``dx`` by the tilt ``xy``), then ``dx`` by ``Lx``: the rule
        of SPEC.md section 1, used by every pair vector in contactnet.

        Parameters
        ----------
        dr : array_like, shape (d,) or (M, d)
            Pair vectors ``r_j - r_i``.

        Returns
        -------
        numpy.ndarray, same shape as ``dr``
            Wrapped vectors (a new array).
        """
        arr = np.asarray(dr, dtype=np.float64)
        single = arr.ndim == 1
        arr2 = as_float_array(np.atleast_2d(arr), "dr", (None, self.dim))
        out = np.empty_like(arr2)
        _kernels.minimum_image_many(arr2, self.cell, self.periodic, out)
        return out[0] if single else out

    def fractional(self, positions) -> np.ndarray:
        """Fractional coordinates ``s = H^-1 (r - origin)``, shape (N, d), not wrapped."""
        pos = as_float_array(positions, "positions", (None, self.dim))
        return np.linalg.solve(self.cell, (pos - self.origin).T).T

    def wrap(self, positions) -> np.ndarray:
        """Positions mapped into the primary cell along periodic axes, shape (N, d)."""
        s = self.fractional(positions)
        s[:, self.periodic] -= np.floor(s[:, self.periodic])
        return s @ self.cell.T + self.origin

    def plane_spacings(self) -> np.ndarray:
        """Distance between opposite faces of the cell, per axis, shape (d,).

        This, not the edge length, limits cell-list sizes and the largest
        cut-off that has a unique minimum image under tilt.
        """
        h = self.cell
        if self.dim == 2:
            vol = abs(np.linalg.det(h))
            return np.array([vol / np.linalg.norm(h[:, 1]), vol / np.linalg.norm(h[:, 0])])
        vol = abs(np.linalg.det(h))
        a, b, c = h[:, 0], h[:, 1], h[:, 2]
        return np.array([vol / np.linalg.norm(np.cross(b, c)), vol / np.linalg.norm(np.cross(c, a)),
                         vol / np.linalg.norm(np.cross(a, b))])

    def with_tilt(self, tilt: float) -> "Box":
        """A copy of this box with another ``xy`` tilt."""
        return Box(self.lengths, self.periodic, tilt, tilt_xz=self.tilt_xz, tilt_yz=self.tilt_yz, origin=self.origin)
