//! A study of a system that is not the robot, from a spec: two mass-spring models (`a` free, its position
//! driving `b`), with metrics, a stop condition, pass criteria and plots. The numbers the study writes are
//! checked against the same runs' full CSVs, reduced independently here, and against the closed form.

mod common;

use std::path::Path;

use common::{cablesim, coupled_ssp, scratch};

fn path(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// The study: b at rest at 0, its stiffness on a grid, in two variants of a's damping; b's largest excursion after 2 s, its rms,
/// its final position, the first time |b.x| passes 0.3 (which also ends the run), and a's smallest position.
const STUDY: &str = r#"
system = "coupled"
stop = 6.0
step = 0.01
stop_when = "b_past"
record = ["a.x"]

[fixed]
"b.x0" = 0.0

[[variant]]
name = "damped"
fixed = { "a.c" = 0.5 }

[[variant]]
name = "stiff"
fixed = { "a.c" = 2.0 }

[[parameter]]
name = "b.k"
values = [1.0, 4.0, 16.0]

[[metric]]
name = "b_max"
variables = ["b.x"]
reduce = "max_abs"
after = 2.0

[[metric]]
name = "b_rms"
variables = ["b.x"]
reduce = "rms"
after = 2.0

[[metric]]
name = "b_final"
variables = ["b.x"]
reduce = "final"

[[metric]]
name = "b_past"
variables = ["b.x"]
reduce = "first_time_past"
bound = 0.3

[[metric]]
name = "a_min"
variables = ["a.x"]
reduce = "min"

[[pass]]
metric = "b_max"
max = 0.1
source = "a made-up bound for the test"

[[plot]]
kind = "line"
metric = "b_max"
log = true
"#;

fn write_study(dir: &Path, text: &str) -> std::path::PathBuf {
    coupled_ssp(dir);
    let spec = dir.join("study.toml");
    std::fs::write(&spec, text).unwrap();
    spec
}

fn rows(csv: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(csv).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(|h| h.trim_matches('"').to_owned()).collect();
    (header, lines.map(|l| l.split(',').map(|c| c.trim_matches('"').to_owned()).collect()).collect())
}

fn cell<'a>(header: &[String], row: &'a [String], name: &str) -> &'a str {
    &row[header.iter().position(|h| h == name).unwrap_or_else(|| panic!("no column {name}"))]
}

/// The same run through `cablesim run`, every variable of `b` and `a.x` recorded: (times, a.x, b.x).
fn full_run(dir: &Path, damping: &str, k: &str) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let csv = dir.join(format!("full_{damping}_{k}.csv"));
    let args = [
        "run",
        "coupled",
        "--stop",
        "6",
        "--step",
        "0.01",
        "--set",
        &format!("a.c={damping}"),
        "--set",
        &format!("b.k={k}"),
        "--set",
        "b.x0=0",
        "--outputs",
        "a.x,b.x",
        "--csv",
        path(&csv),
    ];
    let (code, _, stderr) = cablesim(&args, dir);
    assert_eq!(code, 0, "{stderr}");
    let (_, rows) = rows(&csv);
    let col = |k: usize| rows.iter().map(|r| r[k].parse::<f64>().unwrap()).collect::<Vec<f64>>();
    (col(0), col(1), col(2))
}

