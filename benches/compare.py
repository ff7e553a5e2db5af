"""`cargo xtask bench`: cablesim against fmpy, libcosim and ecos on the same FMUs, measured in one run on this machine.

1. The paper loop (the composite law, 20 s at 1 ms, CableRobot.ssp): cablesim as a whole process recording one
   column; fmpy's Python loop as in the README (the loop only); libcosim on the SSP (simulate_until only); ecos
   (ecospy) on the SSP (step_until only).
   The drives system (CableRobotWithDrives.ssp: controller at 1 ms, drives and plant at 0.1 ms, 20 s): cablesim
   and libcosim multi-rate from the file's annotations; fmpy's simulate_ssp and ecos, which have one rate, at 0.1 ms.
2. The master's own cost per step: two Passthrough FMUs (y = u, built with our export layer), one Real each way,
   200 000 steps: cablesim's per-step cost (from the difference of a 2 000 000- and a 200 000-step run, so that
   start-up does not count), fmpy's loop, libcosim's simulate_until.
   The cost over the physics: examples/physics_loop.rs runs the same loop in Rust with no FMI (the plant's
   Dormand-Prince step, its outputs, the composite law); cablesim's per-step cost through both FMUs is a 200 s
   run's time less a one-step run's, over its 200 000 steps, against the physics over the same 200 s; the ratio
   is what the FMI layer and the master add. The same per-step cost through the FMI 3.0 FMUs (the SSP's
   structure and parameters with target/fmu/fmi3's FMUs, put together here): FMI 3.0 against FMI 2.0.
   Start-up: a one-step run of CableRobot.ssp against `cablesim --version`, with the unpack cache warm (as every
   run after the first) and off (every archive unpacked to a temporary folder, as before the cache).
3. cablesim's peak RSS (its VmHWM) for 2 000 s against 20 s of the paper system, recording the same columns.
4. A sweep of the 20 s paper scenario (composite law, m and K uncertain): `cablesim sweep` on both cores in runs
   per second; the same runs the way an fmpy user would write them (FMU2Slave loops in two processes); and the
   Dask package on a LocalCluster of one and of two worker processes.

Each figure is the best of several runs (the machine is shared; libcosim's worker threads vary most). Timings
belong here, never in tests."""

import argparse
import os
import pathlib
import platform
import shutil
import subprocess
import sys
import tempfile
import time

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

ROOT = pathlib.Path(__file__).resolve().parents[1]
TARGET = ROOT / os.environ.get("CARGO_TARGET_DIR", "target")
FMU_DIR = TARGET / "fmu"
CABLESIM = TARGET / "release" / "cablesim"
PHYSICS = TARGET / "release" / "examples" / "physics_loop"
SSP = FMU_DIR / "CableRobot.ssp"
DRIVES = FMU_DIR / "CableRobotWithDrives.ssp"
PASSTHROUGH = FMU_DIR / "examples" / "Passthrough.fmu"
NS = 1_000_000_000


def best(runs, measure):
    return min(measure() for _ in range(runs))


