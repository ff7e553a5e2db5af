//! What a linearization gives its reader: the summary text (components, modes, verdict), the matrices as CSV
//! and everything as JSON with the names of the states, inputs and outputs, the frequency response of an
//! input-output pair, and the pole and Bode plots.

use std::path::{Path, PathBuf};

use nalgebra::{Complex, DMatrix};
use plotters::prelude::*;

use super::jacobian::Method;
use super::Linearization;
use crate::error::{fail, write_atomically, Error, Result};
use crate::plot::{drawing_error, number, png, Axis, COLORS};

/// The summary: what was linearized and how, the modes (the least stable first) and the verdict.
pub fn summary(l: &Linearization) -> String {
    let mut text = format!(
        "linearized at t = {} s: {}, {}, {}; {}\n",
        l.at,
        count(l.states.len(), "state"),
        count(l.inputs.len(), "input"),
        count(l.outputs.len(), "output"),
        match l.model.period {
            None => "the continuous loop".to_owned(),
            Some(h) => format!("the loop sampled every {h} s (zero-order hold)"),
        }
    );
    for c in &l.components {
        let sampled = c.sampled.map(|h| format!(", sampled every {h} s")).unwrap_or_default();
        text += &format!(
            "  {}: {}, {}, {}{sampled}: {}\n",
            c.name,
            count(c.states, "state"),
            count(c.inputs, "input"),
            count(c.outputs, "output"),
            c.method.describe()
        );
    }
    if !l.modes.is_empty() {
        text += "modes (the least stable first):\n";
        text += &format!("  {:<28} {:>12} {:>9}  dominant states\n", "eigenvalue", "frequency", "damping");
        for m in &l.modes {
            let dominant: Vec<String> =
                m.dominant.iter().map(|&(k, share)| format!("{} {:.0} %", l.states[k], share * 100.0)).collect();
            text += &format!(
                "  {:<28} {:>9} Hz {:>9}  {}\n",
                eigenvalue_text(m.eigenvalue, m.pair),
                number(m.frequency),
                number(m.damping),
                dominant.join(", ")
            );
        }
    }
    text += &format!("verdict: {}\n", verdict_text(l));
    text
}

/// `1 state`, `3 states`.
fn count(n: usize, what: &str) -> String {
    format!("{n} {what}{}", if n == 1 { "" } else { "s" })
}

fn eigenvalue_text(l: Complex<f64>, pair: bool) -> String {
    if pair {
        format!("{:.6e} ± {:.6e}i", l.re, l.im)
    } else {
        format!("{:.6e}", l.re)
    }
}

/// One line: stable or not, and the margin.
pub fn verdict_text(l: &Linearization) -> String {
    let v = &l.verdict;
    if l.modes.is_empty() {
        return "no states: nothing to be unstable".into();
    }
    // The modes are the least stable first: the first decides.
    let critical = &l.modes[0];
    let named = critical.dominant.first().map(|&(k, _)| format!(", mostly {}", l.states[k])).unwrap_or_default();
    match (l.model.period, v.stable) {
        (None, true) => format!(
            "stable: every eigenvalue has a real part of at most {:.6e} 1/s (the slowest mode decays with time constant {} s{named})",
            v.abscissa,
            number(1.0 / v.margin)
        ),
        (None, false) => format!(
            "not stable: an eigenvalue has the real part {:.6e} 1/s{}{named}",
            v.abscissa,
            if v.abscissa.abs() <= 1e-9 * critical.eigenvalue.norm().max(1e-300) { " (on the imaginary axis)" } else { "" }
        ),
        (Some(_), true) => format!(
            "stable: every eigenvalue is inside the unit circle, the largest |z| = {:.9} (margin {:.3e}{named})",
            v.abscissa, v.margin
        ),
        (Some(_), false) => format!("not stable: an eigenvalue has |z| = {:.9}, outside the unit circle{named}", v.abscissa),
    }
}

/// A matrix as CSV: a header of the column names, then each row's name and values (shortest round-trip).
pub fn matrix_csv(m: &DMatrix<f64>, rows: &[String], columns: &[String]) -> String {
    let mut text = String::from("\"\"");
    for c in columns {
        text += &format!(",{}", quoted(c));
    }
    text += "\n";
    for (r, name) in rows.iter().enumerate() {
        text += &quoted(name);
        for c in 0..m.ncols() {
            text += &format!(",{}", m[(r, c)]);
        }
        text += "\n";
    }
    text
}

