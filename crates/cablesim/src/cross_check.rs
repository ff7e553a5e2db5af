//! cablesim as an importing tool of the FMI cross-check: it runs every FMU of a vendor tree in the cross-check
//! layout (`fmus/<FMI version>/<cs|me>/<platform>/<tool>/<version>/<Model>/`, each with `<Model>.fmu`,
//! `<Model>_ref.opt`, `<Model>_ref.csv` and maybe `<Model>_in.csv`) as its options say, and writes the results
//! tree (`results/<FMI version>/<cs|me>/<platform>/cablesim/<version>/<tool>/<version>/<Model>/` with
//! `<Model>_out.csv`, `ReadMe.txt`, and `passed` where the result passes). The judge is the cross-check's own
//! rule, [`validate_result`]: fmpy's `fmpy.cross_check.validate_result`, ported.

use std::path::{Path, PathBuf};

use super::error::{fail, IoContext, Result};
use super::input::InputTable;
use super::sinks::CsvWriter;
use super::system::{ComponentSpec, Outputs, System, SystemSpec};
use fmi_import::instance::Interface;

/// `<Model>_ref.opt`: lines `Key, value`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    pub start: f64,
    pub stop: f64,
    pub step: f64,
    pub rel_tol: f64,
}

impl Options {
    pub fn parse(text: &str, origin: &str) -> Result<Options> {
        let value = |key: &str| {
            text.lines()
                .filter_map(|l| l.split_once(','))
                .find(|(k, _)| k.trim() == key)
                .ok_or_else(|| fail!("{origin}: no {key}"))
                .and_then(|(_, v)| {
                    v.trim().parse::<f64>().map_err(|_| fail!("{origin}: {key} \"{}\" is not a number", v.trim()))
                })
        };
        let o = Options {
            start: value("StartTime")?,
            stop: value("StopTime")?,
            step: value("StepSize")?,
            rel_tol: value("RelTol")?,
        };
        if !(o.start < o.stop) {
            return Err(fail!("{origin}: StartTime must be before StopTime"));
        }
        if !(o.step >= 0.0 && o.step <= o.stop - o.start) {
            return Err(fail!("{origin}: StepSize must be in [0, StopTime - StartTime]"));
        }
        Ok(o)
    }
}

/// `np.interp`: linear between the points `(xp, fp)`, held beyond both ends (`xp` increasing).
fn interp(x: f64, xp: &[f64], fp: &[f64]) -> f64 {
    let i = xp.partition_point(|&v| v <= x);
    if i == 0 {
        fp[0]
    } else if i == xp.len() {
        fp[xp.len() - 1]
    } else {
        let (x0, x1) = (xp[i - 1], xp[i]);
        fp[i - 1] + (fp[i] - fp[i - 1]) * (x - x0) / (x1 - x0)
    }
}

/// How many samples of `y(t)` lie outside the band around `y_ref(t_ref)` (fmpy's `validate_signal`: the reference
/// resampled at 1000 points, widened by 21 samples either way and by a tenth of its range).
fn outliers(t: &[f64], y: &[f64], t_ref: &[f64], y_ref: &[f64], t_start: f64, t_stop: f64) -> usize {
    const NUM: usize = 1000;
    const HALF: usize = 10;
    const DY: f64 = 0.1;
    // The reference without its repeated times (the first sample of each kept).
    let (mut tr, mut yr) = (vec![t_ref[0]], vec![y_ref[0]]);
    for k in 1..t_ref.len() {
        if t_ref[k] > t_ref[k - 1] {
            tr.push(t_ref[k]);
            yr.push(y_ref[k]);
        }
    }
    let t_band: Vec<f64> = (0..NUM).map(|k| t_start + (t_stop - t_start) * k as f64 / (NUM - 1) as f64).collect();
    let y_band: Vec<f64> = t_band.iter().map(|&x| interp(x, &tr, &yr)).collect();
    let (lo, hi) = y_band.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
    let w = if lo == hi {
        if lo == 0.0 {
            0.5
        } else {
            lo.abs() * DY
        }
    } else {
        (hi - lo) * DY
    };
    let window = |k: usize| &y_band[k.saturating_sub(HALF)..(k + HALF + 1).min(NUM)];
    let y_min: Vec<f64> = (0..NUM).map(|k| window(k).iter().copied().fold(f64::INFINITY, f64::min) - w).collect();
    let y_max: Vec<f64> = (0..NUM).map(|k| window(k).iter().copied().fold(f64::NEG_INFINITY, f64::max) + w).collect();
    t.iter()
        .zip(y)
        .filter(|(&ti, &yi)| {
            (ti >= t_start && ti <= t_stop) && (yi < interp(ti, &t_band, &y_min) || yi > interp(ti, &t_band, &y_max))
        })
        .count()
}

