//! The internal force Q = -lambda n of eq. 4: moving commanded tensions t_r along the null vector n of J^T
//! changes no wrench, so lambda is chosen to keep every cable within [t_min, t_max].

use nalgebra::SVector;

use crate::error::{require_non_negative, ModelError};

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TensionBounds {
    pub min: f64,
    /// May be infinite (no upper limit).
    pub max: f64,
}

impl TensionBounds {
    pub fn validate(&self) -> Result<(), ModelError> {
        require_non_negative("tmin", self.min)?;
        if self.max.is_nan() || self.max <= self.min {
            return Err(ModelError::InvalidParameter {
                name: "tmax",
                value: self.max,
                requirement: "greater than tmin (or infinite)",
            });
        }
        Ok(())
    }
}

/// `centre` puts every cable near (t_min + t_max) / 2 whatever the task needs, so it takes bounds of the order
/// of the task's tensions: t_max at most this many times max(t_min, 1 N).
pub const CENTRE_MAX_SPAN_RATIO: f64 = 1000.0;

impl TensionBounds {
    /// The bounds [`DistributionRule::Centre`] accepts: a finite t_max within [`CENTRE_MAX_SPAN_RATIO`] of
    /// max(t_min, 1 N). With t_max = 1e6 N the midpoint alone would be 5e5 N of internal force.
    pub fn validate_for_centre(&self) -> Result<(), ModelError> {
        if self.max.is_finite() && self.max <= CENTRE_MAX_SPAN_RATIO * self.min.max(1.0) {
            Ok(())
        } else {
            Err(ModelError::InvalidParameter {
                name: "tmax",
                value: self.max,
                requirement: "finite and at most 1000 max(tmin, 1 N) with distribution = centre, which keeps every cable near (tmin + tmax) / 2 (give tmax the largest tension the cables and motors can take)",
            })
        }
    }
}

/// How lambda is picked inside the feasible interval.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DistributionRule {
    /// The feasible lambda nearest to zero: internal force only when a cable would otherwise leave the bounds
    /// (for n > 0 and t_max = inf this is lambda = max(0, max_i (t_min - t_r,i) / n_i), the paper's use of Q).
    MinLift,
    /// The midpoint of the feasible interval (needs a finite t_max: see [`TensionBounds::validate_for_centre`]).
    Centre,
}

