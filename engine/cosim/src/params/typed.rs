//! Typed unit parameters: one struct per kind, read at once.
//!
//! A kind declares its parameters with [`typed_params!`](crate::typed_params): a struct whose
//! fields are the keys, each with its type, its default (a TOML value, as the system file
//! would write it; none: required; `None`: optional) and a one-line doc. The macro derives
//! serde's `Deserialize` (unknown keys refused, as `#[serde(deny_unknown_fields)]`) and
//! [`ParamDocs`], the list that `mimic describe KIND --parameters` and the docs' parameter
//! tables show, so that the accepted keys, their defaults and their documentation cannot drift
//! apart. A factory then reads everything with one call, [`Params::typed`], and checks ranges
//! and cross-field rules in a `validate` step of its own:
//!
//! ```
//! use mimic_cosim::{FilePath, ParamValue, Params};
//! mimic_cosim::typed_params! {
//!     /// The parameters of a planner.
//!     #[derive(Debug)]
//!     pub struct PlannerParams {
//!         /// reference trajectory, a CSV file (relative to the system file)
//!         pub reference: FilePath,
//!         /// constraint weight
//!         pub omega: f64 = 1e6,
//!         /// look-ahead samples
//!         pub window: usize = 10,
//!         /// optional seed
//!         pub seed: Option<u64> = None,
//!     }
//! }
//! let p = Params::from_pairs(&[("reference", ParamValue::Str("ref.csv".into())), ("window", ParamValue::Int(4))]);
//! let cfg: PlannerParams = p.typed().unwrap();
//! assert_eq!((cfg.omega, cfg.window, cfg.seed), (1e6, 4, None));
//! assert_eq!(cfg.reference.path(), std::path::Path::new("./ref.csv"));
//! let p = Params::from_pairs(&[("reference", ParamValue::Str("ref.csv".into())), ("windw", ParamValue::Int(4))]);
//! let e = p.typed::<PlannerParams>().unwrap_err().to_string();
//! assert_eq!(e, "unknown parameter 'windw'; this kind accepts: omega, reference, seed, window");
//! ```
//!
//! Errors are [`ParamError`]s naming the key, worded as those of the one-key accessors of
//! [`Params`]: a wrong type ("parameter 'gain' must be a number, got a string"), a missing
//! key ("parameter 'model' is required (its doc)"), an unknown key (listing the accepted
//! ones), a name outside an enum's variants ("expected one of ..."), a negative count and a
//! number that is not finite. The system-file loader reports them with the unit's line.

use super::{ParamError, ParamValue, Params};
use serde::de::{self, DeserializeOwned, DeserializeSeed, IntoDeserializer, MapAccess, SeqAccess, Visitor};
use std::collections::BTreeMap;
use std::fmt;
use std::path::{Path, PathBuf};

#[doc(hidden)]
pub use serde as __serde;

/// The newtype name by which [`Params::typed`] recognizes a [`FilePath`].
const FILE_PATH: &str = "mimic_cosim::FilePath";

/// A string parameter naming a file; [`Params::typed`] resolves it against the system file's
/// directory (as [`Params::path`] does).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FilePath(pub PathBuf);

impl FilePath {
    /// The (resolved) path.
    pub fn path(&self) -> &Path {
        &self.0
    }
    /// The path quoted, as parameter errors show a file: `"dir/file.csv"`.
    pub fn shown(&self) -> String {
        format!("\"{}\"", self.0.display())
    }
}

impl AsRef<Path> for FilePath {
    fn as_ref(&self) -> &Path {
        &self.0
    }
}

impl<'de> de::Deserialize<'de> for FilePath {
    fn deserialize<D: de::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = FilePath;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a file path string")
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<FilePath, E> {
                Ok(FilePath(PathBuf::from(v)))
            }
            fn visit_newtype_struct<D: de::Deserializer<'de>>(self, d: D) -> Result<FilePath, D::Error> {
                <String as de::Deserialize>::deserialize(d).map(|s| FilePath(PathBuf::from(s)))
            }
        }
        d.deserialize_newtype_struct(FILE_PATH, V)
    }
}

/// The default of a parameter, as documented.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ParamDefault {
    /// The key must be given.
    Required,
    /// The key may be left out (the unit then does without).
    Optional,
    /// The default, as TOML text (what a system file would write).
    Value(&'static str),
}