fn quoted(name: &str) -> String {
    if name.contains([',', '"']) {
        format!("\"{}\"", name.replace('"', "\"\""))
    } else {
        name.to_owned()
    }
}

fn rows(m: &DMatrix<f64>) -> serde_json::Value {
    m.row_iter().map(|r| r.iter().copied().collect::<Vec<f64>>()).collect::<Vec<_>>().into()
}

/// Everything as JSON: names, operating point, matrices, components, eigenvalues, modes, verdict.
pub fn json(l: &Linearization) -> serde_json::Value {
    let components: Vec<serde_json::Value> = l
        .components
        .iter()
        .map(|c| {
            let (method, agreement) = match c.method {
                Method::Exact { agreement } => ("exact", Some(agreement)),
                Method::CentralDifferences => ("central differences", None),
            };
            serde_json::json!({"name": c.name, "states": c.states, "inputs": c.inputs, "outputs": c.outputs,
                "method": method, "agreement_with_central_differences": agreement, "sampled_period": c.sampled})
        })
        .collect();
    let eigenvalues: Vec<serde_json::Value> = l
        .modes
        .iter()
        .flat_map(|m| {
            let conj = m.pair.then(|| serde_json::json!({"re": m.eigenvalue.re, "im": -m.eigenvalue.im}));
            std::iter::once(serde_json::json!({"re": m.eigenvalue.re, "im": m.eigenvalue.im})).chain(conj)
        })
        .collect();
    let modes: Vec<serde_json::Value> = l
        .modes
        .iter()
        .map(|m| {
            let dominant: Vec<serde_json::Value> =
                m.dominant.iter().map(|&(k, s)| serde_json::json!({"state": l.states[k], "share": s})).collect();
            serde_json::json!({"re": m.eigenvalue.re, "im": m.eigenvalue.im, "pair": m.pair,
                "frequency_hz": m.frequency, "damping": m.damping, "dominant": dominant})
        })
        .collect();
    serde_json::json!({
        "at": l.at,
        "loop": if l.model.period.is_some() { "sampled" } else { "continuous" },
        "period": l.model.period,
        "states": l.states, "inputs": l.inputs, "outputs": l.outputs,
        "operating_point": l.operating_point,
        "A": rows(&l.model.a), "B": rows(&l.model.b), "C": rows(&l.model.c), "D": rows(&l.model.d),
        "components": components,
        "eigenvalues": eigenvalues,
        "modes": modes,
        "verdict": {"stable": l.verdict.stable, "abscissa": l.verdict.abscissa, "margin": l.verdict.margin,
            "text": verdict_text(l)},
    })
}

/// The frequency response from external input `input` to output `output` at each frequency (Hz): C (sI - A)^-1
/// B + D at s = j 2 pi f, or z = e^(j 2 pi f H) for a sampled loop.
pub fn frequency_response(
    l: &Linearization,
    input: usize,
    output: usize,
    frequencies: &[f64],
) -> Result<Vec<Complex<f64>>> {
    let m = &l.model;
    let n = m.a.nrows();
    let complex = |x: &DMatrix<f64>| x.map(|v| Complex::new(v, 0.0));
    let (a, b, c) =
        (complex(&m.a), complex(&m.b.columns(input, 1).into_owned()), complex(&m.c.rows(output, 1).into_owned()));
    frequencies
        .iter()
        .map(|&f| {
            let w = 2.0 * std::f64::consts::PI * f;
            let s = match m.period {
                None => Complex::new(0.0, w),
                Some(h) => Complex::new(0.0, w * h).exp(),
            };
            let shifted = DMatrix::from_fn(n, n, |i, j| if i == j { s } else { Complex::new(0.0, 0.0) }) - &a;
            let x = shifted
                .lu()
                .solve(&b)
                .ok_or_else(|| fail!("the frequency response at {f} Hz: s I - A is singular there"))?;
            Ok((c.clone() * x)[(0, 0)] + m.d[(output, input)])
        })
        .collect()
}

/// The frequencies of a Bode plot: a decade below the slowest mode to a decade above the fastest (up to the
/// Nyquist frequency of a sampled loop), 400 points evenly on a log scale.
pub fn bode_frequencies(l: &Linearization) -> Vec<f64> {
    let positive = l.modes.iter().map(|m| m.frequency).filter(|f| *f > 0.0);
    let (lo, hi) = positive.fold((f64::INFINITY, 0.0f64), |(lo, hi), f| (lo.min(f), hi.max(f)));
    let (mut lo, mut hi) = if hi > 0.0 { (lo / 10.0, hi * 10.0) } else { (1e-2, 1e2) };
    if let Some(h) = l.model.period {
        hi = hi.min(0.5 / h);
        lo = lo.min(hi / 1e3);
    }
    (0..400).map(|k| lo * (hi / lo).powf(k as f64 / 399.0)).collect()
}

