//! No panic crosses the C boundary: a model that panics in DoStep, driven through the same generic helpers
//! the exported functions call, gives fmi2Error with a logged reason and an instance in the error state.

use std::ffi::CString;

use fmi_export::export::{self, sys, ERROR, OK};
use fmi_export::{Definition, Model, ModelInfo, StepError, TableBuilder, Values};
use fmi_import::instance::{callbacks, LogSink};

#[derive(Clone)]
struct Bomb;

impl Model for Bomb {
    type Vars = usize;
    const INFO: ModelInfo = ModelInfo {
        model_name: "Bomb",
        model_identifier: "Bomb",
        description: "panics in DoStep",
        version: "1",
        generation_tool: "test",
        start_time: 0.0,
        stop_time: 1.0,
        step_size: 0.1,
    };
    fn declare(t: &mut TableBuilder) -> usize {
        t.output("y", None, "always 1", &[])
    }
    fn build(_: &Values, _: &usize) -> Result<Self, String> {
        Ok(Bomb)
    }
    fn update_outputs(&mut self, values: &mut Values, y: &usize, _: f64) -> Result<(), String> {
        values.set_real(*y, 1.0);
        Ok(())
    }
    fn do_step(&mut self, _: &Values, _: &usize, _: f64, _: f64) -> Result<(), StepError> {
        panic!("boom in do_step")
    }
    fn save_state(&self, _: &mut Vec<f64>) {}
    fn load_state(&mut self, _: &[f64]) -> Result<(), String> {
        Ok(())
    }
}

#[test]
fn a_panicking_model_returns_fmi2_error_with_a_message() {
    let sink = LogSink::default();
    let cb = callbacks(&sink);
    let guid = CString::new(Definition::<Bomb>::new().guid()).unwrap();
    unsafe {
        let c = export::instantiate::<Bomb>(
            c"bomb".as_ptr(),
            sys::fmi2CoSimulation,
            guid.as_ptr(),
            std::ptr::null(),
            &cb,
            0,
            0,
        );
        assert!(!c.is_null(), "{}", sink.tail(5).join("\n"));
        assert_eq!(export::enter_initialization_mode::<Bomb>(c), OK);
        assert_eq!(export::exit_initialization_mode::<Bomb>(c), OK);
        assert_eq!(export::do_step::<Bomb>(c, 0.0, 0.1, 1), ERROR);
        let log = sink.tail(5).join("\n");
        assert!(log.contains("fmi2DoStep: internal error") && log.contains("boom in do_step"), "{log}");
        // The instance is now in the error state: Get still answers, stepping is refused.
        let mut y = [0.0];
        assert_eq!(export::get_real::<Bomb>(c, [0u32].as_ptr(), 1, y.as_mut_ptr()), OK);
        assert_eq!(y[0], 1.0);
        assert_eq!(export::do_step::<Bomb>(c, 0.0, 0.1, 1), ERROR);
        assert!(sink.tail(1).join("\n").contains("Illegal call sequence"));
        export::free_instance::<Bomb>(c);
    }
}
