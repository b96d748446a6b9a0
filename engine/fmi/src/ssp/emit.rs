//! Writes the mimic system file (TOML) of a translated SSP.

use super::annotation;
use super::settings::Settings;
use mimic_cosim::ParamValue;
use mimic_cosim::system::file::TimeSpec;
use std::collections::BTreeMap;
use std::fmt::Write;

/// One `[[units]]` section.
pub(crate) struct UnitOut<'a> {
    pub name: &'a str,
    pub kind: &'a str,
    /// `fmu = "..."` for FMU units, as it should be written.
    pub fmu: Option<String>,
    pub step: Option<&'a TimeSpec>,
    /// Keys of the section that are not parameters (`instance`, `remote`, ...).
    pub settings: &'a [(String, ParamValue)],
    pub params: &'a BTreeMap<String, ParamValue>,
}

/// One `[[connections]]` section.
pub(crate) struct ConnOut {
    pub from: String,
    pub to: String,
    pub gain: f64,
    pub offset: f64,
}

/// The whole file. `header` and `warnings` become comments at the top; `record_all` (file,
/// units) adds a recorder of every output of those units when the annotation lists no
/// recorders of its own.
pub(crate) fn toml(
    header: &[String],
    warnings: &[String],
    s: &Settings,
    units: &[UnitOut],
    conns: &[ConnOut],
    record_all: Option<(String, Vec<String>)>,
) -> String {
    let mut t = String::new();
    for h in header {
        let _ = writeln!(t, "# {h}");
    }
    for w in warnings {
        let _ = writeln!(t, "# warning: {w}");
    }
    let m = &s.mimic;
    let _ = writeln!(t, "\n[system]\nname = {}", string(&s.name));
    if let Some(start) = &s.start {
        let _ = writeln!(t, "start = {}", time(start));
    }
    let _ = writeln!(t, "stop = {}\nstep = {}", time(&s.stop), time(&s.step));
    if let Some(a) = &s.algorithm {
        let _ = writeln!(t, "algorithm = {}", string(a));
    }
    if let Some(x) = m.tolerance {
        let _ = writeln!(t, "tolerance = {}", float(x));
    }
    if let Some(x) = m.real_time_factor {
        let _ = writeln!(t, "real_time_factor = {}", float(x));
    }
    if let Some(b) = m.early_return {
        let _ = writeln!(t, "early_return = {b}");
    }
    if let Some(order) = &m.order {
        let _ = writeln!(t, "order = [{}]", order.iter().map(|o| string(o)).collect::<Vec<_>>().join(", "));
    }
    if !m.variable.is_empty() {
        let _ = writeln!(t, "\n[system.variable]");
        for (k, v) in &m.variable {
            let _ = writeln!(t, "{} = {}", key(k), value(v));
        }
    }
    for u in units {
        let _ = writeln!(t, "\n[[units]]\nname = {}\nkind = {}", string(u.name), string(u.kind));
        if let Some(f) = &u.fmu {
            let _ = writeln!(t, "fmu = {}", string(f));
        }
        if let Some(step) = u.step {
            let _ = writeln!(t, "step = {}", time(step));
        }
        for (k, v) in u.settings.iter().filter(|(k, _)| !matches!(k.as_str(), "name" | "kind" | "fmu" | "step" | "parameters")) {
            let _ = writeln!(t, "{} = {}", key(k), value(v));
        }
        if !u.params.is_empty() {
            let items: Vec<String> = u.params.iter().map(|(k, v)| format!("{} = {}", key(k), value(v))).collect();
            let _ = writeln!(t, "parameters = {{ {} }}", items.join(", "));
        }
    }
    for c in conns {
        let _ = writeln!(t, "\n[[connections]]\nfrom = {}\nto = {}", string(&c.from), string(&c.to));
        if c.gain != 1.0 {
            let _ = writeln!(t, "gain = {}", float(c.gain));
        }
        if c.offset != 0.0 {
            let _ = writeln!(t, "offset = {}", float(c.offset));
        }
    }
    for r in &m.recorders {
        recorder(&mut t, &r.file, r.variables.iter(), r.every);
    }
    if let Some((file, names)) = record_all
        && m.recorders.is_empty()
        && !names.is_empty()
    {
        let vars: Vec<String> = names.iter().map(|n| format!("{n}.*")).collect();
        recorder(&mut t, &file, vars.iter(), None);
    }
    for e in &m.events {
        let _ = writeln!(t, "\n[[events]]\ntime = {}\nset = {}\nvalue = {}", time(&e.time), string(&e.set), value(&e.value));
    }
    t
}

fn recorder<'a>(t: &mut String, file: &str, vars: impl Iterator<Item = &'a String>, every: Option<u64>) {
    let vars: Vec<String> = vars.map(|v| string(v)).collect();
    let _ = writeln!(t, "\n[[recorders]]\nfile = {}\nvariables = [{}]", string(file), vars.join(", "));
    if let Some(n) = every {
        let _ = writeln!(t, "every = {n}");
    }
}

/// A time as TOML: seconds as a number, text with a unit as a string.
pub(crate) fn time(t: &TimeSpec) -> String {
    value(&annotation::time_value(t))
}

/// A TOML value literal.
pub(crate) fn value(v: &ParamValue) -> String {
    match v {
        ParamValue::Bool(b) => b.to_string(),
        ParamValue::Int(i) => i.to_string(),
        ParamValue::Float(f) => float(*f),
        ParamValue::Str(s) => string(s),
        ParamValue::Array(a) => format!("[{}]", a.iter().map(value).collect::<Vec<_>>().join(", ")),
    }
}

/// A float that TOML reads back as the same float (and as a float: `3.0`, not `3`).
pub(crate) fn float(f: f64) -> String {
    if f.is_nan() {
        return "nan".into();
    }
    if f.is_infinite() {
        return if f > 0.0 { "inf".into() } else { "-inf".into() };
    }
    let s = format!("{f:?}");
    if s.contains(['.', 'e', 'E']) { s } else { format!("{s}.0") }
}

/// A TOML basic string.
pub(crate) fn string(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 2);
    out.push('"');
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\t' => out.push_str("\\t"),
            '\r' => out.push_str("\\r"),
            c if (c as u32) < 0x20 || c as u32 == 0x7f => {
                let _ = write!(out, "\\u{:04X}", c as u32);
            }
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// A TOML key: bare where TOML allows, else quoted.
pub(crate) fn key(k: &str) -> String {
    if !k.is_empty() && k.chars().all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-') { k.to_string() } else { string(k) }
}
