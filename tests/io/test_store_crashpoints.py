"""SnapshotStore crash safety at every write: replay each prefix of a writer's I/O.

The writer's HDF5 files are opened through a recording file object (h5py's
file-object driver), so every write the HDF5 library issues is logged in
order, together with the store's file copies and renames (its
copy-on-write of schema changes).  A process killed at any moment leaves the file as "the writes before
the kill", possibly with the write in flight applied only up to a page
boundary (Linux may stop a multi-page write between pages when SIGKILL
arrives).  Each such state is rebuilt from the log and must open, hold every
frame whose ``append`` had returned, and match the expected frames bit for
bit.  This covers all kill points deterministically, complementing the
random SIGKILL test.
"""

import io
import os
import shutil
import warnings

import h5py
import numpy as np
import pytest

from contactnet.errors import TruncatedFileWarning
from contactnet.io import SnapshotStore

from test_store import assert_same_snapshot, random_snapshot

PAGE = 4096
#: Also check every write torn at a page boundary (Linux may stop a multi-page
#: write between pages when SIGKILL arrives).  The store allocates HDF5 file
#: space in 4 KiB pages, so no metadata entry straddles a page boundary.
TORN = True


class RecordingFile(io.RawIOBase):
    def __init__(self, path, log):
        super().__init__()
        self._f = open(path, "r+b")
        self.name = os.path.abspath(path)
        self.log = log

    def readable(self):
        return True

    def writable(self):
        return True

    def seekable(self):
        return True

    def seek(self, pos, whence=0):
        return self._f.seek(pos, whence)

    def tell(self):
        return self._f.tell()

    def readinto(self, b):
        return self._f.readinto(b)

    def write(self, b):
        data = bytes(b)
        self.log.append(("write", self.name, self._f.tell(), data))
        return self._f.write(data)

    def truncate(self, size=None):
        self.log.append(("truncate", self.name, size, None))
        return self._f.truncate(size)

    def flush(self):
        self._f.flush()

    def close(self):
        if not self.closed:
            self._f.close()
        super().close()


def expected_frames(scenario: str):
    rng = np.random.default_rng(11)
    if scenario == "small":
        frames = [random_snapshot(rng, 30, 2, optional=False), random_snapshot(rng, 60, 2, optional=False),
                  random_snapshot(rng, 40, 2, optional=False)]
        frames[1] = frames[1].replace(velocities=rng.normal(size=(60, 2)), time=1.5,
                                      stresslets={"contact": rng.normal(size=(60, 2, 2))})
    else:   # every optional field, 3D, a larger frame spanning several chunks
        frames = [random_snapshot(rng, 30, 3, optional=True), random_snapshot(rng, 150, 3, optional=True),
                  random_snapshot(rng, 40, 3, optional=True)]
    # a field that appears late
    frames[2] = frames[2].replace(properties={**frames[2].properties, "new": np.arange(40, dtype=np.int8)})
    return frames


def apply(images: dict, op):
    kind = op[0]
    if kind == "copy":
        images[op[2]] = bytearray(images[op[1]])
    elif kind == "replace":
        images[op[2]] = images.pop(op[1])
    elif kind == "truncate":          # HDF5 also "truncates" a file to a larger size
        image, size = images[op[1]], op[2]
        del image[size:]
        image.extend(b"\0" * (size - len(image)))
    else:
        _, name, off, data = op
        image = images[name]
        end = off + len(data)
        if len(image) < end:
            image.extend(b"\0" * (end - len(image)))
        image[off:end] = data


