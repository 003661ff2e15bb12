"""Byte-level numba kernels for LAMMPS text dumps (used by :mod:`contactnet.io.lammps`).

The reader hands these kernels a ``uint8`` buffer holding whole lines of the
file and preallocated output arrays; they parse numbers in place, never
allocate, and report problems through a status code plus the row, column and
byte offset where parsing stopped, so that the Python wrapper can raise a
:class:`contactnet.errors.FormatError` naming the file and line.

Float parsing is exact (correctly rounded, bit-identical to Python's
``float()``) on Clinger's fast path: at most 18 digits whose integer value
``m`` satisfies ``m <= 2**53`` and a decimal exponent ``e`` with ``10**|e|``
exactly representable (``|e| <= 22``, extended for small ``m``).

The buffer must hold a byte that is not a digit (LAMMPS's newline, or a NUL
sentinel written by the reader) at ``buf[limit]`` or earlier: digit loops
scan without bounds tests.  LAMMPS's default ``%g`` output and ``%.15g`` always qualify.  Any
other token is parsed approximately and its position recorded in ``slow``
so that the wrapper re-parses it with ``float()``: the result is exact in
every case.
"""

from __future__ import annotations

import numpy as np

from .._numba import njit

# status codes returned by parse_rows
OK = 0                # all requested rows parsed
NEED_MORE = 1         # reached the end of the buffered lines; refill and call again
SLOW_FULL = 2         # the slow-token table is full; fix them and call again
BAD_TOKEN = 3         # a field is not a number
TOO_FEW = 4           # a row ends before n_cols fields
TOO_MANY = 5          # a row has more than n_cols fields
NOT_INTEGER = 6       # a field of an integer column is not an integer
TRUNCATED = 7         # the data ends inside a row (no final newline)

# column kinds
KIND_FLOAT = 0
KIND_INT = 1
KIND_SKIP = 2          # a number that is checked but not stored
KIND_TEXT = 3          # any token (e.g. LAMMPS's 'element' names), skipped unchecked

_TWO53 = 9007199254740992
_POW10 = np.array([10.0 ** k for k in range(23)], dtype=np.float64)
_IPOW10 = np.array([10 ** k for k in range(19)], dtype=np.int64)


@njit
def find_newline(buf, pos, limit):
    """Index of the first ``\\n`` in ``buf[pos:limit]``, or -1."""
    for k in range(pos, limit):
        if buf[k] == 10:
            return k
    return -1


@njit
def last_newline(buf, lo, hi):
    """Index of the last ``\\n`` in ``buf[lo:hi]``, or -1."""
    k = hi - 1
    while k >= lo:
        if buf[k] == 10:
            return k
        k -= 1
    return -1


@njit
def skip_lines(buf, pos, limit, n):
    """Advance over up to ``n`` whole lines; returns (new position, lines skipped)."""
    count = 0
    k = pos
    while count < n and k < limit:
        if buf[k] == 10:
            count += 1
        k += 1
    if count < n:
        return limit, count
    return k, count


@njit(inline="always")
def _is_space(c):
    return c == 32 or c == 9 or c == 13


@njit(inline="always")
def _is_end(c):
    return c == 32 or c == 9 or c == 13 or c == 10


@njit(inline="always")
def _match_word(buf, pos, limit, word):
    """Case-insensitive match of the ASCII letters ``word`` at ``pos``."""
    n = word.shape[0]
    if pos + n > limit:
        return False
    for k in range(n):
        c = buf[pos + k]
        if c >= 65 and c <= 90:
            c += 32
        if c != word[k]:
            return False
    return True


@njit(inline="always")
def _digit_run(buf, pos, m):
    """Append the decimal digits at ``buf[pos]`` onwards to ``m``; returns ``(m, position of the first non-digit)``.

    No bounds test: the buffer holds a non-digit at ``limit`` (module
    notes).  ``m`` may wrap past 18 digits; the caller then re-parses.
    """
    while True:
        d = np.int64(buf[pos]) - 48
        if d < 0 or d > 9:
            return m, pos
        m = m * 10 + d
        pos += 1


