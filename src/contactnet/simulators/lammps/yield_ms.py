"""``yield_ms3d`` / ``yield_ms2d``: overdamped frictionless grains searching for a mechanically stable packing.

The stress-controlled protocol of A. H. Clark, J. D. Thompson, M. D. Shattuck,
N. T. Ouellette and C. S. O'Hern, "Critical scaling near the yielding
transition in granular media", Phys. Rev. E 97, 062901 (2018):

1. bidisperse frictionless grains (2:1 by number; diameter ratio 1.2 in 3D,
   1.4 in 2D; ``D`` the small diameter), purely repulsive linear springs of
   stiffness ``K``, a viscous drag ``-B v`` on every grain and on the top
   plate, between a fixed rough bottom (no slip) and a rough top plate of
   rigidly connected grains; periodic laterally with ``L = l/D``,
   ``N = L^3`` grains in 3D (``L^2`` in 2D);
2. placed sparsely, compressed by the force per area ``-p y`` on the top
   plate (free to move laterally) until a mechanically stable (MS) packing
   holds;
3. a shear force per area ``tau x = Sigma p x`` is added to the plate, and
   the system runs until a new MS packing holds or the strain reaches a
   limit; ``gamma_ms`` is the distance the plate travelled along x divided
   by the mean of its initial and final heights.

MS criterion (checked every ``check_every`` steps): every grain's net
contact force below ``force_tol`` and speed below ``velocity_tol``, and the
plate's net force (contacts plus the applied ``(tau, -p)`` times the area)
and speed below the same thresholds.  Units: ``D``, the small grain's mass
and ``p`` (forces in ``p D^(d-1)``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ...errors import ConfigError
from .config import SceneConfig, check_number
from .deck import (CHECKPOINT_INCLUDE, CHECKPOINTS, DATA_FILE, RESTART_DIR, FRAME_INCLUDE, SCRIPT, Deck, OutputPlan, checkpoint_line, chunk_loop,
                   header, lmp_number, output_setup, timeseries_fix)
from .initial import data_file_text, random_sequential_placement, square_grid

__all__ = ["YieldMS3D", "YieldMS2D", "yield_ms3d", "yield_ms2d", "plate_grid"]

_SERIES = (("stage", "v_cn_stage"), ("strain", "v_cn_gamma"), ("plate_x", "v_cn_px"), ("plate_height", "v_cn_h"),
           ("plate_velocity_x", "v_cn_pvx"), ("plate_velocity_y", "v_cn_pvy"), ("max_grain_force", "c_cn_fmax"),
           ("max_grain_speed", "c_cn_vmax"), ("plate_imbalance", "v_cn_pbal"), ("kinetic_energy", "v_cn_ke"),
           ("packing_fraction", "v_cn_phi"))

#: Types of the data file: small grains, large grains, top plate, bottom.
_SMALL, _LARGE, _PLATE, _BASE = 1, 2, 3, 4


def plate_grid(L: int) -> tuple:
    """Grains per side and spacing of a plate's square grid: ``n = ceil(L / 1.25)``, spacing ``L / n``.

    The plate grains have the small diameter ``D``; a spacing in ``[D, 1.25 D]``
    leaves holes no bulk grain passes through (that needs a spacing of
    ``sqrt(2) D`` in 3D, ``2 D`` in 2D) and pockets deep enough for no slip.


    See Also
    --------
    square_grid : the grid's positions.

    Examples
    --------
    >>> plate_grid(5)
    (4, 1.25)
    """
    n = int(math.ceil(L / 1.25))
    return n, L / n


@dataclass(frozen=True)
class _YieldMS(SceneConfig):
    """Shared fields of :class:`YieldMS3D` and :class:`YieldMS2D` (see there)."""

    DIM = 3
    EVENT_CODES = {"finished": 0, "compressed": 1, "ms": 2, "strain_limit": 3, "step_limit": 4, "no_initial_ms": 5}
    #: Fields that act only after the compression (the shear and its outputs): runs that differ only in these
    #: can start from the same initial MS packing (``yield_ms_batch`` checks the others).
    SHEAR_ONLY_FIELDS = ("Sigma", "strain_limit", "frame_every", "timeseries_every", "sample_every",
                         "checkpoint_every")

    L: int = 5
    Sigma: float = 0.1
    stiffness: float = 2000.0
    drag: float = 10.0
    plate_drag: float | None = None
    size_ratio: float = 1.2
    small_fraction: float = 2.0 / 3.0
    force_tol: float = 1e-4
    velocity_tol: float | None = None
    strain_limit: float = 2.0
    timestep: float | None = None
    check_every: int = 500
    compress_max_steps: int = 2000000
    initial_fraction: float = 0.2
    frame_every: int = 0
    timeseries_every: int = 500
    sample_every: int = 500
    checkpoint_every: int = 200000

    def __post_init__(self):
        super().__post_init__()
        L = check_number("L", self.L, positive=True, integer=True)
        if L < 2:
            raise ConfigError(f"'L' must be at least 2 (got {L})")
        self._set("L", L)
        self._set("Sigma", check_number("Sigma", self.Sigma, nonnegative=True))
        for name in ("stiffness", "drag", "force_tol", "strain_limit"):
            self._set(name, check_number(name, getattr(self, name), positive=True))
        for name in ("plate_drag", "velocity_tol", "timestep"):
            self._set(name, check_number(name, getattr(self, name), positive=True, allow_none=True))
        self._set("size_ratio", check_number("size_ratio", self.size_ratio, positive=True))
        if self.size_ratio < 1:
            raise ConfigError(f"'size_ratio' is large/small and must be >= 1 (got {self.size_ratio:g})")
        frac = check_number("small_fraction", self.small_fraction, nonnegative=True)
        if frac > 1:
            raise ConfigError(f"'small_fraction' (number fraction of small grains) must be in [0, 1] (got {frac:g})")
        self._set("small_fraction", frac)
        for name in ("check_every", "compress_max_steps"):
            self._set(name, check_number(name, getattr(self, name), positive=True, integer=True))
        if self.compress_max_steps < self.check_every:
            raise ConfigError("'compress_max_steps' must be at least 'check_every'")
        limit = 0.45 if self.DIM == 2 else 0.3
        self._set("initial_fraction", check_number("initial_fraction", self.initial_fraction, positive=True,
                                                   below=limit))
        if self.check_every % self.timeseries_every and self.timeseries_every % self.check_every:
            raise ConfigError(f"'timeseries_every' ({self.timeseries_every}) and 'check_every' ({self.check_every}) "
                              "must divide one another")
        for name in ("frame_every", "checkpoint_every"):
            value = getattr(self, name)
            if value and value % self.check_every:
                raise ConfigError(f"'{name}' ({value}) must be a multiple of 'check_every' ({self.check_every})")

    # ------------------------------------------------------------------
    @property
    def dim(self) -> int:
        return self.DIM

    @property
    def n_particles(self) -> int:
        """Bulk grains ``N = L^d``."""
        return self.L ** self.DIM

    @property
    def dt(self) -> float:
        """The time step: ``timestep`` or ``0.1 sqrt(m_s / K)``."""
        return self.timestep if self.timestep is not None else 0.1 / math.sqrt(self.stiffness)

    @property
    def plate_drag_coefficient(self) -> float:
        """The top plate's drag ``B_plate`` (default ``B``)."""
        return self.drag if self.plate_drag is None else self.plate_drag

    @property
    def speed_tol(self) -> float:
        """``velocity_tol`` or ``force_tol / drag`` (the drift speed of a grain under ``force_tol``)."""
        return self.velocity_tol if self.velocity_tol is not None else self.force_tol / self.drag

    @property
    def area(self) -> float:
        """Plate area ``L^(d-1)`` (a length in 2D)."""
        return float(self.L ** (self.DIM - 1))

    def units(self) -> dict:
        """Units of the stored quantities (run metadata)."""
        f = "p D^2" if self.DIM == 3 else "p D"
        return {"length": "D (small grain diameter)", "mass": "m_s (small grain)", "pressure": "p",
                "force": f, "stiffness": f"{f}/D", "drag": f"sqrt(m_s {f}/D)", "time": f"sqrt(m_s D/({f}))",
                "sign": "stress tension positive (sigma = -P of LAMMPS)"}

    def diameters(self) -> np.ndarray:
        """Bulk grain diameters: ``round(small_fraction N)`` small (1), the rest large (``size_ratio``)."""
        n = self.n_particles
        n_small = int(round(self.small_fraction * n))
        return np.concatenate([np.ones(n_small), np.full(n - n_small, self.size_ratio)])

    def grain_volume(self) -> float:
        d = self.diameters()
        return float(np.sum(np.pi / 6 * d ** 3) if self.DIM == 3 else np.sum(np.pi / 4 * d ** 2))

    def initial_positions(self):
        """Grains (random sequential placement at ``initial_fraction``), plate and bottom grids."""
        L, d = self.L, self.DIM
        diam = self.diameters()
        height = self.grain_volume() / (self.area * self.initial_fraction)
        rng = np.random.default_rng([self.seed, 4])
        lo = [0.0, 0.5] + ([0.0] if d == 3 else [])
        hi = [float(L), height + 0.5] + ([float(L)] if d == 3 else [])
        grains = random_sequential_placement(diam, lo, hi, [True, False] + ([True] if d == 3 else []), rng)
        n, spacing = plate_grid(L)
        base = square_grid(n, spacing, d, 0.0)
        plate = square_grid(n, spacing, d, height + 1.0)
        pos = np.concatenate([grains, plate, base])
        diameters = np.concatenate([diam, np.ones(len(plate) + len(base))])
        types = np.concatenate([np.where(diam == 1.0, _SMALL, _LARGE), np.full(len(plate), _PLATE),
                                np.full(len(base), _BASE)]).astype(np.int64)
        return pos, diameters, types, height + 1.0

    # ------------------------------------------------------------------
    def build_deck(self, steps: int, *, resume: dict | None = None, launch: int = 0) -> Deck:
        """Compression to an MS packing, then at most ``steps`` steps of shear at ``Sigma``.

        Returns
        -------
        Deck
        """
        steps = check_number("steps", steps, positive=True, integer=True)
        d, L = self.DIM, self.L
        n_plate = plate_grid(L)[0] ** (d - 1)
        B, Bp = self.drag, self.plate_drag_coefficient
        ftol, vtol = self.force_tol, self.speed_tol
        area = self.area
        files = {}
        disc = " disc" if d == 2 else ""
        lines = [header(d, "p f p", f"yield_ms{d}d: L = {L}, N = {self.n_particles}, Sigma = {self.Sigma}"),
                 f"variable        cn_launch string {int(launch)}\n"]
        if resume is None:
            pos, diam, types, y_top = self.initial_positions()
            zb = (-0.5, 0.5) if d == 2 else (0.0, float(L))
            files[DATA_FILE] = data_file_text(pos, diam, types, [(0.0, float(L)), (-1.0, y_top + 3.0), zb], 4,
                                              title=f"yield_ms{d}d: sparse grains, rough plate and bottom "
                                                    "(contactnet)")
            lines.append(f"read_data       {DATA_FILE}\n" + self.mass_lines())
            stage, start = 0, 0
        else:
            lines.append(f"read_restart    {resume['file']}\n")
            stage, start = int(resume["stage"]), int(resume["step"])
        zc = "NULL" if d == 2 else "0.0"
        vz = "" if d == 2 else "+vz^2"
        fz = "" if d == 2 else f"+(fz+{lmp_number(B)}*vz)^2"
        lines.append(f"""\
group           grains type {_SMALL} {_LARGE}
group           plate type {_PLATE}
group           base type {_BASE}
{self.pair_lines()}neighbor        0.3 bin
neigh_modify    delay 0 every 1 check yes exclude type {_PLATE} {_PLATE} exclude type {_BASE} {_BASE} exclude type {_PLATE} {_BASE}
timestep        {lmp_number(self.dt)}
fix             cn_move grains nve/sphere{disc}
fix             cn_move_plate plate nve
{self.drag_lines("grains", "plate", n_plate)}""")
        if d == 2:
            push0 = f"fix             cn_push plate aveforce 0.0 {lmp_number(-area / n_plate)} NULL\n"
            lines.append(push0 + "fix             cn_plane all enforce2d\n")
        else:
            lines.append(f"fix             cn_push plate aveforce 0.0 {lmp_number(-area / n_plate)} 0.0\n")
        setup, includes = output_setup(d, self.dump_digits, (("time", "$(time:%.12e)"),
                                                             ("strain", "$(v_cn_gamma:%.12e)")),
                                       thermo_extra=("c_cn_fmax", "c_cn_vmax"))
        files.update(includes)
        phi_num = lmp_number(self.grain_volume())
        lines.append(f"""\
# mechanical stability: every grain's net contact force f + B v and speed, the plate's net force
# (contacts + applied) and speed, below force_tol = {ftol:g} and velocity_tol = {vtol:g}
variable        cn_fcon atom sqrt((fx+{lmp_number(B)}*vx)^2+(fy+{lmp_number(B)}*vy)^2{fz})
variable        cn_speed atom sqrt(vx^2+vy^2{vz})
compute         cn_fmax grains reduce max v_cn_fcon
compute         cn_vmax grains reduce max v_cn_speed
compute         cn_ke grains ke
variable        cn_ke equal c_cn_ke/{self.n_particles}
variable        cn_px equal xcm(plate,x)
variable        cn_h equal xcm(plate,y)-xcm(base,y)
variable        cn_phi equal {phi_num}/({lmp_number(area)}*(v_cn_h-1.0))
variable        cn_pvx equal vcm(plate,x)
variable        cn_pvy equal vcm(plate,y)
variable        cn_tau equal 0.0
variable        cn_pspeed equal sqrt(vcm(plate,x)^2+vcm(plate,y)^2{'' if d == 2 else '+vcm(plate,z)^2'})
variable        cn_pbal equal sqrt((f_cn_push[1]+v_cn_tau+{lmp_number(Bp)}*vcm(plate,x))^2+(f_cn_push[2]-{lmp_number(area)}+{lmp_number(Bp)}*vcm(plate,y))^2{'' if d == 2 else f'+(f_cn_push[3]+{lmp_number(Bp)}*vcm(plate,z))^2'})
variable        cn_ms equal (c_cn_fmax<{lmp_number(ftol)})&&(c_cn_vmax<{lmp_number(vtol)})&&(v_cn_pbal<{lmp_number(ftol)})&&(v_cn_pspeed<{lmp_number(vtol)})
""")
        lines.append(setup)
        if stage == 0:
            lines.append("variable        cn_stage equal 0\nvariable        cn_x0 equal 0.0\n"
                         "variable        cn_h0 equal 1.0\n")
        else:
            lines.append(f"variable        cn_stage equal 1\nvariable        cn_x0 equal {lmp_number(resume['x0'])}\n"
                         f"variable        cn_h0 equal {lmp_number(resume['h0'])}\n")
        lines.append("variable        cn_gamma equal v_cn_stage*(xcm(plate,x)-v_cn_x0)/(0.5*(v_cn_h0+v_cn_h))\n")
        lines.append(timeseries_fix(_SERIES, self.sample_every, self.timeseries_every // self.sample_every,
                                    self.timeseries_every))
        shear_start = int(resume["shear_start"]) if stage == 1 else None
        files[CHECKPOINT_INCLUDE] = checkpoint_line((("stage", "${cn_stage}"), ("x0", "${cn_x0}"),
                                                     ("h0", "${cn_h0}"), ("shear_start", "${cn_shear_start}")))
        event = ('print           "event={name} step=$(step) x=$(xcm(plate,x):%.14e) h=$(v_cn_h:%.14e) '
                 'strain=$(v_cn_gamma:%.12e) fmax=$(c_cn_fmax) vmax=$(c_cn_vmax) imbalance=$(v_cn_pbal)" '
                 'append events.${{cn_launch}}.txt screen no\n')
        ckpt = self.checkpoint_interval(self.check_every)
        if stage == 0:
            lines.append("variable        cn_shear_start equal -1\n")
            if resume is None:
                lines.append(f"include         {CHECKPOINT_INCLUDE}\n")
            n_compress = (self.compress_max_steps - start) // self.check_every
            lines.append("# --- compression under p until a mechanically stable packing holds\n")
            lines.append(chunk_loop("compress", n_compress, self.check_every, checkpoint_every=ckpt,
                                    stop_if="${cn_ms} == 1"))
            lines.append(f'if              "${{cn_ms}} == 0" then &\n'
                         f'                """{event.format(name="no_initial_ms").strip()}""" &\n'
                         f'                "include {FRAME_INCLUDE}" "jump SELF cn_done"\n')
            lines.append(event.format(name="compressed"))
            lines.append(f"include         {FRAME_INCLUDE}\n")
            lines.append("variable        cn_x0 equal $(xcm(plate,x))\nvariable        cn_h0 equal $(v_cn_h)\n"
                         "variable        cn_stage equal 1\nvariable        cn_shear_start equal $(step)\n")
            shear_done = 0
        else:
            lines.append(f"variable        cn_shear_start equal {shear_start}\n")
            shear_done = start - shear_start
        tau = self.Sigma * area
        lines.append(f"""\
# --- shear: add the force per area tau = Sigma p along x
variable        cn_tau equal {lmp_number(tau)}
fix             cn_push plate aveforce {lmp_number(tau / n_plate)} {lmp_number(-area / n_plate)} {zc}
""")
        if stage == 0:
            # the initial MS packing, kept: runs at other Sigma branch from it (LammpsSimulation.run(start_from=))
            lines.append(f"write_restart   {RESTART_DIR}/initial_ms.bin\n"
                         f'print           "step=$(step) launch=${{cn_launch}} file={RESTART_DIR}/initial_ms.bin '
                         f'stage=1 x0=${{cn_x0}} h0=${{cn_h0}} shear_start=${{cn_shear_start}} keep=1" '
                         f"append {CHECKPOINTS} screen no\n")
        # MS checks every check_every steps (or once, after all the steps, for a shorter shear stage)
        shear_chunk = min(self.check_every, steps)
        n_shear = (steps - shear_done) // shear_chunk
        origin = "v_cn_shear_start"
        lines.append(chunk_loop("shear", n_shear, shear_chunk, origin=origin, frame_every=self.frame_every,
                                checkpoint_every=ckpt,
                                stop_if=f"${{cn_ms}} == 1 || $(abs(v_cn_gamma)) > {lmp_number(self.strain_limit)}"))
        lines.append(f'if              "${{cn_ms}} == 1" then """{event.format(name="ms").strip()}""" &\n'
                     f'                elif "$(abs(v_cn_gamma)) > {lmp_number(self.strain_limit)}" '
                     f'"""{event.format(name="strain_limit").strip()}""" &\n'
                     f'                else """{event.format(name="step_limit").strip()}"""\n')
        lines.append(f"include         {FRAME_INCLUDE}\ninclude         {CHECKPOINT_INCLUDE}\n"
                     "label           cn_done\n"
                     'print           "event=finished step=$(step)" append events.${cn_launch}.txt screen no\n')
        script = SCRIPT if launch == 0 else f"in.resume{launch}.lammps"
        files[script] = "".join(lines)
        virial = ("pxx", "pyy", "pxy") if d == 2 else ("pxx", "pyy", "pzz", "pxy", "pxz", "pyz")
        plan = OutputPlan(dim=d, timestep=self.dt, timeseries=tuple(name for name, _ in _SERIES),
                          frame_values=("time", "strain") + virial, default_friction=0.0, final_step=None,
                          start_step=start)
        return Deck(self.SCENE, launch, files, script, plan)

    def mass_lines(self) -> str:
        """``set`` line giving every atom its mass from its diameter: a small grain (diameter 1) has mass 1."""
        if self.DIM == 2:
            return f"set             group all density/disc {lmp_number(4.0 / math.pi)}\n"
        return f"set             group all density {lmp_number(6.0 / math.pi)}\n"

    def pair_lines(self) -> str:
        """Purely repulsive linear springs ``K delta`` (no damping, no friction) for every pair of types."""
        return ("# purely repulsive linear springs (no damping, no friction); plate and bottom grains do not "
                "interact\npair_style      granular\n"
                f"pair_coeff      * * hooke {lmp_number(self.stiffness)} 0.0 tangential linear_nohistory 0.0 0.0 "
                "damping velocity\n")

    def drag_lines(self, grains: str, plate: str | None, n_plate: int = 1) -> str:
        """``fix viscous``: drag ``B`` on each grain of group ``grains``; ``B_plate / n_plate`` on each plate grain."""
        out = ("# viscous drag B on every grain and B_plate on the plate (B_plate / n_plate on each plate grain)\n"
               f"fix             cn_drag {grains} viscous {lmp_number(self.drag)}\n")
        if plate is not None:
            out += f"fix             cn_plate_drag {plate} viscous {lmp_number(self.plate_drag_coefficient / n_plate)}\n"
        return out

    def resume_events(self, checkpoint: dict | None) -> list:
        """The ``compressed`` event a run started from a shear-stage checkpoint needs for its ``gamma_ms``."""
        if checkpoint is None or int(checkpoint.get("stage", 0)) != 1:
            return []
        return [{"event": "compressed", "step": int(checkpoint["shear_start"]), "x": float(checkpoint["x0"]),
                 "h": float(checkpoint["h0"])}]

    # ------------------------------------------------------------------
    def summarize(self, events: list, store) -> dict:
        """``gamma_ms`` (NaN without a new MS packing), the status, and the final packing's stress and fabric."""
        compressed = next((e for e in events if e.get("event") == "compressed"), None)
        final = next((e for e in reversed(events) if e.get("event") in ("ms", "strain_limit", "step_limit",
                                                                         "no_initial_ms")), None)
        out = {"gamma_ms": math.nan, "ms_found": False, "force_tol": self.force_tol, "velocity_tol": self.speed_tol}
        if final is None:
            out["status"] = "incomplete"
            return out
        out["status"] = final["event"]
        if compressed is None:
            return out
        h0, x0 = float(compressed["h"]), float(compressed["x"])
        out.update(initial_height=h0, initial_plate_x=x0, initial_ms_step=int(compressed["step"]))
        h1, x1 = float(final["h"]), float(final["x"])
        out.update(final_height=h1, plate_travel=x1 - x0, final_strain=(x1 - x0) / (0.5 * (h0 + h1)))
        if final["event"] == "ms":
            out["gamma_ms"] = (x1 - x0) / (0.5 * (h0 + h1))
            out["ms_found"] = True
        if len(store):
            out.update(self.packing_measures(store[-1], h1))
        return out

    def packing_measures(self, snap, height: float) -> dict:
        """Stress and fabric of a packing from its grain-grain contacts (Clark et al.'s eqs. 2-3).

        The volume is ``L^(d-1) (h - D)``, the region between the edges of the
        plate and bottom grains; contacts with the walls are left out, as in
        the paper.  Returns the stress (contactnet's sign: tension positive),
        the fabric with the paper's ``(1/N) sum_{i != j}`` normalisation,
        ``sigma_ratio = -sigma_xy / sigma_yy`` (the applied ``Sigma`` when the
        grains carry the load) and the normal anisotropies.
        """
        from ...box import Box
        from ...fabric import fabric_tensor, normal_anisotropies, stress_tensor
        from ...snapshot import Snapshot

        types = np.asarray(snap.properties["type"], dtype=np.int64)
        grains = np.flatnonzero(types <= _LARGE)
        c = snap.contacts
        keep = np.isin(c.i, grains) & np.isin(c.j, grains)
        remap = np.full(snap.n_particles, -1, np.int64)
        remap[grains] = np.arange(len(grains))
        sub = c.select(keep)
        sub = sub.replace(i=remap[sub.i], j=remap[sub.j])
        lengths = [float(self.L), height - 1.0] + ([float(self.L)] if self.DIM == 3 else [])
        box = Box(lengths, periodic=[True, False] + ([True] if self.DIM == 3 else []))
        bulk = Snapshot(snap.positions[grains], snap.radii[grains], box, sub)
        sigma = stress_tensor(bulk)
        fabric = fabric_tensor(bulk, normalization="particle")
        an = normal_anisotropies(sigma, fabric)
        return {"final_stress": sigma.tolist(), "final_fabric": fabric.tolist(),
                "sigma_ratio": float(-sigma[0, 1] / sigma[1, 1]) if sigma[1, 1] else math.nan,
                "eps_x": an.eps_x, "rho_x": an.rho_x, "final_z": float(np.trace(fabric)),
                "final_packing_fraction": self.grain_volume() / (self.area * (height - 1.0))}


