//! The unpack cache as users meet it: a second run reuses what the first unpacked, many processes filling one
//! cache at once agree, a changed archive gets a new entry, the size limit evicts what no process holds, and an
//! FMU that may be loaded only once per process is never shared. On the example models.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

use common::{cablesim, coupled_ssp, example_archive, example_fmu, scratch, zip_folder};

/// The cache's entries (folders), sorted; panics on a leftover fill folder.
fn entries(cache: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(cache)
        .map(|d| d.map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect())
        .unwrap_or_default();
    assert!(!names.iter().any(|n| n.starts_with(".fill-")), "a fill folder was left: {names:?}");
    names.retain(|n| !n.ends_with(".lock"));
    names.sort();
    names
}

fn run(cache: &Path, args: &[&str], cwd: &Path) -> String {
    let cache = cache.to_str().unwrap();
    let all: Vec<&str> = ["--cache", cache].iter().copied().chain(args.iter().copied()).collect();
    let (code, _, stderr) = cablesim(&all, cwd);
    assert_eq!(code, 0, "{stderr}");
    stderr
}

#[test]
fn a_second_run_reuses_the_unpacked_archives_and_gives_the_same_rows() {
    let work = scratch("cache-reuse");
    let ssp = zip_folder(&coupled_ssp(&work.0), &work.0.join("coupled.ssp"));
    let cache = work.0.join("cache");
    let ssp = ssp.to_str().unwrap();
    run(&cache, &["run", ssp, "--stop", "2", "--csv", "one.csv"], &work.0);
    // The SSP, and the FMU inside it (both components use one entry: same content).
    let filled = entries(&cache);
    assert_eq!(filled.len(), 2, "{filled:?}");
    let stamp = |e: &str| std::fs::metadata(cache.join(e)).unwrap().modified().unwrap();
    let before: Vec<_> = filled.iter().map(|e| stamp(e)).collect();
    run(&cache, &["run", ssp, "--stop", "2", "--csv", "two.csv"], &work.0);
    assert_eq!(entries(&cache), filled);
    assert_eq!(filled.iter().map(|e| stamp(e)).collect::<Vec<_>>(), before, "nothing was unpacked again");
    assert_eq!(std::fs::read(work.0.join("one.csv")).unwrap(), std::fs::read(work.0.join("two.csv")).unwrap());
}

#[test]
fn processes_filling_one_cache_at_once_agree_and_leave_whole_entries() {
    let work = scratch("cache-race");
    let ssp = zip_folder(&coupled_ssp(&work.0), &work.0.join("coupled.ssp"));
    // One run alone, for the entries it makes; then six at once on a fresh cache.
    let cache = work.0.join("cache");
    run(&cache, &["run", ssp.to_str().unwrap(), "--stop", "1", "--csv", "alone.csv"], &work.0);
    let spawned: Vec<_> = (0..6)
        .map(|k| {
            let fresh = work.0.join("fresh");
            Command::new(env!("CARGO_BIN_EXE_cablesim"))
                .args(["--cache", fresh.to_str().unwrap(), "run", ssp.to_str().unwrap(), "--stop", "1"])
                .args(["--csv", &format!("s{k}.csv")])
                .current_dir(&work.0)
                .stderr(std::process::Stdio::piped())
                .spawn()
                .unwrap()
        })
        .collect();
    for child in spawned {
        let out = child.wait_with_output().unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    }
    assert_eq!(entries(&work.0.join("fresh")), entries(&cache));
    assert_eq!(entries(&cache).len(), 2);
    let first = std::fs::read(work.0.join("alone.csv")).unwrap();
    for k in 0..6 {
        assert_eq!(std::fs::read(work.0.join(format!("s{k}.csv"))).unwrap(), first, "run {k}");
    }
}

/// The Passthrough FMU in `dir` as `name`, its description edited by `edit`.
fn edited_passthrough(dir: &Path, name: &str, edit: impl Fn(&str) -> String) -> PathBuf {
    let path = dir.join(name);
    let mut zip = zip::ZipWriter::new(std::fs::File::create(&path).unwrap());
    let root = example_fmu("Passthrough");
    let xml = edit(&std::fs::read_to_string(root.join("modelDescription.xml")).unwrap());
    zip.start_file("modelDescription.xml", zip::write::SimpleFileOptions::default()).unwrap();
    std::io::Write::write_all(&mut zip, xml.as_bytes()).unwrap();
    zip.start_file("binaries/linux64/Passthrough.so", zip::write::SimpleFileOptions::default()).unwrap();
    std::io::Write::write_all(&mut zip, &std::fs::read(root.join("binaries/linux64/Passthrough.so")).unwrap()).unwrap();
    zip.finish().unwrap();
    path
}

