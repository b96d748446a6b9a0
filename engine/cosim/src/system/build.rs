//! From a system file to a validated, ready-to-run [`Master`].

use super::error::{LoadError, Problem, ValidationError as V};
use super::file::{self, AlgorithmName, SystemFile, TimeSpec};
use super::graph::{self, Edge};
use super::layout::{self, LinkPlan};
use super::resolve::{Target, Units};
use crate::description::ModelDescription;
use crate::master::{Algorithm, Event, Master, Slot};
use crate::params::{ParamError, ParamValue, Params};
use crate::registry::{Registry, UnitContext};
use crate::time::{Duration, Time, format_secs};
use crate::unit::Unit;
use crate::value::{Value, VarType};
use crate::variable::Causality;
use std::collections::{BTreeMap, HashMap};
use std::path::Path;

/// Loads, instantiates and validates the system file at `path`.
pub fn load(path: &Path, registry: &Registry) -> Result<Master, LoadError> {
    let text = std::fs::read_to_string(path).map_err(|source| LoadError::Io { path: path.to_path_buf(), source })?;
    load_str(&text, path, registry)
}

/// As [`load`], from text; `path` names the file in messages and anchors relative paths.
pub fn load_str(text: &str, path: &Path, registry: &Registry) -> Result<Master, LoadError> {
    let file = file::parse(text).map_err(|e| LoadError::Parse { path: path.to_path_buf(), message: e.to_string() })?;
    let base_dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
    let mut b = Builder { text, path, problems: Vec::new(), deferred: Vec::new() };
    let master = b.build(&file, registry, &base_dir);
    match master {
        Some(m) if b.problems.is_empty() => Ok(m),
        _ => Err(LoadError::Invalid { path: path.to_path_buf(), problems: b.problems }),
    }
}

struct Builder<'t> {
    text: &'t str,
    path: &'t Path,
    problems: Vec<Problem>,
    /// Units whose factory deferred them ([`crate::FactoryError::Deferred`]), with why.
    deferred: Vec<(String, String)>,
}

/// What [`check`] found in a valid system file.
pub enum Checked {
    /// Every unit was built and every rule checked: the system as `load` gives it.
    Complete(Box<Master>),
    /// Valid as far as it could be checked without starting some units.
    Partial {
        /// `[system] name`.
        name: String,
        /// Every unit, in declaration order.
        units: Vec<String>,
        /// The units not started, with what they are; connections, recorders and events
        /// that name their variables are not checked.
        deferred: Vec<(String, String)>,
    },
}

/// Validates the system file at `path` like [`load`], with a registry whose factories may
/// defer units ([`crate::FactoryError::Deferred`]) instead of starting them.
pub fn check(path: &Path, registry: &Registry) -> Result<Checked, LoadError> {
    let text = std::fs::read_to_string(path).map_err(|source| LoadError::Io { path: path.to_path_buf(), source })?;
    let file = file::parse(&text).map_err(|e| LoadError::Parse { path: path.to_path_buf(), message: e.to_string() })?;
    let base_dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
    let mut b = Builder { text: &text, path, problems: Vec::new(), deferred: Vec::new() };
    let master = b.build(&file, registry, &base_dir);
    if !b.problems.is_empty() {
        return Err(LoadError::Invalid { path: path.to_path_buf(), problems: b.problems });
    }
    Ok(match master {
        Some(m) => Checked::Complete(Box::new(m)),
        None => Checked::Partial {
            name: file.system.name.clone(),
            units: file.units.iter().map(|u| u.name.get_ref().clone()).collect(),
            deferred: b.deferred,
        },
    })
}

struct Instance {
    name: String,
    unit: Option<Box<dyn Unit>>,
    desc: Option<ModelDescription>,
    step: Option<u64>,
}

/// A connection already made into an input `(unit, var)`: the element it sets (`None`: the
/// whole input) and the source's text, for the "connected twice" message.
type InputSource = (Option<usize>, String);

