"""
Profiles across a sheared gap (LAMMPS)
======================================

Coarse-grained profiles across the gap of a plane shear cell, from a LAMMPS
run of contactnet's ``bumpy_shear3d`` scene (:doc:`/lammps_scenes`): the
system of "Crystallization in load-controlled shearing flows of monosized
spheres" (Soft Matter, 2025), 3150 identical frictional spheres (particle
friction ``mu_p = 0.01``) sheared without gravity between two bumpy planes
(hexagonal layers of frictionless spheres) moving at ``-V`` (bottom) and
``+V`` (top) along x under the constant load ``F_z = 24000 rho_p d^2 V^2``.
Units: the diameter ``d``, ``V`` and the particle density ``rho_p``.

For that load the paper reports (its Figs. 6, 7 and 10) a mean solid fraction
of about 0.7, one shear band 2 to 3 diameters thick inside the gap with a
low solid fraction and a high granular temperature, squeezed between two
crystallised blocks (mostly fcc, aligned with the bumpy planes) that move as
rigid bodies with the planes, and a macroscopic friction ``mu`` (tangential
over normal force on the planes) of about 0.2 whatever ``mu_p``.

.. note::

   **A short run.**  The paper averages over at least 10^6 saved steps of
   10^8 integration steps; this run has 6 x 10^5 steps in all and the
   profiles average its last five frames (steps 520000 to 600000, 80000
   steps or 6 ``d/V``), copied from the run's store into
   ``docs/examples/data/bumpy_mu0.01_F24000_frames.h5`` by
   ``docs/examples/data/make_bumpy_frames.py`` (provenance in the README
   beside them).  The shaded bands are blocking errors of those five frames;
   they are lower bounds for a series so short.  The friction of the five
   frames is far from the long-time value: the tangential force on the planes
   fluctuates by more than its mean from row to row of the time series (one
   row per 100 steps), so the script also
   averages the 3000 rows of the run's time series over its second half.

:func:`contactnet.fields.profile` bins the gap between the edges of the two
planes into 24 slabs, as the paper does, with the coordinate measured from
the bottom plane's centres in every frame (``wall=``; the planes move along
z under the load).  The plane spheres are left out of every field while
their forces on the flowing spheres still count (``exclude=``).  The solid
fraction takes the exact part of every sphere's volume in each slab; the
velocity and temperature spread each sphere over its volume as well
(``spread="volume"``), so that no slab between crystal layers is empty,
and the temperature is taken about the coarse-grained velocity at each
particle, so the mean shear inside a slab is not counted as temperature.
Stress is tension positive: ``p = -sigma_zz`` and ``tau = sigma_xz``.

What the five frames show: the blocks next to the planes move with them
(``v_x = -V`` below, ``+V`` above) and are cold (``T ~ 10^-3 V^2``); the
shear band, about 3 diameters thick, sits a little above the middle, with a
lower solid fraction and ``T`` up to ``0.8 V^2``.  The zigzag of the solid
fraction in the blocks is their crystal layering (close-packed layers
``sqrt(2/3) d ~ 0.82 d`` apart, parallel to the planes) seen through slabs
narrower than a layer; it fades in the band.  The mean solid fraction
between the planes is 0.69 (0.70 over the time series), as the paper
reports.  In a steady flow the time-averaged ``p`` and ``tau`` are the same
at every height; here ``p`` dips 10 % below the load per area in the middle
because in all five frames the planes are approaching each other (at 0.2 to
0.8 ``V``): the gap oscillates by a few hundredths of ``d`` at the passage
time of the planes' bump lattice, ``d/(2V)`` (neighbouring rows of a plane
are offset by ``d/2``), and this run's frame interval, 20000 steps, is 2.995
passage times, so every frame catches the same phase of that oscillation,
when the packing is not in force balance along z.  (The scene's default
interval, 9000 steps, walks through the cycle; see :doc:`/lammps_scenes`.)  ``tau`` is well below its long-time value (the dotted
line), as the friction of the five frames is below that of the whole
second half; the long-time friction, 0.14, is around but below the paper's
0.2 for a run about a thousand times shorter.
"""

from pathlib import Path

import numpy as np

