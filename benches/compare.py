"""`cargo xtask bench`: cablesim against fmpy and libcosim on the same FMUs, measured in one run on this machine.

1. The paper loop (the composite law, 20 s at 1 ms, CableRobot.ssp): cablesim as a whole process recording one
   column; fmpy's Python loop as in the README (the loop only); libcosim on the SSP (simulate_until only).
2. The master's own cost per step: two Passthrough FMUs (y = u, built with our export layer), one Real each way,
   200 000 steps: cablesim's per-step cost (from the difference of a 2 000 000- and a 200 000-step run, so that
   start-up does not count), fmpy's loop, libcosim's simulate_until.
3. cablesim's peak RSS for 2 000 s against 20 s of the paper system, recording the same columns.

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
FMU_DIR = ROOT / "target" / "fmu"
CABLESIM = ROOT / "target" / "release" / "cablesim"
SSP = FMU_DIR / "CableRobot.ssp"
PASSTHROUGH = FMU_DIR / "examples" / "Passthrough.fmu"
NS = 1_000_000_000


def best(runs, measure):
    return min(measure() for _ in range(runs))


def process(args, cwd):
    """Wall time and peak RSS (KiB) of one cablesim process."""
    began = time.perf_counter()
    child = subprocess.Popen([str(CABLESIM), *args], cwd=cwd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    _, status, usage = os.wait4(child.pid, 0)
    elapsed = time.perf_counter() - began
    if status != 0:
        raise SystemExit(f"cablesim {' '.join(args)} failed: {child.stderr.read().decode()}")
    return elapsed, usage.ru_maxrss


class Slave:
    def __init__(self, path, name):
        self.md = read_model_description(str(path))
        self.dir = extract(str(path))
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.fmu = FMU2Slave(guid=self.md.guid, unzipDirectory=self.dir, modelIdentifier=self.md.coSimulation.modelIdentifier,
                             instanceName=name)
        self.fmu.instantiate()
        self.fmu.setupExperiment(startTime=0.0)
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


def libcosim_paper():
    from libcosimpy.CosimExecution import CosimExecution
    ex = CosimExecution.from_ssp_file(ssp_path=str(SSP), step_size=NS // 1000)
    began = time.perf_counter()
    assert ex.simulate_until(target_time=20 * NS), ex.status()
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


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=5, help="runs of each measurement; the best counts")
    args = parser.parse_args()
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    log_output_level(CosimLogLevel.ERROR)
    work = pathlib.Path(tempfile.mkdtemp(prefix="cablesim-bench-"))
    try:
        for name in ("a", "b"):
            shutil.copy(PASSTHROUGH, work / f"{name}.fmu")
        pair = ["a.fmu", "b.fmu", "--connect", "a.y=b.u", "--connect", "b.y=a.u", "--outputs", "a.y", "--step", "0.001", "--csv", "pair.csv"]
        paper = ["run", str(SSP), "--outputs", "plant.y", "--stop", "20", "--csv", "paper.csv"]
        runs = args.runs
        cablesim_paper = best(runs, lambda: process(paper, work)[0])
        fmpy_paper = best(runs, fmpy_paper_loop)
        cosim_paper = best(runs, libcosim_paper)
        short, long = 200_000, 2_000_000
        t_short = best(runs, lambda: process(["run", *pair, "--stop", str(short / 1000)], work)[0])
        t_long = best(runs, lambda: process(["run", *pair, "--stop", str(long / 1000)], work)[0])
        cablesim_step = (t_long - t_short) / (long - short)
        fmpy_step = best(runs, lambda: fmpy_pair_loop(short)) / short
        cosim_step = best(runs, lambda: libcosim_pair(short)) / short
        rss_20 = min(process(["run", str(SSP), "--stop", "20", "--csv", "rss.csv"], work)[1] for _ in range(3))
        rss_2000 = min(process(["run", str(SSP), "--stop", "2000", "--csv", "rss.csv"], work)[1] for _ in range(2))
    finally:
        shutil.rmtree(work, ignore_errors=True)

    print(f"cablesim benchmark, {time.strftime('%Y-%m-%d')}, {platform.processor() or platform.machine()}, "
          f"{os.cpu_count()} cores, Python {platform.python_version()}, best of {runs}\n")
    print("| what | cablesim | fmpy | libcosim | fmpy / cablesim | libcosim / cablesim |")
    print("|---|---|---|---|---|---|")
    print(f"| paper loop, 20 s at 1 ms (cablesim: whole process, one column) | {cablesim_paper:.3f} s | {fmpy_paper:.3f} s | "
          f"{cosim_paper:.3f} s | {fmpy_paper / cablesim_paper:.1f}x | {cosim_paper / cablesim_paper:.1f}x |")
    print(f"| master's cost per step, two Passthrough FMUs, one Real each way | {cablesim_step * 1e6:.3f} us | {fmpy_step * 1e6:.2f} us | "
          f"{cosim_step * 1e6:.2f} us | {fmpy_step / cablesim_step:.0f}x | {cosim_step / cablesim_step:.0f}x |")
    print(f"\ncablesim peak RSS, paper system, every output recorded: {rss_20 / 1024:.1f} MiB for 20 s, "
          f"{rss_2000 / 1024:.1f} MiB for 2 000 s ({(rss_2000 / rss_20 - 1) * 100:+.1f} %)")


if __name__ == "__main__":
    sys.exit(main())
