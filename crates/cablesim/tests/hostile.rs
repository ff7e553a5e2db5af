//! Hostile archives, made here: a zip bomb by declared size, one whose header lies about its size, zip slip, an
//! absolute path, a symbolic link, a huge entry count, and a large resource in an FMU without a binary. Each is
//! refused with a message naming the entry and the limit, under a 4 MiB file-size limit (`ulimit -f`, so a
//! write past it would fail with another message), with the temporary folder left empty and nothing written
//! under the CSV's name. The base is the export crate's Passthrough example.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

mod common;

use fmi_import::fmu::TempDir;

fn base_entries() -> Vec<(String, Vec<u8>)> {
    let root = common::example_fmu("Passthrough");
    ["modelDescription.xml", "binaries/linux64/Passthrough.so"]
        .iter()
        .map(|name| (name.to_string(), std::fs::read(root.join(name)).unwrap()))
        .collect()
}

enum Extra<'a> {
    File(&'a str, Vec<u8>),
    Symlink(&'a str, &'a str),
}

fn write_archive(path: &Path, entries: &[(String, Vec<u8>)], extra: Vec<Extra>) {
    let mut zip = zip::ZipWriter::new(std::fs::File::create(path).unwrap());
    let options = zip::write::SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated);
    for (name, bytes) in entries {
        zip.start_file(name.as_str(), options).unwrap();
        zip.write_all(bytes).unwrap();
    }
    for e in extra {
        match e {
            Extra::File(name, bytes) => {
                zip.start_file(name, options).unwrap();
                zip.write_all(&bytes).unwrap();
            }
            Extra::Symlink(name, target) => zip.add_symlink(name, target, options).unwrap(),
        }
    }
    zip.finish().unwrap();
}

/// Rewrites the uncompressed size that the local header and the central directory give for entry `name`.
fn declare_size(path: &Path, name: &str, size: u32) {
    let mut bytes = std::fs::read(path).unwrap();
    let mut patched = 0;
    for (signature, name_at, size_at) in [(0x04034b50u32, 30, 22), (0x02014b50, 46, 24)] {
        let sig = signature.to_le_bytes();
        let mut i = 0;
        while i + name_at + name.len() <= bytes.len() {
            if bytes[i..i + 4] == sig && &bytes[i + name_at..i + name_at + name.len()] == name.as_bytes() {
                bytes[i + size_at..i + size_at + 4].copy_from_slice(&size.to_le_bytes());
                patched += 1;
            }
            i += 1;
        }
    }
    assert_eq!(patched, 2, "both headers of {name}");
    std::fs::write(path, bytes).unwrap();
}

/// `cablesim run ARCHIVE` under a 4 MiB file-size limit with its own temporary folder; (success, stderr).
fn run(archive: &Path, work: &Path, extra: &[&str]) -> (bool, String) {
    run_into(archive, work, extra, "out.csv")
}

fn run_into(archive: &Path, work: &Path, extra: &[&str], csv: &str) -> (bool, String) {
    let tmp = work.join("tmp");
    std::fs::create_dir_all(&tmp).unwrap();
    let mut command = format!(
        "trap '' XFSZ; ulimit -f 4096; exec '{}' run '{}' --stop 0.01 --csv {csv}",
        env!("CARGO_BIN_EXE_cablesim"),
        archive.display()
    );
    for a in extra {
        command += &format!(" {a}");
    }
    let out = Command::new("bash").args(["-c", &command]).current_dir(work).env("TMPDIR", &tmp).output().unwrap();
    let leftover: Vec<PathBuf> = std::fs::read_dir(&tmp).unwrap().map(|e| e.unwrap().path()).collect();
    assert!(leftover.is_empty(), "left in the temporary folder: {leftover:?}");
    assert!(!work.join("out.csv").exists() && !work.join("out.csv.partial").exists());
    (out.status.success(), String::from_utf8_lossy(&out.stderr).into_owned())
}

fn refused(archive: &Path, work: &Path, extra: &[&str], expected: &str) {
    let (ok, stderr) = run(archive, work, extra);
    assert!(!ok && stderr.contains(expected), "expected \"{expected}\" in: {stderr}");
    assert!(!stderr.contains("File too large"), "nothing was written up to the file-size limit: {stderr}");
}

#[test]
fn the_base_archive_runs_under_the_same_limits() {
    let work = TempDir::new("hostile-base").unwrap();
    let fmu = work.0.join("ok.fmu");
    write_archive(&fmu, &base_entries(), vec![]);
    let (ok, stderr) = run_into(&fmu, &work.0, &[], "good.csv");
    assert!(ok && work.0.join("good.csv").exists(), "{stderr}");
}

