//! With the `master` feature: compiles the printf-style logger shim the master passes to FMUs.
fn main() {
    println!("cargo:rerun-if-changed=src/master/logger.c");
    #[cfg(feature = "master")]
    cc::Build::new().file("src/master/logger.c").warnings(true).compile("cablesim_logger");
}
