//! The import crate's example (`crates/fmi-import/examples/step.rs`), the fifteen lines that open any FMU and
//! step it, run on the export crate's mass-spring model through FMI 2.0 and FMI 3.0: the closed form at 3 s, and
//! a model that ends the run (Stair) ends the example's loop at the time it asked.

mod common;

#[path = "../../fmi-import/examples/step.rs"]
mod step;

use common::{example_fmu, example_fmu3};
use fmi_import::instance::Value;

fn real(v: &Value) -> f64 {
    match v {
        Value::Real(x) => *x,
        other => panic!("not a Real: {other:?}"),
    }
}

#[test]
fn the_example_steps_an_fmu_of_either_standard_as_the_closed_form_says() {
    // MassSpring: m = 1, k = 4, c = 0.5, x(0) = 1, v(0) = 0, F = 0.
    let (w, zeta): (f64, f64) = (2.0, 0.5 / (2.0 * 2.0));
    let wd = w * (1.0 - zeta * zeta).sqrt();
    let t = 3.0;
    let exact = (-zeta * w * t).exp() * ((wd * t).cos() + zeta * w / wd * (wd * t).sin());
    for fmu in [example_fmu("MassSpring"), example_fmu3("MassSpring")] {
        let rows = step::run(&fmu, 3.0, 0.01).unwrap();
        assert_eq!(rows.len(), 301, "{}", fmu.display());
        let (time, last) = rows.last().unwrap();
        assert!((time - 3.0).abs() < 1e-12);
        assert!((real(&last[0]) - exact).abs() < 1e-9, "{}: x(3) = {:?}, exact {exact}", fmu.display(), last[0]);
    }
}

#[test]
fn the_example_stops_where_the_model_ends_the_run() {
    for fmu in [example_fmu("Stair"), example_fmu3("Stair")] {
        let rows = step::run(&fmu, 10.0, 0.2).unwrap();
        let (time, _) = rows.last().unwrap();
        assert!((time - 9.0).abs() < 1e-9, "{}: the last row at {time}", fmu.display());
    }
    let missing = step::run(std::path::Path::new("no/such.fmu"), 1.0, 0.1).unwrap_err().to_string();
    assert!(missing.contains("no/such.fmu"), "{missing}");
}
