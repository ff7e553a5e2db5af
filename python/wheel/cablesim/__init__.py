"""cablesim in Python: the FMI 2.0 and 3.0 master of the cablerobot project, run in this process.

    import cablesim, cablerobot
    result, status = cablesim.run(cablerobot.ssp("CableRobot"), stop=20.0, outputs=["plant.y", "controller.e_*"])
    result["plant.y"]          # a numpy structured array: "time", then one field per recorded variable

`run` takes what `cablesim run` takes, as keywords; it equals the command line's run to the last bit. `linearize`
gives the system's linear model at an operating point (A, B, C, D as numpy arrays, the eigenvalues, the modes and
the verdict), as `cablesim linearize` does. Errors are
`CablesimError` and its subclasses, which keep the facts: `FmuError` (`instance`, `function`, `status`, `log`),
`OptionError` (`option`, `value`), `SpecError` (`file`, `field`), `FileError` (`path`); every one has `headline`.
The run releases the GIL; Ctrl-C stops it cleanly and raises KeyboardInterrupt.
"""

import csv
import io
import json
import numbers
import os

import numpy as np

from ._native import CablesimError, FileError, FmuError, OptionError, SpecError, __version__
from . import _native

__all__ = ["run", "sweep", "info", "linearize", "CablesimError", "FmuError", "OptionError", "SpecError", "FileError", "__version__"]


def _option_error(option, value, message):
    e = OptionError(f"{option} {value}: {message}")
    e.option, e.value, e.headline = option, str(value), f"{option} {value}: {message}"
    return e


def _value_text(name, value):
    """A parameter's value as cablesim reads it: a float exactly (repr), a bool as true/false."""
    if isinstance(value, (bool, np.bool_)):
        return "true" if value else "false"
    if isinstance(value, numbers.Integral):
        return str(int(value))
    if isinstance(value, numbers.Real):
        return repr(float(value))
    if isinstance(value, str):
        return value
    raise _option_error("parameters", f"{name}={value!r}", f"a number, a bool or a str, not {type(value).__name__}")


def _columns_of(inputs):
    """(names, columns) of an input table: a numpy structured array, a pandas DataFrame or a dict of arrays,
    each with a "time" column."""
    if hasattr(inputs, "columns") and hasattr(inputs, "to_numpy"):  # a pandas DataFrame
        names = [str(c) for c in inputs.columns]
        columns = [inputs[c].to_numpy() for c in inputs.columns]
    elif isinstance(inputs, np.ndarray) and inputs.dtype.names:
        if inputs.ndim != 1:
            raise _option_error("inputs", f"shape {inputs.shape}", "a structured array of one dimension (one row per time)")
        names = list(inputs.dtype.names)
        columns = [inputs[n] for n in names]
    elif isinstance(inputs, dict):
        names = [str(k) for k in inputs]
        columns = [np.asarray(v) for v in inputs.values()]
    else:
        raise _option_error("inputs", type(inputs).__name__,
                            "a numpy structured array, a pandas DataFrame or a dict of columns, with a \"time\" column")
    if not names or names[0] != "time":
        raise _option_error("inputs", ", ".join(names[:4]), "the first column must be \"time\"")
    rows = len(columns[0])
    for name, column in zip(names, columns):
        if column.ndim != 1 or len(column) != rows:
            raise _option_error("inputs", name, f"a column of {rows} numbers, got shape {column.shape}")
        if column.dtype.kind not in "biuf":
            raise _option_error("inputs", name, f"numbers (int, float or bool), got dtype {column.dtype}")
    return names, columns


def _input_csv(inputs):
    """The input table as the CSV text `cablesim run --input` reads, every number exact."""
    names, columns = _columns_of(inputs)
    lines = [",".join(f'"{n}"' for n in names)]
    for row in zip(*columns):
        cells = []
        for v in row:
            if isinstance(v, (bool, np.bool_)):
                cells.append("true" if v else "false")
            elif isinstance(v, (numbers.Integral, np.integer)):
                cells.append(str(int(v)))
            else:
                cells.append(repr(float(v)))
        lines.append(",".join(cells))
    return "\n".join(lines) + "\n"


