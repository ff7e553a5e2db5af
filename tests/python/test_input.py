"""cablesim run --input: input signals from a file in the FMI cross-check's <Model>_in.csv form, set at every
communication point (Reals interpolated, Integers and Booleans held, both ends held), equal to fmpy's run with the
same input table; bad files refused before the run, naming the line and the column."""

import pathlib
import subprocess
import sys

import numpy as np
import pytest
from fmpy import simulate_fmu

from test_master import HERE, libpython, read_csv
from test_fmi3 import pair
from apart import simulate_apart


def write_table(path, names, rows):
    with open(path, "w") as f:
        f.write(",".join(f'"{n}"' for n in ["time"] + names) + "\n")
        for row in rows:
            f.write(",".join(repr(float(v)) for v in row) + "\n")
    return np.array([tuple(r) for r in rows], dtype=[(n, float) for n in ["time"] + names])


def run(exe, args, cwd):
    result = subprocess.run([exe, "run", *args], capture_output=True, text=True, cwd=cwd)
    assert result.returncode == 0, result.stderr
    return result


def run_failing(exe, args, cwd):
    result = subprocess.run([exe, "run", *args], capture_output=True, text=True, cwd=cwd)
    assert result.returncode != 0
    return result


def test_a_pythonfmu_fmu_fed_from_a_file_equals_fmpy_fed_the_same_table(cablesim, tmp_path):
    pythonfmu = pathlib.Path(sys.executable).parent / "pythonfmu"
    subprocess.run([str(pythonfmu), "build", "-f", str(HERE / "models" / "Oscillator.py"), "-d",
                    str(tmp_path)], check=True, capture_output=True)
    fmu = str(tmp_path / "Oscillator.fmu")
    # A ramp, a hold, a jump at t = 2 (two rows at one time) and a ramp after it.
    table = write_table(tmp_path / "in.csv", ["F"], [(0, 0), (1, 2), (2, 2), (2, -1), (5, 0.5)])
    lib = libpython()
    run(cablesim, [fmu, "--input", "in.csv", "--stop", "5", "--step", "0.01", "--preload", str(lib), "--csv", "r.csv"],
        tmp_path)
    header, ours = read_csv(tmp_path / "r.csv")
    reference = simulate_apart(fmu, stop_time=5.0, step_size=0.01, output_interval=0.01, input=table)
    assert len(reference) == len(ours) == 501
    for k, name in enumerate(header[1:], start=1):
        assert np.max(np.abs(ours[:, k] - reference[name])) < 1e-12, name


@pytest.mark.parametrize("standard", ["2.0", "3.0"])
def test_the_plant_fed_torques_from_a_file_equals_fmpy_fed_the_same_table(cablesim, tmp_path, standard):
    fmu = pair("CableRobotPlant")[0 if standard == "2.0" else 1]
    times = np.linspace(0.0, 2.0, 41)
    # Torques about the ones that hold the start tensions (u = -r tau), swinging, and a step in u[3] at 1 s.
    rows = [(t, -0.3 + 0.05 * np.sin(3 * t), -0.78, -0.3 - (0.1 if t >= 1.0 else 0.0), -0.78) for t in times]
    names = [f"u[{i}]" for i in range(1, 5)]
    table = write_table(tmp_path / "u.csv", names, rows)
    outputs = ["x", "y", "phi"] + [f"tension[{i}]" for i in range(1, 5)]
    run(cablesim, [fmu, "--input", "u.csv", "--stop", "2", "--step", "0.001", "--outputs", ",".join(outputs),
                   "--csv", "r.csv"], tmp_path)
    header, ours = read_csv(tmp_path / "r.csv")
    if standard == "3.0":
        u = np.stack([table[n] for n in names], axis=1)
        table = np.array(list(zip(table["time"], u)), dtype=[("time", float), ("u", float, (4,))])
    reference = simulate_fmu(fmu, stop_time=2.0, step_size=0.001, output_interval=0.001, input=table)
    assert header == ["time"] + outputs and len(reference) == len(ours) == 2001
    flat = {n: reference[n] for n in ["x", "y", "phi"]}
    flat.update({f"tension[{i}]": reference["tension"][:, i - 1] if standard == "3.0" else reference[f"tension[{i}]"]
                 for i in range(1, 5)})
    for k, name in enumerate(outputs, start=1):
        scale = 1 + np.abs(flat[name])
        assert np.max(np.abs(ours[:, k] - flat[name]) / scale) < 1e-12, name
    assert np.ptp(ours[:, 3]) > 1e-4, "the torques move the platform"


@pytest.mark.parametrize("text, expected", [
    ('"time","x"\n0,1\n', "column 2 (x): x is not an input (causality output)"),
    ('"time","uu[1]"\n0,1\n', "has no variable uu[1] (did you mean u[1]?)"),
    ('"time","u[1]"\n0,1\n1,nope\n', "line 3, column 2 (u[1]): \"nope\" is not a finite number"),
    ('"time","u[1]"\n0,1\n2,1\n1,1\n', "line 4: time 1 is before the previous row's 2"),
    ('"u[1]","time"\n0,1\n', "the first column must be \"time\""),
])
def test_bad_input_files_are_refused_naming_the_line_and_the_column_and_nothing_is_written(cablesim, plant_fmu,
                                                                                         tmp_path, text, expected):
    (tmp_path / "bad.csv").write_text(text)
    result = run_failing(cablesim, [plant_fmu, "--input", "bad.csv", "--stop", "0.1", "--csv", "r.csv"], tmp_path)
    assert "bad.csv" in result.stderr and expected in result.stderr, result.stderr
    assert not (tmp_path / "r.csv").exists() and not (tmp_path / "r.incomplete.csv").exists()


