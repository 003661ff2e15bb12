"""Helpers for the LAMMPS reader tests: fixture paths and a writer of synthetic dumps."""

import os

DATA = os.path.join(os.path.dirname(__file__), "..", "data", "lammps")


def data(name):
    return os.path.join(DATA, name)


def frame_text(timestep, rows, columns="id type radius x y z", bounds=((0, 10), (0, 10), (-0.5, 0.5)), tilt=None,
               flags="pp pp pp", table="ATOMS", extra_items=""):
    """One frame of a LAMMPS text dump in LAMMPS's layout (rows: lists of values)."""
    lines = [extra_items.rstrip("\n")] if extra_items else []
    lines += ["ITEM: TIMESTEP", str(timestep), f"ITEM: NUMBER OF {table}", str(len(rows))]
    if tilt is None:
        lines.append(f"ITEM: BOX BOUNDS {flags}")
        lines += [f"{lo:.16e} {hi:.16e}" for lo, hi in bounds]
    else:
        lines.append(f"ITEM: BOX BOUNDS xy xz yz {flags}")
        lines += [f"{lo:.16e} {hi:.16e} {t:.16e}" for (lo, hi), t in zip(bounds, tilt)]
    lines.append(f"ITEM: {table} {columns}".rstrip())
    for row in rows:
        lines.append(" ".join(v if isinstance(v, str) else (str(v) if isinstance(v, int) else f"{v:g}")
                              for v in row) + " ")
    return "\n".join(lines) + "\n"


def write(path, text):
    with open(path, "w") as fh:
        fh.write(text)
    return str(path)