impl Builder<'_> {
    fn problem(&mut self, span: Option<std::ops::Range<usize>>, error: V) {
        let line = span.map(|s| file::line_of(self.text, s.start));
        self.problems.push(Problem { line, error });
    }

    fn time(&mut self, field: &str, spec: &TimeSpec) -> Option<u64> {
        match spec.to_nanos() {
            Ok(ns) => Some(ns),
            Err(error) => {
                self.problem(None, V::BadTime { field: field.into(), error });
                None
            }
        }
    }

    fn build(&mut self, file: &SystemFile, registry: &Registry, base_dir: &Path) -> Option<Master> {
        let sys = &file.system;
        let start = self.time("[system] start", sys.start.as_ref().unwrap_or(&TimeSpec::Int(0)));
        let stop = self.time("[system] stop", &sys.stop);
        let step = self.time("[system] step", &sys.step);
        if step == Some(0) {
            self.problem(None, V::ZeroTime { field: "[system] step".into() });
        }
        if let Some(reason) = not_a_file_name(&sys.name) {
            self.problem(file::system_name_span(self.text), V::BadSystemName { name: sys.name.clone(), reason });
        }
        let algorithm_name = sys.algorithm.unwrap_or(AlgorithmName::Jacobi);
        if let Some(report) = &file.report
            && !base_dir.join(report.script.get_ref()).is_file()
        {
            self.problem(Some(report.script.span()), V::MissingReportScript { script: report.script.get_ref().clone() });
        }
        if let (Some(a), Some(b), Some(h)) = (start, stop, step) {
            if b < a {
                self.problem(None, V::StopBeforeStart { start: format_secs(a), stop: format_secs(b) });
            } else if h > 0 && (b - a) % h != 0 && algorithm_name != AlgorithmName::Variable {
                self.problem(None, V::StopNotOnGrid { start: format_secs(a), stop: format_secs(b), step: format_secs(h) });
            }
        }
        let rtf = sys.real_time_factor.unwrap_or(0.0);
        if !rtf.is_finite() || rtf < 0.0 {
            self.problem(None, V::BadRealTimeFactor { value: rtf });
        }
        if let Some(tol) = sys.tolerance
            && !(tol.is_finite() && tol > 0.0)
        {
            self.problem(None, V::BadTolerance { field: "tolerance", value: tol });
        }

        let units = self.instantiate(file, registry, base_dir, &sys.name, step);
        let names: Vec<&str> = units.iter().map(|u| u.name.as_str()).collect();
        let descs: Vec<Option<&ModelDescription>> = units.iter().map(|u| u.desc.as_ref()).collect();
        let resolver = Units { names, descs };

        let links = self.connections(file, &resolver);
        let events = self.events(file, &resolver, &links);
        self.unconnected_inputs(&resolver, &links, &events);
        self.algebraic_loops(&resolver, &links);
        let recorders = self.recorders(file, &resolver);
        let algorithm = self.algorithm(file, &units, algorithm_name, step);
        let early_return = sys.early_return.unwrap_or(true);
        self.early_return_rules(&units, early_return, step);
        let order = self.order(file, &resolver, &links, algorithm_name);

        let (start, stop, step) = (start?, stop?, step?);
        if !self.problems.is_empty() || !self.deferred.is_empty() {
            return None;
        }
        let descs: Vec<&ModelDescription> = units.iter().map(|u| u.desc.as_ref().expect("validated")).collect();
        let lay = layout::build(&descs, &units.iter().map(|u| u.name.as_str()).collect::<Vec<_>>(), &links, &events, &recorders);
        let slots: Vec<Slot> = units
            .into_iter()
            .map(|i| {
                let caps = i.desc.as_ref().expect("validated").capabilities;
                let unit = Box::new(super::fuse::Fused::new(i.unit.expect("validated")));
                Slot { name: i.name, unit, step: Duration(i.step.unwrap_or(step)), caps }
            })
            .collect();
        let mut events = lay.events;
        events.sort_by_key(|e: &Event| e.time);
        Some(Master {
            name: sys.name.clone(),
            units: slots,
            lanes: lay.lanes,
            order,
            algorithm,
            start: Time(start),
            stop: Time(stop),
            base_step: Duration(step),
            real_time_factor: rtf,
            early_return,
            tolerance: sys.tolerance,
            events,
            recorder_plans: lay.recorders,
            coupling_f64: lay.coupling_f64,
            f64_labels: lay.f64_labels,
            now: Time(start),
            next_event: 0,
            summary: Default::default(),
            scratch: Default::default(),
            recorders: Vec::new(),
            wall: None,
            state_slots: 0,
            id: crate::master::next_id(),
        })
    }

    fn instantiate(&mut self, file: &SystemFile, registry: &Registry, base_dir: &Path, system: &str, base: Option<u64>) -> Vec<Instance> {
        let mut out: Vec<Instance> = Vec::new();
        for us in &file.units {
            let name = us.name.get_ref().clone();
            let span = Some(us.name.span());
            if name.is_empty() || name.contains(['.', '[', ']']) {
                self.problem(span.clone(), V::BadUnitName { unit: name.clone() });
            }
            if out.iter().any(|u| u.name == name) {
                self.problem(span.clone(), V::DuplicateUnit { unit: name.clone() });
                continue;
            }
            let mut inst = Instance { name: name.clone(), unit: None, desc: None, step: None };
            if let Some(spec) = &us.step {
                inst.step = self.time(&format!("unit '{name}': step"), spec);
                if let (Some(s), Some(b)) = (inst.step, base)
                    && (s == 0 || b == 0 || s % b != 0)
                {
                    self.problem(span.clone(), V::StepNotMultiple { unit: name.clone(), step: format_secs(s), base: format_secs(b) });
                }
            }
            let remote = matches!(us.extra.get("remote"), Some(ParamValue::Bool(true)));
            let kind_name = if remote { &REMOTE_KIND.to_string() } else { us.kind.get_ref() };
            let Some(kind) = registry.get(kind_name) else {
                if remote {
                    self.problem(
                        span.clone(),
                        V::Setup { unit: name.clone(), message: "the unit is remote, but this build has no transport".into() },
                    );
                    out.push(inst);
                    continue;
                }
                let known = registry.names().join(", ");
                self.problem(Some(us.kind.span()), V::UnknownKind { unit: name.clone(), kind: kind_name.clone(), known });
                out.push(inst);
                continue;
            };
            let map = match (remote, kind_name.as_str()) {
                (true, _) => remote_params(us),
                // A Python unit under `mimic run` is a child process behind a proxy: its
                // launcher reads the proxy's `timeout_ms` / `wait_ms` (in-process, they are ignored).
                (false, PYTHON_KIND) => python_params(us),
                (false, _) => unit_params(us),
            };
            let params = Params::new(map, base_dir.to_path_buf());
            let ctx = UnitContext { system: system.to_string(), name: name.clone(), system_file: Some(self.path.to_path_buf()) };
            match (kind.factory)(&ctx, &params) {
                Ok(unit) => {
                    let unread = params.unread();
                    if let Some(key) = unread.first() {
                        let accepted = params.asked().join(", ");
                        let error = ParamError::Unknown { key: key.clone(), accepted };
                        self.problem(span.clone(), V::Param { unit: name.clone(), error });
                    } else {
                        inst.desc = Some(unit.description().clone());
                        inst.unit = Some(unit);
                    }
                }
                Err(crate::registry::FactoryError::Param(error)) => self.problem(span.clone(), V::Param { unit: name.clone(), error }),
                Err(crate::registry::FactoryError::Deferred { reason }) => self.deferred.push((name.clone(), reason)),
                Err(setup) => self.problem(span.clone(), V::Setup { unit: name.clone(), message: setup.chain() }),
            }
            out.push(inst);
        }
        out
    }

    fn connections(&mut self, file: &SystemFile, units: &Units) -> Vec<LinkPlan> {
        let mut links: Vec<LinkPlan> = Vec::new();
        let mut sources: HashMap<(usize, usize), Vec<InputSource>> = HashMap::new();
        for c in &file.connections {
            let (from_text, to_text) = (c.from.get_ref(), c.to.get_ref());
            let span = Some(c.from.span());
            let (from, to) = match (units.resolve(from_text), units.resolve(to_text)) {
                (Ok(Some(f)), Ok(Some(t))) => (f, t),
                (Err(e), _) | (_, Err(e)) => {
                    self.problem(span, e);
                    continue;
                }
                _ => continue,
            };
            let (fv, tv) = (units.var(from), units.var(to));
            let mut ok = true;
            if fv.causality != Causality::Output {
                self.problem(
                    span.clone(),
                    V::SourceNotOutput { from: from_text.clone(), to: to_text.clone(), causality: fv.causality.with_article() },
                );
                ok = false;
            }
            if tv.causality != Causality::Input {
                self.problem(
                    span.clone(),
                    V::TargetNotInput { from: from_text.clone(), to: to_text.clone(), causality: tv.causality.with_article() },
                );
                ok = false;
            }
            if fv.ty != tv.ty {
                self.problem(
                    span.clone(),
                    V::TypeMismatch { from: from_text.clone(), to: to_text.clone(), from_ty: fv.ty.to_string(), to_ty: tv.ty.to_string() },
                );
                ok = false;
            } else if units.len(from) != units.len(to) {
                self.problem(
                    span.clone(),
                    V::DimensionMismatch {
                        from: from_text.clone(),
                        to: to_text.clone(),
                        from_shape: units.shape(from),
                        to_shape: units.shape(to),
                    },
                );
                ok = false;
            }
            let scale = match (c.gain, c.offset) {
                (None, None) => None,
                (g, o) => Some((g.unwrap_or(1.0), o.unwrap_or(0.0))),
            };
            if let Some((g, o)) = scale {
                if !matches!(fv.ty, VarType::F64 | VarType::I64) {
                    self.problem(span.clone(), V::GainOnNonNumeric { from: from_text.clone(), to: to_text.clone(), ty: fv.ty.to_string() });
                    ok = false;
                } else if !(g.is_finite() && o.is_finite()) {
                    self.problem(span.clone(), V::NotFiniteGain { from: from_text.clone(), to: to_text.clone() });
                    ok = false;
                }
            }
            let seen = sources.entry((to.unit, to.var)).or_default();
            if let Some((_, first)) = seen.iter().find(|(e, _)| e.is_none() || to.elem.is_none() || *e == to.elem) {
                self.problem(span.clone(), V::ConnectedTwice { to: to_text.clone(), first: first.clone(), second: from_text.clone() });
                ok = false;
            }
            seen.push((to.elem, from_text.clone()));
            if ok {
                links.push(LinkPlan { from, to, len: units.len(from), scale, ty: fv.ty });
            }
        }
        links
    }

    fn events(&mut self, file: &SystemFile, units: &Units, links: &[LinkPlan]) -> Vec<(Time, Target, Value, String)> {
        let mut out = Vec::new();
        for ev in &file.events {
            let text = ev.set.get_ref();
            let span = Some(ev.set.span());
            let Some(time) = self.time(&format!("event '{text}': time"), &ev.time) else { continue };
            let target = match units.resolve(text) {
                Ok(Some(t)) => t,
                Ok(None) => continue,
                Err(e) => {
                    self.problem(span, e);
                    continue;
                }
            };
            let v = units.var(target);
            let bad = |reason: String| V::BadEvent { time: format_secs(time) + " s", target: text.clone(), reason };
            let tunable = v.causality == Causality::Parameter && v.variability == crate::variable::Variability::Tunable;
            if v.causality != Causality::Input && !tunable {
                let what = if v.causality == Causality::Parameter {
                    "a fixed parameter".to_string()
                } else {
                    v.causality.with_article().to_string()
                };
                self.problem(span, bad(format!("it is {what}; events set inputs and tunable parameters")));
                continue;
            }
            if let Some(l) = links.iter().find(|l| l.to.unit == target.unit && l.to.var == target.var) {
                let from = format!("{}.{}", units.names[l.from.unit], units.var(l.from).name);
                self.problem(span, bad(format!("it is connected from '{from}'; an event cannot override a connection")));
                continue;
            }
            match event_value(&ev.value, v.ty, units.len(target)) {
                Ok(value) => out.push((Time(time), target, value, text.clone())),
                Err(reason) => self.problem(span, bad(reason)),
            }
        }
        out
    }

    fn unconnected_inputs(&mut self, units: &Units, links: &[LinkPlan], events: &[(Time, Target, Value, String)]) {
        for (u, d) in units.descs.iter().enumerate() {
            let Some(d) = d else { continue };
            for (i, v) in d.variables.iter().enumerate() {
                if v.causality != Causality::Input || v.start.is_some() {
                    continue;
                }
                let fed = links.iter().any(|l| l.to.unit == u && l.to.var == i) || events.iter().any(|e| e.1.unit == u && e.1.var == i);
                if !fed {
                    self.problem(None, V::Unconnected { input: format!("{}.{}", units.names[u], v.name) });
                }
            }
        }
    }

    fn algebraic_loops(&mut self, units: &Units, links: &[LinkPlan]) {
        let counts: Vec<usize> = units.descs.iter().map(|d| d.map_or(0, |d| d.variables.len())).collect();
        let ft: Vec<Vec<(usize, usize)>> = units
            .descs
            .iter()
            .map(|d| {
                d.map_or(Vec::new(), |d| {
                    d.variables.iter().enumerate().flat_map(|(o, v)| v.depends_on.iter().map(move |i| (i.0 as usize, o))).collect()
                })
            })
            .collect();
        let edges: Vec<Edge> =
            links.iter().map(|l| Edge { src_unit: l.from.unit, src_var: l.from.var, dst_unit: l.to.unit, dst_var: l.to.var }).collect();
        if let Some(cycle) = graph::find_algebraic_loop(counts.len(), &counts, &ft, &edges) {
            let names: Vec<String> =
                cycle.iter().map(|&(u, v)| format!("{}.{}", units.names[u], units.descs[u].expect("in graph").variables[v].name)).collect();
            self.problem(None, V::AlgebraicLoop { cycle: names.join(" -> ") });
        }
    }

    fn recorders(&mut self, file: &SystemFile, units: &Units) -> Vec<(String, Vec<Target>, u64)> {
        let mut out = Vec::new();
        let mut seen = std::collections::HashSet::new();
        for r in &file.recorders {
            let name = r.file.get_ref().clone();
            if name.is_empty() {
                self.problem(Some(r.file.span()), V::BadRecorder { file: name, reason: "the file name is empty".into() });
                continue;
            }
            // Recordings stay under the run's output directory (`--out`): a system file from
            // elsewhere must not write where it likes.
            if let Some(reason) = outside_out(&name) {
                self.problem(Some(r.file.span()), V::BadRecorder { file: name, reason });
                continue;
            }
            let normal: std::path::PathBuf =
                std::path::Path::new(&name).components().filter(|c| *c != std::path::Component::CurDir).collect();
            if !seen.insert(normal) {
                self.problem(
                    Some(r.file.span()),
                    V::BadRecorder { file: name, reason: "another recorder writes the same file; give each its own".into() },
                );
                continue;
            }
            if r.variables.is_empty() {
                self.problem(Some(r.file.span()), V::BadRecorder { file: name, reason: "no variables to record".into() });
                continue;
            }
            if r.every == Some(0) {
                self.problem(Some(r.file.span()), V::BadRecorder { file: name.clone(), reason: "every must be >= 1".into() });
            }
            let mut targets = Vec::new();
            for v in &r.variables {
                match units.outputs(v.get_ref()) {
                    Ok(Some(ts)) => targets.extend(ts),
                    Ok(None) => {}
                    Err(e) => self.problem(Some(v.span()), e),
                }
            }
            out.push((name, targets, r.every.unwrap_or(1)));
        }
        out
    }

    fn algorithm(&mut self, file: &SystemFile, units: &[Instance], name: AlgorithmName, base: Option<u64>) -> Algorithm {
        match name {
            AlgorithmName::Jacobi => Algorithm::Jacobi,
            AlgorithmName::GaussSeidel => Algorithm::GaussSeidel,
            AlgorithmName::Variable => {
                let vs = file.system.variable.clone().unwrap_or(file::VariableSection {
                    rtol: None,
                    atol: None,
                    min_step: None,
                    max_step: None,
                });
                let rtol = vs.rtol.unwrap_or(1e-4);
                let atol = vs.atol.unwrap_or(1e-8);
                for (field, v) in [("variable.rtol", rtol), ("variable.atol", atol)] {
                    if !(v.is_finite() && v > 0.0) {
                        self.problem(None, V::BadTolerance { field, value: v });
                    }
                }
                let base = base.unwrap_or(1);
                let min_step = vs.min_step.and_then(|s| self.time("[system.variable] min_step", &s)).unwrap_or((base / 100_000).max(2));
                let max_step = vs.max_step.and_then(|s| self.time("[system.variable] max_step", &s)).unwrap_or(base.saturating_mul(100));
                for u in units {
                    let Some(d) = &u.desc else { continue };
                    if !d.capabilities.can_get_and_set_state {
                        self.problem(
                            None,
                            V::MissingCapability { unit: u.name.clone(), needed: "save and restore its state", algorithm: "variable" },
                        );
                    }
                    if !d.capabilities.can_handle_variable_step_size {
                        self.problem(
                            None,
                            V::MissingCapability { unit: u.name.clone(), needed: "take variable step sizes", algorithm: "variable" },
                        );
                    }
                    if u.step.is_some() {
                        self.problem(None, V::MultiRateUnsupported { unit: u.name.clone(), algorithm: "variable" });
                    }
                }
                Algorithm::Variable { rtol, atol, min_step: Duration(min_step.max(2)), max_step: Duration(max_step.max(min_step)) }
            }
        }
    }

    fn early_return_rules(&mut self, units: &[Instance], allowed: bool, base: Option<u64>) {
        if !allowed {
            return;
        }
        let early: Vec<&Instance> = units.iter().filter(|u| u.desc.as_ref().is_some_and(|d| d.capabilities.can_return_early)).collect();
        let Some(first) = early.first() else { return };
        if let Some(multi) = units.iter().find(|u| u.step.is_some_and(|s| Some(s) != base)) {
            self.problem(
                None,
                V::EarlyReturnUnsupported {
                    unit: first.name.clone(),
                    reason: format!("one step for all units, but '{}' has its own step", multi.name),
                    fix: "remove the unit steps",
                },
            );
        }
        // An early return shortens the communication step of every unit (FMI
        // canHandleVariableCommunicationStepSize).
        if let Some(fixed) = units.iter().find(|u| u.desc.as_ref().is_some_and(|d| !d.capabilities.can_handle_variable_step_size)) {
            self.problem(
                None,
                V::EarlyReturnUnsupported {
                    unit: first.name.clone(),
                    reason: format!("every unit to take a shortened step, and '{}' cannot vary its communication step size", fixed.name),
                    fix: "use units that can handle variable communication step sizes",
                },
            );
        }
        if units.len() > 1
            && let Some(stuck) = units.iter().find(|u| u.desc.as_ref().is_some_and(|d| !d.capabilities.can_get_and_set_state))
        {
            self.problem(
                None,
                V::EarlyReturnUnsupported {
                    unit: first.name.clone(),
                    reason: format!("every unit to roll back, and '{}' cannot save its state", stuck.name),
                    fix: "use units that can get/set state",
                },
            );
        }
    }

    fn order(&mut self, file: &SystemFile, units: &Units, links: &[LinkPlan], name: AlgorithmName) -> Vec<usize> {
        let n = units.names.len();
        if let Some(list) = &file.system.order {
            let mut order = Vec::new();
            for entry in list {
                match units.names.iter().position(|u| u == entry) {
                    Some(i) if order.contains(&i) => self.problem(None, V::BadOrder { reason: format!("'{entry}' is listed twice") }),
                    Some(i) => order.push(i),
                    None => {
                        self.problem(None, V::BadOrder { reason: format!("no unit named '{entry}'; units: {}", units.names.join(", ")) })
                    }
                }
            }
            if let Some(missing) = (0..n).find(|i| !order.contains(i)) {
                self.problem(None, V::BadOrder { reason: format!("'{}' is missing; list every unit once", units.names[missing]) });
            }
            return order;
        }
        if name == AlgorithmName::Jacobi {
            return (0..n).collect();
        }
        let edges: Vec<Edge> =
            links.iter().map(|l| Edge { src_unit: l.from.unit, src_var: l.from.var, dst_unit: l.to.unit, dst_var: l.to.var }).collect();
        graph::gauss_seidel_order(n, &edges, |u, input| {
            units.descs[u].is_some_and(|d| d.variables.iter().any(|v| v.depends_on.iter().any(|r| r.0 as usize == input)))
        })
    }
}