impl fmt::Display for ParamDefault {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        match self {
            ParamDefault::Required => f.write_str("required"),
            ParamDefault::Optional => f.write_str("optional"),
            ParamDefault::Value(v) => f.write_str(v),
        }
    }
}

/// One parameter of a kind: key, type, default and a one-line doc.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ParamDoc {
    /// The key in the system file.
    pub key: &'static str,
    /// What the value must be ("number", "integer >= 0", "one of: a, b", "file path", ...).
    pub ty: String,
    /// The default.
    pub default: ParamDefault,
    /// What the parameter does.
    pub doc: &'static str,
}

/// The parameter list of a parameter struct (implemented by [`typed_params!`](crate::typed_params)).
pub trait ParamDocs {
    /// Every key, in declaration order.
    fn param_docs() -> Vec<ParamDoc>;
}

/// A parameter list as a Markdown table (`| key | type | default | meaning |`), one line per
/// key; what `mimic describe KIND --parameters` prints and the docs' parameter tables hold.
pub fn table(docs: &[ParamDoc]) -> String {
    let cell = |s: &str| s.replace('|', "\\|");
    let mut out = String::from("| key | type | default | meaning |\n|---|---|---|---|\n");
    for d in docs {
        let default = match d.default {
            ParamDefault::Value(v) => format!("`{}`", cell(v)),
            other => other.to_string(),
        };
        out.push_str(&format!("| `{}` | {} | {} | {} |\n", d.key, cell(&d.ty), default, cell(d.doc)));
    }
    out
}

impl Params {
    /// Reads all parameters at once into `T` (see the [module documentation](self)): values
    /// convert as with the one-key accessors ([`FilePath`]s resolve against the system file's
    /// directory, integers are numbers too, a single value is a one-element array), and a
    /// missing, unknown or ill-typed key is a [`ParamError`] naming it. Every key counts as
    /// read (unknown ones are refused here).
    pub fn typed<T: DeserializeOwned + ParamDocs>(&self) -> Result<T, ParamError> {
        let docs = T::param_docs();
        {
            let mut read = self.read.borrow_mut();
            read.extend(self.map.keys().cloned());
            read.extend(docs.iter().map(|d| d.key.to_string()));
        }
        T::deserialize(MapDe { map: &self.map, base_dir: &self.base_dir }).map_err(|e| match e.unkeyed("") {
            ParamError::Missing { key, .. } => {
                let what = docs.iter().find(|d| d.key == key).map_or("no default", |d| d.doc);
                ParamError::Missing { key, what }
            }
            other => other,
        })
    }
}

impl ParamError {
    /// `parameter 'key' = value: reason`, the error of a value out of range.
    pub fn invalid(key: &str, value: impl ToString, reason: impl ToString) -> ParamError {
        ParamError::Invalid { key: key.into(), value: value.to_string(), reason: reason.to_string() }
    }
}

/// `Ok` when `x > 0`, else `parameter 'key' = x: must be > 0` (as [`Params::positive_or`]).
pub fn positive(key: &str, x: f64) -> Result<(), ParamError> {
    if x > 0.0 { Ok(()) } else { Err(ParamError::invalid(key, x, "must be > 0")) }
}

/// What a type deserializes from, for [`ParamDoc::ty`] ("number", "array of numbers", "one of:
/// a, b", ...), found by asking its `Deserialize` implementation.
pub fn type_of<T: DeserializeOwned>() -> String {
    match T::deserialize(Probe) {
        Err(Found(s)) => s,
        Ok(_) => "value".into(),
    }
}

/// The default of `key` from its TOML text (the [`typed_params!`](crate::typed_params)
/// default), converted like a value of the system file.
#[doc(hidden)]
pub fn default_value<T: DeserializeOwned>(key: &str, text: &str) -> Result<T, String> {
    let value = toml::from_str::<BTreeMap<String, ParamValue>>(&format!("v = {text}"))
        .ok()
        .and_then(|mut m| m.remove("v"))
        .ok_or_else(|| format!("the default of '{key}' ({text}) is not a TOML value"))?;
    T::deserialize(ValueDe { key, value: &value, whole: &value, base_dir: Path::new(""), in_array: false })
        .map_err(|e| format!("the default of '{key}': {}", e.unkeyed(key)))
}

