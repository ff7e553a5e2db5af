"""CableRobotWithDrives.ssp (controller at 1 ms; drives and plant at 0.1 ms) in three masters: cablesim, a
hand-written fmpy loop with the same schedule, libcosim (which reads the same OSP step annotations), and
fmpy's simulate_ssp (one rate only, run at the base step)."""

import pathlib
import subprocess
import zipfile

import numpy as np
import pytest
from fmpy.ssp.simulation import simulate_ssp
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
from libcosimpy.CosimObserver import CosimObserver

from schedules import System

STOP = 0.5
FLAGS = {"gauss-seidel": [], "jacobi": ["--jacobi"], "sampled": ["--sampled"]}
IDEAL = {"bandwidth": 1e6, "Vmax": 1e9, "Imax": 1e9}
ERRORS = ["controller.e_x", "controller.e_y", "controller.e_phi"]
TENSIONS = [f"plant.tension[{i}]" for i in range(1, 5)]


def run_cablesim(cablesim, system, tmp_path, *args):
    csv = tmp_path / "run.csv"
    out = subprocess.run([cablesim, "run", str(system), "--csv", str(csv), *args], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    with open(csv) as f:
        names = [n.strip('"') for n in f.readline().strip().split(",")]
    return names, np.loadtxt(csv, delimiter=",", skiprows=1, ndmin=2)


@pytest.mark.parametrize("schedule", list(FLAGS))
def test_multi_rate_run_equals_a_hand_written_loop_with_the_same_schedule(cablesim, with_drives_ssp, tmp_path, schedule):
    loop = System(with_drives_ssp, tmp_path)
    assert [c["decimation"] for c in loop.components] == [10, 1, 1]
    expected = loop.run(STOP, schedule)
    names, rows = run_cablesim(cablesim, with_drives_ssp, tmp_path, "--stop", str(STOP), *FLAGS[schedule])
    assert names == ["time"] + [f'{loop.components[i]["name"]}.{v.name}' for i, v in loop.columns()]
    assert len(names) == 67 and rows.shape == expected.shape == (5001, 67)
    assert np.max(np.abs(rows - expected)) <= 1e-12
    # The controller's torque is held between its steps (every 10 base steps) and moves only at them: after
    # its step (its time and integral), and under Jacobi also in the row of the step (its inputs are set there).
    u = rows[:, names.index("controller.u[1]")]
    i = np.arange(len(u) - 1)
    moves = (i % 10 == 0) | ((schedule == "jacobi") & ((i + 1) % 10 == 0))
    held = np.diff(u)[~moves]
    assert np.all(held == 0.0) and np.any(np.diff(u) != 0.0)


def test_single_rate_run_through_fmpy_equals_cablesims(cablesim, with_drives_ssp, tmp_path):
    # Everything at the base step: fmpy's FMU2Slave driven by the loop above, against cablesim.
    expected = System(with_drives_ssp, tmp_path, steps={"controller": 1e-4}).run(STOP, "gauss-seidel")
    _, rows = run_cablesim(cablesim, with_drives_ssp, tmp_path, "--stop", str(STOP), "--step-of", "controller=1e-4")
    assert np.max(np.abs(rows - expected)) <= 1e-9


def libcosim_run(ssp, stop, names):
    """libcosim on the SSP as written (its OSP annotations give the rates), sampled every millisecond."""
    log_output_level(CosimLogLevel.WARNING)
    ex = CosimExecution.from_ssp_file(ssp_path=ssp)
    observer = CosimObserver.create_last_value()
    ex.add_observer(observer)
    slaves = {s.name.decode(): s.index for s in ex.slave_infos()}
    refs = {n: {v.name.decode(): v.reference for v in ex.slave_variables(i)} for n, i in slaves.items()}
    rows = []
    for k in range(1, round(stop * 1000) + 1):
        assert ex.simulate_until(target_time=k * 1_000_000), ex.status()
        rows.append([observer.last_real_values(slaves[c], [refs[c][v]])[0] for c, v in (n.split(".", 1) for n in names)])
    return np.array(rows)


def test_libcosim_runs_the_same_multi_rate_schedule_as_cablesim_sampled(cablesim, with_drives_ssp, tmp_path):
    names = ["plant.x", "plant.y", "plant.phi", "plant.tension[1]", "drives.u[1]", "drives.current[2]", "controller.u[3]"]
    theirs = libcosim_run(with_drives_ssp, STOP, names)
    _, ours = run_cablesim(cablesim, with_drives_ssp, tmp_path, "--stop", str(STOP), "--sampled", "--outputs", ",".join(names))
    ours = ours[10::10, 1:]
    # libcosim counts time in integer nanoseconds, cablesim as k times the base step: the controller reads its
    # reference trajectory at times that differ by about 1e-16 s. Measured: 1.4e-14 m, 1e-11 N.m.
    assert np.max(np.abs(ours - theirs)) <= 1e-9
    # Under cablesim's default schedule the controller's torques reach the drives computed from the plant of
    # this point, not of the point before (libcosim reads every output before it sets any input): that is the
    # whole difference, 0.13 mm at most in 0.5 s here.
    _, default = run_cablesim(cablesim, with_drives_ssp, tmp_path, "--stop", str(STOP), "--outputs", ",".join(names))
    gap = np.max(np.abs(default[10::10, 1:4] - theirs[:, :3]))
    assert 1e-7 < gap < 1e-3, gap


def test_fmpy_simulate_ssp_is_the_sampled_loop_without_the_initial_exchange(cablesim, with_drives_ssp, tmp_path):
    result = simulate_ssp(with_drives_ssp, stop_time=STOP, step_size=1e-4)
    loop = System(with_drives_ssp, tmp_path, steps={"controller": 1e-4})
    names = [f'{loop.components[i]["name"]}.{v.name}' for i, v in loop.columns()]
    # simulate_ssp starts every connector at 0.0 (no exchange before the first step), adds up its time, and
    # records each row after the step (its time is the step's start).
    expected = loop.run(STOP, "sampled", exchange_at_start=False, accumulate_time=True)
    n = min(len(result), len(expected) - 1)
    compared = [c for c in result.dtype.names[1:] if c in names]
    assert len(compared) == 26  # every connector of the SSD
    for c in compared:
        assert np.max(np.abs(result[c][:n] - expected[1:n + 1, names.index(c) + 1])) <= 1e-9, c
    # What that start costs against cablesim's single-rate sampled run, which exchanges before the first step:
    # the drives start holding 0 N.m, not the controller's first command, for one step.
    _, ours = run_cablesim(cablesim, with_drives_ssp, tmp_path, "--stop", str(STOP), "--sampled", "--step-of", "controller=1e-4")
    first = ours[0, names.index("drives.u[1]") + 1]
    assert result["drives.u[1]"][0] == pytest.approx(0.0, abs=0.05) and abs(first) > 1.0
    pose = [names.index(c) + 1 for c in ("plant.x", "plant.y", "plant.phi")]
    gap = np.max(np.abs(np.column_stack([result[c][:n] for c in ("plant.x", "plant.y", "plant.phi")]) - ours[1:n + 1, pose]))
    assert 1e-9 < gap < 1e-4, gap


def controller_first(ssp, tmp_path):
    """The two-FMU system stepped controller first (the three-FMU system's order): the controller then samples
    the plant at t_k and integrates e(t_k), as a digital controller does."""
    folder = tmp_path / "controller-first"
    with zipfile.ZipFile(ssp) as z:
        z.extractall(folder)
    ssd = folder / "SystemStructure.ssd"
    text = ssd.read_text()
    a, b = text.index('      <ssd:Component name="plant"'), text.index('      <ssd:Component name="controller"')
    end = text.index("    </ssd:Elements>")
    ssd.write_text(text[:a] + text[b:end] + text[a:b] + text[end:])
    return folder


def test_ideal_drives_reproduce_the_two_fmu_paper_loop(cablesim, with_drives_ssp, cable_robot_ssp, tmp_path):
    outputs = ["--outputs", ",".join(ERRORS + TENSIONS)]
    ideal = [a for k, v in IDEAL.items() for a in ("--set", f"drives.{k}={v}")]
    _, three = run_cablesim(cablesim, with_drives_ssp, tmp_path, *outputs, *ideal, "--output-interval", "10")
    _, paper = run_cablesim(cablesim, cable_robot_ssp, tmp_path, *outputs)
    _, reordered = run_cablesim(cablesim, controller_first(cable_robot_ssp, tmp_path), tmp_path, *outputs)
    assert three.shape == paper.shape == (20001, 8)
    settled = paper[:, 0] >= 5.0
    figures = [np.max(np.abs(r[settled, 1:4]), axis=0) for r in (three, paper)]
    # The paper's figures (0.776 / 2.267 / 2.332 mm or mrad), to 1 um: measured 0.3 um.
    assert np.all(np.abs(figures[0] - figures[1]) < 1e-6), figures
    # Step by step, against the two FMUs in the same order: what is left is the 0.16 us lag of a 1 MHz current
    # loop and the drives' 0.1 ms steps. Measured: 3.4e-7 m, 1.9e-8 rad, 1.5e-4 N.
    gap = np.max(np.abs(three[:, 1:] - reordered[:, 1:]), axis=0)
    assert np.all(gap[:3] < 1e-6) and np.all(gap[3:] < 1e-3), gap
    assert three[:, 4:].min() > 7.0


def with_annotation(ssp, tmp_path, old, new):
    folder = tmp_path / "edited"
    with zipfile.ZipFile(ssp) as z:
        z.extractall(folder)
    ssd = folder / "SystemStructure.ssd"
    text = ssd.read_text()
    assert old in text
    ssd.write_text(text.replace(old, new, 1))
    return folder


def test_a_rate_or_annotation_cablesim_cannot_honour_is_an_error_naming_it(cablesim, with_drives_ssp, tmp_path):
    def refused(system):
        out = subprocess.run([cablesim, "run", str(system), "--stop", "0.01", "--csv", str(tmp_path / "r.csv")], capture_output=True, text=True)
        assert out.returncode != 0 and not (tmp_path / "r.csv").exists()
        return out.stderr

    hint = '<osp:StepSizeHint value="0.001"/>'
    err = refused(with_annotation(with_drives_ssp, tmp_path / "a", hint, '<osp:StepSizeHint value="0.00125"/>'))
    assert "component controller: its step 0.00125 s is not a multiple of the base step 0.0001 s; the nearest valid step is 0.0013 s" in err, err
    err = refused(with_annotation(with_drives_ssp, tmp_path / "b", hint, '<osp:StepSizeHint value="fast"/>'))
    assert "component controller: osp:StepSizeHint value=\"fast\" is not a number" in err, err
    algorithm = '<osp:FixedStepAlgorithm baseStepSize="0.0001"/>'
    err = refused(with_annotation(with_drives_ssp, tmp_path / "c", algorithm, '<osp:EccoAlgorithm stepSize="0.0001"/>'))
    assert "other than osp:FixedStepAlgorithm" in err, err
