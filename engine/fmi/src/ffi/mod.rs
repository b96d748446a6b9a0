//! The FMI C APIs as tables of function pointers resolved from the FMU's shared library.
//!
//! A table owns its [`libloading::Library`], so its pointers stay valid for as long as the
//! table lives; units hold the table in an `Arc`.

pub mod fmi2;
pub mod fmi3;
mod python_host;

use crate::error::FmiError;
use std::ffi::c_void;
use std::path::Path;

/// The FMU-state functions, the same C signatures in FMI 2.0 and 3.0 (`fmi2Component` and
/// `fmi3Instance`, `fmi2FMUstate` and `fmi3FMUState` are all `void*`; `fmi2Byte` is `char`).
pub struct StateApi {
    pub get: unsafe extern "C" fn(*mut c_void, *mut *mut c_void) -> i32,
    pub set: unsafe extern "C" fn(*mut c_void, *mut c_void) -> i32,
    pub free: unsafe extern "C" fn(*mut c_void, *mut *mut c_void) -> i32,
    pub names: &'static StateNames,
}

/// Serialization of FMU states (only when the FMU declares it).
pub struct SerializeApi {
    pub size: unsafe extern "C" fn(*mut c_void, *mut c_void, *mut usize) -> i32,
    pub serialize: unsafe extern "C" fn(*mut c_void, *mut c_void, *mut u8, usize) -> i32,
    pub deserialize: unsafe extern "C" fn(*mut c_void, *const u8, usize, *mut *mut c_void) -> i32,
}

/// The names of the state functions in one FMI version, and of the capability flags.
pub struct StateNames {
    pub get: &'static str,
    pub set: &'static str,
    pub free: &'static str,
    pub size: &'static str,
    pub serialize: &'static str,
    pub deserialize: &'static str,
    pub no_state: &'static str,
    pub no_serialize: &'static str,
}

/// Resolves the state functions named in `names` (`with_state`, `with_serialize`: what the
/// FMU declares).
pub(crate) fn state_api(
    lib: &libloading::Library,
    path: &Path,
    names: &'static StateNames,
    with_state: bool,
    with_serialize: bool,
) -> Result<(Option<StateApi>, Option<SerializeApi>), FmiError> {
    // SAFETY: each name is resolved with its standard signature (see StateApi).
    unsafe {
        let state = if with_state {
            Some(StateApi {
                get: resolve(lib, path, names.get)?,
                set: resolve(lib, path, names.set)?,
                free: resolve(lib, path, names.free)?,
                names,
            })
        } else {
            None
        };
        let serialize = if with_serialize {
            Some(SerializeApi {
                size: resolve(lib, path, names.size)?,
                serialize: resolve(lib, path, names.serialize)?,
                deserialize: resolve(lib, path, names.deserialize)?,
            })
        } else {
            None
        };
        Ok((state, serialize))
    }
}

/// Resolves `name` in `lib` as a function pointer of type `T`.
///
/// # Safety
/// `T` must be the C signature the FMI standard gives for `name`.
pub(crate) unsafe fn resolve<T: Copy>(lib: &libloading::Library, path: &Path, name: &str) -> Result<T, FmiError> {
    let mut symbol = Vec::with_capacity(name.len() + 1);
    symbol.extend_from_slice(name.as_bytes());
    symbol.push(0);
    // SAFETY: the caller guarantees that T is the function's C signature.
    unsafe { lib.get::<T>(&symbol) }.map(|s| *s).map_err(|_| FmiError::MissingFunction {
        archive: None,
        library: path.to_path_buf(),
        function: name.to_string(),
    })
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
            unsafe { libloading::Library::new(path) }.map_err(|source| FmiError::Load {
                archive: None,
                library: path.to_path_buf(),
                source,
            })
        }
        Err(source) => Err(FmiError::Load { archive: None, library: path.to_path_buf(), source }),
    }
}
