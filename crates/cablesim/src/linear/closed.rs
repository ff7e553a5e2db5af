//! The components' linearizations coupled through the system's connections into the loop's:
//!
//!   y = C x + D u,   u = M y + E w   =>   y = L^-1 (C x + D E w),   L = I - D M,
//!
//! with x every component's states, u and y every component's connected (and chosen) Real inputs and outputs,
//! M the connections (their factors), w the chosen external inputs and E where they enter. Continuous:
//! dx/dt = A x + B u. Sampled: some components run as co-simulation at a period H, their inputs read and their
//! outputs held at each sample (the Jacobi exchange: every input at kH from the outputs at kH), the rest
//! continuous in between; each sampled component's update is its own equations with its inputs held over H,
//! and the continuous part is discretised exactly under the zero-order hold (a matrix exponential).

use nalgebra::DMatrix;

use super::jacobian::ComponentJacobian;
use crate::error::{fail, Result};

/// One component's place in the stacked vectors.
#[derive(Debug, Clone)]
pub struct Block {
    pub jacobian: ComponentJacobian,
    /// Where its states, inputs and outputs start in the stacked x, u and y.
    pub x0: usize,
    pub u0: usize,
    pub y0: usize,
    /// Whether it is sampled (co-simulation at the sampled loop's period).
    pub sampled: bool,
}

/// A connection between the stacked vectors: u[input] = factor * y[output].
#[derive(Debug, Clone)]
pub struct Wire {
    pub output: usize,
    pub input: usize,
    pub factor: f64,
    /// The connection, for the error that names an algebraic loop.
    pub shown: String,
}

/// The stacked system and how it is wired.
#[derive(Debug, Clone)]
pub struct Stack {
    pub blocks: Vec<Block>,
    pub wires: Vec<Wire>,
    /// The stacked input each external input enters.
    pub external_inputs: Vec<usize>,
    /// The stacked output each chosen output is.
    pub chosen_outputs: Vec<usize>,
}

/// A linear model: dx/dt = A x + B w, z = C x + D w (continuous), or x[k+1] = A x[k] + B w[k], z[k] = C x[k] + D
/// w[k] (sampled at `period`).
#[derive(Debug, Clone, PartialEq)]
pub struct LinearModel {
    pub a: DMatrix<f64>,
    pub b: DMatrix<f64>,
    pub c: DMatrix<f64>,
    pub d: DMatrix<f64>,
    /// None: continuous; Some(H): sampled every H seconds.
    pub period: Option<f64>,
}

impl Stack {
    fn sizes(&self) -> (usize, usize, usize) {
        let last = |f: fn(&Block) -> usize| self.blocks.iter().map(f).max().unwrap_or(0);
        (
            last(|b| b.x0 + b.jacobian.a.nrows()),
            last(|b| b.u0 + b.jacobian.b.ncols()),
            last(|b| b.y0 + b.jacobian.c.nrows()),
        )
    }

    /// The block-diagonal A, B, C, D of the blocks `keep` chooses (the others' entries zero).
    fn diagonal(&self, keep: impl Fn(&Block) -> bool) -> [DMatrix<f64>; 4] {
        let (n, m, p) = self.sizes();
        let (mut a, mut b, mut c, mut d) =
            (DMatrix::zeros(n, n), DMatrix::zeros(n, m), DMatrix::zeros(p, n), DMatrix::zeros(p, m));
        for k in self.blocks.iter().filter(|k| keep(k)) {
            let j = &k.jacobian;
            a.view_mut((k.x0, k.x0), j.a.shape()).copy_from(&j.a);
            b.view_mut((k.x0, k.u0), j.b.shape()).copy_from(&j.b);
            c.view_mut((k.y0, k.x0), j.c.shape()).copy_from(&j.c);
            d.view_mut((k.y0, k.u0), j.d.shape()).copy_from(&j.d);
        }
        [a, b, c, d]
    }

    /// M: u = M y over the wires `keep` chooses.
    fn wiring(&self, keep: impl Fn(&Wire) -> bool) -> DMatrix<f64> {
        let (_, m, p) = self.sizes();
        let mut wiring = DMatrix::zeros(m, p);
        for w in self.wires.iter().filter(|w| keep(w)) {
            wiring[(w.input, w.output)] += w.factor;
        }
        wiring
    }

