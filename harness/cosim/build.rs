//! Compiles the C logger shim (the FMI logger callback is variadic; see src/fmi/logger_shim.c).
fn main() {
    println!("cargo:rerun-if-changed=src/fmi/logger_shim.c");
    cc::Build::new()
        .file("src/fmi/logger_shim.c")
        .warnings(true)
        .compile("cosim_fmi2_logger");
}
