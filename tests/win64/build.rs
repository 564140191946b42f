//! Compiles the C logger shim (the FMI logger callback is variadic; see src/logger_shim.c):
//! with the system C compiler for the host, with mingw-w64 (`x86_64-w64-mingw32-gcc`, which
//! the `cc` crate picks for `x86_64-pc-windows-gnu`) for Windows.
fn main() {
    println!("cargo:rerun-if-changed=src/logger_shim.c");
    cc::Build::new()
        .file("src/logger_shim.c")
        .warnings(true)
        .compile("qddot_battery_logger");
}
