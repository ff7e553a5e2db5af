"""The FMI 3.0 FMUs from the outside: fmpy validates and simulates them, they behave bit for bit as the FMI 2.0
FMUs of the same binary (fmpy's simulate_fmu, and the paper loop composed in Python), their arrays, types and
variable dependencies are what the descriptions say, and bad calls are Errors with a reason in FMI 3.0 words."""

import pathlib
import subprocess
import zipfile
from ctypes import byref, c_bool, c_double, c_size_t, c_uint, c_void_p

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.validation import validate_fmu

import closed_loop
from conftest import FMU_DIR
from fmi_raw import CO_SIMULATION, ERROR, MODEL_EXCHANGE, OK, RawFMU, RawFMU3

EXAMPLES = ["MassSpring", "Passthrough", "BouncingBall"]
PROJECT = ["CableRobotPlant", "CableRobotController", "CableRobotDrives"]


def pair(name):
    """(FMI 2.0 archive, FMI 3.0 archive) of an FMU or an example."""
    folder = "examples/" if name in EXAMPLES else ""
    return str(FMU_DIR / f"{folder}{name}.fmu"), str(FMU_DIR / "fmi3" / f"{folder}{name}.fmu")


@pytest.mark.parametrize("name", PROJECT + EXAMPLES)
def test_fmpy_validates_the_fmi3_archive_which_holds_the_fmi2_binary(name):
    fmi2, fmi3 = pair(name)
    assert validate_fmu(fmi3) == []
    md = read_model_description(fmi3)
    assert md.fmiVersion == "3.0" and md.modelExchange and md.coSimulation
    with zipfile.ZipFile(fmi2) as two, zipfile.ZipFile(fmi3) as three:
        ident = md.coSimulation.modelIdentifier
        assert three.read(f"binaries/x86_64-linux/{ident}.so") == two.read(f"binaries/linux64/{ident}.so")


def flattened(result):
    """A result's columns by FMI 2.0 scalar name: an FMI 3.0 array `u` becomes `u[1]`, `u[2]`, …"""
    columns = {}
    for name in result.dtype.names:
        values = result[name]
        if values.ndim == 1:
            columns[name] = values
        else:
            for k in range(values.shape[1]):
                columns[f"{name}[{k + 1}]"] = values[:, k]
    return columns


@pytest.mark.parametrize("interface", ["CoSimulation", "ModelExchange"])
@pytest.mark.parametrize("name", PROJECT + ["MassSpring", "BouncingBall"])
def test_fmpy_simulates_the_fmi3_fmu_bit_for_bit_as_the_fmi2_one(name, interface):
    runs = [flattened(simulate_fmu(path, fmi_type=interface, stop_time=0.5, output_interval=0.01,
                                   step_size=1e-3 if interface == "CoSimulation" else None, solver="Euler"
                                   if interface == "ModelExchange" else "CVode"))
            for path in pair(name)]
    two, three = runs
    assert set(two) == set(three) and len(two["time"]) > 10
    for column in two:
        assert np.array_equal(two[column], three[column]), column


def test_the_paper_loop_with_the_fmi3_fmus_is_bit_identical_to_the_fmi2_loop(plant_fmu, controller_fmu, plant_fmu3,
                                                                              controller_fmu3):
    times2, rows2, diverged2 = closed_loop.run(plant_fmu, controller_fmu, stop=20.0)
    times3, rows3, diverged3 = closed_loop.run(plant_fmu3, controller_fmu3, stop=20.0)
    assert not diverged2 and not diverged3 and times3[-1] == 20.0
    assert np.array_equal(times2, times3) and np.array_equal(rows2, rows3)
    assert np.abs(rows3[times3 >= 5.0, 7]).max() <= 2e-3  # the paper's tracking, as in test_closed_loop


@pytest.fixture
def plant3(plant_fmu3, tmp_path):
    return RawFMU3(plant_fmu3, tmp_path / "plant3")


def last_error(raw):
    errors = [m for m in raw.messages if m[1] == "logStatusError"]
    assert errors, raw.text()
    return errors[-1][2]


def test_arrays_are_read_and_written_whole_and_a_wrong_count_is_an_error_that_says_so(plant3):
    c = plant3.ready()
    assert plant3.set(c, ["u"], [-10.0, -10.0, -10.0, -10.0]) == OK
    status, values = plant3.get(c, ["u", "x", "tension"])
    assert status == OK and values[:4] == [-10.0] * 4 and len(values) == 9
    n = 3
    out = (c_double * n)()
    assert plant3.GetFloat64(c, plant3.refs(["u"]), 1, out, n) == ERROR
    assert "nValues = 3, but the 1 value references hold 4 values" in last_error(plant3)


