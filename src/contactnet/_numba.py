"""numba flags in one place.

Every kernel in contactnet is compiled with :func:`njit` from here, so caching,
``fastmath`` (off: results must be reproducible) and error models are set once.
Set ``NUMBA_DISABLE_JIT=1`` to run every kernel as plain Python (coverage,
debugging).
"""

from __future__ import annotations

import numba

__all__ = ["njit", "NJIT_OPTIONS"]

NJIT_OPTIONS = dict(cache=True, nogil=True, fastmath=False, error_model="numpy")


def njit(*args, **kwargs):
    """``numba.njit`` with contactnet's default options (overridable)."""
    options = dict(NJIT_OPTIONS)
    options.update(kwargs)
    if args and callable(args[0]) and len(args) == 1:
        return numba.njit(**options)(args[0])
    return numba.njit(*args, **options)
