"""``bumpy_shear3d``: identical inelastic spheres sheared between two bumpy planes under a constant load.

The system of "Crystallization in load-controlled shearing flows of
monosized spheres", Soft Matter (2025) (E. K., D. Vescovi and co-workers,
continuing D. Vescovi, A. S. de Wijn, G. L. Cross and D. Berzi, Soft Matter
20, 8702, 2024), which used LAMMPS itself:

- ``N`` identical soft spheres (diameter ``d``, density ``rho_p``) between
  two planes, each a hexagonal close-packed layer of ``N_w`` glued
  frictionless spheres of the same size; periodic along x (flow) and y;
  no gravity;
- the planes move at ``+V`` (top) and ``-V`` (bottom) along x and are free
  along z (the load axis) as rigid bodies under a constant load ``F_z``
  (LAMMPS ``fix aveforce``: every plane sphere gets the plane's mean force
  plus ``F_z / N_w``, the paper's eq. 11);
- Hookean contacts (eqs. 1-2) with the damping and tangential stiffness of
  eqs. 3-5 from the restitution coefficients ``e_n`` and ``e_t``, Coulomb
  cap ``mu_ij = sqrt(mu_i mu_j)`` (so the frictionless plane spheres give
  frictionless wall contacts), time step ``t_c / 50`` with the collision
  time of eq. 6.

Units: ``d``, ``rho_p`` and ``V`` (times in ``d/V``, forces in
``rho_p d^2 V^2``); every sphere has mass ``pi/6``.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

import numpy as np

from ...errors import ConfigError, StroboscopicFramesWarning
from .config import SceneConfig, check_number
from .deck import (CHECKPOINT_INCLUDE, DATA_FILE, FRAME_INCLUDE, SCRIPT, Deck, OutputPlan, checkpoint_line, chunk_loop,
                   header, lmp_number, output_setup, timeseries_fix)
from .initial import data_file_text, hexagonal_layer, random_sequential_placement

__all__ = ["BumpyShear3D", "bumpy_shear3d", "hookean_coefficients"]

#: Spacing of the plane spheres along a row of their hexagonal layer, in d (touching spheres of the flowing size).
PLANE_SPACING = 1.0

_SERIES = (("kinetic_energy", "v_cn_ke"), ("solid_fraction", "v_cn_nu"), ("com_velocity_x", "v_cn_vx"),
           ("wall_normal_force", "v_cn_fn"), ("wall_tangential_force", "v_cn_ft"), ("gap", "v_cn_gap"),
           ("top_force_x", "f_cn_top[1]"), ("top_force_z", "f_cn_top[3]"),
           ("bottom_force_x", "f_cn_bottom[1]"), ("bottom_force_z", "f_cn_bottom[3]"))


def hookean_coefficients(kn: float, e_n: float, e_t: float, mass_ij: float) -> dict:
    """Damping, tangential stiffness and collision time of the Hookean model from restitution coefficients.

    Parameters
    ----------
    kn : float
        Normal stiffness ``K_n``.
    e_n, e_t : float
        Normal and tangential restitution coefficients, in (0, 1].
    mass_ij : float
        Effective mass ``m_i m_j / (m_i + m_j)``.

    Returns
    -------
    dict
        ``gamma_n`` (eq. 3), ``gamma_t`` (eq. 4), ``kt`` (eq. 5) and
        ``collision_time`` (eq. 6) of the paper.


    See Also
    --------
    BumpyShear3D : uses them for its contacts.

    References
    ----------
    "Crystallization in load-controlled shearing flows of monosized
    spheres", Soft Matter (2025), eqs. 3-6.

    Examples
    --------
    >>> c = hookean_coefficients(2e5, 0.4, 0.4, math.pi / 12)
    >>> round(c["collision_time"] / 50, 7)
    7.49e-05
    """
    ln, lt = math.log(e_n), math.log(e_t)
    gamma_n = math.sqrt(4 * mass_ij * kn * ln ** 2 / (math.pi ** 2 + ln ** 2))
    kt = 2.0 / 7.0 * kn * (math.pi ** 2 + lt ** 2) / (math.pi ** 2 + ln ** 2)
    gamma_t = math.sqrt(24 * mass_ij * kt * lt ** 2 / (7 * math.pi ** 2 + lt ** 2))
    tc = math.pi / math.sqrt(kn / mass_ij - 0.25 * gamma_n ** 2 / mass_ij ** 2)
    return {"gamma_n": gamma_n, "gamma_t": gamma_t, "kt": kt, "collision_time": tc}


@dataclass(frozen=True)
class BumpyShear3D(SceneConfig):
    """Identical spheres sheared between two bumpy planes under a constant load.

    Parameters
    ----------
    n_particles : int
        Flowing spheres ``N``.  Default 3150.
    mu : float
        Particle friction coefficient ``mu_p`` (the paper varies it from 0 to
        0.5).  Default 0.3.
    load : float
        Load ``F_z`` on each plane, in ``rho_p d^2 V^2`` (the paper uses 2.4
        and 24000).  Default 24000.
    restitution_n, restitution_t : float
        ``e_n`` and ``e_t``.  Default 0.4 and 0.4.
    kn : float
        ``K_n``.  Default 2e5.
    wall_velocity : float
        Plane speed ``V`` (the velocity unit).  Default 1.
    wall_friction : float
        Friction coefficient of the plane spheres ``mu_w``.  Default 0.
    plate_nx, plate_ny : int
        Spheres per row and rows of each plane's hexagonal layer (``ny``
        even): ``N_w = nx * ny`` (default 20 x 12 = 240), ``L_x = nx d``,
        ``L_y = ny d sqrt(3)/2`` (20 and 10.39).
    collision_steps : float
        Time step = collision time / this.  Default 50.
    initial_solid_fraction : float
        The flowing spheres start at rest at random positions (random
        sequential placement) in the gap that gives this solid fraction.
        Default 0.25.
    frame_every, checkpoint_every : int
        As for every scene, but 9000 and 90000 steps by default: 9000 steps
        (0.674 d/V with the default time step) is 1.35 passage times of the
        planes (``passage_time``), so successive frames walk through the
        cycle of the bump lattice instead of catching one phase of it (see
        Notes).


    See Also
    --------
    bumpy_shear3d : the scene function.
    hookean_coefficients : eqs. 3-6.
    LammpsSimulation : runs it.

    Notes
    -----
    Time series (``timeseries`` table; means of the samples of each row's
    interval): ``kinetic_energy`` per flowing sphere
    ``(pi/12) sum |v_i|^2 / N``; ``solid_fraction``
    ``N pi / (6 L_x L_y H)`` with ``H`` the gap between the edges of the
    plane spheres (``gap``); ``com_velocity_x``; the forces the flowing
    spheres exert on the planes, ``top_force_x/z`` and
    ``bottom_force_x/z`` (``fix aveforce``'s total before it replaces the
    forces); ``wall_normal_force`` ``(F_z,top - F_z,bottom) / 2`` and
    ``wall_tangential_force`` ``(F_x,bottom - F_x,top) / 2`` (both positive
    when the flow pushes the planes apart and drags them back), and the
    driver adds ``mu_macro`` = tangential / normal of each row.

    Frames and the bump lattice: neighbouring rows of a plane's hexagonal
    layer are offset by half a sphere spacing along x, so the flow next to a
    plane moving at ``V`` is bumped every ``passage_time = d / (2V)``, and
    once it orders the gap oscillates at that period (in the paper's system
    at F_z = 24000 and mu_p = 0.01, by about 0.04 d, with the planes'
    relative velocity swinging by +-0.6 V).  Frames taken every whole number
    of passage times (or half-numbers) all catch the same phase of it, so
    that averages over frames are biased: 20000 steps with the default
    time step is 2.995 passage times, and in such frames the planes were
    always approaching each other and the mid-gap pressure was 10 % below the
    load.  ``build_deck`` warns (:class:`~contactnet.errors.StroboscopicFramesWarning`)
    when the frames of a run (16 or more) leave more than a quarter of the
    cycle unsampled (``frame_phase_gap``).

    References
    ----------
    "Crystallization in load-controlled shearing flows of monosized
    spheres", Soft Matter (2025): eqs. 1-11, section 2;
    D. Vescovi, A. S. de Wijn, G. L. Cross and D. Berzi, Soft Matter 20,
    8702 (2024).  LAMMPS: ``pair_style granular`` (hooke,
    ``damping mass_velocity``, linear_history), ``fix aveforce``.

    Examples
    --------
    >>> cfg = BumpyShear3D()
    >>> round(cfg.timestep, 7), cfg.n_wall
    (7.49e-05, 240)
    """

    SCENE = "bumpy_shear3d"

    n_particles: int = 3150
    mu: float = 0.3
    load: float = 24000.0
    restitution_n: float = 0.4
    restitution_t: float = 0.4
    kn: float = 2e5
    wall_velocity: float = 1.0
    wall_friction: float = 0.0
    plate_nx: int = 20
    plate_ny: int = 12
    collision_steps: float = 50.0
    initial_solid_fraction: float = 0.25
    frame_every: int = 9000
    checkpoint_every: int = 90000

    def __post_init__(self):
        super().__post_init__()
        self._set("n_particles", check_number("n_particles", self.n_particles, positive=True, integer=True))
        self._set("mu", check_number("mu", self.mu, nonnegative=True))
        self._set("load", check_number("load", self.load, positive=True))
        for name in ("restitution_n", "restitution_t"):
            e = check_number(name, getattr(self, name), positive=True)
            if e > 1:
                raise ConfigError(f"'{name}' must be in (0, 1] (got {e:g})")
            self._set(name, e)
        if self.restitution_n == 1.0 or self.restitution_t == 1.0:
            raise ConfigError("restitution coefficients of 1 give no damping; use e < 1")
        self._set("kn", check_number("kn", self.kn, positive=True))
        self._set("wall_velocity", check_number("wall_velocity", self.wall_velocity, nonnegative=True))
        self._set("wall_friction", check_number("wall_friction", self.wall_friction, nonnegative=True))
        for name in ("plate_nx", "plate_ny"):
            self._set(name, check_number(name, getattr(self, name), positive=True, integer=True))
        if self.plate_nx < 3 or self.plate_ny < 4 or self.plate_ny % 2:
            raise ConfigError(f"the planes need plate_nx >= 3 and an even plate_ny >= 4 (got {self.plate_nx}, "
                              f"{self.plate_ny})")
        self._set("collision_steps", check_number("collision_steps", self.collision_steps, above=5.0))
        self._set("initial_solid_fraction", check_number("initial_solid_fraction", self.initial_solid_fraction,
                                                         positive=True, below=0.36))

    # ------------------------------------------------------------------
    @property
    def mass(self) -> float:
        """Mass of a sphere, ``pi/6``."""
        return math.pi / 6

    @property
    def coefficients(self) -> dict:
        """:func:`hookean_coefficients` of the flowing spheres (all masses equal)."""
        return hookean_coefficients(self.kn, self.restitution_n, self.restitution_t, 0.5 * self.mass)

    @property
    def timestep(self) -> float:
        """``t_c / collision_steps``."""
        return self.coefficients["collision_time"] / self.collision_steps

    @property
    def n_wall(self) -> int:
        """Spheres per plane ``N_w``."""
        return self.plate_nx * self.plate_ny

    @property
    def lengths(self) -> tuple:
        """``(L_x, L_y)``."""
        return self.plate_nx * PLANE_SPACING, self.plate_ny * PLANE_SPACING * math.sqrt(3) / 2

    @property
    def passage_time(self) -> float:
        """Time in which a plane moves by half its sphere spacing, ``d / (2V)`` (inf when ``V = 0``).

        The period at which the offset rows of a plane's hexagonal layer pass
        a grain at rest: the period of the gap oscillation the planes drive.

        See Also
        --------
        frame_phase_gap : how well a run's frames sample that cycle.
        """
        return math.inf if self.wall_velocity == 0 else 0.5 * PLANE_SPACING / self.wall_velocity

    def frame_phase_gap(self, steps: int, start: int = 0) -> float:
        """The largest part of the passage cycle that no frame of a run samples.

        Parameters
        ----------
        steps : int
            Last step of the run.
        start : int
            Step the run (or its resumed part) starts from.

        Returns
        -------
        float
            In (0, 1]: the widest circular gap between the phases
            ``(step * timestep / passage_time) mod 1`` of the frames taken
            every ``frame_every`` steps after ``start``; NaN with fewer than
            two such frames or with planes at rest.  About ``1 / n_frames``
            for frames spread over the cycle, near 1 for frames that all see
            the same phase.  O(n_frames log n_frames).

        See Also
        --------
        passage_time : the cycle.
        build_deck : warns when the gap is above 1/4.

        Examples
        --------
        >>> cfg = BumpyShear3D()
        >>> round(cfg.frame_phase_gap(600000), 2)                     # the default 9000 steps
        0.04
        >>> cfg = cfg.replace(frame_every=20000, checkpoint_every=100000)     # 2.995 passage times
        >>> round(cfg.frame_phase_gap(600000), 2)
        0.86
        """
        steps = int(steps)
        start = int(start)
        if not self.frame_every or not math.isfinite(self.passage_time):
            return math.nan
        first = (start // self.frame_every + 1) * self.frame_every
        frame_steps = np.arange(first, steps + 1, self.frame_every, dtype=np.float64)
        if len(frame_steps) < 2:
            return math.nan
        phase = np.sort(np.mod(frame_steps * (self.timestep / self.passage_time), 1.0))
        gaps = np.diff(np.concatenate([phase, phase[:1] + 1.0]))
        return float(gaps.max())

    def _check_frame_phases(self, steps: int, start: int) -> None:
        """Warn when 16 or more frames leave more than a quarter of the passage cycle unsampled."""
        if not self.frame_every or (steps - start) // self.frame_every < 16:
            return
        gap = self.frame_phase_gap(steps, start)
        if not gap > 0.25:
            return
        per_frame = self.frame_every * self.timestep / self.passage_time
        better = max(1, int(per_frame)) + 0.382                 # advance the phase by ~the golden section
        suggestion = int(round(better * self.passage_time / self.timestep))
        warnings.warn(StroboscopicFramesWarning(
            f"bumpy_shear3d: frames every {self.frame_every} steps are {per_frame:.4f} passage times of the planes' "
            f"bump lattice (d/(2V) = {self.passage_time:g} d/V), so the frames of this run leave {gap:.0%} of "
            f"its cycle unsampled and averages over them (profiles, stresses) see one phase of the gap "
            f"oscillation; frame_every = {suggestion} (with checkpoint_every a multiple of it) walks through "
            f"the cycle"), stacklevel=3)

    def units(self) -> dict:
        """Units of the stored quantities (run metadata)."""
        return {"length": "d (sphere diameter)", "velocity": "V (plane speed)", "time": "d/V",
                "force": "rho_p d^2 V^2", "mass": "rho_p d^3 (a sphere: pi/6)"}

    def derive_row(self, row: dict, state: dict, plan) -> dict:
        """Add ``mu_macro`` = ``wall_tangential_force / wall_normal_force`` (NaN when the normal force is 0)."""
        fn = row["wall_normal_force"]
        row["mu_macro"] = row["wall_tangential_force"] / fn if fn != 0 else math.nan
        return row

    def summarize(self, events: list, store) -> dict:
        """Means over the second half of the time series (``steady_state``)."""
        steady = self.steady_half(store)
        if steady is None:
            return {}
        ts, half = steady
        n = len(ts["step"])
        out = {k: float(np.mean(ts[k][half])) for k in ("kinetic_energy", "solid_fraction", "com_velocity_x",
                                                        "wall_normal_force", "wall_tangential_force", "gap")}
        out["mu_macro"] = out["wall_tangential_force"] / out["wall_normal_force"] if out["wall_normal_force"] \
            else math.nan
        return {"steady_state": out, "steady_state_from_step": int(ts["step"][n // 2])}

    def pair_lines(self) -> str:
        """``pair_style granular`` and the ``pair_coeff`` lines of the three atom types (eqs. 1-5).

        Type 1 flowing spheres, 2 and 3 the two planes; ``damping mass_velocity``
        multiplies ``eta_n0 = gamma_n / m_ij`` by each pair's effective mass,
        the tangential dashpot is ``(gamma_t / gamma_n) eta_n`` and the
        Coulomb cap ``mu_ij = sqrt(mu_i mu_j)``.
        """
        c = self.coefficients
        mij = 0.5 * self.mass
        eta_n0 = c["gamma_n"] / mij
        x_gamma_t = c["gamma_t"] / c["gamma_n"]
        mu_pw = math.sqrt(self.mu * self.wall_friction)
        lines = ["# Hookean contacts: K_n, damping gamma_n = eta_n0 m_ij (eq. 3), K_t (eq. 5), gamma_t (eq. 4), "
                 "Coulomb cap", "pair_style      granular"]
        for a, b, mu in ((1, 1, self.mu), (1, 2, mu_pw), (1, 3, mu_pw), (2, 2, mu_pw), (3, 3, mu_pw),
                         (2, 3, mu_pw)):
            lines.append(f"pair_coeff      {a} {b} hooke {lmp_number(self.kn)} {lmp_number(eta_n0)} tangential "
                         f"linear_history {lmp_number(c['kt'])} {lmp_number(x_gamma_t)} {lmp_number(mu)} "
                         f"damping mass_velocity")
        return "\n".join(lines) + "\n"

    # ------------------------------------------------------------------
    def initial_positions(self):
        """Flowing spheres (random, at rest) and the two planes: positions, types, z of the planes."""
        lx, ly = self.lengths
        area = lx * ly
        gap = self.n_particles * self.mass / (area * self.initial_solid_fraction)
        rng = np.random.default_rng([self.seed, 3])
        flow = random_sequential_placement(np.ones(self.n_particles), [0.0, 0.0, 0.5], [lx, ly, gap + 0.5],
                                           [True, True, False], rng)
        z_top = gap + 1.0
        bottom = hexagonal_layer(self.plate_nx, self.plate_ny, PLANE_SPACING, 0.0)
        top = hexagonal_layer(self.plate_nx, self.plate_ny, PLANE_SPACING, z_top)
        pos = np.concatenate([flow, bottom, top])
        types = np.concatenate([np.ones(self.n_particles, np.int64), np.full(self.n_wall, 2, np.int64),
                                np.full(self.n_wall, 3, np.int64)])
        return pos, types, z_top

    def build_deck(self, steps: int, *, resume: dict | None = None, launch: int = 0) -> Deck:
        """The deck that shears for ``steps`` steps (from rest, or from the checkpoint ``resume``).

        Returns
        -------
        Deck
        """
        steps = check_number("steps", steps, positive=True, integer=True)
        lx, ly = self.lengths
        files = {}
        mu_pw = math.sqrt(self.mu * self.wall_friction)
        f_per = self.load / self.n_wall
        lines = [header(3, "p p f", f"bumpy_shear3d: {self.n_particles} spheres, mu_p = {self.mu}, load = "
                                    f"{self.load}, {self.n_wall} spheres per plane"),
                 f"variable        cn_launch string {int(launch)}\n"]
        if resume is None:
            pos, types, z_top = self.initial_positions()
            files[DATA_FILE] = data_file_text(pos, np.ones(len(pos)), types,
                                              [(0.0, lx), (0.0, ly), (-2.0, z_top + 3.0)], 3,
                                              title="bumpy_shear3d: flowing spheres and two hexagonal planes "
                                                    "(contactnet)")
            lines.append(f"read_data       {DATA_FILE}\nset             group all density 1.0\n")
            start = 0
        else:
            lines.append(f"read_restart    {resume['file']}\n")
            start = int(resume["step"])
        end = steps
        if end <= start:
            raise ConfigError(f"the run already reached step {start}; ask for more steps to continue it")
        self._check_frame_phases(end, start)

        lines.append("group           flowing type 1\ngroup           bottom_plane type 2\n"
                     "group           top_plane type 3\ngroup           planes type 2 3\n")
        lines.append(self.pair_lines())
        lines.append(f"""\