/// Declares a kind's parameter struct: its fields are the keys, each with a doc comment (the
/// one-line doc of `mimic describe KIND --parameters`), a type and optionally a default: a
/// TOML value written as one token (`0.5`, `1e-4`, `"compensated"`, `[0.1, 0.05]`, `true`;
/// not a negative number, which is two), or `None` for an optional `Option<_>` field; without
/// a default the key is required.
///
/// Generates the struct, its `Deserialize` (unknown keys refused; defaults filled in) and its
/// [`ParamDocs`](crate::ParamDocs). Read it with [`Params::typed`](crate::Params::typed); see
/// the [`typed`](crate::params::typed) module for an example.
#[macro_export]
macro_rules! typed_params {
    (
        $(#[$meta:meta])*
        $vis:vis struct $name:ident {
            $(
                $(#[doc = $doc:literal])+
                $fvis:vis $field:ident : $ty:ty $(= $default:tt)?
            ),* $(,)?
        }
    ) => {
        $(#[$meta])*
        $vis struct $name {
            $( $(#[doc = $doc])+ $fvis $field: $ty, )*
        }

        impl<'de> $crate::params::typed::__serde::Deserialize<'de> for $name {
            fn deserialize<D>(deserializer: D) -> ::core::result::Result<Self, D::Error>
            where
                D: $crate::params::typed::__serde::Deserializer<'de>,
            {
                #[derive($crate::params::typed::__serde::Deserialize)]
                #[serde(crate = "mimic_cosim::params::typed::__serde", deny_unknown_fields)]
                struct Raw {
                    $( $field: ::core::option::Option<$ty>, )*
                }
                let raw = <Raw as $crate::params::typed::__serde::Deserialize>::deserialize(deserializer)?;
                ::core::result::Result::Ok($name {
                    $( $field: match raw.$field {
                        ::core::option::Option::Some(v) => v,
                        ::core::option::Option::None => $crate::typed_params!(@absent $field, $ty $(, $default)?),
                    }, )*
                })
            }
        }

        impl $crate::params::typed::ParamDocs for $name {
            fn param_docs() -> ::std::vec::Vec<$crate::params::typed::ParamDoc> {
                ::std::vec![ $( $crate::params::typed::ParamDoc {
                    key: ::core::stringify!($field),
                    ty: $crate::params::typed::type_of::<$ty>(),
                    default: $crate::typed_params!(@default $($default)?),
                    doc: ::core::concat!($($doc),+).trim_ascii(),
                }, )* ]
            }
        }
    };
    (@absent $field:ident, $ty:ty) => {
        return ::core::result::Result::Err($crate::params::typed::__serde::de::Error::missing_field(::core::stringify!($field)))
    };
    (@absent $field:ident, $ty:ty, None) => {
        ::core::option::Option::None
    };
    (@absent $field:ident, $ty:ty, $default:tt) => {
        match $crate::params::typed::default_value::<$ty>(::core::stringify!($field), ::core::stringify!($default)) {
            ::core::result::Result::Ok(v) => v,
            ::core::result::Result::Err(e) => return ::core::result::Result::Err($crate::params::typed::__serde::de::Error::custom(e)),
        }
    };
    (@default) => {
        $crate::params::typed::ParamDefault::Required
    };
    (@default None) => {
        $crate::params::typed::ParamDefault::Optional
    };
    (@default $default:tt) => {
        $crate::params::typed::ParamDefault::Value(::core::stringify!($default))
    };
}

// ---- the deserializer over a unit's parameter map ----

/// A deserialization error: a finished [`ParamError`], or one raised by serde's own checks
/// (enum variants, integer ranges) before the key is known.
#[derive(Debug)]
enum DeError {
    Param(ParamError),
    Keyless { value: Option<String>, reason: String },
}

impl DeError {
    /// The [`ParamError`], naming `key` (with the value `shown`) where serde did not.
    fn keyed(self, key: &str, shown: &ParamValue) -> DeError {
        match self {
            DeError::Keyless { value, reason } => {
                DeError::Param(ParamError::Invalid { key: key.into(), value: value.unwrap_or_else(|| show(shown)), reason })
            }
            e => e,
        }
    }
    fn unkeyed(self, key: &str) -> ParamError {
        match self {
            DeError::Param(e) => e,
            DeError::Keyless { value: Some(value), reason } => ParamError::Invalid { key: key.into(), value, reason },
            DeError::Keyless { value: None, reason } if key.is_empty() => ParamError::Other(reason),
            DeError::Keyless { value: None, reason } => ParamError::Other(format!("parameter '{key}': {reason}")),
        }
    }
}

impl fmt::Display for DeError {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        match self {
            DeError::Param(e) => e.fmt(f),
            DeError::Keyless { reason, .. } => f.write_str(reason),
        }
    }
}

impl std::error::Error for DeError {}

impl de::Error for DeError {
    fn custom<M: fmt::Display>(msg: M) -> Self {
        DeError::Keyless { value: None, reason: msg.to_string() }
    }
    fn invalid_type(unexp: de::Unexpected, exp: &dyn de::Expected) -> Self {
        DeError::Keyless { value: None, reason: format!("expected {exp}, got {unexp}") }
    }
    fn invalid_value(unexp: de::Unexpected, exp: &dyn de::Expected) -> Self {
        DeError::Keyless { value: None, reason: format!("{unexp} is out of range, expected {exp}") }
    }
    fn unknown_variant(variant: &str, expected: &'static [&'static str]) -> Self {
        DeError::Keyless { value: Some(format!("\"{variant}\"")), reason: format!("expected one of {}", expected.join(", ")) }
    }
    fn unknown_field(field: &str, expected: &'static [&'static str]) -> Self {
        let mut accepted = expected.to_vec();
        accepted.sort_unstable();
        DeError::Param(ParamError::Unknown { key: field.into(), accepted: accepted.join(", ") })
    }
    fn missing_field(field: &'static str) -> Self {
        DeError::Param(ParamError::Missing { key: field.into(), what: "" })
    }
}

/// A value as parameter errors show it: numbers plain, strings quoted, arrays in brackets.
fn show(v: &ParamValue) -> String {
    match v {
        ParamValue::Bool(b) => b.to_string(),
        ParamValue::Int(i) => i.to_string(),
        ParamValue::Float(x) => x.to_string(),
        ParamValue::Str(s) => format!("\"{s}\""),
        ParamValue::Array(items) => format!("[{}]", items.iter().map(show).collect::<Vec<_>>().join(", ")),
    }
}

struct MapDe<'a> {
    map: &'a BTreeMap<String, ParamValue>,
    base_dir: &'a Path,
}

impl<'de> de::Deserializer<'de> for MapDe<'_> {
    type Error = DeError;
    fn deserialize_any<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, DeError> {
        visitor.visit_map(MapAcc { iter: self.map.iter(), current: None, base_dir: self.base_dir })
    }
    serde::forward_to_deserialize_any! {
        bool i8 i16 i32 i64 i128 u8 u16 u32 u64 u128 f32 f64 char str string bytes byte_buf option unit
        unit_struct newtype_struct seq tuple tuple_struct map struct enum identifier ignored_any
    }
}

