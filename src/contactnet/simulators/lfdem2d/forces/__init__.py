"""Pair interactions of the 2D LF-DEM engine (public, documented wrappers
in :mod:`.lubrication`, :mod:`.contact`, :mod:`.repulsion`; numba kernels in
:mod:`._kernels`)."""
