//! What the planner tells the physics about the objects, and how it closes the hand loop.
//!
//! The bin, the bag and the book are dynamic MuJoCo bodies (`py-sims/models/scene_bin_litter.xml`);
//! the planner never moves them. It *requests* the grasps: `bin_grasp` (the left hand's weld to
//! the bin) from `grasp_lead` seconds before the planned grasp instant to the planned release,
//! `bag_grasp` (both hands' welds to the bag) likewise. The MuJoCo unit closes a requested weld
//! only once the hand site is within its tolerance of the grip site (measured in MuJoCo) and
//! opens it when the request ends, so a grasp the hand does not reach is not made.
//!
//! Hand commands: `l_command = l_target + c_l` with the integral correction
//! `c_{k+1} = clip(c_k + k_c dt e_k, c_max)`, `e_k = p_target - p_measured`, integrated only
//! while `|e_k| < c_max` (anti-windup: a hand blocked by contact, e.g. setting the bin down,
//! winds nothing up) (per hand): it removes the servos' steady sag under the arm's and the
//! load's weight, so the hand reaches the handle to millimetres while it dwells there. While
//! both hands hold the bag only their common error is integrated (both hands get the mean),
//! so the correction does not fight the two welds over the hands' offset. The plan itself
//! (`l_target`) is unchanged.

use mimic_cosim::description::{DescriptionBuilder, VarSpec};
use mimic_cosim::store::VarStore;
use mimic_cosim::{Value, ValueRef, VarType};

/// Value references of the grasp requests and the corrected commands.
pub struct ObjectVars {
    pub l_hand: ValueRef,
    pub r_hand: ValueRef,
    pub l_command: ValueRef,
    pub r_command: ValueRef,
    pub bin_grasp: ValueRef,
    pub bag_grasp: ValueRef,
    l_correction: ValueRef,
    r_correction: ValueRef,
}

/// The grasp windows (in demonstration samples) and the correction's gains.
pub struct Objects {
    /// `[from, to)` fractional demonstration samples of the bin / bag request.
    bin_window: (f64, f64),
    bag_window: (f64, f64),
    gain: f64,
    max: f64,
    l0: [f64; 3],
    r0: [f64; 3],
}

impl Objects {
    /// `bin` / `bag`: (grasp, release) sample indices; `lead`: request lead in samples.
    pub fn new(bin: (usize, usize), bag: (usize, usize), lead: f64, gain: f64, max: f64, l0: [f64; 3], r0: [f64; 3]) -> Objects {
        Objects { bin_window: (bin.0 as f64 - lead, bin.1 as f64), bag_window: (bag.0 as f64 - lead, bag.1 as f64), gain, max, l0, r0 }
    }

    /// Declares the inputs (measured hands), the outputs (commands, requests) and the state.
    pub fn declare(&self, b: &mut DescriptionBuilder) -> ObjectVars {
        let input = |b: &mut DescriptionBuilder, n: &str| {
            b.var(VarSpec::input(n, VarType::F64).dims(&[3]).unit("m").start(Value::F64(vec![0.0; 3])).describe("measured hand position"))
        };
        let out3 = |b: &mut DescriptionBuilder, n: &str, p: [f64; 3], d: &str| {
            b.var(VarSpec::output(n, VarType::F64).dims(&[3]).unit("m").start(Value::F64(p.to_vec())).describe(d))
        };
        let request = |b: &mut DescriptionBuilder, n: &str, d: &str| {
            b.var(VarSpec::output(n, VarType::F64).dims(&[1]).start(Value::F64(vec![0.0])).describe(d))
        };
        let local = |b: &mut DescriptionBuilder, n: &str| b.var(VarSpec::local(n, VarType::F64).dims(&[3]).start(Value::F64(vec![0.0; 3])));
        ObjectVars {
            l_hand: input(b, "l_hand"),
            r_hand: input(b, "r_hand"),
            l_command: out3(b, "l_command", self.l0, "left hand command: target + integral correction"),
            r_command: out3(b, "r_command", self.r0, "right hand command: target + integral correction"),
            bin_grasp: request(b, "bin_grasp", "1: the left hand should hold the bin (request to the physics), else 0"),
            bag_grasp: request(b, "bag_grasp", "1: both hands should hold the bag (request to the physics), else 0"),
            l_correction: local(b, "l_correction"),
            r_correction: local(b, "r_correction"),
        }
    }

    pub fn reset(&self, st: &mut VarStore, v: &ObjectVars) {
        st.f64s_mut(v.l_correction).fill(0.0);
        st.f64s_mut(v.r_correction).fill(0.0);
        st.put_f64(v.bin_grasp, 0.0);
        st.put_f64(v.bag_grasp, 0.0);
    }

    /// Requests at demonstration sample `s`; integral correction over `dt` seconds towards
    /// the targets `l`, `r`. No allocation.
    pub fn update(&self, st: &mut VarStore, v: &ObjectVars, s: f64, dt: f64, l: &[f64; 3], r: &[f64; 3]) {
        let inside = |w: (f64, f64)| if s >= w.0 && s < w.1 { 1.0 } else { 0.0 };
        st.put_f64(v.bin_grasp, inside(self.bin_window));
        let both = inside(self.bag_window);
        st.put_f64(v.bag_grasp, both);
        let error = |hand: ValueRef, target: &[f64; 3], st: &VarStore| {
            let m = st.f64s(hand);
            // before the first measurement arrives (all zeros) there is no error to integrate
            let known = m.iter().any(|x| *x != 0.0);
            ([target[0] - m[0], target[1] - m[1], target[2] - m[2]], known)
        };
        let (mut el, kl) = error(v.l_hand, l, st);
        let (mut er, kr) = error(v.r_hand, r, st);
        if both > 0.5 {
            // both hands hold the bag: only the common error is corrected; the hands' offset is
            // the bag's (a differential correction would wind up against the two welds)
            for k in 0..3 {
                let c = 0.5 * (el[k] + er[k]);
                el[k] = c;
                er[k] = c;
            }
        }
        for (corr, cmd, target, e, known) in [(v.l_correction, v.l_command, l, el, kl), (v.r_correction, v.r_command, r, er, kr)] {
            let mut c = [0.0; 3];
            c.copy_from_slice(st.f64s(corr));
            // anti-windup: only a small error (steady sag, |e| < c_max) is integrated, not a
            // blocked hand (pressing the bin on the table)
            let en = (e[0] * e[0] + e[1] * e[1] + e[2] * e[2]).sqrt();
            if known && en < self.max {
                for k in 0..3 {
                    c[k] += self.gain * dt * e[k];
                }
            }
            let norm = (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt();
            if norm > self.max {
                for x in &mut c {
                    *x *= self.max / norm;
                }
            }
            st.f64s_mut(corr).copy_from_slice(&c);
            let out = st.f64s_mut(cmd);
            for k in 0..3 {
                out[k] = target[k] + c[k];
            }
        }
    }
}
