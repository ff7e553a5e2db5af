//! Compiles the printf-style logger shim the master passes to FMUs (stable Rust cannot define a variadic function).
fn main() {
    println!("cargo:rerun-if-changed=src/logger.c");
    cc::Build::new().file("src/logger.c").warnings(true).compile("fmi_import_logger");
}
