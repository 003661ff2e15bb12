"""Write the initial LAMMPS data file for in.shear2d (a dilute jittered lattice).

Run: python make_initial.py  (writes shear2d.init.data)
"""
import numpy as np

rng = np.random.default_rng(20211029)
n_side = 15                        # 15 x 14 sites, 200 of them used
L0 = 26.0                          # initial box edge: area fraction ~0.34
n = 200
sites = [(ix, iy) for iy in range(14) for ix in range(n_side)][:n]
radius = np.where(np.arange(n) % 2 == 0, 0.5, 0.7) * rng.uniform(0.95, 1.05, n)
types = np.where(np.arange(n) % 2 == 0, 1, 2)
rng.shuffle(types)  # ids below have gaps (every 40 atoms, 5 ids are skipped)
radius = np.where(types == 1, 0.5, 0.7) * rng.uniform(0.95, 1.05, n)
dx = L0 / n_side
dy = L0 / 14
with open("shear2d.init.data", "w") as fh:
    fh.write("200 bidisperse disks on a jittered lattice (make_initial.py)\n\n")
    fh.write(f"{n} atoms\n2 atom types\n\n")
    fh.write(f"0 {L0} xlo xhi\n0 {L0} ylo yhi\n-0.5 0.5 zlo zhi\n0 0 0 xy xz yz\n\nAtoms # sphere\n\n")
    for k, (ix, iy) in enumerate(sites):
        x = (ix + 0.5) * dx + rng.uniform(-0.1, 0.1)
        y = (iy + 0.5) * dy + rng.uniform(-0.1, 0.1)
        # sphere style: id type diameter density x y z ; density is mass per area here (see in.shear2d)
        fh.write(f"{k + 1 + 5 * (k // 40)} {types[k]} {2 * radius[k]:.6f} 1.0 {x:.6f} {y:.6f} 0.0\n")
