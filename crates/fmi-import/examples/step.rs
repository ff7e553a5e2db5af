//! Opens any FMU (an `.fmu` or an extracted folder, FMI 2.0 or 3.0), runs it as co-simulation from 0 to `stop`
//! in steps of `step` and prints its outputs: `cargo run -p fmi-import --example step -- M.fmu 3 0.01`.

use std::path::Path;
use std::rc::Rc;

use fmi_import::fmu::Fmu;
use fmi_import::instance::{Experiment, Interface, Slave, StepOutcome, Value};

/// The times from 0 to `stop` (or to where the model ended the run) and the FMU's outputs at each.
pub fn run(path: &Path, stop: f64, step: f64) -> fmi_import::Result<Vec<(f64, Vec<Value>)>> {
    let fmu = Rc::new(Fmu::open(path)?);
    let outputs: Vec<_> = fmu.description.outputs().cloned().collect();
    let slave = Slave::instantiate(fmu, "instance", false, Interface::CoSimulation)?;
    slave.setup_experiment(Experiment { start: 0.0, stop: Some(stop), tolerance: None })?;
    slave.enter_initialization_mode()?;
    slave.exit_initialization_mode()?;
    let row =
        |t: f64| -> fmi_import::Result<_> { Ok((t, outputs.iter().map(|v| slave.get(v)).collect::<Result<_, _>>()?)) };
    let mut rows = vec![row(0.0)?];
    for k in 0..(stop / step).round() as usize {
        match slave.do_step(k as f64 * step, step)? {
            StepOutcome::Completed => rows.push(row((k + 1) as f64 * step)?),
            StepOutcome::Terminated { at } | StepOutcome::Discarded { last_successful_time: at } => {
                rows.push(row(at)?);
                break;
            }
        }
    }
    slave.terminate()?;
    Ok(rows)
}

#[allow(dead_code)] // the master's tests include `run` without `main`
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let number = |k: usize, default: f64| args.get(k).map_or(Ok(default), |a| a.parse::<f64>());
    let (Some(path), Ok(stop), Ok(step)) = (args.get(1), number(2, 1.0), number(3, 0.01)) else {
        eprintln!("usage: step FMU [STOP] [STEP]");
        std::process::exit(2);
    };
    match run(Path::new(path), stop, step) {
        Ok(rows) => rows.iter().for_each(|(t, values)| println!("{t} {values:?}")),
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(1);
        }
    }
}
