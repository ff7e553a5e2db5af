//! Reference trajectories x_d(t) with analytic first and second derivatives.

use nalgebra::Vector3;
use std::f64::consts::PI;

/// x_d, dx_d/dt and d2x_d/dt2 at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReferenceSample {
    pub position: Vector3<f64>,
    pub velocity: Vector3<f64>,
    pub acceleration: Vector3<f64>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Reference {
    /// The paper's section IV: x_d = 0, y_d = 0.4 + 2 e^-t - 2.4 e^(-t/1.2), phi_d = 0.2 sin(0.1 pi t).
    Paper,
    /// A constant pose.
    SetPoint(Vector3<f64>),
}

impl Reference {
    pub fn sample(&self, t: f64) -> ReferenceSample {
        match *self {
            Reference::Paper => {
                let (e1, e2) = ((-t).exp(), (-t / 1.2).exp());
                let w = 0.1 * PI;
                let (s, c) = (w * t).sin_cos();
                ReferenceSample {
                    position: Vector3::new(0.0, 0.4 + 2.0 * e1 - 2.4 * e2, 0.2 * s),
                    velocity: Vector3::new(0.0, -2.0 * e1 + 2.0 * e2, 0.2 * w * c),
                    acceleration: Vector3::new(0.0, 2.0 * e1 - (2.0 / 1.2) * e2, -0.2 * w * w * s),
                }
            }
            Reference::SetPoint(p) => {
                ReferenceSample { position: p, velocity: Vector3::zeros(), acceleration: Vector3::zeros() }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_trajectory_starts_at_rest_at_origin_and_derivatives_match_finite_differences() {
        let r = Reference::Paper;
        let s0 = r.sample(0.0);
        assert!(s0.position.norm() < 1e-15);
        assert!(s0.velocity.y.abs() < 1e-15);
        let h = 1e-5;
        for &t in &[0.3, 1.0, 4.2, 13.0] {
            let (a, b, s) = (r.sample(t - h), r.sample(t + h), r.sample(t));
            let v = (b.position - a.position) / (2.0 * h);
            let acc = (b.velocity - a.velocity) / (2.0 * h);
            assert!((v - s.velocity).norm() < 1e-8, "velocity at {t}");
            assert!((acc - s.acceleration).norm() < 1e-8, "acceleration at {t}");
        }
    }
}

/// One term a sin(2 pi f t + phase) of a coordinate of [`CoordinateReference::Sinusoids`].
#[derive(Debug, Clone, PartialEq)]
pub struct SineTerm {
    /// 0-based index of the coordinate.
    pub coordinate: usize,
    pub amplitude: f64,
    /// f (Hz).
    pub frequency: f64,
    /// (rad).
    pub phase: f64,
}

/// A reference given as data, in the robot's pose coordinates (x, y, phi in the plane; x, y, z and CASPR's XYZ
/// Euler angles in space), with its analytic first and second derivatives.
#[derive(Debug, Clone, PartialEq)]
pub enum CoordinateReference {
    /// A cubic spline through the waypoints, at rest at the first and the last (clamped), so position, velocity
    /// and acceleration are continuous; it holds the first point before the first time and the last after.
    Waypoints(Spline),
    /// offset + the sum of the terms, per coordinate.
    Sinusoids { offset: Vec<f64>, terms: Vec<SineTerm> },
}

/// The clamped cubic spline of [`CoordinateReference::Waypoints`]: second derivatives at the knots.
#[derive(Debug, Clone, PartialEq)]
pub struct Spline {
    times: Vec<f64>,
    /// points[k][c]: coordinate c at knot k.
    points: Vec<Vec<f64>>,
    second: Vec<Vec<f64>>,
}

impl Spline {
    /// Waypoints at strictly increasing times (at least two), each with `dof` finite coordinates. The error says
    /// which waypoint is wrong.
    pub fn new(times: Vec<f64>, points: Vec<Vec<f64>>, dof: usize) -> Result<Spline, String> {
        if times.len() < 2 || times.len() != points.len() {
            return Err(format!(
                "{} times and {} points: give at least two waypoints, a time for each",
                times.len(),
                points.len()
            ));
        }
        for (k, p) in points.iter().enumerate() {
            if p.len() != dof || !p.iter().all(|v| v.is_finite()) {
                return Err(format!("waypoint {}: {} finite coordinates expected, got {:?}", k + 1, dof, p));
            }
        }
        for k in 1..times.len() {
            if !(times[k] > times[k - 1]) || !times[k].is_finite() || !times[0].is_finite() {
                return Err(format!(
                    "waypoint {}: time {} is not after the previous one ({})",
                    k + 1,
                    times[k],
                    times[k - 1]
                ));
            }
        }
        let second = (0..dof)
            .map(|c| clamped_second_derivatives(&times, &points.iter().map(|p| p[c]).collect::<Vec<_>>()))
            .collect::<Vec<_>>();
        // Stored per knot, like the points.
        let second = (0..times.len()).map(|k| (0..dof).map(|c| second[c][k]).collect()).collect();
        Ok(Spline { times, points, second })
    }

    /// (position, velocity, acceleration) of every coordinate at t, into the three slices.
    fn sample_into(&self, t: f64, pos: &mut [f64], vel: &mut [f64], acc: &mut [f64]) {
        let (first, last) = (self.times[0], *self.times.last().expect("two knots at least"));
        if t <= first || t >= last {
            let k = if t <= first { 0 } else { self.times.len() - 1 };
            pos.copy_from_slice(&self.points[k]);
            vel.fill(0.0);
            acc.fill(0.0);
            return;
        }
        let k = self.times.partition_point(|&tk| tk <= t) - 1;
        let h = self.times[k + 1] - self.times[k];
        let (a, b) = ((self.times[k + 1] - t) / h, (t - self.times[k]) / h);
        for c in 0..pos.len() {
            let (y0, y1) = (self.points[k][c], self.points[k + 1][c]);
            let (m0, m1) = (self.second[k][c], self.second[k + 1][c]);
            pos[c] = a * y0 + b * y1 + ((a * a * a - a) * m0 + (b * b * b - b) * m1) * h * h / 6.0;
            vel[c] = (y1 - y0) / h + ((1.0 - 3.0 * a * a) * m0 + (3.0 * b * b - 1.0) * m1) * h / 6.0;
            acc[c] = a * m0 + b * m1;
        }
    }
}

/// The second derivatives of the cubic spline through (t_k, y_k) with zero slope at both ends (the tridiagonal
/// system solved by the Thomas algorithm).
fn clamped_second_derivatives(t: &[f64], y: &[f64]) -> Vec<f64> {
    let n = t.len();
    let h: Vec<f64> = (0..n - 1).map(|k| t[k + 1] - t[k]).collect();
    let slope: Vec<f64> = (0..n - 1).map(|k| (y[k + 1] - y[k]) / h[k]).collect();
    // Row k: sub[k] m_{k-1} + diag[k] m_k + sup[k] m_{k+1} = rhs[k].
    let (mut sub, mut diag, mut sup, mut rhs) = (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    diag[0] = h[0] / 3.0;
    sup[0] = h[0] / 6.0;
    rhs[0] = slope[0];
    for k in 1..n - 1 {
        sub[k] = h[k - 1] / 6.0;
        diag[k] = (h[k - 1] + h[k]) / 3.0;
        sup[k] = h[k] / 6.0;
        rhs[k] = slope[k] - slope[k - 1];
    }
    sub[n - 1] = h[n - 2] / 6.0;
    diag[n - 1] = h[n - 2] / 3.0;
    rhs[n - 1] = -slope[n - 2];
    for k in 1..n {
        let w = sub[k] / diag[k - 1];
        diag[k] -= w * sup[k - 1];
        rhs[k] -= w * rhs[k - 1];
    }
    let mut m = vec![0.0; n];
    m[n - 1] = rhs[n - 1] / diag[n - 1];
    for k in (0..n - 1).rev() {
        m[k] = (rhs[k] - sup[k] * m[k + 1]) / diag[k];
    }
    m
}

impl CoordinateReference {
    /// (x_d, dx_d/dt, d2x_d/dt2) in the D pose coordinates at t.
    pub fn sample<const D: usize>(&self, t: f64) -> [nalgebra::SVector<f64, D>; 3] {
        let mut out = [nalgebra::SVector::<f64, D>::zeros(); 3];
        let [pos, vel, acc] = &mut out;
        match self {
            CoordinateReference::Waypoints(spline) => {
                spline.sample_into(t, pos.as_mut_slice(), vel.as_mut_slice(), acc.as_mut_slice())
            }
            CoordinateReference::Sinusoids { offset, terms } => {
                pos.as_mut_slice().copy_from_slice(offset);
                for term in terms {
                    let w = 2.0 * PI * term.frequency;
                    let (s, c) = (w * t + term.phase).sin_cos();
                    pos[term.coordinate] += term.amplitude * s;
                    vel[term.coordinate] += term.amplitude * w * c;
                    acc[term.coordinate] -= term.amplitude * w * w * s;
                }
            }
        }
        out
    }
}

#[cfg(test)]
mod data_tests {
    use super::*;
    use nalgebra::SVector;

    #[test]
    fn the_spline_passes_its_waypoints_at_rest_at_both_ends_and_its_derivatives_are_its_own() {
        let spline = Spline::new(
            vec![0.0, 1.0, 2.5, 4.0],
            vec![vec![0.0, 0.0], vec![0.2, -0.1], vec![0.1, 0.3], vec![-0.2, 0.0]],
            2,
        )
        .unwrap();
        let r = CoordinateReference::Waypoints(spline);
        for (t, p) in [(0.0, [0.0, 0.0]), (1.0, [0.2, -0.1]), (2.5, [0.1, 0.3]), (4.0, [-0.2, 0.0])] {
            let [pos, _, _] = r.sample::<2>(t);
            assert!((pos - SVector::<f64, 2>::from(p)).amax() < 1e-15, "{t}");
        }
        let h = 1e-6;
        for t in [1e-3, 0.4, 1.0, 1.7, 3.2, 4.0 - 1e-3] {
            let ([a, va, _], [b, vb, _], [_, v, acc]) = (r.sample::<2>(t - h), r.sample::<2>(t + h), r.sample::<2>(t));
            assert!(((b - a) / (2.0 * h) - v).amax() < 1e-8 && ((vb - va) / (2.0 * h) - acc).amax() < 1e-6, "{t}");
        }
        // At rest at both ends, and the acceleration continuous across a knot.
        assert!(r.sample::<2>(1e-12)[1].amax() < 1e-9 && r.sample::<2>(4.0 - 1e-12)[1].amax() < 1e-9);
        assert!((r.sample::<2>(1.0 - 1e-9)[2] - r.sample::<2>(1.0 + 1e-9)[2]).amax() < 1e-6);
        let bad = Spline::new(vec![0.0, 1.0, 1.0], vec![vec![0.0]; 3], 1).unwrap_err();
        assert!(bad.contains("waypoint 3"), "{bad}");
    }

    #[test]
    fn sums_of_sinusoids_include_the_papers_rotation() {
        let r = CoordinateReference::Sinusoids {
            offset: vec![0.0, 0.4, 0.0],
            terms: vec![SineTerm { coordinate: 2, amplitude: 0.2, frequency: 0.05, phase: 0.0 }],
        };
        for t in [0.0, 1.3, 7.0] {
            let [pos, vel, acc] = r.sample::<3>(t);
            let paper = Reference::Paper.sample(t);
            assert!((pos.z - paper.position.z).abs() < 1e-15 && (vel.z - paper.velocity.z).abs() < 1e-15);
            assert!((acc.z - paper.acceleration.z).abs() < 1e-15 && pos.y == 0.4);
        }
    }
}
