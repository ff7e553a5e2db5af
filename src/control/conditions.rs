//! The paper's sufficient stability conditions, evaluated for a planar robot and its gains: Lemma 1 (P positive
//! definite), Theorem 1 (the rigid loop UUB), Lemma 2 (the fast subsystem asymptotically stable) and Theorem 3
//! (the elastic loop UUB), with every quantity they need found from the robot's data over the poses and rates
//! of its reference.
//!
//! The bounds of eq. 5 are found so, for the planar platform (whose inertia M = diag(m, m, I_z) is constant, so
//! that its own C is zero) with the motors' part r^-1 J^T I_m J:
//! - m_ and m̄: the smallest and largest eigenvalue of M_eq = r M + r^-1 I_m J^T J over the poses;
//! - ||J dot|| <= c_J ||x dot|| with c_J = sqrt(sum_k ||dJ/dx_k||^2), and ||J|| <= J̄, over the poses;
//! - ||C_eq|| = ||r^-1 I_m J^T J dot|| <= r^-1 I_m J̄ c_J (v_d + ||y||), with ||x dot|| <= v_d + ||y||
//!   (x dot = x_d dot - e dot, v_d = sup ||x_d dot||): beta_3 = r^-1 I_m J̄ c_J v_d, beta_4 = r^-1 I_m J̄ c_J;
//! - ||N_eq|| <= r (m g + ||F_s|| + t_d) + (r F̄_d + r^-1 D J̄^2) ||x dot|| + r^-1 I_m J̄ c_J ||x dot||^2, which
//!   gives beta_0, beta_1, beta_2 the same way (t_d: a bound on the disturbance, 0 in the paper's scenario).
//!
//! lambda_2 is the largest eigenvalue of R_2's symmetric part (R_2 is not symmetric, and y^T R_2 y only sees
//! that part). mu is free in (0, 1/2): the one that satisfies Lemma 1 and leaves Theorem 1's first condition the
//! widest margin is taken, from a fine grid.

use nalgebra::{Matrix2, Matrix3, Vector3};

use crate::control::ReferenceSample;
use crate::error::ModelError;
use crate::kinematics::Kinematics;
use crate::plant::PlantParams;

/// The gains the conditions are about: K_P = k_P I, K_V = k_V I, K_I = k_I I, K_d = k_d I.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gains {
    pub kp: f64,
    pub kv: f64,
    pub ki: f64,
    pub kd: f64,
}

/// The robot's bounds (eq. 5 and what Theorems 1 and 3 read).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounds {
    pub m_lower: f64,
    pub m_upper: f64,
    pub beta: [f64; 5],
    /// lambda_3 = sup ||x_d ddot||.
    pub lambda3: f64,
    /// The largest singular value of J^T over the poses.
    pub sigma_j: f64,
}

/// Every quantity of the conditions at one mu, and each condition's verdict.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Conditions {
    pub mu: f64,
    pub s: [f64; 4],
    pub rho: f64,
    pub lambda1: f64,
    pub lambda2: f64,
    pub xi: [f64; 3],
    /// The smallest and largest eigenvalue bound of P (Lemma 1).
    pub p_lower: f64,
    pub p_upper: f64,
    /// Lemma 1: 0 < mu < 1/2, s_1 > 0, s_2 > 0.
    pub lemma1: bool,
    /// Theorem 1's three conditions (the initial error y_0 = 0).
    pub theorem1: [bool; 3],
    /// The ultimate bound d of Theorem 1 (NaN where its first condition fails).
    pub d: f64,
    /// Lemma 2: K_d > I_m.
    pub lemma2: bool,
    /// lambda_min(S) = min(r^3 K, r (K_d - I_m)), and what eq. 36 asks of it.
    pub s_min: f64,
    pub eq36_needs: f64,
    /// lambda_min(R) (eq. 35), and Theorem 3's conditions: eq. 36 and the three on lambda_min(R) (Z_t0 = 0).
    pub r_min: f64,
    pub theorem3: [bool; 4],
}

impl Conditions {
    /// Theorem 1's conclusion holds (with Lemma 1).
    pub fn rigid_holds(&self) -> bool {
        self.lemma1 && self.theorem1.iter().all(|&c| c)
    }

    /// Theorem 3's conclusion holds (with Lemmas 1 and 2).
    pub fn elastic_holds(&self) -> bool {
        self.lemma1 && self.lemma2 && self.theorem3.iter().all(|&c| c)
    }
}

