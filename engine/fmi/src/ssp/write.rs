//! The XML texts of a packed SSP: `SystemStructure.ssd` (with mimic's annotations) and
//! `resources/parameters.ssv`.

use super::annotation::{SYSTEM_TYPE, UNIT_TYPE};
use super::emit;
use super::xml::{MIMIC_NS, Ns, esc};
use mimic_cosim::system::file::{AlgorithmName, SystemFile, TimeSpec};
use mimic_cosim::{ParamValue, VarType};
use std::fmt::Write;

/// A component to write.
pub(crate) struct CompOut {
    pub name: String,
    pub mime: &'static str,
    pub source: String,
    /// (name, kind, SSP 1.0 type element)
    pub connectors: Vec<(String, String, Option<&'static str>)>,
    pub step: Option<TimeSpec>,
    pub settings: Vec<(String, ParamValue)>,
}

/// A parameter to write.
pub(crate) struct ParamOut {
    pub name: String,
    pub ty: &'static str,
    pub values: Vec<String>,
    pub array: bool,
    /// Arrays and 64-bit integers exist from SSP 2.0 on.
    pub needs_v2: bool,
}

/// A connection: (unit, var) -> (unit, var), gain, offset.
pub(crate) type ConnOut = ((String, String), (String, String), Option<f64>, Option<f64>);

/// The SSP 1.0 connector type element of a lane.
pub(crate) fn type_element(lane: VarType) -> &'static str {
    match lane {
        VarType::F64 => "Real",
        VarType::I64 => "Integer",
        VarType::Bool => "Boolean",
        VarType::Str => "String",
        VarType::Bytes => "Binary",
    }
}

fn time(t: &TimeSpec) -> String {
    match t {
        TimeSpec::Int(i) => i.to_string(),
        TimeSpec::Secs(s) => format!("{s:?}"),
        TimeSpec::Text(s) => s.clone(),
    }
}

fn secs(t: &TimeSpec) -> Option<String> {
    t.to_nanos().ok().map(|ns| format!("{:?}", ns as f64 / 1e9))
}

/// `SystemStructure.ssd`.
pub(crate) fn ssd(sys: &SystemFile, comps: &[CompOut], conns: &[ConnOut], has_params: bool) -> String {
    let name = esc(&sys.system.name);
    let mut x = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let _ = writeln!(
        x,
        "<ssd:SystemStructureDescription xmlns:ssd=\"{}\" xmlns:ssc=\"{}\" xmlns:ssv=\"{}\" xmlns:mimic=\"{MIMIC_NS}\" version=\"1.0\" name=\"{name}\" generationTool=\"mimic {}\">",
        Ns::Ssd.uri(),
        Ns::Ssc.uri(),
        Ns::Ssv.uri(),
        env!("CARGO_PKG_VERSION")
    );
    let _ = writeln!(x, "  <ssd:System name=\"{name}\">");
    if has_params {
        x.push_str("    <ssd:ParameterBindings>\n      <ssd:ParameterBinding source=\"resources/parameters.ssv\"/>\n    </ssd:ParameterBindings>\n");
    }
    if !comps.is_empty() {
        x.push_str("    <ssd:Elements>\n");
        for c in comps {
            component(&mut x, c);
        }
        x.push_str("    </ssd:Elements>\n");
    }
    if !conns.is_empty() {
        x.push_str("    <ssd:Connections>\n");
        for ((fu, fv), (tu, tv), gain, offset) in conns {
            let open = format!(
                "startElement=\"{}\" startConnector=\"{}\" endElement=\"{}\" endConnector=\"{}\"",
                esc(fu),
                esc(fv),
                esc(tu),
                esc(tv)
            );
            if gain.is_none() && offset.is_none() {
                let _ = writeln!(x, "      <ssd:Connection {open}/>");
            } else {
                let _ = writeln!(x, "      <ssd:Connection {open}>");
                let _ = writeln!(
                    x,
                    "        <ssc:LinearTransformation factor=\"{:?}\" offset=\"{:?}\"/>",
                    gain.unwrap_or(1.0),
                    offset.unwrap_or(0.0)
                );
                x.push_str("      </ssd:Connection>\n");
            }
        }
        x.push_str("    </ssd:Connections>\n");
    }
    let _ = writeln!(x, "    <ssd:Annotations>\n      <ssc:Annotation type=\"{SYSTEM_TYPE}\">");
    system_annotation(&mut x, sys);
    x.push_str("      </ssc:Annotation>\n    </ssd:Annotations>\n  </ssd:System>\n");
    let start = sys.system.start.as_ref().and_then(secs).unwrap_or_else(|| "0.0".into());
    if let Some(stop) = secs(&sys.system.stop) {
        let _ = writeln!(x, "  <ssd:DefaultExperiment startTime=\"{start}\" stopTime=\"{stop}\"/>");
    }
    x.push_str("</ssd:SystemStructureDescription>\n");
    x
}

