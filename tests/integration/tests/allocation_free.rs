//! The hot paths allocate nothing: a counting global allocator (counting the calling thread's allocations, so
//! that tests running beside each other do not interfere) sees no allocation during plant steps and controller
//! evaluations, during the export layer's fmi2GetReal, fmi2SetReal and fmi2DoStep (and their FMI 3.0 peers), or in
//! the master's step loop (on FMI 2.0 and FMI 3.0 FMUs).
//! (An FMU's own allocations go to its own allocator; the export-layer test covers them in this process.)

use std::alloc::{GlobalAlloc, Layout, System as SystemAllocator};
use std::cell::Cell;
use std::ffi::CString;

use cablerobot::control::{CompositeController, ControllerInput, Reference};
use cablerobot::integrate::{Solver, SolverMemory};
use cablerobot::plant::{ElasticPlant, Plant, PlantInput};
use cablerobot::scenario::{paper_controller_params, paper_plant_params};
use cablerobot_integration_tests::fmu_dir;
use cablesim::sinks::{CsvWriter, Sink};
use cablesim::ssp::SspSystem;
use cablesim::system::{ComponentSpec, ConnectionSpec, Outputs, Schedule, System, SystemSpec};
use fmi_export::example::{MassSpring, Passthrough};
use fmi_export::export::{self, sys, OK};
use fmi_export::{Definition, Model};
use fmi_import::instance::{callbacks, LogSink};
use nalgebra::Vector3;

struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

