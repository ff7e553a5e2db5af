//! What every plot shares: the embedded font, a colour map, axes whose ticks fall on round numbers (decades and
//! 1-2-5 steps on log axes, or the grid's own values), and labels a person reads without the README.

use std::path::{Path, PathBuf};

use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint, Ranged};
use plotters::prelude::*;

use crate::error::{fail, write_via_partial, Error, Result};

/// Registers the embedded font, so the plots have text on machines without system fonts.
pub fn register_font() {
    let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, dejavu::sans::regular());
}

pub const COLORS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(23, 190, 207),
];

/// Viridis, from its five anchor colours, for `f` in [0, 1].
pub fn viridis(f: f64) -> RGBColor {
    const ANCHORS: [(f64, f64, f64); 5] =
        [(68.0, 1.0, 84.0), (59.0, 82.0, 139.0), (33.0, 145.0, 140.0), (94.0, 201.0, 98.0), (253.0, 231.0, 37.0)];
    let x = f.clamp(0.0, 1.0) * (ANCHORS.len() - 1) as f64;
    let i = (x.floor() as usize).min(ANCHORS.len() - 2);
    let t = x - i as f64;
    let (a, b) = (ANCHORS[i], ANCHORS[i + 1]);
    let mix = |p: f64, q: f64| (p + t * (q - p)).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// A number for a tick or a legend: up to three significant digits, without an exponent between 0.001 and
/// 10 000 (`0.002`, `316`, `1e5`).
pub fn number(x: f64) -> String {
    // Six significant digits first, so that 0.00999999 reads 0.01 and a rounding residue reads 0.
    let x: f64 = if x.abs() < 1e-12 { 0.0 } else { format!("{x:.5e}").parse().expect("a formatted number") };
    if x == 0.0 {
        return "0".into();
    }
    if (1e-3..1e4).contains(&x.abs()) {
        let digits = (2 - x.abs().log10().floor() as i32).clamp(0, 5) as usize;
        let text = format!("{x:.digits$}");
        if text.contains('.') {
            text.trim_end_matches('0').trim_end_matches('.').to_owned()
        } else {
            text
        }
    } else {
        scientific(x)
    }
}

/// `x` with an exponent and up to three significant digits (`8e-4`, `1.5e3`, `1e0`).
pub fn scientific(x: f64) -> String {
    let text = format!("{x:.2e}");
    let (mantissa, exponent) = text.split_once('e').expect("an exponent");
    let mantissa = if mantissa.contains('.') { mantissa.trim_end_matches('0').trim_end_matches('.') } else { mantissa };
    format!("{mantissa}e{exponent}")
}

/// A quantity's axis label: `name [unit]`, or the name alone without a unit.
pub fn label(name: &str, unit: &str) -> String {
    if unit.is_empty() {
        name.to_owned()
    } else {
        format!("{name} [{unit}]")
    }
}

/// One axis: drawn in display space (log10 of the value on a log axis), with ticks at chosen values.
#[derive(Debug, Clone)]
pub struct Axis {
    pub log: bool,
    /// The displayed range, in display space.
    pub lo: f64,
    pub hi: f64,
    /// Where the ticks are, in display space.
    pub ticks: Vec<f64>,
}

impl Axis {
    /// An axis over the values `lo..hi` (data space) with round ticks; a log axis needs positive values.
    pub fn new(lo: f64, hi: f64, log: bool) -> Axis {
        let (mut a, mut b) = if log { (lo.log10(), hi.log10()) } else { (lo, hi) };
        if !(b > a) {
            let pad = if log { 0.5 } else { a.abs().max(1.0) * 0.5 };
            (a, b) = (a - pad, b + pad);
        }
        let ticks = if log { log_ticks(a, b) } else { linear_ticks(a, b) };
        Axis { log, lo: a, hi: b, ticks }
    }

    /// An axis through the given display-space range, ticked at the grid's own values (data space).
    pub fn at_values(lo: f64, hi: f64, values: &[f64], log: bool) -> Axis {
        let ticks = values.iter().map(|&v| if log { v.log10() } else { v }).collect();
        Axis { log, lo, hi, ticks }
    }

    pub fn to_display(&self, x: f64) -> f64 {
        if self.log {
            x.log10()
        } else {
            x
        }
    }

    pub fn from_display(&self, x: f64) -> f64 {
        if self.log {
            10f64.powf(x)
        } else {
            x
        }
    }

    /// The coordinate for plotters: linear in display space, with the key points at the ticks.
    pub fn range(&self) -> Ticked {
        let ticks = self.ticks.iter().copied().filter(|t| *t >= self.lo - 1e-9 && *t <= self.hi + 1e-9).collect();
        Ticked { lo: self.lo, hi: self.hi, ticks }
    }

    /// A tick's label, in data space, in the notation every tick of the axis shares: plain where each is
    /// between 0.001 and 10 000 (or 0), else each with an exponent (`8e-4` beside `1e-3`, not beside `0.001`).
    pub fn tick_label(&self, x: &f64) -> String {
        let shown = |t: &&f64| **t >= self.lo - 1e-9 && **t <= self.hi + 1e-9;
        let plain = |v: f64| v == 0.0 || (1e-3..1e4).contains(&v.abs());
        let rounded = |t: f64| number(self.from_display(t)).parse::<f64>().unwrap_or(f64::NAN);
        let value = self.from_display(*x);
        if self.ticks.iter().filter(shown).all(|&t| plain(rounded(t))) || rounded(*x) == 0.0 {
            number(value)
        } else {
            scientific(value)
        }
    }
}

/// A linear coordinate whose key points (ticks and mesh lines) are the ones given.
#[derive(Debug, Clone)]
pub struct Ticked {
    lo: f64,
    hi: f64,
    ticks: Vec<f64>,
}

impl Ranged for Ticked {
    type ValueType = f64;
    type FormatOption = DefaultFormatting;

    fn range(&self) -> std::ops::Range<f64> {
        self.lo..self.hi
    }

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        let fraction = (value - self.lo) / (self.hi - self.lo);
        limit.0 + (f64::from(limit.1 - limit.0) * fraction + 1e-3).floor() as i32
    }

    fn key_points<H: KeyPointHint>(&self, _: H) -> Vec<f64> {
        self.ticks.clone()
    }
}

