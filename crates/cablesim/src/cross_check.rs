//! cablesim as an importing tool of the FMI cross-check: it runs every FMU of a vendor tree in the cross-check
//! layout (`fmus/<FMI version>/<cs|me>/<platform>/<tool>/<version>/<Model>/`, each with `<Model>.fmu`,
//! `<Model>_ref.opt`, `<Model>_ref.csv` and maybe `<Model>_in.csv`) as its options say, and writes the results
//! tree (`results/<FMI version>/<cs|me>/<platform>/cablesim/<version>/<tool>/<version>/<Model>/` with
//! `<Model>_out.csv`, `ReadMe.txt`, and `passed` where the result passes). The judge is the cross-check's own
//! rule, [`validate_result`]: fmpy's `fmpy.cross_check.validate_result`, ported.

use std::path::{Path, PathBuf};

use super::error::{fail, IoContext, Result};
use super::input::{InputTable, Reading};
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
    // numpy's min and max: a NaN anywhere is the answer (a reference's `nan` then puts nothing outside the band
    // where it reaches, as in fmpy).
    let min = |a: f64, b: f64| if a.is_nan() || b.is_nan() { f64::NAN } else { a.min(b) };
    let max = |a: f64, b: f64| if a.is_nan() || b.is_nan() { f64::NAN } else { a.max(b) };
    let (lo, hi) = y_band.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (min(a, v), max(b, v)));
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
    let y_min: Vec<f64> = (0..NUM).map(|k| window(k).iter().copied().fold(f64::INFINITY, min) - w).collect();
    let y_max: Vec<f64> = (0..NUM).map(|k| window(k).iter().copied().fold(f64::NEG_INFINITY, max) + w).collect();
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
    for (name, cells) in &reference.text {
        let Some((_, ours)) = result.text.iter().find(|(n, _)| n == name) else {
            return Some(format!("Variable \"{name}\" is missing"));
        };
        // Text has no band: it must be the reference's wherever both have a row at the same time.
        let shared: Vec<(usize, usize)> = (0..reference.times.len())
            .filter(|&r| (t_start..=t_stop).contains(&reference.times[r]))
            .filter_map(|r| result.times.iter().position(|&t| t == reference.times[r]).map(|k| (r, k)))
            .collect();
        let differ = shared.iter().filter(|&&(r, k)| cells[r] != ours[k]).count();
        if differ as f64 > 0.1 * shared.len() as f64 {
            return Some(format!("More than 10% of the samples of variable \"{name}\" differ from the reference"));
        }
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

/// The largest difference between a result and its reference: of which variable, how large, and when.
#[derive(Debug, Clone, PartialEq)]
pub struct Deviation {
    pub variable: String,
    /// |result - reference|, the reference interpolated linearly at the result's time.
    pub size: f64,
    pub time: f64,
}

/// The largest deviation of `result` from `reference` over the numbers between `t_start` and `t_stop` (None where
/// they share no numeric column, or every difference is NaN).
pub fn worst_deviation(result: &InputTable, reference: &InputTable, t_start: f64, t_stop: f64) -> Option<Deviation> {
    let mut worst: Option<Deviation> = None;
    for (k, name) in result.columns.iter().enumerate() {
        let Some(r) = reference.columns.iter().position(|c| c == name) else { continue };
        let y_ref: Vec<f64> = reference.values.iter().map(|row| row[r]).collect();
        for (row, &t) in result.values.iter().zip(&result.times) {
            let size = (row[k] - interp(t, &reference.times, &y_ref)).abs();
            if (t_start..=t_stop).contains(&t) && size.is_finite() && worst.as_ref().is_none_or(|w| size > w.size) {
                worst = Some(Deviation { variable: name.clone(), size, time: t });
            }
        }
    }
    worst
}

/// One FMU of a vendor tree and what became of it.
#[derive(Debug, Clone, PartialEq)]
pub struct Imported {
    pub model: String,
    pub results: PathBuf,
    /// None: passed; else why not (the run's error, or the judge's problem).
    pub problem: Option<String>,
    /// The result's largest deviation from the reference, where the run gave a result.
    pub worst: Option<Deviation>,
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
                        let judged = run_and_judge(&model_dir, &model, interface == "me", &results);
                        std::fs::write(results.join("ReadMe.txt"), readme(version, interface == "me", &judged))
                            .at(&results)?;
                        if judged.problem.is_none() {
                            std::fs::write(results.join("passed"), "").at(&results)?;
                        }
                        let Judged { problem, worst, .. } = judged;
                        done.push(Imported { model, results, problem, worst });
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

/// What became of one model: the command that runs it as cablesim did (where its options could be read), why it
/// did not pass, and its largest deviation from the reference.
struct Judged {
    command: Option<String>,
    problem: Option<String>,
    worst: Option<Deviation>,
}

/// The results folder's ReadMe.txt: what ran the model, the command with the values used, the verdict and the
/// largest deviation.
fn readme(version: &str, model_exchange: bool, judged: &Judged) -> String {
    let kind =
        if model_exchange { "model exchange (cablesim's own solver, tolerance RelTol)" } else { "co-simulation" };
    let mut text = format!(
        "Simulated with cablesim {version} (the cablerobot project's FMI master) as the FMU's {kind}, with its \
         options and its input file as the cross-check gives them"
    );
    match &judged.command {
        Some(command) => text += &format!(", as this command runs it:\n\n    {command}\n\n"),
        None => text += ".\n\n",
    }
    text += &match &judged.problem {
        None => "The result passes the cross-check's rule against the reference.\n".to_string(),
        Some(p) => format!("Not passed: {p}\n"),
    };
    if let Some(w) = judged.worst.as_ref().filter(|w| w.size == 0.0) {
        text += &format!("The result equals the reference at every sample ({} included).\n", w.variable);
    } else if let Some(w) = &judged.worst {
        text += &format!(
            "The largest deviation from the reference (interpolated linearly at the result's times): {} by {:.3e} at t = {} s.\n",
            w.variable, w.size, w.time
        );
    }
    text
}

/// Runs `<Model>.fmu` as its options say, the reference's columns recorded into `<Model>_out.csv`, then judges
/// that file against `<Model>_ref.csv` by the cross-check's rule.
fn run_and_judge(model_dir: &Path, model: &str, model_exchange: bool, results: &Path) -> Judged {
    let mut judged = Judged { command: None, problem: None, worst: None };
    if let Err(problem) = run_and_judge_into(model_dir, model, model_exchange, results, &mut judged) {
        judged.problem = Some(problem);
    }
    judged
}

fn run_and_judge_into(
    model_dir: &Path,
    model: &str,
    model_exchange: bool,
    results: &Path,
    judged: &mut Judged,
) -> std::result::Result<(), String> {
    let opt_path = model_dir.join(format!("{model}_ref.opt"));
    let options = std::fs::read_to_string(&opt_path)
        .map_err(|e| format!("{}: {e}", opt_path.display()))
        .and_then(|t| Options::parse(&t, &opt_path.display().to_string()).map_err(|e| e.to_string()))?;
    let reference =
        InputTable::read_as(&model_dir.join(format!("{model}_ref.csv")), Reading::Result).map_err(|e| e.to_string())?;
    let input_path = model_dir.join(format!("{model}_in.csv"));
    let input = input_path.exists().then(|| InputTable::read(&input_path)).transpose().map_err(|e| e.to_string())?;
    let mut component = ComponentSpec::new(model, &model_dir.join(format!("{model}.fmu")));
    if model_exchange {
        component.interface = Interface::ModelExchange;
    }
    // StepSize 0 (the tool's choice): cablesim's default rule, as `cablesim run` applies it.
    let step = if options.step > 0.0 { options.step } else { (options.stop - options.start) / 500.0 };
    let columns: Vec<&String> = reference.columns.iter().chain(reference.text.iter().map(|(n, _)| n)).collect();
    let names = columns.iter().map(|c| c.as_str()).collect::<Vec<_>>().join(",");
    judged.command = Some(format!(
        "cablesim run {model}.fmu{input} --start {} --stop {} --step {step}{me} --outputs {names}",
        options.start,
        options.stop,
        input = if input.is_some() { format!(" --input {model}_in.csv") } else { String::new() },
        me = if model_exchange {
            format!(" --model-exchange {model} --tolerance {}", options.rel_tol)
        } else {
            String::new()
        },
    ));
    let spec = SystemSpec {
        components: vec![component],
        start: options.start,
        stop: options.stop,
        step,
        outputs: Some(Outputs {
            names: columns.iter().map(|c| format!("{model}.{c}")).collect(),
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
    let result = InputTable::read_as(&out, Reading::Result).map_err(|e| e.to_string())?;
    judged.worst = worst_deviation(&result, &reference, options.start, options.stop);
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

    #[test]
    fn fmpys_conventions_are_read_nan_and_booleans_as_values_and_text_compared_as_text() {
        // fmpy writes nan where a variable has no number, True/False for Booleans; a String column is text.
        let reference = "time,y,on,mode\n0,nan,True,\"a, b\"\n0.5,1,False,c\n1,2,True,c\n";
        let reference = InputTable::parse_as(reference, "ref.csv", Reading::Result).unwrap();
        assert_eq!(reference.columns, ["y", "on"]);
        assert!(reference.values[0][0].is_nan() && reference.values[0][1] == 1.0 && reference.values[1][1] == 0.0);
        assert_eq!(reference.text, [("mode".to_string(), vec!["a, b".to_string(), "c".into(), "c".into()])]);
        let same = "time,y,on,mode\n0,0,1,\"a, b\"\n0.5,1,0,c\n1,2,1,c\n";
        let same = InputTable::parse_as(same, "out.csv", Reading::Result).unwrap();
        assert_eq!(
            validate_result(&same, &reference, 0.0, 1.0),
            None,
            "where the reference is nan, nothing is outside"
        );
        let other = InputTable::parse_as("time,y,on,mode\n0,0,1,x\n0.5,1,0,x\n1,2,1,c\n", "o.csv", Reading::Result);
        assert_eq!(
            validate_result(&other.unwrap(), &reference, 0.0, 1.0).as_deref(),
            Some("More than 10% of the samples of variable \"mode\" differ from the reference")
        );
        let without = InputTable::parse_as("time,y,on\n0,0,1\n1,2,1\n", "o.csv", Reading::Result).unwrap();
        assert_eq!(validate_result(&without, &reference, 0.0, 1.0).as_deref(), Some("Variable \"mode\" is missing"));
        // An FMI 3.0 array's cell of numbers is numbers, not text.
        let arrays = InputTable::parse_as("time,u,s\n0,1 nan,x y\n", "r.csv", Reading::Result).unwrap();
        assert_eq!((arrays.columns.len(), arrays.text.len()), (2, 1), "{:?}", arrays.columns);
        // An input file stays numbers only.
        let refused = InputTable::parse("time,u\n0,nan\n", "in.csv").unwrap_err().to_string();
        assert!(refused.contains("\"nan\" is not a finite number"), "{refused}");
    }

    #[test]
    fn the_worst_deviation_names_the_variable_its_size_and_time() {
        let reference = table(&[(0.0, 0.0), (1.0, 1.0), (2.0, 2.0)]);
        let result = table(&[(0.0, 0.0), (0.5, 0.5), (1.5, 1.75), (2.0, 2.0)]);
        let worst = worst_deviation(&result, &reference, 0.0, 2.0).unwrap();
        assert_eq!((worst.variable.as_str(), worst.size, worst.time), ("y", 0.25, 1.5));
        assert_eq!(worst_deviation(&result, &reference, 0.0, 1.0).unwrap().size, 0.0, "only inside the window");
        let judged = Judged {
            command: Some("cablesim run M.fmu --start 0 --stop 2 --step 0.5 --outputs y".into()),
            problem: None,
            worst: Some(worst),
        };
        let text = readme("0.1.0", false, &judged);
        assert!(text.contains("\n    cablesim run M.fmu --start 0 --stop 2 --step 0.5 --outputs y\n"), "{text}");
        assert!(text.contains("The largest deviation from the reference (interpolated linearly at the result's times): y by 2.500e-1 at t = 1.5 s."), "{text}");
        assert!(!text.contains('<'), "no placeholders: {text}");
    }
}
