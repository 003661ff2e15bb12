"""Write the small LF-DEM fixture files of this folder (see README.md).

The files reproduce, line for line, the text that LF-DEM's output code writes
(headers, column descriptions, block headers, 6 significant digits), for one
fixed 2D configuration of six disks in an x-z box with Lees–Edwards shear,
in three layouts:

* ``*_rate.dat``   newer LF-DEM (OutputData class): ``#N-M:`` ranges, 2D
  positions as ``position x`` / ``position z``, ``# key : value`` block
  headers, rate control, state in column 3;
* ``*_stress.dat`` newest LF-DEM (StdInteractionManager output): stress
  control (``# target stress``, ``# time``, ``# theta`` block lines),
  interaction state in column 11, no interaction block at strain 0;
* ``*_old.dat``    oldest LF-DEM (hand-written headers): one line per vector
  component, 3D positions with y = 0, numeric block headers, state in
  column 3 with that version's (mis-numbered) state description.

Run ``python make_fixtures.py`` to regenerate them.
"""

import math
import os

HERE = os.path.dirname(os.path.abspath(__file__))
LX = LZ = 10.0
RADII = [1.0, 1.0, 1.0, 1.4, 1.4, 1.4]
VERSION_NEW = "v2.3.4-27-g1b2c3d4"
VERSION_OLD = "v1.0-112-gfe12ab9"


def g(x):
    """C++ ostream default formatting (precision 6)."""
    if x == 0:
        return "0"
    return "%.6g" % x


def wrap(x, z, disp):
    """Bring (x, z) into LF-DEM's centred, Lees-Edwards-sheared box."""
    if z > LZ / 2:
        x -= disp
        z -= LZ
    elif z < -LZ / 2:
        x += disp
        z += LZ
    x = (x + LX / 2) % LX - LX / 2
    return x, z


def configuration(disp):
    """Positions (x, z) and the interactions of one snapshot."""
    pos = [None] * 6
    pairs = []
    # (i, j, LF-DEM state, angle of n in the x-z plane, reduced gap, f_n, f_t, f_lub_n, f_lub_t, f_rep)
    spec = [(0, 1, 2, math.atan2(0.8, 0.6), -0.01, 12.5, 3.0, 0.8, -0.2, 0.4),     # across the LE boundary
            (2, 3, 3, math.radians(30.0), -0.02, 25.0, -5.0, 1.1, 0.3, 0.2),      # sliding: |f_t| = mu f_n, mu = 0.2
            (3, 4, 1, math.radians(170.0), -0.005, 4.0, 0.0, -0.5, 0.1, 0.7),     # frictionless, across x
            (4, 5, 0, math.radians(-100.0), 0.05, 0.0, 0.0, -2.0, 0.05, 0.1)]     # lubricated only
    pos[0] = (-3.0, 4.2)
    pos[2] = (1.5, -1.0)
    for i, j, state, angle, gap, fn, ft, ln, lt, fr in spec:
        n = (math.cos(angle), math.sin(angle))
        r = (gap + 2.0) * (RADII[i] + RADII[j]) / 2.0
        pos[j] = wrap(pos[i][0] + r * n[0], pos[i][1] + r * n[1], disp)
        t = (-n[1], n[0])
        pairs.append(dict(i=i, j=j, state=state, n=n, gap=gap, fn=fn, ft=(ft * t[0], ft * t[1]), ln=ln,
                          lt=(lt * t[0], lt * t[1]), fr=fr))
    return pos, pairs


def velocities(k):
    vel = [(0.1 * (p + 1) + k, -0.02 * p) for p in range(6)]      # (vx, vz)
    omega_y = [0.05 * (p - 2.5) for p in range(6)]
    angle = [0.3 * p + k for p in range(6)]
    return vel, omega_y, angle


BLOCKS_RATE = [dict(strain=0.2, disp=2.0, rate=1.0), dict(strain=0.35, disp=3.5, rate=1.0)]
BLOCKS_STRESS = [dict(strain=0.0, disp=0.0, rate=0.8, stress=5.0, time=0.0, theta=0.0),
                 dict(strain=0.2, disp=2.0, rate=0.9, stress=5.0, time=0.24, theta=0.0),
                 dict(strain=0.35, disp=3.5, rate=0.7, stress=5.0, time=0.41, theta=0.0)]


