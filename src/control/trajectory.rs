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
