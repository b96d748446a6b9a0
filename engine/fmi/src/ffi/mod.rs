//! The FMI C APIs as tables of function pointers resolved from the FMU's shared library.
//!
//! A table owns its [`libloading::Library`], so its pointers stay valid for as long as the
//! table lives; units hold the table in an `Arc`.

pub mod fmi2;
pub mod fmi3;
mod python_host;

use crate::error::FmiError;
use std::path::Path;

/// Resolves `name` in `lib` as a function pointer of type `T`.
///
/// # Safety
/// `T` must be the C signature the FMI standard gives for `name`.
pub(crate) unsafe fn resolve<T: Copy>(lib: &libloading::Library, path: &Path, name: &str) -> Result<T, FmiError> {
    let mut symbol = Vec::with_capacity(name.len() + 1);
    symbol.extend_from_slice(name.as_bytes());
    symbol.push(0);
    // SAFETY: the caller guarantees that T is the function's C signature.
    unsafe { lib.get::<T>(&symbol) }
        .map(|s| *s)
        .map_err(|_| FmiError::MissingFunction { archive: None, library: path.to_path_buf(), function: name.to_string() })
}

/// Loads a shared library. A library that expects a Python host (see [`python_host`]) is
/// loaded again after libpython.
pub(crate) fn open(path: &Path) -> Result<libloading::Library, FmiError> {
    // SAFETY: loading an FMU runs its initialisers; that is what running an FMU means.
    match unsafe { libloading::Library::new(path) } {
        Ok(lib) => Ok(lib),
        Err(source) if python_host::needs_python(&source.to_string()) => {
            python_host::ensure().map_err(|reason| FmiError::PythonHost { archive: None, library: path.to_path_buf(), reason })?;
            // SAFETY: as above.
            unsafe { libloading::Library::new(path) }.map_err(|source| FmiError::Load { archive: None, library: path.to_path_buf(), source })
        }
        Err(source) => Err(FmiError::Load { archive: None, library: path.to_path_buf(), source }),
    }
}