from contactnet.fields import block_average, macroscopic_friction, profile
from contactnet.io import SnapshotStore
from contactnet.plotting import new_figure, plot_profiles

here = Path(__file__).resolve().parent if "__file__" in globals() else Path.cwd()
path = next(t for p in (here, *here.parents)
            for t in (p / "data" / "bumpy_mu0.01_F24000_frames.h5",
                      p / "examples" / "data" / "bumpy_mu0.01_F24000_frames.h5",
                      p / "docs" / "examples" / "data" / "bumpy_mu0.01_F24000_frames.h5") if t.is_file())
with SnapshotStore(path) as store:
    frames = list(store)                           # 5 frames of 3150 flowing + 2 x 240 plane spheres
    series = store.table("timeseries")             # the run's second half, one row per 100 steps
    config = store.metadata["config"]
print(f"{store.metadata['scene']} (LAMMPS {store.metadata['lammps_version']}): mu_p = {config['mu']}, "
      f"F_z = {config['load']:g}, steps {frames[0].timestep}..{frames[-1].timestep}")

kind = frames[0].properties["type"]                # LAMMPS atom types: 1 flowing, 2 bottom plane, 3 top plane
bottom, top = frames[0].ids[kind == 2], frames[0].ids[kind == 3]
centres_apart = np.mean([f.positions[f.properties["type"] == 3, 2].mean()
                         - f.positions[f.properties["type"] == 2, 2].mean() for f in frames])
radius = frames[0].radii[0]
prof = profile(frames, axis="z", bins=24, range=(radius, centres_apart - radius), wall=bottom,
               exclude=np.concatenate([bottom, top]), spread="volume")

fig, axes = new_figure(size=(3.6, 8.4), nrows=5, sharex=True)
plot_profiles(prof, ax=axes[:3], scale=centres_apart)
axes[2].set_yscale("log")
axes[2].set_xlabel("")
area = frames[0].box.lengths[0] * frames[0].box.lengths[1]
z = prof.centres / centres_apart
panels = ((axes[3], (2, 2), -1, r"$p = -\sigma_{zz}$", config["load"] / area, r"$F_z / L_x L_y$"),
          (axes[4], (0, 2), 1, r"$\tau = \sigma_{xz}$", np.mean(series["wall_tangential_force"]) / area,
           "planes' tangential force\nover $L_x L_y$, time series"))
for ax, (row, col), sign, label, reference, reference_label in panels:
    value, err = sign * prof.stress[:, row, col], prof.stress_err[:, row, col]
    ax.plot(z, value, color="k", marker="o", markersize=2)
    ax.fill_between(z, value - err, value + err, color="k", alpha=0.2, lw=0)
    ax.axhline(reference, color="C0", ls=":", lw=1.2, label=reference_label)
    ax.set_ylabel(label)
    ax.legend(frameon=False, fontsize="x-small", loc="lower right")
axes[4].set_xlabel(r"$(z - z_\mathrm{bottom}) / H$ ($H$: plane centre to plane centre)")
fig.align_ylabels(axes)
fig.subplots_adjust(left=0.2, bottom=0.07, top=0.98, hspace=0.12)

band = np.abs(prof.velocity[:, 0]) < 0.9              # the shear band: the slabs not moving with a plane
wall_friction = macroscopic_friction(frames, source="wall", wall=top, flow="x", gradient="z")
long_run = block_average(series["mu_macro"])
print(f"solid fraction between the planes: {prof.solid_fraction.mean():.3f} (5 frames), "
      f"{block_average(series['solid_fraction']).mean:.3f} (time series); paper ~0.7")
print(f"shear band (|v_x| < 0.9 V): z/H = {z[band].min():.2f} to {z[band].max():.2f}, "
      f"{band.sum() * (prof.edges[1] - prof.edges[0]):.1f} d thick; "
      f"T = {prof.temperature[band].max():.2f} V^2 at most in it, "
      f"{np.median(prof.temperature[~band]):.1e} in the blocks")
print(f"macroscopic friction on the top plane: {wall_friction.mean:.3f} +- {wall_friction.mean_err:.3f} "
      f"(5 frames), {float(long_run.mean):.3f} +- {float(long_run.error):.3f} "
      f"({long_run.n_samples} rows of the time series); paper ~0.2")
