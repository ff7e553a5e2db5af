"""The FMI cross-check vendor tree `cargo xtask cross-check` writes (target/cross-check, built by the test command
before pytest): fmpy's validator finds no problem in it, and fmpy, run on each FMU as its cross-check harness runs
one (the options file's step and stop time, the input file, no output interval), passes fmpy's own rule against
our reference; the FMI 3.0 references equal the FMI 2.0 ones, and the ReadMe's command remakes a reference."""

import os
import pathlib
import shlex
import subprocess

import pytest
from fmpy import simulate_fmu
from fmpy.cross_check import validate_result
from fmpy.cross_check.validate_vendor_repo import read_csv, validate_repo
from fmpy.util import read_ref_opt_file

from conftest import TARGET
from apart import simulate_apart

TREE = TARGET / "cross-check"
VERSION = "0.1.0"
MODELS = ["CableRobotPlant", "CableRobotController", "CableRobotDrives"]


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
    assert problems == [] and fmu_count == 12 and result_count == 0
    for fmi in ("2.0", "3.0"):
        for interface in ("cs", "me"):
            for model in MODELS:
                files = sorted(os.listdir(model_dir(fmi, interface, model)))
                assert files == sorted([f"{model}.fmu", f"{model}_in.csv", f"{model}_ref.csv", f"{model}_ref.opt", "ReadMe.txt"])
                for f in files:
                    limit = 10e6 if f.endswith(".fmu") else 1e6
                    assert (model_dir(fmi, interface, model) / f).stat().st_size < limit, f


@pytest.mark.parametrize("interface", ["cs", "me"])
@pytest.mark.parametrize("model", MODELS)
def test_fmpy_run_as_the_cross_check_runs_it_passes_against_our_reference(tree, model, interface):
    d = model_dir("2.0", interface, model)
    options = read_ref_opt_file(str(d / f"{model}_ref.opt"))
    reference = read_csv(str(d / f"{model}_ref.csv"))
    kwargs = {}
    if interface == "me":
        # fmpy's harness takes co-simulation where an FMU has both; here the FMU's model exchange, with CVODE.
        kwargs = {"fmi_type": "ModelExchange", "solver": "CVode", "relative_tolerance": options["RelTol"]}
    result = simulate_fmu(str(d / f"{model}.fmu"), validate=False, step_size=options["StepSize"],
                          stop_time=options["StopTime"], input=read_csv(str(d / f"{model}_in.csv")),
                          output=list(reference.dtype.names[1:]), **kwargs)
    assert validate_result(result, reference, options["StartTime"], options["StopTime"]) is None


@pytest.mark.parametrize("interface", ["cs", "me"])
@pytest.mark.parametrize("model", MODELS)
def test_the_fmi3_references_equal_the_fmi2_ones_and_the_readme_command_remakes_them(tree, cablesim, tmp_path, model,
                                                                                    interface):
    two, three = model_dir("2.0", interface, model), model_dir("3.0", interface, model)
    for suffix in ("_in.csv", "_ref.csv", "_ref.opt"):
        assert (two / f"{model}{suffix}").read_bytes() == (three / f"{model}{suffix}").read_bytes(), suffix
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
    assert result.returncode == 0, result.stderr
    assert "1 of 2 passed" in result.stdout, result.stdout
    results = vendor / "results/2.0/cs/linux64/cablesim/0.1.0/pythonfmu/1.0"
    assert (results / "Oscillator/passed").exists() and not (results / "Shifted/passed").exists()
    assert "More than 10% of the samples outside epsilon band for variable \"x\"" in (results / "Shifted/ReadMe.txt").read_text()
    fmu_count, result_count, problems = validate_repo(str(vendor))
    assert (fmu_count, result_count, problems) == (2, 2, [])
    ours = read_csv(str(results / "Shifted/Shifted_out.csv"))
    assert validate_result(ours, off, 0.0, 5.0) is not None, "fmpy's rule does not pass it either"
    assert validate_result(read_csv(str(results / "Oscillator/Oscillator_out.csv")), reference, 0.0, 5.0) is None