#[test]
fn a_study_of_two_mass_springs_measures_stops_judges_and_plots_as_its_spec_says() {
    let w = scratch("study");
    let spec = write_study(&w.0, STUDY);
    let out = w.0.join("out");
    let (code, stdout, stderr) = cablesim(&["sweep", path(&spec), "--out", path(&out)], &w.0);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.starts_with("6 runs in "), "{stdout}");
    let (header, table) = rows(&out.join("runs.csv"));
    assert_eq!(
        header,
        [
            "index", "variant", "b.k", "b_max", "b_rms", "b_final", "b_past", "a_min", "end_time", "passes", "status",
            "reason"
        ]
    );
    assert_eq!(table.len(), 6);
    let mut stopped = 0;
    for row in &table {
        let (variant, k) = (cell(&header, row, "variant"), cell(&header, row, "b.k"));
        let damping = if variant == "damped" { "0.5" } else { "2.0" };
        let (t, ax, bx) = full_run(&w.0, damping, k);
        // Recomputed here from the full run: the first time |b.x| > 0.3 ends the study's run there.
        let past = t.iter().zip(&bx).find(|(_, b)| b.abs() > 0.3).map(|(t, _)| *t);
        let end = past.map_or(t.len(), |p| t.iter().position(|&x| x == p).unwrap() + 1);
        let (t, ax, bx) = (&t[..end], &ax[..end], &bx[..end]);
        let window: Vec<f64> = t.iter().zip(bx).filter(|(t, _)| **t >= 2.0 - 1e-12).map(|(_, b)| *b).collect();
        let number = |name: &str| cell(&header, row, name).parse::<f64>().ok();
        match past {
            Some(p) => {
                stopped += 1;
                assert_eq!(number("b_past"), Some(p));
                assert_eq!(cell(&header, row, "status"), "stopped");
                assert_eq!(number("end_time"), Some(p));
            }
            None => {
                assert_eq!(cell(&header, row, "b_past"), "", "never measured: an empty cell, not 0");
                assert_eq!(cell(&header, row, "status"), "ok");
                assert_eq!(number("end_time"), Some(6.0));
            }
        }
        let max = window.iter().fold(None, |m: Option<f64>, b| Some(m.unwrap_or(0.0).max(b.abs())));
        let rms =
            (!window.is_empty()).then(|| (window.iter().map(|b| b * b).sum::<f64>() / window.len() as f64).sqrt());
        assert_eq!(number("b_max"), max, "{row:?}");
        match (number("b_rms"), rms) {
            (Some(a), Some(b)) => assert!((a - b).abs() <= 1e-15 * b.abs(), "{a} vs {b}"),
            (a, b) => assert_eq!(a, b, "{row:?}"),
        }
        assert_eq!(number("b_final"), bx.last().copied());
        assert_eq!(number("a_min"), ax.iter().copied().reduce(f64::min));
        let passes = cell(&header, row, "status") == "ok" && max.is_some_and(|m| m <= 0.1);
        assert_eq!(cell(&header, row, "passes"), if passes { "1" } else { "0" }, "{row:?}");
    }
    assert!(stopped > 0 && stopped < 6, "the bound is met by some runs, not all: {stopped}");
    // summary.json: counts, quantiles of what was measured, the pass bound with its source.
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let damped = &summary["variants"]["damped"];
    assert_eq!(damped["runs"], 3);
    let ok = damped["status"]["ok"].as_u64().unwrap() + damped["status"]["stopped"].as_u64().unwrap();
    assert_eq!(ok, 3);
    let measured: Vec<f64> = table
        .iter()
        .filter(|r| cell(&header, r, "variant") == "damped")
        .filter_map(|r| cell(&header, r, "b_max").parse().ok())
        .collect();
    let b_max = &damped["metrics"]["b_max"];
    assert_eq!(b_max["measured"].as_u64().unwrap() as usize, measured.len());
    assert_eq!(b_max["max"].as_f64(), measured.iter().copied().reduce(f64::max));
    assert_eq!(summary["pass"][0]["bound"], "<= 0.1 m");
    assert_eq!(summary["pass"][0]["source"], "a made-up bound for the test");
    assert_eq!(summary["metrics"][3]["unit"], "s", "a first time past is in seconds");
    // One grid parameter: a line plot of the metric.
    assert!(std::fs::metadata(out.join("line_b_max.png")).unwrap().len() > 10_000);
    assert!(stdout.contains("line_b_max.png"), "{stdout}");
}

#[test]
fn the_closed_form_checks_a_single_run_study() {
    let w = scratch("closed-form");
    let study = "system = \"coupled\"\nstop = 3.0\nstep = 0.001\n[[metric]]\nname = \"a_final\"\nvariables = [\"a.x\"]\nreduce = \"final\"\n";
    let spec = write_study(&w.0, study);
    let (code, _, stderr) = cablesim(&["sweep", path(&spec), "--out", "out", "--no-plots"], &w.0);
    assert_eq!(code, 0, "{stderr}");
    let (header, table) = rows(&w.0.join("out/runs.csv"));
    assert_eq!(table.len(), 1);
    let x: f64 = cell(&header, &table[0], "a_final").parse().unwrap();
    // m x'' + c x' + k x = 0, x(0) = 1, x'(0) = 0, with m = 1, c = 0.5, k = 4.
    let (zw, wd) = (0.25f64, (4.0f64 - 0.0625).sqrt());
    let exact = (-zw * 3.0).exp() * ((wd * 3.0).cos() + zw / wd * (wd * 3.0).sin());
    assert!((x - exact).abs() < 1e-10, "{x} vs {exact}");
}

/// Linear metrics over a grid of the damping c of `b` (never a's 0.5: equal modes coupled one way make a defective
/// A, whose eigenvalues no algorithm finds to better than the root of the rounding), with no simulation: a drives
/// b one way, so the loop's modes are each mass-spring's own, s^2 + c s + k = 0 (m = 1); the largest real part is -min(c_a, c_b) / 2 while
/// both are underdamped, and the smallest damping ratio c / (2 sqrt(k)) of the lighter-damped one.
#[test]
fn linear_metrics_of_a_study_are_the_closed_form_of_its_modes_without_a_run() {
    let w = scratch("linear-study");
    let study = "system = \"coupled\"\nstop = 3.0\nstep = 0.001\n[linear]\nat = 0.0\n[[parameter]]\nname = \"b.c\"\nvalues = [0.1, 1.0, 2.0]\n[[metric]]\nname = \"abscissa\"\nreduce = \"linear_abscissa\"\n[[metric]]\nname = \"damping\"\nreduce = \"linear_damping\"\n";
    let spec = write_study(&w.0, study);
    let (code, _, stderr) = cablesim(&["sweep", path(&spec), "--out", "out", "--no-plots"], &w.0);
    assert_eq!(code, 0, "{stderr}");
    let (header, table) = rows(&w.0.join("out/runs.csv"));
    assert_eq!(table.len(), 3);
    for (row, c_b) in table.iter().zip([0.1f64, 1.0, 2.0]) {
        let abscissa: f64 = cell(&header, row, "abscissa").parse().unwrap();
        let damping: f64 = cell(&header, row, "damping").parse().unwrap();
        let c = c_b.min(0.5);
        assert!((abscissa + c / 2.0).abs() < 1e-9, "c_b = {c_b}: {abscissa}");
        assert!((damping - c / 4.0).abs() < 1e-9, "c_b = {c_b}: {damping}");
        // Nothing was simulated: the row ends at the operating point.
        assert_eq!(cell(&header, row, "end_time"), "0.0");
    }
}

