//! Attribute lookup through `<default>` classes, and number parsing with located errors.

use nalgebra::Vector3;

use super::defaults::ClassDefaults;
use crate::error::{KinError, Result};
use crate::xml::Element;

/// An element seen through its default class: own attributes first, then the class's.
pub(crate) struct Attrs<'a> {
    pub el: &'a Element,
    pub class: &'a ClassDefaults,
}

impl<'a> Attrs<'a> {
    /// The attribute as written on the element, else as set by its class for this tag.
    pub fn get(&self, name: &str) -> Option<&'a str> {
        self.el.attr(name).or_else(|| self.class.get(&self.el.tag, name))
    }

    /// True when the element itself (not its class) sets the attribute.
    pub fn own(&self, name: &str) -> bool {
        self.el.attr(name).is_some()
    }

    fn bad(&self, attribute: &'static str, value: &str, expected: &'static str) -> KinError {
        KinError::BadAttribute { at: self.el.at(), element: self.el.tag.clone(), attribute, value: value.to_string(), expected }
    }

    /// Exactly `N` whitespace-separated numbers.
    pub fn array<const N: usize>(&self, name: &'static str, expected: &'static str) -> Result<Option<[f64; N]>> {
        let Some(text) = self.get(name) else {
            return Ok(None);
        };
        let mut out = [0.0; N];
        let mut n = 0;
        for tok in text.split_whitespace() {
            if n == N {
                return Err(self.bad(name, text, expected));
            }
            out[n] = tok.parse().map_err(|_| self.bad(name, text, expected))?;
            n += 1;
        }
        if n != N {
            return Err(self.bad(name, text, expected));
        }
        Ok(Some(out))
    }

    /// Between 1 and `N` numbers (MJCF `size` takes as many as the shape needs); unset = 0.
    pub fn prefix<const N: usize>(&self, name: &'static str, expected: &'static str) -> Result<Option<([f64; N], usize)>> {
        let Some(text) = self.get(name) else {
            return Ok(None);
        };
        let mut out = [0.0; N];
        let mut n = 0;
        for tok in text.split_whitespace() {
            if n == N {
                return Err(self.bad(name, text, expected));
            }
            out[n] = tok.parse().map_err(|_| self.bad(name, text, expected))?;
            n += 1;
        }
        if n == 0 {
            return Err(self.bad(name, text, expected));
        }
        Ok(Some((out, n)))
    }

    /// A 3-vector, or `default` when unset.
    pub fn vec3(&self, name: &'static str, default: Vector3<f64>) -> Result<Vector3<f64>> {
        Ok(self.array::<3>(name, "expected 3 numbers")?.map(Vector3::from).unwrap_or(default))
    }

    /// One number, or `None` when unset.
    pub fn scalar(&self, name: &'static str) -> Result<Option<f64>> {
        Ok(self.array::<1>(name, "expected 1 number")?.map(|a| a[0]))
    }

    /// `true`/`false` (MJCF booleans), or `None` when unset.
    pub fn boolean(&self, name: &'static str) -> Result<Option<bool>> {
        match self.get(name) {
            None => Ok(None),
            Some("true") => Ok(Some(true)),
            Some("false") => Ok(Some(false)),
            Some(v) => Err(self.bad(name, v, "expected true or false")),
        }
    }

    /// An unsigned integer (`contype`, `conaffinity`), or `default`.
    pub fn uint(&self, name: &'static str, default: u32) -> Result<u32> {
        match self.get(name) {
            None => Ok(default),
            Some(v) => v.trim().parse().map_err(|_| self.bad(name, v, "expected a non-negative integer")),
        }
    }
}
