"""Contact detection from geometry and contact states from forces (SPEC.md section 1)."""

from __future__ import annotations

import numpy as np

from . import _kernels
from ._validation import as_float_array, check_scalar
from .errors import ValidationError
from .snapshot import Contacts, Snapshot

__all__ = ["find_contacts", "find_neighbours", "classify_contacts"]


def _cell_grid(box, cutoff: float) -> np.ndarray:
    spacings = box.plane_spacings()
    n_cells = np.maximum(np.floor(spacings / cutoff), 1).astype(np.int64)
    # keep the grid bounded for very dilute or tiny systems
    while np.prod(n_cells.astype(np.float64)) > 8e7:
        n_cells = np.maximum(n_cells // 2, 1)
    return n_cells


def find_neighbours(snapshot: Snapshot, max_gap: float = 0.0, tol: float = 1e-5):
    """All pairs whose surface gap is below ``max_gap + tol * min(a_i, a_j)``.

    Parameters
    ----------
    snapshot : Snapshot
        Positions, radii and box (periodic and sheared boundaries honoured).
    max_gap : float
        Absolute gap threshold (0 for touching pairs; a lubrication cut-off
        for near neighbours).
    tol : float
        Tolerance relative to the smaller radius, so that pairs touching
        to the precision of the file count.

    Returns
    -------
    i, j : numpy.ndarray of int64, shape (M,)
        Pairs with ``i < j``, sorted by ``i`` then ``j``.
    branch : numpy.ndarray, shape (M, d)
        Minimum-image ``r_j - r_i``.
    gap : numpy.ndarray, shape (M,)
        ``|r_ij| - a_i - a_j``.

    Raises
    ------
    ValidationError
        When the search radius exceeds half of a periodic box's plane
        spacing, where the minimum image would no longer be unique.

    Notes
    -----
    Cell list in fractional coordinates, each cell at least one cut-off wide
    in real space under any tilt: O(N) time and memory for bounded size
    polydispersity.
    """
    max_gap = check_scalar(max_gap, "max_gap", nonnegative=True)
    tol = check_scalar(tol, "tol", nonnegative=True)
    box = snapshot.box
    radii = snapshot.radii
    n = snapshot.n_particles
    empty = (np.empty(0, np.int64), np.empty(0, np.int64), np.empty((0, box.dim)), np.empty(0))
    if n < 2:
        return empty
    amax = float(radii.max())
    cutoff = 2.0 * amax + max_gap + tol * amax
    spacing = box.plane_spacings()
    too_big = box.periodic & (cutoff > 0.5 * spacing)
    if too_big.any():
        a = int(np.argmax(too_big))
        raise ValidationError(
            f"search radius {cutoff:g} exceeds half the box width {0.5 * spacing[a]:g} along axis {a}; "
            "the minimum image is not unique (use a larger box or a smaller max_gap)", name="max_gap")
    n_cells = _cell_grid(box, cutoff)
    frac = box.fractional(snapshot.positions)
    per = box.periodic
    frac[:, per] -= np.floor(frac[:, per])
    capacity = 8 * n + 64
    while True:
        i, j, b, count = _kernels.neighbour_pairs(snapshot.positions, radii, frac, box.cell, box.periodic, n_cells,
                                                  max_gap, tol, capacity)
        if count <= capacity:
            break
        capacity = int(count)
    order = np.lexsort((j[:count], i[:count]))
    i, j, b = i[order], j[order], b[order]
    gap = np.sqrt(np.einsum("ij,ij->i", b, b)) - radii[i] - radii[j]
    return i, j, b, gap


def find_contacts(snapshot: Snapshot, tol: float = 1e-5) -> Contacts:
    """Contacts from geometry: pairs with gap ``h_ij < tol * min(a_i, a_j)``.

    Parameters
    ----------
    snapshot : Snapshot
        Positions, radii and box.
    tol : float
        Tolerance relative to the smaller radius (SPEC.md section 1).  The
        default 1e-5 keeps pairs that touch to the precision of a dump written
        with LAMMPS's default ``%g`` format only when they overlap; raise it
        for hard-particle packings written with few digits.

    Returns
    -------
    Contacts
        ``i < j``, with ``branch`` set and ``state`` None (friction state
        unknown: geometry alone cannot tell sliding from non-sliding);
        ``properties['gap']`` holds ``h_ij``.

    Examples
    --------
    >>> import numpy as np
    >>> from contactnet import Box, Snapshot
    >>> snap = Snapshot([[0.5, 0.5], [2.49, 0.5], [9.6, 0.5]], [1.0, 1.0, 1.0], Box([10.0, 10.0]))
    >>> c = find_contacts(snap)
    >>> c.pairs.tolist()
    [[0, 1], [0, 2]]

    References
    ----------
    SPEC.md section 1 (contacts detected from geometry).
    """
    i, j, b, gap = find_neighbours(snapshot, 0.0, tol)
    return Contacts(i, j, branch=b, properties={"gap": gap})


def classify_contacts(contacts: Contacts, mu: float, eps: float = 1e-6) -> Contacts:
    """Contact states from forces by the Coulomb criterion (SPEC.md section 1).

    Parameters
    ----------
    contacts : Contacts
        Must carry ``normal_force`` (N_c,) and ``tangential_force`` (N_c, d).
    mu : float
        Friction coefficient, ``>= 0``; ``numpy.inf`` means nothing slides;
        ``0`` makes every touching pair frictionless (state 3).
    eps : float
        Relative tolerance: sliding when ``|f_t| >= mu f_n (1 - eps)``.

    Returns
    -------
    Contacts
        A copy with ``state`` set: 1 sliding, 2 non-sliding, 3 frictionless
        (mu = 0), 0 for listed pairs that carry no force.

    Raises
    ------
    ValidationError
        When forces are missing or ``mu`` is negative or NaN.
    """
    if not isinstance(contacts, Contacts):
        raise ValidationError("classify_contacts needs a contactnet.Contacts", name="contacts")
    mu = check_scalar(mu, "mu", nonnegative=True, allow_inf=True)
    eps = check_scalar(eps, "eps", nonnegative=True)
    if contacts.normal_force is None or contacts.tangential_force is None:
        missing = "normal_force" if contacts.normal_force is None else "tangential_force"
        raise ValidationError(f"classify_contacts needs contact forces; '{missing}' is missing", name=missing)
    state = np.empty(len(contacts), np.int64)
    _kernels.coulomb_states(contacts.normal_force, contacts.tangential_force, mu, eps, state)
    return contacts.replace(state=state)
