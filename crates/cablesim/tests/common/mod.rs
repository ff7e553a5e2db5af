//! What the master's tests share: the export crate's example models as FMUs (built here, so that these tests
//! need nothing else built first), and cablesim run as a user runs it.

#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

use fmi_export::example::{BouncingBall, MassSpring, Passthrough, Robertson, Stair, WideIntegers};
use fmi_export::{Definition, Model};

/// The target folder: `CARGO_TARGET_DIR` when set (a relative one is the workspace's), else the workspace's.
pub fn target_dir() -> PathBuf {
    let workspace = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    match std::env::var_os("CARGO_TARGET_DIR") {
        Some(dir) => workspace.join(dir),
        None => workspace.join("target"),
    }
}

/// The example models' FMUs as folders under the target folder: the cdylibs built by cargo (a no-op when they
/// are fresh) beside the descriptions the export crate writes. Built once per test process.
fn examples() -> &'static PathBuf {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
        let status = Command::new(cargo)
            .args(["build", "--quiet", "--release", "--package", "fmi-export", "--examples"])
            .env("CARGO_TARGET_DIR", target_dir())
            .status()
            .expect("run cargo");
        assert!(status.success(), "building the export crate's examples failed");
        let dir = target_dir().join("cablesim-tests");
        write_fmu::<MassSpring>(&dir, "mass_spring");
        write_fmu::<Passthrough>(&dir, "passthrough");
        write_fmu::<BouncingBall>(&dir, "bouncing_ball");
        write_fmu::<Stair>(&dir, "stair");
        write_fmu::<Robertson>(&dir, "robertson");
        write_fmu::<WideIntegers>(&dir, "wide_integers");
        dir
    })
}

/// The example as an FMI 2.0 FMU folder `dir/<id>` (where FMI 2.0 can hold its variables), and as an FMI 3.0
/// one `dir/fmi3/<id>` (the same binary).
fn write_fmu<M: Model>(dir: &Path, example: &str) {
    let id = M::INFO.model_identifier;
    let definition = Definition::<M>::new();
    let built = target_dir().join("release/examples").join(format!("lib{example}.so"));
    let fmi2 = definition.model_description().ok().map(|d| (dir.join(id), "linux64", d));
    let fmi3 = (dir.join("fmi3").join(id), "x86_64-linux", definition.model_description_fmi3());
    for (root, platform, description) in fmi2.into_iter().chain([fmi3]) {
        let binaries = root.join("binaries").join(platform);
        std::fs::create_dir_all(&binaries).unwrap();
        std::fs::write(root.join("modelDescription.xml"), description).unwrap();
        std::fs::copy(&built, binaries.join(format!("{id}.so"))).unwrap_or_else(|e| panic!("{}: {e}", built.display()));
    }
}

/// An example model's FMI 2.0 FMU (an extracted folder): `MassSpring`, `Passthrough`, `BouncingBall`, `Stair` or
/// `Robertson` (`WideIntegers` is FMI 3.0 only).
pub fn example_fmu(id: &str) -> PathBuf {
    examples().join(id)
}

/// The example model's FMI 3.0 FMU (an extracted folder).
pub fn example_fmu3(id: &str) -> PathBuf {
    examples().join("fmi3").join(id)
}

/// The example FMU as a `.fmu` archive in `dir`, named `name`.
pub fn example_archive(id: &str, dir: &Path, name: &str) -> PathBuf {
    let path = dir.join(name);
    let mut zip = zip::ZipWriter::new(std::fs::File::create(&path).unwrap());
    let root = example_fmu(id);
    for entry in ["modelDescription.xml".to_string(), format!("binaries/linux64/{id}.so")] {
        zip.start_file(entry.as_str(), zip::write::SimpleFileOptions::default()).unwrap();
        std::io::Write::write_all(&mut zip, &std::fs::read(root.join(&entry)).unwrap()).unwrap();
    }
    zip.finish().unwrap();
    path
}

/// Runs the cablesim binary in `cwd`: (exit code, stdout, stderr).
pub fn cablesim(args: &[&str], cwd: &Path) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_cablesim")).args(args).current_dir(cwd).output().expect("run cablesim");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// A fresh folder under the system's temporary folder, removed on drop.
pub fn scratch(label: &str) -> fmi_import::fmu::TempDir {
    fmi_import::fmu::TempDir::new(label).unwrap()
}

/// Two mass-spring models as an SSP folder in `dir`: `a` oscillates freely from x0 = 1 m, and its position
/// drives `b` as a force (`a.x -> b.F`, 1 N per m).
pub fn coupled_ssp(dir: &Path) -> PathBuf {
    let root = dir.join("coupled");
    std::fs::create_dir_all(root.join("resources")).unwrap();
    example_archive("MassSpring", &root.join("resources"), "MassSpring.fmu");
    std::fs::write(
        root.join("SystemStructure.ssd"),
        r#"<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" version="1.0" name="coupled">
  <ssd:System name="coupled">
    <ssd:Elements>
      <ssd:Component name="a" source="resources/MassSpring.fmu"/>
      <ssd:Component name="b" source="resources/MassSpring.fmu"/>
    </ssd:Elements>
    <ssd:Connections>
      <ssd:Connection startElement="a" startConnector="x" endElement="b" endConnector="F"/>
    </ssd:Connections>
  </ssd:System>
  <ssd:DefaultExperiment startTime="0" stopTime="10"/>
</ssd:SystemStructureDescription>
"#,
    )
    .unwrap();
    root
}

/// Zips the files of `folder` into `archive` (an `.ssp` of an SSP folder).
pub fn zip_folder(folder: &Path, archive: &Path) -> PathBuf {
    let mut zip = zip::ZipWriter::new(std::fs::File::create(archive).unwrap());
    let mut pending = vec![folder.to_path_buf()];
    while let Some(dir) = pending.pop() {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let p = entry.unwrap().path();
            if p.is_dir() {
                pending.push(p);
            } else {
                let name = p.strip_prefix(folder).unwrap().to_string_lossy().replace('\\', "/");
                zip.start_file(name, zip::write::SimpleFileOptions::default()).unwrap();
                std::io::Write::write_all(&mut zip, &std::fs::read(&p).unwrap()).unwrap();
            }
        }
    }
    zip.finish().unwrap();
    archive.to_path_buf()
}
