//! `cablesim sweep` on the CableRobot system: reproducible for a seed whatever the thread count or the split
//! into chunks, a failing run is a row, a bad spec is refused before any run with the field named, and Ctrl-C
//! leaves the finished runs in a complete file. Needs `cargo xtask fmu` first (the test command runs it).

use std::path::{Path, PathBuf};
use std::process::Command;

use cablesim::fmu::TempDir;

fn ssp() -> PathBuf {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../target/fmu/CableRobot.ssp");
    assert!(path.exists(), "{} is missing: run `cargo xtask fmu` first", path.display());
    path
}

/// Writes `toml` (with the system filled in) and runs `cablesim sweep` on it with `args`.
fn sweep(dir: &Path, toml: &str, args: &[&str]) -> (bool, String, String) {
    let spec = dir.join("spec.toml");
    std::fs::write(&spec, format!("system = {:?}\n{toml}", ssp().to_str().unwrap())).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_cablesim"))
        .arg("sweep")
        .arg(&spec)
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap();
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

const MONTE_CARLO: &str = r#"
stop = 2.0
settle = 1.0
seed = 11
samples = 6

[[variant]]
name = "composite"
fixed = { "controller.corrective" = true }

[[variant]]
name = "rigid"
fixed = { "controller.corrective" = false }

[[parameter]]
name = "m"
relative = true
distribution = "uniform"
low = 0.8
high = 1.2

[[parameter]]
name = "K"
distribution = "lognormal"
mu = 6.9
sigma = 0.3
low = 500.0
high = 2000.0
"#;

#[test]
fn a_seed_gives_bit_identical_runs_with_one_and_two_threads_and_in_chunks() {
    let dir = TempDir::new("sweep-seed").unwrap();
    let mut outputs = vec![];
    for threads in ["1", "2"] {
        let out = dir.0.join(format!("t{threads}"));
        let (ok, stdout, stderr) = sweep(&dir.0, MONTE_CARLO, &["--out", out.to_str().unwrap(), "--threads", threads]);
        assert!(ok, "{stderr}");
        assert!(stdout.contains("12 runs"), "{stdout}");
        outputs.push(std::fs::read_to_string(out.join("runs.csv")).unwrap());
    }
    assert_eq!(outputs[0], outputs[1]);
    let rows: Vec<&str> = outputs[0].lines().collect();
    assert_eq!(rows.len(), 13);
    // The composite and the rigid law see the same plants: the same draws, in the same order.
    for k in 1..=6 {
        let (a, b): (Vec<&str>, Vec<&str>) = (rows[k].split(',').collect(), rows[k + 6].split(',').collect());
        assert_eq!((a[1], b[1]), ("\"composite\"", "\"rigid\""));
        assert_eq!(a[2..4], b[2..4], "run {k}: the same m and K for both laws");
        let m: f64 = a[2].parse().unwrap();
        let k_value: f64 = a[3].parse().unwrap();
        assert!((2.0..=3.0).contains(&m) && (500.0..=2000.0).contains(&k_value), "{}", rows[k]);
    }
    // Chunks (as a distributed sweep runs them) give the same rows.
    let mut chunks = String::new();
    for (k, range) in ["0..5", "5..12"].iter().enumerate() {
        let out = dir.0.join(format!("chunk{k}"));
        let (ok, _, stderr) =
            sweep(&dir.0, MONTE_CARLO, &["--out", out.to_str().unwrap(), "--runs", range, "--no-plots"]);
        assert!(ok, "{stderr}");
        let text = std::fs::read_to_string(out.join("runs.csv")).unwrap();
        chunks += if k == 0 { &text } else { text.split_once('\n').unwrap().1 };
    }
    assert_eq!(chunks, outputs[0]);
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.0.join("t1/summary.json")).unwrap()).unwrap();
    assert_eq!(summary["variants"]["rigid"]["runs"], 6);
    assert!(dir.0.join("t1/histogram_max_e_y.png").exists());
}

#[test]
fn a_failing_run_is_a_row_with_its_reason() {
    let dir = TempDir::new("sweep-fail").unwrap();
    let toml = "stop = 0.5\n[[parameter]]\nname = \"K\"\nvalues = [1000.0, -5.0, 2000.0]\n";
    let out = dir.0.join("out");
    let (ok, _, stderr) = sweep(&dir.0, toml, &["--out", out.to_str().unwrap()]);
    assert!(ok, "{stderr}");
    let text = std::fs::read_to_string(out.join("runs.csv")).unwrap();
    let rows: Vec<&str> = text.lines().skip(1).collect();
    assert_eq!(rows.len(), 3);
    assert!(rows[0].ends_with(",\"ok\"") && rows[2].ends_with(",\"ok\""), "{text}");
    assert!(rows[1].contains("\"error:") && rows[1].contains("stiffness"), "{}", rows[1]);
}