/// The cross-check's judgement of `result` against `reference` between `t_start` and `t_stop`: None where it
/// passes, else the problem (in fmpy's words).
pub fn validate_result(result: &InputTable, reference: &InputTable, t_start: f64, t_stop: f64) -> Option<String> {
    let t_res = &result.times;
    if t_res.len() < 2 {
        return Some("The result must have at least two samples".into());
    }
    if t_res[0] > t_start {
        return Some(format!("The result starts at {} after the start time ({t_start} s)", t_res[0]));
    }
    if t_res[t_res.len() - 1] < t_stop {
        return Some(format!("The result ends at {} s before the stop time ({t_stop} s)", t_res[t_res.len() - 1]));
    }
    if let Some(name) = reference.columns.iter().find(|c| !result.columns.contains(c)) {
        return Some(format!("Variable \"{name}\" is missing"));
    }
    for (k, name) in result.columns.iter().enumerate() {
        let Some(r) = reference.columns.iter().position(|c| c == name) else { continue };
        let y: Vec<f64> = result.values.iter().map(|row| row[k]).collect();
        let y_ref: Vec<f64> = reference.values.iter().map(|row| row[r]).collect();
        let n = outliers(t_res, &y, &reference.times, &y_ref, t_start, t_stop);
        if n as f64 / t_res.len() as f64 > 0.1 {
            return Some(format!("More than 10% of the samples outside epsilon band for variable \"{name}\""));
        }
    }
    None
}

/// One FMU of a vendor tree and what became of it.
#[derive(Debug, Clone, PartialEq)]
pub struct Imported {
    pub model: String,
    pub results: PathBuf,
    /// None: passed; else why not (the run's error, or the judge's problem).
    pub problem: Option<String>,
}

/// The platform folders cablesim runs: FMI 2.0's and FMI 3.0's name for this machine.
const PLATFORMS: [(&str, &str); 2] = [("2.0", "linux64"), ("3.0", "x86_64-linux")];

/// Runs every FMU of the vendor tree `vendor` (its `fmus/` folder) that this machine can run, writing the results
/// tree under `out` (`results/…`); `version` is cablesim's.
pub fn import(vendor: &Path, out: &Path, version: &str) -> Result<Vec<Imported>> {
    let mut done = vec![];
    for (fmi, platform) in PLATFORMS {
        for interface in ["cs", "me"] {
            let base = vendor.join("fmus").join(fmi).join(interface).join(platform);
            for tool in subfolders(&base)? {
                for tool_version in subfolders(&tool)? {
                    for model_dir in subfolders(&tool_version)? {
                        let model = name(&model_dir);
                        if model_dir.join("notCompliantWithLatestRules").exists()
                            || !model_dir.join(format!("{model}.fmu")).exists()
                        {
                            continue;
                        }
                        let results = out
                            .join("results")
                            .join(fmi)
                            .join(interface)
                            .join(platform)
                            .join("cablesim")
                            .join(version)
                            .join(name(&tool))
                            .join(name(&tool_version))
                            .join(&model);
                        std::fs::create_dir_all(&results).at(&results)?;
                        let problem = run_and_judge(&model_dir, &model, interface == "me", &results).err();
                        let readme = format!(
                            "Simulated with cablesim {version} (the cablerobot project's FMI master) as the FMU's {kind}, \
                             its options and its input file as the cross-check says:\n\n    cablesim run {model}.fmu{input} --start <StartTime> --stop <StopTime> --step <StepSize>{me} --outputs <the reference's columns>\n\n{verdict}\n",
                            kind = if interface == "me" { "model exchange (cablesim's own solver, tolerance RelTol)" } else { "co-simulation" },
                            input = if model_dir.join(format!("{model}_in.csv")).exists() { format!(" --input {model}_in.csv") } else { String::new() },
                            me = if interface == "me" { format!(" --model-exchange {model} --tolerance <RelTol>") } else { String::new() },
                            verdict = match &problem {
                                None => "The result passes the cross-check's rule against the reference.".to_string(),
                                Some(p) => format!("Not passed: {p}"),
                            },
                        );
                        std::fs::write(results.join("ReadMe.txt"), readme).at(&results)?;
                        if problem.is_none() {
                            std::fs::write(results.join("passed"), "").at(&results)?;
                        }
                        done.push(Imported { model, results, problem });
                    }
                }
            }
        }
    }
    Ok(done)
}

fn name(path: &Path) -> String {
    path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default()
}

