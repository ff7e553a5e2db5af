"""cablesim, the project's Rust master, against fmpy: on our own system (step for step against the loop
composed in Python), and on FMUs this project did not write: container FMUs built by fmpy and by
fmu-manipulation-toolbox around our FMUs, and a pythonfmu FMU."""

import csv
import pathlib
import shutil
import subprocess
import sysconfig

import numpy as np
import pytest
from fmpy import simulate_fmu

import closed_loop
import containers
from apart import simulate_apart

HERE = pathlib.Path(__file__).parent


def run_cablesim(cablesim, args, cwd, env=None):
    result = subprocess.run([cablesim, "run", *args], capture_output=True, text=True, cwd=cwd, env=env)
    assert result.returncode == 0, result.stderr
    return result


def read_csv(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    return rows[0], np.array([[float(v) for v in r] for r in rows[1:]])


@pytest.mark.parametrize("schedule", ["gauss-seidel", "jacobi"])
def test_master_matches_the_fmpy_composed_loop(cablesim, cable_robot_ssp, plant_fmu, controller_fmu, tmp_path, schedule):
    names = ["plant.x", "plant.y", "plant.phi"] + [f"plant.tension[{i}]" for i in range(1, 5)] + \
            ["controller.e_x", "controller.e_y", "controller.e_phi", "controller.lambda"] + [f"controller.u[{i}]" for i in range(1, 5)]
    out = tmp_path / "r.csv"
    args = [cable_robot_ssp, "--stop", "20", "--step", "0.001", "--outputs", ",".join(names), "--csv", str(out)]
    if schedule == "jacobi":
        args.append("--jacobi")
    run_cablesim(cablesim, args, tmp_path)
    header, master = read_csv(out)
    assert header == ["time"] + names
    times, python, diverged = closed_loop.run(plant_fmu, controller_fmu, stop=20.0, schedule=schedule)
    assert not diverged
    assert master.shape == (len(times), 1 + len(names))
    assert np.array_equal(master[:, 0], times)
    difference = np.max(np.abs(master[:, 1:] - python) / (1 + np.abs(python)))
    assert difference < 1e-9, difference


def compare_with_fmpy(cablesim, fmu, tmp_path, stop, step, start_values=None, env=None, apart=False):
    """cablesim and fmpy.simulate_fmu on the same FMU, same steps: every output column agrees. apart runs fmpy
    in a child process (apart.py), for binaries that may break the process that ran them when it exits."""
    out = tmp_path / "cablesim.csv"
    args = [fmu, "--stop", str(stop), "--step", str(step), "--csv", str(out)]
    for k, v in (start_values or {}).items():
        args += ["--set", f"{k}={v}"]
    run_cablesim(cablesim, args, tmp_path, env=env)
    header, master = read_csv(out)
    simulate = simulate_apart if apart else simulate_fmu
    reference = simulate(fmu, stop_time=stop, step_size=step, output_interval=step,
                         start_values=start_values or {}, output=header[1:])
    assert len(reference) == len(master)
    assert np.max(np.abs(master[:, 0] - reference["time"])) < 1e-12
    for k, name in enumerate(header[1:], start=1):
        ref = np.asarray(reference[name], dtype=float)
        assert np.max(np.abs(master[:, k] - ref) / (1 + np.abs(ref))) < 1e-9, name
    return header, master


def test_fmpy_container_fmu(cablesim, plant_fmu, controller_fmu, tmp_path):
    fmu = containers.fmpy_container(plant_fmu, controller_fmu, tmp_path / "container.fmu")
    header, rows = compare_with_fmpy(cablesim, fmu, tmp_path, stop=3.0, step=0.001)
    y = rows[:, header.index("plant_y")]
    assert abs(y[-1] - 0.4 - 2 * np.exp(-3) + 2.4 * np.exp(-2.5)) < 0.02, "the contained loop tracks the paper reference"


def test_fmu_manipulation_toolbox_container(cablesim, plant_fmu, controller_fmu, tmp_path):
    fmu = containers.fmucontainer(plant_fmu, controller_fmu, tmp_path)
    header, rows = compare_with_fmpy(cablesim, fmu, tmp_path, stop=3.0, step=0.001)
    assert rows[:, header.index("plant_tension[1]")].min() > 1.0


def libpython():
    path = pathlib.Path(sysconfig.get_config_var("LIBDIR") or "") / (sysconfig.get_config_var("LDLIBRARY") or "")
    return path if path.suffix == ".so" or ".so." in path.name else None


def test_pythonfmu_fmu(cablesim, tmp_path):
    subprocess.run([str(pathlib.Path(__import__("sys").executable).parent / "pythonfmu"), "build", "-f",
                    str(HERE / "models" / "Oscillator.py"), "-d", str(tmp_path)], check=True, capture_output=True)
    fmu = str(tmp_path / "Oscillator.fmu")
    # Without libpython in the process the binary cannot load: cablesim says so and how to fix it.
    result = subprocess.run([cablesim, "run", fmu, "--stop", "1"], capture_output=True, text=True, cwd=tmp_path)
    assert result.returncode != 0 and "--preload" in result.stderr, result.stderr
    lib = libpython()
    if lib is None or not lib.exists():
        pytest.fail(f"this Python has no shared libpython ({lib}); pythonfmu FMUs need one")
    import os
    env = dict(os.environ, LD_PRELOAD=str(lib))
    header, rows = compare_with_fmpy(cablesim, fmu, tmp_path, stop=5.0, step=0.01, start_values={"F": 0.5, "k": 2.0}, env=env,
                                    apart=True)
    x = rows[:, header.index("x")]
    assert abs(x[-1] - 0.25) < 0.2, "settles towards F / k"
    # --preload works as well as LD_PRELOAD.
    run_cablesim(cablesim, [fmu, "--stop", "1", "--preload", str(lib), "--csv", str(tmp_path / "p.csv")], tmp_path)


def test_the_shipped_system_opens_in_fmpy_ssp(cable_robot_ssp):
    from fmpy.ssp.simulation import simulate_ssp
    r = simulate_ssp(cable_robot_ssp, stop_time=5.0, step_size=1e-3)
    t = r["time"]
    y_ref = 0.4 + 2 * np.exp(-t) - 2.4 * np.exp(-t / 1.2)
    settled = t >= 3.0
    assert np.max(np.abs(r["plant.y"][settled] - y_ref[settled])) < 0.01


def test_components_are_named_after_their_files_and_a_clash_says_how_to_rename(cablesim, plant_fmu, tmp_path):
    for folder in ("a", "b"):
        (tmp_path / folder).mkdir()
        shutil.copy(plant_fmu, tmp_path / folder / "P.fmu")
    shutil.copy(plant_fmu, tmp_path / "Q.fmu")
    base = ["--stop", "0.01", "--outputs", "{0}.x,{1}.x", "--csv", "r.csv"]

    def run(*args):
        return subprocess.run([cablesim, "run", *args], capture_output=True, text=True, cwd=tmp_path)

    ok = run("a/P.fmu", "Q.fmu", *[a.format("P", "Q") for a in base])
    assert ok.returncode == 0, ok.stderr
    assert read_csv(tmp_path / "r.csv")[0] == ["time", "P.x", "Q.x"]
    clash = run("a/P.fmu", "b/P.fmu", "--stop", "0.01")
    assert clash.returncode != 0
    assert "a/P.fmu and b/P.fmu would both be component \"P\"" in clash.stderr and "--name" in clash.stderr, clash.stderr
    renamed = run("a/P.fmu", "b/P.fmu", "--name", "left", "--name", "right", *[a.format("left", "right") for a in base])
    assert renamed.returncode == 0, renamed.stderr
    assert read_csv(tmp_path / "r.csv")[0] == ["time", "left.x", "right.x"]
    by_identifier = run("a/P.fmu", "Q.fmu", "--identifier-names", "--stop", "0.01")
    assert by_identifier.returncode != 0 and "would both be component \"CableRobotPlant\"" in by_identifier.stderr
    # A dotted name is fine (tool-exported FMUs are often named so): names split after the longest component.
    dotted = run("a/P.fmu", "Q.fmu", "--name", "my.plant", *[a.format("my.plant", "Q") for a in base])
    assert dotted.returncode == 0, dotted.stderr
    assert read_csv(tmp_path / "r.csv")[0] == ["time", "my.plant.x", "Q.x"]
    refused = run("a/P.fmu", "--name", "a=b", "--stop", "0.01")
    assert refused.returncode != 0 and "cannot be used in component.variable" in refused.stderr, refused.stderr
