//! The FMI 3.0 C API for Co-Simulation (`fmi3FunctionTypes.h` of the standard, written
//! here from the specification's signatures).

use super::{SerializeApi, StateApi, StateNames, resolve};
use crate::error::FmiError;
use std::ffi::{c_char, c_void};
use std::path::{Path, PathBuf};

pub type Instance = *mut c_void;
pub type Status = i32;
pub type FmuState = *mut c_void;
pub const OK: Status = 0;
pub const WARNING: Status = 1;
pub const DISCARD: Status = 2;
pub const ERROR: Status = 3;
pub const FATAL: Status = 4;

/// `fmi3LogMessageCallback`.
pub type LogMessage = unsafe extern "C" fn(env: *mut c_void, status: Status, category: *const c_char, message: *const c_char);
/// `fmi3IntermediateUpdateCallback`.
pub type IntermediateUpdate = unsafe extern "C" fn(
    env: *mut c_void,
    time: f64,
    variable_set_requested: bool,
    variable_get_allowed: bool,
    step_finished: bool,
    can_return_early: bool,
    early_return_requested: *mut bool,
    early_return_time: *mut f64,
);

type Get<T> = unsafe extern "C" fn(Instance, *const u32, usize, *mut T, usize) -> Status;
type Set<T> = unsafe extern "C" fn(Instance, *const u32, usize, *const T, usize) -> Status;

/// Every function mimic calls, resolved once per library.
pub struct Api {
    pub library: PathBuf,
    pub get_version: unsafe extern "C" fn() -> *const c_char,
    pub set_debug_logging: unsafe extern "C" fn(Instance, bool, usize, *const *const c_char) -> Status,
    #[allow(clippy::type_complexity)]
    pub instantiate: unsafe extern "C" fn(
        *const c_char,
        *const c_char,
        *const c_char,
        bool,
        bool,
        bool,
        bool,
        *const u32,
        usize,
        *mut c_void,
        Option<LogMessage>,
        Option<IntermediateUpdate>,
    ) -> Instance,
    pub free_instance: unsafe extern "C" fn(Instance),
    pub enter_initialization_mode: unsafe extern "C" fn(Instance, bool, f64, f64, bool, f64) -> Status,
    pub exit_initialization_mode: unsafe extern "C" fn(Instance) -> Status,
    pub terminate: unsafe extern "C" fn(Instance) -> Status,
    pub reset: unsafe extern "C" fn(Instance) -> Status,
    #[allow(clippy::type_complexity)]
    pub do_step: unsafe extern "C" fn(Instance, f64, f64, bool, *mut bool, *mut bool, *mut bool, *mut f64) -> Status,
    pub get_f32: Get<f32>,
    pub get_f64: Get<f64>,
    pub get_i8: Get<i8>,
    pub get_u8: Get<u8>,
    pub get_i16: Get<i16>,
    pub get_u16: Get<u16>,
    pub get_i32: Get<i32>,
    pub get_u32: Get<u32>,
    pub get_i64: Get<i64>,
    pub get_u64: Get<u64>,
    pub get_bool: Get<bool>,
    pub get_str: Get<*const c_char>,
    pub get_binary: unsafe extern "C" fn(Instance, *const u32, usize, *mut usize, *mut *const u8, usize) -> Status,
    pub set_f32: Set<f32>,
    pub set_f64: Set<f64>,
    pub set_i8: Set<i8>,
    pub set_u8: Set<u8>,
    pub set_i16: Set<i16>,
    pub set_u16: Set<u16>,
    pub set_i32: Set<i32>,
    pub set_u32: Set<u32>,
    pub set_i64: Set<i64>,
    pub set_u64: Set<u64>,
    pub set_bool: Set<bool>,
    pub set_str: Set<*const c_char>,
    pub set_binary: unsafe extern "C" fn(Instance, *const u32, usize, *const usize, *const *const u8, usize) -> Status,
    pub state: Option<StateApi>,
    pub serialize: Option<SerializeApi>,
    _lib: libloading::Library,
}

/// FMI 3.0's state functions and capability flags.
pub static STATE_NAMES: StateNames = StateNames {
    get: "fmi3GetFMUState",
    set: "fmi3SetFMUState",
    free: "fmi3FreeFMUState",
    size: "fmi3SerializedFMUStateSize",
    serialize: "fmi3SerializeFMUState",
    deserialize: "fmi3DeserializeFMUState",
    no_state: "get/set FMU state (canGetAndSetFMUState=false)",
    no_serialize: "FMU state serialization (canSerializeFMUState=false)",
};

impl Api {
    /// Loads `path` and resolves every function; a missing one is
    /// [`FmiError::MissingFunction`]. State functions are resolved only when the FMU
    /// declares the capability.
    pub fn load(path: &Path, with_state: bool, with_serialize: bool) -> Result<Api, FmiError> {
        let lib = super::open(path)?;
        // SAFETY: each name is resolved with the signature the FMI 3.0 standard gives it.
        unsafe {
            macro_rules! f {
                ($name:literal) => {
                    resolve(&lib, path, $name)?
                };
            }
            let (state, serialize) = super::state_api(&lib, path, &STATE_NAMES, with_state, with_serialize)?;
            Ok(Api {
                library: path.to_path_buf(),
                get_version: f!("fmi3GetVersion"),
                set_debug_logging: f!("fmi3SetDebugLogging"),
                instantiate: f!("fmi3InstantiateCoSimulation"),
                free_instance: f!("fmi3FreeInstance"),
                enter_initialization_mode: f!("fmi3EnterInitializationMode"),
                exit_initialization_mode: f!("fmi3ExitInitializationMode"),
                terminate: f!("fmi3Terminate"),
                reset: f!("fmi3Reset"),
                do_step: f!("fmi3DoStep"),
                get_f32: f!("fmi3GetFloat32"),
                get_f64: f!("fmi3GetFloat64"),
                get_i8: f!("fmi3GetInt8"),
                get_u8: f!("fmi3GetUInt8"),
                get_i16: f!("fmi3GetInt16"),
                get_u16: f!("fmi3GetUInt16"),
                get_i32: f!("fmi3GetInt32"),
                get_u32: f!("fmi3GetUInt32"),
                get_i64: f!("fmi3GetInt64"),
                get_u64: f!("fmi3GetUInt64"),
                get_bool: f!("fmi3GetBoolean"),
                get_str: f!("fmi3GetString"),
                get_binary: f!("fmi3GetBinary"),
                set_f32: f!("fmi3SetFloat32"),
                set_f64: f!("fmi3SetFloat64"),
                set_i8: f!("fmi3SetInt8"),
                set_u8: f!("fmi3SetUInt8"),
                set_i16: f!("fmi3SetInt16"),
                set_u16: f!("fmi3SetUInt16"),
                set_i32: f!("fmi3SetInt32"),
                set_u32: f!("fmi3SetUInt32"),
                set_i64: f!("fmi3SetInt64"),
                set_u64: f!("fmi3SetUInt64"),
                set_bool: f!("fmi3SetBoolean"),
                set_str: f!("fmi3SetString"),
                set_binary: f!("fmi3SetBinary"),
                state,
                serialize,
                _lib: lib,
            })
        }
    }
}
