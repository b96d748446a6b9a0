//! Typed exchange buffers ("lanes"): one per variable type, holding every value read from
//! units (`signals`) and every value written into units (`inputs`), plus the links that
//! copy one into the other. Sized once when the system is built; stepping only copies.

use crate::unit::{Unit, UnitResult};
use crate::value::{Value, ValueRef, VarType};
use std::ops::Range;

/// A value type that can travel through a lane.
pub trait Elem: Clone + Default + Send + 'static {
    /// The variable type this element type carries.
    const TYPE: VarType;
    /// The unit's typed getter for this type (`get_f64`, ...).
    fn get(unit: &mut dyn Unit, vrs: &[ValueRef], out: &mut [Self]) -> UnitResult<()>;
    /// The unit's typed setter for this type (`set_f64`, ...).
    fn set(unit: &mut dyn Unit, vrs: &[ValueRef], values: &[Self]) -> UnitResult<()>;
    /// `gain * x + offset` for numeric types; a plain copy otherwise.
    fn transfer(dst: &mut Self, src: &Self, scale: Option<(f64, f64)>);
    /// Elements of an owned value of this type, if it is one.
    fn from_value(v: &Value) -> Option<Vec<Self>>;
}

impl Elem for f64 {
    const TYPE: VarType = VarType::F64;
    fn get(u: &mut dyn Unit, vrs: &[ValueRef], out: &mut [f64]) -> UnitResult<()> {
        u.get_f64(vrs, out)
    }
    fn set(u: &mut dyn Unit, vrs: &[ValueRef], v: &[f64]) -> UnitResult<()> {
        u.set_f64(vrs, v)
    }
    #[inline]
    fn transfer(dst: &mut f64, src: &f64, scale: Option<(f64, f64)>) {
        *dst = match scale {
            Some((g, o)) => g * *src + o,
            None => *src,
        };
    }
    fn from_value(v: &Value) -> Option<Vec<f64>> {
        match v {
            Value::F64(x) => Some(x.clone()),
            _ => None,
        }
    }
}

impl Elem for i64 {
    const TYPE: VarType = VarType::I64;
    fn get(u: &mut dyn Unit, vrs: &[ValueRef], out: &mut [i64]) -> UnitResult<()> {
        u.get_i64(vrs, out)
    }
    fn set(u: &mut dyn Unit, vrs: &[ValueRef], v: &[i64]) -> UnitResult<()> {
        u.set_i64(vrs, v)
    }
    #[inline]
    fn transfer(dst: &mut i64, src: &i64, scale: Option<(f64, f64)>) {
        *dst = match scale {
            Some((g, o)) => (g * *src as f64 + o).round() as i64,
            None => *src,
        };
    }
    fn from_value(v: &Value) -> Option<Vec<i64>> {
        match v {
            Value::I64(x) => Some(x.clone()),
            _ => None,
        }
    }
}

macro_rules! plain_elem {
    ($t:ty, $ty:expr, $get:ident, $set:ident, $variant:ident) => {
        impl Elem for $t {
            const TYPE: VarType = $ty;
            fn get(u: &mut dyn Unit, vrs: &[ValueRef], out: &mut [$t]) -> UnitResult<()> {
                u.$get(vrs, out)
            }
            fn set(u: &mut dyn Unit, vrs: &[ValueRef], v: &[$t]) -> UnitResult<()> {
                u.$set(vrs, v)
            }
            #[inline]
            fn transfer(dst: &mut $t, src: &$t, _scale: Option<(f64, f64)>) {
                dst.clone_from(src);
            }
            fn from_value(v: &Value) -> Option<Vec<$t>> {
                match v {
                    Value::$variant(x) => Some(x.clone()),
                    _ => None,
                }
            }
        }
    };
}
plain_elem!(bool, VarType::Bool, get_bool, set_bool, Bool);
plain_elem!(String, VarType::Str, get_str, set_str, Str);
plain_elem!(Vec<u8>, VarType::Bytes, get_bytes, set_bytes, Bytes);

/// What one unit reads and writes in one lane.
#[derive(Clone, Debug, Default)]
pub struct UnitLane {
    /// The variables of this type read from the unit after each of its steps.
    pub read_vrs: Vec<ValueRef>,
    /// Where their elements land in `Lane::signals` (their summed element count long).
    pub read: Range<usize>,
    /// The inputs of this type the master sets before each of the unit's steps.
    pub write_vrs: Vec<ValueRef>,
    /// Where their elements sit in `Lane::inputs`.
    pub write: Range<usize>,
    /// Links into this unit: a range of `Lane::links` (sorted by destination unit).
    pub links: Range<usize>,
}

/// Copies `len` elements from `signals[src..]` to `inputs[dst..]`.
#[derive(Clone, Copy, Debug)]
pub struct Link {
    /// First element in `signals` (the source output).
    pub src: usize,
    /// First element in `inputs` (the destination input).
    pub dst: usize,
    /// Number of elements copied.
    pub len: usize,
    /// `(gain, offset)` of the connection, for f64 and i64: `dst = gain * src + offset`.
    pub scale: Option<(f64, f64)>,
}