def test_time_is_the_independent_variable_read_only_and_an_element_is_no_value_reference(plant3):
    c = plant3.ready()
    for k in range(3):
        assert plant3.DoStep(c, k * 1e-3, 1e-3, True, None, None, None, None) == OK
    status, [t] = plant3.get(c, ["time"])
    assert status == OK and abs(t - 3e-3) < 1e-15
    assert plant3.set(c, ["time"], [1.0]) == ERROR
    assert "time is the independent variable" in last_error(plant3)
    assert plant3.Reset(c) == OK
    element = plant3.vr["u"] + 1  # u[2] in FMI 2.0
    assert element not in plant3.var
    assert plant3.GetFloat64(c, (c_uint * 1)(element), 1, (c_double * 1)(), 1) == ERROR
    assert f"unknown value reference {element}" in last_error(plant3)
    plant3.FreeInstance(c)


def test_types_are_those_of_fmi3_and_other_typed_functions_name_the_variable_and_its_type(plant3):
    c = plant3.ready()
    status, [unilateral] = plant3.get(c, ["unilateral"], "Boolean")
    assert status == OK and unilateral is True
    assert plant3.GetInt8(c, None, 0, None, 0) == OK
    assert plant3.get(c, ["x"], "Int8")[0] == ERROR
    assert "(x) is Float64, not Int8" in last_error(plant3)
    assert plant3.Reset(c) == OK
    assert plant3.get(c, ["unilateral"], "Float64")[0] == ERROR
    assert "(unilateral) is Boolean, not Float64" in last_error(plant3)
    plant3.FreeInstance(c)


def test_a_step_reports_no_event_no_early_return_and_its_end_and_errors_use_fmi3_names(plant3):
    c = plant3.ready(stop=1.0)
    event, terminate, early, last = c_bool(True), c_bool(True), c_bool(True), c_double()
    assert plant3.DoStep(c, 0.0, 1e-3, True, byref(event), byref(terminate), byref(early), byref(last)) == OK
    assert (event.value, terminate.value, early.value, last.value) == (False, False, False, 1e-3)
    assert plant3.DoStep(c, 1e-3, 0.0, True, None, None, None, None) == ERROR
    assert last_error(plant3).startswith("fmi3DoStep: communicationStepSize = 0 must be > 0")
    assert plant3.DoStep(c, 1e-3, 1e-3, True, None, None, None, None) == ERROR  # now in the error state
    assert "fmi3DoStep: Illegal call sequence." in last_error(plant3)
    plant3.FreeInstance(c)


def test_instantiation_refuses_a_wrong_token_cosimulation_event_mode_and_scheduled_execution(plant3):
    assert not plant3.instantiate(token=b"{not-the-token}")
    assert "instantiationToken {not-the-token} does not match" in last_error(plant3)
    assert not plant3.instantiate(event_mode=True)
    assert "hasEventMode" in last_error(plant3)
    assert not plant3.InstantiateScheduledExecution(b"s", plant3.md.guid.encode(), None, False, False, None,
                                                    plant3._logger, None, None, None)
    assert "no scheduled-execution interface" in last_error(plant3)


@pytest.mark.parametrize("which", ["plant", "controller", "drives"])
def test_variable_dependencies_are_those_of_the_model_structure(which, request, tmp_path):
    raw = RawFMU3(request.getfixturevalue(f"{which}_fmu3"), tmp_path / which)
    c = raw.instantiate()
    unknowns = raw.md.outputs + raw.md.derivatives
    assert unknowns
    for unknown in unknowns:
        vr = unknown.variable.valueReference
        n = c_size_t()
        assert raw.GetNumberOfVariableDependencies(c, vr, byref(n)) == OK, raw.text()
        k = n.value
        arrays = [(c_size_t * k)(), (c_uint * k)(), (c_size_t * k)(), (c_uint * k)()]
        assert raw.GetVariableDependencies(c, vr, *arrays, k) == OK, raw.text()
        declared = {d.valueReference for d in unknown.dependencies or []}
        assert set(arrays[1]) == declared, unknown.variable.name
        assert set(arrays[3]) <= {5}  # fmi3Dependent
        size = raw.size(unknown.variable.name)
        # Elements count from 1 in an array, and are 0 in a scalar.
        assert all((1 <= e <= size) if size > 1 else e == 0 for e in arrays[0])
    assert raw.GetNumberOfVariableDependencies(c, raw.vr["time"], byref(c_size_t())) == ERROR
    raw.FreeInstance(c)