def test_an_input_a_connection_sets_already_is_refused(cablesim, cable_robot_ssp, tmp_path):
    (tmp_path / "in.csv").write_text('"time","plant.u[1]"\n0,1\n')
    result = run_failing(cablesim, [cable_robot_ssp, "--input", "in.csv", "--stop", "0.1"], tmp_path)
    assert "column 2 (plant.u[1]): plant.u[1] is set by a connection already" in result.stderr, result.stderr


@pytest.fixture(scope="module")
def switch_fmu(tmp_path_factory):
    folder = tmp_path_factory.mktemp("switch")
    pythonfmu = pathlib.Path(sys.executable).parent / "pythonfmu"
    subprocess.run([str(pythonfmu), "build", "-f", str(HERE / "models" / "Switch.py"), "-d", str(folder)], check=True,
                   capture_output=True)
    return str(folder / "Switch.fmu")


def test_integer_and_boolean_inputs_from_a_file_are_held_as_fmpy_holds_them(cablesim, tmp_path, switch_fmu):
    with open(tmp_path / "in.csv", "w") as f:
        f.write("time,n,on\n0,3,False\n0.5,-7,True\n1,2147483647,true\n1.5,0,0\n")
    run(cablesim, [switch_fmu, "--input", "in.csv", "--stop", "2", "--step", "0.1", "--preload", str(libpython()),
                   "--csv", "r.csv"], tmp_path)
    header, ours = read_csv(tmp_path / "r.csv")
    table = np.array([(0, 3, False), (0.5, -7, True), (1, 2147483647, True), (1.5, 0, False)],
                     dtype=[("time", float), ("n", np.int32), ("on", np.bool_)])
    reference = simulate_apart(switch_fmu, stop_time=2.0, step_size=0.1, output_interval=0.1, input=table)
    assert header == ["time", "y"] and len(ours) == len(reference) == 21
    assert ours[:, 1].tolist() == reference["y"].tolist()
    assert max(ours[:, 1]) == 2147483647 and min(ours[:, 1]) == -7


@pytest.mark.parametrize("column, cell, says", [
    ("n", "2.5e9", "n is an Integer (a whole number from -2147483648 to 2147483647), and 2500000000 is not one"),
    ("n", "-1.5", "n is an Integer (a whole number from -2147483648 to 2147483647), and -1.5 is not one"),
    ("on", "0.3", "on is a Boolean (0, 1, true or false), and 0.3 is not one"),
    ("on", "2", "on is a Boolean (0, 1, true or false), and 2 is not one"),
])
def test_a_value_a_discrete_input_cannot_hold_is_refused_naming_line_and_column(cablesim, tmp_path, switch_fmu,
                                                                               column, cell, says):
    n, on = (cell, "1") if column == "n" else ("1", cell)
    with open(tmp_path / "in.csv", "w") as f:
        f.write(f"time,n,on\n0,1,0\n\n1,{n},{on}\n")
    result = run_failing(cablesim, [switch_fmu, "--input", "in.csv", "--stop", "2", "--preload", str(libpython()),
                                    "--csv", "r.csv"], tmp_path)
    position = "column 2 (n)" if column == "n" else "column 3 (on)"
    assert f"in.csv: line 4, {position}: {says}" in result.stderr, result.stderr
    assert not (tmp_path / "r.csv").exists()


def test_an_fmi3_array_column_feeds_the_array_as_its_scalars_do(cablesim, tmp_path):
    """The Reference FMUs' convention for FMI 3.0 arrays: one column `u` whose cells hold the elements."""
    fmu = pair("CableRobotPlant")[1]
    times = np.linspace(0.0, 0.5, 11)
    rows = [(t, -0.3 + 0.05 * np.sin(3 * t), -0.78, -0.3, -0.78 - 0.01 * t) for t in times]
    write_table(tmp_path / "scalars.csv", [f"u[{i}]" for i in range(1, 5)], rows)
    with open(tmp_path / "array.csv", "w") as f:
        f.write('"time","u"\n')
        for r in rows:
            f.write(f"{float(r[0])!r},{' '.join(repr(float(v)) for v in r[1:])}\n")
    common = ["--stop", "0.5", "--step", "0.01", "--outputs", "x,y,phi"]
    run(cablesim, [fmu, "--input", "scalars.csv", *common, "--csv", "a.csv"], tmp_path)
    run(cablesim, [fmu, "--input", "array.csv", *common, "--csv", "b.csv"], tmp_path)
    assert (tmp_path / "a.csv").read_text() == (tmp_path / "b.csv").read_text()
    _, rows_b = read_csv(tmp_path / "b.csv")
    assert np.ptp(rows_b[:, 1]) > 0
    # Three elements for a four-element array: refused, naming the column.
    (tmp_path / "short.csv").write_text("time,u\n0,1 2 3\n")
    result = run_failing(cablesim, [fmu, "--input", "short.csv", *common, "--csv", "c.csv"], tmp_path)
    assert "short.csv: column 2 (u): u has 4 elements, the file gives 3" in result.stderr, result.stderr