fn allocations() -> usize {
    ALLOCATIONS.with(Cell::get)
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        // try_with: during thread teardown the counter may be gone; those allocations are not ours to count.
        let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
        unsafe { SystemAllocator.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { SystemAllocator.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn plant_steps_and_controller_evaluations_do_not_allocate() {
    let plant = ElasticPlant::new(paper_plant_params()).unwrap();
    let eq = plant.initial_state(Vector3::new(0.05, 0.2, 0.1), 10.0).unwrap();
    let input = PlantInput::torques(eq.holding_torques * 1.01);
    let mut controller = CompositeController::new(paper_controller_params()).unwrap();
    let dp = Solver::DormandPrince { rtol: 1e-8, atol: 1e-10, max_step: 1e-3 };
    let (mut s1, mut s2) = (eq.state, eq.state);
    let (mut m1, mut m2) = (SolverMemory::default(), SolverMemory::default());
    let before = allocations();
    for k in 0..200 {
        let t = k as f64 * 1e-3;
        plant.advance(&mut s1, &input, t, t + 1e-3, &Solver::Rk4 { step: 1e-4 }, &mut m1).unwrap();
        plant.advance(&mut s2, &input, t, t + 1e-3, &dp, &mut m2).unwrap();
        let out = plant.outputs(&s1, &input).unwrap();
        let u = controller
            .evaluate(&ControllerInput {
                pose: out.pose,
                pose_rate: out.pose_rate,
                cable_length_rates: out.cable_length_rates,
                motor_length_rates: out.motor_length_rates,
                reference: Reference::Paper.sample(t),
            })
            .unwrap();
        controller.advance_integral(&u.error, 1e-3);
    }
    let allocated = allocations() - before;
    assert_eq!(allocated, 0, "{allocated} allocations in 200 steps");
}

/// 1000 rounds of what a master calls every step, through the export layer's C-boundary helpers.
fn export_calls_allocate_nothing<M: Model>(input: &str, output: &str) {
    let sink = LogSink::default();
    let cb = callbacks(&sink);
    let definition = Definition::<M>::new();
    let guid = CString::new(definition.guid()).unwrap();
    let vr = |name: &str| definition.table.iter().position(|v| v.name == name).unwrap() as u32;
    let (u, y) = ([vr(input)], [vr(output)]);
    unsafe {
        let c = export::instantiate::<M>(
            c"alloc".as_ptr(),
            sys::fmi2CoSimulation,
            guid.as_ptr(),
            std::ptr::null(),
            &cb,
            0,
            0,
        );
        assert!(!c.is_null(), "{}", sink.tail(5).join("\n"));
        assert_eq!(export::enter_initialization_mode::<M>(c), OK);
        assert_eq!(export::exit_initialization_mode::<M>(c), OK);
        let mut value = [0.0];
        let before = allocations();
        for k in 0..1000 {
            let t = k as f64 * 1e-3;
            assert_eq!(export::set_real::<M>(c, u.as_ptr(), 1, [t.sin()].as_ptr()), OK);
            assert_eq!(export::do_step::<M>(c, t, 1e-3, 1), OK);
            assert_eq!(export::get_real::<M>(c, y.as_ptr(), 1, value.as_mut_ptr()), OK);
        }
        let allocated = allocations() - before;
        assert_eq!(
            allocated,
            0,
            "{} allocated {allocated} times in 1000 rounds of SetReal, DoStep, GetReal",
            M::INFO.model_identifier
        );
        export::free_instance::<M>(c);
    }
}

/// The same through the FMI 3.0 layer: fmi3SetFloat64, fmi3DoStep, fmi3GetFloat64.
fn fmi3_export_calls_allocate_nothing<M: Model>(input: &str, output: &str) {
    use fmi_export::export3;
    use fmi_export::instance::states::SET;
    use fmi_export::{Value, VarType};
    let definition = Definition::<M>::new();
    let token = CString::new(definition.instantiation_token()).unwrap();
    let vr = |name: &str| definition.table.iter().position(|v| v.name == name).unwrap() as u32;
    let (u, y) = ([vr(input)], [vr(output)]);
    let ok = fmi_export::fmi3_sys::fmi3OK;
    unsafe {
        let c = export3::instantiate::<M>(
            fmi_export::instance::Interface::CoSimulation,
            c"alloc".as_ptr(),
            token.as_ptr(),
            std::ptr::null(),
            false,
            std::ptr::null_mut(),
            None,
            None,
        );
        assert!(!c.is_null());
        assert_eq!(export3::enter_initialization_mode::<M>(c, false, 0.0, 0.0, false, 0.0), ok);
        assert_eq!(export3::status3(export::exit_initialization_mode::<M>(c)), ok);
        let mut value = [0.0];
        let before = allocations();
        for k in 0..1000 {
            let t = k as f64 * 1e-3;
            let set = export3::set::<M, f64>(
                c,
                "fmi3SetFloat64",
                SET,
                u.as_ptr(),
                1,
                [t.sin()].as_ptr(),
                1,
                VarType::Real,
                |x| Ok(Value::Real(x)),
            );
            assert_eq!(set, ok);
            let null = std::ptr::null_mut();
            assert_eq!(export3::do_step::<M>(c, t, 1e-3, null, null, null, std::ptr::null_mut()), ok);
            let got = export3::get::<M, f64>(
                c,
                "fmi3GetFloat64",
                y.as_ptr(),
                1,
                value.as_mut_ptr(),
                1,
                VarType::Real,
                |v, o, _| {
                    if let Value::Real(x) = v {
                        *o = *x
                    }
                },
            );
            assert_eq!(got, ok);
        }
        let allocated = allocations() - before;
        assert_eq!(
            allocated,
            0,
            "{} allocated {allocated} times in 1000 rounds of fmi3SetFloat64, fmi3DoStep, fmi3GetFloat64",
            M::INFO.model_identifier
        );
        export::free_instance::<M>(c);
    }
}

#[test]
fn the_export_layers_step_calls_do_not_allocate() {
    export_calls_allocate_nothing::<Passthrough>("u", "y");
    export_calls_allocate_nothing::<MassSpring>("F", "x");
    fmi3_export_calls_allocate_nothing::<Passthrough>("u", "y");
    fmi3_export_calls_allocate_nothing::<MassSpring>("F", "x");
}

/// Counts the allocations between its first and its last row; `waste` allocates on every row, to show that
/// the count sees allocations.
struct CountRows {
    first: Option<usize>,
    last: usize,
    rows: usize,
    waste: bool,
}

impl Sink for CountRows {
    fn begin(&mut self, _: &[String]) -> cablesim::Result<()> {
        Ok(())
    }

    fn row(&mut self, _: f64, _: &[fmi_import::instance::Value]) -> cablesim::Result<bool> {
        if self.waste {
            std::hint::black_box(Vec::<u8>::with_capacity(8));
        }
        let now = allocations();
        self.first.get_or_insert(now);
        self.last = now;
        self.rows += 1;
        Ok(true)
    }
}

/// Allocations of the master between the first and the last row of a run of `spec`, streamed to a CSV.
fn master_allocations(spec: SystemSpec, waste: bool) -> (usize, usize) {
    let csv = std::env::temp_dir().join(format!("cablesim-alloc-{}-{waste}.csv", std::process::id()));
    let mut sinks = (CsvWriter::create(&csv).unwrap(), CountRows { first: None, last: 0, rows: 0, waste });
    System::new(spec).unwrap().run(&mut sinks, &mut |_| {}).unwrap();
    let (writer, count) = sinks;
    writer.finish().unwrap();
    std::fs::remove_file(&csv).unwrap();
    (count.last - count.first.unwrap(), count.rows)
}

#[test]
fn the_masters_step_loop_does_not_allocate() {
    let passthrough = fmu_dir().join("examples/Passthrough.fmu");
    let pair = |schedule| SystemSpec {
        components: ["a", "b"].map(|n| ComponentSpec::new(n, &passthrough)).to_vec(),
        connections: vec![
            ConnectionSpec::new(("a", "y"), ("b", "u"), "the test"),
            ConnectionSpec::new(("b", "y"), ("a", "u"), "the test"),
        ],
        stop: 20.0,
        step: 1e-3,
        schedule,
        outputs: Some(Outputs { names: vec!["a.y".into()], origin: "the test".into() }),
        ..SystemSpec::default()
    };
    for schedule in [Schedule::GaussSeidel, Schedule::Jacobi] {
        let (allocated, rows) = master_allocations(pair(schedule), false);
        assert_eq!(rows, 20_001);
        assert_eq!(allocated, 0, "{schedule:?}: {allocated} allocations in {rows} steps");
    }
    // One component fed from an input table, interpolated at every point.
    let table = cablesim::input::InputTable::parse("time,u\n0,0\n10,1\n10,-1\n20,0\n", "the test").unwrap();
    let fed = SystemSpec {
        components: vec![ComponentSpec::new("a", &passthrough)],
        stop: 20.0,
        step: 1e-3,
        input: Some(table),
        ..SystemSpec::default()
    };
    let (allocated, rows) = master_allocations(fed, false);
    assert_eq!((allocated, rows), (0, 20_001), "with an input table");
    let (wasted, rows) = master_allocations(pair(Schedule::GaussSeidel), true);
    assert!(wasted >= rows - 1, "the counter sees one allocation per row: {wasted} in {rows} rows");
    // The paper's system: every output of both FMUs recorded.
    let ssp = SspSystem::open(&fmu_dir().join("CableRobot.ssp")).unwrap();
    let spec = SystemSpec {
        components: ssp.component_specs(),
        connections: ssp.connection_specs(),
        stop: 2.0,
        step: 1e-3,
        ..SystemSpec::default()
    };
    let (allocated, rows) = master_allocations(spec.clone(), false);
    assert_eq!((allocated, rows), (0, 2001));
    // The same system of the FMI 3.0 FMUs: whole arrays move in one call, nothing allocated either.
    let mut fmi3 = spec.clone();
    for c in &mut fmi3.components {
        c.fmu = fmu_dir().join("fmi3").join(c.fmu.file_name().unwrap());
    }
    let (allocated, rows) = master_allocations(fmi3, false);
    assert_eq!((allocated, rows), (0, 2001), "FMI 3.0");
    // The same system as model exchange, integrated by cablesim's own solver, under both schedules.
    for schedule in [Schedule::GaussSeidel, Schedule::Jacobi] {
        let mut me = SystemSpec { schedule, ..spec.clone() };
        for c in &mut me.components {
            c.interface = fmi_import::instance::Interface::ModelExchange;
        }
        let (allocated, rows) = master_allocations(me, false);
        assert_eq!((allocated, rows), (0, 2001), "{schedule:?}");
    }
}
