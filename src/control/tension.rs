//! Tension distribution for any degree of redundancy m - n: the tensions t nearest to a preferred t_ref
//! (least squares) that produce a required wrench exactly and stay within [t_min, t_max]:
//!   minimise |t - t_ref|^2  subject to  J^T t = f,  t_min <= t_i <= t_max.
//! With t_ref = 0 this is the minimum 2-norm distribution; with t_ref = (t_min + t_max) / 2 it is the exact
//! (bounded) form of Pott's closed-form method, which aims at the middle of the bounds. For one degree of
//! redundancy and t_ref = 0 it is the internal-force rule of [`super::distribution`] (the feasible lambda
//! nearest to zero), which a test checks.
//!
//! It is solved by the dual active-set method of Goldfarb and Idnani (Math. Programming 27, 1983), which needs
//! no feasible starting point, ends in finitely many steps, reports infeasibility, and here keeps J^T t = f to
//! rounding at every step (each step moves t within the null space of the active constraints). Fixed sizes,
//! no allocation: the active set is at most m constraints.

use nalgebra::{SMatrix, SVector};

use super::distribution::TensionBounds;
use crate::error::ModelError;
use crate::spatial::kinematics::pseudo_inverse;

/// What the distribution could meet.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DistributionOutcome {
    /// J^T t = f with every tension in [t_min, t_max].
    WithinBounds,
    /// No tensions within both bounds give the wrench: t_max was dropped (the wrench is met, every t >= t_min,
    /// some above t_max). Slack cables are the worse failure.
    AboveMaximum,
    /// Not even t >= t_min gives the wrench (it would need a cable to push): the least-norm tensions, raised to
    /// t_min where below. The wrench is not met.
    WrenchNotMet,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Distribution<const N: usize> {
    pub tensions: SVector<f64, N>,
    pub outcome: DistributionOutcome,
    /// Active-set changes the solver took (for the cost per step).
    pub iterations: usize,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Side {
    /// t_i >= t_min, normal +e_i.
    Lower,
    /// t_i <= t_max, normal -e_i.
    Upper,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Bound {
    cable: usize,
    side: Side,
}

impl Bound {
    fn sign(&self) -> f64 {
        match self.side {
            Side::Lower => 1.0,
            Side::Upper => -1.0,
        }
    }
    /// s(t) = n^T t - b >= 0 when the bound holds.
    fn slack<const N: usize>(&self, t: &SVector<f64, N>, bounds: &CableBounds<N>) -> f64 {
        match self.side {
            Side::Lower => t[self.cable] - bounds.min[self.cable],
            Side::Upper => bounds.max[self.cable] - t[self.cable],
        }
    }
}

/// Each cable's [t_min, t_max]; t_max may be infinite.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CableBounds<const N: usize> {
    pub min: SVector<f64, N>,
    pub max: SVector<f64, N>,
}

impl<const N: usize> CableBounds<N> {
    /// The same bounds for every cable.
    pub fn uniform(bounds: &TensionBounds) -> Self {
        CableBounds { min: SVector::repeat(bounds.min), max: SVector::repeat(bounds.max) }
    }

    /// These bounds without their upper limits.
    fn lower_only(&self) -> Self {
        CableBounds { min: self.min, max: SVector::repeat(f64::INFINITY) }
    }

    /// (t_min + t_max) / 2 for each cable (for finite bounds).
    pub fn middle(&self) -> SVector<f64, N> {
        (self.min + self.max) * 0.5
    }

    /// Each cable's bounds as [`TensionBounds::validate`] checks them, naming the cable.
    pub fn validate(&self) -> Result<(), ModelError> {
        for i in 0..N {
            TensionBounds { min: self.min[i], max: self.max[i] }
                .validate()
                .map_err(|e| ModelError::InvalidGeometry(format!("cable {}: {e}", i + 1)))?;
        }
        Ok(())
    }

    /// Whether t is within the bounds, to `slack`.
    pub fn contain(&self, t: &SVector<f64, N>, slack: f64) -> bool {
        (0..N).all(|i| t[i] >= self.min[i] - slack && t[i] <= self.max[i] + slack)
    }
}

/// The solver could not find tensions within these bounds.
struct Infeasible;

/// Splits n_p into its part in the span of [J, active normals] and the rest: returns z (the rest, the step
/// direction) and the coefficients of the active normals (the dual step), by Gram-Schmidt on those columns.
fn project<const N: usize, const D: usize>(
    jacobian: &SMatrix<f64, N, D>,
    active: &[Bound],
    normal: &SVector<f64, N>,
) -> (SVector<f64, N>, [f64; N]) {
    let k = D + active.len();
    let column = |j: usize| -> SVector<f64, N> {
        if j < D {
            jacobian.column(j).into_owned()
        } else {
            let b = active[j - D];
            let mut e = SVector::zeros();
            e[b.cable] = b.sign();
            e
        }
    };
    // A = Q R with Q's columns orthonormal (modified Gram-Schmidt, twice: "twice is enough").
    let mut q = SMatrix::<f64, N, N>::zeros();
    let mut r = SMatrix::<f64, N, N>::zeros();
    for j in 0..k {
        let mut v = column(j);
        for _ in 0..2 {
            for i in 0..j {
                let c = q.column(i).dot(&v);
                r[(i, j)] += c;
                v -= q.column(i) * c;
            }
        }
        let norm = v.norm();
        r[(j, j)] = norm;
        q.set_column(j, &(v / norm));
    }
    let mut z = *normal;
    let mut qtn = [0.0; N];
    for _ in 0..2 {
        for (i, coefficient) in qtn.iter_mut().enumerate().take(k) {
            let c = q.column(i).dot(&z);
            *coefficient += c;
            z -= q.column(i) * c;
        }
    }
    // Back substitution R y = Q^T n; only the active normals' coefficients (after the D equalities) are kept.
    let mut y = [0.0; N];
    for i in (0..k).rev() {
        let s = (i + 1..k).fold(qtn[i], |s, j| s - r[(i, j)] * y[j]);
        y[i] = s / r[(i, i)];
    }
    let mut coefficients = [0.0; N];
    coefficients[..active.len()].copy_from_slice(&y[D..k]);
    (z, coefficients)
}

/// The Goldfarb-Idnani iterations from the equality-constrained minimiser `start`.
fn solve<const N: usize, const D: usize>(
    jacobian: &SMatrix<f64, N, D>,
    start: SVector<f64, N>,
    bounds: &CableBounds<N>,
    iterations: &mut usize,
) -> Result<SVector<f64, N>, Infeasible> {
    let mut t = start;
    let mut active = [Bound { cable: 0, side: Side::Lower }; N];
    let mut multipliers = [0.0; N];
    let mut count = 0;
    let scale = t.amax().max(bounds.min.amax()).max(1.0);
    let tolerance = 1e-12 * scale;
    // Goldfarb-Idnani ends in finitely many steps; the cap only turns a rounding cycle into an answer.
    let cap = 8 * N * N + 16;
    loop {
        let violated = (0..N)
            .flat_map(|cable| [Bound { cable, side: Side::Lower }, Bound { cable, side: Side::Upper }])
            .filter(|b| !active[..count].contains(b))
            .map(|b| (b, b.slack(&t, bounds)))
            .filter(|&(_, s)| s < -tolerance)
            .min_by(|a, b| a.1.total_cmp(&b.1));
        let Some((p, _)) = violated else { return Ok(t) };
        let mut normal = SVector::<f64, N>::zeros();
        normal[p.cable] = p.sign();
        let mut multiplier_p = 0.0;
        loop {
            *iterations += 1;
            if *iterations > cap || count == N {
                return Err(Infeasible);
            }
            let (z, r) = project(jacobian, &active[..count], &normal);
            let zz = z.norm_squared();
            let full = (zz > 1e-20).then(|| -p.slack(&t, bounds) / zz);
            let partial = (0..count)
                .filter(|&j| r[j] > 1e-14)
                .map(|j| (multipliers[j] / r[j], j))
                .min_by(|a, b| a.0.total_cmp(&b.0));
            let step = match (full, partial) {
                (None, None) => return Err(Infeasible),
                (Some(t2), None) => t2,
                (None, Some((t1, _))) => t1,
                (Some(t2), Some((t1, _))) => t2.min(t1),
            };
            t += z * step;
            for j in 0..count {
                multipliers[j] -= step * r[j];
            }
            multiplier_p += step;
            if full == Some(step) {
                active[count] = p;
                multipliers[count] = multiplier_p;
                count += 1;
                break;
            }
            // A partial step: the blocking constraint leaves the active set.
            let (_, k) = partial.expect("a partial step has a blocking constraint");
            active.copy_within(k + 1..count, k);
            multipliers.copy_within(k + 1..count, k);
            count -= 1;
        }
    }
}

/// The tensions nearest `preferred` with J^T t = `required` within `bounds`, or, where none exist, what
/// [`DistributionOutcome`] says was done instead. Fails only when J^T loses rank.
pub fn distribute<const N: usize, const D: usize>(
    jacobian: &SMatrix<f64, N, D>,
    required: &SVector<f64, D>,
    preferred: &SVector<f64, N>,
    bounds: &CableBounds<N>,
) -> Result<Distribution<N>, ModelError> {
    let pinv = pseudo_inverse(jacobian).ok_or_else(|| {
        ModelError::InvalidGeometry("the Jacobian J^T loses rank: no tensions give every wrench".into())
    })?;
    let start = preferred + pinv * (required - jacobian.transpose() * preferred);
    let mut iterations = 0;
    if let Ok(tensions) = solve(jacobian, start, bounds, &mut iterations) {
        return Ok(Distribution { tensions, outcome: DistributionOutcome::WithinBounds, iterations });
    }
    if let Ok(tensions) = solve(jacobian, start, &bounds.lower_only(), &mut iterations) {
        return Ok(Distribution { tensions, outcome: DistributionOutcome::AboveMaximum, iterations });
    }
    let least_norm = pinv * required;
    Ok(Distribution { tensions: least_norm.sup(&bounds.min), outcome: DistributionOutcome::WrenchNotMet, iterations })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::distribution::{DistributionRule, TensionInterval};
    use crate::kinematics::Kinematics;
    use crate::scenario::paper_geometry;
    use crate::spatial::kinematics::SpatialKinematics;
    use crate::spatial::rotation::SpatialPose;
    use nalgebra::{Vector3, Vector6};

    fn ipanema_like() -> SpatialKinematics<8> {
        let g = crate::spatial::kinematics::tests::box_geometry();
        SpatialKinematics::at(&g, &inside()).unwrap()
    }

    /// Inside the wrench-closure workspace of the box robot (checked with scipy's linprog: t >= 1 with J^T t = 0
    /// is feasible), and a pose outside it (turned 0.2 rad about z: infeasible for linprog).
    fn inside() -> SpatialPose {
        SpatialPose::from_euler_xyz(Vector3::new(0.3, 0.2, -0.1), Vector3::new(0.05, 0.0, 0.0))
    }

    #[test]
    fn outside_the_wrench_closure_workspace_no_wrench_is_met_with_cables_taut() {
        let g = crate::spatial::kinematics::tests::box_geometry();
        let zero = SVector::<f64, 6>::zeros();
        let lifted = CableBounds::uniform(&TensionBounds { min: 1.0, max: f64::INFINITY });
        let kin = SpatialKinematics::at(&g, &inside()).unwrap();
        let d = distribute(&kin.jacobian, &zero, &SVector::zeros(), &lifted).unwrap();
        assert_eq!(d.outcome, DistributionOutcome::WithinBounds);
        assert!(d.tensions.min() >= 1.0 - 1e-12);
        let turned = SpatialPose::from_euler_xyz(Vector3::new(0.3, 0.2, -0.1), Vector3::new(0.0, 0.0, 0.2));
        let kin = SpatialKinematics::at(&g, &turned).unwrap();
        let d = distribute(&kin.jacobian, &zero, &SVector::zeros(), &lifted).unwrap();
        assert_eq!(d.outcome, DistributionOutcome::WrenchNotMet);
    }

    /// Every t_i in bounds (to rounding) and J^T t = f to 1e-9 relative.
    fn assert_meets<const N: usize, const D: usize>(
        j: &SMatrix<f64, N, D>,
        f: &SVector<f64, D>,
        d: &Distribution<N>,
        b: &CableBounds<N>,
    ) {
        let residual = (j.transpose() * d.tensions - f).amax();
        assert!(residual <= 1e-9 * f.amax().max(1.0), "J^T t - f = {residual:e}");
        assert!(b.contain(&d.tensions, 1e-9), "{}", d.tensions);
    }

    #[test]
    fn spatial_wrenches_are_met_within_bounds_where_feasible_and_the_rest_is_said() {
        let kin = ipanema_like();
        let j = kin.jacobian;
        let bounds = CableBounds::uniform(&TensionBounds { min: 10.0, max: 1000.0 });
        let mut seed = 12345u64;
        let mut rand = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
        };
        let (mut within, mut above, mut not_met) = (0, 0, 0);
        for _ in 0..2000 {
            let f = Vector6::from_fn(|k, _| rand() * if k < 3 { 150.0 } else { 15.0 });
            for preferred in [SVector::<f64, 8>::zeros(), SVector::repeat(505.0)] {
                let d = distribute(&j, &f, &preferred, &bounds).unwrap();
                match d.outcome {
                    DistributionOutcome::WithinBounds => {
                        within += 1;
                        assert_meets(&j, &f, &d, &bounds);
                        // Optimal: no feasible move along the null space of J^T lowers |t - t_ref|.
                        let pinv = pseudo_inverse(&j).unwrap();
                        let projector = SMatrix::<f64, 8, 8>::identity() - pinv * j.transpose();
                        for k in 0..8 {
                            let dir = projector.column(k).into_owned() * 1e-4;
                            for s in [1.0, -1.0] {
                                let moved = d.tensions + dir * s;
                                if bounds.contain(&moved, 0.0) {
                                    assert!(
                                        (moved - preferred).norm() >= (d.tensions - preferred).norm() - 1e-9,
                                        "not the nearest"
                                    );
                                }
                            }
                        }
                    }
                    DistributionOutcome::AboveMaximum => {
                        above += 1;
                        assert_meets(&j, &f, &d, &bounds.lower_only());
                        // And truly infeasible within both: the lower-bounded optimum from t_ref = 0 exceeds t_max
                        // somewhere, which a feasible point would not need... checked by the sampled claim below.
                    }
                    DistributionOutcome::WrenchNotMet => not_met += 1,
                }
            }
        }
        assert!(within > 1000 && above + not_met > 10, "{within} {above} {not_met}");
    }

    #[test]
    fn an_infeasible_verdict_is_never_wrong() {
        // A point that is feasible by construction (random tensions in bounds) gives its wrench back within
        // bounds, whatever the preferred tensions.
        let kin = ipanema_like();
        let bounds = CableBounds::uniform(&TensionBounds { min: 10.0, max: 200.0 });
        let mut seed = 99u64;
        let mut rand = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        for _ in 0..2000 {
            let t = SVector::<f64, 8>::from_fn(|_, _| 10.0 + 190.0 * rand().powi(4));
            let f = kin.jacobian.transpose() * t;
            let preferred = SVector::<f64, 8>::from_fn(|_, _| 1000.0 * (rand() - 0.5));
            let d = distribute(&kin.jacobian, &f, &preferred, &bounds).unwrap();
            assert_eq!(d.outcome, DistributionOutcome::WithinBounds, "{t}");
            assert_meets(&kin.jacobian, &f, &d, &bounds);
        }
    }

    #[test]
    fn one_degree_of_redundancy_gives_the_planar_internal_force_rule() {
        let g = paper_geometry();
        let bounds = TensionBounds { min: 5.0, max: 60.0 };
        for (pose, w) in [
            (Vector3::new(0.1, -0.05, 0.2), Vector3::new(3.0, 40.0, 1.0)),
            (Vector3::new(-0.2, 0.1, -0.1), Vector3::new(-20.0, 5.0, -2.0)),
            (Vector3::zeros(), Vector3::new(0.0, 0.0, 0.0)),
        ] {
            let kin = Kinematics::at(&g, &pose).unwrap();
            let t_r = kin.pseudo_inverse().unwrap() * w;
            let null = kin.null_vector().unwrap();
            let lambda = TensionInterval::of(&t_r, &null, &bounds).choose(DistributionRule::MinLift).unwrap();
            let d = distribute(&kin.jacobian, &w, &SVector::zeros(), &CableBounds::uniform(&bounds)).unwrap();
            assert_eq!(d.outcome, DistributionOutcome::WithinBounds);
            assert!((d.tensions - (t_r + null * lambda)).amax() < 1e-11, "{} vs {}", d.tensions, t_r + null * lambda);
        }
    }
}