def torn(op):
    """The write cut at its first page boundary, or None when it fits in one page."""
    if op[0] != "write":
        return None
    _, name, off, data = op
    cut = (off // PAGE + 1) * PAGE - off
    if cut >= len(data):
        return None
    return ("write", name, off, data[:cut])


@pytest.mark.parametrize("scenario", ["small", "rich"])
def test_every_prefix_of_the_write_sequence_is_a_valid_store(tmp_path, monkeypatch, scenario):
    frames = expected_frames(scenario)
    path = str(tmp_path / "s.h5")
    with SnapshotStore(path, "w") as store:
        store.append(frames[0])
        store.append_row("timeseries", {"k": 0.0})
    base = bytearray(open(path, "rb").read())

    log = []
    real_file, real_copy, real_replace = h5py.File, shutil.copyfile, os.replace
    folder = os.path.abspath(str(tmp_path))

    def recording_file(name, mode="r", *args, **kwargs):
        if isinstance(name, str) and mode == "r+" and os.path.dirname(os.path.abspath(name)) == folder:
            return real_file(RecordingFile(name, log), mode, *args, **kwargs)
        return real_file(name, mode, *args, **kwargs)

    def recording_copy(src, dst, *args, **kwargs):
        log.append(("copy", os.path.abspath(src), os.path.abspath(dst)))
        return real_copy(src, dst, *args, **kwargs)

    def recording_replace(src, dst, *args, **kwargs):
        log.append(("replace", os.path.abspath(src), os.path.abspath(dst)))
        return real_replace(src, dst, *args, **kwargs)

    monkeypatch.setattr(h5py, "File", recording_file)
    monkeypatch.setattr(shutil, "copyfile", recording_copy)
    monkeypatch.setattr(os, "replace", recording_replace)
    done = []            # (writes issued when the operation returned, frames committed, rows committed)
    with SnapshotStore(path, "a", commit_interval=0.0) as store:
        for k in (1, 2):
            store.append(frames[k])                   # each introduces new datasets (copy-on-write)
            done.append((len(log), k + 1, k))
            store.append_row("timeseries", {"k": float(k)})
            done.append((len(log), k + 1, k + 1))
        store.metadata["note"] = "after frame 2"
        done.append((len(log), 3, 3))
        store.truncate(2, tables={"timeseries": 2})
        done.append((len(log), 2, 2))
        store.append(frames[2])
        done.append((len(log), 3, 2))
    monkeypatch.undo()
    assert len(log) > 50 and any(op[0] == "replace" for op in log)

    main = os.path.abspath(path)
    states = []
    images = {main: bytearray(base)}
    for m, op in enumerate(log):
        t = torn(op)
        if t is not None and t[1] == main and TORN:
            partial = {main: bytearray(images[main])}
            apply(partial, t)
            states.append((m, True, bytes(partial[main])))
        apply(images, op)
        states.append((m + 1, False, bytes(images[main])))
    assert bytes(images[main]) == open(path, "rb").read()     # the log replays to the real file

    probe = str(tmp_path / "probe.h5")
    checked = 0
    for m, is_torn, data in states:
        with open(probe, "wb") as fh:
            fh.write(data)
        open(probe + ".writing", "w").close()     # the dead writer's marker stays behind
        # the store shows the state after the last operation that returned, or after the one in flight
        finished = [(f, r) for n_writes, f, r in done if n_writes <= m]
        in_flight = [(f, r) for n_writes, f, r in done if n_writes > m][:1]
        before = finished[-1] if finished else (1, 1)
        allowed = {before} | set(in_flight)
        with SnapshotStore(probe, "r") as store:
            n = len(store)
            for k in range(n):
                assert_same_snapshot(frames[k], store[k])
            rows = store.table("timeseries")["k"]
            np.testing.assert_array_equal(rows, np.arange(len(rows)))
            assert (n, len(rows)) in allowed, (m, is_torn, n, len(rows), allowed)
        if checked % 60 == 0:           # a restarted writer rebuilds it and goes on
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", TruncatedFileWarning)
                with SnapshotStore(probe, "a") as store:
                    assert len(store) == n
                    store.append(frames[0])
            with SnapshotStore(probe, "r") as store:
                assert len(store) == n + 1
        checked += 1
    print(f"{len(log)} writes, {len(states)} crash states checked")
