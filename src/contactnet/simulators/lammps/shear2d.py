"""``shear2d_inertial``: inertial frictional soft disks in 2D under Lees–Edwards simple shear.

The system of Grob, Heussinger and Zippelius (Phys. Rev. E 89, 050201(R),
2014, and Phys. Rev. E 93, 2016): polydisperse frictional disks with linear
spring-dashpot normal and tangential forces,

    F_n = -k_n delta_n - zeta_n v_n,    F_t = -k_t delta_t - zeta_t v_t,
    |F_t| <= mu |F_n|  (Coulomb; at the cap the contact slides),

``k_n = k_t = 1``, ``zeta_n = zeta_t = 1``, ``mu = 2``, sheared at constant
area fraction by Lees–Edwards boundary conditions (LAMMPS ``fix deform xy
erate ... remap v flip yes`` in a triclinic periodic box).  Rate-controlled
runs give the flow curve ``sigma(rate)`` and the pressure at fixed phi; the
frictional S-shape (``rate(sigma) = a sigma^(1/2) - b sigma + c sigma^2``,
:func:`contactnet.rheology.granular` model) appears above phi_c.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ...errors import ConfigError
from .config import SceneConfig, check_number
from .deck import (CHECKPOINT_INCLUDE, DATA_FILE, FRAME_INCLUDE, SCRIPT, Deck, OutputPlan, checkpoint_line, chunk_loop,
                   header, lmp_number, output_setup, timeseries_fix)
from .initial import data_file_text, random_sequential_placement

__all__ = ["Shear2DInertial", "shear2d_inertial", "DEFAULT_RATE"]

#: Shear rate of a rate-controlled run when neither ``rate`` nor ``stress`` is given (units sqrt(k_n/m)).
DEFAULT_RATE = 1e-3

_SERIES = (("shear_stress", "v_cn_sxy"), ("pressure", "v_cn_press"), ("normal_stress_difference", "v_cn_n1"),
           ("kinetic_energy", "v_cn_ke"), ("granular_temperature", "c_cn_tdef"), ("coordination", "v_cn_z"),
           ("rate", "v_cn_rate"))


@dataclass(frozen=True)
class Shear2DInertial(SceneConfig):
    """Inertial frictional disks under Lees–Edwards shear (Grob, Heussinger & Zippelius's system).

    Units: lengths in the mean diameter ``d``; masses in that of a disk of
    diameter ``d`` (every disk has mass ``(d_i/d)^2``: LAMMPS 2D density
    ``4/pi``); forces in ``k_n d``, so times are in ``sqrt(m/k_n)`` and the
    2D stresses (force per length) in ``k_n``.

    Parameters
    ----------
    n_particles : int
        Number of disks.  Default 1000 (Grob et al.'s chaos runs use 24000).
    phi : float
        Area fraction of the sheared state.  Default 0.80.
    mu : float
        Coulomb friction coefficient.  Default 2 (strong friction).
    rate : float, optional
        Imposed shear rate (rate control).  Default :data:`DEFAULT_RATE` when
        ``stress`` is not given either.
    stress : float, optional
        Target shear stress ``sigma_xy`` (stress control by feedback on the
        rate, see Notes).  Give ``rate`` or ``stress``, not both.
    kn, kt : float
        Normal and tangential spring constants.  Default 1.
    damping_n, damping_t : float
        Normal and tangential dashpots ``zeta_n``, ``zeta_t``.  Default 1.
    polydispersity : float
        Diameters uniform in ``[1 - w, 1 + w] d``.  Default 0.2.  (The
        seed says "polydisperse mixture" without the distribution.)
    timestep : float
        Default 0.05 (the binary collision time of two unit disks is
        ``pi``; the stiffest contact-network mode has a period above 2).
    initial_rate : float
        Stress control: the rate the controller starts from.  Default 1e-3.
    initial_phi : float
        Random sequential placement at this area fraction before the
        compression.  Default 0.45.
    compress_steps, relax_steps : int
        Isotropic compression to ``phi`` (``fix deform`` with a viscous drag
        ``compress_drag`` on every disk), then relaxation at ``phi`` with the
        drag still on.  Defaults 20000 and 5000.
    compress_drag : float
        Default 0.5.
    control_every : int
        Stress control: steps between two rate updates.  Default 500.
    control_gain : float
        Stress control: gain ``g`` of the controller.  Default 0.3.
    rate_min, rate_max : float
        Stress control: bounds of the rate.  Defaults 1e-7 and 1.


    See Also
    --------
    shear2d_inertial : the scene function.
    contactnet.rheology : the granular S-curve model.
    LammpsSimulation : runs it.

    Notes
    -----
    *Rate control.*  ``fix deform 1 xy erate rate remap v flip yes``: the
    tilt grows at ``rate * L_y`` per unit time, streaming velocities jump by
    ``rate * L_y`` across the y boundary (Lees–Edwards), and LAMMPS flips
    the box at tilt ``L_x / 2``.  The shear starts from the linear profile
    ``v_x = rate (y - L_y/2)``.

    *Stress control* (feedback on the rate).  Every ``control_every`` steps
    the mean shear stress ``sigma_bar`` of the last interval (total stress,
    kinetic part from the peculiar velocities) sets the next rate

        ln rate_{k+1} = ln rate_k + clip(g (sigma* - sigma_bar) / sigma*, -ln 2, ln 2),

    bounded to ``[rate_min, rate_max]``: an integral controller on
    ``ln rate``, whose fixed point is ``<sigma> = sigma*``.  On a branch
    where ``d sigma / d rate > 0`` it converges; on the unstable branch of
    an S-shaped flow curve (``d sigma / d rate < 0``) it cannot hold the
    state and the rate jumps to a stable branch, as the stress jumps of
    stress-controlled experiments do (the unstable branch is reached by
    rate control).  A rate pinned at ``rate_min`` means the system does
    not flow at ``sigma*`` (jammed).  The rate stays positive, so a jammed
    packing keeps the stress it held when it stopped flowing: its measured
    stress can stay above ``sigma*`` and is then not a point of the flow
    curve.

    Time series (``timeseries`` table, means over each row's interval):
    ``shear_stress`` ``sigma_xy = -P_xy`` and ``pressure``
    ``(P_xx + P_yy)/2`` of LAMMPS's pressure tensor with the kinetic part of
    the peculiar velocities (``compute temp/deform``), contactnet's sign
    convention (tension positive, so ``sigma_xy > 0`` resists the shear),
    ``normal_stress_difference`` ``N1 = sigma_xx - sigma_yy``,
    ``kinetic_energy`` (translational, per disk, streaming included),
    ``granular_temperature`` (LAMMPS's temperature of the peculiar motion),
    ``coordination`` (touching neighbours per disk), ``rate``; the driver
    adds ``time``, ``step`` and the accumulated ``strain``.

    References
    ----------
    M. Grob, C. Heussinger and A. Zippelius, Phys. Rev. E 89, 050201(R)
    (2014); M. Grob, A. Zippelius and C. Heussinger, Phys. Rev. E 93, 030901
    (2016).  LAMMPS: ``pair_style granular`` (hooke, linear_history,
    ``damping velocity``), ``fix deform``, ``compute temp/deform``.

    Examples
    --------
    >>> cfg = Shear2DInertial(n_particles=200, phi=0.8, mu=2.0)
    >>> cfg.control, cfg.effective_rate
    ('rate', 0.001)
    """

    SCENE = "shear2d_inertial"

    n_particles: int = 1000
    phi: float = 0.80
    mu: float = 2.0
    rate: float | None = None
    stress: float | None = None
    kn: float = 1.0
    kt: float = 1.0
    damping_n: float = 1.0
    damping_t: float = 1.0
    polydispersity: float = 0.2
    timestep: float = 0.05
    initial_rate: float = 1e-3
    initial_phi: float = 0.45
    compress_steps: int = 20000
    relax_steps: int = 5000
    compress_drag: float = 0.5
    control_every: int = 500
    control_gain: float = 0.3
    rate_min: float = 1e-7
    rate_max: float = 1.0

    def __post_init__(self):
        super().__post_init__()
        n = check_number("n_particles", self.n_particles, positive=True, integer=True)
        if n < 2:
            raise ConfigError(f"'n_particles' must be at least 2 (got {n})")
        self._set("n_particles", n)
        phi = check_number("phi", self.phi, positive=True, below=0.92)
        self._set("phi", phi)
        self._set("mu", check_number("mu", self.mu, nonnegative=True))
        if self.rate is not None and self.stress is not None:
            raise ConfigError(f"give 'rate' (rate control) or 'stress' (stress control), not both (got rate="
                              f"{self.rate!r}, stress={self.stress!r})")
        self._set("rate", check_number("rate", self.rate, positive=True, allow_none=True))
        self._set("stress", check_number("stress", self.stress, positive=True, allow_none=True))
        for name in ("kn", "kt", "timestep", "initial_rate", "rate_min", "rate_max", "compress_drag",
                     "control_gain"):
            self._set(name, check_number(name, getattr(self, name), positive=True))
        for name in ("damping_n", "damping_t"):
            self._set(name, check_number(name, getattr(self, name), nonnegative=True))
        if self.damping_n == 0 and self.damping_t > 0:
            raise ConfigError("'damping_t' > 0 needs 'damping_n' > 0 (LAMMPS scales the tangential dashpot by "
                              "the normal one)")
        w = check_number("polydispersity", self.polydispersity, nonnegative=True, below=1.0)
        self._set("polydispersity", w)
        ip = check_number("initial_phi", self.initial_phi, positive=True, below=0.55)
        if ip > phi:
            raise ConfigError(f"'initial_phi' ({ip}) must not exceed 'phi' ({phi})")
        self._set("initial_phi", ip)
        for name in ("compress_steps", "relax_steps"):
            self._set(name, check_number(name, getattr(self, name), nonnegative=True, integer=True))
        self._set("control_every", check_number("control_every", self.control_every, positive=True, integer=True))
        if self.rate_min >= self.rate_max:
            raise ConfigError(f"'rate_min' ({self.rate_min:g}) must be below 'rate_max' ({self.rate_max:g})")
        if (self.compress_steps + self.relax_steps) % self.timeseries_every:
            raise ConfigError(f"'compress_steps' + 'relax_steps' ({self.compress_steps + self.relax_steps}) must "
                              f"be a multiple of 'timeseries_every' ({self.timeseries_every})")
        if self.stress is not None:
            if self.control_every % self.timeseries_every:
                raise ConfigError(f"'control_every' ({self.control_every}) must be a multiple of "
                                  f"'timeseries_every' ({self.timeseries_every}) under stress control")
            if self.frame_every % self.control_every:
                raise ConfigError(f"'frame_every' ({self.frame_every}) must be a multiple of 'control_every' "
                                  f"({self.control_every}) under stress control")

    # ------------------------------------------------------------------
    @property
    def control(self) -> str:
        """``"rate"`` or ``"stress"``."""
        return "stress" if self.stress is not None else "rate"

    @property
    def effective_rate(self) -> float:
        """The imposed rate (rate control) or the controller's initial rate."""
        if self.control == "stress":
            return self.initial_rate
        return DEFAULT_RATE if self.rate is None else self.rate

    def steps_for_strain(self, strain: float) -> int:
        """Shear steps that reach ``strain`` at the imposed (rate control) or initial (stress control) rate.

        Examples
        --------
        >>> Shear2DInertial(rate=1e-3, timestep=0.05).steps_for_strain(2.0)
        40000
        """
        strain = check_number("strain", strain, positive=True)
        return int(math.ceil(round(strain / (self.effective_rate * self.timestep), 9)))

    def diameters(self) -> np.ndarray:
        """The disks' diameters (seeded)."""
        rng = np.random.default_rng(self.seed)
        w = self.polydispersity
        return rng.uniform(1.0 - w, 1.0 + w, self.n_particles) if w > 0 else np.ones(self.n_particles)

    def box_length(self, diameters=None) -> float:
        """Edge of the square box at area fraction ``phi``."""
        d = self.diameters() if diameters is None else diameters
        return math.sqrt(float(np.sum(np.pi / 4 * d ** 2)) / self.phi)

    def units(self) -> dict:
        """Units of the stored quantities (run metadata)."""
        return {"length": "mean diameter d", "mass": "disk of diameter d (m_i = (d_i/d)^2)",
                "force": "k_n d", "time": "sqrt(m/k_n)", "stress": "k_n (2D: force per length)",
                "rate": "sqrt(k_n/m)", "sign": "tension positive (sigma = -P of LAMMPS)"}

    def pair_lines(self) -> str:
        """``pair_style granular``: ``F_n = k_n delta - zeta_n v_n``, ``F_t = -k_t delta_t - zeta_t v_t``, cap ``mu F_n``.

        ``damping velocity`` makes LAMMPS's ``eta_n`` the dashpot ``zeta_n``
        itself; the tangential dashpot is ``(zeta_t / zeta_n) eta_n``.
        """
        x_t = self.damping_t / self.damping_n if self.damping_n else 0.0
        return ("pair_style      granular\n"
                f"pair_coeff      * * hooke {lmp_number(self.kn)} {lmp_number(self.damping_n)} tangential "
                f"linear_history {lmp_number(self.kt)} {lmp_number(x_t)} {lmp_number(self.mu)} damping velocity\n")

    def series_state(self, checkpoint: dict | None) -> dict:
        """The accumulated strain at the step the launch starts from."""
        if checkpoint is None:
            return {"step": self.compress_steps + self.relax_steps, "strain": 0.0}
        return {"step": int(checkpoint["step"]), "strain": float(checkpoint["strain"])}

    def derive_row(self, row: dict, state: dict, plan) -> dict:
        """Add ``strain``: the rate (constant within a row's interval) integrated over time."""
        state["strain"] += row["rate"] * (row["step"] - state["step"]) * plan.timestep
        state["step"] = row["step"]
        row["strain"] = state["strain"]
        return row

    def summarize(self, events: list, store) -> dict:
        """Means over the second half of the time series (``steady_state``): one point of the flow curve."""
        steady = self.steady_half(store)
        if steady is None:
            return {}
        ts, half = steady
        n = len(ts["step"])
        keys = ("shear_stress", "pressure", "normal_stress_difference", "kinetic_energy", "granular_temperature",
                "coordination", "rate")
        out = {k: float(np.mean(ts[k][half])) for k in keys}
        out["shear_stress_std"] = float(np.std(ts["shear_stress"][half]))
        out["strain"] = float(ts["strain"][-1])
        out["steady_from_strain"] = float(ts["strain"][n // 2])
        return {"steady_state": out}

    # ------------------------------------------------------------------
    def build_deck(self, steps: int, *, resume: dict | None = None, launch: int = 0) -> Deck:
        """The deck that shears for ``steps`` steps after the preparation.

        Parameters
        ----------
        steps : int
            Steps of the shear stage (> 0).
        resume : dict, optional
            A ``checkpoints.txt`` entry (``step``, ``file``, ``shear_start``,
            ``rate``, ``strain``) to continue from.
        launch : int

        Returns
        -------
        Deck
        """
        steps = check_number("steps", steps, positive=True, integer=True)
        diam = self.diameters()
        L = self.box_length(diam)
        files = {}
        prep = self.compress_steps + self.relax_steps
        lines = [header(2, "p p p", f"shear2d_inertial: {self.n_particles} frictional disks, phi = {self.phi}, "
                                    f"mu = {self.mu}, {self.control} control"),
                 f"variable        cn_launch string {int(launch)}\n"]
        if resume is None:
            rng = np.random.default_rng([self.seed, 1])
            L0 = math.sqrt(float(np.sum(np.pi / 4 * diam ** 2)) / self.initial_phi)
            pos = random_sequential_placement(diam, [0.0, 0.0], [L0, L0], [True, True], rng)
            files[DATA_FILE] = data_file_text(pos, diam, np.ones(len(diam), np.int64),
                                              [(0.0, L0), (0.0, L0), (-0.5, 0.5)], 1,
                                              title="shear2d_inertial: random sequential placement (contactnet)")
            lines.append(f"read_data       {DATA_FILE}\n"
                         f"set             group all density/disc {lmp_number(4.0 / math.pi)}\n")
        else:
            lines.append(f"read_restart    {resume['file']}\n")
        lines.append(self.pair_lines())
        lines.append(f"neighbor        0.3 bin\nneigh_modify    delay 0 every 1 check yes\n"
                     f"timestep        {lmp_number(self.timestep)}\n"
                     f"fix             cn_move all nve/sphere disc\n")
        setup, includes = output_setup(2, self.dump_digits, (("time", "$(time:%.12e)"),
                                                             ("strain", "$(v_cn_strain:%.12e)")))
        files.update(includes)
        if resume is None:
            lines.append(f"""\
# --- preparation: isotropic compression to phi = {self.phi} with a viscous drag, then relaxation
fix             cn_drag all viscous {lmp_number(self.compress_drag)}
fix             cn_plane all enforce2d
fix             cn_squeeze all deform 1 x final 0 {lmp_number(L)} y final 0 {lmp_number(L)} remap x
""")
            if self.compress_steps:
                lines.append(f"run             {self.compress_steps} post no\n")
            lines.append("unfix           cn_squeeze\n")
            if self.relax_steps:
                lines.append(f"run             {self.relax_steps} post no\n")
            lines.append("unfix           cn_drag\n")
            rate0 = self.effective_rate
            lines.append(f"velocity        all ramp vx {lmp_number(-0.5 * rate0 * L)} {lmp_number(0.5 * rate0 * L)} "
                         f"y 0 {lmp_number(L)} sum no\n")
            start, shear_start, strain0 = prep, prep, 0.0
        else:
            lines.append("fix             cn_plane all enforce2d\n")
            rate0 = float(resume["rate"])
            start, shear_start, strain0 = int(resume["step"]), int(resume["shear_start"]), float(resume["strain"])
        end = shear_start + steps
        if end <= start:
            raise ConfigError(f"the run already reached step {start}; ask for more than {start - shear_start} "
                              f"shear steps to continue it")
        lines.append(setup)
        lines.append(f"""\
# --- simple shear (Lees-Edwards through the tilt), {self.control} control
compute         cn_tdef all temp/deform
compute         cn_ptot all pressure cn_tdef
compute         cn_ke all ke
compute         cn_contact all contact/atom
compute         cn_zsum all reduce sum c_cn_contact
variable        cn_rate equal {lmp_number(rate0)}
variable        cn_t0 equal $(time)
variable        cn_strain0 equal {lmp_number(strain0)}
variable        cn_strain equal v_cn_strain0+v_cn_rate*(time-v_cn_t0)
variable        cn_sxy equal -c_cn_ptot[4]
variable        cn_press equal 0.5*(c_cn_ptot[1]+c_cn_ptot[2])
variable        cn_n1 equal c_cn_ptot[2]-c_cn_ptot[1]
variable        cn_ke equal c_cn_ke/{self.n_particles}
variable        cn_z equal c_cn_zsum/{self.n_particles}
fix             cn_shear all deform 1 xy erate ${{cn_rate}} remap v flip yes
""")
        lines.append(timeseries_fix(_SERIES, self.sample_every, self.timeseries_every // self.sample_every,
                                    self.timeseries_every))
        after = ""
        if self.control == "stress":
            chunk = self.control_every
            lim = math.log(2.0)
            target = lmp_number(self.stress)
            lines.append(f"fix             cn_ctrl all ave/time {self.sample_every} "
                         f"{self.control_every // self.sample_every} {self.control_every} v_cn_sxy\n")
            lim = lmp_number(lim)
            rmin, rmax = lmp_number(self.rate_min), lmp_number(self.rate_max)
            # ln rate += clip(g (target - sigma_bar) / target, -ln 2, ln 2), rate kept in [rate_min, rate_max]
            after = (f"variable        cn_strain0 equal $(v_cn_strain)\n"
                     f"variable        cn_t0 equal $(time)\n"
                     f"variable        cn_dl equal $({lmp_number(self.control_gain)}*({target}-f_cn_ctrl)/{target})\n"
                     f"variable        cn_dl equal $(ternary(v_cn_dl>{lim},{lim},ternary(v_cn_dl<-{lim},-{lim},"
                     f"v_cn_dl)))\n"
                     f"variable        cn_rnew equal $(v_cn_rate*exp(v_cn_dl))\n"
                     f"variable        cn_rate equal $(ternary(v_cn_rnew>{rmax},{rmax},ternary(v_cn_rnew<{rmin},"
                     f"{rmin},v_cn_rnew)))\n"
                     f"fix             cn_shear all deform 1 xy erate ${{cn_rate}} remap v flip yes\n")
        else:
            chunk = self.frame_every if 0 < self.frame_every <= end - start else end - start
        ckpt = self.checkpoint_interval(chunk)
        files[CHECKPOINT_INCLUDE] = checkpoint_line((("stage", "shear"), ("shear_start", str(shear_start)),
                                                     ("rate", "${cn_rate}"), ("strain", "$(v_cn_strain)")))
        if resume is None:
            lines.append(f"include         {CHECKPOINT_INCLUDE}\n")
        if (start - shear_start) % chunk:
            raise ConfigError(f"the checkpoint at step {start} is not on a multiple of the loop chunk ({chunk}) "
                              f"after the shear start ({shear_start}); it was written with another configuration")
        n_chunks, rest = divmod(end - start, chunk)
        lines.append(chunk_loop("shear", n_chunks, chunk, origin=shear_start, frame_every=self.frame_every,
                                checkpoint_every=ckpt, after_run=after))
        if rest:
            lines.append(f"run             {rest} post no\n")
        done = end - shear_start
        if not (self.frame_every and done % self.frame_every == 0 and not rest):
            lines.append(f"include         {FRAME_INCLUDE}\n")
        if not (ckpt and done % ckpt == 0 and not rest):
            lines.append(f"include         {CHECKPOINT_INCLUDE}\n")
        lines.append(f'print           "event=finished step=$(step) strain=$(v_cn_strain)" '
                     f"append events.${{cn_launch}}.txt screen no\n")
        files[SCRIPT if launch == 0 else f"in.resume{launch}.lammps"] = "".join(lines)
        script = SCRIPT if launch == 0 else f"in.resume{launch}.lammps"
        plan = OutputPlan(dim=2, timestep=self.timestep, timeseries=tuple(name for name, _ in _SERIES),
                          frame_values=("time", "strain", "pxx", "pyy", "pxy"), default_friction=self.mu,
                          final_step=end, start_step=start)
        return Deck(self.SCENE, launch, files, script, plan)


def shear2d_inertial(**params) -> Shear2DInertial:
    """The ``shear2d_inertial`` scene: inertial frictional disks under Lees–Edwards shear.

    Parameters
    ----------
    **params
        Any field of :class:`Shear2DInertial` (``n_particles``, ``phi``,
        ``mu``, ``rate`` or ``stress``, ``seed``, ...); the defaults are the
        papers' ``k_n = k_t = 1``, ``zeta_n = zeta_t = 1``, ``mu = 2``.

    Returns
    -------
    Shear2DInertial

    See Also
    --------
    contactnet.simulators.lammps.LammpsSimulation : runs a scene into a store.

    Examples
    --------
    >>> shear2d_inertial(n_particles=400, stress=2e-3).control
    'stress'
    """
    return Shear2DInertial(**params)