def _system_paths(system):
    """The system's paths (one SSP, or one FMU or a list of them), each refused as FileError if it is not there."""
    paths = [os.fspath(p) for p in (system if isinstance(system, (list, tuple)) else [system])]
    for path in paths:
        if not os.path.exists(path):
            e = FileError(f"{path}: no such file or folder")
            e.path, e.headline = path, f"{path}: no such file or folder"
            raise e
    return paths


def _as_list(value):
    return [value] if isinstance(value, str) else list(value or [])


def _numbers(**values):
    """Each keyword as a float (None kept), refused as OptionError where it is no number."""
    for name, value in values.items():
        if value is not None and not (isinstance(value, numbers.Real) and not isinstance(value, bool)):
            raise _option_error(name, repr(value), "a number")
    return {name: None if value is None else float(value) for name, value in values.items()}


def _settings(step_of, parameters):
    """step_of and parameters as the `component=seconds` and `component.var=value` texts cablesim reads."""
    return ([f"{c}={_value_text(c, s)}" for c, s in (step_of or {}).items()],
            [f"{k}={_value_text(k, v)}" for k, v in (parameters or {}).items()])


def _progress_callback(progress):
    """A callable as it is, True as a tqdm bar (None without tqdm), None as no progress."""
    if progress is not True:
        return progress
    try:
        from tqdm.auto import tqdm
    except ImportError:
        return None
    bar = tqdm(total=100, unit="%", leave=False)

    def update(time, fraction):
        bar.n = round(100 * fraction, 1)
        bar.set_postfix_str(f"t = {time:.3f} s")
        bar.refresh()
    return update


def run(system, *, stop=None, start=None, step=None, outputs=None, parameters=None, inputs=None,
        model_exchange=None, tolerance=None, solver="dormand-prince", schedule="gauss-seidel", step_of=None,
        connections=None, names=None, output_interval=1, allow_discard=False, allow_nonfinite=False,
        event_rows=False, progress=None):
    """Runs `system` (an SSP path, or one FMU path or a list of them) and returns (result, status).

    result: a numpy structured array, a field per column as cablesim names them ("time", "plant.y", ...).
    status: a dict: rows, end_time, complete, discarded, ended_by, events, notes (the defaults taken).

    outputs: names or patterns to record (default: every output); parameters: {"plant.K": 2000.0, ...};
    inputs: a structured array, DataFrame or dict with a "time" column and one column per input (component.var),
    interpolated as `cablesim run --input` interpolates; model_exchange: component names or patterns;
    schedule: "gauss-seidel", "jacobi" or "sampled"; step_of: {"controller": 0.01}; connections:
    ["a.y=b.u", ...]; progress: a callable(time, fraction), or True for a tqdm bar (when tqdm is installed).
    """
    inputs_list = _system_paths(system)
    if isinstance(outputs, str):
        outputs = [outputs]
    times = _numbers(start=start, stop=stop, step=step, tolerance=tolerance)
    step_of, parameters = _settings(step_of, parameters)
    names_out, data, status = _native.run(
        inputs_list,
        start=times["start"],
        stop=times["stop"],
        step=times["step"],
        step_of=step_of,
        schedule=schedule,
        connections=_as_list(connections),
        parameters=parameters,
        input_csv=None if inputs is None else _input_csv(inputs),
        outputs=None if outputs is None else list(outputs),
        output_interval=int(output_interval),
        model_exchange=_as_list(model_exchange),
        tolerance=times["tolerance"],
        solver=solver,
        names=list(names or []),
        allow_discard=bool(allow_discard),
        allow_nonfinite=bool(allow_nonfinite),
        event_rows=bool(event_rows),
        progress=_progress_callback(progress),
    )
    dtype = np.dtype([(n, "<f8") for n in names_out])
    result = np.frombuffer(data, dtype=dtype).copy()
    return result, status


def info(path):
    """The variables of an FMU (or of an SSP's components, and its connections), as `cablesim info` prints them."""
    return _native.info(os.fspath(path))