@dataclass(frozen=True)
class YieldMS3D(_YieldMS):
    """Overdamped frictionless spheres sheared at fixed ``Sigma = tau/p`` until an MS packing holds (3D).

    Units: the small diameter ``D``, the small grain's mass ``m_s`` and the
    pressure ``p`` (forces in ``p D^2``, stiffness in ``p D``, drag in
    ``sqrt(m_s p D)``, times in ``sqrt(m_s / (p D))``).

    Parameters
    ----------
    L : int
        Lateral size ``l/D``; ``N = L^3`` grains.  Default 5 (the paper runs 3 to 12).
    Sigma : float
        ``tau / p``.  Default 0.1 (near ``Sigma_c ~ 0.11``).
    stiffness : float
        ``K`` (the paper asks for ``K > 10^3 p D``).  Default 2000.
    drag : float
        ``B`` on every grain (the paper: ``B > 5 sqrt(m_p p D)``).  Default 10.
    plate_drag : float, optional
        Drag of the top plate as a whole; default ``drag``.
    size_ratio : float
        Large / small diameter.  Default 1.2.
    small_fraction : float
        Number fraction of small grains.  Default 2/3 (2:1 by number).
    force_tol : float
        MS threshold on every grain's net contact force and on the plate's
        net force.  Default 1e-4 ``p D^2``.
    velocity_tol : float, optional
        MS threshold on every speed; default ``force_tol / drag`` (the
        drift speed a force ``force_tol`` gives).
    strain_limit : float
        Stop without an MS packing when ``|gamma|`` exceeds it.  Default 2.
    timestep : float, optional
        Default ``0.1 sqrt(m_s / K)``.
    check_every : int
        Steps between MS checks.  Default 500.
    compress_max_steps : int
        The compression gives up after this many steps (status
        ``no_initial_ms``).  Default 2e6.
    initial_fraction : float
        Packing fraction of the sparse initial placement.  Default 0.2.


    See Also
    --------
    yield_ms3d : the scene function.
    YieldMS2D : the 2D version.
    contactnet.workflows.lammps_runs.yield_ms_batch : many packings per (Sigma, L).

    Notes
    -----
    ``steps`` of a run bounds the shear stage (status ``step_limit``).
    The store's metadata: ``gamma_ms`` (NaN when no new MS packing was found
    within the limits), ``status`` (``ms``, ``strain_limit``, ``step_limit``,
    ``no_initial_ms``), the initial and final plate heights, and the final
    packing's ``final_stress``, ``final_fabric``, ``sigma_ratio``,
    ``eps_x``, ``rho_x``.  Frames: the initial MS packing and the final
    state (plus every ``frame_every`` steps of shear when set).  Time series
    (instantaneous values every ``timeseries_every`` steps): ``stage`` (0
    compression, 1 shear), ``strain``, the plate's position, height and
    velocity, the largest grain force and speed, the plate's force
    imbalance, the kinetic energy per grain and the packing fraction.

    References
    ----------
    A. H. Clark, J. D. Thompson, M. D. Shattuck, N. T. Ouellette and
    C. S. O'Hern, Phys. Rev. E 97, 062901 (2018): simulation method, Fig. 1
    and eqs. 1-3; ``Sigma_c ~ 0.11``.

    Examples
    --------
    >>> cfg = YieldMS3D(L=4, Sigma=0.1)
    >>> cfg.n_particles, cfg.diameters().tolist().count(1.2)
    (64, 21)
    """

    SCENE = "yield_ms3d"
    DIM = 3


