//! ns per call of the export layer's Get, Set and DoStep with the paper plant's shape and no physics: a model
//! with 14 Real inputs and 31 Real outputs (each output a sum of two inputs) whose step does nothing, so that
//! what is measured is the layer's own per-call and per-value work. `cargo bench -p fmi-export`.

use criterion::{criterion_group, criterion_main, Criterion};
use fmi_export::instance::Status;
use fmi_export::testing::instance;
use fmi_export::{Model, ModelInfo, StepError, TableBuilder, Value, Values, VarType};
use std::hint::black_box;

const INPUTS: usize = 14;
const OUTPUTS: usize = 31;

#[derive(Debug, Clone)]
struct Wide;

#[derive(Debug, Clone)]
struct WideVars {
    u: [usize; INPUTS],
    y: [usize; OUTPUTS],
}

impl Model for Wide {
    type Vars = WideVars;
    const INFO: ModelInfo = ModelInfo {
        model_name: "Wide",
        model_identifier: "Wide",
        description: "14 inputs, 31 outputs, no dynamics",
        version: "1",
        generation_tool: "bench",
        start_time: 0.0,
        stop_time: 1e9,
        step_size: 1e-3,
    };
    fn declare(t: &mut TableBuilder) -> WideVars {
        let u: [usize; INPUTS] = std::array::from_fn(|i| t.input(&format!("u{i}"), 0.0, None, "input"));
        let y = std::array::from_fn(|j| t.output(&format!("y{j}"), None, "sum", &[u[j % INPUTS], u[(j + 1) % INPUTS]]));
        WideVars { u, y }
    }
    fn build(_: &Values, _: &WideVars) -> Result<Self, String> {
        Ok(Wide)
    }
    fn update_outputs(&mut self, values: &mut Values, v: &WideVars, _: f64) -> Result<(), String> {
        for (j, &y) in v.y.iter().enumerate() {
            values.set_real(y, values.real(v.u[j % INPUTS]) + values.real(v.u[(j + 1) % INPUTS]));
        }
        Ok(())
    }
    fn do_step(&mut self, _: &Values, _: &WideVars, _: f64, _: f64) -> Result<(), StepError> {
        Ok(())
    }
    fn save_state(&self, _: &mut Vec<f64>) {}
    fn load_state(&mut self, _: &[f64]) -> Result<(), String> {
        Ok(())
    }
}

fn benches(c: &mut Criterion) {
    let (mut i, _) = instance::<Wide>();
    assert_eq!(i.enter_initialization_mode(), Status::Ok);
    assert_eq!(i.exit_initialization_mode(), Status::Ok);
    let u: Vec<u32> = (0..INPUTS as u32).collect();
    let y: Vec<u32> = (INPUTS as u32..(INPUTS + OUTPUTS) as u32).collect();
    let inputs = [0.5; INPUTS];
    let mut outputs = [0.0; OUTPUTS];
    c.bench_function("SetReal of 14 inputs", |b| {
        b.iter(|| assert_eq!(i.set_reals("fmi2SetReal", black_box(&u), black_box(&inputs)), Status::Ok))
    });
    c.bench_function("GetReal of 31 outputs (up to date)", |b| {
        b.iter(|| {
            i.get_each("fmi2GetReal", black_box(&y), VarType::Real, |k, v| {
                if let Value::Real(x) = v {
                    outputs[k] = *x
                }
            })
        })
    });
    let mut t = 0.0;
    c.bench_function("one exchange: SetReal 14, DoStep, GetReal 31", |b| {
        b.iter(|| {
            i.set_reals("fmi2SetReal", &u, black_box(&inputs));
            assert_eq!(i.do_step(t, 1e-3), Status::Ok);
            t += 1e-3;
            i.get_each("fmi2GetReal", &y, VarType::Real, |k, v| {
                if let Value::Real(x) = v {
                    outputs[k] = *x
                }
            })
        })
    });
    black_box(outputs);
}

criterion_group!(layer, benches);
criterion_main!(layer);
