//! `cablesim._native`: cablesim's library in the Python process (PyO3, the stable ABI from Python 3.9 on). The
//! Python package `cablesim` wraps it: its `run` returns a numpy structured array, its errors are the exception
//! classes declared here, which keep the facts of cablesim's error (the instance, function, status and log of a
//! failed FMI call; the option or the spec field at fault). The simulation runs with the GIL released; every
//! 4096 steps it takes the GIL back to report progress and to see Ctrl-C, which stops the run cleanly (the FMUs
//! terminated and freed, nothing half-written) and raises KeyboardInterrupt. No panic crosses into Python: PyO3
//! turns one into a PanicException, and the run's own code returns errors.

use std::path::PathBuf;

use pyo3::create_exception;
use pyo3::exceptions::{PyException, PyKeyboardInterrupt};
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict};

use cablesim::error::Error;
use cablesim::input::InputTable;
use cablesim::run::{OptionNames, RunOptions};
use cablesim::sinks::Results;
use cablesim::study::output::{runs_text, summary_text};
use cablesim::study::Plan;
use cablesim::system::{Event, OnDiscard, Schedule};
use std::sync::atomic::{AtomicU64, Ordering};

create_exception!(
    _native,
    CablesimError,
    PyException,
    "cablesim refused the input or the run failed; `headline` says it in one line."
);
create_exception!(
    _native,
    FmuError,
    CablesimError,
    "An FMU failed: `instance`, `function`, `status` and `log` (its last messages) say how."
);
create_exception!(
    _native,
    OptionError,
    CablesimError,
    "An argument is wrong: `option` names it, `value` is what was given."
);
create_exception!(_native, SpecError, CablesimError, "A field of a spec file is wrong: `file`, `field`.");
create_exception!(_native, FileError, CablesimError, "A file could not be read or written: `path`.");

/// How `run`'s keyword arguments are named in errors.
const PYTHON_NAMES: OptionNames = OptionNames {
    stop: "stop",
    step: "step",
    step_of: "step_of",
    connect: "connections",
    set: "parameters",
    outputs: "outputs",
    model_exchange: "model_exchange",
    tolerance: "tolerance",
    name: "names",
};

/// The Python exception of `e`, its facts as attributes.
fn to_python(py: Python<'_>, e: Error) -> PyErr {
    if e.is_interrupted() {
        return PyKeyboardInterrupt::new_err("interrupted: the run was stopped and its FMUs freed");
    }
    let message = e.to_string();
    let err = match (e.fmi_failure(), e.root()) {
        (Some(_), _) => FmuError::new_err(message),
        (None, Error::Option { .. }) => OptionError::new_err(message),
        (None, Error::Spec { .. }) => SpecError::new_err(message),
        (None, Error::Io { .. }) => FileError::new_err(message),
        _ => CablesimError::new_err(message),
    };
    let value = err.value(py);
    let _ = value.setattr("headline", e.headline());
    if let Some((instance, function, status, log)) = e.fmi_failure() {
        let _ = value.setattr("instance", instance);
        let _ = value.setattr("function", function);
        let _ = value.setattr("status", format!("{status:?}"));
        let _ = value.setattr("log", log.to_vec());
    }
    match e.root() {
        Error::Option { option, value: given, .. } => {
            let _ = value.setattr("option", option.as_str());
            let _ = value.setattr("value", given.as_str());
        }
        Error::Spec { file, field, .. } => {
            let _ = value.setattr("file", file.display().to_string());
            let _ = value.setattr("field", field.as_str());
        }
        Error::Io { path, .. } => {
            let _ = value.setattr("path", path.display().to_string());
        }
        _ => {}
    }
    err
}

fn schedule(name: &str) -> PyResult<Schedule> {
    match name {
        "gauss-seidel" => Ok(Schedule::GaussSeidel),
        "jacobi" => Ok(Schedule::Jacobi),
        "sampled" => Ok(Schedule::Sampled),
        other => Err(OptionError::new_err(format!(
            "schedule {other:?}: use \"gauss-seidel\" (the default), \"jacobi\" or \"sampled\""
        ))),
    }
}