struct MapAcc<'a> {
    iter: std::collections::btree_map::Iter<'a, String, ParamValue>,
    current: Option<(&'a str, &'a ParamValue)>,
    base_dir: &'a Path,
}

impl<'de> MapAccess<'de> for MapAcc<'_> {
    type Error = DeError;
    fn next_key_seed<K: DeserializeSeed<'de>>(&mut self, seed: K) -> Result<Option<K::Value>, DeError> {
        match self.iter.next() {
            None => Ok(None),
            Some((k, v)) => {
                self.current = Some((k.as_str(), v));
                seed.deserialize(k.as_str().into_deserializer()).map(Some)
            }
        }
    }
    fn next_value_seed<S: DeserializeSeed<'de>>(&mut self, seed: S) -> Result<S::Value, DeError> {
        let (key, value) = self.current.take().ok_or_else(|| de::Error::custom("a value without its key"))?;
        seed.deserialize(ValueDe { key, value, whole: value, base_dir: self.base_dir, in_array: false }).map_err(|e| e.keyed(key, value))
    }
}

/// One parameter's value (or an element of it, `in_array`).
struct ValueDe<'a> {
    key: &'a str,
    value: &'a ParamValue,
    /// The whole parameter value, for messages about an element.
    whole: &'a ParamValue,
    base_dir: &'a Path,
    in_array: bool,
}

