//! Faults mid-run, as a user meets them: Ctrl-C (SIGINT) or SIGTERM during `cablesim run`, and a full disk
//! (a file-size limit, `ulimit -f`, with SIGXFSZ ignored, as ENOSPC is an error and not a signal) during
//! `cablesim run` and `cablesim sweep`. Each gives a clear error and leaves no CSV under the target name, no
//! partial file and no temporary folder. Needs `cargo xtask fmu` first.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

use cablesim::fmu::TempDir;

fn ssp() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../target/fmu/CableRobot.ssp")
}

fn empty(dir: &Path) -> bool {
    std::fs::read_dir(dir).unwrap().next().is_none()
}

unsafe extern "C" {
    #[link_name = "kill"]
    fn libc_kill(pid: i32, signal: i32) -> i32;
}

#[test]
fn a_signal_during_a_run_leaves_no_csv_no_partial_and_no_temporary_folder() {
    for signal in [2, 15] {
        let work = TempDir::new("signal-run").unwrap();
        let tmp = work.0.join("tmp");
        std::fs::create_dir_all(&tmp).unwrap();
        // 2000 s of the paper system: about 4 s, far longer than the wait.
        let child = Command::new(env!("CARGO_BIN_EXE_cablesim"))
            .args(["run", ssp().to_str().unwrap(), "--stop", "2000", "--csv", "r.csv"])
            .current_dir(&work.0)
            .env("TMPDIR", &tmp)
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        // Wait until rows are being written, so that the signal comes mid-run.
        let began = Instant::now();
        while !work.0.join("r.csv.partial").exists() && began.elapsed() < Duration::from_secs(30) {
            std::thread::sleep(Duration::from_millis(20));
        }
        std::thread::sleep(Duration::from_millis(300));
        unsafe { libc_kill(child.id() as i32, signal) };
        let out = child.wait_with_output().unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(130), "signal {signal}: {stderr}");
        assert!(stderr.contains("interrupted"), "{stderr}");
        assert!(
            !work.0.join("r.csv").exists()
                && !work.0.join("r.csv.partial").exists()
                && !work.0.join("r.incomplete.csv").exists()
        );
        assert!(empty(&tmp), "signal {signal}: the extracted FMUs are removed");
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
    let work = TempDir::new("disk-run").unwrap();
    // 200 s of every output is about 50 MB: it fills the 4 MiB allowed midway.
    let (ok, stderr) = limited(&work.0, 4096, &format!("run {} --stop 200 --csv r.csv", ssp().display()));
    assert!(!ok && stderr.contains("writing r.csv.partial: File too large"), "{stderr}");
    assert!(
        !work.0.join("r.csv").exists()
            && !work.0.join("r.csv.partial").exists()
            && !work.0.join("r.incomplete.csv").exists()
    );
    // Unpacking the FMUs into a full temporary folder: the same.
    let (ok, stderr) = limited(&work.0, 64, &format!("run {} --stop 1 --csv r.csv", ssp().display()));
    assert!(!ok && stderr.contains("File too large") && stderr.contains("writing"), "{stderr}");
    assert!(!work.0.join("r.csv").exists() && !work.0.join("r.csv.partial").exists());
}

#[test]
fn a_full_disk_at_the_end_of_a_sweep_is_a_clear_error_and_leaves_no_partial_file() {
    let work = TempDir::new("disk-sweep").unwrap();
    let spec = work.0.join("spec.toml");
    std::fs::write(&spec, format!("system = {:?}\nstop = 0.002\nsettle = 0.0\n[[parameter]]\nname = \"m\"\nstart = 2.0\nstop = 3.0\ncount = 20000\n", ssp().to_str().unwrap())).unwrap();
    // runs.csv for 20 000 short runs is about 5 MB; the FMUs (under 1 MB each) still unpack.
    let (ok, stderr) = limited(&work.0, 2048, &format!("sweep {} --out out --no-plots", spec.display()));
    assert!(!ok && stderr.contains("out/runs.csv: File too large"), "{stderr}");
    let names: Vec<String> = std::fs::read_dir(work.0.join("out"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert!(names.is_empty(), "nothing half-written in out/: {names:?}");
}