#[test]
fn a_spec_that_cannot_be_right_is_refused_naming_the_file_and_the_field() {
    let w = scratch("study-bad");
    let base = "system = \"coupled\"\nstop = 1.0\nstep = 0.01\n";
    let metric = "[[metric]]\nname = \"m\"\nvariables = [\"b.x\"]\nreduce = \"max_abs\"\n";
    for (extra, expected) in [
        // A window outside the run would be empty in every run.
        (
            format!("{metric}after = 5.0\n"),
            "metric[0] (m).after: 5 is not before the stop time 1: the window is outside the run",
        ),
        (format!("{metric}before = -1.0\n"), "metric[0] (m).before: -1 is before the start time 0"),
        (
            "[[metric]]\nname = \"m\"\nvariables = [\"b.xx\"]\nreduce = \"max\"\n".into(),
            "metric[0] (m).variables[0]: b has no variable xx (did you mean x, x0?)",
        ),
        (
            "[[metric]]\nname = \"m\"\nvariables = [\"b.x\"]\nreduce = \"linear_abscissa\"\n".into(),
            "metric[0] (m).variables: linear_abscissa reads no variables: it is the linearized loop's",
        ),
        (
            "[[metric]]\nname = \"m\"\nreduce = \"linear_damping\"\nafter = 0.5\n".into(),
            "linear_damping takes no bound, after or before",
        ),
        (
            format!("{metric}[[plot]]\nkind = \"heatmap\"\nmetric = \"m\"\nlinear_boundary = \"m\"\n"),
            "plot[0].linear_boundary: outlines a linear_abscissa metric on a heatmap; m is max_abs",
        ),
        (
            "[[metric]]\nname = \"m\"\nvariables = [\"b.x\"]\nreduce = \"first_time_past\"\n".into(),
            "first_time_past needs a bound",
        ),
        ("[[metric]]\nname = \"m\"\nvariables = [\"b.x\"]\nreduce = \"median\"\n".into(), "unknown variant `median`"),
        (format!("stop_when = \"m\"\n{metric}"), "stop_when: m is a max_abs metric"),
        (
            format!("{metric}[[pass]]\nmetric = \"mm\"\nmax = 1.0\n"),
            "pass[0].metric: \"mm\" is no metric of the spec (did you mean m?)",
        ),
        (format!("{metric}[[pass]]\nmetric = \"m\"\n"), "pass[0] (m): give a bound"),
        (
            format!("{metric}[[plot]]\nkind = \"heatmap\"\nmetric = \"m\"\n"),
            "(0 grid parameters, 0 random ones): a heatmap needs exactly two grid parameters",
        ),
        (
            "[[parameter]]\nname = \"b.kk\"\nvalues = [1.0]\n".into(),
            "parameter[0] (b.kk): b has no variable kk (did you mean k?)",
        ),
        ("[[parameter]]\nname = \"k\"\nvalues = [1.0]\n".into(), "parameter[0] (k): k: no component is named k"),
        (
            "samples = 3\n[[parameter]]\nname = \"b.k\"\nvalues = [1.0]\n".into(),
            "samples: is 3, but no parameter is drawn at random",
        ),
        ("sampels = 3\n".into(), "unknown field `sampels`"),
        // Nothing lost: one label for two variants' runs, one variable given two values, relative to nothing.
        (
            "[[variant]]\nname = \"soft\"\n[[variant]]\nname = \"soft\"\n".into(),
            "variant[1] (soft): the name is variant[0]'s already",
        ),
        (
            "[[parameter]]\nname = \"b.k\"\nvalues = [1.0]\n[[parameter]]\nname = \"b.k\"\nvalues = [2.0]\n".into(),
            "parameter[1] (b.k): b.k is varied by parameter[0] (b.k) already",
        ),
        (
            "[fixed]\n\"b.k\" = 3.0\n[[parameter]]\nname = \"b.k\"\nvalues = [1.0]\n".into(),
            "parameter[0] (b.k): b.k is also fixed in fixed.\"b.k\": vary it or fix it, not both",
        ),
        (
            "[[variant]]\nname = \"stiff\"\nfixed = { \"b.k\" = 9.0 }\n[[parameter]]\nname = \"b.k\"\nvalues = [1.0]\n"
                .into(),
            "b.k is also fixed in variant[0] (stiff).fixed.\"b.k\"",
        ),
        (
            "[[parameter]]\nname = \"b.v0\"\nrelative = true\nvalues = [0.5, 2.0]\n".into(),
            "parameter[0] (b.v0): b.v0's start value is 0: relative values would all be 0",
        ),
        ("[fixed]\n\"a.c\" = \"soft\"\n".into(), "fixed.\"a.c\": c is a Real (a number): cannot use \"soft\""),
        ("model_exchange = [\"a\", \"bb\"]\n".into(), "model_exchange[1]: no component is named bb (did you mean b?)"),
        ("model_exchange = [\"*\"]\ntolerance = 0.0\n".into(), "tolerance: must be in (0, 1), got 0"),
        (
            "model_exchange = [\"*\"]\nsolver = \"bfd\"\n".into(),
            "unknown variant `bfd`, expected `dormand-prince` or `bdf`",
        ),
    ] {
        let spec = write_study(&w.0, &format!("{base}{extra}"));
        let (code, _, stderr) = cablesim(&["sweep", path(&spec), "--out", "out"], &w.0);
        assert_eq!(code, 1, "{extra}");
        assert!(
            stderr.contains(path(&spec)) && stderr.contains(expected),
            "{extra}\nexpected {expected}\ngot {stderr}"
        );
        assert!(!w.0.join("out").exists(), "nothing run, nothing written");
    }
    // stop shorter than a window's start is the same mistake, said so.
    let spec = write_study(&w.0, &format!("system = \"coupled\"\nstop = 1.0\nstep = 0.01\n{metric}after = 2.0\n"));
    let (_, _, stderr) = cablesim(&["sweep", path(&spec), "--dry-run"], &w.0);
    assert!(stderr.contains("the window is outside the run"), "{stderr}");
}

