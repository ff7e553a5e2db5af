//! The modes of a linear model: its eigenvalues (of A; for a sampled loop, against the unit circle), each with
//! its natural frequency, damping ratio and the states that take part in it most (participation factors), and
//! the verdict: stable or not, and by what margin.

use nalgebra::{Complex, DMatrix, DVector};

use super::closed::LinearModel;

/// One eigenvalue (of a complex pair, the one with the positive imaginary part) and what it means.
#[derive(Debug, Clone, PartialEq)]
pub struct Mode {
    /// The eigenvalue of A: s (continuous) or z (sampled).
    pub eigenvalue: Complex<f64>,
    /// Whether its conjugate is a mode too (shown once, as ±).
    pub pair: bool,
    /// The continuous-time equivalent s (z = e^(s H) for a sampled loop): natural frequency |s| / 2 pi (Hz)
    /// and damping ratio -Re s / |s|.
    pub frequency: f64,
    pub damping: f64,
    /// The states that take part most, with their participation (the shares sum to 1 over all states).
    pub dominant: Vec<(usize, f64)>,
}

/// Whether a model is stable, and how far from the boundary: decided by the first of the modes (the least stable).
#[derive(Debug, Clone, PartialEq)]
pub struct Verdict {
    pub stable: bool,
    /// The largest real part of the eigenvalues (continuous, 1/s) or the largest modulus (sampled).
    pub abscissa: f64,
    /// Distance to the boundary: -abscissa (continuous) or 1 - abscissa (sampled); negative when unstable.
    pub margin: f64,
}

/// How many states each mode names.
const DOMINANT: usize = 3;

/// The modes of `model`, the least stable first.
pub fn modes(model: &LinearModel) -> Vec<Mode> {
    let n = model.a.nrows();
    if n == 0 {
        return vec![];
    }
    let eigenvalues = model.a.clone().schur().complex_eigenvalues();
    let scale = eigenvalues.iter().map(|l| l.norm()).fold(0.0, f64::max).max(f64::MIN_POSITIVE);
    let mut modes: Vec<Mode> = vec![];
    let mut taken = vec![false; n];
    for i in 0..n {
        if taken[i] {
            continue;
        }
        taken[i] = true;
        let mut l = eigenvalues[i];
        let mut pair = false;
        if l.im.abs() > 1e-12 * scale {
            // Its conjugate: the nearest untaken eigenvalue to conj(l).
            let partner = (0..n)
                .filter(|&j| !taken[j])
                .min_by(|&a, &b| (eigenvalues[a] - l.conj()).norm().total_cmp(&(eigenvalues[b] - l.conj()).norm()));
            if let Some(j) = partner {
                taken[j] = true;
                pair = true;
            }
            l = Complex::new(l.re, l.im.abs());
        } else {
            l = Complex::new(l.re, 0.0);
        }
        let s = match model.period {
            None => l,
            Some(h) => l.ln() / h,
        };
        let frequency = s.norm() / (2.0 * std::f64::consts::PI);
        let damping = if s.norm() > 0.0 { -s.re / s.norm() } else { 1.0 };
        let dominant = participation(&model.a, l);
        modes.push(Mode { eigenvalue: l, pair, frequency, damping, dominant });
    }
    let key = |m: &Mode| match model.period {
        None => m.eigenvalue.re,
        Some(_) => m.eigenvalue.norm(),
    };
    modes.sort_by(|a, b| key(b).total_cmp(&key(a)));
    modes
}

/// Stable when every eigenvalue is left of the imaginary axis (inside the unit circle), by more than the
/// rounding of the eigenvalues' own size.
pub fn verdict(model: &LinearModel, modes: &[Mode]) -> Verdict {
    let Some(first) = modes.first() else {
        return Verdict { stable: true, abscissa: f64::NEG_INFINITY, margin: f64::INFINITY };
    };
    let scale = modes.iter().map(|m| m.eigenvalue.norm()).fold(0.0, f64::max);
    let (abscissa, margin, tolerance) = match model.period {
        None => (first.eigenvalue.re, -first.eigenvalue.re, 1e-9 * scale.max(1e-300)),
        Some(_) => (first.eigenvalue.norm(), 1.0 - first.eigenvalue.norm(), 1e-12),
    };
    Verdict { stable: margin > tolerance, abscissa, margin }
}

