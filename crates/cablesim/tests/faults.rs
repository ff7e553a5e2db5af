//! Faults mid-run, as a user meets them: Ctrl-C (SIGINT) or SIGTERM during `cablesim run` and `cablesim
//! sweep`, and a full disk (a file-size limit, `ulimit -f`, with SIGXFSZ ignored, as ENOSPC is an error and not
//! a signal) during a run, while unpacking and at the end of a sweep. Each gives a clear error and leaves no
//! file under the target name, no partial file and no temporary folder. On the example models.

mod common;

use std::path::Path;
use std::process::Command;
use std::time::{Duration, Instant};

use common::{coupled_ssp, example_archive, scratch, zip_folder};

fn empty(dir: &Path) -> bool {
    std::fs::read_dir(dir).unwrap().next().is_none()
}

unsafe extern "C" {
    #[link_name = "kill"]
    fn libc_kill(pid: i32, signal: i32) -> i32;
}

/// Waits until the run in `work` writes `r.csv.partial` (at most 30 s), and a little more, so that a signal
/// comes mid-run.
fn wait_for_rows(work: &Path) {
    let began = Instant::now();
    while !work.join("r.csv.partial").exists() && began.elapsed() < Duration::from_secs(30) {
        std::thread::sleep(Duration::from_millis(20));
    }
    std::thread::sleep(Duration::from_millis(300));
}

#[test]
fn a_signal_during_a_run_leaves_no_csv_no_partial_and_no_temporary_folder() {
    for signal in [2, 15] {
        let work = scratch("signal-run");
        let fmu = example_archive("MassSpring", &work.0, "spring.fmu");
        let tmp = work.0.join("tmp");
        std::fs::create_dir_all(&tmp).unwrap();
        // 10^7 steps: several seconds, far longer than the wait.
        let child = Command::new(env!("CARGO_BIN_EXE_cablesim"))
            .args([
                "run",
                fmu.to_str().unwrap(),
                "--stop",
                "10000",
                "--step",
                "1e-3",
                "--output-interval",
                "1000",
                "--csv",
                "r.csv",
            ])
            .current_dir(&work.0)
            .env("TMPDIR", &tmp)
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        // Wait until rows are being written, so that the signal comes mid-run.
        wait_for_rows(&work.0);
        unsafe { libc_kill(child.id() as i32, signal) };
        let out = child.wait_with_output().unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(130), "signal {signal}: {stderr}");
        assert!(stderr.contains("interrupted"), "{stderr}");
        for name in ["r.csv", "r.csv.partial", "r.incomplete.csv"] {
            assert!(!work.0.join(name).exists(), "{name}");
        }
        assert!(empty(&tmp), "signal {signal}: the extracted FMU is removed");
    }
}

/// `cablesim ARGS` in `work` under a file-size limit of `kib` KiB, SIGXFSZ ignored; (success, stderr).
fn limited(work: &Path, kib: u64, args: &str) -> (bool, String) {
    let tmp = work.join("tmp");
    std::fs::create_dir_all(&tmp).unwrap();
    let command = format!("trap '' XFSZ; ulimit -f {kib}; exec '{}' {args}", env!("CARGO_BIN_EXE_cablesim"));
    let out = Command::new("bash").args(["-c", &command]).current_dir(work).env("TMPDIR", &tmp).output().unwrap();
    assert!(empty(&tmp), "nothing left in the temporary folder");
    (out.status.success(), String::from_utf8_lossy(&out.stderr).into_owned())
}

#[test]
fn a_full_disk_during_a_run_is_a_clear_error_and_leaves_nothing_half_written() {
    let work = scratch("disk-run");
    let ssp = zip_folder(&coupled_ssp(&work.0), &work.0.join("coupled.ssp"));
    // 2000 s at 1 ms of every output is about 200 MB: it fills the 4 MiB allowed early.
    let (ok, stderr) = limited(&work.0, 4096, &format!("run {} --stop 2000 --step 1e-3 --csv r.csv", ssp.display()));
    assert!(!ok && stderr.contains("r.csv.partial: File too large"), "{stderr}");
    for name in ["r.csv", "r.csv.partial", "r.incomplete.csv"] {
        assert!(!work.0.join(name).exists(), "{name}");
    }
    // Unpacking the FMUs into a full temporary folder, or into the unpack cache on a full disk: the same, and
    // the cache keeps no partial entry (its fill folder goes).
    let cache = work.0.join("fresh-cache");
    for setting in ["off", cache.to_str().unwrap()] {
        let (ok, stderr) =
            limited(&work.0, 64, &format!("--cache {setting} run {} --stop 1 --csv r.csv", ssp.display()));
        assert!(!ok && stderr.contains("File too large"), "{setting}: {stderr}");
        assert!(!work.0.join("r.csv").exists() && !work.0.join("r.csv.partial").exists());
    }
    let left: Vec<_> = std::fs::read_dir(&cache)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| !n.ends_with(".lock"))
        .collect();
    assert!(left.is_empty(), "the cache holds only lock files after failed fills: {left:?}");
}

