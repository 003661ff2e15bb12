"""The LAMMPS driver: configurations, decks, checkpoint/resume, errors, and the workflow/CLI layer.

Tests that start LAMMPS are skipped (with the reason) only when no LAMMPS is
installed; the configuration and placement checks always run.
"""

import json
import math
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from contactnet.cli import main
from contactnet.errors import ConfigError, MissingDependencyError, SimulationError
from contactnet.io import SnapshotStore, read_lammps
from contactnet.simulators.lammps import LammpsSimulation, Shear2DInertial, find_lammps, scene
from contactnet.simulators.lammps.bumpy import hookean_coefficients
from contactnet.simulators.lammps.deck import CONTACT_COLUMNS
from contactnet.simulators.lammps.driver import checkpoints, read_key_values
from contactnet.simulators.lammps.initial import hexagonal_layer, random_sequential_placement
from contactnet.workflows.lammps_runs import gamma_ms_statistics, load_lammps_run, parse_set


@pytest.fixture(scope="module")
def runtime():
    try:
        return find_lammps()
    except MissingDependencyError as exc:
        pytest.skip(f"no LAMMPS installed: {exc}")


# ---------------------------------------------------------------------------
# configurations (no LAMMPS needed)
@pytest.mark.parametrize("name, params, words", [
    ("bumpy_shear3d", {"n_partcles": 10}, "unknown option(s) n_partcles"),
    ("shear2d_inertial", {"rate": 1e-3, "stress": 1e-3}, "not both"),
    ("shear2d_inertial", {"phi": 0.95}, "'phi' must be < 0.92"),
    ("bumpy_shear3d", {"restitution_n": 1.5}, "(0, 1]"),
    ("bumpy_shear3d", {"plate_ny": 5}, "even plate_ny"),
    ("yield_ms3d", {"L": 1}, "at least 2"),
    ("yield_ms3d", {"Sigma": -0.1}, "'Sigma' must be >= 0"),
    ("yield_ms2d", {"frame_every": 700, "checkpoint_every": 1400}, "multiple of 'check_every'"),
    ("shear2d_inertial", {"checkpoint_every": 15000, "frame_every": 10000}, "multiple of 'frame_every'"),
    ("shear2d_inertial", {"sample_every": 30}, "must divide 'timeseries_every'"),
    ("yield_ms3d", {"L": "five"}, "must be a number"),
    ("no_such_scene", {}, "unknown LAMMPS scene"),
])
def test_bad_configurations_are_refused_with_the_field_named(name, params, words):
    with pytest.raises(ConfigError, match=None) as info:
        scene(name, **params)
    assert words in str(info.value)


def test_seed_defaults():
    b = scene("bumpy_shear3d")
    assert (b.n_particles, b.n_wall, b.mu, b.load, b.kn) == (3150, 240, 0.3, 24000.0, 2e5)
    assert b.timestep == pytest.approx(7.5e-5, rel=0.01)            # "dt ~ 7.5e-5" in the paper
    assert b.lengths == pytest.approx((20.0, 10.3923), rel=1e-4)     # L_x = 20 d, L_y ~ 10 d
    s = scene("shear2d_inertial")
    assert (s.kn, s.kt, s.damping_n, s.damping_t, s.mu) == (1.0, 1.0, 1.0, 1.0, 2.0)
    y3, y2 = scene("yield_ms3d"), scene("yield_ms2d")
    assert (y3.size_ratio, y2.size_ratio) == (1.2, 1.4)
    assert y3.stiffness > 1e3 and y3.drag > 5
    d = y3.replace(L=6).diameters()                                   # 216 grains: 144 small, 72 large (2:1)
    assert (np.sum(d == 1.0), np.sum(d == 1.2)) == (144, 72)
    assert y3.replace(L=4).n_particles == 64 and y2.replace(L=4).n_particles == 16


def _phase_gap_naive(cfg, steps):
    """Widest unsampled arc of the passage cycle, by brute force over 10^5 points of the cycle."""
    frames = np.arange(cfg.frame_every, steps + 1, cfg.frame_every)
    phases = (frames * cfg.timestep / (0.5 / cfg.wall_velocity)) % 1.0
    grid = np.linspace(0.0, 1.0, 100001)[:-1]
    dist = np.min(np.abs(((grid[:, None] - phases[None, :]) + 0.5) % 1.0 - 0.5), axis=1)   # to the nearest frame
    return 2 * dist.max()                                    # the widest gap is twice the farthest point's distance


@pytest.mark.parametrize("every, steps", [(9000, 600000), (20000, 600000), (10000, 600000), (20000, 100000),
                                          (7000, 250000)])
def test_bumpy_frame_phase_gap(every, steps):
    cfg = scene("bumpy_shear3d", frame_every=every, checkpoint_every=every * 10)
    assert cfg.passage_time == 0.5                          # d / (2V): rows of the layer offset by d/2
    assert cfg.frame_phase_gap(steps) == pytest.approx(_phase_gap_naive(cfg, steps), abs=2e-5)


