"""Low-level pieces of the snapshot store's crash safety.

Two things live here, both independent of h5py's object model:

* the commit record, a small fixed-size byte area written in two slots
  (ping-pong) with a generation number and a CRC32, so that a torn write of
  one slot leaves the other, older, commit readable;
* the HDF5 superblock (version 2/3) patch that lets a file whose writer was
  killed be opened again.  HDF5 >= 1.10 marks a file "open for write" in the
  superblock's consistency flags while a writer has it open and refuses to
  open it again until the flags are cleared (the ``h5clear`` tool).  We clear
  them either in a read-only overlay (nothing is written to the user's file)
  or, when rebuilding, never touch the original at all.

The superblock checksum is Bob Jenkins' lookup3 ``hashlittle`` with initial
value 0, which HDF5 uses for all its metadata checksums.
"""

from __future__ import annotations

import io
import json
import os
import struct
import zlib

import numpy as np

from ..errors import FormatError

__all__ = ["lookup3", "superblock_info", "PatchedSuperblockFile", "encode_commit", "decode_commit",
           "COMMIT_SLOT_BYTES"]

_SIGNATURE = b"\x89HDF\r\n\x1a\n"
_M = 0xFFFFFFFF

#: Bytes per commit slot (two slots are stored).
COMMIT_SLOT_BYTES = 16384


def _rot(x: int, k: int) -> int:
    return ((x << k) | (x >> (32 - k))) & _M


def lookup3(data: bytes, initval: int = 0) -> int:
    """Jenkins' lookup3 ``hashlittle`` of ``data`` (HDF5's metadata checksum)."""
    length = len(data)
    a = b = c = (0xDEADBEEF + length + initval) & _M
    k = 0
    while length > 12:
        a = (a + (data[k] | data[k + 1] << 8 | data[k + 2] << 16 | data[k + 3] << 24)) & _M
        b = (b + (data[k + 4] | data[k + 5] << 8 | data[k + 6] << 16 | data[k + 7] << 24)) & _M
        c = (c + (data[k + 8] | data[k + 9] << 8 | data[k + 10] << 16 | data[k + 11] << 24)) & _M
        a = (a - c) & _M; a ^= _rot(c, 4); c = (c + b) & _M   # noqa: E702
        b = (b - a) & _M; b ^= _rot(a, 6); a = (a + c) & _M   # noqa: E702
        c = (c - b) & _M; c ^= _rot(b, 8); b = (b + a) & _M   # noqa: E702
        a = (a - c) & _M; a ^= _rot(c, 16); c = (c + b) & _M  # noqa: E702
        b = (b - a) & _M; b ^= _rot(a, 19); a = (a + c) & _M  # noqa: E702
        c = (c - b) & _M; c ^= _rot(b, 4); b = (b + a) & _M   # noqa: E702
        length -= 12
        k += 12
    if length == 0:
        return c
    tail = data[k:] + b"\x00" * (12 - length)
    a = (a + int.from_bytes(tail[0:4], "little")) & _M
    b = (b + int.from_bytes(tail[4:8], "little")) & _M
    c = (c + int.from_bytes(tail[8:12], "little")) & _M
    c ^= b; c = (c - _rot(b, 14)) & _M   # noqa: E702
    a ^= c; a = (a - _rot(c, 11)) & _M   # noqa: E702
    b ^= a; b = (b - _rot(a, 25)) & _M   # noqa: E702
    c ^= b; c = (c - _rot(b, 16)) & _M   # noqa: E702
    a ^= c; a = (a - _rot(c, 4)) & _M    # noqa: E702
    b ^= a; b = (b - _rot(a, 14)) & _M   # noqa: E702
    c ^= b; c = (c - _rot(b, 24)) & _M   # noqa: E702
    return c


def superblock_info(head: bytes, path=None) -> dict:
    """Parse the start of an HDF5 file (superblock at offset 0).

    Returns a dict with ``version``, ``flags``, ``size`` (bytes of the
    superblock including its checksum), ``eof_offset`` (byte position of the
    end-of-file address field) and ``offset_size``.  Versions 0 and 1 carry
    no consistency flags (``flags`` is then 0).
    """
    if len(head) < 12 or head[:8] != _SIGNATURE:
        raise FormatError("not an HDF5 file (no HDF5 signature at offset 0)", path)
    version = head[8]
    if version < 2:
        return {"version": version, "flags": 0, "size": 0, "eof_offset": None, "offset_size": None}
    o = head[9]
    size = 12 + 4 * o + 4
    if len(head) < size:
        raise FormatError("HDF5 superblock is truncated", path)
    stored = int.from_bytes(head[size - 4:size], "little")
    if lookup3(head[:size - 4]) != stored:
        raise FormatError("HDF5 superblock checksum mismatch (the file is damaged)", path)
    return {"version": version, "flags": head[11], "size": size, "eof_offset": 12 + 2 * o, "offset_size": o}


