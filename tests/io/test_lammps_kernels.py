"""The byte-level LAMMPS row parser against plain Python (tests/naive.py) on random inputs."""

import math
import struct

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import naive
from contactnet.io import _lammps_kernels as K
from contactnet.io._lammps_source import ByteSource


def _bits(x):
    return struct.pack("<d", x)


def _kernel_float(text):
    buf = np.frombuffer(text.encode() + b" ", dtype=np.uint8)
    return K.parse_float(buf, 0, buf.shape[0], K._POW10, K._NAN, K._INF, K._INFINITY)


FORMATS = ["%g", "%.15g", "%.17g", "%.6e", "%.16e", "%r", "%.3f", "%.0f", "%e"]


@settings(max_examples=300)
@given(x=st.floats(allow_nan=False, allow_infinity=False), fmt=st.sampled_from(FORMATS))
def test_parse_float_exact_or_flagged(x, fmt):
    text = repr(x) if fmt == "%r" else fmt % x
    value, end, flag = _kernel_float(text)
    assert end == len(text)
    assert flag in (0, 1)
    if flag == 0:
        assert _bits(value) == _bits(float(text))      # the fast path is correctly rounded
    # flag 1: the caller re-parses the token with float() (checked end to end in test_parse_rows_matches_naive)


@pytest.mark.parametrize("text", ["%g" % v for v in (0.1, -2.5e-7, 1e22, 123456, 9.99999e-5, 3.14159)]
                         + ["1e23", "4.35e+20", "0.000", "-0", "1.", ".5", "+7", "12345678901234567"])
def test_parse_float_known(text):
    value, end, flag = _kernel_float(text)
    assert end == len(text)
    if flag == 0:
        assert _bits(value) == _bits(float(text))
    assert math.isclose(value, float(text), rel_tol=1e-15, abs_tol=0.0) or value == float(text)


@pytest.mark.parametrize("text,expected", [("nan", math.nan), ("-nan", math.nan), ("NaN", math.nan),
                                           ("inf", math.inf), ("-inf", -math.inf), ("Infinity", math.inf)])
def test_parse_float_special(text, expected):
    value, end, flag = _kernel_float(text)
    assert flag == 0 and end == len(text)
    assert (math.isnan(value) and math.isnan(expected)) or value == expected


@pytest.mark.parametrize("text", ["", "-", "e5", "1e", "1e+", "1.2.3", "0x1", "1,0", "nanx", "infinit", "--1", "."])
def test_parse_float_rejects(text):
    assert _kernel_float(text)[2] == -1


@given(v=st.integers(min_value=-(10 ** 18) + 1, max_value=10 ** 18 - 1))
def test_parse_int(v):
    buf = np.frombuffer(str(v).encode() + b"\n", dtype=np.uint8)
    value, end, ok = K.parse_int(buf, 0, buf.shape[0])
    assert ok and value == v and end == len(str(v))


def _table_text(rng, n_rows, n_cols, int_cols, fmt, crlf):
    lines = []
    for _ in range(n_rows):
        fields = []
        for c in range(n_cols):
            if c in int_cols:
                fields.append(str(int(rng.integers(-10 ** 12, 10 ** 12))))
            else:
                x = float(rng.standard_normal() * 10.0 ** rng.integers(-30, 30))
                fields.append(fmt % x)
        sep = " " if rng.random() < 0.7 else "\t "
        lines.append(" " * int(rng.integers(0, 2)) + sep.join(fields) + " " * int(rng.integers(0, 3)))
    end = "\r\n" if crlf else "\n"
    return end.join(lines) + end


@settings(max_examples=25)
@given(seed=st.integers(0, 2 ** 32 - 1), n_rows=st.integers(0, 60), n_cols=st.integers(1, 9),
       fmt=st.sampled_from(["%g", "%.15g", "%.17g", "%.16e", "%.3f", "%.25g"]), crlf=st.booleans(),
       block=st.sampled_from([7, 64, 1 << 16]))
def test_parse_rows_matches_naive(tmp_path_factory, seed, n_rows, n_cols, fmt, crlf, block):
    rng = np.random.default_rng(seed)
    int_cols = {c for c in range(n_cols) if rng.random() < 0.3}
    text = _table_text(rng, n_rows, n_cols, int_cols, fmt, crlf)
    path = tmp_path_factory.mktemp("rows") / "t.txt"
    path.write_text(text)
    expected = naive.lammps_table(text, n_rows, int_cols)
    kind = np.array([K.KIND_INT if c in int_cols else K.KIND_FLOAT for c in range(n_cols)], dtype=np.int64)
    # column-major flat outputs: column c of row r at c * n_rows + r
    offset = np.arange(n_cols, dtype=np.int64) * n_rows
    stride = np.ones(n_cols, dtype=np.int64)
    fout = np.zeros(n_cols * n_rows)
    iout = np.zeros(n_cols * n_rows, dtype=np.int64)
    src = ByteSource(path, block_size=block)
    status, row, col, _ = src.parse_rows(n_rows, kind, offset, stride, fout, iout)
    src.close()
    assert status == K.OK and row == n_rows
    assert src.line == n_rows + 1
    for r in range(n_rows):
        for c in range(n_cols):
            got = iout[c * n_rows + r] if c in int_cols else fout[c * n_rows + r]
            if c in int_cols:
                assert got == expected[r][c]
            else:
                assert _bits(got) == _bits(expected[r][c]), (r, c, got, expected[r][c])


@pytest.mark.parametrize("text,status,row,col", [
    ("1 2 3\n4 5\n", K.TOO_FEW, 1, 2),
    ("1 2 3\n4 5 6 7\n", K.TOO_MANY, 1, 3),
    ("1 2 3\n4 x 6\n", K.BAD_TOKEN, 1, 1),
    ("1 2 3\n4 5 6", K.TRUNCATED, 1, 2),
    ("1 2.5 3\n", K.NOT_INTEGER, 0, 1),
])
def test_parse_rows_errors(tmp_path, text, status, row, col):
    path = tmp_path / "e.txt"
    path.write_text(text)
    kind = np.array([K.KIND_FLOAT, K.KIND_INT if status == K.NOT_INTEGER else K.KIND_FLOAT, K.KIND_FLOAT])
    src = ByteSource(path)
    got = src.parse_rows(2, kind.astype(np.int64), np.array([0, 2, 4]), np.ones(3, np.int64), np.zeros(6),
                         np.zeros(6, np.int64))
    assert got[:3] == (status, row, col)
    if status != K.TRUNCATED:
        assert src.line == row + 1


def test_skip_and_find_lines():
    buf = np.frombuffer(b"a\nbb\n\nccc\nd", dtype=np.uint8)
    assert K.find_newline(buf, 0, buf.shape[0]) == 1
    assert K.last_newline(buf, 0, buf.shape[0]) == 9
    assert K.skip_lines(buf, 0, buf.shape[0], 3) == (6, 3)
    assert K.skip_lines(buf, 0, buf.shape[0], 10) == (buf.shape[0], 4)
    assert K.find_newline(buf, 10, buf.shape[0]) == -1
