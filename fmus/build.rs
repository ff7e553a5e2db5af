//! Shared build script of the two FMU crates: an FMU's binary may depend on nothing beyond the C library.
//! rustc links the unwinder as `-lgcc_s`, a shared library; a search directory where `libgcc_s.a` is GCC's
//! static unwinder `libgcc_eh.a` makes that link static. `--exclude-libs,ALL` keeps the symbols of static
//! archives (the unwinder) out of the FMU's exported symbol table.

use std::path::PathBuf;
use std::process::Command;

fn main() {
    println!("cargo:rerun-if-changed=../build.rs");
    let target = std::env::var("TARGET").unwrap_or_default();
    if !target.contains("linux-gnu") {
        return;
    }
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".into());
    let Ok(out) = Command::new(&cc).arg("-print-file-name=libgcc_eh.a").output() else {
        println!("cargo:warning=could not run {cc}: the FMU will depend on libgcc_s.so");
        return;
    };
    let eh = PathBuf::from(String::from_utf8_lossy(&out.stdout).trim());
    if !eh.is_absolute() || !eh.exists() {
        println!("cargo:warning=libgcc_eh.a not found: the FMU will depend on libgcc_s.so");
        return;
    }
    let dir = PathBuf::from(std::env::var("OUT_DIR").expect("cargo sets OUT_DIR")).join("static-unwinder");
    std::fs::create_dir_all(&dir).expect("create OUT_DIR/static-unwinder");
    let link = dir.join("libgcc_s.a");
    let _ = std::fs::remove_file(&link);
    std::os::unix::fs::symlink(&eh, &link).expect("link libgcc_s.a to libgcc_eh.a");
    println!("cargo:rustc-link-search=native={}", dir.display());
    println!("cargo:rustc-cdylib-link-arg=-Wl,--exclude-libs,ALL");
}