fn component(x: &mut String, c: &CompOut) {
    let _ = writeln!(x, "      <ssd:Component name=\"{}\" type=\"{}\" source=\"{}\">", esc(&c.name), c.mime, esc(&c.source));
    if !c.connectors.is_empty() {
        x.push_str("        <ssd:Connectors>\n");
        for (n, kind, ty) in &c.connectors {
            match ty {
                Some(t) => {
                    let _ = writeln!(x, "          <ssd:Connector name=\"{}\" kind=\"{kind}\"><ssc:{t}/></ssd:Connector>", esc(n));
                }
                None => {
                    let _ = writeln!(x, "          <ssd:Connector name=\"{}\" kind=\"{kind}\"/>", esc(n));
                }
            }
        }
        x.push_str("        </ssd:Connectors>\n");
    }
    if c.step.is_some() || !c.settings.is_empty() {
        let _ = writeln!(x, "        <ssd:Annotations>\n          <ssc:Annotation type=\"{UNIT_TYPE}\">");
        let step = c.step.as_ref().map(|s| format!(" step=\"{}\"", esc(&time(s)))).unwrap_or_default();
        let _ = writeln!(x, "            <mimic:Unit{step}>");
        for (k, v) in &c.settings {
            let _ = writeln!(x, "              <mimic:Setting name=\"{}\" value=\"{}\"/>", esc(k), esc(&emit::value(v)));
        }
        x.push_str("            </mimic:Unit>\n          </ssc:Annotation>\n        </ssd:Annotations>\n");
    }
    x.push_str("      </ssd:Component>\n");
}

fn system_annotation(x: &mut String, sys: &SystemFile) {
    let s = &sys.system;
    let mut attrs = Vec::new();
    if let Some(a) = s.algorithm {
        attrs.push((
            "algorithm",
            match a {
                AlgorithmName::Jacobi => "jacobi".to_string(),
                AlgorithmName::GaussSeidel => "gauss-seidel".to_string(),
                AlgorithmName::Variable => "variable".to_string(),
            },
        ));
    }
    attrs.push(("step", time(&s.step)));
    attrs.push(("stop", time(&s.stop)));
    if let Some(t) = &s.start {
        attrs.push(("start", time(t)));
    }
    if let Some(t) = s.tolerance {
        attrs.push(("tolerance", format!("{t:?}")));
    }
    if let Some(r) = s.real_time_factor {
        attrs.push(("real_time_factor", format!("{r:?}")));
    }
    if let Some(e) = s.early_return {
        attrs.push(("early_return", e.to_string()));
    }
    if let Some(o) = &s.order {
        attrs.push(("order", o.join(" ")));
    }
    let attrs: String = attrs.iter().map(|(k, v)| format!(" {k}=\"{}\"", esc(v))).collect();
    let _ = writeln!(x, "        <mimic:System{attrs}>");
    if let Some(v) = &s.variable {
        let mut a = String::new();
        for (k, val) in [("rtol", v.rtol), ("atol", v.atol)] {
            if let Some(val) = val {
                let _ = write!(a, " {k}=\"{val:?}\"");
            }
        }
        for (k, val) in [("min_step", &v.min_step), ("max_step", &v.max_step)] {
            if let Some(val) = val {
                let _ = write!(a, " {k}=\"{}\"", esc(&time(val)));
            }
        }
        let _ = writeln!(x, "          <mimic:VariableStep{a}/>");
    }
    for r in &sys.recorders {
        let every = r.every.map(|n| format!(" every=\"{n}\"")).unwrap_or_default();
        let _ = writeln!(x, "          <mimic:Recorder file=\"{}\"{every}>", esc(r.file.get_ref()));
        for v in &r.variables {
            let _ = writeln!(x, "            <mimic:Record variable=\"{}\"/>", esc(v.get_ref()));
        }
        x.push_str("          </mimic:Recorder>\n");
    }
    for e in &sys.events {
        let _ = writeln!(
            x,
            "          <mimic:Event time=\"{}\" set=\"{}\" value=\"{}\"/>",
            esc(&time(&e.time)),
            esc(e.set.get_ref()),
            esc(&emit::value(&e.value))
        );
    }
    x.push_str("        </mimic:System>\n");
}

/// `resources/parameters.ssv`.
pub(crate) fn ssv(params: &[ParamOut], v2: bool) -> String {
    let mut x = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let _ = writeln!(
        x,
        "<ssv:ParameterSet xmlns:ssv=\"{}\" xmlns:ssc=\"{}\" version=\"{}\" name=\"parameters\">\n  <ssv:Parameters>",
        Ns::Ssv.uri(),
        Ns::Ssc.uri(),
        if v2 { "2.0" } else { "1.0" }
    );
    for p in params {
        let _ = write!(x, "    <ssv:Parameter name=\"{}\">", esc(&p.name));
        let by_child = matches!(p.ty, "String" | "Binary") && (p.array || p.values.len() != 1);
        if by_child {
            let _ = write!(x, "<ssv:{}>", p.ty);
            for v in &p.values {
                let _ = write!(x, "<ssv:Value value=\"{}\"/>", esc(v));
            }
            let _ = write!(x, "</ssv:{}>", p.ty);
        } else {
            let _ = write!(x, "<ssv:{} value=\"{}\"/>", p.ty, esc(&p.values.join(" ")));
        }
        if p.array {
            let _ = write!(x, "<ssc:Dimension size=\"{}\"/>", p.values.len());
        }
        x.push_str("</ssv:Parameter>\n");
    }
    x.push_str("  </ssv:Parameters>\n</ssv:ParameterSet>\n");
    x
}
