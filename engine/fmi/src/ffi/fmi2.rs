//! The FMI 2.0 C API for Co-Simulation (`fmi2FunctionTypes.h` of the standard, written
//! here from the specification's signatures).

use super::{SerializeApi, StateApi, StateNames, resolve};
use crate::error::FmiError;
use std::ffi::{c_char, c_int, c_void};
use std::path::{Path, PathBuf};

pub type Component = *mut c_void;
pub type Status = c_int;
pub type FmuState = *mut c_void;
pub const OK: Status = 0;
pub const WARNING: Status = 1;
pub const DISCARD: Status = 2;
pub const ERROR: Status = 3;
pub const FATAL: Status = 4;
pub const PENDING: Status = 5;
/// `fmi2CoSimulation` of `fmi2Type`.
pub const CO_SIMULATION: c_int = 1;
/// `fmi2StatusKind` values.
pub const LAST_SUCCESSFUL_TIME: c_int = 2;
pub const TERMINATED: c_int = 3;

/// `fmi2CallbackFunctions`. The logger is C-variadic; mimic passes its C shim.
#[repr(C)]
pub struct CallbackFunctions {
    pub logger: unsafe extern "C" fn(*mut c_void, *const c_char, Status, *const c_char, *const c_char),
    pub allocate_memory: unsafe extern "C" fn(usize, usize) -> *mut c_void,
    pub free_memory: unsafe extern "C" fn(*mut c_void),
    pub step_finished: Option<unsafe extern "C" fn(*mut c_void, Status)>,
    pub component_environment: *mut c_void,
}

type Get<T> = unsafe extern "C" fn(Component, *const u32, usize, *mut T) -> Status;
type Set<T> = unsafe extern "C" fn(Component, *const u32, usize, *const T) -> Status;

/// Every function mimic calls, resolved once per library.
pub struct Api {
    pub library: PathBuf,
    pub get_version: unsafe extern "C" fn() -> *const c_char,
    pub instantiate:
        unsafe extern "C" fn(*const c_char, c_int, *const c_char, *const c_char, *const CallbackFunctions, c_int, c_int) -> Component,
    pub free_instance: unsafe extern "C" fn(Component),
    pub setup_experiment: unsafe extern "C" fn(Component, c_int, f64, f64, c_int, f64) -> Status,
    pub enter_initialization_mode: unsafe extern "C" fn(Component) -> Status,
    pub exit_initialization_mode: unsafe extern "C" fn(Component) -> Status,
    pub terminate: unsafe extern "C" fn(Component) -> Status,
    pub reset: unsafe extern "C" fn(Component) -> Status,
    pub do_step: unsafe extern "C" fn(Component, f64, f64, c_int) -> Status,
    pub get_real: Get<f64>,
    pub get_integer: Get<c_int>,
    pub get_boolean: Get<c_int>,
    pub get_string: Get<*const c_char>,
    pub set_real: Set<f64>,
    pub set_integer: Set<c_int>,
    pub set_boolean: Set<c_int>,
    pub set_string: Set<*const c_char>,
    pub get_real_status: unsafe extern "C" fn(Component, c_int, *mut f64) -> Status,
    pub get_boolean_status: unsafe extern "C" fn(Component, c_int, *mut c_int) -> Status,
    pub state: Option<StateApi>,
    pub serialize: Option<SerializeApi>,
    _lib: libloading::Library,
}

/// FMI 2.0's state functions and capability flags.
pub static STATE_NAMES: StateNames = StateNames {
    get: "fmi2GetFMUstate",
    set: "fmi2SetFMUstate",
    free: "fmi2FreeFMUstate",
    size: "fmi2SerializedFMUstateSize",
    serialize: "fmi2SerializeFMUstate",
    deserialize: "fmi2DeSerializeFMUstate",
    no_state: "get/set FMU state (canGetAndSetFMUstate=false)",
    no_serialize: "FMU state serialization (canSerializeFMUstate=false)",
};

impl Api {
    /// Loads `path` and resolves every function mimic calls.
    pub fn load(path: &Path, with_state: bool, with_serialize: bool) -> Result<Api, FmiError> {
        let lib = super::open(path)?;
        // SAFETY: each name is resolved with the signature the FMI 2.0 standard gives it.
        unsafe {
            macro_rules! f {
                ($name:literal) => {
                    resolve(&lib, path, $name)?
                };
            }
            let (state, serialize) = super::state_api(&lib, path, &STATE_NAMES, with_state, with_serialize)?;
            Ok(Api {
                library: path.to_path_buf(),
                get_version: f!("fmi2GetVersion"),
                instantiate: f!("fmi2Instantiate"),
                free_instance: f!("fmi2FreeInstance"),
                setup_experiment: f!("fmi2SetupExperiment"),
                enter_initialization_mode: f!("fmi2EnterInitializationMode"),
                exit_initialization_mode: f!("fmi2ExitInitializationMode"),
                terminate: f!("fmi2Terminate"),
                reset: f!("fmi2Reset"),
                do_step: f!("fmi2DoStep"),
                get_real: f!("fmi2GetReal"),
                get_integer: f!("fmi2GetInteger"),
                get_boolean: f!("fmi2GetBoolean"),
                get_string: f!("fmi2GetString"),
                set_real: f!("fmi2SetReal"),
                set_integer: f!("fmi2SetInteger"),
                set_boolean: f!("fmi2SetBoolean"),
                set_string: f!("fmi2SetString"),
                get_real_status: f!("fmi2GetRealStatus"),
                get_boolean_status: f!("fmi2GetBooleanStatus"),
                state,
                serialize,
                _lib: lib,
            })
        }
    }
}