#[test]
fn the_system_is_found_beside_the_spec_and_runs_that_fail_make_the_exit_status_non_zero() {
    let w = scratch("study-fail");
    write_study(&w.0, "");
    let studies = w.0.join("studies");
    std::fs::create_dir_all(&studies).unwrap();
    let spec = studies.join("failing.toml");
    let text = "system = \"../coupled\"\nstop = 1.0\nstep = 0.01\n[[parameter]]\nname = \"b.m\"\nvalues = [1.0, -1.0, 2.0]\n[[metric]]\nname = \"b_max\"\nvariables = [\"b.x\"]\nreduce = \"max_abs\"\n";
    std::fs::write(&spec, text).unwrap();
    // Run from another folder: the system is resolved from the spec's.
    let elsewhere = w.0.join("elsewhere");
    std::fs::create_dir_all(&elsewhere).unwrap();
    let (code, stdout, stderr) = cablesim(&["sweep", path(&spec), "--out", "out"], &elsewhere);
    assert_eq!(code, 1, "{stdout}{stderr}");
    assert!(stdout.contains("3 runs in ") && stdout.contains(": 2 ok, 1 failed;"), "{stdout}");
    assert!(stderr.contains("1 of 3 runs failed or were discarded (the first, run 1: "), "{stderr}");
    assert!(stderr.contains("parameter m must be finite and > 0, got -1"), "the FMU's own reason: {stderr}");
    let (header, table) = rows(&elsewhere.join("out/runs.csv"));
    assert_eq!(cell(&header, &table[1], "status"), "failed");
    assert_eq!(cell(&header, &table[1], "b_max"), "", "a failed run measured nothing");
    assert!(cell(&header, &table[1], "reason").contains("fmi2ExitInitializationMode returned Error"), "{:?}", table[1]);
    let (code, _, stderr) = cablesim(&["sweep", path(&spec), "--out", "out", "--allow-failures"], &elsewhere);
    assert_eq!(code, 0, "{stderr}");
    // --resolved: what a cluster's workers get, the system's path absolute.
    let (code, stdout, _) = cablesim(&["sweep", path(&spec), "--resolved"], &elsewhere);
    assert_eq!(code, 0);
    let resolved: toml::Value = toml::from_str(&stdout).unwrap();
    let system = Path::new(resolved["system"].as_str().unwrap());
    assert!(system.is_absolute() && system.join("SystemStructure.ssd").exists(), "{stdout}");
}