fn subfolders(dir: &Path) -> Result<Vec<PathBuf>> {
    if !dir.is_dir() {
        return Ok(vec![]);
    }
    let mut found: Vec<PathBuf> =
        std::fs::read_dir(dir).at(dir)?.filter_map(|e| e.ok().map(|e| e.path())).filter(|p| p.is_dir()).collect();
    found.sort();
    Ok(found)
}

/// Runs `<Model>.fmu` as its options say, the reference's columns recorded into `<Model>_out.csv`, then judges
/// that file against `<Model>_ref.csv` by the cross-check's rule.
fn run_and_judge(
    model_dir: &Path,
    model: &str,
    model_exchange: bool,
    results: &Path,
) -> std::result::Result<(), String> {
    let opt_path = model_dir.join(format!("{model}_ref.opt"));
    let options = std::fs::read_to_string(&opt_path)
        .map_err(|e| format!("{}: {e}", opt_path.display()))
        .and_then(|t| Options::parse(&t, &opt_path.display().to_string()).map_err(|e| e.to_string()))?;
    let reference = InputTable::read(&model_dir.join(format!("{model}_ref.csv"))).map_err(|e| e.to_string())?;
    let input_path = model_dir.join(format!("{model}_in.csv"));
    let input = input_path.exists().then(|| InputTable::read(&input_path)).transpose().map_err(|e| e.to_string())?;
    let mut component = ComponentSpec::new(model, &model_dir.join(format!("{model}.fmu")));
    if model_exchange {
        component.interface = Interface::ModelExchange;
    }
    let step = if options.step > 0.0 { options.step } else { (options.stop - options.start) / 500.0 };
    let spec = SystemSpec {
        components: vec![component],
        start: options.start,
        stop: options.stop,
        step,
        outputs: Some(Outputs {
            names: reference.columns.iter().map(|c| format!("{model}.{c}")).collect(),
            origin: format!("{model}_ref.csv"),
        }),
        tolerance: model_exchange.then_some(options.rel_tol),
        input,
        ..SystemSpec::default()
    };
    let out = results.join(format!("{model}_out.csv"));
    let mut csv = CsvWriter::create(&out).map_err(|e| e.to_string())?;
    let mut system = System::new(spec).map_err(|e| e.to_string())?;
    // A reference that writes FMI 3.0 arrays as one column each gets a result written the same way.
    if reference.elements.iter().any(Option::is_some) {
        csv.join_arrays(system.recorded_arrays().map_err(|e| e.to_string())?);
    }
    let report = system.run(&mut csv, &mut |_| {}).map_err(|e| e.to_string())?;
    if let Some(d) = report.discarded.first() {
        return Err(d.to_string());
    }
    csv.finish().map_err(|e| e.to_string())?;
    // The file as written is what the cross-check judges.
    let result = InputTable::read(&out).map_err(|e| e.to_string())?;
    match validate_result(&result, &reference, options.start, options.stop) {
        None => Ok(()),
        Some(problem) => Err(problem),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(rows: &[(f64, f64)]) -> InputTable {
        let text: String =
            std::iter::once("time,y\n".to_string()).chain(rows.iter().map(|(t, y)| format!("{t},{y}\n"))).collect();
        InputTable::parse(&text, "t.csv").unwrap()
    }

    #[test]
    fn the_rule_passes_a_close_result_and_names_what_fails() {
        let reference = table(&(0..=100).map(|k| (k as f64 * 0.01, (k as f64 * 0.1).sin())).collect::<Vec<_>>());
        let close = table(&(0..=200).map(|k| (k as f64 * 0.005, (k as f64 * 0.05).sin() + 0.01)).collect::<Vec<_>>());
        assert_eq!(validate_result(&close, &reference, 0.0, 1.0), None);
        let off = table(&(0..=200).map(|k| (k as f64 * 0.005, (k as f64 * 0.05).sin() + 0.5)).collect::<Vec<_>>());
        assert_eq!(
            validate_result(&off, &reference, 0.0, 1.0).as_deref(),
            Some("More than 10% of the samples outside epsilon band for variable \"y\"")
        );
        let short = table(&[(0.0, 0.0), (0.5, 0.0)]);
        assert!(validate_result(&short, &reference, 0.0, 1.0).unwrap().starts_with("The result ends at 0.5 s"));
        assert!(Options::parse("StartTime, 0\nStopTime, 1\nStepSize, 2\nRelTol, 1e-4\n", "o").is_err());
        assert_eq!(
            Options::parse("StartTime, 0\nStopTime, 1\nStepSize, 0.1\nRelTol, 1e-4\n", "o").unwrap(),
            Options { start: 0.0, stop: 1.0, step: 0.1, rel_tol: 1e-4 }
        );
    }
}