/// All buffers of one type.
#[derive(Clone, Debug, Default)]
pub struct Lane<T: Elem> {
    /// Every value read from the units (outputs, and what recorders record).
    pub signals: Vec<T>,
    /// Every value written into the units (connected and event-driven inputs).
    pub inputs: Vec<T>,
    /// Per unit (by index in the master), what it reads and writes here.
    pub units: Vec<UnitLane>,
    /// The connections of this type, sorted by destination unit.
    pub links: Vec<Link>,
}

impl<T: Elem> Lane<T> {
    /// Reads unit `u`'s listed variables into `signals`.
    #[inline]
    pub fn read(&mut self, u: usize, unit: &mut dyn Unit) -> UnitResult<()> {
        let l = &self.units[u];
        if l.read_vrs.is_empty() {
            return Ok(());
        }
        T::get(unit, &l.read_vrs, &mut self.signals[l.read.clone()])
    }

    /// Moves the linked signals into unit `u`'s inputs and sets them on the unit.
    #[inline]
    pub fn write(&mut self, u: usize, unit: &mut dyn Unit) -> UnitResult<()> {
        let l = &self.units[u];
        if l.write_vrs.is_empty() {
            return Ok(());
        }
        for link in &self.links[l.links.clone()] {
            for k in 0..link.len {
                T::transfer(&mut self.inputs[link.dst + k], &self.signals[link.src + k], link.scale);
            }
        }
        T::set(unit, &l.write_vrs, &self.inputs[l.write.clone()])
    }
}

/// The five lanes.
#[derive(Clone, Debug, Default)]
pub struct Lanes {
    /// The f64 lane.
    pub f64: Lane<f64>,
    /// The i64 lane.
    pub i64: Lane<i64>,
    /// The bool lane.
    pub bool: Lane<bool>,
    /// The string lane.
    pub str: Lane<String>,
    /// The bytes lane.
    pub bytes: Lane<Vec<u8>>,
}

impl Lanes {
    /// Reads unit `u`'s outputs of every type into the signal buffers ([`Lane::read`]).
    pub fn read(&mut self, u: usize, unit: &mut dyn Unit) -> UnitResult<()> {
        self.f64.read(u, unit)?;
        self.i64.read(u, unit)?;
        self.bool.read(u, unit)?;
        self.str.read(u, unit)?;
        self.bytes.read(u, unit)
    }
    /// Copies the linked signals into unit `u`'s inputs and sets them, for every type
    /// ([`Lane::write`]).
    pub fn write(&mut self, u: usize, unit: &mut dyn Unit) -> UnitResult<()> {
        self.f64.write(u, unit)?;
        self.i64.write(u, unit)?;
        self.bool.write(u, unit)?;
        self.str.write(u, unit)?;
        self.bytes.write(u, unit)
    }
}

/// Saved signal and input buffers of every lane, for rollback and checkpoints.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct LanesSnapshot {
    f64: (Vec<f64>, Vec<f64>),
    i64: (Vec<i64>, Vec<i64>),
    bool: (Vec<bool>, Vec<bool>),
    str: (Vec<String>, Vec<String>),
    bytes: (Vec<Vec<u8>>, Vec<Vec<u8>>),
}

fn save_lane<T: Elem>(lane: &Lane<T>, into: &mut (Vec<T>, Vec<T>)) {
    into.0.clone_from(&lane.signals);
    into.1.clone_from(&lane.inputs);
}

fn restore_lane<T: Elem>(lane: &mut Lane<T>, from: &(Vec<T>, Vec<T>)) {
    lane.signals.clone_from(&from.0);
    lane.inputs.clone_from(&from.1);
}

impl Lanes {
    /// Copies all buffers into `s`, reusing its capacity.
    pub fn save(&self, s: &mut LanesSnapshot) {
        save_lane(&self.f64, &mut s.f64);
        save_lane(&self.i64, &mut s.i64);
        save_lane(&self.bool, &mut s.bool);
        save_lane(&self.str, &mut s.str);
        save_lane(&self.bytes, &mut s.bytes);
    }
    /// Puts back the buffers saved by [`Lanes::save`], reusing this lanes' capacity.
    pub fn restore(&mut self, s: &LanesSnapshot) {
        restore_lane(&mut self.f64, &s.f64);
        restore_lane(&mut self.i64, &s.i64);
        restore_lane(&mut self.bool, &s.bool);
        restore_lane(&mut self.str, &s.str);
        restore_lane(&mut self.bytes, &s.bytes);
    }
    /// Whether `s` has this lanes' buffer sizes (a snapshot of the same system).
    pub fn fits(&self, s: &LanesSnapshot) -> bool {
        fn same<T: Elem>(lane: &Lane<T>, b: &(Vec<T>, Vec<T>)) -> bool {
            lane.signals.len() == b.0.len() && lane.inputs.len() == b.1.len()
        }
        same(&self.f64, &s.f64)
            && same(&self.i64, &s.i64)
            && same(&self.bool, &s.bool)
            && same(&self.str, &s.str)
            && same(&self.bytes, &s.bytes)
    }
}