/// An `--out` folder: the same study run again replaces its own results and plots (a plot the new run does not
/// draw is gone, not left beside the new runs.csv); another study's are refused, named, unless --force; a file
/// in the folder's place is refused as such (it was "File exists (os error 17)").
#[test]
fn an_out_folder_holds_one_studys_results() {
    let w = scratch("study-out");
    let line = "[[parameter]]\nname = \"b.k\"\nvalues = [1.0, 4.0]\n[[plot]]\nkind = \"line\"\nmetric = \"b_max\"\n";
    let spec = write_study(&w.0, &format!("{PLOTTED}{line}"));
    let (code, _, stderr) = cablesim(&["sweep", path(&spec), "--out", "out"], &w.0);
    assert_eq!(code, 0, "{stderr}");
    let listed = |dir: &Path| {
        let mut names: Vec<String> =
            std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
        names.sort();
        names
    };
    let first = listed(&w.0.join("out"));
    assert!(first.iter().any(|n| n.ends_with(".png")), "{first:?}");
    std::fs::write(w.0.join("out/mine.txt"), "the user's own").unwrap();
    let (code, _, stderr) = cablesim(&["sweep", path(&spec), "--out", "out", "--no-plots"], &w.0);
    assert_eq!(code, 0, "the same study again: {stderr}");
    assert_eq!(listed(&w.0.join("out")), ["mine.txt", "runs.csv", "summary.json"], "its plots replaced, nothing else");
    let other = w.0.join("other.toml");
    std::fs::copy(&spec, &other).unwrap();
    let (code, _, stderr) = cablesim(&["sweep", path(&other), "--out", "out"], &w.0);
    assert_eq!(code, 1);
    assert!(
        stderr.contains("--out out: holds the results of the study ")
            && stderr.contains("study.toml: give another folder, or --force"),
        "{stderr}"
    );
    let (code, _, stderr) = cablesim(&["sweep", path(&other), "--out", "out", "--force"], &w.0);
    assert_eq!(code, 0, "{stderr}");
    std::fs::write(w.0.join("afile"), "").unwrap();
    let (code, _, stderr) = cablesim(&["sweep", path(&spec), "--out", "afile"], &w.0);
    assert_eq!(code, 1);
    assert!(stderr.contains("--out afile: is a file, not a folder"), "{stderr}");
}

#[test]
fn a_seed_gives_the_same_draws_whatever_the_threads_and_the_chunks() {
    let w = scratch("study-seed");
    let text = "system = \"coupled\"\nstop = 1.0\nstep = 0.01\nseed = 7\nsamples = 5\n[[variant]]\nname = \"one\"\n[[variant]]\nname = \"two\"\nfixed = { \"a.x0\" = 0.5 }\n[[parameter]]\nname = \"b.k\"\ndistribution = \"lognormal\"\nmu = 1.0\nsigma = 0.5\nlow = 1.0\nhigh = 10.0\n[[parameter]]\nname = \"b.c\"\nvalues = [0.1, 1.0]\n[[metric]]\nname = \"b_max\"\nvariables = [\"b.x\"]\nreduce = \"max_abs\"\n[[plot]]\nkind = \"histogram\"\nmetric = \"b_max\"\n";
    let spec = write_study(&w.0, text);
    let mut outputs = vec![];
    for threads in ["1", "2"] {
        let out = w.0.join(format!("t{threads}"));
        let (code, stdout, stderr) = cablesim(&["sweep", path(&spec), "--out", path(&out), "--threads", threads], &w.0);
        assert_eq!(code, 0, "{stderr}");
        assert!(stdout.contains("20 runs"), "{stdout}");
        outputs.push(std::fs::read_to_string(out.join("runs.csv")).unwrap());
    }
    assert_eq!(outputs[0], outputs[1]);
    let (header, table) = rows(&w.0.join("t1/runs.csv"));
    for k in 0..10 {
        assert_eq!(
            cell(&header, &table[k], "b.k"),
            cell(&header, &table[k + 10], "b.k"),
            "the variants see the same draws"
        );
        let v: f64 = cell(&header, &table[k], "b.k").parse().unwrap();
        assert!((1.0..=10.0).contains(&v));
    }
    let mut chunks = String::new();
    for (k, range) in ["0..7", "7..20"].iter().enumerate() {
        let out = w.0.join(format!("chunk{k}"));
        let (code, _, stderr) =
            cablesim(&["sweep", path(&spec), "--out", path(&out), "--runs", range, "--no-plots"], &w.0);
        assert_eq!(code, 0, "{stderr}");
        let text = std::fs::read_to_string(out.join("runs.csv")).unwrap();
        chunks += if k == 0 { &text } else { text.split_once('\n').unwrap().1 };
    }
    assert_eq!(chunks, outputs[0]);
    assert!(w.0.join("t1/histogram_b_max.png").exists());
}

/// The plots of `text` (a study of the coupled system), run through the library: their words.
fn plotted(dir: &Path, text: &str) -> Vec<cablesim::study::plots::Plotted> {
    let spec = write_study(dir, text);
    let plan = cablesim::study::Plan::from_file(&spec, None).unwrap();
    let rows = plan.execute(0..plan.runs(), 1, &|_| {}).unwrap();
    let plots = cablesim::study::plots::write_plots(dir, &plan, &rows, false).unwrap();
    for p in &plots {
        assert!(std::fs::metadata(&p.path).unwrap().len() > 10_000, "{}", p.path.display());
    }
    plots
}

const PLOTTED: &str = r#"
system = "coupled"
stop = 6.0
step = 0.01
stop_when = "b_past"

[fixed]
"b.x0" = 0.0

[[metric]]
name = "b_max"
variables = ["b.x"]
reduce = "max_abs"
after = 2.0

[[metric]]
name = "b_past"
variables = ["b.x"]
reduce = "first_time_past"
bound = 0.3

[[pass]]
metric = "b_max"
max = 0.1
"#;