#[test]
fn a_bad_spec_is_refused_before_any_run_with_the_field_named() {
    let dir = TempDir::new("sweep-bad").unwrap();
    let out = dir.0.join("out");
    for (toml, expected) in [
        ("[[parameter]]\nname = \"Kx\"\nvalues = [1.0]\n", "parameter[0] (Kx): plant has no variable Kx"),
        ("[[parameter]]\nname = \"K\"\nstart = 1.0\nstop = 2.0\ncount = 0\n", "parameter[0] (K).count is 0: the range is empty"),
        // A grid is kept in memory: a count of 4 294 967 296 would ask for 32 GiB before any run.
        ("[[parameter]]\nname = \"K\"\nstart = 1.0\nstop = 2.0\ncount = 4294967296\n", "parameter[0] (K).count = 4294967296: a grid has at most 1000000 values"),
        ("samples = 18446744073709551615\n[[parameter]]\nname = \"K\"\nstart = 1.0\nstop = 2.0\ncount = 3\n[[parameter]]\nname = \"m\"\ndistribution = \"uniform\"\nlow = 2.0\nhigh = 3.0\n", "is more than 2^64 runs"),
        ("[[parameter]]\nname = \"K\"\nstart = 1.0\nstop = 2.0\ncount = -3\n", "count"),
        ("[[parameter]]\nname = \"K\"\nvalues = []\n", "parameter[0] (K).values is empty"),
        ("samples = 5\n[[parameter]]\nname = \"K\"\ndistribution = \"cauchy\"\nlow = 1.0\nhigh = 2.0\n", "parameter[0] (K).distribution = \"cauchy\": use uniform, normal or lognormal"),
        ("[[parameter]]\nname = \"K\"\ndistribution = \"uniform\"\nlow = 1.0\nhigh = 2.0\n", "samples is missing"),
        ("sampels = 5\n", "sampels"),
        ("[fixed]\n\"controller.corective\" = true\n", "controller has no variable corective"),
        ("[[parameter]]\nname = \"K\"\ndistribution = \"normal\"\nmean = 1000.0\nstd = -1.0\nsamples = 3\n", "std"),
        ("samples = 3\n[[parameter]]\nname = \"K\"\ndistribution = \"normal\"\nmean = 1000.0\nstd = 1.0\nlow = 2000.0\nhigh = 3000.0\n", "parameter[0] (K): the distribution falls within [low, high] = [2000, 3000] in 0 of 10000 draws"),
    ] {
        let (ok, stdout, stderr) = sweep(&dir.0, toml, &["--out", out.to_str().unwrap()]);
        assert!(!ok, "accepted:\n{toml}\n{stdout}");
        assert!(stderr.contains(expected), "for\n{toml}\nexpected {expected:?} in: {stderr}");
        assert!(!out.join("runs.csv").exists(), "no run started");
    }
}

#[test]
fn ctrl_c_and_sigterm_leave_the_finished_runs_in_a_complete_file() {
    // SIGINT, as Ctrl-C sends it, and SIGTERM, as a cluster's scheduler sends it.
    for signal in [2, 15] {
        interrupted_sweep_keeps_its_rows(signal);
    }
}

fn interrupted_sweep_keeps_its_rows(signal: i32) {
    let dir = TempDir::new("sweep-int").unwrap();
    let spec = dir.0.join("spec.toml");
    // 2000 runs of the 20 s composite loop take about 30 ms each on one thread: a minute in all, far longer than
    // the wait, and steady enough that some have finished by then.
    std::fs::write(
        &spec,
        format!(
            "system = {:?}\nstop = 20.0\n[[parameter]]\nname = \"m\"\nstart = 2.0\nstop = 3.0\ncount = 2000\n",
            ssp().to_str().unwrap()
        ),
    )
    .unwrap();
    let out = dir.0.join("out");
    let tmp = dir.0.join("tmp");
    std::fs::create_dir_all(&tmp).unwrap();
    let mut child = Command::new(env!("CARGO_BIN_EXE_cablesim"))
        .arg("sweep")
        .arg(&spec)
        .args(["--out", out.to_str().unwrap(), "--threads", "1", "--no-plots"])
        .env("TMPDIR", &tmp)
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_millis(1500));
    unsafe { libc_kill(child.id() as i32, signal) };
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(130));
    let text = std::fs::read_to_string(out.join("runs.csv")).unwrap();
    let rows: Vec<&str> = text.lines().collect();
    assert!(rows.len() > 1 && rows.len() < 2001, "{} rows", rows.len() - 1);
    let width = rows[0].split(',').count();
    assert!(rows.iter().all(|r| r.split(',').count() == width && r.ends_with('"')), "every row complete:\n{text}");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["interrupted"], true);
    assert_eq!(summary["runs_finished"].as_u64().unwrap() as usize, rows.len() - 1);
    assert!(std::fs::read_dir(&tmp).unwrap().next().is_none(), "the extracted FMUs are removed");
    let names: Vec<String> =
        std::fs::read_dir(&out).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    assert!(names.iter().all(|n| !n.contains("partial")), "{names:?}");
}

unsafe extern "C" {
    #[link_name = "kill"]
    fn libc_kill(pid: i32, signal: i32) -> i32;
}