fn solver(name: &str) -> PyResult<cablesim::continuous::Solver> {
    match name {
        "dormand-prince" => Ok(cablesim::continuous::Solver::DormandPrince),
        "bdf" => Ok(cablesim::continuous::Solver::Bdf),
        other => Err(OptionError::new_err(format!("solver {other:?}: use \"dormand-prince\" or \"bdf\""))),
    }
}

/// What a run hands back: the column names (time first), the rows as little-endian f64, row-major, and the
/// report.
type RunResult = (Vec<String>, Py<PyBytes>, Py<PyDict>);

/// Runs a system (one SSP, or FMUs) in this process; see the `cablesim` package's `run`.
#[pyfunction]
#[pyo3(signature = (inputs, *, start=None, stop=None, step=None, step_of=vec![], schedule="gauss-seidel",
    connections=vec![], parameters=vec![], input_csv=None, outputs=None, output_interval=1, model_exchange=vec![],
    tolerance=None, solver="dormand-prince", names=vec![], allow_discard=false, allow_nonfinite=false,
    event_rows=false, progress=None))]
#[allow(clippy::too_many_arguments)]
fn run(
    py: Python<'_>,
    inputs: Vec<PathBuf>,
    start: Option<f64>,
    stop: Option<f64>,
    step: Option<f64>,
    step_of: Vec<String>,
    schedule: &str,
    connections: Vec<String>,
    parameters: Vec<String>,
    input_csv: Option<String>,
    outputs: Option<Vec<String>>,
    output_interval: u64,
    model_exchange: Vec<String>,
    tolerance: Option<f64>,
    solver: &str,
    names: Vec<String>,
    allow_discard: bool,
    allow_nonfinite: bool,
    event_rows: bool,
    progress: Option<Py<PyAny>>,
) -> PyResult<RunResult> {
    if output_interval == 0 {
        return Err(OptionError::new_err("output_interval 0: record every k-th point, k >= 1"));
    }
    let input = input_csv.map(|text| InputTable::parse(&text, "inputs")).transpose().map_err(|e| to_python(py, e))?;
    let options = RunOptions {
        inputs,
        start,
        stop,
        step,
        step_of,
        schedule: self::schedule(schedule)?,
        connections,
        values: parameters,
        input,
        outputs,
        output_interval,
        log_all: false,
        model_exchange,
        tolerance,
        solver: self::solver(solver)?,
        names,
        identifier_names: false,
        on_discard: if allow_discard { OnDiscard::HoldComponent } else { OnDiscard::EndRun },
        allow_nonfinite,
        event_rows,
        option_names: PYTHON_NAMES,
    };
    let mut notes: Vec<String> = vec![];
    // What the progress callback raised, which stops the run and is what the caller sees.
    let mut raised: Option<PyErr> = None;
    let outcome = py.detach(|| {
        fmi_import::interrupt::clear();
        let (mut system, _ssp) = options.system(&mut |n| notes.push(n))?;
        let mut results = Results::default();
        let mut events: Vec<String> = vec![];
        let report = system.run(&mut results, &mut |event| match event {
            Event::Progress { time, fraction } => {
                Python::attach(|py| {
                    if py.check_signals().is_err() {
                        fmi_import::interrupt::request();
                    } else if let Some(callback) = &progress {
                        if let Err(e) = callback.call1(py, (*time, *fraction)) {
                            raised = Some(e);
                            fmi_import::interrupt::request();
                        }
                    }
                });
            }
            Event::Discarded(d) => events.push(d.to_string()),
            Event::Ended(e) => events.push(e.to_string()),
            Event::EndsEarly { at, stop } => {
                events.push(format!("stopping at t = {at}: not every FMU can take the shorter last step to {stop}"))
            }
            Event::Unrecorded(left) => {
                events.push(format!("not recorded (Clocks have no value between their ticks): {}", left.join(", ")))
            }
        });
        fmi_import::interrupt::clear();
        report.map(|r| (results, r, events))
    });
    if let Some(e) = raised {
        return Err(e);
    }
    let (results, report, events) = outcome.map_err(|e| to_python(py, e))?;
    let mut names = vec!["time".to_string()];
    names.extend(results.names.iter().cloned());
    let mut bytes = Vec::with_capacity(8 * names.len() * results.times.len());
    for (k, t) in results.times.iter().enumerate() {
        bytes.extend(t.to_le_bytes());
        for column in &results.columns {
            bytes.extend(column[k].to_le_bytes());
        }
    }
    let summary = PyDict::new(py);
    summary.set_item("rows", report.rows)?;
    summary.set_item("end_time", report.end_time)?;
    summary.set_item("complete", report.complete)?;
    summary.set_item("discarded", report.discarded.iter().map(|d| d.to_string()).collect::<Vec<_>>())?;
    summary.set_item("ended_by", report.ended_by.as_ref().map(|e| e.to_string()))?;
    summary.set_item("events", events)?;
    summary.set_item("notes", notes)?;
    Ok((names, PyBytes::new(py, &bytes).unbind(), summary.unbind()))
}

