//! mimic's annotations in an SSD (namespace `https://mimic.invalid/ssp/1`), read into
//! `MimicSystem` and `MimicUnit` (`settings` chooses the `[system]` settings from them).
//!
//! ```xml
//! <ssc:Annotation type="org.mimic.system">
//!   <mimic:System algorithm="gauss-seidel" step="1ms" stop="10" start="0" tolerance="1e-6"
//!                 order="plant ctrl" real_time_factor="0" early_return="true">
//!     <mimic:VariableStep rtol="1e-4" atol="1e-8" min_step="1us" max_step="10ms"/>
//!     <mimic:Recorder file="msd.csv" every="10"><mimic:Record variable="mass.x"/></mimic:Recorder>
//!     <mimic:Event time="0.5" set="mass.F" value="1.0"/>
//!   </mimic:System>
//! </ssc:Annotation>
//! <ssc:Annotation type="org.mimic.unit">
//!   <mimic:Unit step="2ms"><mimic:Setting name="instance" value="&quot;plant1&quot;"/></mimic:Unit>
//! </ssc:Annotation>
//! ```
//!
//! Event values and unit settings are TOML literals (`1.0`, `true`, `"text"`, `[1, 2]`).

use super::Report;
use super::xml::{self, MIMIC_NS};
use mimic_cosim::ParamValue;
use mimic_cosim::system::file::TimeSpec;
use roxmltree::Node;

pub const SYSTEM_TYPE: &str = "org.mimic.system";
pub const UNIT_TYPE: &str = "org.mimic.unit";
pub(crate) const ALGORITHMS: [&str; 3] = ["jacobi", "gauss-seidel", "variable"];

/// `<mimic:System>`.
#[derive(Clone, Debug, Default)]
pub(crate) struct MimicSystem {
    pub algorithm: Option<String>,
    pub step: Option<TimeSpec>,
    pub stop: Option<TimeSpec>,
    pub start: Option<TimeSpec>,
    pub tolerance: Option<f64>,
    pub real_time_factor: Option<f64>,
    pub early_return: Option<bool>,
    pub order: Option<Vec<String>>,
    /// `[system.variable]`: `rtol`, `atol` (numbers), `min_step`, `max_step` (times).
    pub variable: Vec<(String, ParamValue)>,
    pub recorders: Vec<Recorder>,
    pub events: Vec<Event>,
}

#[derive(Clone, Debug)]
pub(crate) struct Recorder {
    pub file: String,
    pub every: Option<u64>,
    pub variables: Vec<String>,
}

#[derive(Clone, Debug)]
pub(crate) struct Event {
    pub time: TimeSpec,
    pub set: String,
    pub value: ParamValue,
}

/// `<mimic:Unit>`: the unit's own step and keys of its section that are not parameters.
#[derive(Clone, Debug, Default)]
pub(crate) struct MimicUnit {
    pub step: Option<TimeSpec>,
    pub settings: Vec<(String, ParamValue)>,
}

/// Text as a time: a number of seconds or a number with a unit (`"1ms"`), checked.
pub(crate) fn time(text: &str) -> Result<TimeSpec, String> {
    let t = text.trim();
    let spec = if let Ok(i) = t.parse::<i64>() {
        TimeSpec::Int(i)
    } else if let Ok(f) = t.parse::<f64>() {
        TimeSpec::Secs(f)
    } else {
        TimeSpec::Text(t.to_string())
    };
    spec.to_nanos().map(|_| spec).map_err(|e| format!("\"{text}\" is not a time: {e}"))
}

/// A TOML literal (`1.0`, `"x"`, `[1, 2]`) as a value.
pub(crate) fn literal(text: &str) -> Result<ParamValue, String> {
    #[derive(serde::Deserialize)]
    struct One {
        v: ParamValue,
    }
    if text.contains('\n') {
        return Err(format!("\"{text}\" is not a one-line TOML value"));
    }
    toml::from_str::<One>(&format!("v = {text}"))
        .map(|o| o.v)
        .map_err(|_| format!("\"{text}\" is not a TOML value (1.0, true, \"text\", [1, 2])"))
}

/// The payload element `<mimic:{local}>` of the annotation of type `ty` on `holder`.
fn payload<'a, 'i>(holder: Node<'a, 'i>, ty: &str, local: &str, file: &str, rep: &mut Report) -> Option<Node<'a, 'i>> {
    let anns = xml::child(holder, "Annotations")?;
    let ann = xml::children(anns, "Annotation").find(|a| a.attribute("type") == Some(ty))?;
    let found = ann.children().find(|c| c.is_element() && c.tag_name().namespace() == Some(MIMIC_NS) && c.tag_name().name() == local);
    if found.is_none() {
        rep.err(file, &xml::tag(ann, &["type"]), format!("the annotation holds no <mimic:{local}> in namespace {MIMIC_NS}"));
    }
    found
}