/// The kind a `remote = true` unit becomes on the master's side.
pub const REMOTE_KIND: &str = "remote";

/// Keys of a unit section that configure its remote proxy rather than the unit itself.
const REMOTE_KEYS: [&str; 3] = ["remote", "timeout_ms", "wait_ms"];

/// The parameters of the unit itself (what `mimic serve` instantiates).
fn unit_params(us: &file::UnitSection) -> BTreeMap<String, ParamValue> {
    let mut map = us.parameters.clone();
    map.extend(us.extra.iter().filter(|(k, _)| !REMOTE_KEYS.contains(&k.as_str())).map(|(k, v)| (k.clone(), v.clone())));
    map
}

/// The kind of Python units (`module = "pkg.mod:Class"`).
pub const PYTHON_KIND: &str = "python";

/// The parameters of a Python unit: its own, and the proxy keys its launcher reads.
fn python_params(us: &file::UnitSection) -> BTreeMap<String, ParamValue> {
    let mut map = unit_params(us);
    map.extend(remote_params(us));
    map
}

/// The parameters of the proxy of a remote unit.
fn remote_params(us: &file::UnitSection) -> BTreeMap<String, ParamValue> {
    us.extra.iter().filter(|(k, _)| REMOTE_KEYS[1..].contains(&k.as_str())).map(|(k, v)| (k.clone(), v.clone())).collect()
}

