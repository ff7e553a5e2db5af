//! A varied parameter's values, checked from its spec: a grid (listed, or linearly or log-spaced), or a
//! distribution drawn from with a seeded generator, possibly truncated.

use rand::{RngExt, SeedableRng};
use rand_distr::Distribution;

use crate::error::{spec_error, Result};

use super::spec::ParameterSpec;

/// How a parameter takes its values, checked.
#[derive(Debug, Clone)]
pub enum Values {
    Grid(Vec<f64>),
    Uniform { low: f64, high: f64 },
    Normal { mean: f64, std: f64, low: f64, high: f64 },
    LogNormal { mu: f64, sigma: f64, low: f64, high: f64 },
}

/// The most values one parameter's grid may have (each is kept in memory).
pub const MAX_GRID: u64 = 1_000_000;

fn finite(field: &str, v: f64) -> Result<f64> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(spec_error!(field, "{v} is not a finite number"))
    }
}

fn need(field: &str, v: Option<f64>) -> Result<f64> {
    finite(field, v.ok_or_else(|| spec_error!(field, "is missing"))?)
}

impl Values {
    /// The grid's values, or `None` for a random parameter.
    pub fn grid(&self) -> Option<&[f64]> {
        match self {
            Values::Grid(v) => Some(v),
            _ => None,
        }
    }

    /// The checked values of `spec`; `at` names the parameter in errors (`parameter[0] (K)`).
    pub fn of(spec: &ParameterSpec, at: &str) -> Result<Values> {
        let grid = spec.values.is_some() || spec.start.is_some() || spec.stop.is_some() || spec.count.is_some();
        match (&spec.distribution, grid) {
            (Some(_), true) => {
                Err(spec_error!(at, "give either a grid (values, or start/stop/count) or a distribution, not both"))
            }
            (None, false) => Err(spec_error!(at, "give a grid (values, or start, stop and count) or a distribution")),
            (None, true) => Self::grid_of(spec, at),
            (Some(d), false) => Self::distribution_of(spec, d, at),
        }
    }

    fn grid_of(spec: &ParameterSpec, at: &str) -> Result<Values> {
        let values = match &spec.values {
            Some(v) => {
                for (k, x) in v.iter().enumerate() {
                    finite(&format!("{at}.values[{k}]"), *x)?;
                }
                v.clone()
            }
            None => {
                let (a, b) = (need(&format!("{at}.start"), spec.start)?, need(&format!("{at}.stop"), spec.stop)?);
                let field = format!("{at}.count");
                let n = spec.count.ok_or_else(|| spec_error!(field, "is missing"))?;
                if n == 0 {
                    return Err(spec_error!(field, "is 0: the range is empty"));
                }
                if n > MAX_GRID {
                    return Err(spec_error!(field, "is {n}: a grid has at most {MAX_GRID} values"));
                }
                if spec.log && !(a > 0.0 && b > 0.0) {
                    return Err(spec_error!(at, "a log grid needs start and stop > 0, got {a} and {b}"));
                }
                (0..n)
                    .map(|k| {
                        let f = if n == 1 { 0.0 } else { k as f64 / (n - 1) as f64 };
                        // The end points are the values given, exactly (exp(ln a) is not a: 0.001 became
                        // 0.0010000000000000002).
                        if k == 0 {
                            a
                        } else if k + 1 == n {
                            b
                        } else if spec.log {
                            (a.ln() + f * (b.ln() - a.ln())).exp()
                        } else {
                            a + f * (b - a)
                        }
                    })
                    .collect()
            }
        };
        if values.is_empty() {
            return Err(spec_error!(format!("{at}.values"), "is empty"));
        }
        Ok(Values::Grid(values))
    }

