"""The FMI cross-check vendor tree `cargo xtask cross-check` writes (target/cross-check, built by the test command
before pytest): fmpy's validator finds no problem in it, and fmpy, run on each FMU as its cross-check harness runs
one (the options file's step and stop time, the input file, no output interval), passes fmpy's own rule against
our reference; the FMI 3.0 references equal the FMI 2.0 ones, and the ReadMe's command remakes a reference."""

import os
import pathlib
import shlex
import subprocess

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.cross_check import validate_result
from fmpy.cross_check.validate_vendor_repo import validate_repo
# The cross-check harness's reader (fmpy.cross_check.cross_check imports it), which reads FMI 3.0 array cells.
from fmpy.util import read_csv, read_ref_opt_file

from conftest import TARGET
from apart import simulate_apart

TREE = TARGET / "cross-check"
VERSION = "0.1.0"
# The paper's FMUs, and the spatial robots' two binaries once, as IPAnema 1's plant and controller.
MODELS = ["CableRobotPlant", "CableRobotController", "CableRobotDrives", "ipanema1_plant", "ipanema1_controller"]
CONTROLLERS = {"CableRobotController", "ipanema1_controller"}


def model_dir(fmi, interface, model):
    platform = "linux64" if fmi == "2.0" else "x86_64-linux"
    return TREE / "fmus" / fmi / interface / platform / "cablerobot" / VERSION / model


@pytest.fixture(scope="module")
def tree():
    if not TREE.exists():
        pytest.fail(f"{TREE} is missing: run `cargo xtask cross-check` (the README's test command does)")
    return TREE


def test_fmpys_validator_finds_no_problem_in_the_vendor_tree(tree):
    fmu_count, result_count, problems = validate_repo(str(tree))
    assert problems == [] and fmu_count == 4 * len(MODELS) and result_count == 0
    for fmi in ("2.0", "3.0"):
        for interface in ("cs", "me"):
            for model in MODELS:
                files = sorted(os.listdir(model_dir(fmi, interface, model)))
                assert files == sorted([f"{model}.fmu", f"{model}_in.csv", f"{model}_ref.csv", f"{model}_ref.opt", "ReadMe.txt"])
                for f in files:
                    limit = 10e6 if f.endswith(".fmu") else 1e6
                    assert (model_dir(fmi, interface, model) / f).stat().st_size < limit, f


def flattened(table):
    """A structured array with each array field (FMI 3.0's, as fmpy's read_csv and simulate_fmu give them) split
    into scalar fields `name[1]`, `name[2]`, ...: fmpy's validate_result interpolates each field with np.interp,
    which takes no array field ("object too deep for desired array")."""
    fields = []
    for name in table.dtype.names:
        shape = table.dtype[name].shape
        if shape:
            fields += [(f"{name}[{k + 1}]", table[name][:, k]) for k in range(shape[0])]
        else:
            fields.append((name, table[name]))
    out = np.empty(len(table), dtype=[(n, np.float64) for n, _ in fields])
    for n, column in fields:
        out[n] = column
    return out


# fmpy 0.3.32's Input stacks every continuous Float64 input's column into one table (np.stack), which fails where
# scalar and array inputs are mixed, as the FMI 3.0 controllers' are (x, y, ... beside the arrays L1dot, L2dot):
# "all input arrays must have the same shape". Strict: should fmpy learn it, this test says so.
FMPY_MIXED_INPUTS = pytest.mark.xfail(strict=True, raises=ValueError,
                                      reason="fmpy cannot take scalar and array Float64 inputs in one table")
FMPY_CASES = [pytest.param(model, interface, fmi,
                           marks=FMPY_MIXED_INPUTS if fmi == "3.0" and model in CONTROLLERS else ())
              for fmi in ("2.0", "3.0") for interface in ("cs", "me") for model in MODELS]