#[test]
fn a_changed_archive_at_the_same_path_gets_a_new_entry() {
    let work = scratch("cache-change");
    let cache = work.0.join("cache");
    let fmu = edited_passthrough(&work.0, "p.fmu", |x| x.to_owned());
    run(&cache, &["run", fmu.to_str().unwrap(), "--stop", "0.1", "--csv", "a.csv"], &work.0);
    let first = entries(&cache);
    assert_eq!(first.len(), 1);
    // The same FMU with another default stop time: another description, so another entry, and the run uses it.
    edited_passthrough(&work.0, "p.fmu", |x| {
        let at = x.find("stopTime=\"").unwrap() + "stopTime=\"".len();
        let end = at + x[at..].find('"').unwrap();
        format!("{}0.5{}", &x[..at], &x[end..])
    });
    run(&cache, &["run", fmu.to_str().unwrap(), "--csv", "b.csv"], &work.0);
    let second = entries(&cache);
    assert_eq!(second.len(), 2, "{second:?}");
    let rows = std::fs::read_to_string(work.0.join("b.csv")).unwrap();
    let last = rows.lines().last().unwrap().split(',').next().unwrap().to_owned();
    assert_eq!(last, "0.5", "the edited description's stop time");
}

#[test]
fn the_size_limit_evicts_the_least_recently_used_entries_that_no_process_holds() {
    let work = scratch("cache-limit");
    let cache = work.0.join("cache");
    let a = example_archive("MassSpring", &work.0, "a.fmu");
    let b = example_archive("Passthrough", &work.0, "b.fmu");
    let limit = ["--cache-size", "1K"];
    run(&cache, &[&limit[..], &["run", a.to_str().unwrap(), "--stop", "0.1", "--csv", "a.csv"]].concat(), &work.0);
    // Over the limit, but the entry just filled stays.
    let after_a = entries(&cache);
    assert_eq!(after_a.len(), 1);
    run(&cache, &[&limit[..], &["run", b.to_str().unwrap(), "--stop", "0.1", "--csv", "b.csv"]].concat(), &work.0);
    let after_b = entries(&cache);
    assert_eq!(after_b.len(), 1, "a's entry is evicted once nothing holds it: {after_b:?}");
    assert_ne!(after_b, after_a);
    // Within a generous limit both stay.
    run(&cache, &["run", a.to_str().unwrap(), "--stop", "0.1", "--csv", "a.csv"], &work.0);
    assert_eq!(entries(&cache).len(), 2);
}

#[test]
fn an_fmu_that_may_be_loaded_once_per_process_gets_a_private_copy() {
    let work = scratch("cache-once");
    let cache = work.0.join("cache");
    let tmp = work.0.join("tmp");
    std::fs::create_dir_all(&tmp).unwrap();
    let fmu = edited_passthrough(&work.0, "once.fmu", |x| {
        x.replacen("<CoSimulation", "<CoSimulation canBeInstantiatedOnlyOncePerProcess=\"true\"", 1)
    });
    let out = Command::new(env!("CARGO_BIN_EXE_cablesim"))
        .args(["--cache", cache.to_str().unwrap(), "run", fmu.to_str().unwrap(), "--stop", "0.1", "--csv", "r.csv"])
        .current_dir(&work.0)
        .env("TMPDIR", &tmp)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(entries(&cache).is_empty(), "not cached: {:?}", entries(&cache));
    assert!(std::fs::read_dir(&tmp).unwrap().next().is_none(), "its temporary copy is removed");
}

#[test]
fn off_unpacks_to_a_temporary_folder_as_before() {
    let work = scratch("cache-off");
    let tmp = work.0.join("tmp");
    std::fs::create_dir_all(&tmp).unwrap();
    let fmu = example_archive("Passthrough", &work.0, "p.fmu");
    let out = Command::new(env!("CARGO_BIN_EXE_cablesim"))
        .args(["--cache", "off", "run", fmu.to_str().unwrap(), "--stop", "0.1", "--csv", "r.csv"])
        .current_dir(&work.0)
        .env("TMPDIR", &tmp)
        .env("CABLESIM_CACHE", work.0.join("unused"))
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(!work.0.join("unused").exists());
    assert!(std::fs::read_dir(&tmp).unwrap().next().is_none());
}