def test_the_plant_directional_derivative_of_arrays_equals_the_fmi2_one(plant_fmu, plant_fmu3, tmp_path):
    raw2, raw3 = RawFMU(plant_fmu, tmp_path / "two"), RawFMU3(plant_fmu3, tmp_path / "three")
    c2, c3 = raw2.instantiate(kind=MODEL_EXCHANGE), raw3.instantiate(MODEL_EXCHANGE)
    assert raw2.SetupExperiment(c2, 0, 0.0, 0.0, 0, 0.0) == OK and raw2.EnterInitializationMode(c2) == OK
    assert raw3.EnterInitializationMode(c3, False, 0.0, 0.0, False, 0.0) == OK
    torques = [-12.0, -9.0, -11.0, -8.0]
    assert raw2.set_real(c2, [f"u[{i}]" for i in range(1, 5)], torques) == OK
    assert raw3.set(c3, ["u"], torques) == OK
    assert raw2.ExitInitializationMode(c2) == OK and raw3.ExitInitializationMode(c3) == OK
    unknowns2 = ["der(qdot[1])", "der(qdot[2])", "der(qdot[3])", "der(qdot[4])", "der(vy)"] + [f"tension[{i}]" for i in range(1, 5)]
    knowns2 = ["y", "q[1]", "q[2]", "q[3]", "q[4]", "u[1]", "u[2]", "u[3]", "u[4]"]
    seed = [0.3, 1.0, -0.5, 0.25, 2.0, 0.1, -0.2, 0.3, -0.4]
    out2 = (c_double * 9)()
    assert raw2.GetDirectionalDerivative(c2, raw2.refs(unknowns2), 9, raw2.refs(knowns2), 9, (c_double * 9)(*seed), out2) == OK
    out3 = (c_double * 9)()
    u3, k3 = raw3.refs(["der(qdot)", "der(vy)", "tension"]), raw3.refs(["y", "q", "u"])
    assert raw3.GetDirectionalDerivative(c3, u3, 3, k3, 3, (c_double * 9)(*seed), 9, out3, 9) == OK, raw3.text()
    assert list(out3) == list(out2) and any(out3)
    assert raw3.GetDirectionalDerivative(c3, u3, 3, k3, 3, (c_double * 9)(*seed), 8, out3, 9) == ERROR
    assert "nSeed = 8" in last_error(raw3)
    raw2.FreeInstance(c2)
    raw3.FreeInstance(c3)


def test_model_exchange_event_update_and_the_counts(plant3):
    c = plant3.ready(MODEL_EXCHANGE)
    flags = [c_bool(True) for _ in range(5)]
    next_time = c_double(-1.0)
    assert plant3.UpdateDiscreteStates(c, *[byref(f) for f in flags], byref(next_time)) == OK
    assert [f.value for f in flags] == [False] * 5
    n, nz = c_size_t(), c_size_t()
    assert plant3.GetNumberOfContinuousStates(c, byref(n)) == OK and n.value == 14
    assert plant3.GetNumberOfEventIndicators(c, byref(nz)) == OK and nz.value == 4
    assert plant3.EnterContinuousTimeMode(c) == OK
    status, z = plant3.array("GetEventIndicators", c, 4)
    assert status == OK and plant3.get(c, ["eventIndicators"]) == (OK, z)
    assert plant3.DoStep(c, 0.0, 1e-3, True, None, None, None, None) == ERROR
    assert last_error(plant3).startswith("fmi3DoStep: ")
    plant3.FreeInstance(c)


def test_fmu_states_round_trip_through_serialization(plant3):
    c = plant3.ready()
    for k in range(5):
        assert plant3.DoStep(c, k * 1e-3, 1e-3, True, None, None, None, None) == OK
    state = c_void_p()
    assert plant3.GetFMUState(c, byref(state)) == OK
    size = c_size_t()
    assert plant3.SerializedFMUStateSize(c, state, byref(size)) == OK
    import ctypes
    buf = ctypes.create_string_buffer(size.value)
    assert plant3.SerializeFMUState(c, state, buf, size.value) == OK
    before = plant3.get(c, ["x", "y", "phi", "q", "qdot"])[1]
    for k in range(5, 10):
        assert plant3.DoStep(c, k * 1e-3, 1e-3, True, None, None, None, None) == OK
    back = c_void_p()
    assert plant3.DeserializeFMUState(c, buf.raw, size.value, byref(back)) == OK
    assert plant3.SetFMUState(c, back) == OK
    assert plant3.get(c, ["x", "y", "phi", "q", "qdot"])[1] == before
    assert plant3.get(c, ["time"])[1] == [5e-3]
    for s in (state, back):
        assert plant3.FreeFMUState(c, byref(s)) == OK
    plant3.FreeInstance(c)