def run_header(version, flow_type=True):
    lines = [f"# LF_DEM version {version}", "# np 6", "# VF 0.5", f"# Lx {g(LX)}", "# Ly 0", f"# Lz {g(LZ)}"]
    if flow_type:
        lines.append("# flow_type simple_shear")
    return "\n".join(lines) + "\n"


STATE_DESC = ("contact state (0 = no contact, 1 = frictionless contact, 2 = non-sliding frictional, "
              "3 = sliding frictional)")


def write_new(path_par, path_int, blocks, stress, newest_int, units):
    par_cols = ["#1: particle index", "#2: radius", "#3: position x", "#4: position z", "#5-7: velocity (x, y, z)",
                "#8-10: angular velocity (x, y, z)", "#11: angle"]
    if newest_int:
        int_cols = ["#1: particle 1 label", "#2: particle 2 label",
                    "#3-5: normal vector, oriented from particle 1 to particle 2",
                    "#6: dimensionless gap = s-2, s = 2r/(a1+a2)",
                    "#7: normal part of the lubrication force (positive for compression)",
                    "#8-10: tangential part of the lubrication force", f"#11: {STATE_DESC}",
                    "#12: norm of the normal part of the contact force", "#13-15: tangential part of the contact force",
                    "#16: norm of the normal repulsive force"]
    else:
        int_cols = ["#1: particle 1 label", "#2: particle 2 label", f"#3: {STATE_DESC}",
                    "#4-6: normal vector, oriented from particle 1 to particle 2",
                    "#7: dimensionless gap = s-2, s = 2r/(a1+a2)",
                    "#8: normal part of the lubrication force (positive for compression)",
                    "#9-11: tangential part of the lubrication force",
                    "#12: norm of the normal part of the contact force", "#13-15: tangential part of the contact force",
                    "#16: norm of the normal repulsive force", "#17: Viscosity contribution of contact xF"]
    with open(path_par, "w") as fp, open(path_int, "w") as fi:
        for f, cols in ((fp, par_cols), (fi, int_cols)):
            f.write(run_header(VERSION_NEW))
            f.write(f"# data in {units} units.\n")
            f.write("\n".join(cols) + "\n\n")
        for k, b in enumerate(blocks):
            head = [f"# cumulated strain : {g(b['strain'])}", f"# shear disp : {g(b['disp'])}",
                    f"# shear rate : {g(b['rate'])}"]
            if stress:
                head += [f"# target stress : {g(b['stress'])}", f"# time : {g(b['time'])}",
                         f"# theta : {g(b['theta'])}"]
            head = "\n".join(head) + "\n"
            pos, pairs = configuration(b["disp"])
            vel, om, ang = velocities(k)
            fp.write(head)
            for p in range(6):
                row = [str(p), g(RADII[p]), g(pos[p][0]), g(pos[p][1]), g(vel[p][0]), "0", g(vel[p][1]),
                       "0", g(om[p]), "0", g(ang[p])]
                fp.write(" ".join(row) + " \n")
            if stress and k == 0:
                continue      # LF-DEM writes no interaction block when there are no interactions
            fi.write(head)
            for c in pairs:
                n3 = [g(c["n"][0]), "0", g(c["n"][1])]
                lub = [g(c["ln"]), g(c["lt"][0]), "0", g(c["lt"][1])]
                con = [g(c["fn"]), g(c["ft"][0]), "0", g(c["ft"][1])]
                if newest_int:
                    row = [str(c["i"]), str(c["j"])] + n3 + [g(c["gap"])] + lub + [str(c["state"])] + con + \
                          [g(c["fr"])]
                else:
                    row = [str(c["i"]), str(c["j"]), str(c["state"])] + n3 + [g(c["gap"])] + lub + con + \
                          [g(c["fr"]), g(0.01 * c["i"])]
                fi.write(" ".join(row) + " \n")