/// The states that take part most in the mode of eigenvalue `l`: p_k = |v_k w_k| / sum |v_j w_j|, v and w its
/// right and left eigenvectors (by inverse iteration), the largest few.
fn participation(a: &DMatrix<f64>, l: Complex<f64>) -> Vec<(usize, f64)> {
    let n = a.nrows();
    let (Some(v), Some(w)) = (eigenvector(a, l), eigenvector(&a.transpose(), l)) else { return vec![] };
    let p: Vec<f64> = (0..n).map(|k| (v[k] * w[k]).norm()).collect();
    let total: f64 = p.iter().sum();
    if !(total > 0.0) {
        return vec![];
    }
    let mut ranked: Vec<(usize, f64)> = p.iter().map(|x| x / total).enumerate().collect();
    ranked.sort_by(|a, b| b.1.total_cmp(&a.1));
    ranked.truncate(DOMINANT);
    ranked
}

/// An eigenvector of `a` for the eigenvalue `l`: three steps of inverse iteration at a shift a hair off `l`.
fn eigenvector(a: &DMatrix<f64>, l: Complex<f64>) -> Option<DVector<Complex<f64>>> {
    let n = a.nrows();
    let scale = a.amax().max(1.0);
    let shift = l + Complex::new(1e-10 * scale, 1e-10 * scale);
    let shifted = DMatrix::from_fn(n, n, |i, j| Complex::new(a[(i, j)], 0.0) - if i == j { shift } else { 0.0.into() });
    let lu = shifted.lu();
    let mut v = DVector::from_fn(n, |k, _| Complex::new(1.0 + k as f64 * 1e-3, 0.0));
    for _ in 0..3 {
        v = lu.solve(&v)?;
        let norm = v.norm();
        if !(norm.is_finite() && norm > 0.0) {
            return None;
        }
        v /= Complex::new(norm, 0.0);
    }
    Some(v)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn continuous(a: DMatrix<f64>) -> LinearModel {
        let n = a.nrows();
        LinearModel { a, b: DMatrix::zeros(n, 0), c: DMatrix::zeros(0, n), d: DMatrix::zeros(0, 0), period: None }
    }

    #[test]
    fn a_damped_oscillator_has_its_closed_form_frequency_and_damping() {
        // x'' + 2 zeta w x' + w^2 x = 0 with w = 2, zeta = 0.125.
        let (w, zeta) = (2.0, 0.125);
        let model = continuous(DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -w * w, -2.0 * zeta * w]));
        let modes = modes(&model);
        assert_eq!(modes.len(), 1);
        let m = &modes[0];
        assert!(m.pair);
        assert!((m.eigenvalue.re + zeta * w).abs() < 1e-12);
        assert!((m.eigenvalue.im - w * (1.0 - zeta * zeta).sqrt()).abs() < 1e-12);
        assert!((m.frequency - w / (2.0 * std::f64::consts::PI)).abs() < 1e-12);
        assert!((m.damping - zeta).abs() < 1e-12);
        // Position and velocity take equal part in an oscillation.
        assert!((m.dominant[0].1 - 0.5).abs() < 1e-9, "{:?}", m.dominant);
        let v = verdict(&model, &modes);
        assert!(v.stable && (v.margin - zeta * w).abs() < 1e-12);
    }

    #[test]
    fn the_slowest_mode_decides_and_a_growing_one_is_unstable() {
        let model = continuous(DMatrix::from_diagonal(&DVector::from_vec(vec![-5.0, 0.5, -1.0])));
        let modes = modes(&model);
        assert_eq!(modes.iter().map(|m| m.eigenvalue.re).collect::<Vec<_>>(), vec![0.5, -1.0, -5.0]);
        assert_eq!(modes[0].dominant[0].0, 1);
        let v = verdict(&model, &modes);
        assert!(!v.stable && v.abscissa == 0.5);
        let sampled = LinearModel {
            period: Some(0.1),
            ..continuous(DMatrix::from_diagonal(&DVector::from_vec(vec![0.5, -0.9])))
        };
        let v = verdict(&sampled, &super::modes(&sampled));
        assert!(v.stable && (v.margin - 0.1).abs() < 1e-12);
    }
}
