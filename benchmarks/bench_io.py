"""Text LAMMPS dump parsing speed: contactnet vs numpy.loadtxt vs OVITO (issue 3, "Speed").

The file: ``dump custom`` with the 11 columns ``id type x y z vx vy vz fx fy fz``
in LAMMPS's default format (``%d`` for integers, ``%g`` for floats, a
trailing space on every row), 10^6 atoms x 10 frames (~870 MB), written to a
temporary directory (never the repository).

Each reader runs single-threaded in a fresh process (OVITO with
``OVITO_THREAD_COUNT=1``; ``--pin`` also pins it to core 0 with taskset).  Reported: median
wall time over ``--repeat`` runs, MB/s of text parsed, and the peak RSS
growth of the reading process over its state after imports and JIT warm-up
(one frame's arrays for 11 float64 columns of 10^6 atoms = 88 MB).  CPU
time (``time.process_time``) is reported beside wall time: on a shared
machine it is the better measure of what one core does.

    python benchmarks/bench_io.py            # 10^6 atoms x 10 frames
    python benchmarks/bench_io.py --quick    # 10^5 atoms x 3 frames
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

COLUMNS = "id type x y z vx vy vz fx fy fz"
PIN = False   # --pin: run each reader under taskset -c 0


def write_dump(path, n_atoms, n_frames, seed=1):
    """Write the benchmark file in LAMMPS's default dump custom format."""
    rng = np.random.default_rng(seed)
    L = (n_atoms / 0.8) ** (1 / 3)
    ids = np.arange(1, n_atoms + 1)
    types = rng.integers(1, 3, n_atoms)
    pos = rng.uniform(0, L, (n_atoms, 3))
    vel = rng.standard_normal((n_atoms, 3))
    force = rng.standard_normal((n_atoms, 3)) * 10.0 ** rng.integers(-6, 3, (n_atoms, 1))
    table = np.column_stack([ids, types, pos, vel, force])
    import io
    buf = io.StringIO()
    np.savetxt(buf, table, fmt="%d %d" + " %g" * 9 + " ")
    rows = buf.getvalue()
    with open(path, "w") as fh:
        for frame in range(n_frames):
            fh.write(f"ITEM: TIMESTEP\n{frame * 1000}\nITEM: NUMBER OF ATOMS\n{n_atoms}\n")
            fh.write("ITEM: BOX BOUNDS pp pp pp\n")
            for _ in range(3):
                fh.write(f"{0.0:.16e} {L:.16e}\n")
            fh.write(f"ITEM: ATOMS {COLUMNS}\n")
            fh.write(rows)
    return os.path.getsize(path)


# ---------------------------------------------------------------- the readers (run in a child process)
def _rss_mb():
    with open("/proc/self/status") as fh:
        for line in fh:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024.0
    return float("nan")


def _peak_mb():
    with open("/proc/self/status") as fh:
        for line in fh:
            if line.startswith("VmHWM:"):
                return int(line.split()[1]) / 1024.0
    return float("nan")


def _reset_peak():
    try:
        with open("/proc/self/clear_refs", "w") as fh:
            fh.write("5")
    except OSError:
        pass


def child_contactnet(path, warm):
    from contactnet.io import read_lammps_dump
    for _ in read_lammps_dump(warm, radius=0.5):     # JIT warm-up on a small file
        pass
    base = _rss_mb()
    _reset_peak()
    t0 = time.perf_counter()
    c0 = time.process_time()
    n = 0
    for snap in read_lammps_dump(path, radius=0.5):
        n += snap.n_particles
        del snap
    dt = time.perf_counter() - t0
    return {"seconds": dt, "cpu_seconds": time.process_time() - c0, "atoms": n, "peak_mb": _peak_mb() - base}


def child_loadtxt(path, n_atoms):
    base = _rss_mb()
    _reset_peak()
    t0 = time.perf_counter()
    c0 = time.process_time()
    table = np.loadtxt(path, skiprows=9, max_rows=n_atoms)   # one frame
    dt = time.perf_counter() - t0
    return {"seconds": dt, "cpu_seconds": time.process_time() - c0, "atoms": table.shape[0],
            "peak_mb": _peak_mb() - base, "frames": 1}


