"""Particle simulators that write contactnet snapshot stores.

``lfdem2d``: a minimal 2D lubricated-flow discrete-element (LF-DEM) engine
for sheared dense non-Brownian suspensions.
"""

from . import lfdem2d

__all__ = ["lfdem2d"]