def patched_superblock(head: bytes, file_size: int, path=None) -> bytes:
    """The superblock with consistency flags cleared and EOF >= ``file_size``."""
    info = superblock_info(head, path)
    if info["version"] < 2:
        return head[: info["size"]]
    size, o, pos = info["size"], info["offset_size"], info["eof_offset"]
    sb = bytearray(head[:size])
    sb[11] = 0
    eoa = int.from_bytes(sb[pos:pos + o], "little")
    sb[pos:pos + o] = max(eoa, file_size).to_bytes(o, "little")
    sb[size - 4:size] = lookup3(bytes(sb[:size - 4])).to_bytes(4, "little")
    return bytes(sb)


class PatchedSuperblockFile(io.RawIOBase):
    """A read-only file object presenting an HDF5 file with a clean superblock.

    The bytes on disk are never changed: reads of the superblock region are
    served from a patched copy (consistency flags cleared, end-of-file address
    raised to the physical size so that objects written after the last flush
    stay addressable), and the file reads as zeros up to the end-of-file
    address when it is shorter (HDF5 allocates whole pages and extends the
    file only when it closes it).  Pass it to ``h5py.File(obj, "r")``.
    """

    def __init__(self, path):
        super().__init__()
        self._f = open(path, "rb")
        head = self._f.read(4096)
        size = os.fstat(self._f.fileno()).st_size
        self._patch = patched_superblock(head, size, path)
        info = superblock_info(self._patch, path)
        eoa = size
        if info["eof_offset"] is not None:
            pos, o = info["eof_offset"], info["offset_size"]
            eoa = int.from_bytes(self._patch[pos:pos + o], "little")
        self._physical = size
        self._size = max(size, eoa)
        self._pos = 0

    def readable(self):
        return True

    def seekable(self):
        return True

    def seek(self, pos, whence=0):
        if whence == 0:
            self._pos = pos
        elif whence == 1:
            self._pos += pos
        else:
            self._pos = self._size + pos
        return self._pos

    def tell(self):
        return self._pos

    def readinto(self, b):
        mv = memoryview(b).cast("B")
        want = min(len(mv), max(0, self._size - self._pos))
        n = 0
        if self._pos < self._physical:
            self._f.seek(self._pos)
            n = self._f.readinto(mv[:min(want, self._physical - self._pos)]) or 0
        if n < want:
            mv[n:want] = bytes(want - n)
        if self._pos < len(self._patch):
            end = min(len(self._patch), self._pos + want)
            mv[: end - self._pos] = self._patch[self._pos:end]
        self._pos += want
        return want

    def close(self):
        if not self.closed:
            self._f.close()
        super().close()


# ----------------------------------------------------------------------
# commit record
def encode_commit(record: dict) -> np.ndarray:
    """Commit record -> uint8 slot: ``[len u32][crc32 u32][JSON bytes][zeros]``."""
    payload = json.dumps(record, sort_keys=True, separators=(",", ":")).encode()
    if len(payload) + 8 > COMMIT_SLOT_BYTES:
        raise ValueError(f"commit record of {len(payload)} bytes exceeds the {COMMIT_SLOT_BYTES - 8}-byte slot "
                         f"(too many tables?)")
    out = np.zeros(COMMIT_SLOT_BYTES, dtype=np.uint8)
    head = struct.pack("<II", len(payload), zlib.crc32(payload))
    out[:8] = np.frombuffer(head, dtype=np.uint8)
    out[8:8 + len(payload)] = np.frombuffer(payload, dtype=np.uint8)
    return out


def decode_commit(slot: np.ndarray) -> dict | None:
    """Inverse of :func:`encode_commit`; ``None`` for an empty or torn slot."""
    raw = np.asarray(slot, dtype=np.uint8).tobytes()
    n, crc = struct.unpack("<II", raw[:8])
    if n == 0 or n + 8 > len(raw):
        return None
    payload = raw[8:8 + n]
    if zlib.crc32(payload) != crc:
        return None
    try:
        return json.loads(payload)
    except ValueError:
        return None