/// Phase in degrees, unwrapped along the frequencies.
fn unwrapped_phase(response: &[Complex<f64>]) -> Vec<f64> {
    let mut out: Vec<f64> = vec![];
    for g in response {
        let mut p = g.arg().to_degrees();
        if let Some(&last) = out.last() {
            p += 360.0 * ((last - p) / 360.0).round();
        }
        out.push(p);
    }
    out
}

/// Writes A.csv, B.csv, C.csv, D.csv, linearization.json and poles.png into `out`, and for the pair `bode`
/// (indices of an external input and an output) bode.csv and bode.png; returns what it wrote.
pub fn write(l: &Linearization, out: &Path, bode: Option<(usize, usize)>) -> Result<Vec<PathBuf>> {
    std::fs::create_dir_all(out).map_err(|e| Error::io(out, e))?;
    let mut written = vec![];
    let m = &l.model;
    for (name, matrix, rows, columns) in [
        ("A.csv", &m.a, &l.states, &l.states),
        ("B.csv", &m.b, &l.states, &l.inputs),
        ("C.csv", &m.c, &l.outputs, &l.states),
        ("D.csv", &m.d, &l.outputs, &l.inputs),
    ] {
        let path = out.join(name);
        write_atomically(&path, matrix_csv(matrix, rows, columns).as_bytes())?;
        written.push(path);
    }
    let path = out.join("linearization.json");
    let text = serde_json::to_string_pretty(&json(l)).map_err(|e| fail!("{}: {e}", path.display()))?;
    write_atomically(&path, (text + "\n").as_bytes())?;
    written.push(path);
    written.push(pole_plot(l, &out.join("poles.png"))?);
    if let Some((input, output)) = bode {
        let frequencies = bode_frequencies(l);
        let response = frequency_response(l, input, output, &frequencies)?;
        let phase = unwrapped_phase(&response);
        let mut csv = String::from("frequency_hz,magnitude,magnitude_db,phase_deg\n");
        for ((f, g), p) in frequencies.iter().zip(&response).zip(&phase) {
            csv += &format!("{f},{},{},{p}\n", g.norm(), 20.0 * g.norm().log10());
        }
        let path = out.join("bode.csv");
        write_atomically(&path, csv.as_bytes())?;
        written.push(path);
        let title = format!("{} to {}", l.inputs[input], l.outputs[output]);
        written.push(bode_plot(&frequencies, &response, &phase, &title, &out.join("bode.png"))?);
    }
    Ok(written)
}

/// The eigenvalues in the complex plane: the imaginary axis (continuous) or the unit circle (sampled).
fn pole_plot(l: &Linearization, path: &Path) -> Result<PathBuf> {
    let points: Vec<(f64, f64)> = l
        .modes
        .iter()
        .flat_map(|m| {
            let z = m.eigenvalue;
            std::iter::once((z.re, z.im)).chain(m.pair.then_some((z.re, -z.im)))
        })
        .collect();
    let extent = |f: fn(&(f64, f64)) -> f64| {
        points.iter().map(f).fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)))
    };
    let (mut re, mut im) = (extent(|p| p.0), extent(|p| p.1));
    if l.model.period.is_some() {
        (re, im) = ((re.0.min(-1.1), re.1.max(1.1)), (im.0.min(-1.1), im.1.max(1.1)));
    } else {
        re = (re.0.min(0.0), re.1.max(0.0));
    }
    if points.is_empty() {
        (re, im) = ((-1.0, 1.0), (-1.0, 1.0));
    }
    let pad = |(a, b): (f64, f64)| {
        let d = (b - a).max(1e-9) * 0.08;
        (a - d, b + d)
    };
    let (re, im) = (pad(re), pad(im));
    let (x, y) = (Axis::new(re.0, re.1, false), Axis::new(im.0, im.1, false));
    let title = format!("eigenvalues at t = {} s: {}", l.at, if l.verdict.stable { "stable" } else { "not stable" });
    png(path, (900, 700), |root| {
        let err = |e: &dyn std::fmt::Display| drawing_error(path, e);
        let mut chart = ChartBuilder::on(root)
            .caption(title, ("sans-serif", 20))
            .margin(16)
            .x_label_area_size(46)
            .y_label_area_size(80)
            .build_cartesian_2d(x.range(), y.range())
            .map_err(|e| err(&e))?;
        let (x_label, y_label) = match l.model.period {
            None => ("Re s (1/s)", "Im s (rad/s)"),
            Some(_) => ("Re z", "Im z"),
        };
        chart
            .configure_mesh()
            .x_desc(x_label)
            .y_desc(y_label)
            .x_label_formatter(&|v| x.tick_label(v))
            .y_label_formatter(&|v| y.tick_label(v))
            .label_style(("sans-serif", 14))
            .draw()
            .map_err(|e| err(&e))?;
        let grey = RGBColor(120, 120, 120);
        match l.model.period {
            None => chart.draw_series(LineSeries::new([(0.0, im.0), (0.0, im.1)], grey.stroke_width(1))).map(drop),
            Some(_) => chart
                .draw_series(LineSeries::new(
                    (0..=200).map(|k| {
                        let t = k as f64 / 200.0 * std::f64::consts::TAU;
                        (t.cos(), t.sin())
                    }),
                    grey.stroke_width(1),
                ))
                .map(drop),
        }
        .map_err(|e| err(&e))?;
        chart.draw_series(points.iter().map(|&p| Cross::new(p, 6, COLORS[1].stroke_width(2)))).map_err(|e| err(&e))?;
        Ok(())
    })
}