const SHORT_RUNS: &str = "system = \"coupled.ssp\"\nstop = 0.02\nstep = 0.01\n[[parameter]]\nname = \"b.m\"\nstart = 2.0\nstop = 3.0\ncount = 60000\n[[metric]]\nname = \"b_max\"\nvariables = [\"b.x\"]\nreduce = \"max_abs\"\n";

#[test]
fn a_full_disk_at_the_end_of_a_sweep_is_a_clear_error_and_leaves_no_partial_file() {
    let work = scratch("disk-sweep");
    zip_folder(&coupled_ssp(&work.0), &work.0.join("coupled.ssp"));
    let spec = work.0.join("spec.toml");
    std::fs::write(&spec, SHORT_RUNS).unwrap();
    // runs.csv for 60 000 short runs is about 3 MB; the FMU (600 KB) still unpacks within the 1 MiB allowed.
    let (ok, stderr) = limited(&work.0, 1024, &format!("sweep {} --out out --no-plots", spec.display()));
    assert!(!ok && stderr.contains("out/runs.csv: File too large"), "{stderr}");
    let names: Vec<String> = std::fs::read_dir(work.0.join("out"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert!(names.is_empty(), "nothing half-written in out/: {names:?}");
}

fn interrupted_sweep_keeps_its_rows(signal: i32) {
    let dir = scratch("sweep-int");
    zip_folder(&coupled_ssp(&dir.0), &dir.0.join("coupled.ssp"));
    let spec = dir.0.join("spec.toml");
    // 2000 runs of 10^5 steps each, tens of ms apiece on one thread: a minute or more in all, far longer than
    // the wait, and steady enough that some have finished by then.
    std::fs::write(
        &spec,
        SHORT_RUNS.replace("stop = 0.02\nstep = 0.01", "stop = 100.0\nstep = 0.001").replace("60000", "2000"),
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
    std::thread::sleep(Duration::from_millis(1500));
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
    assert!(empty(&tmp), "the extracted FMUs are removed");
    let names: Vec<String> =
        std::fs::read_dir(&out).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    assert!(names.iter().all(|n| !n.contains("partial")), "{names:?}");
}

#[test]
fn ctrl_c_and_sigterm_leave_the_finished_runs_of_a_sweep_in_a_complete_file() {
    interrupted_sweep_keeps_its_rows(2);
    interrupted_sweep_keeps_its_rows(15);
}

/// An FMU that does not return from its step (Robertson's kinetics asked for one step of 10^7 s at its fixed
/// internal step of 1 ms) never reaches the run's check: the first SIGTERM leaves it running, the second ends
/// the process at once with exit status 130 and removes the partial CSV (a SIGKILL was needed, and the partial
/// file stayed behind).
#[test]
fn a_second_signal_stops_a_component_that_does_not_return_from_its_step() {
    let work = scratch("signal-twice");
    let fmu = common::example_fmu("Robertson");
    let mut child = Command::new(env!("CARGO_BIN_EXE_cablesim"))
        .args(["run", fmu.to_str().unwrap(), "--stop", "1e7", "--step", "1e7", "--csv", "r.csv"])
        .current_dir(&work.0)
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    wait_for_rows(&work.0);
    unsafe { libc_kill(child.id() as i32, 15) };
    std::thread::sleep(Duration::from_millis(700));
    assert!(child.try_wait().unwrap().is_none(), "still inside its step after the first signal");
    unsafe { libc_kill(child.id() as i32, 15) };
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(130), "{stderr}");
    assert!(stderr.contains("a second signal: stopping at once"), "{stderr}");
    for name in ["r.csv", "r.csv.partial"] {
        assert!(!work.0.join(name).exists(), "{name}");
    }
}