/// The lambdas for which t_min <= t_r + lambda n <= t_max holds for every cable.
/// One cable's bounds on lambda, [lower, upper]: the lambdas (b - t) / n that bring its tension t + lambda n to
/// t_min and t_max, ordered by the sign of n; None for a cable lambda cannot move (|n| <= 1e-12).
fn cable_ends(t: f64, n: f64, bounds: &TensionBounds) -> Option<[f64; 2]> {
    if n.abs() <= 1e-12 {
        return None;
    }
    let (a, b) = ((bounds.min - t) / n, (bounds.max - t) / n);
    Some(if n > 0.0 { [a, b] } else { [b, a] })
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TensionInterval {
    pub lower: f64,
    pub upper: f64,
}

impl TensionInterval {
    pub fn of<const N: usize>(commanded: &SVector<f64, N>, null: &SVector<f64, N>, bounds: &TensionBounds) -> Self {
        let (mut lower, mut upper) = (f64::NEG_INFINITY, f64::INFINITY);
        for i in 0..N {
            match cable_ends(commanded[i], null[i], bounds) {
                Some([lo, hi]) => (lower, upper) = (lower.max(lo), upper.min(hi)),
                // lambda cannot move this cable: the interval is empty unless it already is within bounds.
                None if commanded[i] < bounds.min || commanded[i] > bounds.max => {
                    return TensionInterval { lower: f64::INFINITY, upper: f64::NEG_INFINITY }
                }
                None => {}
            }
        }
        TensionInterval { lower, upper }
    }

    /// How the interval's ends move along a direction (`d_commanded`, `d_null`) of its inputs: each end is one
    /// cable's bound, (b - t_i) / n_i, whose derivative is -(dt_i + end dn_i) / n_i for the cable that sets it.
    pub fn derivative<const N: usize>(
        commanded: &SVector<f64, N>,
        null: &SVector<f64, N>,
        bounds: &TensionBounds,
        d_commanded: &SVector<f64, N>,
        d_null: &SVector<f64, N>,
    ) -> (f64, f64) {
        let (mut lower, mut upper) = ((f64::NEG_INFINITY, 0.0), (f64::INFINITY, 0.0));
        for i in 0..N {
            let Some([lo, hi]) = cable_ends(commanded[i], null[i], bounds) else { continue };
            let slope = |end: f64| if end.is_finite() { -(d_commanded[i] + end * d_null[i]) / null[i] } else { 0.0 };
            if lo > lower.0 {
                lower = (lo, slope(lo));
            }
            if hi < upper.0 {
                upper = (hi, slope(hi));
            }
        }
        (lower.1, upper.1)
    }

    /// How [`TensionInterval::choose`]'s lambda moves when the ends move by (`d_lower`, `d_upper`).
    pub fn choose_derivative(&self, rule: DistributionRule, d_lower: f64, d_upper: f64) -> f64 {
        match rule {
            DistributionRule::MinLift if self.lower > 0.0 => d_lower,
            DistributionRule::MinLift if self.upper < 0.0 => d_upper,
            DistributionRule::MinLift => 0.0,
            DistributionRule::Centre => match (self.lower.is_finite(), self.upper.is_finite()) {
                (true, true) => 0.5 * (d_lower + d_upper),
                (true, false) => d_lower,
                (false, true) => d_upper,
                (false, false) => 0.0,
            },
        }
    }

    pub fn is_feasible(&self) -> bool {
        self.lower <= self.upper
    }

    /// lambda by `rule`, or an error when no lambda satisfies the bounds.
    pub fn choose(&self, rule: DistributionRule) -> Result<f64, ModelError> {
        if !self.is_feasible() {
            return Err(ModelError::InfeasibleTensions { lower: self.lower, upper: self.upper });
        }
        Ok(match rule {
            DistributionRule::MinLift => 0.0f64.clamp(self.lower, self.upper),
            DistributionRule::Centre if self.lower.is_finite() && self.upper.is_finite() => {
                0.5 * (self.lower + self.upper)
            }
            // An unbounded side has no midpoint: fall back to the nearest finite bound.
            DistributionRule::Centre => {
                if self.lower.is_finite() {
                    self.lower
                } else if self.upper.is_finite() {
                    self.upper
                } else {
                    0.0
                }
            }
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector4;

    #[test]
    fn min_lift_lifts_only_when_a_cable_is_below_tmin() {
        let n = Vector4::new(0.5, 0.5, 0.5, 0.5);
        let b = TensionBounds { min: 1.0, max: f64::INFINITY };
        let taut = TensionInterval::of(&Vector4::new(2.0, 3.0, 4.0, 5.0), &n, &b);
        assert_eq!(taut.choose(DistributionRule::MinLift).unwrap(), 0.0);
        let slack = TensionInterval::of(&Vector4::new(-1.0, 3.0, 4.0, 0.5), &n, &b);
        let lambda = slack.choose(DistributionRule::MinLift).unwrap();
        assert!((lambda - 4.0).abs() < 1e-15);
        assert!((-1.0 + lambda * 0.5 - 1.0).abs() < 1e-15, "the lowest cable lands on tmin");
    }

    #[test]
    fn centre_refuses_bounds_too_wide_to_mean_anything() {
        let ok = TensionBounds { min: 1.0, max: 100.0 };
        assert!(ok.validate_for_centre().is_ok());
        assert!(TensionBounds { min: 1.0, max: 1000.0 }.validate_for_centre().is_ok());
        assert!(TensionBounds { min: 0.0, max: 1000.0 }.validate_for_centre().is_ok());
        for max in [1000.5, 1e6, f64::INFINITY] {
            let err = TensionBounds { min: 1.0, max }.validate_for_centre().unwrap_err().to_string();
            assert!(err.contains("tmax") && err.contains("centre"), "{err}");
        }
        assert!(TensionBounds { min: 10.0, max: 5000.0 }.validate_for_centre().is_ok());
    }

    #[test]
    fn centre_is_midpoint_and_infeasible_is_reported() {
        let n = Vector4::new(0.5, 0.5, 0.5, 0.5);
        let b = TensionBounds { min: 1.0, max: 11.0 };
        let i = TensionInterval::of(&Vector4::new(0.0, 2.0, 2.0, 2.0), &n, &b);
        assert_eq!((i.lower, i.upper), (2.0, 18.0));
        assert_eq!(i.choose(DistributionRule::Centre).unwrap(), 10.0);
        let spread = TensionInterval::of(&Vector4::new(0.0, 20.0, 2.0, 2.0), &n, &b);
        assert!(!spread.is_feasible());
        let err = spread.choose(DistributionRule::MinLift).unwrap_err();
        assert!(err.to_string().contains("infeasible"), "{err}");
    }
}