def test_bumpy_frames_warn_when_they_see_one_phase():
    import warnings

    from contactnet.errors import StroboscopicFramesWarning

    strobe = scene("bumpy_shear3d", frame_every=20000, checkpoint_every=100000)   # 2.995 passage times
    with pytest.warns(StroboscopicFramesWarning, match=r"20000 steps are 2\.9953 passage times.*86%.*15905"):
        strobe.build_deck(600000)
    with warnings.catch_warnings():
        warnings.simplefilter("error", StroboscopicFramesWarning)
        scene("bumpy_shear3d").build_deck(600000)          # the default walks through the cycle
        strobe.build_deck(300000)                           # 15 frames: too few to judge
        strobe.replace(wall_velocity=0.0).build_deck(600000)
        scene("bumpy_shear3d", frame_every=0).build_deck(600000)
    assert math.isnan(strobe.replace(wall_velocity=0.0).frame_phase_gap(600000))
    assert math.isnan(scene("bumpy_shear3d", frame_every=0).frame_phase_gap(600000))
    # the suggested interval does walk through the cycle
    better = scene("bumpy_shear3d", frame_every=15905, checkpoint_every=159050)
    assert better.frame_phase_gap(600000) < 0.1


def test_config_round_trip():
    cfg = scene("yield_ms3d", L=4, Sigma=0.12, seed=3)
    assert type(cfg).from_dict(cfg.to_dict()) == cfg
    assert json.loads(json.dumps(cfg.to_dict())) == cfg.to_dict()


def test_hookean_coefficients_give_the_restitution_coefficient():
    # linear spring-dashpot: x'' + (gamma/m) x' + (k/m) x = 0; over the half period t_c the normal
    # velocity is reversed and scaled by exp(-gamma t_c / (2 m)), which must be e_n (eqs. 3 and 6)
    for e in (0.1, 0.4, 0.9):
        m = 0.37
        c = hookean_coefficients(5e4, e, e, m)
        assert math.exp(-c["gamma_n"] * c["collision_time"] / (2 * m)) == pytest.approx(e, rel=1e-12)
        assert c["kt"] == pytest.approx(2 / 7 * 5e4)                # eq. 5 with e_t = e_n


def test_random_sequential_placement_has_no_overlap():
    rng = np.random.default_rng(5)
    d = rng.uniform(0.8, 1.4, 120)
    lo, hi = np.array([0.0, 0.5, 0.0]), np.array([6.0, 12.0, 6.0])
    x = random_sequential_placement(d, lo, hi, [True, False, True], rng)
    length = hi - lo
    dx = x[:, None, :] - x[None, :, :]
    for axis in (0, 2):
        dx[..., axis] -= length[axis] * np.round(dx[..., axis] / length[axis])
    dist = np.sqrt((dx ** 2).sum(-1)) + np.eye(len(d)) * 1e9
    assert np.all(dist >= 0.5 * (d[:, None] + d[None, :]) - 1e-12)
    assert np.all(x[:, 1] - 0.5 * d >= lo[1] - 1e-12) and np.all(x[:, 1] + 0.5 * d <= hi[1] + 1e-12)
    with pytest.raises(ConfigError, match="too dense"):
        random_sequential_placement(np.ones(60), [0, 0], [5, 5], [True, True], rng, max_attempts=20)


def test_hexagonal_layer_touching_and_periodic():
    x = hexagonal_layer(6, 4, 1.0, 0.0)
    lx, ly = 6.0, 4 * math.sqrt(3) / 2
    dx = x[:, None, :2] - x[None, :, :2]
    dx[..., 0] -= lx * np.round(dx[..., 0] / lx)
    dx[..., 1] -= ly * np.round(dx[..., 1] / ly)
    dist = np.sqrt((dx ** 2).sum(-1)) + np.eye(len(x)) * 9
    assert dist.min() == pytest.approx(1.0)
    assert np.all(np.sum(np.isclose(dist, 1.0), axis=1) == 6)     # close packed: six neighbours


def test_key_values_and_set_parsing():
    assert read_key_values("event=ms step=120 x=1.5e+00 h=4") == {"event": "ms", "step": 120, "x": 1.5, "h": 4}
    assert parse_set(["L=5", "Sigma=0.11", "seed=2", "plate_drag=none"]) == \
        {"L": 5, "Sigma": 0.11, "seed": 2, "plate_drag": None}
    with pytest.raises(ConfigError, match="KEY=VALUE"):
        parse_set(["mu"])


