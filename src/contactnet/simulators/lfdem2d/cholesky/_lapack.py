"""LAPACK/BLAS routines callable from numba kernels (and cacheable).

numba's own ``np.linalg`` covers ``potrf`` and ``gemm`` but not the
triangular solve or the symmetric rank-k update a supernodal Cholesky
needs.  The routines are SciPy's ``scipy.linalg.cython_lapack`` /
``cython_blas`` functions; their addresses are looked up in Python
(:func:`addresses`) and handed to the kernels as integers, so that the
compiled kernels stay cacheable (a ctypes function pointer baked into a
kernel would not be).  Every argument is a pointer (Fortran calling
convention): a kernel passes ``array.ctypes.data``.  Arrays are C-ordered
in the kernels, i.e. the transpose of what LAPACK sees.  With
``NUMBA_DISABLE_JIT=1`` the same calls go through ctypes instead.
"""

from __future__ import annotations

import ctypes

import numpy as np
from llvmlite import ir
from numba import types
from numba.core import config as _numba_config
from numba.extending import get_cython_function_address, intrinsic

__all__ = ["addresses", "call5", "call10", "call11", "call13"]

_ROUTINES = (("cython_lapack", "dpotrf"), ("cython_blas", "dtrsm"), ("cython_blas", "dsyrk"),
             ("cython_blas", "dgemm"))

#: index of each routine in :func:`addresses`
POTRF, TRSM, SYRK, GEMM = range(4)


def addresses() -> np.ndarray:
    """Addresses of dpotrf, dtrsm, dsyrk and dgemm as an int64 array."""
    return np.array([get_cython_function_address("scipy.linalg." + mod, name) for mod, name in _ROUTINES],
                    dtype=np.int64)


def _codegen(n_args):
    def codegen(context, builder, signature, args):
        ptr = ir.IntType(8).as_pointer()
        fnty = ir.FunctionType(ir.VoidType(), [ptr] * n_args)
        fn = builder.inttoptr(args[0], fnty.as_pointer())
        builder.call(fn, [builder.inttoptr(a, ptr) for a in args[1:]])
        return context.get_dummy_value()
    return codegen


def _check(args):
    for a in args:
        if not isinstance(a, types.Integer):
            raise TypeError("LAPACK/BLAS calls take integer addresses (array.ctypes.data)")


@intrinsic
def call5(typingctx, fn, a1, a2, a3, a4, a5):
    """``fn(a1, ..., a5)`` for a void routine taking 5 pointers (dpotrf)."""
    args = (fn, a1, a2, a3, a4, a5)
    _check(args)
    return types.void(*args), _codegen(5)


@intrinsic
def call10(typingctx, fn, a1, a2, a3, a4, a5, a6, a7, a8, a9, a10):
    """``fn(a1, ..., a10)`` for a void routine taking 10 pointers (dsyrk)."""
    args = (fn, a1, a2, a3, a4, a5, a6, a7, a8, a9, a10)
    _check(args)
    return types.void(*args), _codegen(10)


@intrinsic
def call11(typingctx, fn, a1, a2, a3, a4, a5, a6, a7, a8, a9, a10, a11):
    """``fn(a1, ..., a11)`` for a void routine taking 11 pointers (dtrsm)."""
    args = (fn, a1, a2, a3, a4, a5, a6, a7, a8, a9, a10, a11)
    _check(args)
    return types.void(*args), _codegen(11)


@intrinsic
def call13(typingctx, fn, a1, a2, a3, a4, a5, a6, a7, a8, a9, a10, a11, a12, a13):
    """``fn(a1, ..., a13)`` for a void routine taking 13 pointers (dgemm)."""
    args = (fn, a1, a2, a3, a4, a5, a6, a7, a8, a9, a10, a11, a12, a13)
    _check(args)
    return types.void(*args), _codegen(13)


def _ctypes_caller(n_args):
    """Plain-Python stand-in for the intrinsics (``NUMBA_DISABLE_JIT=1``)."""
    def call(fn, *args):
        if len(args) != n_args:
            raise TypeError(f"expected {n_args} pointer arguments, got {len(args)}")
        proto = ctypes.CFUNCTYPE(None, *([ctypes.c_void_p] * n_args))
        proto(int(fn))(*[ctypes.c_void_p(int(a)) for a in args])
    return call


if _numba_config.DISABLE_JIT:   # pragma: no cover - exercised by the NUMBA_DISABLE_JIT test run
    call5, call10, call11, call13 = (_ctypes_caller(k) for k in (5, 10, 11, 13))
