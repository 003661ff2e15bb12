"""A minimal 2D LF-DEM engine: sheared dense non-Brownian suspensions.

A monolayer of spheres in the flow-gradient plane, inertialess: on every
particle the hydrodynamic (Stokes drag + pairwise lubrication), repulsive
(critical load or electrostatic double layer) and Cundall–Strack contact
forces and torques balance at every step (SPEC.md section 6; seed 002
section II A; seed 001 section III).  Rate- or stress-controlled simple
shear with Lees–Edwards boundaries; output to a
:class:`contactnet.io.SnapshotStore` with checkpoint and restart.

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