neighbor        0.2 bin
neigh_modify    delay 0 every 1 check yes exclude type 2 2 exclude type 3 3 exclude type 2 3
timestep        {lmp_number(self.timestep)}
fix             cn_move flowing nve/sphere
fix             cn_move_planes planes nve
# each plane: a rigid body free along z under the load F_z (every sphere gets the plane's mean force
# plus F_z / N_w), moving at a fixed velocity +-V along x
fix             cn_top top_plane aveforce NULL NULL {lmp_number(-f_per)}
fix             cn_bottom bottom_plane aveforce NULL NULL {lmp_number(f_per)}
fix             cn_top_hold top_plane setforce 0.0 0.0 NULL
fix             cn_bottom_hold bottom_plane setforce 0.0 0.0 NULL
""")
        if resume is None:
            lines.append(f"velocity        top_plane set {lmp_number(self.wall_velocity)} 0 0\n"
                         f"velocity        bottom_plane set {lmp_number(-self.wall_velocity)} 0 0\n")
        setup, includes = output_setup(3, self.dump_digits, (("time", "$(time:%.12e)"),))
        files.update(includes)
        lines.append(setup)
        n = self.n_particles
        lines.append(f"""\
compute         cn_ke flowing ke
variable        cn_ke equal c_cn_ke/{n}
variable        cn_gap equal xcm(top_plane,z)-xcm(bottom_plane,z)-1.0
variable        cn_nu equal {lmp_number(n * self.mass)}/(lx*ly*v_cn_gap)
variable        cn_vx equal vcm(flowing,x)
variable        cn_fn equal 0.5*(f_cn_top[3]-f_cn_bottom[3])
variable        cn_ft equal 0.5*(f_cn_bottom[1]-f_cn_top[1])
""")
        lines.append(timeseries_fix(_SERIES, self.sample_every, self.timeseries_every // self.sample_every,
                                    self.timeseries_every))
        chunk = self.frame_every if 0 < self.frame_every <= end - start else end - start
        ckpt = self.checkpoint_interval(chunk)
        files[CHECKPOINT_INCLUDE] = checkpoint_line((("stage", "shear"),))
        if resume is None:
            lines.append(f"include         {CHECKPOINT_INCLUDE}\n")
        if start % chunk:
            raise ConfigError(f"the checkpoint at step {start} is not on a multiple of the loop chunk ({chunk}); "
                              "it was written with another configuration")
        n_chunks, rest = divmod(end - start, chunk)
        lines.append(chunk_loop("shear", n_chunks, chunk, frame_every=self.frame_every, checkpoint_every=ckpt))
        if rest:
            lines.append(f"run             {rest} post no\n")
        if not (self.frame_every and end % self.frame_every == 0 and not rest):
            lines.append(f"include         {FRAME_INCLUDE}\n")
        if not (ckpt and end % ckpt == 0 and not rest):
            lines.append(f"include         {CHECKPOINT_INCLUDE}\n")
        lines.append('print           "event=finished step=$(step)" append events.${cn_launch}.txt screen no\n')
        script = SCRIPT if launch == 0 else f"in.resume{launch}.lammps"
        files[script] = "".join(lines)
        plan = OutputPlan(dim=3, timestep=self.timestep, timeseries=tuple(name for name, _ in _SERIES),
                          frame_values=("time", "pxx", "pyy", "pzz", "pxy", "pxz", "pyz"),
                          friction=((1, 1, self.mu),), default_friction=mu_pw, final_step=end, start_step=start)
        return Deck(self.SCENE, launch, files, script, plan)


def bumpy_shear3d(**params) -> BumpyShear3D:
    """The ``bumpy_shear3d`` scene: spheres sheared between two bumpy planes under a constant load.

    Parameters
    ----------
    **params
        Any field of :class:`BumpyShear3D` (``n_particles``, ``mu``,
        ``load``, ``seed``, ...); the defaults are the paper's (N = 3150,
        N_w = 240, e_n = e_t = 0.4, K_n = 2e5, dt = t_c/50, F_z = 24000).

    Returns
    -------
    BumpyShear3D

    See Also
    --------
    contactnet.simulators.lammps.LammpsSimulation : runs a scene into a store.

    Examples
    --------
    >>> bumpy_shear3d(mu=0.01, load=2.4).load
    2.4
    """
    return BumpyShear3D(**params)
