"""All coercion and checking of array inputs goes through this module.

Public functions call these helpers once, at the boundary, and hand plain
C-contiguous ``float64`` / ``int64`` arrays to the numba kernels.  Each helper
raises :class:`contactnet.errors.ValidationError` with a message naming the
array, the first offending index and what was expected.  Arrays that already
have the right dtype and layout are returned without a copy.
"""

from __future__ import annotations

import numpy as np

from .errors import ValidationError

__all__ = [
    "as_float_array",
    "as_index_array",
    "as_bool_array",
    "check_length",
    "check_scalar",
    "as_edges",
]


def _shape_str(shape) -> str:
    return "(" + ", ".join("any" if s is None else str(s) for s in shape) + ("," if len(shape) == 1 else "") + ")"


def _check_shape(arr: np.ndarray, name: str, shape) -> None:
    if shape is None:
        return
    if arr.ndim != len(shape) or any(s is not None and s != a for s, a in zip(shape, arr.shape)):
        raise ValidationError(
            f"array '{name}' has shape {arr.shape}; expected {_shape_str(shape)}", name=name
        )


def _first_index(mask: np.ndarray):
    idx = np.argwhere(mask)[0]
    return int(idx[0]) if idx.size == 1 else tuple(int(v) for v in idx)


def as_float_array(x, name: str, shape=None, *, finite: bool = True, nonnegative: bool = False,
                   positive: bool = False, copy: bool = False) -> np.ndarray:
    """Coerce ``x`` to a C-contiguous float64 array and check it.

    Parameters
    ----------
    x : array_like
        Input.
    name : str
        Name used in error messages.
    shape : tuple of int or None, optional
        Expected shape; ``None`` entries match any length.
    finite : bool
        Reject NaN and infinity.
    nonnegative, positive : bool
        Reject negative (or non-positive) entries.
    copy : bool
        Always return a fresh array.

    Returns
    -------
    numpy.ndarray
        float64, C-contiguous; ``x`` itself when no conversion was needed.

    Raises
    ------
    ValidationError
        Wrong shape, non-numeric content, NaN/inf, or out-of-range values; the
        message names ``name`` and the first offending index.
    """
    try:
        arr = np.asarray(x)
        if arr.dtype.kind not in "biuf":
            raise TypeError(arr.dtype)
        arr = np.ascontiguousarray(arr, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise ValidationError(f"array '{name}' must be numeric (got {exc})", name=name) from None
    if copy and arr is x:
        arr = arr.copy()
    _check_shape(arr, name, shape)
    if finite and arr.size:
        bad = ~np.isfinite(arr)
        if bad.any():
            i = _first_index(bad)
            raise ValidationError(
                f"array '{name}' has a non-finite value {arr[i]} at index {i}; all entries must be finite",
                name=name, index=i)
    if positive and arr.size:
        bad = ~(arr > 0)
        if bad.any():
            i = _first_index(bad)
            raise ValidationError(f"array '{name}' has value {arr[i]} at index {i}; expected > 0",
                                  name=name, index=i)
    elif nonnegative and arr.size:
        bad = arr < 0
        if bad.any():
            i = _first_index(bad)
            raise ValidationError(f"array '{name}' has value {arr[i]} at index {i}; expected >= 0",
                                  name=name, index=i)
    return arr


def as_index_array(x, name: str, n_max: int | None = None, shape=(None,), *, copy: bool = False) -> np.ndarray:
    """Coerce ``x`` to a C-contiguous int64 index array with ``0 <= x < n_max``.

    Parameters
    ----------
    x : array_like of int
        Indices; floats are accepted only when they hold integers.
    name : str
        Name used in error messages.
    n_max : int, optional
        Exclusive upper bound (the number of particles).
    shape : tuple, optional
        Expected shape, default one-dimensional.

    Returns
    -------
    numpy.ndarray
        int64, C-contiguous.

    Raises
    ------
    ValidationError
        Non-integer values, wrong shape, or an index outside ``[0, n_max)``.
    """
    arr = np.asarray(x)
    if arr.size == 0 and arr.dtype.kind not in "iu":
        arr = arr.astype(np.int64)
    if arr.dtype.kind == "f":
        if not np.all(np.isfinite(arr)) or np.any(arr != np.round(arr)):
            bad = ~np.isfinite(arr) | (arr != np.round(arr))
            i = _first_index(bad)
            raise ValidationError(f"array '{name}' must hold integers; index {i} is {arr[i]}", name=name, index=i)
    elif arr.dtype.kind not in "biu":
        raise ValidationError(f"array '{name}' must hold integers (got dtype {arr.dtype})", name=name)
    arr = np.ascontiguousarray(arr, dtype=np.int64)
    if copy and arr is x:
        arr = arr.copy()
    _check_shape(arr, name, shape)
    if arr.size:
        bad = arr < 0
        if n_max is not None:
            bad |= arr >= n_max
        if bad.any():
            i = _first_index(bad)
            hi = "" if n_max is None else f" < {n_max}"
            raise ValidationError(
                f"array '{name}' has index {arr[i]} at position {i}; expected 0 <= index{hi}",
                name=name, index=i)
    return arr


def as_bool_array(x, name: str, shape=None) -> np.ndarray:
    """Coerce ``x`` to a C-contiguous bool array of the given shape."""
    arr = np.asarray(x)
    if arr.dtype.kind not in "biu":
        raise ValidationError(f"array '{name}' must be boolean (got dtype {arr.dtype})", name=name)
    arr = np.ascontiguousarray(arr, dtype=bool)
    _check_shape(arr, name, shape)
    return arr


def check_length(name: str, arr: np.ndarray, n: int, what: str) -> None:
    """Raise unless ``len(arr) == n``; ``what`` says what ``n`` counts."""
    if len(arr) != n:
        raise ValidationError(f"array '{name}' has length {len(arr)}; expected {n} (one per {what})", name=name)


def check_scalar(value, name: str, *, positive: bool = False, nonnegative: bool = False,
                 allow_inf: bool = False) -> float:
    """Return ``value`` as a float after range checks."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValidationError(f"'{name}' must be a number (got {value!r})", name=name) from None
    if np.isnan(v) or (np.isinf(v) and not allow_inf):
        raise ValidationError(f"'{name}' must be finite (got {v})", name=name)
    if positive and not v > 0:
        raise ValidationError(f"'{name}' must be > 0 (got {v})", name=name)
    if nonnegative and v < 0:
        raise ValidationError(f"'{name}' must be >= 0 (got {v})", name=name)
    return v


def as_edges(n_nodes, i, j):
    """Validate a graph's node count and edge list (no loops).

    Parameters
    ----------
    n_nodes : int
        Number of nodes, >= 0.
    i, j : array_like of int, shape (E,)
        Edge endpoints, ``0 <= i, j < n_nodes``, ``i != j``.

    Returns
    -------
    n_nodes : int
    i, j : numpy.ndarray of int64, shape (E,)

    Raises
    ------
    ValidationError
        A non-integer or negative count, indices out of range, mismatched
        lengths, or an edge joining a node to itself (named by its index).
    """
    import operator

    try:
        n_nodes = operator.index(n_nodes)
    except TypeError:
        raise ValidationError(f"'n_nodes' must be an integer (got {n_nodes!r})", name="n_nodes") from None
    if n_nodes < 0:
        raise ValidationError(f"'n_nodes' must be >= 0 (got {n_nodes})", name="n_nodes")
    i = as_index_array(i, "i", n_nodes)
    j = as_index_array(j, "j", n_nodes)
    check_length("j", j, len(i), "entry of 'i'")
    loops = i == j
    if loops.any():
        e = int(np.argmax(loops))
        raise ValidationError(f"edge {e} joins node {i[e]} to itself (i == j); loops are not allowed",
                              name="i", index=e)
    return n_nodes, i, j
