//! Value references and values grouped by type: the payload of get, set and step.

use mimic_cosim::{ValueRef, VarType};
use serde::{Deserialize, Serialize};

/// Value references of each type, in the order the values travel.
///
/// The fields are always laid out in this order (f64, i64, bool, str, bytes); an empty
/// list costs 8 bytes (its length).
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct TypedRefs {
    pub f64: Vec<ValueRef>,
    pub i64: Vec<ValueRef>,
    pub bool: Vec<ValueRef>,
    pub str: Vec<ValueRef>,
    pub bytes: Vec<ValueRef>,
}

impl TypedRefs {
    /// The references of one type.
    pub fn of(&self, ty: VarType) -> &[ValueRef] {
        match ty {
            VarType::F64 => &self.f64,
            VarType::I64 => &self.i64,
            VarType::Bool => &self.bool,
            VarType::Str => &self.str,
            VarType::Bytes => &self.bytes,
        }
    }
    /// Total number of references over all types.
    pub fn len(&self) -> usize {
        self.f64.len() + self.i64.len() + self.bool.len() + self.str.len() + self.bytes.len()
    }
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// Empties every list, keeping the capacity for the next step.
    pub fn clear(&mut self) {
        self.f64.clear();
        self.i64.clear();
        self.bool.clear();
        self.str.clear();
        self.bytes.clear();
    }
}

/// Values of each type: the flattened elements of the variables listed in a
/// [`TypedRefs`], in the same order (an array variable contributes all its elements,
/// row-major, exactly as in [`mimic_cosim::Unit::get_f64`]).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct TypedValues {
    pub f64: Vec<f64>,
    pub i64: Vec<i64>,
    pub bool: Vec<bool>,
    pub str: Vec<String>,
    #[serde(with = "crate::bytes::list")]
    pub bytes: Vec<Vec<u8>>,
}

impl TypedValues {
    /// Number of elements of one type.
    pub fn count(&self, ty: VarType) -> usize {
        match ty {
            VarType::F64 => self.f64.len(),
            VarType::I64 => self.i64.len(),
            VarType::Bool => self.bool.len(),
            VarType::Str => self.str.len(),
            VarType::Bytes => self.bytes.len(),
        }
    }
    /// Empties every list, keeping the capacity for the next step.
    pub fn clear(&mut self) {
        self.f64.clear();
        self.i64.clear();
        self.bool.clear();
        self.str.clear();
        self.bytes.clear();
    }
}

/// "Set these variables to these values": the payload of `Set` and the inputs of `Step`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Assign {
    pub refs: TypedRefs,
    pub values: TypedValues,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn per_type_access_and_clear_keep_capacity() {
        let mut r = TypedRefs { f64: vec![ValueRef(1), ValueRef(2)], str: vec![ValueRef(9)], ..Default::default() };
        assert_eq!(r.len(), 3);
        assert_eq!(r.of(VarType::Str), &[ValueRef(9)]);
        assert!(r.of(VarType::Bytes).is_empty());
        let cap = r.f64.capacity();
        r.clear();
        assert!(r.is_empty());
        assert_eq!(r.f64.capacity(), cap);

        let mut v = TypedValues { bool: vec![true, false], ..Default::default() };
        assert_eq!(v.count(VarType::Bool), 2);
        assert_eq!(v.count(VarType::F64), 0);
        v.clear();
        assert_eq!(v.count(VarType::Bool), 0);
    }
}