def write_old(path_par, path_int, blocks):
    par_def = ["#1: number of the particle", "#2: radius", "#3: position x", "#4: position y", "#5: position z",
               "#6: velocity x", "#7: velocity y", "#8: velocity z", "#9: angular velocity x",
               "#10: angular velocity y", "#11: angular velocity z", "#12: viscosity contribution of lubrication",
               "#13: viscosity contributon of contact GU xz", "#14: viscosity contributon of brownian xz",
               "#15: angle (for 2D simulation only)"]
    int_def = ["#1: particle 1 label", "#2: particle 2 label",
               "#3: contact state (0 = no contact, 1 = frictionless contact, 1 = non-sliding frictional, "
               "2 = sliding frictional)",
               "#4: normal vector, oriented from particle 1 to particle 2 x",
               "#5: normal vector, oriented from particle 1 to particle 2 y",
               "#6: normal vector, oriented from particle 1 to particle 2 z",
               "#7: dimensionless gap = s-2, s = 2r/(a1+a2)", "#8: norm of the normal part of the lubrication force",
               "#9: tangential part of the lubrication force x", "#10: tangential part of the lubrication force y",
               "#11: tangential part of the lubrication force z", "#12: norm of the normal part of the contact force",
               "#13: tangential part of the contact force, x", "#14: tangential part of the contact force, y",
               "#15: tangential part of the contact force, z", "#16: norm of the normal repulsive force",
               "#17: Viscosity contribution of contact xF"]
    with open(path_par, "w") as fp, open(path_int, "w") as fi:
        for f, cols in ((fp, par_def), (fi, int_def)):
            f.write(run_header(VERSION_OLD, flow_type=False))
            f.write("\n".join(cols) + "\n\n")
        for k, b in enumerate(blocks):
            pos, pairs = configuration(b["disp"])
            vel, om, ang = velocities(k)
            fp.write(f"# {g(b['strain'])} {g(b['disp'])} {g(b['rate'])} 0 {g(b['strain'])}\n")
            for p in range(6):
                row = [str(p), g(RADII[p]), g(pos[p][0]), "0", g(pos[p][1]), g(vel[p][0]), "0", g(vel[p][1]),
                       "0", g(om[p]), "0", g(0.5 * p), g(0.25 * p), "0", g(ang[p])]
                fp.write(" ".join(row) + "\n")
            fi.write(f"# {g(b['strain'])} {len(pairs)} {g(b['strain'])}\n")
            for c in pairs:
                row = [str(c["i"]), str(c["j"]), str(c["state"]), g(c["n"][0]), "0", g(c["n"][1]), g(c["gap"]),
                       g(c["ln"]), g(c["lt"][0]), "0", g(c["lt"][1]), g(c["fn"]), g(c["ft"][0]), "0",
                       g(c["ft"][1]), g(c["fr"]), g(0.01 * c["i"])]
                fi.write(" ".join(row) + " \n")


def write_data(path):
    cols = ["time", "cumulated shear strain", "shear rate", "viscosity", "Viscosity(contact)", "Viscosity(hydro)",
            "Viscosity(repulsion)", "particle pressure", "particle pressure contact", "N1 viscosity", "N2 viscosity",
            "energy", "min gap", "max tangential displacement", "contact number", "frictional contact number",
            "number of interaction", "max velocity", "max angular velocity", "dt", "kn", "kt", "kr"]
    with open(path, "w") as f:
        f.write(run_header(VERSION_NEW))
        f.write("# data in h units.\n")
        for k, name in enumerate(cols, start=1):
            f.write(f"#{k}: {name}\n")
        n = len(cols)
        f.write(f"#{n + 1}-{n + 3}: shear strain\n")
        f.write(f"#{n + 4}: shear stress\n#{n + 5}: theta shear\n\n")
        for step in range(5):
            t = 0.05 * step
            vals = [t, t, 1.0, 20 + step, 12 + step, 7.0, 1.0, 3.5, 2.5, -1.0, 0.5, 0.01, -0.02, 0.03,
                    2.5 + 0.1 * step, 2.0, 12 + step, 1.2, 0.4, 1e-4, 1e4, 6e3, 6e3]
            row = [g(v) for v in vals] + [g(t), "0", "0", "n", "0"]
            f.write(" ".join(row) + " \n")


if __name__ == "__main__":
    write_new(os.path.join(HERE, "par_rate.dat"), os.path.join(HERE, "int_rate.dat"), BLOCKS_RATE,
              stress=False, newest_int=False, units="h")
    write_new(os.path.join(HERE, "par_stress.dat"), os.path.join(HERE, "int_stress.dat"), BLOCKS_STRESS,
              stress=True, newest_int=True, units="r")
    write_old(os.path.join(HERE, "par_old.dat"), os.path.join(HERE, "int_old.dat"), BLOCKS_RATE)
    write_data(os.path.join(HERE, "data_rate.dat"))