def child_ovito(path):
    os.environ.setdefault("OVITO_THREAD_COUNT", "1")
    from ovito.io import import_file
    base = _rss_mb()
    _reset_peak()
    t0 = time.perf_counter()
    c0 = time.process_time()
    pipeline = import_file(path)
    n = 0
    for frame in range(pipeline.source.num_frames):
        data = pipeline.compute(frame)
        n += data.particles.count
    dt = time.perf_counter() - t0
    return {"seconds": dt, "cpu_seconds": time.process_time() - c0, "atoms": n, "peak_mb": _peak_mb() - base}


def _run_child(which, args):
    cmd = [sys.executable, __file__, "--child", which, *map(str, args)]
    if PIN and shutil.which("taskset"):
        cmd = ["taskset", "-c", "0", *cmd]
    env = dict(os.environ, OVITO_THREAD_COUNT="1", NUMBA_NUM_THREADS="1", OMP_NUM_THREADS="1")
    out = subprocess.run(cmd, capture_output=True, text=True, env=env)
    if out.returncode != 0:
        return {"error": (out.stderr or out.stdout).strip().splitlines()[-1:]}
    return json.loads(out.stdout.strip().splitlines()[-1])


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--quick", action="store_true", help="10^5 atoms x 3 frames")
    parser.add_argument("--atoms", type=int, default=None)
    parser.add_argument("--frames", type=int, default=None)
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--pin", action="store_true", help="pin each reader to core 0 with taskset")
    parser.add_argument("--json", help="also write the results to this JSON file")
    parser.add_argument("--child", nargs="+", help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    global PIN
    PIN = args.pin
    if args.child:
        which, *rest = args.child
        if which == "contactnet":
            result = child_contactnet(rest[0], rest[1])
        elif which == "loadtxt":
            result = child_loadtxt(rest[0], int(rest[1]))
        else:
            result = child_ovito(rest[0])
        print(json.dumps(result))
        return
    n_atoms = args.atoms or (100_000 if args.quick else 1_000_000)
    n_frames = args.frames or (3 if args.quick else 10)
    tmp = tempfile.mkdtemp(prefix="contactnet_bench_io_")
    try:
        path = os.path.join(tmp, "bench.dump")
        warm = os.path.join(tmp, "warm.dump")
        t0 = time.perf_counter()
        size = write_dump(path, n_atoms, n_frames)
        write_dump(warm, 1000, 2)
        print(f"wrote {size / 1e6:.0f} MB ({n_atoms} atoms x {n_frames} frames, 11 columns) in "
              f"{time.perf_counter() - t0:.0f} s")
        frame_bytes = size / n_frames
        frame_arrays_mb = n_atoms * 11 * 8 / 1e6
        results = {}
        for name, child_args, nbytes in (
                ("contactnet", ("contactnet", path, warm), size),
                ("numpy.loadtxt", ("loadtxt", path, n_atoms), frame_bytes),
                ("ovito", ("ovito", path), size)):
            runs = []
            for _ in range(args.repeat):
                r = _run_child(child_args[0], child_args[1:])
                if "error" in r:
                    runs = r
                    break
                runs.append(r)
            if isinstance(runs, dict):
                results[name] = runs
                print(f"{name:14s} failed: {runs['error']}")
                continue
            sec = statistics.median(r["seconds"] for r in runs)
            cpu = statistics.median(r["cpu_seconds"] for r in runs)
            peak = statistics.median(r["peak_mb"] for r in runs)
            results[name] = {"seconds": sec, "cpu_seconds": cpu, "mb_per_s": nbytes / 1e6 / sec,
                             "mb_per_cpu_s": nbytes / 1e6 / cpu, "peak_mb": peak,
                             "runs": [round(r["seconds"], 3) for r in runs]}
            print(f"{name:14s} {nbytes / 1e6:6.0f} MB  wall {sec:6.2f} s = {nbytes / 1e6 / sec:5.0f} MB/s  "
                  f"cpu {cpu:6.2f} s = {nbytes / 1e6 / cpu:5.0f} MB/s  peak +{peak:5.0f} MB "
                  f"({peak / frame_arrays_mb:.2f} x one frame's arrays)  wall runs {results[name]['runs']}")
        for key, label in (("mb_per_s", "wall"), ("mb_per_cpu_s", "cpu")):
            base = results.get("contactnet", {}).get(key)
            for name in ("numpy.loadtxt", "ovito"):
                other = results.get(name, {}).get(key)
                if base and other:
                    print(f"contactnet / {name} ({label} time): {base / other:.2f}x")
        if args.json:
            with open(args.json, "w") as fh:
                json.dump({"atoms": n_atoms, "frames": n_frames, "bytes": size, "results": results}, fh, indent=1)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
