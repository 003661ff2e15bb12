"""One time step of the 2D LF-DEM engine: forces, force balance, Euler move.

The state that defines a trajectory is :class:`EngineState` (positions,
tangential stretch of every contact, strain, time, step); everything else is
recomputed from it, so saving and restoring it continues the same
trajectory bit for bit.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from . import _kernels
from .config import SimulationConfig
from .forces import _kernels as _fk
from .neighbours import NeighbourSearch
from .solver import ResistanceSolver

__all__ = ["EngineState", "StepData", "Engine", "MONOLAYER_DEPTH"]

#: Thickness (in a_s) by which the 2D (per-area) stress is divided to give a
#: 3D stress: the monolayer of spheres is 2 a_s deep.
MONOLAYER_DEPTH = 2.0


@dataclass
class EngineState:
    """Everything that determines the future of a run."""

    positions: np.ndarray          # (N, 2), in [0, Lx) x [0, Ly)
    strain: float = 0.0
    time: float = 0.0
    step: int = 0
    contact_keys: np.ndarray = field(default_factory=lambda: np.empty(0, np.int64))  # i * N + j, sorted
    contact_stretch: np.ndarray = field(default_factory=lambda: np.empty((0, 2)))
    jammed_time: float = 0.0

    def copy(self) -> "EngineState":
        return EngineState(self.positions.copy(), self.strain, self.time, self.step, self.contact_keys.copy(),
                           self.contact_stretch.copy(), self.jammed_time)


@dataclass
class StepData:
    """Forces, velocities and stresses of one configuration (before the move).

    Stresses are 3D-equivalent, in units of ``sigma_0``, as (2, 2) arrays
    (``stress_hydro`` includes the ``1 + 2.5 phi`` single-particle part).
    Pair arrays are over the near pairs ``(i, j)`` (reduced gap below the
    lubrication cut-off).
    """

    i: np.ndarray
    j: np.ndarray
    branch: np.ndarray
    gaps: np.ndarray
    normals: np.ndarray
    in_contact: np.ndarray
    state: np.ndarray
    fn_spring: np.ndarray
    fn: np.ndarray                 # spring + dashpot normal force
    ft: np.ndarray
    fr: np.ndarray
    lub_force: np.ndarray          # on i by j, lubrication without the dashpot
    rate: float
    dt: float
    q: np.ndarray                  # non-affine generalised velocity (3N,)
    stress_hydro: np.ndarray
    stress_contact: np.ndarray
    stress_repulsive: np.ndarray
    residual: float
    velocity_parts: tuple
    keys: np.ndarray               # i * N + j of the pairs
    stretch: np.ndarray            # tangential stretch (capped) of the pairs


class Engine:
    """Rate- or stress-controlled overdamped dynamics of a 2D LF-DEM system.

    Parameters
    ----------
    config : SimulationConfig
    radii : numpy.ndarray, shape (N,)
    lx, ly : float
        Box edges.
    """

    def __init__(self, config: SimulationConfig, radii: np.ndarray, lx: float, ly: float):
        self.config = config
        self.radii = np.ascontiguousarray(radii, dtype=np.float64)
        self.n = len(self.radii)
        self.lx = float(lx)
        self.ly = float(ly)
        self.area = self.lx * self.ly
        self.phi = float(np.sum(np.pi * self.radii ** 2) / self.area)
        self.einstein = 1.0 + 2.5 * self.phi
        amax = float(self.radii.max())
        self.search = NeighbourSearch(self.lx, self.ly, self.radii, config.lubrication_cutoff * amax)
        self.solver = ResistanceSolver(self.n, method=config.solver)
        self.kn = config.normal_stiffness
        self.kt = config.tangential_stiffness
        self.critical_load = 1.0 if config.repulsion == "critical_load" else 0.0
        self.electrostatic = config.repulsion == "electrostatic"
        # stress in sigma_0 units from sum r (x) F in engine units
        self.stress_factor = 6.0 * math.pi / (self.area * MONOLAYER_DEPTH)
        self._rhs = np.empty((3 * self.n, 3))
        self._parts = np.empty((6, 2, 2))
        self._tmp = np.empty(3 * self.n)
        # stability of the explicit contact springs: dt < R_contact / k
        amin = float(self.radii.min())
        lam = amax / amin
        r_contact = amin * 2 * lam * lam / (1 + lam) ** 3 / config.delta
        self.dt_stability = 0.5 * r_contact / (self.kn * amax) if self.kn > 0 else math.inf

    # ------------------------------------------------------------------
    def tilt(self, strain: float) -> float:
        """Lees–Edwards offset ``strain * Ly`` reduced modulo ``Lx``."""
        t = strain * self.ly
        return t - math.floor(t / self.lx) * self.lx

    def _pairs(self, state: EngineState):
        i, j, b = self.search.pairs(state.positions, self.tilt(state.strain), sort=False)
        m = len(i)
        keep = np.empty(m, np.bool_)
        dist = np.empty(m)
        gaps = np.empty(m)
        normals = np.empty((m, 2))
        kept = _kernels.pair_geometry(i, j, b, self.radii, self.config.lubrication_cutoff, keep, dist, gaps, normals)
        if kept < m:
            i, j, b, dist, gaps, normals = i[keep], j[keep], b[keep], dist[keep], gaps[keep], normals[keep]
        return i, j, b, dist, gaps, normals

    def step(self, state: EngineState, advance: bool = True, check_residual: bool = False) -> StepData:
        """Solve the force and torque balance at ``state``.

        Returns the :class:`StepData` of this configuration (forces, the
        shear rate, velocities, stresses, the time step); with ``advance``
        the state is then moved by one Euler step (:meth:`advance`).
        """
        cfg = self.config
        n = self.n
        i, j, b, dist, gaps, normals = self._pairs(state)
        m = len(i)
        ai = self.radii[i]
        aj = self.radii[j]
        in_contact = gaps < 0.0
        keys = i * np.int64(n) + j
        stretch = np.zeros((m, 2))
        if len(state.contact_keys):
            pos = np.searchsorted(state.contact_keys, keys)
            pos = np.minimum(pos, len(state.contact_keys) - 1)
            hit = (state.contact_keys[pos] == keys) & in_contact
            stretch[hit] = state.contact_stretch[pos[hit]]
        abar = 0.5 * (ai + aj)
        fn_spring = np.empty(m)
        ft = np.empty((m, 2))
        cstate = np.empty(m, np.int64)
        _fk.contact_forces(normals, gaps, abar, ai, aj, stretch, in_contact, self.kn, self.kt, cfg.mu,
                           self.critical_load, fn_spring, ft, cstate)
        fr = np.zeros(m)
        if self.electrostatic:
            _fk.repulsive_forces(dist, ai, aj, 1.0, cfg.debye_length, math.inf, fr)
        blocks = np.empty((m, 6, 6))
        _kernels.pair_blocks(i, j, self.radii, gaps, normals, in_contact, cfg.delta, cfg.contact_relaxation,
                             self.kn, blocks)
        self.last_blocks = blocks
        self.solver.factorize(i, j, blocks, self.radii, state.positions)
        rhs = self._rhs
        _kernels.affine_rhs(n, i, j, b, blocks, rhs[:, 0])
        _kernels.pair_force_rhs(n, i, j, normals, self.radii, fn_spring, ft, rhs[:, 1])
        if self.electrostatic:
            _kernels.pair_force_rhs(n, i, j, normals, self.radii, fr, np.zeros((m, 2)), rhs[:, 2])
        else:
            rhs[:, 2] = 0.0
        sol = self.solver.solve(rhs)
        q_h = np.ascontiguousarray(sol[:, 0])
        q_c = np.ascontiguousarray(sol[:, 1])
        q_r = np.ascontiguousarray(sol[:, 2])
        gamma = cfg.contact_relaxation * self.kn * abar * in_contact
        parts = self._parts
        _kernels.stress_parts(i, j, b, normals, blocks, q_h, q_c, q_r, fn_spring, ft, fr, gamma, parts)
        parts = parts * self.stress_factor
        if cfg.control == "rate":
            rate = cfg.rate
        else:
            a_coef = 0.5 * (parts[0, 0, 1] + parts[0, 1, 0]) + self.einstein
            b_coef = 0.5 * (parts[1, 0, 1] + parts[1, 1, 0] + parts[2, 0, 1] + parts[2, 1, 0])
            rate = (cfg.stress - b_coef) / a_coef
        q = rate * q_h + q_c + q_r
        # the dashpot belongs to the contact force: move it out of the velocity-based parts
        stress_h = rate * (parts[0] - parts[3])
        stress_h[0, 1] += rate * self.einstein
        stress_h[1, 0] += rate * self.einstein
        stress_c = parts[1] - parts[4] + rate * parts[3] + parts[4] + parts[5]
        stress_r = parts[2] - parts[5]
        lub = np.empty((m, 2))
        fn_dash = np.empty(m)
        slide = _kernels.pair_outputs(i, j, b, normals, blocks, q, rate, gamma, self.radii, in_contact, lub, fn_dash)
        residual = 0.0
        if check_residual:
            total_rhs = rate * rhs[:, 0] + rhs[:, 1] + rhs[:, 2]
            res = self.solver.matrix @ q - total_rhs
            scale = max(float(np.abs(total_rhs).max()), 1e-300)
            residual = float(np.abs(res).max() / scale)
        # time step from the largest non-affine displacement (LF-DEM) and the spring stability
        qv = q.reshape(n, 3)
        v_max = max(float(np.sqrt(qv[:, 0] ** 2 + qv[:, 1] ** 2).max()), slide, abs(rate))
        dt = cfg.max_displacement / v_max if v_max > 0 else cfg.max_displacement
        dt = min(dt, self.dt_stability)
        data = StepData(i, j, b, gaps, normals, in_contact, cstate, fn_spring, fn_spring + fn_dash, ft, fr, lub,
                        rate, dt, q, stress_h, stress_c, stress_r, residual, (q_h, q_c, q_r), keys, stretch)
        if advance:
            self.advance(state, data)
        return data

    def advance(self, state: EngineState, data: StepData):
        """Euler move of positions and stretches by ``data.dt`` (forward
        Euler, as LF-DEM without Brownian forces)."""
        dt = data.dt
        rate = data.rate
        stretch = data.stretch.copy()
        keys = data.keys
        _kernels.update_stretch(data.i, data.j, data.normals, self.radii, data.in_contact, data.q, rate,
                                data.branch, dt, stretch)
        new_strain = state.strain + rate * dt
        _kernels.advance_positions(state.positions, data.q, rate, dt, self.lx, self.ly, self.tilt(new_strain))
        frictional = np.flatnonzero(data.in_contact & ((data.state == 1) | (data.state == 2)))
        order = np.argsort(keys[frictional])
        state.contact_keys = keys[frictional][order]
        state.contact_stretch = stretch[frictional][order]
        state.strain = new_strain
        state.time += dt
        state.step += 1
        if self.config.control == "stress" and rate <= 0.0:
            state.jammed_time += dt
        else:
            state.jammed_time = 0.0

    # ------------------------------------------------------------------
    def _virial(self, b, f) -> np.ndarray:
        """(2, 2) stress ``sum r_ij (x) F_ij`` in sigma_0 units."""
        return self.stress_factor * (b.T @ f)

    @staticmethod
    def _relative_velocity(i, j, b, q, rate):
        """Total ``U_j - U_i`` of every pair (Lees–Edwards consistent)."""
        qv = q.reshape(-1, 3)
        du = qv[j, :2] - qv[i, :2]
        du[:, 0] += rate * b[:, 1]
        return du

    def _dash_part(self, i, j, b, q, rate, normals, gamma):
        du = self._relative_velocity(i, j, b, q, rate)
        dun = du[:, 0] * normals[:, 0] + du[:, 1] * normals[:, 1]
        return (gamma * dun)[:, None] * normals
