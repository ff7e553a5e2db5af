"""What other tools' FMUs need of cablesim, checked against fmpy: a model that asks to end the simulation (the
export crate's Stair, as the Reference FMUs' Stair does) ends the run normally with the row at that time, in
both standards and both interfaces, as fmpy records it; an output that turns NaN (a third-party pythonfmu FMU)
ends the run with an error naming it unless --allow-nonfinite."""

import pathlib
import re
import subprocess
import sys

import numpy as np
import pytest
from fmpy import simulate_fmu

from conftest import FMU_DIR
from test_master import HERE, libpython, read_csv


def stair(standard):
    path = FMU_DIR / ("examples" if standard == "2.0" else "fmi3/examples") / "Stair.fmu"
    if not path.exists():
        pytest.fail(f"{path} is missing: run `cargo xtask fmu` first")
    return str(path)


@pytest.mark.parametrize("standard", ["2.0", "3.0"])
@pytest.mark.parametrize("interface", ["CoSimulation", "ModelExchange"])
def test_a_model_that_ends_the_simulation_ends_the_run_as_fmpy_ends_it(cablesim, tmp_path, standard, interface):
    fmu = stair(standard)
    args = [cablesim, "run", fmu, "--stop", "10", "--step", "0.2", "--csv", "r.csv"]
    if interface == "ModelExchange":
        args += ["--model-exchange", "Stair"]
    result = subprocess.run(args, capture_output=True, text=True, cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    assert result.stderr.count("Stair ended the simulation at t = 9") == 1, result.stderr
    header, ours = read_csv(tmp_path / "r.csv")
    assert header == ["time", "counter"] and ours[-1].tolist() == [9.0, 10.0]
    reference = simulate_fmu(fmu, fmi_type=interface, stop_time=10.0, step_size=0.2, output_interval=0.2)
    assert reference["time"][-1] == pytest.approx(9.0)
    # fmpy's model-exchange loop records an event's time before the event and ends on terminateSimulation
    # without the row after it: its last counter is the 9 before the event at 9 s, where cablesim records the
    # model as the event left it, 10, as in co-simulation (and the Reference FMUs' Stair_out.csv).
    assert reference["counter"][-1] == (10 if interface == "CoSimulation" else 9)
    # fmpy records event times twice (before and after) in model exchange: compare where both have a row, the
    # value after any event there.
    for t, counter in ours[:-1]:
        at = np.nonzero(np.abs(reference["time"] - t) < 1e-9)[0]
        assert len(at) >= 1 and reference["counter"][at[-1]] == counter, t


def test_an_output_that_is_not_finite_ends_the_run_naming_it_unless_allowed(cablesim, tmp_path):
    pythonfmu = pathlib.Path(sys.executable).parent / "pythonfmu"
    subprocess.run([str(pythonfmu), "build", "-f", str(HERE / "models" / "Oscillator.py"), "-d", str(tmp_path)],
                   check=True, capture_output=True)
    lib = libpython()
    # A spring this stiff overflows within a few explicit Euler sub-steps: x becomes inf, then NaN.
    base = [cablesim, "run", str(tmp_path / "Oscillator.fmu"), "--set", "k=1e300", "--stop", "1", "--step", "0.01",
            "--preload", str(lib), "--csv", "r.csv"]
    result = subprocess.run(base, capture_output=True, text=True, cwd=tmp_path)
    assert result.returncode == 1, result.stderr
    assert re.search(r"\bx is (NaN|inf|-inf) at t = 0\.\d+ ", result.stderr), result.stderr
    assert "--allow-nonfinite" in result.stderr and not (tmp_path / "r.csv").exists()
    _, kept = read_csv(tmp_path / "r.incomplete.csv")
    assert len(kept) >= 1 and np.all(np.isfinite(kept)), "the rows before it are kept, all finite"
    allowed = subprocess.run(base + ["--allow-nonfinite"], capture_output=True, text=True, cwd=tmp_path)
    assert allowed.returncode == 0, allowed.stderr
    _, rows = read_csv(tmp_path / "r.csv")
    assert len(rows) == 101 and not np.all(np.isfinite(rows))


@pytest.mark.parametrize("standard", ["2.0", "3.0"])
def test_a_stiff_model_exchange_fmu_runs_with_bdf_as_fmpy_runs_it_with_cvode(cablesim, tmp_path, standard):
    """Robertson's kinetics (the export crate's stiff example, as the Reference FMUs' Roberts is) with
    --solver bdf against fmpy's CVODE (BDF too) at the same tolerance: every output at every point."""
    path = FMU_DIR / ("examples" if standard == "2.0" else "fmi3/examples") / "Robertson.fmu"
    args = [cablesim, "run", str(path), "--model-exchange", "*", "--solver", "bdf", "--tolerance", "1e-8",
            "--step", "0.4", "--csv", "r.csv"]
    result = subprocess.run(args, capture_output=True, text=True, cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    header, ours = read_csv(tmp_path / "r.csv")
    assert header == ["time", "y1", "y2", "y3"] and ours[-1][0] == 40.0
    reference = simulate_fmu(str(path), fmi_type="ModelExchange", stop_time=40.0, output_interval=0.4,
                             relative_tolerance=1e-8)
    for row in ours:
        at = np.nonzero(np.abs(reference["time"] - row[0]) < 1e-9)[0]
        assert len(at) >= 1, row[0]
        for k, name in enumerate(header[1:], start=1):
            want = reference[name][at[-1]]
            assert abs(row[k] - want) <= 1e-5 * abs(want) + 1e-12, (name, row[0], row[k], want)
