"""Per-frame analysis of a snapshot into a flat row of scalars, and the summary over a series.

This is the one place that decides *which* quantities a frame yields; every
quantity is computed by the analysis packages (``contactnet.rigidity``,
``contactnet.network``, ``contactnet.fabric``), never here.  A row is a flat
``dict`` of ``str -> float | int`` so that rows from many processes or Dask
workers are small and can be gathered into one table
(:func:`contactnet.workflows.table.rows_to_columns`).

Columns (those the input allows; see :data:`COLUMN_DOCS` for all of them):

- frame metadata: ``time``, ``timestep``, ``strain``, ``n_particles``,
  ``n_contacts``, ``n_sliding``, ``n_non_sliding``, ``n_frictionless``, and the
  source's own per-frame scalars (``rate``, ``eta_r``, ... from a store);
- rigidity (SPEC.md section 2): ``m_rig``, ``n_clusters``,
  ``rigid_largest_fraction``, ``n_independent``, ``n_redundant``,
  ``n_floppy``, ``rigid_wraps_x/y[/z]``;
- network (section 3): ``z_mean``, ``z2_mean``, ``z_net``,
  ``molloy_reed_s``, ``largest_fraction``, ``n_triangles``,
  ``network_wraps_x/y[/z]``;
- fabric (section 4): ``anisotropy``, ``fabric_angle``,
  ``anisotropy_force``, ``fabric_xx/xy/yy``;
- stress (section 4): ``sigma_xx``, ``sigma_xy``, ``sigma_yy`` (and the z
  components in 3D), ``pressure``, ``n1`` (and ``n2`` in 3D), and
  ``eta_r`` = sigma_xy / (eta_0 rate) when the source gives a rate and the
  user an ``eta_0`` but the source has no ``eta_r`` of its own.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import ConfigError, ValidationError
from ..snapshot import FRICTIONLESS, NON_SLIDING, SLIDING, Snapshot

__all__ = ["ANALYSES", "AnalysisOptions", "analyze_snapshot", "analyze_snapshots", "summarize", "COLUMN_DOCS",
           "format_summary", "prepare_snapshot", "frame_rigidity", "COLUMN_ORDER"]

#: The analyses a frame can get, in the order they are run.
ANALYSES = ("rigidity", "network", "fabric", "stress")

_AXES = "xyz"

COLUMN_DOCS = {
    "source": "index of the input file (attrs['sources'] of the table)",
    "frame": "frame index within its input file",
    "time": "simulation time of the frame",
    "timestep": "timestep of the frame (LAMMPS)",
    "strain": "accumulated shear strain",
    "n_particles": "particles N",
    "n_contacts": "pairs in the contact list (any state)",
    "n_sliding": "contacts in state 1",
    "n_non_sliding": "contacts in state 2",
    "n_frictionless": "contacts in state 3",
    "m_rig": "fraction of particles in a rigid cluster (seed 002 eq 18)",
    "n_clusters": "number of rigid clusters",
    "rigid_largest_fraction": "particles in the largest rigid cluster / N",
    "n_independent": "independent constraints of the pebble game",
    "n_redundant": "redundant constraints",
    "n_floppy": "floppy modes k N - independent",
    "z_mean": "<Z> of the frictional contact graph",
    "z2_mean": "<Z^2> of the frictional contact graph",
    "z_net": "frictional contacts per particle with at least one (Z_net)",
    "molloy_reed_s": "Molloy-Reed mean cluster size from this frame's <Z>, <Z^2> (inf past threshold)",
    "largest_fraction": "p, fraction of particles in the largest frictional cluster",
    "n_triangles": "3-cycles of the frictional contact graph",
    "triangle_fraction": "fraction of particles in at least one 3-cycle",
    "rattler_fraction": "fraction of particles without a frictional contact",
    "n_network_clusters": "connected clusters of the frictional graph (isolated particles included)",
    "anisotropy": "A = 1 - lambda_min/lambda_max of the contact fabric",
    "fabric_angle": "principal direction of the fabric (radians from x)",
    "anisotropy_force": "A of the force-weighted fabric (seed 002 eq 26)",
    "sigma_xx": "stress from the frame's pair forces and stresslets, (1/V) sum r (x) F, tension positive, in the "
                "source's force/length^(d-1) units (not sigma_0); also sigma_xy, sigma_yy (and z components in 3D)",
    "sigma_xy": "shear stress from the frame's forces (see sigma_xx)",
    "sigma_yy": "see sigma_xx",
    "rigid_wraps_x": "1 when a rigid cluster wraps the periodic box along x (also _y, _z)",
    "network_wraps_x": "1 when a frictional cluster wraps the box along x (also _y, _z)",
    "fabric_xx": "contact fabric tensor R = <n (x) n> (also fabric_xy, fabric_yy, ...)",
    "pressure": "Pi = -tr(sigma)/d",
    "n1": "N1 = sigma_xx - sigma_yy",
    "n2": "N2 = sigma_yy - sigma_zz (3D)",
    "sigma_xy_contact": "contact part of sigma_xy (also _hydrodynamic, _repulsive, ... when the source splits them)",
    "eta_r": "relative viscosity (from the source, or sigma_xy/(eta_0 rate))",
    "rate": "shear rate (from the source)",
}


#: Column order of a table: metadata, rigidity, network, fabric, stress, then the source's own scalars.
COLUMN_ORDER = (
    "source", "frame", "time", "timestep", "strain", "n_particles", "n_contacts", "n_sliding", "n_non_sliding",
    "n_frictionless",
    "m_rig", "n_clusters", "rigid_largest_fraction", "n_independent", "n_redundant", "n_floppy",
    "rigid_wraps_x", "rigid_wraps_y", "rigid_wraps_z",
    "z_mean", "z2_mean", "z_net", "molloy_reed_s", "largest_fraction", "n_triangles", "triangle_fraction",
    "rattler_fraction", "n_network_clusters", "network_wraps_x", "network_wraps_y", "network_wraps_z",
    "anisotropy", "fabric_angle", "anisotropy_force", "fabric_xx", "fabric_xy", "fabric_xz", "fabric_yy",
    "fabric_yz", "fabric_zz",
    "sigma_xx", "sigma_xy", "sigma_xz", "sigma_yy", "sigma_yz", "sigma_zz", "pressure", "n1", "n2",
    "sigma_xy_contact", "sigma_xy_hydrodynamic", "sigma_xy_repulsive",
    "rate", "eta_r",
)


@dataclass(frozen=True)
class AnalysisOptions:
    """What to compute for each frame.

    Parameters
    ----------
    analyses : tuple of str
        Subset of :data:`ANALYSES`.
    mu : float, optional
        Friction coefficient: contacts without a state but with forces are
        classified by the Coulomb criterion (``numpy.inf`` allowed).  States
        the source gives (LF-DEM, a simulator's store) are kept as they are.
    rigidity_model : {"frictional", "central"}
        The (3,3) frictional game or the (2,3) central-force game.
    include_sliding : bool
        Count sliding contacts in the frictional network (SPEC.md section 3).
    contact_tol : float, optional
        Detect contacts from geometry (``contactnet.find_contacts``) with this
        tolerance when a frame has no contact list.
    species_radius : float, optional
        Particles with radius below this are species 0 (small), the others 1,
        when the input gives no species.
    eta_0 : float, optional
        Solvent viscosity, to derive eta_r = sigma_xy / (eta_0 rate) when the
        source gives a rate but no eta_r.

    Raises
    ------
    ConfigError
        Unknown analysis or model names.
    """

    analyses: tuple = ANALYSES
    mu: float | None = None
    rigidity_model: str = "frictional"
    include_sliding: bool = False
    contact_tol: float | None = None
    species_radius: float | None = None
    eta_0: float | None = None
    extra: dict = field(default_factory=dict)

    def __post_init__(self):
        analyses = tuple(self.analyses)
        unknown = [a for a in analyses if a not in ANALYSES]
        if unknown:
            raise ConfigError(f"unknown analysis {unknown[0]!r}; choose from {', '.join(ANALYSES)}")
        object.__setattr__(self, "analyses", analyses)
        if self.rigidity_model not in ("frictional", "central"):
            raise ConfigError(f"rigidity_model must be 'frictional' or 'central' (got {self.rigidity_model!r})")
        if self.mu is not None and not (self.mu >= 0):
            raise ConfigError(f"mu must be >= 0 or inf (got {self.mu})")


def prepare_snapshot(snapshot: Snapshot, options: AnalysisOptions) -> Snapshot:
    """The snapshot the analyses see: contacts found, states classified, species assigned.

    Parameters
    ----------
    snapshot : Snapshot
    options : AnalysisOptions

    Returns
    -------
    Snapshot
        ``snapshot`` itself when nothing had to change.
    """
    from ..contacts import classify_contacts, find_contacts

    changes = {}
    contacts = snapshot.contacts
    if contacts is None and options.contact_tol is not None:
        contacts = find_contacts(snapshot, tol=options.contact_tol)
        changes["contacts"] = contacts
    if (contacts is not None and contacts.state is None and options.mu is not None
            and contacts.normal_force is not None and contacts.tangential_force is not None):
        changes["contacts"] = classify_contacts(contacts, options.mu)
    if snapshot.species is None and options.species_radius is not None:
        changes["species"] = (snapshot.radii >= options.species_radius).astype(np.int64)
    return snapshot.replace(**changes) if changes else snapshot


def frame_rigidity(snapshot: Snapshot, mu=None, model: str = "frictional"):
    """The prepared snapshot and its rigid clusters, with the same contact states the table uses.

    Parameters
    ----------
    snapshot : Snapshot
        With contacts.
    mu : float, optional
        Classifies stateless contacts that carry forces (source states are kept).
    model : {"frictional", "central"}

    Returns
    -------
    snapshot : Snapshot
        :func:`prepare_snapshot` of the input (states set when ``mu`` allowed it).
    rigidity : contactnet.rigidity.RigidityResult
    """
    from ..rigidity import rigid_clusters

    snap = prepare_snapshot(snapshot, AnalysisOptions(mu=mu, rigidity_model=model))
    return snap, rigid_clusters(snap, mu=None, model=model)


def _wrap_columns(prefix, wraps, d):
    w = np.asarray(wraps, dtype=bool).reshape(-1, d) if np.size(wraps) else np.zeros((0, d), dtype=bool)
    return {f"{prefix}_wraps_{_AXES[a]}": int(w[:, a].any()) for a in range(d)}


def _tensor_columns(prefix, tensor, d):
    """The upper triangle of a symmetric d x d tensor as ``{prefix}_xx, {prefix}_xy, ...`` columns."""
    return {f"{prefix}_{_AXES[a]}{_AXES[b]}": float(tensor[a, b]) for a in range(d) for b in range(a, d)}


def _rigidity_columns(snap: Snapshot, options: AnalysisOptions) -> dict:
    from ..rigidity import rigid_clusters

    # states were settled by prepare_snapshot (the source's, or Coulomb with options.mu)
    r = rigid_clusters(snap, mu=None, model=options.rigidity_model)
    out = {
        "m_rig": float(r.m_rig),
        "n_clusters": int(r.n_clusters),
        "rigid_largest_fraction": float(r.largest_cluster_fraction),
        "n_independent": int(r.n_independent),
        "n_redundant": int(r.n_redundant),
        "n_floppy": int(r.n_floppy),
    }
    out.update(_wrap_columns("rigid", r.wraps, snap.dim))
    return out


def _network_columns(snap: Snapshot, options: AnalysisOptions) -> dict:
    from ..network import frictional_network

    r = frictional_network(snap, include_sliding=options.include_sliding)
    out = {
        "z_mean": float(r.z_mean),
        "z2_mean": float(r.z2_mean),
        "z_net": float(r.z_net),
        "molloy_reed_s": float(r.molloy_reed_s),
        "largest_fraction": float(r.largest_fraction),
        "n_triangles": int(r.n_triangles),
        "triangle_fraction": float(r.triangle_fraction),
        "rattler_fraction": float(r.rattler_fraction),
        "n_network_clusters": int(r.n_clusters),
    }
    out.update(_wrap_columns("network", r.wraps, snap.dim))
    return out


def _fabric_columns(snap: Snapshot, options: AnalysisOptions) -> dict:
    from ..fabric import anisotropy, fabric_eigen, fabric_tensor

    c = snap.contacts
    touching = c.state != 0 if c.state is not None else None
    s = snap if touching is None or touching.all() else snap.with_contacts(c.select(touching))
    if len(s.contacts) == 0:
        return {"anisotropy": math.nan, "fabric_angle": math.nan}
    tensor = fabric_tensor(s)
    eig = fabric_eigen(tensor)
    out = {"anisotropy": float(anisotropy(tensor)), "fabric_angle": float(eig.angle)}
    out.update(_tensor_columns("fabric", tensor, snap.dim))
    if s.contacts.normal_force is not None and np.any(s.contacts.normal_force > 0):
        out["anisotropy_force"] = float(anisotropy(fabric_tensor(s, weighted=True)))
    return out


def _stress_columns(snap: Snapshot, options: AnalysisOptions) -> dict:
    from ..fabric import stress_parts

    c = snap.contacts
    has_forces = bool(snap.stresslets) or (c is not None and any(
        getattr(c, k) is not None for k in ("normal_force", "tangential_force", "lubrication_force",
                                            "repulsive_force")))
    if not has_forces:
        return {}
    parts = stress_parts(snap)
    sigma = np.asarray(parts.total)
    d = snap.dim
    out = _tensor_columns("sigma", sigma, d)
    out["pressure"] = float(-np.trace(sigma) / d)
    out["n1"] = float(sigma[0, 0] - sigma[1, 1])
    if d == 3:
        out["n2"] = float(sigma[1, 1] - sigma[2, 2])
    if len(parts.parts) > 1:
        for kind, part in parts.parts.items():
            out[f"sigma_xy_{kind}"] = float(part[0, 1])
    return out


_RUNNERS = {"rigidity": _rigidity_columns, "network": _network_columns, "fabric": _fabric_columns,
            "stress": _stress_columns}


def analyze_snapshot(snapshot: Snapshot, options: AnalysisOptions | None = None, frame_scalars=None) -> dict:
    """All requested quantities of one frame as a flat dict of scalars.

    Parameters
    ----------
    snapshot : Snapshot
        One frame.  Analyses that need contacts are skipped (their columns
        absent) when the frame has none and ``options.contact_tol`` is unset.
    options : AnalysisOptions, optional
        Defaults: every analysis, mu from the contact states.
    frame_scalars : dict of str to float, optional
        The source's own per-frame scalars (a store's ``rate``, ``eta_r``,
        ...); copied into the row.  The source's ``eta_r`` wins over a
        derived one; a source scalar named like a computed column (e.g. a
        simulator's ``pressure`` or ``n_contacts``) is kept as
        ``<name>_source``.

    Returns
    -------
    dict of str to float or int
        See :data:`COLUMN_DOCS`.

    Raises
    ------
    ValidationError
        Not a Snapshot, or invalid data found by an analysis.

    Examples
    --------
    >>> from contactnet.generators import jittered_lattice_network
    >>> row = analyze_snapshot(jittered_lattice_network(100, 0.9, seed=0))
    >>> 0.0 <= row["m_rig"] <= 1.0 and row["n_particles"] == 100
    True

    Notes
    -----
    Cost is that of the analyses: O(N + N_c) for network, fabric and stress;
    the pebble game is near-linear on contact networks.
    """
    if not isinstance(snapshot, Snapshot):
        raise ValidationError(f"expected a contactnet.Snapshot (got {type(snapshot).__name__})", name="snapshot")
    options = options or AnalysisOptions()
    snap = prepare_snapshot(snapshot, options)
    row: dict = {}
    for key in ("time", "timestep", "strain"):
        value = getattr(snap, key)
        if value is not None:
            row[key] = value
    row["n_particles"] = snap.n_particles
    c = snap.contacts
    if c is not None:
        row["n_contacts"] = len(c)
        if c.state is not None:
            row["n_sliding"] = int(np.count_nonzero(c.state == SLIDING))
            row["n_non_sliding"] = int(np.count_nonzero(c.state == NON_SLIDING))
            row["n_frictionless"] = int(np.count_nonzero(c.state == FRICTIONLESS))
        for name in options.analyses:
            row.update(_RUNNERS[name](snap, options))
    scalars = dict(frame_scalars or {})
    if ("eta_r" not in scalars and options.eta_0 is not None and "sigma_xy" in row
            and scalars.get("rate") not in (None, 0.0)):
        row["eta_r"] = row["sigma_xy"] / (options.eta_0 * float(scalars["rate"]))
    for key, value in scalars.items():
        if key in ("time", "strain") and key in row:
            continue
        # a source scalar never overwrites a quantity computed from the frame: it gets a suffix
        row[f"{key}_source" if key in row else key] = value
    return row


def analyze_snapshots(snapshots, options: AnalysisOptions | None = None):
    """Analyse an iterable of snapshots serially; rows in order (a list of dicts).

    The snapshots are consumed one at a time, so a streaming reader keeps
    memory at one frame.

    Examples
    --------
    >>> from contactnet.generators import jittered_lattice_network
    >>> rows = analyze_snapshots(jittered_lattice_network(64, p, seed=1) for p in (0.2, 0.8))
    >>> [r["frame"] for r in rows]
    [0, 1]
    """
    rows = []
    for k, snap in enumerate(snapshots):
        row = {"frame": k}
        row.update(analyze_snapshot(snap, options))
        rows.append(row)
    return rows


def _finite(x):
    x = np.asarray(x, dtype=float)
    return x[np.isfinite(x)]


def _mean(x):
    x = _finite(x)
    return float(x.mean()) if len(x) else math.nan


def summarize(columns) -> dict:
    """Summary over a series of frames (seed 002 eqs 18-20; seed 001 section III D).

    Parameters
    ----------
    columns : mapping of str to array_like, shape (T,)
        A per-frame table (:func:`rows_to_columns` or ``read_table``).

    Returns
    -------
    dict of str to float
        ``n_frames``; ``f_rig`` = <m_rig> and ``var_m_rig`` (population
        variance over frames); ``z_mean``, ``z2_mean`` as sample averages over
        configurations and ``molloy_reed_s`` computed from those averages (not
        the mean of per-frame s); ``z_net``; ``p`` = <largest_fraction>;
        ``anisotropy`` mean and std; ``eta_r`` mean, std, min, max;
        ``rate`` mean and ``n_jamming`` (frames with a negative rate) when
        present.  Keys are present only for quantities in the table.

    Examples
    --------
    >>> s = summarize({"m_rig": [0.2, 0.4], "z_mean": [1.0, 1.0], "z2_mean": [1.5, 1.5]})
    >>> round(s["f_rig"], 6), round(s["var_m_rig"], 6), s["molloy_reed_s"]
    (0.3, 0.01, 3.0)
    """
    cols = {k: np.asarray(v) for k, v in columns.items()}
    n = len(next(iter(cols.values()))) if cols else 0
    out = {"n_frames": int(n)}
    if "m_rig" in cols:
        m = _finite(cols["m_rig"])
        out["f_rig"] = float(m.mean()) if len(m) else math.nan
        out["var_m_rig"] = float(m.var()) if len(m) else math.nan
    if "z_mean" in cols and "z2_mean" in cols:
        from ..network import molloy_reed

        z, z2 = _mean(cols["z_mean"]), _mean(cols["z2_mean"])
        out["z_mean"], out["z2_mean"] = z, z2
        if np.isfinite(z) and np.isfinite(z2):
            mr = molloy_reed(z, z2)
            out["molloy_reed_s"] = float(mr.s)
            out["molloy_reed_criterion"] = float(mr.criterion)
    for key, name in (("z_net", "z_net"), ("largest_fraction", "p"), ("rigid_largest_fraction", "rigid_p")):
        if key in cols:
            out[name] = _mean(cols[key])
    for key in ("anisotropy", "eta_r", "pressure", "sigma_xy"):
        if key in cols:
            x = _finite(cols[key])
            if len(x):
                out[f"{key}_mean"] = float(x.mean())
                out[f"{key}_std"] = float(x.std())
                if key == "eta_r":
                    out["eta_r_min"] = float(x.min())
                    out["eta_r_max"] = float(x.max())
    if "rate" in cols:
        r = cols["rate"].astype(float)
        out["rate_mean"] = _mean(r)
        out["n_jamming"] = int(np.count_nonzero(r < 0))
    return out


_SUMMARY_LABELS = (
    ("n_frames", "frames"), ("f_rig", "f_rig = <m_rig>"), ("var_m_rig", "var(m_rig)"), ("z_mean", "<Z>"),
    ("z2_mean", "<Z^2>"), ("molloy_reed_s", "s (Molloy-Reed, from <Z>, <Z^2>)"), ("p", "p (largest frictional cluster)"),
    ("z_net", "<Z_net>"), ("anisotropy_mean", "<A>"), ("anisotropy_std", "std(A)"), ("eta_r_mean", "<eta_r>"),
    ("eta_r_std", "std(eta_r)"), ("eta_r_min", "min(eta_r)"), ("eta_r_max", "max(eta_r)"), ("rate_mean", "<rate>"),
    ("n_jamming", "frames with rate < 0"),
)


def format_summary(summary: dict) -> str:
    """The summary as aligned ``label  value`` lines for a terminal."""
    lines = []
    for key, label in _SUMMARY_LABELS:
        if key in summary:
            v = summary[key]
            text = f"{v:d}" if isinstance(v, (int, np.integer)) else f"{v:.6g}"
            lines.append(f"  {label:<36s} {text}")
    return "\n".join(lines)