_NAN = np.frombuffer(b"nan", dtype=np.uint8).copy()
_INF = np.frombuffer(b"inf", dtype=np.uint8).copy()
_INFINITY = np.frombuffer(b"infinity", dtype=np.uint8).copy()


@njit(inline="always")
def parse_float(buf, pos, limit, pow10, nan_word, inf_word, infinity_word):
    """Parse one decimal float at ``buf[pos]``.

    Returns ``(value, new_pos, flag)`` with flag 0 exact, 1 approximate (the
    caller re-parses the token exactly), -1 not a number.
    """
    start = pos
    neg = False
    if pos < limit and (buf[pos] == 45 or buf[pos] == 43):
        neg = buf[pos] == 45
        pos += 1
    if pos < limit and (buf[pos] == 110 or buf[pos] == 78 or buf[pos] == 105 or buf[pos] == 73):
        if _match_word(buf, pos, limit, nan_word):
            pos += 3
            # LAMMPS/glibc may print "nan" or "-nan"; C99 also allows "nan(...)"
            if pos < limit and buf[pos] == 40:
                while pos < limit and buf[pos] != 41 and not _is_end(buf[pos]):
                    pos += 1
                if pos < limit and buf[pos] == 41:
                    pos += 1
            if pos < limit and not _is_end(buf[pos]):
                return 0.0, start, -1
            return np.nan, pos, 0
        if _match_word(buf, pos, limit, infinity_word):
            pos += 8
        elif _match_word(buf, pos, limit, inf_word):
            pos += 3
        else:
            return 0.0, start, -1
        if pos < limit and not _is_end(buf[pos]):
            return 0.0, start, -1
        return (-np.inf if neg else np.inf), pos, 0
    # Digit runs end at a non-digit; the buffer always holds a newline or a
    # NUL sentinel at ``limit``, so the inner loops need no bounds test.
    digits_start = pos
    m, pos = _digit_run(buf, pos, np.int64(0))
    n_int = pos - digits_start
    n_frac = 0
    if pos < limit and buf[pos] == 46:
        pos += 1
        frac_start = pos
        m, pos = _digit_run(buf, pos, m)
        n_frac = pos - frac_start
    if n_int + n_frac == 0 or pos > limit:
        return 0.0, start, -1
    exp10 = -n_frac
    if pos < limit and (buf[pos] == 101 or buf[pos] == 69):
        pos += 1
        eneg = False
        if pos < limit and (buf[pos] == 45 or buf[pos] == 43):
            eneg = buf[pos] == 45
            pos += 1
        e = np.int64(0)
        e_start = pos
        while True:
            d = np.int64(buf[pos]) - 48
            if d < 0 or d > 9:
                break
            if e < 100000:
                e = e * 10 + d
            pos += 1
        if pos == e_start or pos > limit:
            return 0.0, start, -1
        exp10 += -e if eneg else e
    if pos < limit and not _is_end(buf[pos]):
        return 0.0, start, -1
    # more than 18 digits (leading zeros included) may have overflowed m: exact re-parse by the caller
    inexact = n_int + n_frac > 18
    if inexact:
        return 0.0, pos, 1
    if m == 0:
        return (-0.0 if neg else 0.0), pos, 0
    value = 0.0
    flag = 1
    if not inexact and m <= _TWO53:
        if exp10 == 0:
            value = float(m)
            flag = 0
        elif 0 < exp10 <= 22:
            value = float(m) * pow10[exp10]
            flag = 0
        elif -22 <= exp10 < 0:
            value = float(m) / pow10[-exp10]
            flag = 0
        elif 22 < exp10 <= 22 + 15:
            # Clinger's extension: m * 10^(e-22) may still be an exact integer
            mm = float(m) * pow10[exp10 - 22]
            if mm <= 9007199254740992.0:
                value = mm * pow10[22]
                flag = 0
    if flag == 1:
        value = float(m) * 10.0 ** exp10 if -300 < exp10 < 300 else 0.0
    if neg:
        value = -value
    return value, pos, flag


