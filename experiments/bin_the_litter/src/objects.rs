//! The carried objects of bin-the-litter as mocap positions (see the unit's documentation for
//! the simplification): grasp captures the object-to-hand offset from the measured hands,
//! the object follows while held, and is set down / emptied at release.

use super::plan::Scene;
use mimic_cosim::description::{DescriptionBuilder, VarSpec};
use mimic_cosim::store::VarStore;
use mimic_cosim::{Value, ValueRef, VarType};

/// Where an object body that is not in this run is parked (below the floor).
pub const HIDDEN: [f64; 3] = [0.0, 2.0, -1.0];

/// Value references of the objects.
pub struct ObjectVars {
    pub l_hand: ValueRef,
    pub r_hand: ValueRef,
    pub bin_pos: ValueRef,
    pub bag_pos: ValueRef,
    pub book_pos: ValueRef,
    pub stand_pos: ValueRef,
    bin_offset: ValueRef,
    bag_offset: ValueRef,
    held: ValueRef,
}

/// Start positions of the bodies (mocap body origins: the bin's at its bottom centre, the
/// bag's, book's and stand's at their centres).
pub struct Objects {
    bin0: [f64; 3],
    bag0: [f64; 3],
    book: [f64; 3],
    stand: [f64; 3],
    table_z: f64,
    /// The bag's centre inside the bin, relative to the bin's origin.
    bag_in_bin: [f64; 3],
}

impl Objects {
    pub fn new(s: &Scene, table_z: f64, adapted: bool, raise: f64) -> Objects {
        let bottom = |grip: [f64; 3]| [grip[0] + s.bin_offset[0], grip[1] + s.bin_offset[1], grip[2] + s.bin_offset[2] - s.bin_half[2]];
        let lift = if adapted { raise } else { 0.0 };
        let bag0 = [0.5 * (s.bag_l[0] + s.bag_r[0]), 0.5 * (s.bag_l[1] + s.bag_r[1]), 0.5 * (s.bag_l[2] + s.bag_r[2]) + lift];
        // the bag's stand: a box from the table top to under the raised bag
        let stand = if adapted && raise > 0.0 { [bag0[0], bag0[1], table_z + 0.5 * (bag0[2] - 0.08 - table_z)] } else { HIDDEN };
        Objects {
            bin0: bottom(s.handle_stand),
            bag0,
            book: if adapted { s.book_center } else { HIDDEN },
            stand,
            table_z,
            bag_in_bin: [0.0, 0.0, 0.09],
        }
    }

    /// Declares inputs (measured hands) and outputs (mocap positions).
    pub fn declare(&self, b: &mut DescriptionBuilder) -> ObjectVars {
        let input = |b: &mut DescriptionBuilder, n: &str| {
            b.var(VarSpec::input(n, VarType::F64).dims(&[3]).unit("m").start(Value::F64(vec![0.0; 3])).describe("measured hand position"))
        };
        let out = |b: &mut DescriptionBuilder, n: &str, p: [f64; 3], d: &str| {
            b.var(VarSpec::output(n, VarType::F64).dims(&[3]).unit("m").start(Value::F64(p.to_vec())).describe(d))
        };
        let local = |b: &mut DescriptionBuilder, n: &str| b.var(VarSpec::local(n, VarType::F64).dims(&[3]).start(Value::F64(vec![0.0; 3])));
        ObjectVars {
            l_hand: input(b, "l_hand"),
            r_hand: input(b, "r_hand"),
            bin_pos: out(b, "bin_pos", self.bin0, "bin (bottom centre)"),
            bag_pos: out(b, "bag_pos", self.bag0, "bag centre"),
            book_pos: out(b, "book_pos", self.book, "book centre (hidden in the imitation run)"),
            stand_pos: out(b, "stand_pos", self.stand, "the raised bag's stand (hidden in the imitation run)"),
            bin_offset: local(b, "bin_grasp_offset"),
            bag_offset: local(b, "bag_grasp_offset"),
            held: b.var(VarSpec::local("held", VarType::I64).start(Value::I64(vec![0]))),
        }
    }

    pub fn reset(&self, st: &mut VarStore, v: &ObjectVars) {
        st.f64s_mut(v.bin_pos).copy_from_slice(&self.bin0);
        st.f64s_mut(v.bag_pos).copy_from_slice(&self.bag0);
        st.f64s_mut(v.book_pos).copy_from_slice(&self.book);
        st.f64s_mut(v.stand_pos).copy_from_slice(&self.stand);
        st.put_i64(v.held, 0);
    }

    /// Grasp, carry, release for the planned phase `ph`. No allocation.
    pub fn update(&self, st: &mut VarStore, v: &ObjectVars, ph: i64) {
        let held = st.i64(v.held);
        let mut l = [0.0; 3];
        let mut r = [0.0; 3];
        l.copy_from_slice(st.f64s(v.l_hand));
        r.copy_from_slice(st.f64s(v.r_hand));
        let mid = [0.5 * (l[0] + r[0]), 0.5 * (l[1] + r[1]), 0.5 * (l[2] + r[2])];
        if ph == 1 && held != 1 {
            let mut off = [0.0; 3];
            for k in 0..3 {
                off[k] = st.f64s(v.bin_pos)[k] - l[k];
            }
            st.f64s_mut(v.bin_offset).copy_from_slice(&off);
        }
        if ph == 2 && held != 2 {
            let mut off = [0.0; 3];
            for k in 0..3 {
                off[k] = st.f64s(v.bag_pos)[k] - mid[k];
            }
            st.f64s_mut(v.bag_offset).copy_from_slice(&off);
        }
        if ph == 1 {
            for k in 0..3 {
                let o = st.f64s(v.bin_offset)[k];
                st.f64s_mut(v.bin_pos)[k] = l[k] + o;
            }
        } else if held == 1 {
            st.f64s_mut(v.bin_pos)[2] = self.table_z; // set down on the table
        }
        if ph == 2 {
            for k in 0..3 {
                let o = st.f64s(v.bag_offset)[k];
                st.f64s_mut(v.bag_pos)[k] = mid[k] + o;
            }
        } else if held == 2 {
            for k in 0..3 {
                let b = st.f64s(v.bin_pos)[k];
                st.f64s_mut(v.bag_pos)[k] = b + self.bag_in_bin[k]; // emptied into the bin
            }
        }
        st.put_i64(v.held, ph);
    }
}
