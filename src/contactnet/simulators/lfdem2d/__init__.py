"""A minimal 2D LF-DEM engine: sheared dense non-Brownian suspensions.

A monolayer of spheres in the flow-gradient plane, inertialess: on every
particle the hydrodynamic (Stokes drag + pairwise lubrication), repulsive
(critical load or electrostatic double layer) and Cundall–Strack contact
forces and torques balance at every step (SPEC.md section 6; seed 002
section II A; seed 001 section III).  Rate- or stress-controlled simple
shear with Lees–Edwards boundaries; output to a
:class:`contactnet.io.SnapshotStore` with checkpoint and restart.

Model (what the engine solves, and the choices made)
----------------------------------------------------
Units: ``a_s = 1``, force ``F* = 1`` (``F_CL`` or ``F_0``), Stokes drag
``6 pi eta_0 a = a`` (so lengths/forces/times are LF-DEM's), stress in
``sigma_0 = F*/(6 pi a_s^2)``, rate in ``rate_0 = sigma_0/eta_0``.

* Hydrodynamics: Stokes drag ``6 pi eta a (U - U_inf)`` and rotational drag
  ``8 pi eta a^3 (omega + rate/2)`` per particle, plus, for every pair with
  reduced gap ``h < 0.5``, the leading-order Jeffrey–Onishi resistances
  (squeeze ``X^A ~ 1/(h + delta)``; shear, spin coupling and torques
  ``Y^A, Y^B, Y^C ~ log(1/(h + delta))``; contact pairs use ``h = 0``).
  The pair resistance acts on the actual relative motion of the pair (it
  annihilates rigid translations and rotations), which at this order is
  the same as LF-DEM's ``-R_FU (U - U_inf) + R_FE : E`` split.
* Contacts (``h < 0``): normal spring ``kn abar^2 (-h)`` with a normal
  dashpot ``contact_relaxation * kn * abar`` (in the resistance matrix,
  reported as part of the contact normal force), tangential spring
  ``kt abar xi``, stretch ``xi`` advanced with the relative tangential
  velocity of the contact points and rotated into the tangent plane every
  step, Coulomb cap ``|F_t| <= mu (F_n - F_CL)`` (critical load; friction
  only while ``F_n > F_CL``, else state 3) or ``mu F_n``.
* Force balance: ``(R_Stokes + R_lub) q = rate r_aff + F_C + F_R`` for the
  non-affine velocities, one sparse factorisation and three right-hand
  sides per step (shear-driven, contact-driven, repulsion-driven).  The
  factorisation is a supernodal multifrontal Cholesky on a METIS
  nested-dissection order (:mod:`.cholesky`; LF-DEM uses CHOLMOD), the
  order and supernode tree reused from step to step, so the cost per step
  stays close to linear in N up to ~10^4 (SciPy's SuperLU remains
  available, ``SimulationConfig(solver="superlu")``); stress
  control picks ``rate = (sigma - sigma_C - sigma_R) / (1 + 2.5 phi +
  eta_H)`` (seed 002 eq 10), exactly, every step; a negative rate is shear
  jamming (event, never an error).
* Stress: ``sigma = (1/V) sum r_ij (x) F_ij`` (tension positive, SPEC.md
  section 4) over lubrication, contact and repulsive pair forces, with
  ``V = area x 2 a_s`` (the monolayer depth) for 3D-like units, plus the
  single-particle term ``(1 + 2.5 phi) eta_0 rate`` added as LF-DEM does.
  So a dilute suspension gives ``eta_r = 1 + 2.5 phi`` plus a small
  positive pair term: isolated spheres follow the flow (``omega = -rate/2``)
  and carry no stress of their own beyond this term (tested at phi = 0.05).
  The split by kind follows LF-DEM: "hydrodynamic" is the lubrication
  driven by the shear, "contact" and "repulsive" include the lubrication
  their own forces drive.
* Time step: ``dt = max_displacement / v_max`` with ``v_max`` the largest
  non-affine particle speed or contact sliding speed, at least
  ``|rate| a_s`` (LF-DEM's rule), bounded by the contact-spring
  stability limit and shortened to land exactly on output strains;
  forward Euler for positions and stretches.

Examples
--------
>>> from contactnet.simulators.lfdem2d import SimulationConfig, Simulation
>>> cfg = SimulationConfig(n_particles=100, phi=0.76, stress=10.0)   # doctest: +SKIP
>>> Simulation(cfg).run(2.0, store="run.h5")                          # doctest: +SKIP
"""

from .checkpoint import checkpoint_path
from .config import REPULSIONS, SimulationConfig
from .initial import InitialState, initial_state, species_counts
from .integrator import MONOLAYER_DEPTH, Engine, EngineState, StepData
from .output import TIMESERIES_COLUMNS
from .simulation import EVENT_CODES, RunResult, Simulation

__all__ = ["SimulationConfig", "Simulation", "RunResult", "InitialState", "initial_state", "species_counts",
           "Engine", "EngineState", "StepData", "REPULSIONS", "EVENT_CODES", "TIMESERIES_COLUMNS",
           "MONOLAYER_DEPTH", "checkpoint_path"]