#[test]
fn the_plots_say_what_they_show_with_units_round_ticks_a_colour_bar_and_the_bounds() {
    let w = scratch("plots");
    let grid = "[[parameter]]\nname = \"b.k\"\nstart = 1.0\nstop = 1000.0\ncount = 16\nlog = true\n[[parameter]]\nname = \"b.c\"\nvalues = [0.1, 1.0]\n";
    let heatmap = format!("{PLOTTED}{grid}[[plot]]\nkind = \"heatmap\"\nmetric = \"b_max\"\nlog = true\n");
    let h = &plotted(&w.0, &heatmap)[0].text;
    assert_eq!((h.x_axis.as_str(), h.y_axis.as_str()), ("b.k [N/m]", "b.c [N.s/m]"), "units on the axes");
    // 16 log-spaced values: decade ticks, not powers of e; two values: those values.
    assert_eq!(h.x_ticks, ["1", "10", "100", "1000"]);
    assert_eq!(h.y_ticks, ["0.1", "1"]);
    let (bar, bar_ticks) = h.colour_bar.as_ref().expect("a colour bar");
    assert_eq!(bar, "b_max [m]");
    assert!(bar_ticks.len() >= 2 && bar_ticks.iter().all(|t| t.parse::<f64>().is_ok()), "{bar_ticks:?}");
    assert!(h.legend[0].contains("white dot: the run passes"), "{:?}", h.legend);

    // (Top-level keys come before the spec's first table.)
    let random = format!("seed = 1\nsamples = 12\n{PLOTTED}[[parameter]]\nname = \"b.k\"\ndistribution = \"uniform\"\nlow = 2.0\nhigh = 40.0\n[[plot]]\nkind = \"histogram\"\nmetric = \"b_max\"\n");
    let plan_rows = {
        let spec = write_study(&w.0, &random);
        let plan = cablesim::study::Plan::from_file(&spec, None).unwrap();
        plan.execute(0..plan.runs(), 1, &|_| {}).unwrap()
    };
    let measured = plan_rows.iter().filter(|r| r.metric(0).is_some()).count();
    let h = &plotted(&w.0, &random)[0].text;
    assert_eq!(h.x_axis, "b_max [m]");
    assert_eq!(h.y_axis, "runs");
    // The title counts the runs the histogram shows, and says how many it leaves out.
    assert!(
        h.title.ends_with(&format!(
            ": {measured} runs{}",
            if measured < 12 {
                format!(" ({} that did not measure it left out)", 12 - measured)
            } else {
                String::new()
            }
        )),
        "{} ({measured} measured)",
        h.title
    );
    assert_eq!(h.legend, [format!("nominal ({measured} runs)"), "pass: <= 0.1 m".to_string()], "the bound is drawn");

    let line = format!("{PLOTTED}[[parameter]]\nname = \"b.k\"\nvalues = [1.0, 4.0, 16.0, 64.0]\nlog = true\n[[plot]]\nkind = \"line\"\nmetric = \"b_max\"\n");
    let l = &plotted(&w.0, &line)[0].text;
    assert_eq!((l.x_axis.as_str(), l.y_axis.as_str()), ("b.k [N/m]", "b_max [m]"));
    assert_eq!(l.legend, ["nominal", "pass: <= 0.1 m"]);
    assert_eq!(l.x_ticks, ["1", "4", "16", "64"], "every grid value labelled, the ends too");
}

#[test]
fn a_study_runs_its_components_as_model_exchange_when_its_spec_says_so() {
    // The same study, its two oscillators integrated by cablesim as one ODE: each run's b_final (b.x where the
    // run ended: at 6 s, or where |b.x| first passed 0.3) is the
    // co-simulated run's to within the sampled loop's first-order error (a.x is held over 10 ms steps there);
    // with the spec's `solver = "bdf"` the same as with the explicit solver, to the tolerance's order.
    let w = scratch("study-me");
    let text = |extra: &str| format!("{extra}{STUDY}");
    let mut finals = vec![];
    for (extra, out) in [
        ("", "cs"),
        ("model_exchange = [\"a\", \"b\"]\ntolerance = 1e-10\n", "me"),
        ("model_exchange = [\"a\", \"b\"]\ntolerance = 1e-10\nsolver = \"bdf\"\n", "bdf"),
    ] {
        let spec = write_study(&w.0, &text(extra));
        let (code, _, stderr) = cablesim(&["sweep", path(&spec), "--out", out, "--no-plots"], &w.0);
        assert_eq!(code, 0, "{stderr}");
        let (header, rows) = rows(&w.0.join(out).join("runs.csv"));
        finals.push(rows.iter().map(|r| cell(&header, r, "b_final").parse::<f64>().unwrap()).collect::<Vec<f64>>());
    }
    assert_eq!(finals[0].len(), finals[1].len());
    for (cs, me) in finals[0].iter().zip(&finals[1]) {
        assert!(cs != me && (cs - me).abs() < 0.02 * cs.abs().max(0.01), "CS {cs} vs ME {me}");
    }
    assert_eq!(finals[1].len(), finals[2].len());
    for (me, bdf) in finals[1].iter().zip(&finals[2]) {
        assert!((me - bdf).abs() < 1e-7 * me.abs().max(0.01), "Dormand-Prince {me} vs BDF {bdf}");
    }
    let resolved = cablesim(&["sweep", path(&w.0.join("study.toml")), "--resolved"], &w.0).1;
    assert!(
        resolved.contains("model_exchange = [\"a\", \"b\"]")
            && resolved.contains("tolerance = 0.0000000001")
            && resolved.contains("solver = \"bdf\""),
        "{resolved}"
    );
}