    /// E: where the external inputs enter u.
    fn entry(&self) -> DMatrix<f64> {
        let (_, m, _) = self.sizes();
        let mut e = DMatrix::zeros(m, self.external_inputs.len());
        for (k, &input) in self.external_inputs.iter().enumerate() {
            e[(input, k)] = 1.0;
        }
        e
    }

    /// F: the chosen outputs among y.
    fn pick(&self) -> DMatrix<f64> {
        let (_, _, p) = self.sizes();
        let mut f = DMatrix::zeros(self.chosen_outputs.len(), p);
        for (k, &output) in self.chosen_outputs.iter().enumerate() {
            f[(k, output)] = 1.0;
        }
        f
    }

    /// Refuses a loop of connections through direct feedthrough (an output that depends on itself within one
    /// instant), naming its connections: a loop must pass through a state.
    pub fn check_algebraic_loops(&self) -> Result<()> {
        let [_, _, _, d] = self.diagonal(|_| true);
        let p = d.nrows();
        let d = &d;
        // y[a] -> y[b] where a wire takes y[a] into an input that y[b] feeds through from.
        let edges: Vec<Vec<(usize, usize)>> = (0..p)
            .map(|a| {
                let wires = self.wires.iter().enumerate().filter(|(_, w)| w.output == a);
                wires.flat_map(|(k, w)| (0..p).filter(move |&b| d[(b, w.input)] != 0.0).map(move |b| (b, k))).collect()
            })
            .collect();
        // Depth-first search with the path of wires taken: a grey node reached again closes a loop.
        let mut colour = vec![0u8; p];
        let mut path: Vec<(usize, usize)> = vec![];
        fn visit(
            a: usize,
            edges: &[Vec<(usize, usize)>],
            colour: &mut [u8],
            path: &mut Vec<(usize, usize)>,
        ) -> Option<Vec<usize>> {
            colour[a] = 1;
            for &(b, wire) in &edges[a] {
                if colour[b] == 1 {
                    let start = path.iter().position(|&(node, _)| node == b).unwrap_or(path.len());
                    let mut wires: Vec<usize> = path[start..].iter().map(|&(_, w)| w).collect();
                    wires.push(wire);
                    return Some(wires);
                }
                if colour[b] == 0 {
                    path.push((a, wire));
                    // The path holds (node left, wire taken); the loop's start is found by the node.
                    let found = visit(b, edges, colour, path);
                    path.pop();
                    if found.is_some() {
                        return found;
                    }
                }
            }
            colour[a] = 2;
            None
        }
        for a in 0..p {
            if colour[a] == 0 {
                if let Some(wires) = visit(a, &edges, &mut colour, &mut path) {
                    let shown: Vec<&str> = wires.iter().map(|&k| self.wires[k].shown.as_str()).collect();
                    return Err(fail!(
                        "an algebraic loop: {} (each output there depends directly on the input before it); linearize needs every loop of connections to pass through a state",
                        shown.join(", then ")
                    ));
                }
            }
        }
        Ok(())
    }

    /// y = Y x + Yw w at an instant, with every connection settled: (Y, Yw).
    fn settled(&self) -> Result<(DMatrix<f64>, DMatrix<f64>)> {
        let [_, _, c, d] = self.diagonal(|_| true);
        let (wiring, e) = (self.wiring(|_| true), self.entry());
        let l = DMatrix::identity(d.nrows(), d.nrows()) - &d * &wiring;
        let lu = l.lu();
        let y = lu.solve(&c).ok_or_else(|| fail!("the connections' algebraic equations are singular"))?;
        let yw = lu.solve(&(&d * &e)).ok_or_else(|| fail!("the connections' algebraic equations are singular"))?;
        Ok((y, yw))
    }