/// Instantiates the one unit `unit` of the system file at `path` with its own kind and
/// parameters (whether or not it is marked `remote`), for `mimic serve`. Returns the
/// system's name and the unit.
pub fn instantiate_unit(path: &Path, registry: &Registry, unit: &str) -> Result<(String, Box<dyn Unit>), LoadError> {
    let text = std::fs::read_to_string(path).map_err(|source| LoadError::Io { path: path.to_path_buf(), source })?;
    let mut file = file::parse(&text).map_err(|e| LoadError::Parse { path: path.to_path_buf(), message: e.to_string() })?;
    let names: Vec<String> = file.units.iter().map(|u| u.name.get_ref().clone()).collect();
    file.units.retain(|u| u.name.get_ref() == unit);
    let invalid = |error| LoadError::Invalid { path: path.to_path_buf(), problems: vec![Problem { line: None, error }] };
    let Some(section) = file.units.first_mut() else {
        return Err(invalid(V::UnknownUnit { reference: unit.into(), unit: unit.into(), known: names.join(", ") }));
    };
    section.extra.remove("remote");
    let base_dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
    let mut b = Builder { text: &text, path, problems: Vec::new(), deferred: Vec::new() };
    let mut units = b.instantiate(&file, registry, &base_dir, &file.system.name, None);
    match units.pop().and_then(|i| i.unit) {
        Some(u) if b.problems.is_empty() => Ok((file.system.name.clone(), u)),
        _ => Err(LoadError::Invalid { path: path.to_path_buf(), problems: b.problems }),
    }
}

