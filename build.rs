//! Build script of the root package `qddot-tests`: compiles the C logger shim of the end-to-end
//! tests (the FMI 2.0 logger callback is variadic; see tests/support/logger_shim.c).
fn main() {
    println!("cargo:rerun-if-changed=tests/support/logger_shim.c");
    cc::Build::new()
        .file("tests/support/logger_shim.c")
        .warnings(true)
        .compile("qddot_tests_logger_shim");
}
