"""Time-series rows and snapshots built from one step's data."""

from __future__ import annotations

import math

import numpy as np

from contactnet.box import Box
from contactnet.snapshot import Contacts, Snapshot

from . import _kernels
from .integrator import Engine, EngineState, StepData

__all__ = ["timeseries_row", "snapshot_from_step", "TIMESERIES_COLUMNS"]

#: Columns of the "timeseries" table (stresses in sigma_0, rate in rate_0).
TIMESERIES_COLUMNS = ("strain", "time", "step", "rate", "dt", "shear_stress", "eta_r", "eta_r_hydro",
                      "eta_r_contact", "eta_r_repulsive", "pressure", "N1", "N2", "n_contacts", "n_frictional",
                      "n_sliding", "z_frictional", "max_overlap", "jammed")


def _sym_xy(s):
    return 0.5 * (s[0, 1] + s[1, 0])


def timeseries_row(engine: Engine, state: EngineState, data: StepData) -> dict:
    """One row of the "timeseries" table for the configuration of ``data``.

    ``eta_r = sigma_xy / (eta_0 rate)`` and its hydrodynamic (with the
    ``1 + 2.5 phi`` single-particle part), contact and repulsive parts
    (LF-DEM's split by the velocity each force drives, SPEC.md section 6);
    ``pressure = -tr(sigma)/2``, ``N1 = sigma_xx - sigma_yy``,
    ``N2 = sigma_yy - sigma_zz = sigma_yy`` (no z stress in the monolayer).
    A zero or negative rate (shear jamming under stress control) gives
    ``eta_r = inf`` and ``jammed = 1``.
    """
    total = data.stress_hydro + data.stress_contact + data.stress_repulsive
    rate = data.rate
    sxy = _sym_xy(total)
    if rate > 0:
        eta = sxy / rate
        parts = [_sym_xy(s) / rate for s in (data.stress_hydro, data.stress_contact, data.stress_repulsive)]
    else:
        eta = math.inf
        parts = [math.nan, math.nan, math.nan]
    n_contacts = int(np.count_nonzero(data.in_contact))
    n_fric = int(np.count_nonzero((data.state == 1) | (data.state == 2)))
    n_slide = int(np.count_nonzero(data.state == 1))
    overlap = float(-data.gaps.min()) if len(data.gaps) and data.gaps.min() < 0 else 0.0
    return {
        "strain": state.strain, "time": state.time, "step": float(state.step), "rate": rate, "dt": data.dt,
        "shear_stress": sxy, "eta_r": eta, "eta_r_hydro": parts[0], "eta_r_contact": parts[1],
        "eta_r_repulsive": parts[2], "pressure": -0.5 * (total[0, 0] + total[1, 1]),
        "N1": total[0, 0] - total[1, 1], "N2": total[1, 1], "n_contacts": float(n_contacts),
        "n_frictional": float(n_fric), "n_sliding": float(n_slide),
        "z_frictional": 2.0 * n_fric / engine.n, "max_overlap": overlap,
        "jammed": float(engine.config.control == "stress" and rate <= 0.0),
    }


def _stresslets(engine, data, force):
    out = np.empty((engine.n, 2, 2))
    _kernels.pair_stresslets(engine.n, data.i, data.j, data.branch, np.ascontiguousarray(force), out)
    return out


def snapshot_from_step(engine: Engine, state: EngineState, data: StepData, species: np.ndarray) -> Snapshot:
    """The :class:`contactnet.Snapshot` of the configuration of ``data``.

    Contacts are every near pair (reduced gap below the lubrication cut-off):
    state 0 lubricated, 1 sliding, 2 non-sliding, 3 frictionless (touching
    below the critical load, or mu = 0).  ``normal_force`` is the contact
    normal force (spring + dashpot, > 0 repulsive; 0 for state 0), the
    tangential, lubrication and repulsive forces are vectors ON i BY j.
    Per-particle stresslets ``S_i = 1/2 sum_j r_ij (x) F_ij`` (engine units
    ``F* a_s``; ``sum_i S_i = area * sigma_2D``) by kind: "hydrodynamic"
    (lubrication from the shear-driven velocities), "contact" (contact
    forces plus the lubrication they induce), "repulsive" (likewise).
    Contact ``properties``: "gap" (reduced gap h), "spring_normal_force"
    (the force the Coulomb limit refers to), "stretch" (tangential
    stretch, (N_c, 2)).
    """
    n = engine.n
    m = len(data.i)
    rate = data.rate
    q_h, q_c, q_r = data.velocity_parts
    f_h = np.empty((m, 2))
    f_c = np.empty((m, 2))
    f_r = np.empty((m, 2))
    # recompute the per-kind pair forces with the blocks of this step
    blocks = engine.last_blocks
    _kernels.pair_lubrication_forces(data.i, data.j, data.branch, blocks, q_h, 1.0, f_h)
    _kernels.pair_lubrication_forces(data.i, data.j, data.branch, blocks, q_c, 0.0, f_c)
    _kernels.pair_lubrication_forces(data.i, data.j, data.branch, blocks, q_r, 0.0, f_r)
    gamma = engine.config.contact_relaxation * engine.kn * 0.5 * (engine.radii[data.i] + engine.radii[data.j]) \
        * data.in_contact
    d_h = engine._dash_part(data.i, data.j, data.branch, q_h, 1.0, data.normals, gamma)
    d_c = engine._dash_part(data.i, data.j, data.branch, q_c, 0.0, data.normals, gamma)
    d_r = engine._dash_part(data.i, data.j, data.branch, q_r, 0.0, data.normals, gamma)
    fc_vec = -data.fn_spring[:, None] * data.normals + data.ft
    fr_vec = -data.fr[:, None] * data.normals
    s_h = _stresslets(engine, data, rate * (f_h - d_h))
    s_c = _stresslets(engine, data, fc_vec + f_c - d_c + (rate * d_h + d_c + d_r))
    s_r = _stresslets(engine, data, fr_vec + f_r - d_r)
    qv = data.q.reshape(n, 3)
    velocities = qv[:, :2].copy()
    velocities[:, 0] += rate * state.positions[:, 1]
    omega = qv[:, 2] - 0.5 * rate
    contacts = Contacts(
        data.i, data.j, state=data.state, normal_force=np.where(data.in_contact, data.fn, 0.0),
        tangential_force=data.ft, branch=data.branch, lubrication_force=data.lub_force,
        repulsive_force=fr_vec,
        properties={"gap": data.gaps, "spring_normal_force": data.fn_spring, "stretch": data.stretch})
    box = Box([engine.lx, engine.ly], tilt=engine.tilt(state.strain))
    return Snapshot(state.positions.copy(), engine.radii, box, contacts=contacts, species=species,
                    velocities=velocities, angular_velocities=omega, time=state.time, timestep=state.step,
                    strain=state.strain, stresslets={"hydrodynamic": s_h, "contact": s_c, "repulsive": s_r})
