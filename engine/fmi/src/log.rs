//! The FMU's logger callback: messages go to the run's log (`tracing`, target
//! `mimic::fmu`) under the instance name; the last Warning/Error/Fatal message is kept so
//! that a failed call's error can quote the FMU's own words.

use std::ffi::{CStr, c_char, c_int, c_void};
use std::sync::Mutex;

/// One instance's log destination. Its address is the FMU's instance environment, so it
/// is boxed and outlives the instance.
#[derive(Debug)]
pub struct LogSink {
    pub instance: String,
    last: Mutex<Option<String>>,
}

impl LogSink {
    pub fn new(instance: &str) -> Box<LogSink> {
        Box::new(LogSink { instance: instance.to_string(), last: Mutex::new(None) })
    }
    /// Takes the last Warning/Error/Fatal message, if any.
    pub fn take_last(&self) -> Option<String> {
        self.last.lock().ok().and_then(|mut m| m.take())
    }
    fn log(&self, status: c_int, category: &str, message: &str) {
        let name = &self.instance;
        match status {
            0 => tracing::info!(target: "mimic::fmu", "{name} [{category}]: {message}"),
            1 => tracing::warn!(target: "mimic::fmu", "{name} [{category}]: {message}"),
            _ => tracing::error!(target: "mimic::fmu", "{name} [{category}]: {message}"),
        }
        if status >= 1
            && let Ok(mut last) = self.last.lock()
        {
            *last = Some(message.to_string());
        }
    }
}

fn text(p: *const c_char) -> String {
    if p.is_null() {
        return String::new();
    }
    // SAFETY: the FMI standard passes NUL-terminated strings valid for the call.
    unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
}

/// `fmi3LogMessageCallback`.
pub(crate) unsafe extern "C" fn log3(env: *mut c_void, status: i32, category: *const c_char, message: *const c_char) {
    if env.is_null() {
        return;
    }
    // SAFETY: env is the LogSink handed to fmi3InstantiateCoSimulation, alive while the instance is.
    let sink = unsafe { &*(env as *const LogSink) };
    sink.log(status, &text(category), &text(message));
}

/// Called by the C shim `mimic_fmi2_logger` with the formatted message.
#[unsafe(no_mangle)]
pub extern "C" fn mimic_fmi2_log_sink(
    env: *mut c_void,
    _instance: *const c_char,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
) {
    if env.is_null() {
        return;
    }
    // SAFETY: env is the LogSink handed to fmi2Instantiate as componentEnvironment.
    let sink = unsafe { &*(env as *const LogSink) };
    sink.log(status, &text(category), &text(message));
}

unsafe extern "C" {
    /// The C shim (csrc/fmi2_logger.c) that formats FMI 2.0's variadic log calls.
    pub(crate) fn mimic_fmi2_logger(
        env: *mut c_void,
        instance: *const c_char,
        status: c_int,
        category: *const c_char,
        message: *const c_char,
    );
    pub(crate) fn calloc(n: usize, size: usize) -> *mut c_void;
    pub(crate) fn free(p: *mut c_void);
}
