//! Compiles the FMI 2.0 logger shim: FMI 2.0's logger is C-variadic (`printf`-style), which
//! stable Rust cannot define; the shim formats the message and calls back into Rust.
fn main() {
    println!("cargo:rerun-if-changed=csrc/fmi2_logger.c");
    cc::Build::new().file("csrc/fmi2_logger.c").warnings(true).compile("mimic_fmi2_logger");
}