/// Ticks at decades, or at 1-2-5 steps when the range spans less than three decades, or at every value when
/// less than one.
fn log_ticks(a: f64, b: f64) -> Vec<f64> {
    let mantissas: &[f64] = match b - a {
        d if d >= 3.0 => &[1.0],
        d if d >= 1.0 => &[1.0, 2.0, 5.0],
        _ => &[1.0, 1.5, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0],
    };
    let mut ticks = vec![];
    for decade in (a.floor() as i32)..=(b.ceil() as i32) {
        for m in mantissas {
            let t = (m * 10f64.powi(decade)).log10();
            if t >= a - 1e-9 && t <= b + 1e-9 {
                ticks.push(t);
            }
        }
    }
    if ticks.len() < 2 {
        return linear_ticks(a, b);
    }
    ticks
}

/// Ticks at multiples of a 1-2-5 step, about six over the range.
/// Round ticks across [a, b]: the smallest 1-2-5 step that makes at most 8 intervals (4 to 8 ticks, not the
/// 2 or 3 a coarser step leaves).
fn linear_ticks(a: f64, b: f64) -> Vec<f64> {
    let raw = (b - a) / 8.0;
    let magnitude = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0].iter().map(|m| m * magnitude).find(|s| *s >= raw).unwrap_or(10.0 * magnitude);
    // A rounding residue (0.0012 / 0.0002 = 5.9999…) does not drop an end tick.
    let first = (a / step - 1e-9).ceil() as i64;
    let last = (b / step + 1e-9).floor() as i64;
    (first..=last).map(|k| k as f64 * step).collect()
}

/// The error of a drawing call, naming the file.
pub fn drawing_error(path: &Path, e: &dyn std::fmt::Display) -> Error {
    fail!("drawing {}: {e}", path.display())
}

/// Draws a PNG of `size` with `draw`, through [`write_via_partial`]: a reader never sees half a plot.
pub fn png(
    path: &Path,
    size: (u32, u32),
    draw: impl FnOnce(&DrawingArea<BitMapBackend, plotters::coord::Shift>) -> Result<()>,
) -> Result<PathBuf> {
    register_font();
    write_via_partial(path, |partial| {
        let root = BitMapBackend::new(partial, size).into_drawing_area();
        root.fill(&WHITE).map_err(|e| drawing_error(path, &e))?;
        draw(&root)?;
        root.present().map_err(|e| drawing_error(path, &e))
    })
}