    fn distribution_of(spec: &ParameterSpec, distribution: &str, at: &str) -> Result<Values> {
        let bound = |f: &str, v: Option<f64>, default: f64| {
            v.map(|x| finite(&format!("{at}.{f}"), x)).transpose().map(|x| x.unwrap_or(default))
        };
        let (low, high) = (bound("low", spec.low, f64::NEG_INFINITY)?, bound("high", spec.high, f64::INFINITY)?);
        if !(low < high) {
            return Err(spec_error!(at, "low = {low} must be below high = {high}"));
        }
        match distribution {
            "uniform" => {
                if !(low.is_finite() && high.is_finite()) {
                    return Err(spec_error!(at, "a uniform distribution needs low and high"));
                }
                Ok(Values::Uniform { low, high })
            }
            "normal" => {
                let (mean, std) = (need(&format!("{at}.mean"), spec.mean)?, need(&format!("{at}.std"), spec.std)?);
                if !(std > 0.0) {
                    return Err(spec_error!(format!("{at}.std"), "is {std}: it must be > 0"));
                }
                let d = rand_distr::Normal::new(mean, std).map_err(|e| spec_error!(at, "{e}"))?;
                check_truncation(at, d, low, high)?;
                Ok(Values::Normal { mean, std, low, high })
            }
            "lognormal" => {
                let (mu, sigma) = (need(&format!("{at}.mu"), spec.mu)?, need(&format!("{at}.sigma"), spec.sigma)?);
                if !(sigma > 0.0) {
                    return Err(spec_error!(format!("{at}.sigma"), "is {sigma}: it must be > 0"));
                }
                let d = rand_distr::LogNormal::new(mu, sigma).map_err(|e| spec_error!(at, "{e}"))?;
                check_truncation(at, d, low, high)?;
                Ok(Values::LogNormal { mu, sigma, low, high })
            }
            other => {
                Err(spec_error!(format!("{at}.distribution"), "\"{other}\" is none of uniform, normal, lognormal"))
            }
        }
    }

    /// The value at grid index `digit`, or a draw from `rng`.
    pub fn pick(&self, digit: u64, rng: &mut rand::rngs::StdRng) -> f64 {
        match self {
            Values::Grid(v) => v[digit as usize],
            Values::Uniform { low, high } => low + (high - low) * rng.random::<f64>(),
            Values::Normal { mean, std, low, high } => {
                truncated(rng, rand_distr::Normal::new(*mean, *std).expect("std > 0"), *low, *high)
            }
            Values::LogNormal { mu, sigma, low, high } => {
                truncated(rng, rand_distr::LogNormal::new(*mu, *sigma).expect("sigma > 0"), *low, *high)
            }
        }
    }
}

/// SplitMix64: spreads a seed and a run's position into a well-mixed 64-bit seed.
pub fn splitmix(mut x: u64) -> u64 {
    x = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
    x = (x ^ (x >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    x = (x ^ (x >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    x ^ (x >> 31)
}

/// Draws of a truncated distribution tried before giving up: [`Values::of`] refuses bounds that accept less than
/// one draw in a thousand, so exhausting them is practically impossible.
const DRAWS: usize = 100_000;

/// A draw of `d` within [low, high], by rejection; NaN if none of [`DRAWS`] falls inside, which the run then
/// refuses with a failed row (a non-finite parameter), rather than a made-up value.
fn truncated(rng: &mut rand::rngs::StdRng, d: impl Distribution<f64>, low: f64, high: f64) -> f64 {
    (0..DRAWS).map(|_| d.sample(rng)).find(|x| *x >= low && *x <= high).unwrap_or(f64::NAN)
}

/// Refuses bounds that a distribution almost never falls within (fewer than 1 in 1000 of 10 000 trial draws).
fn check_truncation(at: &str, d: impl Distribution<f64>, low: f64, high: f64) -> Result<()> {
    let mut rng = rand::rngs::StdRng::seed_from_u64(0);
    let inside = (0..10_000).filter(|_| (low..=high).contains(&d.sample(&mut rng))).count();
    if inside < 10 {
        return Err(spec_error!(
            at,
            "the distribution falls within [low, high] = [{low}, {high}] in {inside} of 10000 draws: widen the bounds or move the distribution"
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_grid_ends_exactly_at_the_values_given_linear_or_log() {
        for log in [false, true] {
            let spec = ParameterSpec {
                name: "a.k".into(),
                start: Some(0.001),
                stop: Some(10.0),
                count: Some(5),
                log,
                ..ParameterSpec::default()
            };
            let Values::Grid(v) = Values::of(&spec, "parameter[0]").unwrap() else { panic!("a grid") };
            assert_eq!((v[0], v[4]), (0.001, 10.0), "log = {log}: {v:?}");
            if log {
                for (x, decade) in v.iter().zip([0.001, 0.01, 0.1, 1.0, 10.0]) {
                    assert!((x / decade - 1.0).abs() < 1e-14, "{v:?}");
                }
            }
        }
    }
}