@pytest.mark.parametrize("call", ["EnterConfigurationMode", "ExitConfigurationMode", "EvaluateDiscreteStates",
                                  "EnterStepMode"])
def test_what_this_fmu_does_not_have_is_refused_with_a_reason(plant3, call):
    c = plant3.ready()
    assert getattr(plant3, call)(c) == ERROR
    assert last_error(plant3).startswith(f"fmi3{call}: ")
    plant3.FreeInstance(c)


# ---- cablesim on FMI 3.0 FMUs --------------------------------------------------------------------------------------

def cablesim_run(cablesim, args, cwd):
    result = subprocess.run([cablesim, "run", *args], capture_output=True, text=True, cwd=cwd)
    assert result.returncode == 0, result.stderr
    return result


def with_components(ssp, replacements, out):
    """A copy of the system `ssp` whose FMUs `replacements` names (entry: file) are swapped for others."""
    with zipfile.ZipFile(ssp) as src, zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED) as dst:
        for entry in src.infolist():
            data = pathlib.Path(replacements[entry.filename]).read_bytes() if entry.filename in replacements \
                else src.read(entry.filename)
            dst.writestr(entry.filename, data)
    return str(out)


@pytest.mark.parametrize("swapped", [["CableRobotPlant", "CableRobotController"], ["CableRobotPlant"]])
@pytest.mark.parametrize("interface", ["CS", "ME"])
def test_cablesim_runs_the_paper_system_with_fmi3_components_bit_for_bit_as_with_fmi2(cablesim, cable_robot_ssp,
                                                                                      tmp_path, swapped, interface):
    """The shipped SSP (its connections name u[1], L1dot[2], …) with FMI 3.0 FMUs in place of FMI 2.0 ones, all or
    one (an SSP holding both standards): the same rows, to the bit."""
    replacements = {f"resources/{name}.fmu": pair(name)[1] for name in swapped}
    mixed = with_components(cable_robot_ssp, replacements, tmp_path / "mixed.ssp")
    stop = "20" if interface == "CS" else "2"
    extra = ["--model-exchange", "plant"] if interface == "ME" else []
    for system, csv in [(cable_robot_ssp, "two.csv"), (mixed, "three.csv")]:
        cablesim_run(cablesim, [system, "--stop", stop, "--step", "0.001", *extra, "--csv", csv], tmp_path)
    two, three = (tmp_path / "two.csv").read_bytes(), (tmp_path / "three.csv").read_bytes()
    assert len(two.splitlines()) == int(float(stop) * 1000) + 2
    assert two == three


def test_cablesim_connects_whole_arrays_and_refuses_arrays_of_other_sizes(cablesim, plant_fmu3, controller_fmu3,
                                                                         cable_robot_ssp, tmp_path):
    connections = [f"plant.{v}=controller.{v}" for v in ["x", "y", "phi", "vx", "vy", "omega", "L1dot", "L2dot"]]
    connections.append("controller.u=plant.u")
    args = [plant_fmu3, controller_fmu3, "--name", "plant", "--name", "controller", "--stop", "5", "--step", "0.001",
            "--outputs", "plant.tension,controller.u,plant.y"]
    for c in connections:
        args += ["--connect", c]
    cablesim_run(cablesim, args + ["--csv", "arrays.csv"], tmp_path)
    outputs = [f"plant.tension[{i}]" for i in range(1, 5)] + [f"controller.u[{i}]" for i in range(1, 5)] + ["plant.y"]
    cablesim_run(cablesim, [cable_robot_ssp, "--stop", "5", "--step", "0.001", "--outputs", ",".join(outputs),
                            "--csv", "ssp.csv"], tmp_path)
    arrays, ssp = (tmp_path / "arrays.csv").read_text(), (tmp_path / "ssp.csv").read_text()
    assert arrays.splitlines()[0] == ",".join(f'"{n}"' for n in ["time"] + outputs)
    assert arrays == ssp
    wrong = subprocess.run([cablesim, "run", *args[:-2], "--connect", "plant.tension=controller.x", "--csv", "w.csv"],
                           capture_output=True, text=True, cwd=tmp_path)
    assert wrong.returncode != 0 and "plant.tension has 4 elements, controller.x 1" in wrong.stderr, wrong.stderr
    assert not (tmp_path / "w.csv").exists()