/// Magnitude (dB) and phase (degrees) against frequency (Hz, log), one above the other.
fn bode_plot(
    frequencies: &[f64],
    response: &[Complex<f64>],
    phase: &[f64],
    title: &str,
    path: &Path,
) -> Result<PathBuf> {
    let db: Vec<f64> = response.iter().map(|g| 20.0 * g.norm().log10()).collect();
    let range = |v: &[f64]| {
        v.iter().filter(|x| x.is_finite()).fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| (a.min(x), b.max(x)))
    };
    let f = Axis::new(frequencies[0], frequencies[frequencies.len() - 1], true);
    png(path, (900, 760), |root| {
        let err = |e: &dyn std::fmt::Display| drawing_error(path, e);
        let (top, bottom) = root.split_vertically(380);
        for (area, values, label, caption) in
            [(&top, &db, "magnitude (dB)", Some(title)), (&bottom, &phase.to_vec(), "phase (degrees)", None)]
        {
            let (lo, hi) = range(values);
            let y = Axis::new(lo, hi, false);
            let mut builder = ChartBuilder::on(area);
            builder.margin(16).x_label_area_size(40).y_label_area_size(80);
            if let Some(caption) = caption {
                builder.caption(caption, ("sans-serif", 18));
            }
            let mut chart = builder.build_cartesian_2d(f.range(), y.range()).map_err(|e| err(&e))?;
            chart
                .configure_mesh()
                .x_desc("frequency (Hz)")
                .y_desc(label)
                .x_label_formatter(&|v| f.tick_label(v))
                .y_label_formatter(&|v| y.tick_label(v))
                .label_style(("sans-serif", 14))
                .draw()
                .map_err(|e| err(&e))?;
            let series = frequencies
                .iter()
                .zip(values.iter())
                .filter(|(_, v)| v.is_finite())
                .map(|(&fr, &v)| (f.to_display(fr), v));
            chart.draw_series(LineSeries::new(series, COLORS[0].stroke_width(2))).map_err(|e| err(&e))?;
        }
        Ok(())
    })
}

/// The pair `--bode INPUT,OUTPUT` names, as indices of the external inputs and outputs; none given: the first
/// of each where there are both.
pub fn bode_pair(l: &Linearization, pair: Option<&str>) -> Result<Option<(usize, usize)>> {
    let Some(text) = pair else {
        return Ok((!l.inputs.is_empty() && !l.outputs.is_empty()).then_some((0, 0)));
    };
    let find = |list: &[String], name: &str, what: &str| {
        list.iter().position(|n| n == name.trim()).ok_or_else(|| {
            let hint = crate::names::did_you_mean(name.trim(), list.iter().map(String::as_str));
            Error::option("--bode", text, format!("{} is not one of the {what}{hint}", name.trim()))
        })
    };
    let Some((input, output)) = text.split_once(',') else {
        return Err(Error::option("--bode", text, "give INPUT,OUTPUT"));
    };
    Ok(Some((
        find(&l.inputs, input, "external inputs (--inputs-of)")?,
        find(&l.outputs, output, "outputs (--outputs)")?,
    )))
}
