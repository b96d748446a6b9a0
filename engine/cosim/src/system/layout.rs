//! Lays out the exchange buffers: which variables each unit reads and writes, where each
//! element lives in the lanes, and the links, events and recorder columns over them.

use super::resolve::Target;
use crate::description::ModelDescription;
use crate::master::lanes::{Elem, Lane, Lanes, Link, UnitLane};
use crate::master::{Event, RecorderPlan};
use crate::observe::recorder::Column;
use crate::time::Time;
use crate::value::{Value, VarType};
use std::collections::{BTreeSet, HashMap};
use std::path::PathBuf;

/// A validated connection.
#[derive(Clone, Debug)]
pub struct LinkPlan {
    pub from: Target,
    pub to: Target,
    pub len: usize,
    pub scale: Option<(f64, f64)>,
    pub ty: VarType,
}

pub struct Layout {
    pub lanes: Lanes,
    pub events: Vec<Event>,
    pub recorders: Vec<RecorderPlan>,
    pub coupling_f64: Vec<usize>,
    pub f64_labels: Vec<String>,
}

/// Element offsets of every read (signal) and written (input) variable.
struct Offsets {
    signal: HashMap<(usize, usize), usize>,
    input: HashMap<(usize, usize), usize>,
}

pub fn build(
    descs: &[&ModelDescription],
    names: &[&str],
    links: &[LinkPlan],
    events: &[(Time, Target, Value, String)],
    recorders: &[(String, Vec<Target>, u64)],
) -> Layout {
    let n = descs.len();
    let mut reads: Vec<BTreeSet<usize>> = vec![BTreeSet::new(); n];
    let mut writes: Vec<BTreeSet<usize>> = vec![BTreeSet::new(); n];
    for l in links {
        reads[l.from.unit].insert(l.from.var);
        writes[l.to.unit].insert(l.to.var);
    }
    for (_, t, _, _) in events {
        writes[t.unit].insert(t.var);
    }
    for (_, targets, _) in recorders {
        for t in targets {
            reads[t.unit].insert(t.var);
        }
    }
    let mut offsets = Offsets { signal: HashMap::new(), input: HashMap::new() };
    let mut lanes = Lanes::default();
    lay_lane(&mut lanes.f64, descs, &reads, &writes, links, &mut offsets);
    lay_lane(&mut lanes.i64, descs, &reads, &writes, links, &mut offsets);
    lay_lane(&mut lanes.bool, descs, &reads, &writes, links, &mut offsets);
    lay_lane(&mut lanes.str, descs, &reads, &writes, links, &mut offsets);
    lay_lane(&mut lanes.bytes, descs, &reads, &writes, links, &mut offsets);

    let elem_label = |u: usize, var: usize, k: Option<usize>| {
        let v = &descs[u].variables[var];
        match k {
            Some(k) => format!("{}.{}[{k}]", names[u], v.name),
            None => format!("{}.{}", names[u], v.name),
        }
    };
    let mut f64_labels = vec![String::new(); lanes.f64.signals.len()];
    for (u, set) in reads.iter().enumerate() {
        for &var in set {
            let v = &descs[u].variables[var];
            if v.ty != VarType::F64 {
                continue;
            }
            let base = offsets.signal[&(u, var)];
            for k in 0..v.len() {
                f64_labels[base + k] = elem_label(u, var, v.is_array().then_some(k));
            }
        }
    }
    // The variable-step error estimate watches state outputs (no direct feedthrough).
    let state_source = |l: &&LinkPlan| descs[l.from.unit].variables[l.from.var].depends_on.is_empty();
    let any_state = links.iter().any(|l| l.ty == VarType::F64 && state_source(&l));
    let mut coupling_f64: Vec<usize> = links
        .iter()
        .filter(|l| l.ty == VarType::F64 && (!any_state || state_source(l)))
        .flat_map(|l| {
            let base = offsets.signal[&(l.from.unit, l.from.var)] + l.from.elem.unwrap_or(0);
            base..base + l.len
        })
        .collect();
    coupling_f64.sort_unstable();
    coupling_f64.dedup();

    let events = events
        .iter()
        .map(|(time, t, value, text)| Event {
            time: *time,
            target: text.clone(),
            ty: value.var_type(),
            offset: offsets.input[&(t.unit, t.var)] + t.elem.unwrap_or(0),
            value: value.clone(),
        })
        .collect();

    let recorders = recorders
        .iter()
        .map(|(file, targets, every)| {
            let mut columns = Vec::new();
            for t in targets {
                let v = &descs[t.unit].variables[t.var];
                let base = offsets.signal[&(t.unit, t.var)];
                let unit = v.unit.as_ref().map(|u| format!(" [{u}]")).unwrap_or_default();
                let elems: Vec<usize> = match t.elem {
                    Some(k) => vec![k],
                    None => (0..v.len()).collect(),
                };
                for k in elems {
                    let label = elem_label(t.unit, t.var, (v.is_array()).then_some(k));
                    columns.push(Column { header: format!("{label}{unit}"), ty: v.ty, offset: base + k });
                }
            }
            RecorderPlan { file: PathBuf::from(file), columns, every: *every }
        })
        .collect();

    Layout { lanes, events, recorders, coupling_f64, f64_labels }
}

fn lay_lane<T: Elem>(
    lane: &mut Lane<T>,
    descs: &[&ModelDescription],
    reads: &[BTreeSet<usize>],
    writes: &[BTreeSet<usize>],
    links: &[LinkPlan],
    offsets: &mut Offsets,
) {
    let mut sig = 0usize;
    let mut inp = 0usize;
    let mut inputs: Vec<T> = Vec::new();
    for (u, d) in descs.iter().enumerate() {
        let mut ul = UnitLane::default();
        let r0 = sig;
        for &var in &reads[u] {
            let v = &d.variables[var];
            if v.ty != T::TYPE {
                continue;
            }
            offsets.signal.insert((u, var), sig);
            ul.read_vrs.push(v.vr);
            sig += v.len();
        }
        ul.read = r0..sig;
        let w0 = inp;
        for &var in &writes[u] {
            let v = &d.variables[var];
            if v.ty != T::TYPE {
                continue;
            }
            offsets.input.insert((u, var), inp);
            ul.write_vrs.push(v.vr);
            let start = v.start.as_ref().and_then(T::from_value).unwrap_or_default();
            for k in 0..v.len() {
                inputs.push(start.get(k).or(start.first()).cloned().unwrap_or_default());
            }
            inp += v.len();
        }
        ul.write = w0..inp;
        lane.units.push(ul);
    }
    lane.signals = vec![T::default(); sig];
    lane.inputs = inputs;
    // Links sorted by destination unit, so each unit owns a contiguous range.
    let mut mine: Vec<&LinkPlan> = links.iter().filter(|l| l.ty == T::TYPE).collect();
    mine.sort_by_key(|l| l.to.unit);
    for (u, ul) in lane.units.iter_mut().enumerate() {
        let first = lane.links.len();
        for l in mine.iter().filter(|l| l.to.unit == u) {
            lane.links.push(Link {
                src: offsets.signal[&(l.from.unit, l.from.var)] + l.from.elem.unwrap_or(0),
                dst: offsets.input[&(l.to.unit, l.to.var)] + l.to.elem.unwrap_or(0),
                len: l.len,
                scale: l.scale,
            });
        }
        ul.links = first..lane.links.len();
    }
}