impl ValueDe<'_> {
    fn wrong(&self, expected: &'static str) -> DeError {
        let expected = if !self.in_array {
            expected
        } else {
            match expected {
                "a number" => "an array of numbers",
                "an integer" => "an array of integers",
                "a boolean" => "an array of booleans",
                "a string" => "an array of strings",
                "a file path string" => "an array of file path strings",
                _ => "an array",
            }
        };
        DeError::Param(ParamError::WrongType { key: self.key.into(), expected, got: self.value.kind() })
    }
    fn invalid(&self, reason: &str) -> DeError {
        DeError::Param(ParamError::invalid(self.key, show(self.whole), reason))
    }
    fn number(&self) -> Result<f64, DeError> {
        match *self.value {
            ParamValue::Float(x) if x.is_finite() => Ok(x),
            ParamValue::Float(x) if !self.in_array => Err(DeError::Param(ParamError::invalid(self.key, x, "not finite"))),
            ParamValue::Float(_) => Err(self.invalid("not finite")),
            ParamValue::Int(i) => Ok(i as f64),
            _ => Err(self.wrong("a number")),
        }
    }
    fn integer(&self) -> Result<i64, DeError> {
        match *self.value {
            ParamValue::Int(i) => Ok(i),
            _ => Err(self.wrong("an integer")),
        }
    }
    fn count(&self) -> Result<u64, DeError> {
        let i = self.integer()?;
        u64::try_from(i).map_err(|_| {
            if self.in_array { self.invalid("must be >= 0") } else { DeError::Param(ParamError::invalid(self.key, i, "must be >= 0")) }
        })
    }
    fn text(&self) -> Result<&str, DeError> {
        match self.value {
            ParamValue::Str(s) => Ok(s),
            _ => Err(self.wrong("a string")),
        }
    }
}

impl<'de> de::Deserializer<'de> for ValueDe<'_> {
    type Error = DeError;
    fn deserialize_any<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, DeError> {
        match self.value {
            ParamValue::Bool(b) => visitor.visit_bool(*b),
            ParamValue::Int(i) => visitor.visit_i64(*i),
            ParamValue::Float(_) => visitor.visit_f64(self.number()?),
            ParamValue::Str(s) => visitor.visit_str(s),
            ParamValue::Array(_) => self.deserialize_seq(visitor),
        }
    }
    fn deserialize_bool<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, DeError> {
        match self.value {
            ParamValue::Bool(b) => visitor.visit_bool(*b),
            _ => Err(self.wrong("a boolean")),
        }
    }
    fn deserialize_i8<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, DeError> {
        visitor.visit_i64(self.integer()?)
    }
    fn deserialize_i16<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, DeError> {
        visitor.visit_i64(self.integer()?)
    }
    fn deserialize_i32<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, DeError> {
        visitor.visit_i64(self.integer()?)
    }
    fn deserialize_i64<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, DeError> {
        visitor.visit_i64(self.integer()?)
    }
    fn deserialize_u8<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, DeError> {
        visitor.visit_u64(self.count()?)
    }
    fn deserialize_u16<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, DeError> {
        visitor.visit_u64(self.count()?)
    }
    fn deserialize_u32<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, DeError> {
        visitor.visit_u64(self.count()?)
    }
    fn deserialize_u64<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, DeError> {
        visitor.visit_u64(self.count()?)
    }
    fn deserialize_f32<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, DeError> {
        visitor.visit_f64(self.number()?)
    }
    fn deserialize_f64<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, DeError> {
        visitor.visit_f64(self.number()?)
    }
    fn deserialize_char<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, DeError> {
        visitor.visit_str(self.text()?)
    }
    fn deserialize_str<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, DeError> {
        visitor.visit_str(self.text()?)
    }
    fn deserialize_string<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, DeError> {
        visitor.visit_str(self.text()?)
    }
    fn deserialize_identifier<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, DeError> {
        visitor.visit_str(self.text()?)
    }
    fn deserialize_option<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, DeError> {
        visitor.visit_some(self)
    }
    fn deserialize_newtype_struct<V: Visitor<'de>>(self, name: &'static str, visitor: V) -> Result<V::Value, DeError> {
        if name != FILE_PATH {
            return visitor.visit_newtype_struct(self);
        }
        let ParamValue::Str(s) = self.value else {
            return Err(self.wrong("a file path string"));
        };
        let path = self.base_dir.join(s);
        match path.to_str() {
            Some(p) => visitor.visit_str(p),
            None => Err(DeError::Param(ParamError::invalid(
                self.key,
                format!("\"{}\"", path.display()),
                "the resolved path is not valid UTF-8",
            ))),
        }
    }
    /// An array; a single value is an array of one (as [`Params::f64_vec_or`]).
    fn deserialize_seq<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, DeError> {
        let items = match self.value {
            ParamValue::Array(items) => items.as_slice(),
            one => std::slice::from_ref(one),
        };
        visitor.visit_seq(SeqAcc { items: items.iter(), key: self.key, whole: self.whole, base_dir: self.base_dir })
    }
    fn deserialize_tuple<V: Visitor<'de>>(self, _len: usize, visitor: V) -> Result<V::Value, DeError> {
        self.deserialize_seq(visitor)
    }
    fn deserialize_tuple_struct<V: Visitor<'de>>(self, _name: &'static str, _len: usize, visitor: V) -> Result<V::Value, DeError> {
        self.deserialize_seq(visitor)
    }
    fn deserialize_enum<V: Visitor<'de>>(
        self,
        _name: &'static str,
        _variants: &'static [&'static str],
        visitor: V,
    ) -> Result<V::Value, DeError> {
        visitor.visit_enum(self.text()?.into_deserializer())
    }
    fn deserialize_map<V: Visitor<'de>>(self, _visitor: V) -> Result<V::Value, DeError> {
        Err(self.wrong("a table"))
    }
    fn deserialize_struct<V: Visitor<'de>>(
        self,
        _name: &'static str,
        _fields: &'static [&'static str],
        _visitor: V,
    ) -> Result<V::Value, DeError> {
        Err(self.wrong("a table"))
    }
    fn deserialize_ignored_any<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, DeError> {
        visitor.visit_unit()
    }
    serde::forward_to_deserialize_any! { i128 u128 bytes byte_buf unit unit_struct }
}

