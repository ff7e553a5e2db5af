//! One model-exchange component's linearization at its current state and inputs:
//!
//!   dx/dt = A x + B u,   y = C x + D u,
//!
//! over its continuous states x, the Real inputs u and the Real outputs y asked for. From the FMU's own
//! directional derivatives where it provides them (and then also from central differences, to say how far the
//! two agree), otherwise from central differences alone.

use fmi_import::description::ScalarVariable;
use fmi_import::instance::Slave;
use nalgebra::DMatrix;

use crate::error::{Context, Result};

/// How a component's matrices were found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Method {
    /// From the FMU's GetDirectionalDerivative; `agreement` is the largest difference from central
    /// differences, relative to each column's largest entry.
    Exact { agreement: f64 },
    /// From central differences of the FMU's derivatives and outputs (it provides no directional derivatives).
    CentralDifferences,
}

impl Method {
    pub fn describe(&self) -> String {
        match self {
            Method::Exact { agreement } if *agreement > KINK => format!(
                "exact (the FMU's directional derivatives), but central differences differ by {agreement:.1e}: the model is not differentiable at this operating point (a switch, a limit or a tie there), and the exact derivative is one side's"
            ),
            Method::Exact { agreement } => {
                format!("exact (the FMU's directional derivatives; central differences agree to {agreement:.1e})")
            }
            Method::CentralDifferences => "central differences (the FMU provides no directional derivatives)".into(),
        }
    }
}

/// Exact and central differences further apart than this (relative) say the model has a kink at the point: their
/// rounding and truncation errors are 1e-10 or so where it is smooth.
pub const KINK: f64 = 1e-4;

/// A component's A, B, C, D and how they were found.
#[derive(Debug, Clone)]
pub struct ComponentJacobian {
    pub a: DMatrix<f64>,
    pub b: DMatrix<f64>,
    pub c: DMatrix<f64>,
    pub d: DMatrix<f64>,
    pub method: Method,
}

/// The columns' unknowns (state derivatives, then the outputs) and knowns (states, then the inputs).
struct Problem<'a> {
    slave: &'a Slave,
    derivatives: Vec<&'a ScalarVariable>,
    states: Vec<&'a ScalarVariable>,
    inputs: &'a [ScalarVariable],
    outputs: &'a [ScalarVariable],
}

/// The linearization of `slave` (a model-exchange instance in continuous-time mode) for these inputs and
/// outputs, at its current time, states and inputs, which it is left with.
pub fn linearize(slave: &Slave, inputs: &[ScalarVariable], outputs: &[ScalarVariable]) -> Result<ComponentJacobian> {
    let d = &slave.fmu.description;
    let derivatives = d.model_structure.derivatives.iter().map(|u| &d.variables[u.variable]).collect();
    let problem = Problem { slave, derivatives, states: d.continuous_states(), inputs, outputs };
    let provides = d.model_exchange.as_ref().is_some_and(|me| me.provides_directional_derivative);
    let differences = problem.central_differences().context(|| format!("the central differences of {}", slave.name))?;
    let (jacobian, method) = if provides {
        let exact = problem.exact().context(|| format!("the directional derivatives of {}", slave.name))?;
        let agreement = relative_difference(&exact, &differences);
        (exact, Method::Exact { agreement })
    } else {
        (differences, Method::CentralDifferences)
    };
    Ok(problem.split(jacobian, method))
}

/// The largest difference of two Jacobians' columns, each relative to the exact column's largest entry (a
/// column of zeros compares absolutely).
fn relative_difference(exact: &DMatrix<f64>, other: &DMatrix<f64>) -> f64 {
    let mut worst: f64 = 0.0;
    for (e, o) in exact.column_iter().zip(other.column_iter()) {
        let scale = if e.amax() == 0.0 { 1.0 } else { e.amax() };
        worst = worst.max((e - o).amax() / scale);
    }
    worst
}

