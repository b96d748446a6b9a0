//! Unit parameters from the system file, read by unit factories with typed accessors.
//!
//! Every key a factory reads is remembered; the master reports the keys that no factory
//! read as unknown parameters, listing the ones the kind accepts. A kind may instead declare
//! all its parameters as one struct and read them at once ([`typed`], [`Params::typed`]).

pub mod typed;

use std::cell::RefCell;
use std::collections::{BTreeMap, BTreeSet};
use std::path::PathBuf;

/// A parameter value as written in TOML.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(untagged)]
pub enum ParamValue {
    /// `true` / `false`.
    Bool(bool),
    /// An integer (also accepted where a number is expected).
    Int(i64),
    /// A floating-point number.
    Float(f64),
    /// A string (file paths, names, enum choices).
    Str(String),
    /// An array of values (vectors, lists of names).
    Array(Vec<ParamValue>),
}

impl ParamValue {
    fn kind(&self) -> &'static str {
        match self {
            ParamValue::Bool(_) => "a boolean",
            ParamValue::Int(_) => "an integer",
            ParamValue::Float(_) => "a float",
            ParamValue::Str(_) => "a string",
            ParamValue::Array(_) => "an array",
        }
    }
    fn as_f64(&self) -> Option<f64> {
        match self {
            ParamValue::Float(x) => Some(*x),
            ParamValue::Int(i) => Some(*i as f64),
            _ => None,
        }
    }
}

/// Why a parameter could not be used.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ParamError {
    /// The value has the wrong TOML type.
    #[error("parameter '{key}' must be {expected}, got {got}")]
    WrongType {
        /// The parameter.
        key: String,
        /// What the kind expects ("a number", ...).
        expected: &'static str,
        /// What the file gives.
        got: &'static str,
    },
    /// A required parameter is absent.
    #[error("parameter '{key}' is required ({what})")]
    Missing {
        /// The parameter.
        key: String,
        /// What it is for, so the message says what to write.
        what: &'static str,
    },
    /// The value has the right type but is out of range or inconsistent.
    #[error("parameter '{key}' = {value}: {reason}")]
    Invalid {
        /// The parameter.
        key: String,
        /// The value as written.
        value: String,
        /// Why it is refused.
        reason: String,
    },
    /// The file gives a key the kind does not read.
    #[error("unknown parameter '{key}'; this kind accepts: {accepted}")]
    Unknown {
        /// The unknown key.
        key: String,
        /// The keys the kind accepts, comma-separated.
        accepted: String,
    },
    /// Any other problem with the parameters, in words (a file that does not parse, ...).
    #[error("{0}")]
    Other(String),
}

/// The parameters of one unit, plus where the system file lives (for relative paths).
#[derive(Debug, Default)]
pub struct Params {
    map: BTreeMap<String, ParamValue>,
    read: RefCell<BTreeSet<String>>,
    /// Directory of the system file; relative file parameters resolve against it.
    pub base_dir: PathBuf,
}

impl Params {
    /// The parameters `map` of a unit whose system file lives in `base_dir`.
    pub fn new(map: BTreeMap<String, ParamValue>, base_dir: PathBuf) -> Self {
        Params { map, read: RefCell::new(BTreeSet::new()), base_dir }
    }
    /// Parameters from `key = value` pairs (for tests and `mimic describe --param`).
    pub fn from_pairs(pairs: &[(&str, ParamValue)]) -> Self {
        Self::new(pairs.iter().map(|(k, v)| (k.to_string(), v.clone())).collect(), PathBuf::from("."))
    }
    fn get(&self, key: &str) -> Option<&ParamValue> {
        self.read.borrow_mut().insert(key.to_string());
        self.map.get(key)
    }
    /// Whether the file gives `key` (the key counts as read).
    pub fn contains(&self, key: &str) -> bool {
        self.read.borrow_mut().insert(key.to_string());
        self.map.contains_key(key)
    }