/// The bounds of eq. 5 over the reference's samples (their poses, rates and accelerations).
pub fn bounds<const N: usize>(
    plant: &PlantParams<N>,
    reference: &[ReferenceSample],
    disturbance: f64,
) -> Result<Bounds, ModelError> {
    let (r, im) = (plant.pulley_radius, plant.motor_inertia);
    let (mut m_lower, mut m_upper, mut j_max, mut c_j) = (f64::INFINITY, 0.0f64, 0.0f64, 0.0f64);
    let (mut vd, mut lambda3) = (0.0f64, 0.0f64);
    for sample in reference {
        let kin = Kinematics::at(&plant.geometry, &sample.position)?;
        let j = kin.jacobian;
        let inertia = Matrix3::from_diagonal(&Vector3::new(plant.mass, plant.mass, plant.inertia_z));
        let m_eq = inertia * r + j.transpose() * j * (im / r);
        let eigen = m_eq.symmetric_eigenvalues();
        m_lower = m_lower.min(eigen.min());
        m_upper = m_upper.max(eigen.max());
        j_max = j_max.max(spectral_norm(&j));
        let along = |k: usize| kin.jacobian_dot(&Vector3::from_fn(|i, _| if i == k { 1.0 } else { 0.0 }));
        let c = (0..3).map(|k| spectral_norm(&along(k)).powi(2)).sum::<f64>().sqrt();
        c_j = c_j.max(c);
        vd = vd.max(sample.velocity.norm());
        lambda3 = lambda3.max(sample.acceleration.norm());
    }
    let inertial = im / r * j_max * c_j;
    let viscous = r * plant.viscous_friction.max() + plant.motor_damping / r * j_max * j_max;
    let constant = r * (plant.mass * plant.gravity.abs() + plant.coulomb_friction.norm() + disturbance);
    Ok(Bounds {
        m_lower,
        m_upper,
        beta: [
            constant + viscous * vd + inertial * vd * vd,
            viscous + 2.0 * inertial * vd,
            inertial,
            inertial * vd,
            inertial,
        ],
        lambda3,
        sigma_j: j_max,
    })
}

/// ||A||_2 of an N x 3 matrix: the square root of the largest eigenvalue of A^T A.
fn spectral_norm<const N: usize>(a: &nalgebra::SMatrix<f64, N, 3>) -> f64 {
    (a.transpose() * a).symmetric_eigenvalues().max().max(0.0).sqrt()
}

/// The paper's case: the bounds of its robot over its reference (section IV's trajectory, 20 s sampled every
/// 10 ms, no disturbance) and its gains.
pub fn paper_case() -> Result<(Bounds, Gains), ModelError> {
    let c = crate::scenario::paper_controller_params();
    let reference: Vec<ReferenceSample> =
        (0..=2000).map(|k| crate::control::Reference::Paper.sample(k as f64 * 0.01)).collect();
    let b = bounds(&crate::scenario::paper_plant_params(), &reference, 0.0)?;
    Ok((b, Gains { kp: c.kp[0], kv: c.kv[0], ki: c.ki[0], kd: c.kd }))
}

/// The conditions at one mu.
pub fn at_mu(b: &Bounds, g: &Gains, plant_stiffness: f64, motor_inertia: f64, r: f64, mu: f64) -> Conditions {
    let (kp, kv, ki, m_up, m_lo) = (g.kp, g.kv, g.ki, b.m_upper, b.m_lower);
    let s1 = mu * (kp - kv) - (1.0 - mu) * ki - mu * m_up;
    let s2 = kp - ki - mu * m_up;
    let s3 = mu * (kp + kv) + (1.0 + mu) * ki + (1.0 + 2.0 * mu) * mu * m_up;
    let s4 = mu * m_up * (1.0 + 2.0 * mu) + 2.0 * mu * kv + kp + ki;
    let lemma1 = mu > 0.0 && 2.0 * mu < 1.0 && s1 > 0.0 && s2 > 0.0;
    let p_lower = ((1.0 - 2.0 * mu) / 2.0 * m_lo).min(s1 / 2.0).min(s2 / 2.0);
    let p_upper = ((1.0 + 2.0 * mu) / 2.0 * m_up).max(s3 / 2.0).max(s4 / 2.0);
    let rho = (mu * ki).min(mu * (kp - kv) - ki).min(kv);
    let m2 = mu * mu;
    let r1 = Matrix3::new(m2, m2, mu, m2, m2, mu, mu, mu, mu);
    let r2 = Matrix3::new(0.0, m2, m2, mu, 2.0 * m2, m2 + mu, m2, m2 + mu, mu);
    let lambda1 = r1.symmetric_eigenvalues().max();
    let lambda2 = ((r2 + r2.transpose()) * 0.5).symmetric_eigenvalues().max();
    let [b0, b1, b2, b3, b4] = b.beta;
    let xi0 = lambda1 * b0 / mu + lambda1 * b.lambda3 * m_up / mu;
    let xi1 = rho - lambda1 * b3 - 0.5 * lambda2 * m_up - lambda1 * b1 / mu;
    let xi2 = lambda1 * b4 + lambda1 * b2 / mu;
    let ratio = (p_upper / p_lower).sqrt();
    let uub = |x: f64| {
        let disc = x * x - 4.0 * xi0 * xi2;
        let root = disc.max(0.0).sqrt();
        let holds = [
            x > 2.0 * (xi0 * xi2).sqrt(),
            disc >= 0.0 && x * x + x * root > 2.0 * xi0 * xi2 * (1.0 + ratio),
            x + root > 0.0,
        ];
        let d = if holds[0] { 2.0 * xi0 / (x + root) * ratio } else { f64::NAN };
        (holds, d)
    };
    let (theorem1, d) = uub(xi1);
    let lemma2 = g.kd > motor_inertia;
    let s_min = (r.powi(3) * plant_stiffness).min(r * (g.kd - motor_inertia));
    let c = r * m_up * p_upper * b.sigma_j;
    let eq36_needs = c * c / xi1;
    let r_min = Matrix2::new(xi1, -c, -c, s_min).symmetric_eigenvalues().min();
    let (on_r, _) = uub(r_min);
    let theorem3 = [xi1 > 0.0 && s_min > eq36_needs, on_r[0], on_r[1], on_r[2]];
    Conditions {
        mu,
        s: [s1, s2, s3, s4],
        rho,
        lambda1,
        lambda2,
        xi: [xi0, xi1, xi2],
        p_lower,
        p_upper,
        lemma1,
        theorem1,
        d,
        lemma2,
        s_min,
        eq36_needs,
        r_min,
        theorem3,
    }
}