/// Runs a study spec's runs (`runs`: (first, end), default all) on `threads` threads (0: every core) and returns
/// (runs.csv's text, summary.json's text), as `cablesim sweep` writes them; `progress(done, total)` hears each
/// finished run. The study runs on threads of its own while this one waits without the GIL, taking it every
/// 50 ms to see Ctrl-C: then no new run starts, and KeyboardInterrupt is raised once the runs under way have
/// finished (its message says how many had).
#[pyfunction]
#[pyo3(signature = (spec, *, system=None, threads=0, runs=None, progress=None))]
fn sweep(
    py: Python<'_>,
    spec: PathBuf,
    system: Option<PathBuf>,
    threads: usize,
    runs: Option<(u64, u64)>,
    progress: Option<Py<PyAny>>,
) -> PyResult<(String, String)> {
    let plan = Plan::from_file(&spec, system.as_deref()).map_err(|e| to_python(py, e))?;
    let range = match runs {
        Some((first, end)) if first <= end && end <= plan.runs() => first..end,
        Some((first, end)) => {
            return Err(OptionError::new_err(format!(
                "runs ({first}, {end}): the spec has {} runs; give (first, end) with first <= end <= {}",
                plan.runs(),
                plan.runs()
            )))
        }
        None => 0..plan.runs(),
    };
    let total = range.end - range.start;
    let done = AtomicU64::new(0);
    let mut raised: Option<PyErr> = None;
    let (rows, interrupted) = py.detach(|| {
        fmi_import::interrupt::clear();
        let outcome = std::thread::scope(|scope| {
            let worker = scope.spawn(|| plan.execute(range, threads, &|n| done.store(n, Ordering::Relaxed)));
            let mut reported = 0;
            // Reports the finished runs when their count changed; the last report follows the last run.
            let mut report = |py: Python<'_>, raised: &mut Option<PyErr>| {
                let now = done.load(Ordering::Relaxed);
                if let (Some(callback), true, None) = (&progress, now != reported, &*raised) {
                    reported = now;
                    if let Err(e) = callback.call1(py, (now, total)) {
                        *raised = Some(e);
                        fmi_import::interrupt::request();
                    }
                }
            };
            while !worker.is_finished() {
                std::thread::sleep(std::time::Duration::from_millis(50));
                Python::attach(|py| {
                    if py.check_signals().is_err() {
                        fmi_import::interrupt::request();
                    } else {
                        report(py, &mut raised);
                    }
                });
            }
            let rows = worker.join().expect("the study's thread returns its rows");
            Python::attach(|py| report(py, &mut raised));
            rows
        });
        let interrupted = fmi_import::interrupt::is_set();
        fmi_import::interrupt::clear();
        (outcome, interrupted)
    });
    if let Some(e) = raised {
        return Err(e);
    }
    let rows = rows.map_err(|e| to_python(py, e))?;
    if interrupted {
        return Err(PyKeyboardInterrupt::new_err(format!(
            "interrupted: {} of {total} runs finished (no new run was started)",
            rows.len()
        )));
    }
    Ok((runs_text(&plan, &rows), summary_text(&plan, &rows, false, &[])))
}