impl Problem<'_> {
    fn n(&self) -> usize {
        self.states.len()
    }

    /// The whole Jacobian of (dx/dt, y) by (x, u), one directional derivative per column.
    fn exact(&self) -> Result<DMatrix<f64>> {
        let unknowns: Vec<&ScalarVariable> = self.derivatives.iter().copied().chain(self.outputs).collect();
        let knowns: Vec<&ScalarVariable> = self.states.iter().copied().chain(self.inputs).collect();
        let mut j = DMatrix::zeros(unknowns.len(), knowns.len());
        let (mut seed, mut column) = (vec![0.0; knowns.len()], vec![0.0; unknowns.len()]);
        for k in 0..knowns.len() {
            seed.fill(0.0);
            seed[k] = 1.0;
            self.slave.directional_derivative(&unknowns, &knowns, &seed, &mut column)?;
            j.column_mut(k).copy_from_slice(&column);
        }
        Ok(j)
    }

    /// (dx/dt, y) at the instance's current states and inputs.
    fn evaluate(&self, out: &mut [f64]) -> Result<()> {
        let n = self.n();
        if n > 0 {
            self.slave.get_derivatives(&mut out[..n])?;
        }
        let refs: Vec<u32> = self.outputs.iter().map(|v| v.value_reference).collect();
        Ok(self.slave.get_real(&refs, &mut out[n..])?)
    }

    /// The same Jacobian from central differences: each state and input moved by eps^(1/3) times its size (its
    /// nominal, or 1 for an input, where it is smaller) either way, and put back.
    fn central_differences(&self) -> Result<DMatrix<f64>> {
        let (n, m) = (self.n(), self.inputs.len());
        let rows = n + self.outputs.len();
        let mut j = DMatrix::zeros(rows, n + m);
        let (mut plus, mut minus) = (vec![0.0; rows], vec![0.0; rows]);
        let relative = f64::EPSILON.cbrt();
        let mut x = vec![0.0; n];
        let mut nominal = vec![1.0; n];
        if n > 0 {
            self.slave.get_continuous_states(&mut x)?;
            self.slave.get_nominals(&mut nominal)?;
        }
        for k in 0..n {
            let h = relative * x[k].abs().max(nominal[k].abs());
            let mut moved = x.clone();
            moved[k] = x[k] + h;
            self.slave.set_continuous_states(&moved)?;
            self.evaluate(&mut plus)?;
            moved[k] = x[k] - h;
            self.slave.set_continuous_states(&moved)?;
            self.evaluate(&mut minus)?;
            for r in 0..rows {
                j[(r, k)] = (plus[r] - minus[r]) / (2.0 * h);
            }
        }
        if n > 0 {
            self.slave.set_continuous_states(&x)?;
        }
        for (k, input) in self.inputs.iter().enumerate() {
            let vr = [input.value_reference];
            let mut u = [0.0];
            self.slave.get_real(&vr, &mut u)?;
            let h = relative * u[0].abs().max(1.0);
            self.slave.set_real(&vr, &[u[0] + h])?;
            self.evaluate(&mut plus)?;
            self.slave.set_real(&vr, &[u[0] - h])?;
            self.evaluate(&mut minus)?;
            self.slave.set_real(&vr, &u)?;
            for r in 0..rows {
                j[(r, n + k)] = (plus[r] - minus[r]) / (2.0 * h);
            }
        }
        Ok(j)
    }

    /// A, B, C, D: the blocks of the whole Jacobian.
    fn split(&self, j: DMatrix<f64>, method: Method) -> ComponentJacobian {
        let (n, m, p) = (self.n(), self.inputs.len(), self.outputs.len());
        ComponentJacobian {
            a: j.view((0, 0), (n, n)).into_owned(),
            b: j.view((0, n), (n, m)).into_owned(),
            c: j.view((n, 0), (p, n)).into_owned(),
            d: j.view((n, n), (p, m)).into_owned(),
            method,
        }
    }
}