def process(args, cwd, memory=False, binary=None):
    """Wall time of one cablesim process, and with `memory` its peak RSS (KiB).

    The peak is the child's own VmHWM, read from /proc while it runs (so that run's time is not a timing):
    wait4's ru_maxrss would report this Python process's size at the fork instead, as Linux carries the parent's
    high-water mark across fork and exec."""
    # A CSV left by the previous run is removed first: replacing a file costs the filesystem a millisecond or
    # more of freeing its blocks, which is no part of the run being measured.
    if "--csv" in args:
        (pathlib.Path(cwd) / args[args.index("--csv") + 1]).unlink(missing_ok=True)
    began = time.perf_counter()
    child = subprocess.Popen([str(binary or CABLESIM), *args], cwd=cwd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    if not memory:
        child.wait()
        elapsed = time.perf_counter() - began
        if child.returncode != 0:
            raise SystemExit(f"cablesim {' '.join(args)} failed: {child.stderr.read().decode()}")
        return elapsed, None
    peak = 0
    status_file = pathlib.Path(f"/proc/{child.pid}/status")
    while child.poll() is None:
        try:
            for line in status_file.read_text().splitlines():
                if line.startswith("VmHWM:"):
                    peak = max(peak, int(line.split()[1]))
        except (FileNotFoundError, ProcessLookupError, ValueError):
            pass
        time.sleep(0.002)
    elapsed = time.perf_counter() - began
    if child.returncode != 0:
        raise SystemExit(f"cablesim {' '.join(args)} failed: {child.stderr.read().decode()}")
    return elapsed, peak


class Slave:
    def __init__(self, path, name, parameters=None):
        self.md = read_model_description(str(path))
        self.dir = extract(str(path))
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.fmu = FMU2Slave(guid=self.md.guid, unzipDirectory=self.dir, modelIdentifier=self.md.coSimulation.modelIdentifier,
                             instanceName=name)
        self.fmu.instantiate()
        self.fmu.setupExperiment(startTime=0.0)
        for n, v in (parameters or {}).items():
            if isinstance(v, int):
                self.fmu.setInteger([self.vr[n]], [v])
            else:
                self.fmu.setReal([self.vr[n]], [v])
        self.fmu.enterInitializationMode()
        self.fmu.exitInitializationMode()

    def close(self):
        self.fmu.terminate()
        self.fmu.freeInstance()
        shutil.rmtree(self.dir, ignore_errors=True)


def fmpy_paper_loop():
    """The README's loop: measure, actuate, step; only the loop is timed."""
    p, c = Slave(FMU_DIR / "CableRobotPlant.fmu", "plant"), Slave(FMU_DIR / "CableRobotController.fmu", "controller")
    meas = ["x", "y", "phi", "vx", "vy", "omega"] + [f"L{k}dot[{i}]" for k in (1, 2) for i in range(1, 5)]
    u = [f"u[{i}]" for i in range(1, 5)]
    pm, cm, cu, pu = [p.vr[n] for n in meas], [c.vr[n] for n in meas], [c.vr[n] for n in u], [p.vr[n] for n in u]
    began = time.perf_counter()
    for k in range(20000):
        c.fmu.setReal(cm, p.fmu.getReal(pm))
        p.fmu.setReal(pu, c.fmu.getReal(cu))
        p.fmu.doStep(k * 1e-3, 1e-3)
        c.fmu.doStep(k * 1e-3, 1e-3)
    elapsed = time.perf_counter() - began
    y = p.fmu.getReal([p.vr["y"]])[0]
    assert abs(y - 0.4) < 2e-3, y
    p.close()
    c.close()
    return elapsed


def fmpy_robot_loop(robot, steps, cables, plant_parameters=None):
    """The same loop over a spatial robot's FMUs (built from robots/<robot>.toml): 13 + 2 m measurements, m torques."""
    folder = FMU_DIR / robot
    p = Slave(folder / f"{robot}_plant.fmu", "plant", plant_parameters)
    c = Slave(folder / f"{robot}_controller.fmu", "controller")
    pose = ["x", "y", "z", "qw", "qx", "qy", "qz", "vx", "vy", "vz", "wx", "wy", "wz"]
    meas = pose + [f"L{k}dot[{i}]" for k in (1, 2) for i in range(1, cables + 1)]
    u = [f"u[{i}]" for i in range(1, cables + 1)]
    pm, cm, cu, pu = [p.vr[n] for n in meas], [c.vr[n] for n in meas], [c.vr[n] for n in u], [p.vr[n] for n in u]
    began = time.perf_counter()
    for k in range(steps):
        c.fmu.setReal(cm, p.fmu.getReal(pm))
        p.fmu.setReal(pu, c.fmu.getReal(cu))
        p.fmu.doStep(k * 1e-3, 1e-3)
        c.fmu.doStep(k * 1e-3, 1e-3)
    elapsed = time.perf_counter() - began
    z = p.fmu.getReal([p.vr["z"]])[0]
    assert abs(z - 1.0) < 1e-2, z
    p.close()
    c.close()
    return elapsed


def fmpy_pair_loop(steps):
    a, b = Slave(PASSTHROUGH, "a"), Slave(PASSTHROUGH, "b")
    u, y = [a.vr["u"]], [a.vr["y"]]
    began = time.perf_counter()
    for k in range(steps):
        b.fmu.setReal(u, a.fmu.getReal(y))
        a.fmu.setReal(u, b.fmu.getReal(y))
        a.fmu.doStep(k * 1e-3, 1e-3)
        b.fmu.doStep(k * 1e-3, 1e-3)
    elapsed = time.perf_counter() - began
    a.close()
    b.close()
    return elapsed


def paper_run(ssp, stop, csv):
    """The arguments of a cablesim run of the paper system `ssp` for `stop` seconds, recording plant.y into `csv`."""
    return ["run", str(ssp), "--outputs", "plant.y", "--stop", str(stop), "--csv", csv]


def fmi3_paper_system(work):
    """CableRobot.ssp with its FMI 3.0 FMUs (the same binaries, FMI 3.0 descriptions): an SSP folder in `work`."""
    import zipfile
    root = work / "CableRobot3"
    with zipfile.ZipFile(SSP) as ssp:
        ssp.extractall(root)
    for fmu in (root / "resources").glob("*.fmu"):
        shutil.copy(FMU_DIR / "fmi3" / fmu.name, fmu)
    return root


def physics_loop(runs, stop):
    """Best wall time of `stop` seconds of the paper loop with no FMI (examples/physics_loop.rs), in seconds: one
    run per process, as each cablesim run is one process (a loop repeated in one process runs faster from the
    second time on)."""
    def once():
        out = subprocess.run([str(PHYSICS), "--runs", "1", "--stop", str(stop)], check=True, capture_output=True, text=True).stdout
        seconds, steps = out.split()
        assert int(steps) == round(stop * 1000), out
        return float(seconds)
    return best(runs, once)


def inprocess_paper():
    """The paper loop through cablesim's library in this Python process (the cablerobot wheel's cablesim.run), the
    run alone timed as libcosim's is: the system opened, run and recorded (plant.y)."""
    import cablesim
    began = time.perf_counter()
    result, status = cablesim.run(str(SSP), outputs=["plant.y"])
    elapsed = time.perf_counter() - began
    assert status["complete"] and abs(result["plant.y"][-1] - 0.4) < 2e-3, result["plant.y"][-1]
    return elapsed


def libcosim_paper():
    from libcosimpy.CosimExecution import CosimExecution
    ex = CosimExecution.from_ssp_file(ssp_path=str(SSP), step_size=NS // 1000)
    began = time.perf_counter()
    assert ex.simulate_until(target_time=20 * NS), ex.status()
    return time.perf_counter() - began


def libcosim_drives():
    from libcosimpy.CosimExecution import CosimExecution
    ex = CosimExecution.from_ssp_file(ssp_path=str(DRIVES))
    began = time.perf_counter()
    assert ex.simulate_until(target_time=20 * NS), ex.status()
    return time.perf_counter() - began


def ecos_run(ssp, step):
    """ecospy on an SSP at one step, step_until alone timed. Its libecosc.so links libtbb.so.12 without declaring
    it: the bench's requirements install the tbb wheel, whose library is loaded here first for the loader to find."""
    import ctypes
    ctypes.CDLL(str(pathlib.Path(sys.prefix) / "lib" / "libtbb.so.12"), mode=ctypes.RTLD_GLOBAL)
    from ecospy.EcosSimulation import EcosSimulation
    from ecospy.lib import EcosLib
    EcosLib.set_log_level("warn")
    sim = EcosSimulation(step_size=step, ssp_path=str(ssp))
    sim.init()
    began = time.perf_counter()
    sim.step_until(20.0)
    elapsed = time.perf_counter() - began
    y = sim.get_real("plant::y")
    sim.terminate()
    assert abs(y - 0.4) < 2e-3, y
    return elapsed


def fmpy_drives():
    from fmpy.ssp.simulation import simulate_ssp
    began = time.perf_counter()
    simulate_ssp(str(DRIVES), stop_time=20.0, step_size=1e-4)
    return time.perf_counter() - began


def libcosim_pair(steps):
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimSlave import CosimLocalSlave
    ex = CosimExecution.from_step_size(step_size=NS // 1000)
    a = ex.add_local_slave(CosimLocalSlave(fmu_path=str(PASSTHROUGH), instance_name="a"))
    b = ex.add_local_slave(CosimLocalSlave(fmu_path=str(PASSTHROUGH), instance_name="b"))
    vr = {v.name: v.valueReference for v in read_model_description(str(PASSTHROUGH)).modelVariables}
    assert ex.connect_real_variables(a, vr["y"], b, vr["u"]) == 0
    assert ex.connect_real_variables(b, vr["y"], a, vr["u"]) == 0
    began = time.perf_counter()
    assert ex.simulate_until(target_time=steps * NS // 1000), ex.status()
    return time.perf_counter() - began


SWEEP = """
include = "{paper}"
system = "{ssp}"
stop = 20.0
stop_when = "diverged_at"
seed = 3
samples = {samples}
fixed = {{ "controller.corrective" = true }}

[[parameter]]
name = "plant.m"
relative = true
distribution = "uniform"
low = 0.8
high = 1.2

[[parameter]]
name = "plant.K"
relative = true
distribution = "uniform"
low = 0.5
high = 2.0
"""


def fmpy_run(values):
    """One sweep run as an fmpy user writes it: both FMUs instantiated, the plant's m and K set, 20 s at 1 ms."""
    m, k = values
    p, c = Slave(FMU_DIR / "CableRobotPlant.fmu", "plant", {"m": m, "K": k}), Slave(FMU_DIR / "CableRobotController.fmu", "controller")
    meas = ["x", "y", "phi", "vx", "vy", "omega"] + [f"L{j}dot[{i}]" for j in (1, 2) for i in range(1, 5)]
    u = [f"u[{i}]" for i in range(1, 5)]
    pm, cm, cu, pu = [p.vr[n] for n in meas], [c.vr[n] for n in meas], [c.vr[n] for n in u], [p.vr[n] for n in u]
    worst = 0.0
    for step in range(20000):
        c.fmu.setReal(cm, p.fmu.getReal(pm))
        p.fmu.setReal(pu, c.fmu.getReal(cu))
        p.fmu.doStep(step * 1e-3, 1e-3)
        c.fmu.doStep(step * 1e-3, 1e-3)
        if step >= 5000:
            worst = max(worst, abs(c.fmu.getReal([c.vr["e_y"]])[0]))
    p.close()
    c.close()
    return worst


def cablesim_sweep_rate(work, samples, runs, root=ROOT, target=TARGET, label="sweep"):
    """Runs per second of `cablesim sweep` of the paper scenario on both cores, for the checkout at `root`."""
    spec = work / f"{label}.toml"
    ssp = target / "fmu" / "CableRobot.ssp"
    spec.write_text(SWEEP.format(paper=root / "examples" / "paper" / "paper.toml", ssp=ssp, samples=samples))
    binary = target / "release" / "cablesim"
    out = work / label
    return samples / best(runs, lambda: process(["sweep", str(spec), "--out", str(out), "--no-plots"], work, binary=binary)[0])


def baseline(checkout, work, runs, samples):
    """The paper loop, a one-step run and the sweep with another checkout's build (its target/: `cargo xtask fmu`
    and a release cablesim), measured in this run: what this change gained on this machine."""
    target = checkout / "target"
    binary = target / "release" / "cablesim"
    ssp = target / "fmu" / "CableRobot.ssp"
    paper = best(runs, lambda: process(paper_run(ssp, 20, "b.csv"), work, binary=binary)[0])
    one = best(max(runs, 15), lambda: process(paper_run(ssp, 0.001, "b1.csv"), work, binary=binary)[0])
    sweep = cablesim_sweep_rate(work, samples, runs, root=checkout, target=target, label="baseline-sweep")
    return paper, one, sweep


def sweep_rates(work, samples, runs):
    """Runs per second: cablesim sweep on both cores, fmpy in two processes, Dask on one and two workers."""
    import multiprocessing

    from dask.distributed import Client, LocalCluster

    import cablerobot_dask

    spec = work / "sweep.toml"
    spec.write_text(SWEEP.format(paper=ROOT / "examples" / "paper" / "paper.toml", ssp=SSP, samples=samples))
    rate = cablesim_sweep_rate(work, samples, runs)
    draws = [(2.5 * (0.8 + 0.4 * (k % 7) / 6), 1000.0 * (0.5 + 1.5 * (k % 5) / 4)) for k in range(samples)]
    began = time.perf_counter()
    with multiprocessing.get_context("spawn").Pool(2) as pool:
        pool.map(fmpy_run, draws)
    fmpy_seconds = time.perf_counter() - began
    dask_seconds = {}
    for workers in (1, 2):
        with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, Client(cluster) as client:
            def once():
                began = time.perf_counter()
                cablerobot_dask.sweep(spec, client, work / f"dask{workers}", cablesim=str(CABLESIM), chunk_size=max(1, samples // (4 * workers)))
                return time.perf_counter() - began
            dask_seconds[workers] = best(max(1, runs // 2), once)
    return rate, samples / fmpy_seconds, samples / dask_seconds[1], samples / dask_seconds[2]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=5, help="runs of each measurement; the best counts")
    parser.add_argument("--sweep-samples", type=int, default=200, help="runs of the sweep measurement")
    parser.add_argument("--baseline", type=pathlib.Path, help="another checkout, built (cargo xtask fmu and a release "
                        "cablesim), to measure against in the same run")
    args = parser.parse_args()
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    log_output_level(CosimLogLevel.ERROR)
    work = pathlib.Path(tempfile.mkdtemp(prefix="cablesim-bench-"))
    try:
        for name in ("a", "b"):
            shutil.copy(PASSTHROUGH, work / f"{name}.fmu")
        pair = ["a.fmu", "b.fmu", "--connect", "a.y=b.u", "--connect", "b.y=a.u", "--outputs", "a.y", "--step", "0.001", "--csv", "pair.csv"]
        paper = paper_run(SSP, 20, "paper.csv")
        runs = args.runs
        cablesim_paper = best(runs, lambda: process(paper, work)[0])
        one_step = paper_run(SSP, 0.001, "one.csv")
        startup_runs = max(runs, 15)
        version = best(startup_runs, lambda: process(["--version"], work)[0])
        process(one_step, work)  # fills the unpack cache if it is cold
        one_step_warm = best(startup_runs, lambda: process(one_step, work)[0])
        one_step_cold = best(startup_runs, lambda: process(["--cache", "off", *one_step], work)[0])
        # Per step over 200 s of the scenario (the first 20 s and their transients included in both), so that
        # a millisecond of noise in a run is a twentieth of what it would be over 20 s.
        long_paper = paper_run(SSP, 200, "long.csv")
        physics_step = physics_loop(runs, 200) / 200000
        through_step = (best(runs, lambda: process(long_paper, work)[0]) - one_step_warm) / 200000
        ssp3 = fmi3_paper_system(work)
        process(paper_run(ssp3, 0.001, "one3.csv"), work)  # fills the unpack cache
        one_step3 = best(startup_runs, lambda: process(paper_run(ssp3, 0.001, "one3.csv"), work)[0])
        through_step3 = (best(runs, lambda: process(paper_run(ssp3, 200, "long3.csv"), work)[0]) - one_step3) / 200000
        fmpy_paper = best(runs, fmpy_paper_loop)
        # The spatial 8-cable robot through its FMUs (IPAnema 1, its 12 s scenario at 1 ms), beside the planar loop.
        ipanema = FMU_DIR / "ipanema1" / "ipanema1.ssp"
        process(["run", str(ipanema), "--stop", "0.001", "--outputs", "plant.z", "--csv", "ip1.csv"], work)
        ipanema_one = best(startup_runs, lambda: process(["run", str(ipanema), "--stop", "0.001", "--outputs", "plant.z", "--csv", "ip1.csv"], work)[0])
        cablesim_ipanema = best(runs, lambda: process(["run", str(ipanema), "--outputs", "plant.z", "--csv", "ip.csv"], work)[0])
        ipanema_step = (cablesim_ipanema - ipanema_one) / 12000
        fmpy_ipanema = best(min(runs, 3), lambda: fmpy_robot_loop("ipanema1", 12000, 8))
        # The same with the plant's integration made cheap (RK4, one step per millisecond: stable, as the stiffest
        # mode is near 250 rad/s), so that what is left is mostly the masters' own cost and the law's.
        cheap = {"solver": 1, "solver_step": 1e-3}
        cheap_args = [a for n, v in cheap.items() for a in ("--set", f"plant.{n}={v}")]
        cablesim_cheap = best(runs, lambda: process(["run", str(ipanema), *cheap_args, "--outputs", "plant.z", "--csv", "ipc.csv"], work)[0])
        fmpy_cheap = best(min(runs, 3), lambda: fmpy_robot_loop("ipanema1", 12000, 8, cheap))
        cosim_paper = best(runs, libcosim_paper)
        inprocess = best(runs, inprocess_paper)
        cablesim_drives = best(runs, lambda: process(["run", str(DRIVES), "--outputs", "plant.y", "--csv", "drives.csv"], work)[0])
        # The slow ones twice: fmpy's loop takes about half a minute.
        fmpy_drives_time = best(min(runs, 2), fmpy_drives)
        cosim_drives = best(min(runs, 2), libcosim_drives)
        ecos_paper = best(runs, lambda: ecos_run(SSP, 1e-3))
        ecos_drives = best(min(runs, 2), lambda: ecos_run(DRIVES, 1e-4))
        short, long = 200_000, 2_000_000
        t_short = best(runs, lambda: process(["run", *pair, "--stop", str(short / 1000)], work)[0])
        t_long = best(runs, lambda: process(["run", *pair, "--stop", str(long / 1000)], work)[0])
        cablesim_step = (t_long - t_short) / (long - short)
        fmpy_step = best(runs, lambda: fmpy_pair_loop(short)) / short
        cosim_step = best(runs, lambda: libcosim_pair(short)) / short
        rss_20 = max(process(["run", str(SSP), "--stop", "20", "--csv", "rss.csv"], work, memory=True)[1] for _ in range(3))
        rss_2000 = max(process(["run", str(SSP), "--stop", "2000", "--csv", "rss.csv"], work, memory=True)[1] for _ in range(2))
        sweep_cablesim, sweep_fmpy, sweep_dask1, sweep_dask2 = sweep_rates(work, args.sweep_samples, min(runs, 3))
        before = baseline(args.baseline.resolve(), work, runs, args.sweep_samples) if args.baseline else None
    finally:
        shutil.rmtree(work, ignore_errors=True)

    print(f"cablesim benchmark, {time.strftime('%Y-%m-%d')}, {platform.processor() or platform.machine()}, "
          f"{os.cpu_count()} cores, Python {platform.python_version()}, best of {runs}\n")
    print("| what | cablesim | fmpy | libcosim | ecos | fmpy / cablesim | libcosim / cablesim | ecos / cablesim |")
    print("|---|---|---|---|---|---|---|---|")
    print(f"| paper loop in Python's process, cablesim.run (the wheel) | {inprocess:.3f} s | {fmpy_paper:.3f} s | "
          f"{cosim_paper:.3f} s | {ecos_paper:.3f} s | {fmpy_paper / inprocess:.1f}x | {cosim_paper / inprocess:.1f}x | "
          f"{ecos_paper / inprocess:.1f}x |")
    print(f"| paper loop, 20 s at 1 ms (cablesim: whole process, one column) | {cablesim_paper:.3f} s | {fmpy_paper:.3f} s | "
          f"{cosim_paper:.3f} s | {ecos_paper:.3f} s | {fmpy_paper / cablesim_paper:.1f}x | {cosim_paper / cablesim_paper:.1f}x | "
          f"{ecos_paper / cablesim_paper:.1f}x |")
    print(f"| spatial robot (IPAnema 1, 8 cables), 12 s at 1 ms | {cablesim_ipanema:.3f} s | {fmpy_ipanema:.3f} s | | | "
          f"{fmpy_ipanema / cablesim_ipanema:.1f}x | | |")
    print(f"| the same, the plant integrating by RK4 at 1 ms (the masters' and the law's cost) | {cablesim_cheap:.3f} s | "
          f"{fmpy_cheap:.3f} s | | | {fmpy_cheap / cablesim_cheap:.1f}x | | |")
    print(f"| drives system, 20 s: controller 1 ms, drives and plant 0.1 ms (fmpy, ecos: all at 0.1 ms) | {cablesim_drives:.3f} s | "
          f"{fmpy_drives_time:.3f} s | {cosim_drives:.3f} s | {ecos_drives:.3f} s | {fmpy_drives_time / cablesim_drives:.1f}x | "
          f"{cosim_drives / cablesim_drives:.1f}x | {ecos_drives / cablesim_drives:.1f}x |")
    print(f"| master's cost per step, two Passthrough FMUs, one Real each way | {cablesim_step * 1e6:.3f} us | {fmpy_step * 1e6:.2f} us | "
          f"{cosim_step * 1e6:.2f} us | | {fmpy_step / cablesim_step:.0f}x | {cosim_step / cablesim_step:.0f}x | |")
    print("\nthe cost over the physics, and start-up (cablesim alone):\n")
    print("| what | time | against |")
    print("|---|---|---|")
    print(f"| the paper loop's physics alone, per step (no FMI: plant step, outputs, law) | {physics_step * 1e6:.3f} us | |")
    print(f"| the same through both FMUs in cablesim, per step | {through_step * 1e6:.3f} us | "
          f"FMI and master add {(through_step / physics_step - 1) * 100:.0f} % of the physics |")
    print(f"| the same through the FMI 3.0 FMUs, per step | {through_step3 * 1e6:.3f} us | "
          f"{(through_step3 / through_step - 1) * 100:+.0f} % against FMI 2.0 |")
    print(f"| the spatial 8-cable loop through its FMUs in cablesim, per step | {ipanema_step * 1e6:.3f} us | "
          f"{ipanema_step / through_step:.1f}x the planar loop's |")
    print(f"| `cablesim --version` (an empty process) | {version * 1e3:.2f} ms | |")
    print(f"| one-step run of CableRobot.ssp, unpack cache warm | {one_step_warm * 1e3:.2f} ms | "
          f"{(one_step_warm - version) * 1e3:.2f} ms more than an empty process |")
    print(f"| the same, cache off (every archive unpacked) | {one_step_cold * 1e3:.2f} ms | "
          f"{(one_step_cold - version) * 1e3:.2f} ms more |")
    if before:
        base_paper, base_one, base_sweep = before
        print(f"\nagainst {args.baseline} (its build, measured in this run):\n")
        print("| what | before | now | now / before |")
        print("|---|---|---|---|")
        print(f"| paper loop, 20 s, whole process | {base_paper:.3f} s | {cablesim_paper:.3f} s | {base_paper / cablesim_paper:.2f}x faster |")
        print(f"| one-step run of CableRobot.ssp | {base_one * 1e3:.2f} ms | {one_step_warm * 1e3:.2f} ms | {base_one / one_step_warm:.2f}x faster |")
        print(f"| sweep, runs per second | {base_sweep:.1f} | {sweep_cablesim:.1f} | {sweep_cablesim / base_sweep:.2f}x |")
    print(f"\ncablesim peak RSS, paper system, every output recorded: {rss_20 / 1024:.1f} MiB for 20 s, "
          f"{rss_2000 / 1024:.1f} MiB for 2 000 s ({(rss_2000 / rss_20 - 1) * 100:+.1f} %)")
    print(f"\nsweep of {args.sweep_samples} runs of the 20 s paper scenario (runs per second, both cores):\n")
    print("| cablesim sweep | fmpy, two processes | Dask, 1 worker | Dask, 2 workers | cablesim / fmpy | Dask 2 / Dask 1 | Dask 2 / cablesim |")
    print("|---|---|---|---|---|---|---|")
    print(f"| {sweep_cablesim:.1f} | {sweep_fmpy:.2f} | {sweep_dask1:.1f} | {sweep_dask2:.1f} | {sweep_cablesim / sweep_fmpy:.0f}x | "
          f"{sweep_dask2 / sweep_dask1:.2f}x | {sweep_dask2 / sweep_cablesim:.2f} |")


if __name__ == "__main__":
    sys.exit(main())