def test_run_file(tmp_path):
    toml = tmp_path / "run.toml"
    toml.write_text('[simulation]\nengine = "lammps"\nscene = "yield_ms3d"\nL = 4\nSigma = 0.1\n'
                    '[run]\nsteps = 1000\noutput = "x.h5"\n')
    spec = load_lammps_run(toml, sets={"Sigma": 0.12})
    assert spec.scene == "yield_ms3d" and spec.params == {"L": 4, "Sigma": 0.12} and spec.steps == 1000
    assert spec.config().Sigma == 0.12
    toml.write_text('[simulation]\nengine = "lfdem"\n')
    with pytest.raises(ConfigError, match="LAMMPS engine"):
        load_lammps_run(toml)
    with pytest.raises(ConfigError, match="give the LAMMPS scene"):
        load_lammps_run(None, steps=10)
    with pytest.raises(ConfigError, match="number of steps"):
        load_lammps_run(None, scene="yield_ms2d")


def test_gamma_ms_statistics():
    cols = {"Sigma": np.array([0.1, 0.1, 0.1, 0.2]), "L": np.array([3, 3, 3, 3]),
            "gamma_ms": np.array([0.1, 0.3, np.nan, 0.5]), "final_strain": np.array([0.1, 0.3, 2.0, 0.5])}
    st = gamma_ms_statistics(cols)
    assert st["n_runs"].tolist() == [3, 1]
    assert st["gamma_ms_mean"][0] == pytest.approx(0.2) and st["ms_fraction"][0] == pytest.approx(2 / 3)
    assert st["gamma_ms_lower"][0] == pytest.approx(0.8)


def test_missing_lammps_gives_an_install_hint(monkeypatch, tmp_path):
    from contactnet.simulators.lammps import runtime as rt

    monkeypatch.setattr(rt, "_FOUND", {})
    monkeypatch.setenv("PATH", str(tmp_path))
    with pytest.raises(MissingDependencyError, match="pip install 'contactnet\\[lammps\\]'") as info:
        rt.find_lammps(prefer="executable")
    text = str(info.value)                                # what the CLI prints: one line, both ways to install
    assert text.startswith("no LAMMPS found: ") and "apt install lammps" in text and "\n" not in text


# ---------------------------------------------------------------------------
# runs (LAMMPS needed)
def _tiny_shear(**changes):
    params = dict(n_particles=100, phi=0.75, rate=0.01, compress_steps=2000, relax_steps=1000, frame_every=1000,
                  checkpoint_every=1000, seed=7)
    params.update(changes)
    return scene("shear2d_inertial", **params)


def test_progress_off_a_terminal_is_lines_not_a_bar(runtime, tmp_path, capfd):
    # like contactnet simulate: off a terminal (a log file, a batch job) fixed-width lines, no tqdm redraws
    cfg = _tiny_shear()
    LammpsSimulation(cfg, runtime=runtime).run(1000, tmp_path / "p.h5")
    err = capfd.readouterr().err
    assert "\r" not in err
    lines = [x for x in err.splitlines() if x.startswith("contactnet: shear2d_inertial  step")]
    assert lines and lines[-1].startswith("contactnet: shear2d_inertial  step       4000 / 4000 (100.0 %)")


def test_resume_continues_the_same_trajectory(runtime, tmp_path):
    cfg = _tiny_shear()
    straight = tmp_path / "straight.h5"
    LammpsSimulation(cfg, runtime=runtime).run(4000, straight, quiet=True)

    broken = tmp_path / "broken.h5"
    slow = LammpsSimulation(_Slow(**cfg.to_dict()), runtime=runtime)   # same physics, a pause after each frame

    def interrupt(step, total, elapsed, eta):
        if step >= 5000 and checkpoints(str(broken) + ".lammps")[-1]["step"] >= 5000:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        slow.run(4000, broken, progress=interrupt, poll_interval=0.05)
    with SnapshotStore(broken) as st:
        assert st.metadata["status"] == "interrupted"
        partial = len(st)
    assert 2 <= partial < 4
    result = LammpsSimulation(cfg, runtime=runtime).run(4000, broken, resume=True, quiet=True)
    assert result.launch == 1 and result.status == "completed"
    with SnapshotStore(straight) as a, SnapshotStore(broken) as b:
        assert [a.frame_info(k)["timestep"] for k in range(len(a))] == \
            [b.frame_info(k)["timestep"] for k in range(len(b))] == [4000, 5000, 6000, 7000]
        ta, tb = a.table("timeseries"), b.table("timeseries")
        assert np.array_equal(ta["step"], tb["step"])            # no duplicated or missing rows
        assert np.allclose(ta["strain"], tb["strain"], rtol=1e-12)
        sa, sb = a[-1], b[-1]
        order_a, order_b = np.argsort(sa.ids), np.argsort(sb.ids)
        # the restart file holds the exact state: only round-off of the force summation order differs
        assert np.allclose(sa.positions[order_a], sb.positions[order_b], atol=1e-6)
        assert np.allclose(ta["shear_stress"], tb["shear_stress"], rtol=1e-3, atol=1e-7)


