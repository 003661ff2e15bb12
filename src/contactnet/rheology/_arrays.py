"""Shape-preserving wrappers around :mod:`contactnet._validation` for the rheology models.

``as_float_array`` returns at least one dimension; the models broadcast like
numpy ufuncs, so scalars must stay scalars.
"""

from __future__ import annotations

import numpy as np

from .._validation import as_float_array


def as_float(x, name, **checks):
    """Validated float64 array with the shape of ``x`` (0-d for scalars)."""
    shape = np.shape(x)
    return as_float_array(x, name, **checks).reshape(shape)


def scalar_or_array(a):
    """Return numpy scalars for 0-d results, arrays otherwise."""
    a = np.asarray(a)
    return a[()] if a.ndim == 0 else a