@pytest.mark.parametrize("interface", ["CS", "ME"])
@pytest.mark.parametrize("name", ["BouncingBall", "MassSpring", "Passthrough"])
def test_cablesim_agrees_with_fmpy_on_the_fmi3_examples(cablesim, tmp_path, name, interface):
    fmu = pair(name)[1]
    args = [fmu, "--stop", "2", "--step", "0.01", "--csv", "r.csv"]
    if interface == "ME":
        args += ["--model-exchange", name, "--tolerance", "1e-10"]
    cablesim_run(cablesim, args, tmp_path)
    lines = (tmp_path / "r.csv").read_text().splitlines()
    header = [h.strip('"') for h in lines[0].split(",")]
    ours = np.array([[float(v) for v in line.split(",")] for line in lines[1:]])
    reference = simulate_fmu(fmu, fmi_type="CoSimulation" if interface == "CS" else "ModelExchange", stop_time=2.0,
                             step_size=0.01 if interface == "CS" else None, output_interval=0.01,
                             relative_tolerance=1e-10 if interface == "ME" else None)
    if interface == "ME":
        # fmpy adds a row before and after each event: keep its last row at each communication point.
        keep = [np.nonzero(np.abs(reference["time"] - t) < 1e-12)[0][-1] for t in ours[:, 0]]
        reference = reference[keep]
    assert np.array_equal(ours[:, 0], reference["time"])
    # CS: the same binary, stepped from times cablesim computes as start + k h and fmpy accumulates, agrees to
    # rounding; ME: two variable-step solvers at a tolerance of 1e-10 agree closely.
    tolerance = 1e-9 if interface == "CS" else 1e-6
    for k, column in enumerate(header[1:], start=1):
        assert np.max(np.abs(ours[:, k] - reference[column])) <= tolerance, column


def test_cablesim_moves_an_fmi3_fmus_float64_variables_in_one_call_per_point(cablesim, plant_fmu3, tmp_path):
    """Scalars and whole arrays recorded together are one fmi3GetFloat64 per communication point (as FMI 2.0's
    fmi2GetReal moves any list), not one call per variable: counted in the FMU's own logAll trace."""
    result = subprocess.run([cablesim, "run", plant_fmu3, "--stop", "0.003", "--step", "0.001",
                             "--outputs", "x,y,tension,L1", "--log", "--csv", "r.csv"],
                            capture_output=True, text=True, cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    calls = [line.rsplit(": ", 1)[1] for line in result.stderr.splitlines() if "(logAll)" in line]
    assert calls.count("fmi3GetFloat64") == 4 and calls.count("fmi3DoStep") == 3, calls


@pytest.mark.parametrize("interface", ["CoSimulation", "ModelExchange"])
def test_fmpy_and_cablesim_carry_the_64_bit_integers_of_the_fmi3_only_example_exactly(cablesim, tmp_path, interface):
    """The export crate's WideIntegers (u64_out = base + u64_in with base = 2^53 + 1, i64_out = i64_in) is an FMI
    3.0 FMU only: fmpy validates it and reads UInt64's largest and Int64's smallest from it, as cablesim writes
    them (digits, compared as Python integers, not through floating point)."""
    fmu = FMU_DIR / "fmi3" / "examples" / "WideIntegers.fmu"
    assert validate_fmu(str(fmu)) == []
    assert not (FMU_DIR / "examples" / "WideIntegers.fmu").exists(), "FMI 2.0 has no 64-bit integers"
    largest = 2**64 - 1 - (2**53 + 1)
    starts = {"u64_in": largest, "i64_in": -2**63}
    reference = simulate_fmu(str(fmu), fmi_type=interface, stop_time=0.2, output_interval=0.1,
                             start_values=starts, output=["u64_out", "i64_out"])
    assert [int(v) for v in reference["u64_out"]] == [2**64 - 1] * len(reference)
    assert [int(v) for v in reference["i64_out"]] == [-2**63] * len(reference)
    args = [str(fmu), "--stop", "0.2", "--step", "0.1", "--outputs", "*_out", "--csv", "r.csv"]
    args += [f"--set={name}={value}" for name, value in starts.items()]
    if interface == "ModelExchange":
        args += ["--model-exchange", "WideIntegers"]
    cablesim_run(cablesim, args, tmp_path)
    lines = (tmp_path / "r.csv").read_text().splitlines()
    assert lines[0] == '"time","u64_out","i64_out"'
    assert [[int(v) for v in line.split(",")[1:]] for line in lines[1:]] == [[2**64 - 1, -2**63]] * 3