@pytest.mark.filterwarnings("ignore::contactnet.errors.TruncatedFileWarning")     # the killed writer's store
def test_resume_after_the_driver_was_killed_while_lammps_went_on(runtime, tmp_path):
    # a killed driver (SIGKILL, a lost session) leaves LAMMPS running in its own session: it writes frames and
    # checkpoints the store never receives; the resume must restart from the last checkpoint the store holds
    cfg = _tiny_shear()
    straight = tmp_path / "straight.h5"
    LammpsSimulation(cfg, runtime=runtime).run(4000, straight, quiet=True)
    broken = tmp_path / "broken.h5"
    work = tmp_path / "broken.h5.lammps"
    code = ("import sys; from contactnet.simulators.lammps import LammpsSimulation; "
            "sys.path.insert(0, sys.argv[1]); from test_lammps_driver import _Slow, _tiny_shear; "
            "LammpsSimulation(_Slow(**_tiny_shear().to_dict())).run(4000, sys.argv[2], quiet=True, "
            "poll_interval=0.05)")
    driver = subprocess.Popen([sys.executable, "-c", code, str(Path(__file__).parent), str(broken)])
    try:
        deadline = time.monotonic() + 120
        while not [e for e in checkpoints(work) if int(e["step"]) >= 5000]:
            assert driver.poll() is None and time.monotonic() < deadline
            time.sleep(0.05)
        time.sleep(0.3)                                          # the driver stores the frame of step 5000
    finally:
        driver.kill()
        driver.wait()
    events = work / "events.0.txt"
    deadline = time.monotonic() + 120                            # LAMMPS finishes on its own
    while not (events.exists() and "event=finished step=7000" in events.read_text()):
        assert time.monotonic() < deadline
        time.sleep(0.1)
    with SnapshotStore(broken) as st:
        assert len(st) < 4                                       # the later frames never reached the store
    result = LammpsSimulation(cfg, runtime=runtime).run(4000, broken, resume=True, quiet=True)
    assert result.status == "completed"
    with SnapshotStore(straight) as a, SnapshotStore(broken) as b:
        assert int(b.metadata["resumed_from_step"]) < 7000
        assert [b.frame_info(k)["timestep"] for k in range(len(b))] == \
            [a.frame_info(k)["timestep"] for k in range(len(a))] == [4000, 5000, 6000, 7000]
        assert np.array_equal(a.table("timeseries")["step"], b.table("timeseries")["step"])


def test_extending_a_finished_run(runtime, tmp_path):
    cfg = _tiny_shear(checkpoint_every=2000, frame_every=1000)
    path = tmp_path / "run.h5"
    sim = LammpsSimulation(cfg, runtime=runtime)
    sim.run(2000, path, quiet=True)
    with pytest.raises(ConfigError, match="exists"):
        sim.run(2000, path, quiet=True)
    sim.run(4000, path, resume=True, quiet=True)
    with SnapshotStore(path) as st:
        assert [st.frame_info(k)["timestep"] for k in range(len(st))] == [4000, 5000, 6000, 7000]
        assert st.metadata["final_step"] == 7000 and st.metadata["launch"] == 1
    other = LammpsSimulation(cfg.replace(rate=0.02), runtime=runtime)
    with pytest.raises(ConfigError, match=r"another configuration: rate=0\.01 \(now 0\.02\)") as info:
        other.run(5000, path, resume=True, quiet=True)
    assert "frame_every" not in str(info.value)              # only what differs is named


class _Slow(Shear2DInertial):
    """The same scene with a half-second pause after every frame (so that a test can stop it mid-run)."""

    def build_deck(self, steps, *, resume=None, launch=0):
        deck = super().build_deck(steps, resume=resume, launch=launch)
        deck.files[deck.script] = deck.files[deck.script].replace('"include frame.lmp"',
                                                                  '"include frame.lmp" "shell sleep 0.5"')
        return deck


class _Broken(Shear2DInertial):
    """A scene whose deck ends with a command LAMMPS does not know."""

    def build_deck(self, steps, *, resume=None, launch=0):
        deck = super().build_deck(steps, resume=resume, launch=launch)
        deck.files[deck.script] += "no_such_command 1 2 3\n"
        return deck


def test_lammps_error_is_reported_and_nothing_written_is_lost(runtime, tmp_path):
    params = _tiny_shear().to_dict()
    cfg = _Broken(**params)
    path = tmp_path / "run.h5"
    with pytest.raises(SimulationError) as info:
        LammpsSimulation(cfg, runtime=runtime).run(2000, path, quiet=True)
    text = str(info.value)
    assert "ERROR" in text and "no_such_command" in text and "log.0.lammps" in text
    with SnapshotStore(path) as st:
        assert st.metadata["status"] == "failed"
        assert len(st) == 2                                      # both frames written before the error
        assert len(st.table("timeseries")["step"]) == 20