    /// A finite number (an integer is accepted), or `default` when absent.
    pub fn f64_or(&self, key: &str, default: f64) -> Result<f64, ParamError> {
        match self.get(key) {
            None => Ok(default),
            Some(v) => {
                let x = v.as_f64().ok_or_else(|| wrong(key, "a number", v))?;
                if x.is_finite() {
                    Ok(x)
                } else {
                    Err(ParamError::Invalid { key: key.into(), value: x.to_string(), reason: "not finite".into() })
                }
            }
        }
    }
    /// A number that must be strictly positive.
    pub fn positive_or(&self, key: &str, default: f64) -> Result<f64, ParamError> {
        let x = self.f64_or(key, default)?;
        if x > 0.0 { Ok(x) } else { Err(ParamError::Invalid { key: key.into(), value: x.to_string(), reason: "must be > 0".into() }) }
    }
    /// An integer, or `default` when absent.
    pub fn i64_or(&self, key: &str, default: i64) -> Result<i64, ParamError> {
        match self.get(key) {
            None => Ok(default),
            Some(ParamValue::Int(i)) => Ok(*i),
            Some(v) => Err(wrong(key, "an integer", v)),
        }
    }
    /// A non-negative integer (a count), or `default` when absent.
    pub fn usize_or(&self, key: &str, default: usize) -> Result<usize, ParamError> {
        let i = self.i64_or(key, default as i64)?;
        usize::try_from(i).map_err(|_| ParamError::Invalid { key: key.into(), value: i.to_string(), reason: "must be >= 0".into() })
    }
    /// A boolean, or `default` when absent.
    pub fn bool_or(&self, key: &str, default: bool) -> Result<bool, ParamError> {
        match self.get(key) {
            None => Ok(default),
            Some(ParamValue::Bool(b)) => Ok(*b),
            Some(v) => Err(wrong(key, "a boolean", v)),
        }
    }
    /// A string, or `default` when absent.
    pub fn str_or(&self, key: &str, default: &str) -> Result<String, ParamError> {
        match self.get(key) {
            None => Ok(default.to_string()),
            Some(ParamValue::Str(s)) => Ok(s.clone()),
            Some(v) => Err(wrong(key, "a string", v)),
        }
    }
    /// One of `choices`, by name.
    pub fn choice_or(&self, key: &str, default: &str, choices: &[&str]) -> Result<String, ParamError> {
        let s = self.str_or(key, default)?;
        if choices.contains(&s.as_str()) {
            Ok(s)
        } else {
            Err(ParamError::Invalid {
                key: key.into(),
                value: format!("\"{s}\""),
                reason: format!("expected one of {}", choices.join(", ")),
            })
        }
    }
    /// An array of finite numbers (a single number is a one-element array), or `default`.
    pub fn f64_vec_or(&self, key: &str, default: &[f64]) -> Result<Vec<f64>, ParamError> {
        match self.get(key) {
            None => Ok(default.to_vec()),
            Some(ParamValue::Array(items)) => {
                items.iter().map(|v| v.as_f64().ok_or_else(|| wrong(key, "an array of numbers", v))).collect()
            }
            Some(v) => v.as_f64().map(|x| vec![x]).ok_or_else(|| wrong(key, "an array of numbers", v)),
        }
    }
    /// A string parameter naming a file, resolved against the system file's directory.
    pub fn path(&self, key: &str) -> Result<Option<PathBuf>, ParamError> {
        match self.get(key) {
            None => Ok(None),
            Some(ParamValue::Str(s)) => Ok(Some(self.base_dir.join(s))),
            Some(v) => Err(wrong(key, "a file path string", v)),
        }
    }
    /// All parameters, for factories that forward them (Python and remote units).
    pub fn all(&self) -> &BTreeMap<String, ParamValue> {
        for k in self.map.keys() {
            self.read.borrow_mut().insert(k.clone());
        }
        &self.map
    }
    /// Keys that were given but never read by the factory.
    pub fn unread(&self) -> Vec<String> {
        let read = self.read.borrow();
        self.map.keys().filter(|k| !read.contains(*k)).cloned().collect()
    }
    /// Keys the factory asked for (accepted parameters), for error messages.
    pub fn asked(&self) -> Vec<String> {
        self.read.borrow().iter().cloned().collect()
    }
}

fn wrong(key: &str, expected: &'static str, got: &ParamValue) -> ParamError {
    ParamError::WrongType { key: key.into(), expected, got: got.kind() }
}