/// A study's system may be one FMU, or components and connections written in the spec: the latter is the SSP's
/// system (a.x into b.F), and its runs measure what the SSP's do, to the last digit; a spec that gives both forms,
/// or a connection that names no component, is refused naming the field.
#[test]
fn a_study_runs_one_fmu_or_a_system_written_in_its_spec() {
    let w = scratch("study-any");
    write_study(&w.0, "");
    common::example_archive("MassSpring", &w.0, "ms.fmu");
    let body = "stop = 2.0\nstep = 0.01\n[[parameter]]\nname = \"b.k\"\nvalues = [1.0, 4.0]\n[[metric]]\nname = \"b_final\"\nvariables = [\"b.x\"]\nreduce = \"final\"\n";
    // A `system = ` key goes first, [[component]] tables after the body's (TOML's keys precede its tables).
    let spec = |system: &str| match system.starts_with("system") {
        true => format!("{system}\n{body}"),
        false => format!("{body}\n{system}"),
    };
    let run = |name: &str, system: &str| {
        std::fs::write(w.0.join(format!("{name}.toml")), spec(system)).unwrap();
        let (code, stdout, stderr) = cablesim(&["sweep", &format!("{name}.toml"), "--out", name], &w.0);
        assert_eq!(code, 0, "{name}: {stdout}{stderr}");
        let (header, table) = rows(&w.0.join(name).join("runs.csv"));
        table.iter().map(|r| cell(&header, r, "b_final").to_owned()).collect::<Vec<_>>()
    };
    let ssp = run("ssp", "system = \"coupled\"");
    let written = run(
        "written",
        "[[component]]\nname = \"a\"\nfmu = \"coupled/resources/MassSpring.fmu\"\n[[component]]\nname = \"b\"\nfmu = \"coupled/resources/MassSpring.fmu\"\n[[connection]]\nfrom = \"a.x\"\nto = \"b.F\"\n",
    );
    assert_eq!(written, ssp, "the same system, however written");
    assert_ne!(ssp[0], ssp[1]);
    // One FMU, named after its file: the run of `cablesim run` with the same values.
    let one = body.replace("b.k", "ms.k").replace("b.x", "ms.x");
    std::fs::write(w.0.join("one.toml"), format!("system = \"ms.fmu\"\n{one}")).unwrap();
    let (code, stdout, stderr) = cablesim(&["sweep", "one.toml", "--out", "one"], &w.0);
    assert_eq!(code, 0, "{stdout}{stderr}");
    let (header, table) = rows(&w.0.join("one/runs.csv"));
    let args = ["run", "ms.fmu", "--stop", "2", "--step", "0.01", "--set", "k=4", "--outputs", "x", "--csv", "ms.csv"];
    assert_eq!(cablesim(&args, &w.0).0, 0);
    let last = std::fs::read_to_string(w.0.join("ms.csv")).unwrap().lines().last().unwrap().to_owned();
    assert_eq!(format!("2.0,{}", cell(&header, &table[1], "b_final")), last, "b_final of k = 4");
    for (name, text, expected) in [
        ("both", "system = \"coupled\"\n\n[[component]]\nname = \"a\"\nfmu = \"ms.fmu\"\n", "component: and system are both given"),
        ("nowhere", "[[component]]\nname = \"a\"\nfmu = \"ms.fmu\"\n[[component]]\nname = \"b\"\nfmu = \"ms.fmu\"\n[[connection]]\nfrom = \"a.x\"\nto = \"c.F\"\n", "connection[0].to: \"c.F\" names no component (did you mean a, b?): write component.variable"),
        ("backwards", "[[component]]\nname = \"a\"\nfmu = \"ms.fmu\"\n[[component]]\nname = \"b\"\nfmu = \"ms.fmu\"\n[[connection]]\nfrom = \"a.F\"\nto = \"b.F\"\n", "connection[0] (a.F -> b.F): a.F is not an output (causality input)"),
        ("fmu-connection", "system = \"ms.fmu\"\n[[connection]]\nfrom = \"ms.x\"\nto = \"ms.F\"\n", "connection: is given, but the system is one FMU"),
    ] {
        std::fs::write(w.0.join(format!("{name}.toml")), format!("stop = 1.0\nstep = 0.1\n{text}")).unwrap();
        let (code, _, stderr) = cablesim(&["sweep", &format!("{name}.toml"), "--out", name], &w.0);
        assert_eq!(code, 1, "{name}");
        assert!(stderr.contains(expected), "{name}: {stderr}");
    }
}

