"""Stress from pair forces and per-particle stresslets, split by force kind (SPEC.md section 4)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping

import numpy as np

from .._validation import as_float_array
from ..errors import ValidationError
from . import _kernels
from ._common import check_snapshot, square_tensor

__all__ = ["StressParts", "stress_parts", "stress_tensor", "particle_stresslets", "StressInvariants",
           "stress_invariants", "StressHistogram", "stress_histogram", "stress_fractions"]

#: Pair-force columns of :class:`contactnet.Contacts` and the stress part each feeds.
_PAIR_KINDS = (("lubrication_force", "hydrodynamic"), ("repulsive_force", "repulsive"))
#: Stresslet keys read as the same parts (aliases a source may use).
_STRESSLET_ALIASES = {"contact": "contact", "hydrodynamic": "hydrodynamic", "lubrication": "hydrodynamic",
                      "hydro": "hydrodynamic", "repulsive": "repulsive", "repulsion": "repulsive"}


_CONTACT = object()        # marker: the contact force, built inside the kernels from f_n and f_t


def _pair_force_kinds(snapshot):
    """(part name, force array (N_c, d) or the contact marker) for each pair-force kind the contacts carry."""
    c = snapshot.contacts
    if c is None:
        return []
    out = []
    if c.normal_force is not None or c.tangential_force is not None:
        out.append(("contact", _CONTACT))
    for column, part in _PAIR_KINDS:
        arr = getattr(c, column)
        if arr is not None:
            out.append((part, arr))
    return out


def _contact_arrays(snapshot):
    c = snapshot.contacts
    d = snapshot.dim
    fn = c.normal_force if c.normal_force is not None else np.empty(0)
    ft = c.tangential_force if c.tangential_force is not None else np.empty((0, d))
    return fn, c.normal_force is not None, ft, c.tangential_force is not None


def _stresslet_kinds(snapshot, taken):
    """(part name, stresslets (N, d, d)) for stresslet kinds not already given as pair forces."""
    parts = {}
    for key, arr in snapshot.stresslets.items():
        part = _STRESSLET_ALIASES.get(key.lower(), key)
        if part in taken or part == "total":
            continue
        parts[part] = parts.get(part, 0.0) + arr
    if not parts and not taken and "total" in snapshot.stresslets:
        parts["total"] = snapshot.stresslets["total"]
    return list(parts.items())


@dataclass(frozen=True)
class StressParts:
    """The stress tensor of a snapshot, kept apart by force kind.

    Attributes
    ----------
    parts : mapping of str to numpy.ndarray, shape (d, d)
        ``sigma`` of each kind present: ``"contact"`` (normal + tangential
        contact force), ``"hydrodynamic"`` (lubrication), ``"repulsive"``, and
        any further stresslet kinds the source gave.
    total : numpy.ndarray, shape (d, d)
        Their sum.
    volume : float
        V (area in 2D).
    sources : mapping of str to str
        ``"pairs"`` or ``"stresslets"``: where each part came from.
    """

    parts: Mapping[str, np.ndarray]
    total: np.ndarray
    volume: float
    sources: Mapping[str, str]

    def __getitem__(self, kind: str) -> np.ndarray:
        """The part of one kind, or zeros when the snapshot carries none of it."""
        if kind == "total":
            return self.total
        return self.parts.get(kind, np.zeros_like(self.total))

    @property
    def contact(self) -> np.ndarray:
        """Contact part (zeros if absent)."""
        return self["contact"]

    @property
    def hydrodynamic(self) -> np.ndarray:
        """Hydrodynamic (lubrication) part (zeros if absent)."""
        return self["hydrodynamic"]

    lubrication = hydrodynamic

    @property
    def repulsive(self) -> np.ndarray:
        """Repulsive part (zeros if absent)."""
        return self["repulsive"]


def stress_parts(snapshot, source: str = "auto") -> StressParts:
    """Stress tensor ``sigma = (1/V) sum_c r_ij (x) F_ij`` of every force kind the snapshot carries.

    Parameters
    ----------
    snapshot : Snapshot
        Pair forces from the contacts: the contact force
        :meth:`Snapshot.contact_forces` (``-f_n n_ij + f_t``, by j on i) when
        normal or tangential forces are present, and ``lubrication_force``,
        ``repulsive_force`` when present, all with
        :meth:`Snapshot.branch_vectors`.  A kind the contacts do not carry is
        taken from ``snapshot.stresslets`` when the source gave per-particle
        stresslets (``sum_i S_i / V``; keys ``contact``, ``hydrodynamic`` or
        ``lubrication``, ``repulsive``, others kept under their own name;
        ``total`` used only when nothing else is given).  Stresslets must follow
        the same convention (tension positive).
    source : {"auto", "pairs", "stresslets"}
        ``"auto"`` as above; ``"pairs"`` pair forces only; ``"stresslets"``
        the source's per-particle stresslets only.  The two splits can
        differ while their totals agree: the pair split assigns each force to
        the kind that exerts it, while LF-DEM (and
        :mod:`contactnet.simulators.lfdem2d`) split the stress by what drives
        the motion, so their ``"contact"`` stresslets include the lubrication
        response to contact forces.  Use ``"stresslets"`` to reproduce the
        engine's contact / hydrodynamic viscosities.

    Returns
    -------
    StressParts

    Raises
    ------
    ValidationError
        When the snapshot carries neither pair forces nor stresslets.

    Examples
    --------
    >>> import numpy as np
    >>> from contactnet import Box, Contacts, Snapshot
    >>> c = Contacts([0], [1], state=[3], normal_force=[2.0])    # a compressed pair
    >>> snap = Snapshot([[0.0, 0.0], [1.0, 0.0]], [0.5, 0.5], Box([10.0, 10.0]), c)
    >>> stress_parts(snap).contact.tolist()
    [[-0.02, 0.0], [0.0, 0.0]]

    References
    ----------
    SPEC.md section 4 (sign: tension positive, so a compressed pair gives
    ``sigma_xx < 0`` and pressure ``-tr(sigma)/d > 0``); seed 001 (stress
    split into hydrodynamic and contact parts); seed 004 eq 3.

    Notes
    -----
    O(N_c) per kind; the contact force is assembled inside the kernel, so
    no (N_c, d) force array is allocated.
    """
    snapshot = check_snapshot(snapshot, "stress_parts")
    if source not in ("auto", "pairs", "stresslets"):
        raise ValidationError(f"'source' must be 'auto', 'pairs' or 'stresslets' (got {source!r})", name="source")
    d = snapshot.dim
    volume = snapshot.box.volume
    parts, sources = {}, {}
    kinds = [] if source == "stresslets" else _pair_force_kinds(snapshot)
    if kinds:
        branch = snapshot.branch_vectors()
        for part, force in kinds:
            m = parts.get(part, np.zeros((d, d)))
            if force is _CONTACT:
                _kernels.contact_moment(branch, *_contact_arrays(snapshot), m)
            else:
                _kernels.pair_moment(branch, np.ascontiguousarray(force), m)
            parts[part] = m
            sources[part] = "pairs"
    if source != "pairs":
        for part, s in _stresslet_kinds(snapshot, set(parts)):
            parts[part] = s.sum(axis=0)
            sources[part] = "stresslets"
    if not parts:
        raise ValidationError("this snapshot carries no pair forces (contacts.normal_force, tangential_force, "
                              "lubrication_force, repulsive_force) and no per-particle stresslets; the stress "
                              "cannot be computed", name="contacts")
    parts = {k: v / volume for k, v in parts.items()}
    total = np.zeros((d, d))
    for v in parts.values():
        total = total + v
    return StressParts(parts, total, volume, sources)


def stress_tensor(snapshot) -> np.ndarray:
    """Total stress tensor ``sigma`` (d, d) summed over every force kind (tension positive).

    Parameters
    ----------
    snapshot : Snapshot
        See :func:`stress_parts` for which forces and stresslets enter.

    Returns
    -------
    numpy.ndarray, shape (d, d)

    Raises
    ------
    ValidationError
        Neither pair forces nor stresslets.

    Examples
    --------
    >>> import numpy as np
    >>> from contactnet import Box, Contacts, Snapshot
    >>> c = Contacts([0], [1], state=[3], normal_force=[2.0])
    >>> snap = Snapshot([[0.0, 0.0], [1.0, 0.0]], [0.5, 0.5], Box([10.0, 10.0]), c)
    >>> float(stress_invariants(stress_tensor(snap)).pressure)
    0.01

    References
    ----------
    SPEC.md section 4: ``sigma = (1/V) sum_c r_ij (x) F_ij``.

    Notes
    -----
    ``stress_parts(snapshot).total``; O(N_c) per force kind.
    """
    return stress_parts(snapshot).total


def particle_stresslets(snapshot, kind: str = "total") -> np.ndarray:
    """Per-particle stresslets ``S_i = (1/2) sum_j r_ij (x) F_ij`` with ``sum_i S_i = V sigma``.

    Parameters
    ----------
    snapshot : Snapshot
        Pair forces (and/or stresslets) as in :func:`stress_parts`.
    kind : str
        ``"total"`` (every kind) or one part: ``"contact"``,
        ``"hydrodynamic"``, ``"repulsive"``.

    Returns
    -------
    numpy.ndarray, shape (N, d, d)
        Zeros for particles without forces.  Not symmetric in general
        (tangential forces).

    Raises
    ------
    ValidationError
        Unknown kind, or neither pair forces nor stresslets of that kind.

    Examples
    --------
    >>> import numpy as np
    >>> from contactnet import Box, Contacts, Snapshot
    >>> c = Contacts([0], [1], state=[3], normal_force=[2.0])
    >>> snap = Snapshot([[0.0, 0.0], [1.0, 0.0]], [0.5, 0.5], Box([10.0, 10.0]), c)
    >>> particle_stresslets(snap)[:, 0, 0].tolist()
    [-1.0, -1.0]

    References
    ----------
    SPEC.md section 4 (per-particle stresslet); seed 001 eq 3 (particle
    stress contributions).

    Notes
    -----
    O(N_c + N d^2).
    """
    snapshot = check_snapshot(snapshot, "particle_stresslets")
    n, d = snapshot.n_particles, snapshot.dim
    out = np.zeros((n, d, d))
    found = False
    kinds = _pair_force_kinds(snapshot)
    taken = set()
    if kinds:
        branch = snapshot.branch_vectors()
        c = snapshot.contacts
        for part, force in kinds:
            taken.add(part)
            if kind in ("total", part):
                if force is _CONTACT:
                    _kernels.contact_particle_moments(c.i, c.j, branch, *_contact_arrays(snapshot), out)
                else:
                    _kernels.particle_moments(c.i, c.j, branch, np.ascontiguousarray(force), out)
                found = True
    for part, s in _stresslet_kinds(snapshot, taken):
        if kind in ("total", part):
            out += s
            found = True
    if not found:
        raise ValidationError(f"this snapshot carries no forces or stresslets of kind {kind!r}", name="kind")
    return out


@dataclass(frozen=True)
class StressInvariants:
    """Scalar measures of a stress tensor (SPEC.md section 4).

    Attributes
    ----------
    pressure : float
        ``Pi = -tr(sigma)/d`` (positive in compression).
    shear : float
        ``sigma_xy`` (symmetric part).
    n1 : float
        ``sigma_xx - sigma_yy``.
    n2 : float
        ``sigma_yy - sigma_zz`` in 3D; NaN in 2D (no vorticity axis).
    """

    pressure: float
    shear: float
    n1: float
    n2: float


def stress_invariants(sigma) -> StressInvariants:
    """Pressure, shear stress and normal stress differences of a stress tensor.

    Parameters
    ----------
    sigma : array_like, shape (d, d)
        Stress, tension positive.

    Returns
    -------
    StressInvariants
        ``n2`` is NaN in 2D.

    Examples
    --------
    >>> r = stress_invariants([[-3.0, 0.5], [0.5, -1.0]])
    >>> r.pressure, r.shear, r.n1
    (2.0, 0.5, -2.0)

    Raises
    ------
    ValidationError
        Not a finite 2x2 or 3x3 array.

    References
    ----------
    SPEC.md section 4.

    Notes
    -----
    ``shear`` uses the symmetric part because tangential forces make the
    pair-force stress slightly asymmetric.
    """
    s = square_tensor(sigma, "sigma")
    d = s.shape[0]
    n2 = float(s[1, 1] - s[2, 2]) if d == 3 else float("nan")
    return StressInvariants(float(-np.trace(s) / d), float(0.5 * (s[0, 1] + s[1, 0])), float(s[0, 0] - s[1, 1]), n2)


@dataclass(frozen=True)
class StressHistogram:
    """A normalised histogram P(x) of a stress time series.

    Attributes
    ----------
    edges : numpy.ndarray, shape (n_bins + 1,)
    centres : numpy.ndarray, shape (n_bins,)
    density : numpy.ndarray, shape (n_bins,)
        Integrates to 1 over the edges.
    mean, std : float
        Of the samples.
    n_samples : int
    """

    edges: np.ndarray
    centres: np.ndarray
    density: np.ndarray
    mean: float
    std: float
    n_samples: int


def stress_histogram(values, bins=50, range=None, normalize_by_mean: bool = False) -> StressHistogram:
    """Distribution P(sigma) or P(Pi) of a stress time series (seed 001 Figs. 3-4).

    Parameters
    ----------
    values : array_like, shape (T,)
        One stress measure per configuration (e.g. ``sigma_xy`` or ``Pi``).
    bins : int or array_like
        As :func:`numpy.histogram`.
    range : (float, float), optional
    normalize_by_mean : bool
        Histogram ``x / <x>`` instead of ``x`` (seed 001 plots ``sigma/<sigma>``).

    Returns
    -------
    StressHistogram

    Raises
    ------
    ValidationError
        Empty or non-finite input, or a zero mean with ``normalize_by_mean``.

    Examples
    --------
    >>> import numpy as np
    >>> h = stress_histogram([1.0, 2.0, 2.0, 3.0], bins=3)
    >>> np.round(h.density, 12).tolist(), h.mean
    ([0.375, 0.75, 0.375], 2.0)

    References
    ----------
    Seed 001 section III C (shear stress and particle pressure distributions).

    Notes
    -----
    :func:`numpy.histogram` with ``density=True``; O(T).
    """
    x = as_float_array(values, "values", (None,))
    if x.size == 0:
        raise ValidationError("array 'values' is empty; expected one stress value per configuration", name="values")
    if normalize_by_mean:
        m = x.mean()
        if m == 0:
            raise ValidationError("the mean of 'values' is zero; cannot normalise by it", name="values")
        x = x / m
    density, edges = np.histogram(x, bins=bins, range=range, density=True)
    return StressHistogram(edges, 0.5 * (edges[1:] + edges[:-1]), density, float(x.mean()), float(x.std()),
                           int(x.size))


def stress_fractions(series, component: str = "xy") -> dict:
    """Fraction of the stress carried by each force kind over a time series (seed 001 Fig. 5).

    Parameters
    ----------
    series : sequence of StressParts or Snapshot
        Configurations (snapshots are passed through :func:`stress_parts`).
    component : {"xy", "pressure", "n1", "n2"}
        The scalar compared: ``sigma_xy``, ``Pi``, ``N1`` or ``N2``.

    Returns
    -------
    dict of str to float
        ``<x_kind> / <x_total>`` per kind (time averages taken first), e.g.
        ``{"contact": 0.8, "hydrodynamic": 0.2}``; the fractions sum to 1.

    Raises
    ------
    ValidationError
        Empty series, unknown component, or a zero mean total.

    Examples
    --------
    >>> import numpy as np
    >>> p = StressParts({"contact": np.array([[0, 3.0], [3.0, 0]]), "hydrodynamic": np.array([[0, 1.0], [1.0, 0]])},
    ...                 np.array([[0, 4.0], [4.0, 0]]), 1.0, {})
    >>> stress_fractions([p])
    {'contact': 0.75, 'hydrodynamic': 0.25}

    References
    ----------
    Seed 001, Fig. 5 (fractions ``sigma_H/sigma`` and ``sigma_C/sigma``).

    Notes
    -----
    Ratio of time averages (not the average of per-frame ratios, which is
    unstable when the total passes near zero).  O(T N_c).
    """
    getters = {"xy": lambda s: s.shear, "pressure": lambda s: s.pressure, "n1": lambda s: s.n1,
               "n2": lambda s: s.n2}
    if component not in getters:
        raise ValidationError(f"component must be one of {sorted(getters)} (got {component!r})", name="component")
    get = getters[component]
    sums: dict = {}
    total = 0.0
    count = 0
    for item in series:
        parts = item if isinstance(item, StressParts) else stress_parts(item)
        total += get(stress_invariants(parts.total))
        for k, v in parts.parts.items():
            sums[k] = sums.get(k, 0.0) + get(stress_invariants(v))
        count += 1
    if count == 0:
        raise ValidationError("stress_fractions needs at least one configuration", name="series")
    if total == 0 or not np.isfinite(total):
        raise ValidationError(f"the mean total {component} stress is {total / count:g}; fractions are undefined",
                              name="series")
    return {k: float(v / total) for k, v in sums.items()}