fn mimic_children<'a, 'i>(node: Node<'a, 'i>, local: &'a str) -> impl Iterator<Item = Node<'a, 'i>> + 'a {
    node.children().filter(move |c| c.is_element() && c.tag_name().namespace() == Some(MIMIC_NS) && c.tag_name().name() == local)
}

/// Reads `org.mimic.system` from the `Annotations` of `holder`.
pub(crate) fn system(holder: Node, file: &str, rep: &mut Report) -> Option<MimicSystem> {
    let node = payload(holder, SYSTEM_TYPE, "System", file, rep)?;
    let tag = xml::tag(node, &["algorithm", "step", "stop"]).replacen("<", "<mimic:", 1);
    let mut m = MimicSystem::default();
    let bad = |rep: &mut Report, msg: String| rep.err(file, &tag, msg);
    if let Some(a) = node.attribute("algorithm") {
        if ALGORITHMS.contains(&a) {
            m.algorithm = Some(a.to_string());
        } else {
            bad(rep, format!("algorithm=\"{a}\" is not one of {}", ALGORITHMS.join(", ")));
        }
    }
    for (key, slot) in [("step", &mut m.step), ("stop", &mut m.stop), ("start", &mut m.start)] {
        if let Some(t) = node.attribute(key) {
            match time(t) {
                Ok(v) => *slot = Some(v),
                Err(e) => bad(rep, format!("{key}: {e}")),
            }
        }
    }
    for (key, slot) in [("tolerance", &mut m.tolerance), ("real_time_factor", &mut m.real_time_factor)] {
        if let Some(t) = node.attribute(key) {
            match t.trim().parse::<f64>() {
                Ok(v) => *slot = Some(v),
                Err(_) => bad(rep, format!("{key}=\"{t}\" is not a number")),
            }
        }
    }
    if let Some(t) = node.attribute("early_return") {
        match xml::parse_bool(t) {
            Some(b) => m.early_return = Some(b),
            None => bad(rep, format!("early_return=\"{t}\" is not true or false")),
        }
    }
    m.order = node.attribute("order").map(|o| o.split_whitespace().map(str::to_string).collect());
    if let Some(v) = mimic_children(node, "VariableStep").next() {
        for a in v.attributes() {
            let value = match a.name() {
                "rtol" | "atol" => a.value().trim().parse::<f64>().map(ParamValue::Float).map_err(|_| "not a number".to_string()),
                "min_step" | "max_step" => time(a.value()).map(|t| time_value(&t)),
                other => Err(format!("'{other}' is not a variable-step setting (rtol, atol, min_step, max_step)")),
            };
            match value {
                Ok(val) => m.variable.push((a.name().to_string(), val)),
                Err(e) => rep.err(file, "<mimic:VariableStep>", format!("{}=\"{}\": {e}", a.name(), a.value())),
            }
        }
    }
    for r in mimic_children(node, "Recorder") {
        let rtag = xml::tag(r, &["file"]).replacen("<", "<mimic:", 1);
        let Some(f) = r.attribute("file") else {
            rep.err(file, &rtag, "a recorder needs a file");
            continue;
        };
        let every = match r.attribute("every").map(|e| e.trim().parse::<u64>()) {
            None => None,
            Some(Ok(n)) => Some(n),
            Some(Err(_)) => {
                rep.err(file, &rtag, "every is not a whole number");
                None
            }
        };
        let variables = mimic_children(r, "Record").filter_map(|v| v.attribute("variable").map(str::to_string)).collect();
        m.recorders.push(Recorder { file: f.to_string(), every, variables });
    }
    for e in mimic_children(node, "Event") {
        let etag = xml::tag(e, &["time", "set", "value"]).replacen("<", "<mimic:", 1);
        let parsed = (|| {
            let t = time(e.attribute("time").ok_or("an event needs time, set and value")?)?;
            let set = e.attribute("set").ok_or("an event needs time, set and value")?.to_string();
            let value = literal(e.attribute("value").ok_or("an event needs time, set and value")?)?;
            Ok::<_, String>(Event { time: t, set, value })
        })();
        match parsed {
            Ok(ev) => m.events.push(ev),
            Err(msg) => rep.err(file, &etag, msg),
        }
    }
    Some(m)
}

/// A time as a TOML value (seconds as a number, text with a unit as a string).
pub(crate) fn time_value(t: &TimeSpec) -> ParamValue {
    match t {
        TimeSpec::Int(i) => ParamValue::Int(*i),
        TimeSpec::Secs(s) => ParamValue::Float(*s),
        TimeSpec::Text(s) => ParamValue::Str(s.clone()),
    }
}

/// Reads `org.mimic.unit` from a component.
pub(crate) fn unit(component: Node, file: &str, ctag: &str, rep: &mut Report) -> MimicUnit {
    let mut u = MimicUnit::default();
    let Some(node) = payload(component, UNIT_TYPE, "Unit", file, rep) else { return u };
    if let Some(s) = node.attribute("step") {
        match time(s) {
            Ok(t) => u.step = Some(t),
            Err(e) => rep.err(file, ctag, format!("<mimic:Unit step>: {e}")),
        }
    }
    for s in mimic_children(node, "Setting") {
        match (s.attribute("name"), s.attribute("value").map(literal)) {
            (Some(n), Some(Ok(v))) => u.settings.push((n.to_string(), v)),
            (_, Some(Err(e))) => rep.err(file, ctag, format!("<mimic:Setting>: {e}")),
            _ => rep.err(file, ctag, "<mimic:Setting> needs name and value"),
        }
    }
    u
}