/// The text of a study spec as a worker gets it: what it includes merged in, its system's path absolute (or
/// `system`).
#[pyfunction]
#[pyo3(signature = (spec, *, system=None))]
fn resolved(py: Python<'_>, spec: PathBuf, system: Option<PathBuf>) -> PyResult<String> {
    let mut resolved = cablesim::study::spec::StudySpec::from_file(&spec).map_err(|e| to_python(py, e))?;
    if let Some(s) = system {
        resolved.system = Some(s);
    }
    resolved.to_toml().map_err(|e| to_python(py, e))
}

/// What a study spec plans: {"system": the system's path, "runs": how many runs}.
#[pyfunction]
#[pyo3(signature = (spec, *, system=None))]
fn plan(py: Python<'_>, spec: PathBuf, system: Option<PathBuf>) -> PyResult<Py<PyDict>> {
    let plan = Plan::from_file(&spec, system.as_deref()).map_err(|e| to_python(py, e))?;
    let info = PyDict::new(py);
    info.set_item("system", plan.system.as_str())?;
    info.set_item("runs", plan.runs())?;
    Ok(info.unbind())
}

/// Linearizes a system (one SSP, or FMUs) at an operating point, as `cablesim linearize` does; returns the
/// linearization as `linearization.json` holds it (text) and the summary `cablesim linearize` prints. The run to
/// the operating point releases the GIL.
#[pyfunction]
#[pyo3(signature = (system, *, at=None, start=None, step=None, step_of=vec![], connections=vec![],
    parameters=vec![], inputs=vec![], outputs=vec![], sampled=vec![], tolerance=None, solver="dormand-prince",
    names=vec![]))]
#[allow(clippy::too_many_arguments)]
fn linearize(
    py: Python<'_>,
    system: Vec<PathBuf>,
    at: Option<f64>,
    start: Option<f64>,
    step: Option<f64>,
    step_of: Vec<String>,
    connections: Vec<String>,
    parameters: Vec<String>,
    inputs: Vec<String>,
    outputs: Vec<String>,
    sampled: Vec<String>,
    tolerance: Option<f64>,
    solver: &str,
    names: Vec<String>,
) -> PyResult<(String, String)> {
    let mut run = RunOptions::new(system);
    (run.start, run.step, run.tolerance, run.solver) = (start, step, tolerance, self::solver(solver)?);
    (run.step_of, run.connections, run.values, run.names) = (step_of, connections, parameters, names);
    run.option_names = PYTHON_NAMES;
    let options = cablesim::linear::LinearizeOptions { at, inputs, outputs, sampled };
    let l = py.detach(|| cablesim::linear::linearize(&run, &options, &mut |_| {})).map_err(|e| to_python(py, e))?;
    let json = serde_json::to_string(&cablesim::linear::output::json(&l))
        .map_err(|e| CablesimError::new_err(format!("the linearization as JSON: {e}")))?;
    Ok((json, cablesim::linear::output::summary(&l)))
}

/// The variables of an FMU, or of a system's components and its connections, as `cablesim info` prints them.
#[pyfunction]
fn info(py: Python<'_>, path: PathBuf) -> PyResult<String> {
    let (components, system) = cablesim::info::listings(&path).map_err(|e| to_python(py, e))?;
    let mut text = cablesim::info::table(&components);
    if let Some(system) = system {
        text += &cablesim::info::system_table(&system);
    }
    Ok(text)
}

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("CablesimError", m.py().get_type::<CablesimError>())?;
    m.add("FmuError", m.py().get_type::<FmuError>())?;
    m.add("OptionError", m.py().get_type::<OptionError>())?;
    m.add("SpecError", m.py().get_type::<SpecError>())?;
    m.add("FileError", m.py().get_type::<FileError>())?;
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add_function(wrap_pyfunction!(info, m)?)?;
    m.add_function(wrap_pyfunction!(sweep, m)?)?;
    m.add_function(wrap_pyfunction!(resolved, m)?)?;
    m.add_function(wrap_pyfunction!(plan, m)?)?;
    m.add_function(wrap_pyfunction!(linearize, m)?)?;
    Ok(())
}