#[test]
fn a_bomb_by_declared_size_is_refused_before_anything_is_written() {
    let work = TempDir::new("hostile-bomb").unwrap();
    let fmu = work.0.join("bomb.fmu");
    write_archive(&fmu, &base_entries(), vec![Extra::File("resources/zeros.bin", vec![0; 8 << 20])]);
    assert!(std::fs::metadata(&fmu).unwrap().len() < 1 << 20, "8 MiB of zeros deflate to little");
    refused(&fmu, &work.0, &["--max-unpacked", "4M"], "entry \"resources/zeros.bin\" (8 MiB declared) takes the archive past the limit of 4 MiB unpacked (--max-unpacked)");
    // The default limit, against a header that declares 3.75 GiB.
    declare_size(&fmu, "resources/zeros.bin", 0xF000_0000);
    refused(&fmu, &work.0, &[], "takes the archive past the limit of 1 GiB unpacked");
}

#[test]
fn an_entry_that_holds_more_than_its_header_declares_is_cut_and_refused() {
    let work = TempDir::new("hostile-lie").unwrap();
    let fmu = work.0.join("lie.fmu");
    write_archive(&fmu, &base_entries(), vec![Extra::File("resources/lie.bin", vec![0; 64 << 20])]);
    declare_size(&fmu, "resources/lie.bin", 1000);
    let (ok, stderr) = run(&fmu, &work.0, &[]);
    assert!(!ok, "{stderr}");
    assert!(
        stderr.contains("resources/lie.bin") && !stderr.contains("File too large"),
        "refused, naming the entry, before 4 MiB were written: {stderr}"
    );
}

#[test]
fn zip_slip_absolute_paths_and_links_are_refused() {
    let work = TempDir::new("hostile-names").unwrap();
    for (file, extra, expected) in [
        (
            "slip.fmu",
            Extra::File("resources/../../evil.txt", b"x".to_vec()),
            "entry \"resources/../../evil.txt\" points outside the archive",
        ),
        (
            "absolute.fmu",
            Extra::File("/tmp/evil.txt", b"x".to_vec()),
            "entry \"/tmp/evil.txt\" points outside the archive",
        ),
        (
            "link.fmu",
            Extra::Symlink("resources/passwd", "/etc/passwd"),
            "entry \"resources/passwd\" is a symbolic link",
        ),
    ] {
        let fmu = work.0.join(file);
        write_archive(&fmu, &base_entries(), vec![extra]);
        let (ok, stderr) = run_into(&fmu, &work.0, &[], "names.csv");
        let _ = std::fs::remove_file(work.0.join("names.csv"));
        assert!(!ok && stderr.contains(expected), "{file}: expected \"{expected}\" in: {stderr}");
    }
    assert!(!Path::new("/tmp/evil.txt").exists() || std::fs::metadata("/tmp/evil.txt").unwrap().len() != 1);
}

#[test]
fn a_huge_entry_count_is_refused_before_anything_is_written() {
    let work = TempDir::new("hostile-count").unwrap();
    let fmu = work.0.join("many.fmu");
    let extra =
        (0..100_001).map(|i| Extra::File(Box::leak(format!("resources/{i}").into_boxed_str()), vec![])).collect();
    write_archive(&fmu, &base_entries(), extra);
    refused(&fmu, &work.0, &[], "entries, more than the limit of 100000 (--max-entries)");
}

#[test]
fn a_large_resource_in_an_fmu_without_a_binary_costs_nothing_on_disk() {
    let work = TempDir::new("hostile-nobinary").unwrap();
    let fmu = work.0.join("nobinary.fmu");
    let entries: Vec<(String, Vec<u8>)> =
        base_entries().into_iter().filter(|(n, _)| !n.starts_with("binaries/")).collect();
    write_archive(&fmu, &entries, vec![Extra::File("resources/zeros.bin", vec![0; 16 << 20])]);
    // 16 MiB would pass the 4 MiB file-size limit if it were unpacked before the binary is looked for.
    refused(&fmu, &work.0, &[], "no binary for this platform: binaries/linux64/Passthrough.so is missing");
}

#[test]
fn a_hostile_ssp_is_refused_like_an_fmu() {
    let work = TempDir::new("hostile-ssp").unwrap();
    let ssp = work.0.join("system.ssp");
    let ssd = br#"<ssd:SystemStructureDescription xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" version="1.0" name="s"><ssd:System name="s"><ssd:Elements><ssd:Component name="a" source="resources/a.fmu"/></ssd:Elements></ssd:System></ssd:SystemStructureDescription>"#;
    write_archive(
        &ssp,
        &[("SystemStructure.ssd".into(), ssd.to_vec())],
        vec![Extra::File("resources/zeros.bin", vec![0; 8 << 20])],
    );
    refused(
        &ssp,
        &work.0,
        &["--max-unpacked", "1M"],
        "entry \"resources/zeros.bin\" (8 MiB declared) takes the archive past the limit of 1 MiB unpacked",
    );
}