    /// The continuous closed loop: every component continuous.
    pub fn continuous(&self) -> Result<LinearModel> {
        let [a, b, _, _] = self.diagonal(|_| true);
        let (wiring, e) = (self.wiring(|_| true), self.entry());
        let (y, yw) = self.settled()?;
        let f = self.pick();
        Ok(LinearModel {
            a: &a + &b * &wiring * &y,
            b: &b * (&e + &wiring * &yw),
            c: &f * &y,
            d: &f * &yw,
            period: None,
        })
    }

    /// The sampled loop at period `h`: the sampled blocks' outputs (and the external inputs) held over each
    /// period, their inputs read at its start.
    pub fn sampled(&self, h: f64) -> Result<LinearModel> {
        let (n, m, p) = self.sizes();
        let nw = self.external_inputs.len();
        let is_sampled_output =
            |y: usize| self.blocks.iter().any(|b| b.sampled && (b.y0..b.y0 + b.jacobian.c.nrows()).contains(&y));
        let is_continuous_input =
            |u: usize| self.blocks.iter().any(|b| !b.sampled && (b.u0..b.u0 + b.jacobian.b.ncols()).contains(&u));
        // Between samples: the continuous blocks among themselves, the held values entering through the wires
        // from the sampled blocks and through E.
        let [ac, bc, cc, dc] = self.diagonal(|b| !b.sampled);
        let inner = self.wiring(|w| !is_sampled_output(w.output) && is_continuous_input(w.input));
        let from_held = self.wiring(|w| is_sampled_output(w.output) && is_continuous_input(w.input));
        let e_cont = rows_where(self.entry(), is_continuous_input);
        let l_inner = (DMatrix::identity(p, p) - &dc * &inner).lu();
        let singular = || fail!("the continuous part's algebraic equations are singular");
        let y_of_x = l_inner.solve(&cc).ok_or_else(singular)?;
        let y_of_held = l_inner.solve(&(&dc * &from_held)).ok_or_else(singular)?;
        let y_of_w = l_inner.solve(&(&dc * &e_cont)).ok_or_else(singular)?;
        let a_between = &ac + &bc * &inner * &y_of_x;
        let b_held = &bc * (&from_held + &inner * &y_of_held);
        let b_w = &bc * (&e_cont + &inner * &y_of_w);
        // The sampled blocks between samples: their own equations, their inputs held.
        let [asm, bsm, _, _] = self.diagonal(|b| b.sampled);
        // One exponential for both parts: x' = A x + B_held v + B_w w + B_s u_s, with v, w, u_s held.
        let a_all = &a_between + &asm;
        let mut b_all = DMatrix::zeros(n, p + nw + m);
        b_all.view_mut((0, 0), (n, p)).copy_from(&b_held);
        b_all.view_mut((0, p), (n, nw)).copy_from(&b_w);
        b_all.view_mut((0, p + nw), (n, m)).copy_from(&bsm);
        let (phi, gamma) = zero_order_hold(&a_all, &b_all, h);
        // At a sample: every connection settled; the held values are the sampled outputs and the sampled
        // blocks' inputs, both from there.
        let (y, yw) = self.settled()?;
        let (wiring, e) = (self.wiring(|_| true), self.entry());
        let held_y = rows_where(y.clone(), is_sampled_output);
        let held_yw = rows_where(yw.clone(), is_sampled_output);
        let is_sampled_input = |u: usize| !is_continuous_input(u);
        let held_u = rows_where(&wiring * &y, is_sampled_input);
        let held_uw = rows_where(&wiring * &yw + &e, is_sampled_input);
        let g_held = gamma.view((0, 0), (n, p)).into_owned();
        let g_w = gamma.view((0, p), (n, nw)).into_owned();
        let g_s = gamma.view((0, p + nw), (n, m)).into_owned();
        let f = self.pick();
        Ok(LinearModel {
            a: &phi + &g_held * &held_y + &g_s * &held_u,
            b: &g_held * &held_yw + &g_w + &g_s * &held_uw,
            c: &f * &y,
            d: &f * &yw,
            period: Some(h),
        })
    }
}

/// `m` with every row that `keep` refuses set to zero.
fn rows_where(mut m: DMatrix<f64>, keep: impl Fn(usize) -> bool) -> DMatrix<f64> {
    for (r, mut row) in m.row_iter_mut().enumerate() {
        if !keep(r) {
            row.fill(0.0);
        }
    }
    m
}