@dataclass(frozen=True)
class YieldMS2D(_YieldMS):
    """The 2D version of :class:`YieldMS3D`: bidisperse disks (diameter ratio 1.4), ``N = L^2``.

    Units as in 3D with forces in ``p D`` (``p`` a force per length).
    Parameters and outputs as :class:`YieldMS3D`; defaults differ in
    ``size_ratio`` (1.4), ``initial_fraction`` (0.3) and ``L`` (8).


    See Also
    --------
    YieldMS3D : the 3D version (all parameters).

    Examples
    --------
    >>> YieldMS2D(L=4).n_particles
    16
    """

    SCENE = "yield_ms2d"
    DIM = 2

    L: int = 8
    size_ratio: float = 1.4
    initial_fraction: float = 0.3


def yield_ms3d(**params) -> YieldMS3D:
    """The ``yield_ms3d`` scene (see :class:`YieldMS3D`).

    See Also
    --------
    yield_ms2d : the 2D version.

    Examples
    --------
    >>> yield_ms3d(L=3, Sigma=0.12).n_particles
    27
    """
    return YieldMS3D(**params)


def yield_ms2d(**params) -> YieldMS2D:
    """The ``yield_ms2d`` scene (see :class:`YieldMS2D`).

    See Also
    --------
    yield_ms3d : the 3D version.

    Examples
    --------
    >>> yield_ms2d(L=6).n_particles
    36
    """
    return YieldMS2D(**params)