@njit(inline="always")
def parse_int(buf, pos, limit):
    """Parse one decimal integer; returns ``(value, new_pos, ok)``."""
    start = pos
    neg = False
    if pos < limit and (buf[pos] == 45 or buf[pos] == 43):
        neg = buf[pos] == 45
        pos += 1
    v = np.int64(0)
    nd = 0
    while pos < limit:
        c = buf[pos]
        if c < 48 or c > 57:
            break
        v = v * 10 + (c - 48)
        nd += 1
        pos += 1
    if nd == 0 or nd > 18 or (pos < limit and not _is_end(buf[pos])):
        return np.int64(0), start, False
    return (-v if neg else v), pos, True


@njit
def parse_rows(buf, pos, limit, eof, row0, n_rows, kind, offset, stride, fout, iout, slow, n_slow):
    """Parse rows ``row0 .. n_rows-1`` of a table with ``len(kind)`` columns.

    Parameters
    ----------
    buf : uint8 array
        Buffered file bytes; ``buf[pos:limit]`` holds whole lines unless
        ``eof`` (then the last line may lack its newline).
    kind, offset, stride : int64 arrays, shape (n_cols,)
        Per column: KIND_FLOAT / KIND_INT / KIND_SKIP, and where row ``r``
        goes: ``fout[offset + r * stride]`` (float) or ``iout[...]`` (int).
    fout : float64 array, iout : int64 array
        Flat outputs.
    slow : int64 array, shape (capacity, 3)
        Receives ``(byte start, byte length, fout index)`` of tokens parsed
        approximately; ``n_slow`` entries are already used.

    Returns
    -------
    status, pos, row, col, n_slow : int
        ``row`` is the next row to parse (or the failing row), ``col`` the
        failing column, ``pos`` the byte offset reached (or of the failing
        field).
    """
    n_cols = kind.shape[0]
    capacity = slow.shape[0]
    r = row0
    while r < n_rows:
        if pos >= limit:
            if eof:
                return TRUNCATED, pos, r, 0, n_slow
            return NEED_MORE, pos, r, 0, n_slow
        if n_slow + n_cols > capacity:
            return SLOW_FULL, pos, r, 0, n_slow
        row_start = pos
        for c in range(n_cols):
            while pos < limit and _is_space(buf[pos]):
                pos += 1
            if pos >= limit:
                if eof:
                    return TRUNCATED, row_start, r, c, n_slow
                return TOO_FEW, row_start, r, c, n_slow
            if buf[pos] == 10:
                return TOO_FEW, pos, r, c, n_slow
            k = kind[c]
            if k == KIND_TEXT:
                while pos < limit and not _is_end(buf[pos]):
                    pos += 1
                continue
            if k == KIND_INT:
                v, newpos, ok = parse_int(buf, pos, limit)
                if not ok:
                    return NOT_INTEGER, pos, r, c, n_slow
                iout[offset[c] + r * stride[c]] = v
            else:
                x, newpos, flag = parse_float(buf, pos, limit, _POW10, _NAN, _INF, _INFINITY)
                if flag < 0:
                    return BAD_TOKEN, pos, r, c, n_slow
                if k == KIND_FLOAT:
                    idx = offset[c] + r * stride[c]
                    fout[idx] = x
                    if flag == 1:
                        slow[n_slow, 0] = pos
                        slow[n_slow, 1] = newpos - pos
                        slow[n_slow, 2] = idx
                        n_slow += 1
            pos = newpos
        while pos < limit and _is_space(buf[pos]):
            pos += 1
        if pos >= limit:
            # LAMMPS ends every line with a newline: a missing one means the
            # last field may have been cut short.
            return TRUNCATED, row_start, r, n_cols - 1, n_slow
        if buf[pos] != 10:
            return TOO_MANY, pos, r, n_cols, n_slow
        pos += 1
        r += 1
    return OK, pos, r, 0, n_slow
