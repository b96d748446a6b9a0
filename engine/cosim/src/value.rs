//! Variable types, value references and owned values (for start values, parameters and
//! events; the stepping path uses typed slices instead).

use std::fmt;

/// FMI value reference: a unit-local handle of one variable (scalar or array).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, serde::Serialize, serde::Deserialize)]
#[repr(transparent)]
pub struct ValueRef(pub u32);

impl fmt::Display for ValueRef {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "vr {}", self.0)
    }
}

/// The base type of a variable, named as in the FMI 3.0 schema where one exists.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum VarType {
    /// `Float64` (FMI `Float32` FMUs travel on it too).
    F64,
    /// `Int64` (and, from FMUs, the narrower integer types and enumerations).
    I64,
    /// `Boolean`.
    Bool,
    /// `String` (UTF-8).
    Str,
    /// `Binary`: each element one byte string.
    Bytes,
}

impl VarType {
    /// The element name in `modelDescription.xml` (`<Float64>`, `<Int64>`, ...).
    pub fn fmi_element(self) -> &'static str {
        match self {
            VarType::F64 => "Float64",
            VarType::I64 => "Int64",
            VarType::Bool => "Boolean",
            VarType::Str => "String",
            VarType::Bytes => "Binary",
        }
    }
    /// Every type, in lane order (f64, i64, bool, string, bytes).
    pub fn all() -> [VarType; 5] {
        [VarType::F64, VarType::I64, VarType::Bool, VarType::Str, VarType::Bytes]
    }
}

impl fmt::Display for VarType {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            VarType::F64 => "f64",
            VarType::I64 => "i64",
            VarType::Bool => "bool",
            VarType::Str => "string",
            VarType::Bytes => "bytes",
        })
    }
}

/// An owned value of any type; arrays are flattened row-major, a scalar has one element.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum Value {
    /// Elements of an f64 variable.
    F64(Vec<f64>),
    /// Elements of an i64 variable.
    I64(Vec<i64>),
    /// Elements of a bool variable.
    Bool(Vec<bool>),
    /// Elements of a string variable.
    Str(Vec<String>),
    /// Elements of a bytes variable, one byte string each.
    Bytes(Vec<Vec<u8>>),
}

impl Value {
    /// The type of the elements.
    pub fn var_type(&self) -> VarType {
        match self {
            Value::F64(_) => VarType::F64,
            Value::I64(_) => VarType::I64,
            Value::Bool(_) => VarType::Bool,
            Value::Str(_) => VarType::Str,
            Value::Bytes(_) => VarType::Bytes,
        }
    }
    /// Number of elements (1 for a scalar).
    pub fn len(&self) -> usize {
        match self {
            Value::F64(v) => v.len(),
            Value::I64(v) => v.len(),
            Value::Bool(v) => v.len(),
            Value::Str(v) => v.len(),
            Value::Bytes(v) => v.len(),
        }
    }
    /// Whether there are no elements (a zero-sized array).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// The FMI `start` attribute text: elements separated by spaces.
    pub fn to_fmi_text(&self) -> String {
        fn join<T: fmt::Display>(v: &[T]) -> String {
            v.iter().map(|x| x.to_string()).collect::<Vec<_>>().join(" ")
        }
        match self {
            Value::F64(v) => join(v),
            Value::I64(v) => join(v),
            Value::Bool(v) => join(v),
            Value::Str(v) => v.join(" "),
            Value::Bytes(v) => v.iter().map(|b| b.iter().map(|x| format!("{x:02x}")).collect::<String>()).collect::<Vec<_>>().join(" "),
        }
    }
}