struct SeqAcc<'a> {
    items: std::slice::Iter<'a, ParamValue>,
    key: &'a str,
    whole: &'a ParamValue,
    base_dir: &'a Path,
}

impl<'de> SeqAccess<'de> for SeqAcc<'_> {
    type Error = DeError;
    fn next_element_seed<S: DeserializeSeed<'de>>(&mut self, seed: S) -> Result<Option<S::Value>, DeError> {
        match self.items.next() {
            None => Ok(None),
            Some(value) => {
                seed.deserialize(ValueDe { key: self.key, value, whole: self.whole, base_dir: self.base_dir, in_array: true }).map(Some)
            }
        }
    }
    fn size_hint(&self) -> Option<usize> {
        Some(self.items.len())
    }
}

// ---- the type probe of `type_of` ----

/// Carries the description a [`Probe`] found.
#[derive(Debug)]
struct Found(String);

impl fmt::Display for Found {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for Found {}

impl de::Error for Found {
    fn custom<M: fmt::Display>(_msg: M) -> Self {
        Found("value".into())
    }
}

/// A deserializer that answers the first request of a `Deserialize` implementation with
/// what it asked for.
struct Probe;

fn found<T>(what: &str) -> Result<T, Found> {
    Err(Found(what.into()))
}

impl<'de> de::Deserializer<'de> for Probe {
    type Error = Found;
    fn deserialize_any<V: Visitor<'de>>(self, _visitor: V) -> Result<V::Value, Found> {
        found("value")
    }
    fn deserialize_bool<V: Visitor<'de>>(self, _visitor: V) -> Result<V::Value, Found> {
        found("boolean")
    }
    fn deserialize_i8<V: Visitor<'de>>(self, _visitor: V) -> Result<V::Value, Found> {
        found("integer")
    }
    fn deserialize_i16<V: Visitor<'de>>(self, _visitor: V) -> Result<V::Value, Found> {
        found("integer")
    }
    fn deserialize_i32<V: Visitor<'de>>(self, _visitor: V) -> Result<V::Value, Found> {
        found("integer")
    }
    fn deserialize_i64<V: Visitor<'de>>(self, _visitor: V) -> Result<V::Value, Found> {
        found("integer")
    }
    fn deserialize_u8<V: Visitor<'de>>(self, _visitor: V) -> Result<V::Value, Found> {
        found("integer >= 0")
    }
    fn deserialize_u16<V: Visitor<'de>>(self, _visitor: V) -> Result<V::Value, Found> {
        found("integer >= 0")
    }
    fn deserialize_u32<V: Visitor<'de>>(self, _visitor: V) -> Result<V::Value, Found> {
        found("integer >= 0")
    }
    fn deserialize_u64<V: Visitor<'de>>(self, _visitor: V) -> Result<V::Value, Found> {
        found("integer >= 0")
    }
    fn deserialize_f32<V: Visitor<'de>>(self, _visitor: V) -> Result<V::Value, Found> {
        found("number")
    }
    fn deserialize_f64<V: Visitor<'de>>(self, _visitor: V) -> Result<V::Value, Found> {
        found("number")
    }
    fn deserialize_char<V: Visitor<'de>>(self, _visitor: V) -> Result<V::Value, Found> {
        found("string")
    }
    fn deserialize_str<V: Visitor<'de>>(self, _visitor: V) -> Result<V::Value, Found> {
        found("string")
    }
    fn deserialize_string<V: Visitor<'de>>(self, _visitor: V) -> Result<V::Value, Found> {
        found("string")
    }
    fn deserialize_option<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Found> {
        visitor.visit_some(self)
    }
    fn deserialize_newtype_struct<V: Visitor<'de>>(self, name: &'static str, visitor: V) -> Result<V::Value, Found> {
        if name == FILE_PATH { found("file path") } else { visitor.visit_newtype_struct(self) }
    }
    fn deserialize_seq<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Found> {
        struct One;
        impl<'de> SeqAccess<'de> for One {
            type Error = Found;
            fn next_element_seed<S: DeserializeSeed<'de>>(&mut self, seed: S) -> Result<Option<S::Value>, Found> {
                let Err(Found(inner)) = seed.deserialize(Probe) else { return found("array") };
                let plural = match inner.as_str() {
                    "number" => "numbers".to_string(),
                    "integer" => "integers".into(),
                    "integer >= 0" => "integers >= 0".into(),
                    "string" => "strings".into(),
                    "boolean" => "booleans".into(),
                    "file path" => "file paths".into(),
                    other => format!("({other})"),
                };
                Err(Found(format!("array of {plural}")))
            }
        }
        visitor.visit_seq(One)
    }
    fn deserialize_tuple<V: Visitor<'de>>(self, _len: usize, visitor: V) -> Result<V::Value, Found> {
        self.deserialize_seq(visitor)
    }
    fn deserialize_enum<V: Visitor<'de>>(
        self,
        _name: &'static str,
        variants: &'static [&'static str],
        _visitor: V,
    ) -> Result<V::Value, Found> {
        found(&format!("one of: {}", variants.join(", ")))
    }
    serde::forward_to_deserialize_any! {
        i128 u128 bytes byte_buf unit unit_struct tuple_struct map struct identifier ignored_any
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, Clone, Copy, PartialEq, serde::Deserialize)]
    #[serde(rename_all = "snake_case")]
    enum Mode {
        Fast,
        Exact,
    }

    crate::typed_params! {
        /// Every kind of field.
        #[derive(Debug, Clone, PartialEq)]
        struct Sample {
            /// a file
            file: FilePath,
            /// a weight
            omega: f64 = 1e6,
            /// a count
            window: usize = 10,
            /// a switch
            on: bool = true,
            /// a mode
            mode: Mode = "fast",
            /// two lengths
            lengths: Vec<f64> = [0.1, 0.05],
            /// a name
            name: String = "",
            /// a second file, optional
            extra: Option<FilePath> = None,
            /// a signed integer
            offset: i64 = 3,
        }
    }

    fn params(text: &str) -> Params {
        let map: BTreeMap<String, ParamValue> = toml::from_str(text).expect("TOML");
        Params::new(map, PathBuf::from("/base"))
    }

    fn read(text: &str) -> Result<Sample, String> {
        params(text).typed::<Sample>().map_err(|e| e.to_string())
    }

    #[test]
    fn fills_defaults_and_resolves_files() {
        let s = read("file = \"a.csv\"\nwindow = 4\nomega = 2\nlengths = 0.3\nextra = \"b.xml\"").unwrap();
        assert_eq!(s.file.path(), Path::new("/base/a.csv"));
        assert_eq!(s.extra, Some(FilePath(PathBuf::from("/base/b.xml"))));
        assert_eq!((s.omega, s.window, s.on, s.mode, s.offset), (2.0, 4, true, Mode::Fast, 3));
        assert_eq!(s.lengths, vec![0.3]);
        let s = read("file = \"a.csv\"").unwrap();
        assert_eq!((s.omega, s.lengths.clone(), s.name.as_str(), s.extra), (1e6, vec![0.1, 0.05], "", None));
        let p = params("file = \"a.csv\"\nmode = \"exact\"");
        assert_eq!(p.typed::<Sample>().unwrap().mode, Mode::Exact);
        assert!(p.unread().is_empty());
        assert!(p.asked().contains(&"omega".to_string()));
    }

    #[test]
    fn errors_name_the_key_as_the_accessors_do() {
        let f = "file = \"a.csv\"\n";
        assert_eq!(read(&format!("{f}omega = \"x\"")).unwrap_err(), "parameter 'omega' must be a number, got a string");
        assert_eq!(read(&format!("{f}window = 1.5")).unwrap_err(), "parameter 'window' must be an integer, got a float");
        assert_eq!(read(&format!("{f}window = -1")).unwrap_err(), "parameter 'window' = -1: must be >= 0");
        assert_eq!(read(&format!("{f}on = 1")).unwrap_err(), "parameter 'on' must be a boolean, got an integer");
        assert_eq!(read(&format!("{f}name = 1")).unwrap_err(), "parameter 'name' must be a string, got an integer");
        assert_eq!(read(&format!("{f}omega = inf")).unwrap_err(), "parameter 'omega' = inf: not finite");
        assert_eq!(read(&format!("{f}lengths = [1, \"a\"]")).unwrap_err(), "parameter 'lengths' must be an array of numbers, got a string");
        assert_eq!(read(&format!("{f}lengths = [1, nan]")).unwrap_err(), "parameter 'lengths' = [1, NaN]: not finite");
        assert_eq!(read(&format!("{f}mode = \"slow\"")).unwrap_err(), "parameter 'mode' = \"slow\": expected one of fast, exact");
        assert_eq!(read(&format!("{f}mode = 2")).unwrap_err(), "parameter 'mode' must be a string, got an integer");
        assert_eq!(read("file = 3").unwrap_err(), "parameter 'file' must be a file path string, got an integer");
        assert_eq!(read("omega = 1.0").unwrap_err(), "parameter 'file' is required (a file)");
        assert_eq!(
            read(&format!("{f}windw = 3")).unwrap_err(),
            "unknown parameter 'windw'; this kind accepts: extra, file, lengths, mode, name, offset, omega, on, window"
        );
    }

    #[test]
    fn documents_keys_types_and_defaults() {
        let docs = Sample::param_docs();
        let row = |k: &str| docs.iter().find(|d| d.key == k).unwrap().clone();
        assert_eq!(docs.len(), 9);
        assert_eq!(row("file"), ParamDoc { key: "file", ty: "file path".into(), default: ParamDefault::Required, doc: "a file" });
        assert_eq!((row("omega").ty, row("omega").default), ("number".into(), ParamDefault::Value("1e6")));
        assert_eq!((row("window").ty.as_str(), row("offset").ty.as_str(), row("on").ty.as_str()), ("integer >= 0", "integer", "boolean"));
        assert_eq!((row("mode").ty, row("mode").default), ("one of: fast, exact".into(), ParamDefault::Value("\"fast\"")));
        assert_eq!((row("lengths").ty, row("lengths").default), ("array of numbers".into(), ParamDefault::Value("[0.1, 0.05]")));
        assert_eq!((row("extra").ty, row("extra").default), ("file path".into(), ParamDefault::Optional));
        let t = table(&docs);
        assert!(
            t.starts_with("| key | type | default | meaning |\n|---|---|---|---|\n| `file` | file path | required | a file |\n"),
            "{t}"
        );
        assert!(t.contains("| `mode` | one of: fast, exact | `\"fast\"` | a mode |"), "{t}");
    }
}