/// Converts an event's TOML value to the target's type and length (a scalar fills arrays).
fn event_value(v: &ParamValue, ty: VarType, len: usize) -> Result<Value, String> {
    let items: Vec<&ParamValue> = match v {
        ParamValue::Array(a) => a.iter().collect(),
        other => std::iter::repeat_n(other, len).collect(),
    };
    if items.len() != len {
        return Err(format!("the value has {} elements, the variable {len}", items.len()));
    }
    let mismatch = || format!("the value does not fit a {ty} variable");
    Ok(match ty {
        VarType::F64 => Value::F64(
            items
                .iter()
                .map(|x| match x {
                    ParamValue::Float(f) if f.is_finite() => Ok(*f),
                    ParamValue::Int(i) => Ok(*i as f64),
                    _ => Err(mismatch()),
                })
                .collect::<Result<_, _>>()?,
        ),
        VarType::I64 => {
            Value::I64(items.iter().map(|x| if let ParamValue::Int(i) = x { Ok(*i) } else { Err(mismatch()) }).collect::<Result<_, _>>()?)
        }
        VarType::Bool => {
            Value::Bool(items.iter().map(|x| if let ParamValue::Bool(b) = x { Ok(*b) } else { Err(mismatch()) }).collect::<Result<_, _>>()?)
        }
        VarType::Str => Value::Str(
            items.iter().map(|x| if let ParamValue::Str(s) = x { Ok(s.clone()) } else { Err(mismatch()) }).collect::<Result<_, _>>()?,
        ),
        VarType::Bytes => return Err("events cannot set bytes variables".into()),
    })
}

/// Why a recorder file name would leave the output directory: an absolute path, or a `..`
/// component; `None` for a name inside it.
/// Why `name` is not a plain file name (the system's name is the default output directory
/// `out/<name>`, which must stay a directory of `out`), or `None` when it is one.
fn not_a_file_name(name: &str) -> Option<&'static str> {
    if name.is_empty() {
        Some("the name is empty")
    } else if name.starts_with(['/', '\\']) {
        Some("an absolute path")
    } else if name == "." || name == ".." {
        Some("'.' and '..' are not names")
    } else if name.contains(['/', '\\']) {
        Some("a path, not a plain name (it contains a separator)")
    } else if name.contains('\0') {
        Some("a NUL character cannot be in a file name")
    } else {
        None
    }
}

fn outside_out(name: &str) -> Option<String> {
    use std::path::Component;
    let path = std::path::Path::new(name);
    if path.is_absolute() || path.components().any(|c| matches!(c, Component::Prefix(_) | Component::RootDir)) {
        return Some("an absolute path; recordings go under --out, so give a path relative to it".into());
    }
    if path.components().any(|c| c == Component::ParentDir) {
        return Some("'..' would leave the output directory (--out); give a path inside it".into());
    }
    None
}