/// How a legend entry shows its series.
#[derive(Debug, Clone, Copy)]
pub enum Swatch {
    Line(RGBColor),
    Dashed(RGBColor),
    Block(RGBColor),
}

/// A legend as one row of entries across `area` (a strip below the chart), so that it covers no data.
pub fn legend_row(
    area: &DrawingArea<BitMapBackend, plotters::coord::Shift>,
    entries: &[(Swatch, &str)],
    path: &Path,
) -> Result<()> {
    let err = |e: &dyn std::fmt::Display| drawing_error(path, e);
    let (mut x, y) = (90i32, 12i32);
    for (swatch, words) in entries {
        match *swatch {
            Swatch::Line(c) => area.draw(&PathElement::new(vec![(x, y), (x + 24, y)], c.stroke_width(2))),
            Swatch::Dashed(c) => area
                .draw(&PathElement::new(vec![(x, y), (x + 9, y)], c.stroke_width(2)))
                .and_then(|_| area.draw(&PathElement::new(vec![(x + 15, y), (x + 24, y)], c.stroke_width(2)))),
            Swatch::Block(c) => area.draw(&Rectangle::new([(x + 5, y - 6), (x + 19, y + 6)], c.filled())),
        }
        .map_err(|e| err(&e))?;
        area.draw(&Text::new(*words, (x + 30, y - 8), ("sans-serif", 14).into_font())).map_err(|e| err(&e))?;
        // About 7.5 pixels a character at 14 px, and a gap before the next entry.
        x += 30 + (words.chars().count() as f64 * 7.5) as i32 + 28;
    }
    Ok(())
}

/// A vertical colour bar for values on `axis` (display space), titled `title`, in `area`.
pub fn colour_bar(
    area: &DrawingArea<BitMapBackend, plotters::coord::Shift>,
    axis: &Axis,
    title: &str,
    path: &Path,
) -> Result<()> {
    let err = |e: &dyn std::fmt::Display| drawing_error(path, e);
    let mut chart = ChartBuilder::on(area)
        .margin_top(40)
        .margin_bottom(65)
        .margin_right(10)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..1.0, axis.range())
        .map_err(|e| err(&e))?;
    chart
        .configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_desc(title)
        .y_label_formatter(&|v| axis.tick_label(v))
        .label_style(("sans-serif", 14))
        .axis_desc_style(("sans-serif", 15))
        .draw()
        .map_err(|e| err(&e))?;
    let steps = 100;
    let span = axis.hi - axis.lo;
    chart
        .draw_series((0..steps).map(|k| {
            let (y0, y1) = (axis.lo + span * k as f64 / steps as f64, axis.lo + span * (k + 1) as f64 / steps as f64);
            Rectangle::new([(0.0, y0), (1.0, y1)], viridis((k as f64 + 0.5) / steps as f64).filled())
        }))
        .map_err(|e| err(&e))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_fall_on_round_numbers() {
        let decades = Axis::new(100.0, 100_000.0, true);
        let labels: Vec<String> = decades.ticks.iter().map(|t| decades.tick_label(t)).collect();
        assert_eq!(labels, ["1e2", "1e3", "1e4", "1e5"], "one notation along an axis");
        let narrow = Axis::new(4.0, 48.0, true);
        let labels: Vec<String> = narrow.ticks.iter().map(|t| narrow.tick_label(t)).collect();
        assert_eq!(labels, ["5", "10", "20"]);
        let linear = Axis::new(0.0, 0.02, false);
        let labels: Vec<String> = linear.ticks.iter().map(|t| linear.tick_label(t)).collect();
        assert_eq!(labels, ["0", "0.005", "0.01", "0.015", "0.02"]);
        // Where one tick needs an exponent, all have one (not 8e-4 beside 0.001); 0 stays 0.
        let small = Axis::new(0.0, 0.0012, false);
        let labels: Vec<String> = small.ticks.iter().map(|t| small.tick_label(t)).collect();
        assert_eq!(labels, ["0", "2e-4", "4e-4", "6e-4", "8e-4", "1e-3", "1.2e-3"]);
    }

    #[test]
    fn numbers_read_plainly() {
        assert_eq!(number(0.0019999999), "0.002");
        assert_eq!(number(316.227766), "316");
        assert_eq!(number(100000.0), "1e5");
        assert_eq!(number(2.5e-5), "2.5e-5");
    }
}