def test_bad_dump_is_a_clear_error(runtime, tmp_path, monkeypatch):
    from contactnet.simulators.lammps import driver

    def corrupt(self, line):
        step = int(line.split()[0])
        path = self.work / driver.frame_path("atoms", step)
        text = path.read_text().replace("ITEM: ATOMS id", "ITEM: ATOMS idx", 1)
        path.write_text(text)
        return original(self, line)

    original = driver._Ingest._frame
    monkeypatch.setattr(driver._Ingest, "_frame", corrupt)
    with pytest.raises(SimulationError, match="atoms.000000004000.dump"):
        LammpsSimulation(_tiny_shear(), runtime=runtime).run(2000, tmp_path / "run.h5", quiet=True)


# ---------------------------------------------------------------------------
# the command line (acceptance names)
def test_cli_yield_ms3d_store_metadata(runtime, tmp_path):
    out = tmp_path / "yms.h5"
    code = main(["--quiet", "simulate", "--engine", "lammps", "--scene", "yield_ms3d", "--set", "L=3",
                 "--set", "Sigma=0.05", "--set", "seed=1", "--steps", "200000", "-o", str(out)])
    assert code == 0
    with SnapshotStore(out) as st:
        meta = st.metadata.to_dict()
        assert len(st) == 2 and st[0].dim == 3
    assert meta["lammps_version"] == runtime.version and meta["lammps_runtime"] == runtime.describe()
    assert "gamma_ms" in meta and (math.isnan(meta["gamma_ms"]) or meta["gamma_ms"] >= 0)
    assert meta["status"] in ("ms", "strain_limit", "step_limit")


def test_cli_yield_ms2d_no_ms_within_the_limit_gives_nan(runtime, tmp_path):
    out = tmp_path / "yms.h5"
    code = main(["--quiet", "simulate", "--engine", "lammps", "--scene", "yield_ms2d", "--set", "L=3",
                 "--set", "Sigma=0.8", "--set", "strain_limit=0.05", "--steps", "200000", "-o", str(out)])
    assert code == 0
    with SnapshotStore(out) as st:
        meta = st.metadata.to_dict()
    assert meta["status"] == "strain_limit" and math.isnan(meta["gamma_ms"])
    assert meta["final_strain"] > 0.05


def test_cli_bumpy_timeseries_columns(runtime, tmp_path):
    out = tmp_path / "bumpy.h5"
    code = main(["--quiet", "simulate", "--engine", "lammps", "--scene", "bumpy_shear3d", "--set", "n_particles=60",
                 "--set", "plate_nx=5", "--set", "plate_ny=4", "--set", "mu=0.1", "--set", "load=2400",
                 "--set", "seed=3", "--steps", "3000", "-o", str(out)])
    assert code == 0
    with SnapshotStore(out) as st:
        ts = st.table("timeseries")
        assert st.metadata["config"]["load"] == 2400 and st.metadata["config"]["n_particles"] == 60
    for name in ("time", "kinetic_energy", "solid_fraction", "wall_normal_force", "wall_tangential_force",
                 "mu_macro"):
        assert name in ts and len(ts[name]) == 30


def test_cli_errors_are_one_line(tmp_path, capsys):
    code = main(["simulate", "--engine", "lammps", "--scene", "bumpy_shear3d", "--set", "load=-1", "--steps", "10",
                 "-o", str(tmp_path / "x.h5")])
    assert code == 1
    err = capsys.readouterr().err
    assert err.startswith("contactnet: error:") and "'load' must be > 0" in err
    assert not (tmp_path / "x.h5").exists()


