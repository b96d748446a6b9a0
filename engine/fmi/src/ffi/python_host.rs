//! FMUs that expect a Python host. `pythonfmu3` builds FMI 3.0 FMUs whose Linux library
//! leaves libpython's symbols (`_Py_NoneStruct`, `Py_Initialize`, ...) to the process that
//! loads it: inside a Python process (FMPy, `mimic.System`) they are there; in the `mimic`
//! binary they are not, and `dlopen` fails with "undefined symbol: _Py...". For such a
//! library mimic loads the libpython of `$MIMIC_PYTHON` (else `python3` on `PATH`) once,
//! with `RTLD_GLOBAL`, and points the embedded interpreter at that Python's home and path
//! (`PYTHONHOME`, `PYTHONPATH`, unless already set) before trying again.

use std::sync::OnceLock;

/// Whether a `dlopen` error asks for libpython.
pub fn needs_python(error: &str) -> bool {
    error.contains("undefined symbol: _Py") || error.contains("undefined symbol: Py")
}

/// Loads libpython globally (once per process); the error says what was tried.
pub fn ensure() -> Result<(), String> {
    static DONE: OnceLock<Result<(), String>> = OnceLock::new();
    DONE.get_or_init(load).clone()
}

fn load() -> Result<(), String> {
    let python = std::env::var("MIMIC_PYTHON").unwrap_or_else(|_| "python3".into());
    let probe = "import os, sys, sysconfig\n\
                 print(os.path.join(sysconfig.get_config_var('LIBDIR') or '', sysconfig.get_config_var('LDLIBRARY') or ''))\n\
                 print(sys.base_prefix)\n\
                 print(os.pathsep.join(p for p in sys.path if p))";
    let out = std::process::Command::new(&python)
        .args(["-c", probe])
        .output()
        .map_err(|e| format!("the FMU needs a Python host, and '{python}' (MIMIC_PYTHON) cannot be run: {e}"))?;
    if !out.status.success() {
        return Err(format!("the FMU needs a Python host, and '{python} -c ...' failed: {}", String::from_utf8_lossy(&out.stderr)));
    }
    let text = String::from_utf8_lossy(&out.stdout).into_owned();
    let mut lines = text.lines();
    let (lib, home, path) = (lines.next().unwrap_or(""), lines.next().unwrap_or(""), lines.next().unwrap_or(""));
    if !lib.ends_with(".so") && !lib.contains(".so.") {
        return Err(format!(
            "the FMU needs a Python host, and '{python}' has no shared libpython ({lib:?}); use a Python built with --enable-shared (MIMIC_PYTHON)"
        ));
    }
    // SAFETY: loading libpython runs no Python code; RTLD_GLOBAL makes its symbols visible
    // to the FMU library loaded next. The handle is leaked on purpose: the interpreter lives
    // as long as the process.
    let handle =
        unsafe { libloading::os::unix::Library::open(Some(lib), libloading::os::unix::RTLD_NOW | libloading::os::unix::RTLD_GLOBAL) }
            .map_err(|e| format!("the FMU needs a Python host, and {lib} cannot be loaded: {e}"))?;
    std::mem::forget(handle);
    for (key, value) in [("PYTHONHOME", home), ("PYTHONPATH", path)] {
        if std::env::var_os(key).is_none() && !value.is_empty() {
            // SAFETY: set once, while loading the first such FMU, before the embedded
            // interpreter (the only reader of these variables here) starts.
            unsafe { std::env::set_var(key, value) };
        }
    }
    tracing::info!(target: "mimic::fmu", "loaded {lib} for an FMU that expects a Python host (PYTHONHOME {home})");
    Ok(())
}
