//! The kinds an exported FMU can instantiate: every built-in Rust kind. Kinds that need a
//! peer outside the process are not exportable: `python` (a Python interpreter and module),
//! remote units (a mimic master's Zenoh session), and `fmu` itself (an FMU inside an FMU
//! is better served by the foreign master loading the inner FMU directly).

use mimic_cosim::Registry;

/// The reference units plus the algorithm units.
pub fn registry() -> Registry {
    let mut r = Registry::with_reference_units();
    mimic_units::register(&mut r);
    mimic_experiments::register(&mut r);
    r
}

/// Why `kind` cannot be exported, if it cannot.
pub fn not_exportable(kind: &str) -> Option<&'static str> {
    match kind {
        "python" => Some("a Python unit needs mimic's Python host; export it with a Python FMU tool (pythonfmu3) instead"),
        "fmu" => Some("an imported FMU is already an FMU: give the foreign master the FMU itself"),
        _ => None,
    }
}