/// x(t + h) = Phi x(t) + Gamma u for dx/dt = A x + B u with u held: the exponential of [[A, B], [0, 0]] h.
pub fn zero_order_hold(a: &DMatrix<f64>, b: &DMatrix<f64>, h: f64) -> (DMatrix<f64>, DMatrix<f64>) {
    let (n, m) = (a.nrows(), b.ncols());
    let mut big = DMatrix::zeros(n + m, n + m);
    big.view_mut((0, 0), (n, n)).copy_from(&(a * h));
    big.view_mut((0, n), (n, m)).copy_from(&(b * h));
    let e = big.exp();
    (e.view((0, 0), (n, n)).into_owned(), e.view((0, n), (n, m)).into_owned())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linear::jacobian::Method;

    fn block(a: &[f64], b: &[f64], c: &[f64], d: &[f64], (n, m, p): (usize, usize, usize)) -> ComponentJacobian {
        ComponentJacobian {
            a: DMatrix::from_row_slice(n, n, a),
            b: DMatrix::from_row_slice(n, m, b),
            c: DMatrix::from_row_slice(p, n, c),
            d: DMatrix::from_row_slice(p, m, d),
            method: Method::CentralDifferences,
        }
    }

    /// An integrator x' = u under the feedback u = -k x, through a gain block with feedthrough.
    fn integrator_and_gain(k: f64, sampled: bool) -> Stack {
        let integrator = block(&[0.0], &[1.0], &[1.0], &[0.0], (1, 1, 1));
        let gain = block(&[], &[], &[], &[-k], (0, 1, 1));
        let wire = |output, input| Wire { output, input, factor: 1.0, shown: format!("y{output} -> u{input}") };
        Stack {
            blocks: vec![
                Block { jacobian: integrator, x0: 0, u0: 0, y0: 0, sampled: false },
                Block { jacobian: gain, x0: 1, u0: 1, y0: 1, sampled },
            ],
            wires: vec![wire(0, 1), wire(1, 0)],
            external_inputs: vec![],
            chosen_outputs: vec![0],
        }
    }

    #[test]
    fn feedback_through_a_feedthrough_block_closes_the_loop() {
        let model = integrator_and_gain(3.0, false).continuous().unwrap();
        assert_eq!(model.a, DMatrix::from_element(1, 1, -3.0));
        assert_eq!(model.c, DMatrix::from_element(1, 1, 1.0));
    }

    #[test]
    fn a_sampled_gain_is_the_zero_order_hold_of_the_integrator() {
        // x[k+1] = x[k] - h k x[k]: exact for an integrator with its input held.
        let (k, h) = (3.0, 0.1);
        let model = integrator_and_gain(k, true).sampled(h).unwrap();
        assert!((model.a[(0, 0)] - (1.0 - h * k)).abs() < 1e-15, "{}", model.a);
    }

    #[test]
    fn a_loop_of_feedthrough_is_refused_naming_its_connections() {
        let mut stack = integrator_and_gain(1.0, false);
        stack.blocks[0].jacobian = block(&[0.0], &[1.0], &[1.0], &[0.5], (1, 1, 1));
        let err = stack.check_algebraic_loops().unwrap_err().to_string();
        assert!(err.contains("y0 -> u1") && err.contains("y1 -> u0") && err.contains("algebraic loop"), "{err}");
        assert!(integrator_and_gain(1.0, false).check_algebraic_loops().is_ok());
    }

    #[test]
    fn the_hold_of_a_scalar_lag_is_its_closed_form() {
        let (a, b, h) = (-2.0, 3.0, 0.25);
        let (phi, gamma) = zero_order_hold(&DMatrix::from_element(1, 1, a), &DMatrix::from_element(1, 1, b), h);
        assert!((phi[(0, 0)] - (a * h).exp()).abs() < 1e-15);
        assert!((gamma[(0, 0)] - b * ((a * h).exp() - 1.0) / a).abs() < 1e-15);
    }
}