def _runs_table(text):
    """runs.csv's text as a pandas DataFrame, or without pandas a numpy structured array (numbers as float64,
    an empty cell NaN; the variant, status and reason as text)."""
    try:
        import pandas
    except ImportError:
        pandas = None
    if pandas is not None:
        return pandas.read_csv(io.StringIO(text))
    rows = list(csv.reader(io.StringIO(text)))
    names, body = rows[0], rows[1:]
    columns = list(zip(*body)) if body else [[] for _ in names]
    fields, data = [], []
    for name, column in zip(names, columns):
        try:
            values = [float(c) if c != "" else float("nan") for c in column]
            fields.append((name, "<f8"))
        except ValueError:
            values = list(column)
            fields.append((name, f"U{max([len(c) for c in column] + [1])}"))
        data.append(values)
    table = np.empty(len(body), dtype=fields)
    for (name, _), values in zip(fields, data):
        table[name] = values
    return table


def sweep(spec, *, system=None, threads=0, runs=None, progress=None):
    """Runs a study spec (the file `cablesim sweep` takes) on `threads` threads (0: every core) in this process;
    returns (runs, summary): runs.csv as a pandas DataFrame (a numpy structured array without pandas) and
    summary.json as a dict, both as `cablesim sweep` writes them. runs: (first, end) of the run indices;
    progress: a callable(done, total), or True for a tqdm bar."""
    spec = os.fspath(spec)
    if not os.path.isfile(spec):
        e = FileError(f"{spec}: no such file")
        e.path, e.headline = spec, f"{spec}: no such file"
        raise e
    callback = progress
    if progress is True:
        try:
            from tqdm.auto import tqdm
            bar = tqdm(unit="run", leave=False)

            def callback(done, total):
                bar.total = total
                bar.n = done
                bar.refresh()
        except ImportError:
            callback = None
    runs_csv, summary_json = _native.sweep(spec, system=None if system is None else os.fspath(system),
                                           threads=int(threads), runs=None if runs is None else tuple(runs),
                                           progress=callback)
    return _runs_table(runs_csv), json.loads(summary_json)


def linearize(system, *, at=None, inputs=(), outputs=(), sampled=(), parameters=None, start=None, step=None,
              step_of=None, connections=None, tolerance=None, solver="dormand-prince", names=None):
    """Linearizes `system` (an SSP path, or FMU paths) at the state it reaches at `at` (default: its start), as
    `cablesim linearize` does, and returns a dict:

    A, B, C, D: numpy arrays of the closed loop (x[k+1] = A x[k] + ... where `sampled` names components, sampled
    at their step); states, inputs, outputs: their names (component.variable); eigenvalues: a complex array;
    modes: each with re, im, pair, frequency_hz, damping and its dominant states; verdict: stable, abscissa (the
    largest real part, or |z|), margin and its text; components: how each was linearized; operating_point;
    period (None: continuous); summary: what `cablesim linearize` prints.

    inputs: external inputs (the columns of B and D), outputs: the rows of C and D, each component.variable.
    """
    paths = _system_paths(system)
    times = _numbers(at=at, start=start, step=step, tolerance=tolerance)
    step_of, parameters = _settings(step_of, parameters)
    text, summary = _native.linearize(
        paths,
        at=times["at"],
        start=times["start"],
        step=times["step"],
        step_of=step_of,
        connections=_as_list(connections),
        parameters=parameters,
        inputs=_as_list(inputs),
        outputs=_as_list(outputs),
        sampled=_as_list(sampled),
        tolerance=times["tolerance"],
        solver=solver,
        names=list(names or []),
    )
    result = json.loads(text)
    for key, rows, columns in (("A", "states", "states"), ("B", "states", "inputs"), ("C", "outputs", "states"),
                               ("D", "outputs", "inputs")):
        result[key] = np.array(result[key], dtype=float).reshape(len(result[rows]), len(result[columns]))
    result["eigenvalues"] = np.array([complex(e["re"], e["im"]) for e in result["eigenvalues"]])
    result["summary"] = summary
    return result