@pytest.mark.parametrize("model, interface, fmi", FMPY_CASES)
def test_fmpy_run_as_the_cross_check_runs_it_passes_against_our_reference(tree, model, interface, fmi):
    d = model_dir(fmi, interface, model)
    options = read_ref_opt_file(str(d / f"{model}_ref.opt"))
    reference = read_csv(str(d / f"{model}_ref.csv"))
    kwargs = {}
    if interface == "me":
        # fmpy's harness takes co-simulation where an FMU has both; here the FMU's model exchange, with CVODE.
        kwargs = {"fmi_type": "ModelExchange", "solver": "CVode", "relative_tolerance": options["RelTol"]}
    # The FMI 3.0 tree names FMI 3.0 variables (its arrays whole), so fmpy finds them as it finds FMI 2.0's.
    result = simulate_fmu(str(d / f"{model}.fmu"), validate=False, step_size=options["StepSize"],
                          stop_time=options["StopTime"], input=read_csv(str(d / f"{model}_in.csv")),
                          output=list(reference.dtype.names[1:]), **kwargs)
    assert validate_result(flattened(result), flattened(reference), options["StartTime"], options["StopTime"]) is None


@pytest.mark.parametrize("interface", ["cs", "me"])
@pytest.mark.parametrize("model", MODELS)
def test_the_fmi3_files_hold_the_fmi2_numbers_with_arrays_whole_and_the_readme_command_remakes_them(
        tree, cablesim, tmp_path, model, interface):
    two, three = model_dir("2.0", interface, model), model_dir("3.0", interface, model)
    assert (two / f"{model}_ref.opt").read_bytes() == (three / f"{model}_ref.opt").read_bytes()
    for suffix in ("_in.csv", "_ref.csv"):
        scalars, arrays = read_csv(str(two / f"{model}{suffix}")), read_csv(str(three / f"{model}{suffix}"))
        assert any(arrays.dtype[n].shape for n in arrays.dtype.names), f"{suffix} has an array column"
        assert flattened(arrays).dtype.names == scalars.dtype.names, suffix
        for name in scalars.dtype.names:
            assert np.array_equal(flattened(arrays)[name], scalars[name]), (suffix, name)
    readme = (three / "ReadMe.txt").read_text()
    command = next(line.strip() for line in readme.splitlines() if line.strip().startswith("cablesim run "))
    args = shlex.split(command)[2:]
    args[args.index("--csv") + 1] = str(tmp_path / "remade.csv")
    result = subprocess.run([cablesim, "run", *args], cwd=three, capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    assert (tmp_path / "remade.csv").read_bytes() == (three / f"{model}_ref.csv").read_bytes()


def vendor_tree_of(fmu, model, tool, input_table, reference, options, root):
    """A one-model vendor tree in the cross-check layout, as another tool would publish it."""
    d = root / "fmus" / "2.0" / "cs" / "linux64" / tool / "1.0" / model
    d.mkdir(parents=True)
    (d / f"{model}.fmu").write_bytes(pathlib.Path(fmu).read_bytes())
    for name, table in [(f"{model}_in.csv", input_table), (f"{model}_ref.csv", reference)]:
        names = table.dtype.names
        lines = [",".join(f'"{n}"' for n in names)] + [",".join(repr(float(row[n])) for n in names) for row in table]
        (d / name).write_text("\n".join(lines) + "\n")
    (d / f"{model}_ref.opt").write_text("".join(f"{k}, {v}\n" for k, v in options.items()))
    return d


def test_cablesim_imports_a_vendor_tree_of_another_tools_fmu_and_fmpys_validator_agrees(cablesim, tmp_path):
    """A pythonfmu FMU with an input file and fmpy's result as its reference: cablesim's results tree passes it,
    and fmpy's validator (which re-judges every `passed` result by its own rule) finds no problem; a reference that
    is off is not passed, and fmpy's rule says so too."""
    import numpy as np
    import sys
    from test_master import HERE, libpython
    pythonfmu = pathlib.Path(sys.executable).parent / "pythonfmu"
    subprocess.run([str(pythonfmu), "build", "-f", str(HERE / "models" / "Oscillator.py"), "-d", str(tmp_path)],
                   check=True, capture_output=True)
    fmu = tmp_path / "Oscillator.fmu"
    inputs = np.array([(0.0, 0.0), (1.0, 2.0), (3.0, -1.0), (5.0, 0.5)], dtype=[("time", float), ("F", float)])
    options = {"StartTime": 0.0, "StopTime": 5.0, "StepSize": 0.01, "RelTol": 1e-4}
    reference = simulate_apart(fmu, stop_time=5.0, output_interval=0.01, input=inputs, output=["x", "v"])
    vendor = tmp_path / "vendor"
    vendor_tree_of(fmu, "Oscillator", "pythonfmu", inputs, reference, options, vendor)
    off = reference.copy()
    off["x"] += 1.0
    vendor_tree_of(fmu, "Shifted", "pythonfmu", inputs, off, options, vendor)
    result = subprocess.run([cablesim, "cross-check", str(vendor), "--out", str(vendor), "--preload", str(libpython())],
                            capture_output=True, text=True)
    assert result.returncode == 1, result.stderr
    assert "1 of 2 passed" in result.stdout, result.stdout
    assert "cablesim: 1 of 2 did not pass (their ReadMe.txt says why" in result.stderr, result.stderr
    again = subprocess.run([cablesim, "cross-check", str(vendor), "--out", str(tmp_path / "again"), "--preload",
                            str(libpython()), "--allow-failures"], capture_output=True, text=True)
    assert again.returncode == 0 and "1 of 2 passed" in again.stdout, again.stderr
    results = vendor / "results/2.0/cs/linux64/cablesim/0.1.0/pythonfmu/1.0"
    assert (results / "Oscillator/passed").exists() and not (results / "Shifted/passed").exists()
    shifted = (results / "Shifted/ReadMe.txt").read_text()
    assert "More than 10% of the samples outside epsilon band for variable \"x\"" in shifted
    assert "The largest deviation from the reference (interpolated linearly at the result's times): x by 1.000e0 at t = " in shifted
    # The ReadMe's command, run in the model's folder, writes the result again, byte for byte.
    readme = (results / "Oscillator/ReadMe.txt").read_text()
    command = next(line.strip() for line in readme.splitlines() if line.startswith("    cablesim run "))
    assert command == ("cablesim run Oscillator.fmu --input Oscillator_in.csv --start 0 --stop 5 --step 0.01 "
                       "--outputs x,v"), readme
    model_folder = vendor / "fmus/2.0/cs/linux64/pythonfmu/1.0/Oscillator"
    again_csv = tmp_path / "again.csv"
    rerun = subprocess.run([cablesim, *command.split()[1:], "--preload", str(libpython()), "--csv", str(again_csv)],
                           cwd=model_folder, capture_output=True, text=True)
    assert rerun.returncode == 0, rerun.stderr
    assert again_csv.read_bytes() == (results / "Oscillator/Oscillator_out.csv").read_bytes()
    assert "passed  " in result.stdout and "(largest deviation: " in result.stdout, result.stdout
    fmu_count, result_count, problems = validate_repo(str(vendor))
    assert (fmu_count, result_count, problems) == (2, 2, [])
    ours = read_csv(str(results / "Shifted/Shifted_out.csv"))
    assert validate_result(ours, off, 0.0, 5.0) is not None, "fmpy's rule does not pass it either"
    assert validate_result(read_csv(str(results / "Oscillator/Oscillator_out.csv")), reference, 0.0, 5.0) is None


def test_cablesim_imports_our_own_tree_both_standards_and_writes_fmi3_arrays_whole(tree, cablesim, tmp_path):
    """Our tree read back by `cablesim cross-check`: the FMI 3.0 inputs and references with their arrays as one
    column each are fed and judged, every result passes, and an FMI 3.0 result is written as its reference is."""
    result = subprocess.run([cablesim, "cross-check", str(tree), "--out", str(tmp_path)], capture_output=True,
                            text=True)
    assert result.returncode == 0, result.stderr
    assert f"{4 * len(MODELS)} of {4 * len(MODELS)} passed" in result.stdout, result.stdout
    results = tmp_path / "results/3.0/cs/x86_64-linux/cablesim" / VERSION / "cablerobot" / VERSION / "CableRobotPlant"
    ours = read_csv(str(results / "CableRobotPlant_out.csv"))
    reference = read_csv(str(model_dir("3.0", "cs", "CableRobotPlant") / "CableRobotPlant_ref.csv"))
    assert ours.dtype == reference.dtype and ours.dtype["tension"].shape == (4,)