def test_write_deck_runs_with_lmp_and_analyze_reads_it(runtime, tmp_path):
    deck = tmp_path / "deck"
    code = main(["--quiet", "simulate", "--engine", "lammps", "--scene", "shear2d_inertial", "--set", "n_particles=80",
                 "--set", "compress_steps=1000", "--set", "relax_steps=1000", "--set", "frame_every=500",
                 "--steps", "1000", "--write-deck", str(deck)])
    assert code == 0
    assert (deck / "in.lammps").exists() and (deck / "data.initial").exists() and (deck / "README.txt").exists()
    out = subprocess.run([runtime.executable, "-in", "in.lammps", "-log", "none", "-screen", "none"], cwd=deck,
                         env=runtime.environment(), capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stdout[-2000:]
    atoms = sorted((deck / "frames").glob("atoms.*.dump"))
    contacts = sorted((deck / "frames").glob("contacts.*.dump"))
    assert len(atoms) == len(contacts) == 2
    snaps = [next(iter(read_lammps(a, c, CONTACT_COLUMNS, mu=2.0, dim=2))) for a, c in zip(atoms, contacts)]
    assert [s.timestep for s in snaps] == [2500, 3000] and snaps[0].n_particles == 80
    code = main(["--quiet", "analyze", *map(str, atoms), "--contacts", *map(str, contacts), "--columns",
                 "i=c_cn_prop[1],j=c_cn_prop[2],normal_force=c_cn_pair[1],tangential_force=c_cn_pair[2]:c_cn_pair[4],"
                 "branch=c_cn_pair[5]:c_cn_pair[7]", "--mu", "2", "--analyses", "stress", "-o", str(tmp_path / "a.h5")])
    assert code == 0 and (tmp_path / "a.h5").exists()


def test_cli_sweep_lammps(runtime, tmp_path):
    code = main(["--quiet", "sweep", "--engine", "lammps", "--scene", "yield_ms2d", "--grid", "Sigma=0.05,0.1",
                 "--set", "L=3", "--repeats", "2", "--steps", "100000", "--outdir", str(tmp_path / "sw"),
                 "--workers", "1"])
    assert code == 0
    text = (tmp_path / "sw" / "sweep.csv").read_text().splitlines()
    header = text[0].split(",")
    assert len(text) == 5 and "gamma_ms" in header and "Sigma" in header and "seed" in header


@pytest.mark.parametrize("dim, periodic", [(2, (True, True)), (3, (True, False, True)), (2, (False, False))])
def test_placement_kernel_matches_brute_force(dim, periodic):
    import naive

    from contactnet.simulators.lammps._kernels import rsa_place

    rng = np.random.default_rng(dim)
    n = 40
    diam = rng.uniform(0.7, 1.3, n)
    lo = np.zeros(dim)
    hi = np.full(dim, 10.0 if dim == 2 else 5.0)
    uniforms = rng.random((20 * n, dim))
    want = naive.rsa_place(diam, lo, hi, periodic, uniforms, 500)
    length = hi - lo
    ncell = np.maximum((length // diam.max()).astype(np.int64), 1)
    pos = np.zeros((n, dim))
    head = np.full(int(np.prod(ncell)), -1, dtype=np.int64)
    nxt = np.full(n, -1, dtype=np.int64)
    order = np.argsort(-diam, kind="stable").astype(np.int64)
    # feed the random numbers in two pieces: the kernel resumes where it stopped
    k, u, status = rsa_place(diam, order, lo, length, np.array(periodic, np.int8), ncell, uniforms[:n], 0, 0, 500,
                             pos, head, nxt)
    assert status == 1 and u == n
    rest = uniforms[u:]
    k, u2, status = rsa_place(diam, order, lo, length, np.array(periodic, np.int8), ncell, rest, 0, k, 500, pos,
                              head, nxt)
    assert want is not None and status == 0 and k == n
    assert np.array_equal(pos, want)


def _lammps_under(folder):
    """Process ids of the running processes whose working directory lies under ``folder``."""
    import os

    found = []
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            cwd = os.readlink(entry / "cwd")
            state = (entry / "stat").read_text().rsplit(")", 1)[1].split()[0]
        except OSError:
            continue
        if state != "Z" and cwd.startswith(str(folder)):
            found.append(int(entry.name))
    return found


def test_sigterm_to_a_parallel_lammps_sweep_stops_every_run_and_starts_no_more(runtime, tmp_path):
    """``kill`` of the sweep's parent alone: exit 143, both running LAMMPS stopped, stores marked interrupted,
    and none of the points queued behind them started (before, the workers went on with them, orphaned)."""
    import os
    import signal

    outdir = tmp_path / "sw"
    cmd = [sys.executable, "-m", "contactnet.cli", "--quiet", "sweep", "--engine", "lammps", "--scene",
           "shear2d_inertial", "--grid", "rate=1e-3,2e-3,3e-3,4e-3,5e-3,6e-3", "--set", "n_particles=100",
           "--set", "frame_every=0", "--set", "checkpoint_every=0", "--steps", "50000000", "--outdir", str(outdir),
           "--workers", "2"]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True)
    try:
        deadline = time.monotonic() + 180
        while len(_lammps_under(outdir)) < 2 and time.monotonic() < deadline:
            assert proc.poll() is None, proc.communicate()
            time.sleep(0.5)
        assert len(_lammps_under(outdir)) == 2
        started = sorted(p.name for p in outdir.iterdir() if p.is_dir())
        assert len(started) == 2, started
        os.kill(proc.pid, signal.SIGTERM)
        out, err = proc.communicate(timeout=120)
        assert proc.returncode == 143, err
        assert "Traceback" not in err, err
        deadline = time.monotonic() + 15
        while _lammps_under(outdir) and time.monotonic() < deadline:
            time.sleep(0.2)
        assert _lammps_under(outdir) == []
        time.sleep(1.0)
        assert sorted(p.name for p in outdir.iterdir() if p.is_dir()) == started      # no queued point began
        for name in started:
            with SnapshotStore(outdir / name / "store.h5") as st:
                assert st.metadata["status"] == "interrupted"
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
        for pid in _lammps_under(outdir):
            os.kill(pid, signal.SIGKILL)


# --- interruption and bookkeeping of runs and batches (a review of 18 Dec found each of these) --------------------
def _slow_driver(store):
    """A driver subprocess running the slow tiny shear into ``store`` (it pauses 0.5 s after every frame)."""
    code = ("import sys; from contactnet.simulators.lammps import LammpsSimulation; "
            "sys.path.insert(0, sys.argv[1]); from test_lammps_driver import _Slow, _tiny_shear; "
            "LammpsSimulation(_Slow(**_tiny_shear().to_dict())).run(400000, sys.argv[2], quiet=True, "
            "poll_interval=0.05)")
    return subprocess.Popen([sys.executable, "-c", code, str(Path(__file__).parent), str(store)],
                            stderr=subprocess.PIPE, text=True)


def _wait_for_lammps(driver, work):
    deadline = time.monotonic() + 120
    while not (checkpoints(work) and _lammps_under(work)):
        assert driver.poll() is None and time.monotonic() < deadline, driver.communicate()
        time.sleep(0.05)
    return _lammps_under(work)[0]


@pytest.mark.parametrize("driver_too", [True, False])
def test_sigterm_to_lammps_and_then_the_driver_is_an_interruption(runtime, tmp_path, driver_too):
    """A batch system signals every process of a job; LAMMPS may die before the driver hears of it."""
    import os
    import signal

    store = tmp_path / "run.h5"
    driver = _slow_driver(store)
    try:
        lmp = _wait_for_lammps(driver, tmp_path / "run.h5.lammps")
        os.kill(lmp, signal.SIGTERM)
        if driver_too:
            time.sleep(0.2)                                   # the driver's signal comes a moment later
            driver.send_signal(signal.SIGTERM)
        _, err = driver.communicate(timeout=60)
    finally:
        if driver.poll() is None:
            driver.kill()
            driver.wait()
    with SnapshotStore(store) as st:
        status = st.metadata["status"]
    if driver_too:
        assert driver.returncode == 143 and status == "interrupted", err
    else:                                                     # LAMMPS alone was killed: a failure that says so
        assert driver.returncode != 0 and status == "failed"
        assert "LAMMPS was killed by SIGTERM" in err


def test_a_second_run_on_a_store_being_written_leaves_the_first_alone(runtime, tmp_path):
    store = tmp_path / "run.h5"
    work = tmp_path / "run.h5.lammps"
    driver = _slow_driver(store)
    try:
        _wait_for_lammps(driver, work)
        with pytest.raises(Exception) as info:
            LammpsSimulation(_tiny_shear(), runtime=runtime).run(1000, store, overwrite=True, quiet=True)
        assert "lock" in str(info.value).lower() or "open" in str(info.value).lower(), info.value
        assert (work / "run.json").is_file() and checkpoints(work)      # the first run's files are all there
        assert _lammps_under(work)                                       # and its LAMMPS still runs
    finally:
        driver.terminate()
        driver.communicate(timeout=60)
    assert driver.returncode == 143
    with SnapshotStore(store) as st:
        assert st.metadata["status"] == "interrupted" and len(st) >= 1


def test_checkpoint_pruning_keeps_what_the_store_holds(tmp_path):
    """LAMMPS far ahead of the driver: ingesting checkpoint 300 must not delete the restart files of 200 and 300."""
    from types import SimpleNamespace

    from contactnet.simulators.lammps.driver import _KEEP_RESTARTS, _Ingest

    (tmp_path / "restart").mkdir()
    lines = []
    for step in range(100, 1100, 100):
        (tmp_path / "restart" / f"r{step}.bin").write_text("x")
        lines.append(f"step={step} file=restart/r{step}.bin")
    (tmp_path / "checkpoints.txt").write_text("\n".join(lines) + "\n")
    meta = {}
    store = SimpleNamespace(set_metadata=meta.update, flush=lambda: None)
    _Ingest._checkpoint(SimpleNamespace(work=tmp_path, store=store), "step=300 file=restart/r300.bin")
    left = sorted(int(p.stem[1:]) for p in (tmp_path / "restart").iterdir())
    assert _KEEP_RESTARTS == 2 and left == [200, 300] + list(range(400, 1100, 100))
    assert meta["stored_checkpoint_step"] == 300


def test_resume_refuses_a_gap_when_the_stored_checkpoint_is_gone(runtime, tmp_path):
    cfg = _tiny_shear()
    store = tmp_path / "run.h5"
    sim = LammpsSimulation(cfg, runtime=runtime)
    sim.run(3000, store, quiet=True)
    work = tmp_path / "run.h5.lammps"
    with SnapshotStore(store) as st:
        stored = int(st.metadata["stored_checkpoint_step"])
    for e in checkpoints(work):
        if int(e["step"]) <= stored:
            (work / e["file"]).unlink(missing_ok=True)
    with open(work / "checkpoints.txt", "a") as f:                      # a later one LAMMPS wrote alone
        (work / "restart" / "late.bin").write_text("x")
        f.write(f"step={stored + 50000} file=restart/late.bin\n")
    with pytest.raises(ConfigError, match="gap"):
        sim.run(3000, store, resume=True, quiet=True)


def test_resumable_only_for_an_interrupted_run_of_the_same_configuration(runtime, tmp_path):
    from contactnet.workflows.lammps_runs import _resumable

    cfg = _tiny_shear()
    store = tmp_path / "run.h5"
    LammpsSimulation(cfg, runtime=runtime).run(2000, store, quiet=True)
    work = tmp_path / "run.h5.lammps"
    assert not _resumable(store, work, cfg)                            # completed
    with SnapshotStore(store, "a") as st:
        st.set_metadata({"status": "interrupted"})
    assert _resumable(store, work, cfg)
    assert not _resumable(store, work, cfg.replace(rate=0.02))          # another configuration: start afresh
    assert not _resumable(tmp_path / "none.h5", work, cfg)


def test_done_records_damaged_or_of_another_configuration(tmp_path):
    from contactnet.workflows.lammps_runs import _done_row, _write_done

    done = tmp_path / "done.json"
    record = {"scene": "yield_ms2d", "params": {"L": 3, "Sigma": 0.1, "stiffness": 2000.0}, "steps": 1000}
    assert _done_row(done, record) is None
    done.write_text("")                                                  # cut by a crash
    with pytest.warns(UserWarning, match="done.json is damaged"):
        assert _done_row(done, record) is None
    done.write_text('{"scene": "yield_ms2d"}')
    with pytest.warns(UserWarning, match="KeyError"):
        assert _done_row(done, record) is None
    _write_done(done, record, {"gamma_ms": 0.1}, "ms")
    assert _done_row(done, record) == {"gamma_ms": 0.1}
    other = dict(record, params=dict(record["params"], stiffness=5000.0), steps=2000)
    with pytest.raises(ConfigError, match=r"stiffness=2000.0 \(now 5000.0\); steps=1000 \(now 2000\)"):
        _done_row(done, other)


def test_yield_ms_batch_refuses_a_packing_compressed_with_other_parameters(runtime, tmp_path):
    from contactnet.workflows.lammps_runs import yield_ms_batch

    out = tmp_path / "yms"
    rows, _ = yield_ms_batch([0.05], [3], 1, out, dim=2, steps=100000)
    assert rows["status_code"].tolist() == [1]
    assert json.loads((out / "L3" / "seed0" / "initial_ms" / "config.json").read_text())["config"]["stiffness"] \
        == 2000.0
    # a new Sigma with another stiffness: the stored packing was not made with it
    with pytest.raises(ConfigError, match=r"compressed with another configuration: stiffness=2000.0 \(now 5000.0\)"):
        yield_ms_batch([0.1], [3], 1, out, dim=2, steps=100000, params={"stiffness": 5000.0})
    # the finished Sigma with another stiffness: its record differs
    with pytest.raises(ConfigError, match=r"stiffness=None \(now 5000.0\)"):
        yield_ms_batch([0.05], [3], 1, out, dim=2, steps=100000, params={"stiffness": 5000.0})
    # a shear-only change shears the same packing
    rows, _ = yield_ms_batch([0.1], [3], 1, out, dim=2, steps=100000, params={"strain_limit": 1.0})
    with SnapshotStore(out / "L3" / "seed0" / "Sigma0.1.h5") as st:
        assert "started_from" in st.metadata


def test_done_record_matches_grid_values_within_the_folder_names_digits(tmp_path):
    from contactnet.workflows.lammps_runs import _done_row, _write_done

    done = tmp_path / "done.json"
    _write_done(done, {"scene": "yield_ms2d", "params": {"Sigma": 0.031622776601683795}, "steps": 10},
                {"gamma_ms": 0.2}, "ms")
    assert _done_row(done, {"scene": "yield_ms2d", "params": {"Sigma": 0.0316228}, "steps": 10}) == {"gamma_ms": 0.2}
    with pytest.raises(ConfigError, match=r"Sigma=0.03162277660168\d* \(now 0.0317\)"):
        _done_row(done, {"scene": "yield_ms2d", "params": {"Sigma": 0.0317}, "steps": 10})


def test_a_packing_starts_no_further_sigma_once_its_batch_stopped(tmp_path, monkeypatch):
    """Once its pool has stopped early (stop_requested), run_yield_ms_packing returns its rows: no next Sigma."""
    from contactnet.workflows import lammps_runs
    from contactnet.workflows.lammps_runs import YieldMSPackingTask, _write_done, run_yield_ms_packing

    task = YieldMSPackingTask(L=3, repeat=0, seed=0, sigmas=(0.05, 0.1), dim=2, params={}, steps=1000,
                              root=str(tmp_path))
    params = {"L": 3, "Sigma": 0.05, "seed": 0}
    _write_done(tmp_path / "Sigma0.05.done.json", {"scene": "yield_ms2d", "params": params, "steps": 1000},
                {"Sigma": 0.05, "gamma_ms": 0.02, "status_code": 1}, "ms")
    monkeypatch.setattr(lammps_runs, "stop_requested", lambda: True)
    rows = run_yield_ms_packing(task)
    assert [r["Sigma"] for r in rows] == [0.05] and rows[0]["repeat"] == 0
    assert not (tmp_path / "Sigma0.1.h5").exists()