/// Over grid points with random draws at each, a heatmap colours each cell by the median of its draws and writes
/// how many pass, and a line shows the median with a 10-90 % band (both were refused); an interrupted study's
/// plots say so in their titles, with how many of its runs they show.
#[test]
fn plots_over_grids_with_draws_show_medians_and_an_interrupted_studys_say_so() {
    let w = scratch("plots-draws");
    let draws = "[[parameter]]\nname = \"b.m\"\ndistribution = \"uniform\"\nlow = 0.5\nhigh = 2.0\n";
    let two =
        "[[parameter]]\nname = \"b.k\"\nvalues = [1.0, 4.0]\n[[parameter]]\nname = \"b.c\"\nvalues = [0.1, 1.0]\n";
    let heatmap =
        format!("seed = 3\nsamples = 5\n{PLOTTED}{two}{draws}[[plot]]\nkind = \"heatmap\"\nmetric = \"b_max\"\n");
    let h = &plotted(&w.0, &heatmap)[0].text;
    assert_eq!(h.colour_bar.as_ref().unwrap().0, "median b_max [m]");
    assert!(h.legend[0].starts_with("cells: the median of 5 draws, k/5 of them pass"), "{:?}", h.legend);
    let one = "[[parameter]]\nname = \"b.k\"\nvalues = [1.0, 4.0, 16.0]\n";
    let line = format!("seed = 3\nsamples = 5\n{PLOTTED}{one}{draws}[[plot]]\nkind = \"line\"\nmetric = \"b_max\"\n");
    let l = &plotted(&w.0, &line)[0].text;
    assert_eq!(l.legend, ["nominal: median of 5 draws, 10-90 % band", "pass: <= 0.1 m"]);

    let spec = write_study(&w.0, &line);
    let plan = cablesim::study::Plan::from_file(&spec, None).unwrap();
    let rows = plan.execute(0..4, 1, &|_| {}).unwrap();
    let cut = cablesim::study::plots::write_plots(&w.0, &plan, &rows, true).unwrap();
    assert!(cut[0].text.title.ends_with(" (interrupted: 4 of 15 runs)"), "{}", cut[0].text.title);
    let whole = cablesim::study::plots::write_plots(&w.0, &plan, &rows, false).unwrap();
    assert!(!whole[0].text.title.contains("interrupted"), "{}", whole[0].text.title);

    // A metric that spans more than 100x over the grid (b's stiffness 1 to 10^4 N/m: its largest excursion from
    // about 0.5 m to under 1 mm) is coloured on a log scale, and the colour bar says so; the spec's own `log` is
    // not needed for it.
    let stiff = "[[parameter]]\nname = \"b.k\"\nvalues = [1.0, 100.0, 10000.0]\n[[parameter]]\nname = \"b.c\"\nvalues = [0.1, 1.0]\n";
    let wide = format!("{PLOTTED}{stiff}[[plot]]\nkind = \"heatmap\"\nmetric = \"b_max\"\n");
    let h = &plotted(&w.0, &wide)[0].text;
    let (bar, ticks) = h.colour_bar.as_ref().unwrap();
    assert_eq!(bar, "b_max [m], log scale");
    assert!(ticks.iter().all(|t| t.contains('e')) && ticks.len() >= 2, "decades in one notation: {ticks:?}");
}

#[test]
fn a_pattern_varies_every_variable_it_matches_together() {
    let w = scratch("study-pattern");
    write_study(&w.0, "");
    // `b.?0` is b's x0 and v0: both take each value.
    let spec = "system = \"coupled\"\nstop = 1.0\nstep = 0.01\n[[parameter]]\nname = \"b.?0\"\nvalues = [0.5, 2.0]\n[[metric]]\nname = \"b_final\"\nvariables = [\"b.x\"]\nreduce = \"final\"\n";
    std::fs::write(w.0.join("pattern.toml"), spec).unwrap();
    let (code, stdout, stderr) = cablesim(&["sweep", "pattern.toml", "--out", "pattern"], &w.0);
    assert_eq!(code, 0, "{stdout}{stderr}");
    let (header, table) = rows(&w.0.join("pattern/runs.csv"));
    for (row, value) in table.iter().zip(["0.5", "2.0"]) {
        let (x0, v0) = (format!("b.x0={value}"), format!("b.v0={value}"));
        let args = [
            "run",
            "coupled",
            "--stop",
            "1",
            "--step",
            "0.01",
            "--set",
            &x0,
            "--set",
            &v0,
            "--outputs",
            "b.x",
            "--csv",
            "p.csv",
        ];
        let (code, _, stderr) = cablesim(&args, &w.0);
        assert_eq!(code, 0, "{stderr}");
        let last = std::fs::read_to_string(w.0.join("p.csv")).unwrap().lines().last().unwrap().to_owned();
        assert_eq!(format!("1.0,{}", cell(&header, row, "b_final")), last, "b.x0 = b.v0 = {value}");
    }
    // A pattern that matches nothing is refused by name.
    std::fs::write(w.0.join("none.toml"), spec.replace("b.?0", "b.*kk")).unwrap();
    let (code, _, stderr) = cablesim(&["sweep", "none.toml", "--out", "none"], &w.0);
    assert_ne!(code, 0);
    assert!(stderr.contains("parameter[0] (b.*kk)"), "{stderr}");
}
