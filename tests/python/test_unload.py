"""Our FMUs free what they hold when they are unloaded: a master that loads, runs and unloads an FMU a thousand
times (fmpy's FMU2Slave / FMU3Slave with freeLibrary, as a tool that opens the FMU per run does) keeps a flat
resident size, and valgrind finds nothing definitely lost in a cablesim run of the paper system."""

import os
import shutil
import subprocess

import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
from fmpy.fmi3 import FMU3Slave

from conftest import FMU_DIR

CYCLES = 1000
# Before the definition was freed at unload a cycle kept about 35 KB (the plant's table, description and
# token); what stays now is the loader's and Python's own bookkeeping, about 0.5 KB a cycle here (the Reference
# FMUs' BouncingBall keeps 2.8 KB in the same loop).
BOUND_PER_CYCLE = 2048


def resident_bytes():
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) * 1024
    raise AssertionError("no VmRSS in /proc/self/status")


@pytest.mark.parametrize("standard", ["2.0", "3.0"])
def test_a_thousand_loads_and_unloads_keep_the_resident_size_flat(tmp_path, standard):
    fmu = str(FMU_DIR / ("CableRobotPlant.fmu" if standard == "2.0" else "fmi3/CableRobotPlant.fmu"))
    md = read_model_description(fmu)
    folder = extract(fmu, unzipdir=str(tmp_path / "plant"))

    def cycle():
        if standard == "2.0":
            s = FMU2Slave(guid=md.guid, unzipDirectory=folder, modelIdentifier=md.coSimulation.modelIdentifier,
                          instanceName="plant")
            s.instantiate()
            s.setupExperiment(startTime=0.0)
        else:
            s = FMU3Slave(guid=md.guid, unzipDirectory=folder, modelIdentifier=md.coSimulation.modelIdentifier,
                          instanceName="plant")
            s.instantiate()
        s.enterInitializationMode()
        s.exitInitializationMode()
        s.doStep(0.0, 1e-3)
        s.terminate()
        s.freeInstance()
        s.freeLibrary()

    for _ in range(50):  # Python's and the allocator's own first growth
        cycle()
    before = resident_bytes()
    for _ in range(CYCLES):
        cycle()
    grown = resident_bytes() - before
    assert grown / CYCLES < BOUND_PER_CYCLE, f"{grown / CYCLES:.0f} bytes kept per load and unload"


def test_valgrind_finds_nothing_definitely_lost_in_a_run_of_the_paper_system(cablesim, cable_robot_ssp, tmp_path):
    valgrind = shutil.which("valgrind")
    if valgrind is None:
        if os.environ.get("CI"):
            pytest.fail("valgrind is missing (.ci/run installs it)")
        pytest.skip("valgrind is not installed here (CI installs it)")
    result = subprocess.run([valgrind, "--leak-check=full", "--errors-for-leak-kinds=definite", "--error-exitcode=9",
                             cablesim, "run", cable_robot_ssp, "--stop", "0.05", "--csv", "r.csv"],
                            capture_output=True, text=True, cwd=tmp_path)
    assert result.returncode == 0, result.stderr[-3000:]
    assert "definitely lost: 0 bytes in 0 blocks" in result.stderr or "no leaks are possible" in result.stderr, \
        result.stderr[-3000:]