/// The conditions at the best mu in (0, 1/2): among those where Lemma 1 holds, the one with the widest margin of
/// Theorem 1's first condition (xi_1 - 2 sqrt(xi_0 xi_2)); where Lemma 1 holds for none, the widest s_1.
pub fn evaluate(b: &Bounds, g: &Gains, plant_stiffness: f64, motor_inertia: f64, r: f64) -> Conditions {
    let grid = (1..1000).map(|k| k as f64 * 0.5 / 1000.0);
    let all: Vec<Conditions> = grid.map(|mu| at_mu(b, g, plant_stiffness, motor_inertia, r, mu)).collect();
    let margin = |c: &Conditions| c.xi[1] - 2.0 * (c.xi[0] * c.xi[2]).sqrt();
    let best = |of: &dyn Fn(&Conditions) -> f64, among: &mut dyn Iterator<Item = &Conditions>| {
        among.max_by(|a, b| of(a).total_cmp(&of(b))).copied()
    };
    best(&margin, &mut all.iter().filter(|c| c.lemma1))
        .or_else(|| best(&|c| c.s[0], &mut all.iter()))
        .expect("the grid is not empty")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::paper_plant_params;

    fn paper_bounds() -> Bounds {
        paper_case().unwrap().0
    }

    #[test]
    fn lemma_1_is_the_closed_form_of_its_inequalities() {
        // With m_up = 30: s_1 > 0 needs mu (kp - kv - m_up) > (1 - mu) ki, mu > 20 / 200 = 0.1.
        let b = Bounds { m_lower: 1.0, m_upper: 30.0, beta: [0.0; 5], lambda3: 0.0, sigma_j: 1.0 };
        let g = Gains { kp: 250.0, kv: 40.0, ki: 20.0, kd: 350.0 };
        assert!(!at_mu(&b, &g, 1000.0, 0.6, 0.035, 0.099).lemma1);
        assert!(at_mu(&b, &g, 1000.0, 0.6, 0.035, 0.101).lemma1);
        assert!(!at_mu(&b, &g, 1000.0, 0.6, 0.035, 0.5).lemma1, "2 mu < 1");
        // With no uncertainty at all (every beta 0, lambda_3 0), xi_0 = xi_2 = 0: Theorem 1 holds where xi_1 > 0.
        let c = evaluate(&b, &g, 1000.0, 0.6, 0.035);
        assert!(c.lemma1 && c.xi[0] == 0.0 && c.xi[2] == 0.0);
        assert_eq!(c.theorem1[0], c.xi[1] > 0.0);
        // Lemma 2 is K_d > I_m.
        assert!(!at_mu(&b, &Gains { kd: 0.5, ..g }, 1000.0, 0.6, 0.035, 0.2).lemma2);
    }

    #[test]
    fn the_paper_robots_bounds_come_from_its_geometry_and_masses() {
        let b = paper_bounds();
        let p = paper_plant_params();
        // M_eq's eigenvalues are at least r m (the platform's part) and the motors' part is I_m / r J^T J.
        assert!(b.m_lower >= p.pulley_radius * p.inertia_z - 1e-12 && b.m_upper > b.m_lower);
        // No friction, no motor damping: beta_1 is the inertial term's 2 v_d share, beta_0 starts at r m g.
        assert!(b.beta[0] >= p.pulley_radius * p.mass * p.gravity);
        assert!((b.beta[2] - b.beta[4]).abs() < 1e-12);
        assert!(b.lambda3 > 0.0 && b.sigma_j > 0.0);
    }
}
