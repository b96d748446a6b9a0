//! SSP archives: translated systems run exactly like their hand-written TOML twins; the
//! transformation and the parameter file matter; conversions round-trip; bad archives give
//! messages naming the file inside the archive and the element.

mod common;

use mimic_fmi::ssp::{self, SspOptions};
use std::io::Write;
use std::path::{Path, PathBuf};

const NS: &str = r#"xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon" xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" xmlns:ssm="http://ssp-standard.org/SSP1/SystemStructureParameterMapping" xmlns:mimic="https://mimic.invalid/ssp/1""#;

const ANNOTATION: &str = r#"<ssd:Annotations><ssc:Annotation type="org.mimic.system"><mimic:System algorithm="gauss-seidel" step="10ms" stop="2"/></ssc:Annotation></ssd:Annotations>"#;

const OSC: &str = r#"<ssd:Component name="osc" type="application/x-fmu-sharedlibrary" source="resources/VanDerPol3.fmu">
  <ssd:Connectors><ssd:Connector name="x0" kind="output"><ssc:Real/></ssd:Connector></ssd:Connectors>
</ssd:Component>"#;
const GAIN: &str = r#"<ssd:Component name="gain" source="resources/Gain3.fmu">
  <ssd:Connectors><ssd:Connector name="u" kind="input"><ssc:Real/></ssd:Connector></ssd:Connectors>
</ssd:Component>"#;
const LINK: &str = r#"<ssd:Connection startElement="osc" startConnector="x0" endElement="gain" endConnector="u"><ssc:LinearTransformation factor="3" offset="0.25"/></ssd:Connection>"#;
const LINK_PLAIN: &str = r#"<ssd:Connection startElement="osc" startConnector="x0" endElement="gain" endConnector="u"/>"#;
const BIND: &str = r#"<ssd:ParameterBindings><ssd:ParameterBinding source="resources/params.ssv"/></ssd:ParameterBindings>"#;

fn params_ssv(entries: &[(&str, &str)]) -> String {
    let ps: String = entries.iter().map(|(n, v)| format!(r#"<ssv:Parameter name="{n}"><ssv:Real value="{v}"/></ssv:Parameter>"#)).collect();
    format!(
        r#"<?xml version="1.0"?><ssv:ParameterSet xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" version="1.0" name="p"><ssv:Parameters>{ps}</ssv:Parameters></ssv:ParameterSet>"#
    )
}

/// An SSD with `system` (bindings, elements, connections, annotations: its content).
fn ssd(system: &str) -> String {
    format!(
        r#"<?xml version="1.0" encoding="UTF-8"?><ssd:SystemStructureDescription {NS} version="1.0" name="vdp_gain"><ssd:System name="root">{system}</ssd:System><ssd:DefaultExperiment startTime="0" stopTime="2"/></ssd:SystemStructureDescription>"#
    )
}

fn standard(bind: &str, link: &str) -> String {
    ssd(&format!("{bind}<ssd:Elements>{OSC}{GAIN}</ssd:Elements><ssd:Connections>{link}</ssd:Connections>{ANNOTATION}"))
}

/// Writes `name` in `dir` as an SSP holding `SystemStructure.ssd`, the given text files and
/// the FMUs VanDerPol3, Gain3 and Feedthrough3 under `resources/`.
fn archive(dir: &Path, name: &str, ssd: &str, texts: &[(&str, String)]) -> PathBuf {
    let path = dir.join(name);
    let mut z = zip::ZipWriter::new(std::fs::File::create(&path).unwrap());
    let opts = zip::write::SimpleFileOptions::default();
    z.start_file("SystemStructure.ssd", opts).unwrap();
    z.write_all(ssd.as_bytes()).unwrap();
    for (n, t) in texts {
        z.start_file(*n, opts).unwrap();
        z.write_all(t.as_bytes()).unwrap();
    }
    for f in ["VanDerPol3", "Gain3", "Feedthrough3"] {
        z.start_file(format!("resources/{f}.fmu"), opts).unwrap();
        z.write_all(&std::fs::read(common::fmu(f)).unwrap()).unwrap();
    }
    z.finish().unwrap();
    path
}

fn opts() -> SspOptions {
    SspOptions { record_all: true, ..Default::default() }
}

/// Runs a system file; the text of recorder `file`.
fn run_file(path: &Path, file: &str) -> String {
    let mut m = common::load(path).unwrap_or_else(|e| panic!("{e}"));
    let out = path.parent().unwrap().join(format!("out-{}", path.file_stem().unwrap().to_string_lossy()));
    m.run(&out, false).unwrap();
    std::fs::read_to_string(out.join(file)).unwrap()
}

/// Translates and runs an SSP (as `mimic run x.ssp` does); the CSV of every output.
fn run_ssp(path: &Path) -> String {
    let toml = ssp::load(path, &opts()).unwrap_or_else(|e| panic!("{e}"));
    let file = path.with_extension("generated.toml");
    std::fs::write(&file, toml).unwrap();
    run_file(&file, "vdp_gain.csv")
}

fn error(path: &Path) -> String {
    match ssp::load(path, &opts()) {
        Ok(t) => panic!("expected an error, got\n{t}"),
        Err(e) => e.to_string(),
    }
}

fn valid_ssp(dir: &Path) -> PathBuf {
    archive(dir, "plant.ssp", &standard(BIND, LINK), &[("resources/params.ssv", params_ssv(&[("gain.k", "4"), ("osc.mu", "1.5")]))])
}

const TWIN: &str = r#"
[system]
name = "vdp_gain"
stop = 2
step = "10ms"
algorithm = "gauss-seidel"

[[units]]
name = "osc"
kind = "fmu"
fmu = "VDP"
parameters = { mu = 1.5 }

[[units]]
name = "gain"
kind = "fmu"
fmu = "GAIN"
parameters = { k = 4.0 }

[[connections]]
from = "osc.x0"
to = "gain.u"
gain = 3.0
offset = 0.25

[[recorders]]
file = "vdp_gain.csv"
variables = ["osc.*", "gain.*"]
"#;

fn twin_csv(dir: &Path) -> String {
    let text = TWIN.replace("VDP", &common::fmu("VanDerPol3")).replace("GAIN", &common::fmu("Gain3"));
    let path = dir.join("twin.toml");
    std::fs::write(&path, text).unwrap();
    run_file(&path, "vdp_gain.csv")
}

#[test]
fn an_ssp_runs_exactly_like_its_hand_written_toml() {
    let dir = tempfile::tempdir().unwrap();
    let from_ssp = run_ssp(&valid_ssp(dir.path()));
    let twin = twin_csv(dir.path());
    assert_eq!(from_ssp.lines().count(), 1 + 201);
    assert_eq!(from_ssp, twin);
    // gain.y = k (3 x0 + 0.25) + c at t = 0 with x0 = 2, k = 4, c = 0.5
    assert_eq!(common::column(&from_ssp, "gain.y")[0], 25.5);
}

#[test]
fn the_transformation_and_the_parameter_file_both_matter() {
    let dir = tempfile::tempdir().unwrap();
    let reference = run_ssp(&valid_ssp(dir.path()));
    let ssv = params_ssv(&[("gain.k", "4"), ("osc.mu", "1.5")]);
    let plain_dir = dir.path().join("plain");
    std::fs::create_dir(&plain_dir).unwrap();
    let plain = run_ssp(&archive(&plain_dir, "plant.ssp", &standard(BIND, LINK_PLAIN), &[("resources/params.ssv", ssv.clone())]));
    assert_ne!(plain, reference, "dropping the LinearTransformation must change the result");
    assert_eq!(common::column(&plain, "gain.y")[0], 4.0 * 2.0 + 0.5);
    let unbound_dir = dir.path().join("unbound");
    std::fs::create_dir(&unbound_dir).unwrap();
    let unbound = run_ssp(&archive(&unbound_dir, "plant.ssp", &standard("", LINK), &[("resources/params.ssv", ssv)]));
    assert_ne!(unbound, reference, "dropping the parameter binding must change the result");
    assert_eq!(common::column(&unbound, "gain.y")[0], 2.0 * 6.25 + 0.5);
}

#[test]
fn ssp_to_toml_to_ssp_round_trips() {
    let dir = tempfile::tempdir().unwrap();
    let original = valid_ssp(dir.path());
    let reference = run_ssp(&original);
    let conv = dir.path().join("conv");
    std::fs::create_dir(&conv).unwrap();
    let toml = conv.join("plant.toml");
    ssp::convert_to_toml(&original, &toml, &opts()).unwrap();
    let text = std::fs::read_to_string(&toml).unwrap();
    assert!(text.starts_with("# Generated by mimic from "), "{text}");
    assert!(text.contains("fmu = \"plant_fmus/VanDerPol3.fmu\"") && text.contains("fmu = \"plant_fmus/Gain3.fmu\""), "{text}");
    assert!(text.contains("parameters = { k = 4.0 }"), "{text}");
    assert!(conv.join("plant_fmus/Gain3.fmu").is_file());
    assert_eq!(run_file(&toml, "vdp_gain.csv"), reference);
    let back = dir.path().join("back");
    std::fs::create_dir(&back).unwrap();
    let rt = back.join("plant.ssp");
    ssp::convert_to_ssp(&toml, &rt).unwrap();
    assert_eq!(run_ssp(&rt), reference);
}

#[test]
fn mimic_systems_of_built_in_units_round_trip() {
    let dir = tempfile::tempdir().unwrap();
    let original = common::repo().join("scenarios/msd_split.toml");
    let packed = dir.path().join("msd.ssp");
    ssp::convert_to_ssp(&original, &packed).unwrap();
    let toml = ssp::load(&packed, &opts()).unwrap();
    assert!(toml.contains("kind = \"msd_mass\""), "{toml}");
    let generated = dir.path().join("msd.toml");
    std::fs::write(&generated, toml).unwrap();
    let local = dir.path().join("local.toml");
    let text = std::fs::read_to_string(&original).unwrap();
    std::fs::write(&local, &text[..text.find("[report]").unwrap()]).unwrap();
    assert_eq!(run_file(&generated, "msd.csv"), run_file(&local, "msd.csv"));
}

#[test]
fn the_step_comes_from_the_options_the_annotation_or_nowhere() {
    let dir = tempfile::tempdir().unwrap();
    let body = format!("{BIND}<ssd:Elements>{OSC}{GAIN}</ssd:Elements><ssd:Connections>{LINK}</ssd:Connections>");
    let path = archive(dir.path(), "plant.ssp", &ssd(&body), &[("resources/params.ssv", params_ssv(&[("gain.k", "4")]))]);
    let e = error(&path);
    assert!(e.contains("plant.ssp: SystemStructure.ssd: no step: give --step or the org.mimic.system annotation"), "{e}");
    let with_step = SspOptions { step: Some("1ms".into()), algorithm: Some("jacobi".into()), ..opts() };
    let toml = ssp::load(&path, &with_step).unwrap();
    assert!(toml.contains("step = \"1ms\"") && toml.contains("stop = 2.0") && toml.contains("algorithm = \"jacobi\""), "{toml}");
    // The options take precedence over the annotation.
    let annotated = valid_ssp(&dir.path().join("a").tap_mkdir());
    let toml = ssp::load(&annotated, &SspOptions { stop: Some("0.5".into()), ..opts() }).unwrap();
    assert!(toml.contains("stop = 0.5") && toml.contains("step = \"10ms\""), "{toml}");
}

trait Mkdir {
    fn tap_mkdir(self) -> Self;
}
impl Mkdir for PathBuf {
    fn tap_mkdir(self) -> Self {
        std::fs::create_dir_all(&self).unwrap();
        self
    }
}

#[test]
fn bindings_follow_the_precedence_prefix_and_mapping_rules() {
    let dir = tempfile::tempdir().unwrap();
    // Component level: inline k = 5; system level, prefixed: k = 6 (wins); a mapping turns
    // the file's "damping" into osc.mu, doubled.
    let gain = r#"<ssd:Component name="gain" source="resources/Gain3.fmu"><ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues>
        <ssv:ParameterSet version="1.0" name="inline"><ssv:Parameters><ssv:Parameter name="k"><ssv:Real value="5"/></ssv:Parameter><ssv:Parameter name="c"><ssv:Integer value="2"/></ssv:Parameter></ssv:Parameters></ssv:ParameterSet>
        </ssd:ParameterValues></ssd:ParameterBinding></ssd:ParameterBindings></ssd:Component>"#;
    let bind = r#"<ssd:ParameterBindings>
        <ssd:ParameterBinding source="resources/gain.ssv" prefix="gain."/>
        <ssd:ParameterBinding source="resources/osc.ssv"><ssd:ParameterMapping source="resources/osc.ssm"/></ssd:ParameterBinding>
      </ssd:ParameterBindings>"#;
    let ssm = r#"<ssm:ParameterMapping xmlns:ssm="http://ssp-standard.org/SSP1/SystemStructureParameterMapping" xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon" version="1.0">
        <ssm:MappingEntry source="damping" target="osc.mu"><ssc:LinearTransformation factor="2"/></ssm:MappingEntry></ssm:ParameterMapping>"#;
    let body = format!("{bind}<ssd:Elements>{OSC}{gain}</ssd:Elements><ssd:Connections>{LINK}</ssd:Connections>{ANNOTATION}");
    let path = archive(
        dir.path(),
        "plant.ssp",
        &ssd(&body),
        &[
            ("resources/gain.ssv", params_ssv(&[("k", "6")])),
            ("resources/osc.ssv", params_ssv(&[("damping", "0.75"), ("unmapped", "1")])),
            ("resources/osc.ssm", ssm.into()),
        ],
    );
    let toml = ssp::load(&path, &opts()).unwrap_or_else(|e| panic!("{e}"));
    assert!(toml.contains("parameters = { c = 2.0, k = 6.0 }"), "{toml}");
    assert!(toml.contains("parameters = { mu = 1.5 }"), "{toml}");
}

#[test]
fn nested_systems_are_flattened_through_their_connectors() {
    let dir = tempfile::tempdir().unwrap();
    // plant (a system) holds osc; plant.pos = 2 x0; gain.u = 1.5 plant.pos + 0.25.
    let plant = format!(
        r#"<ssd:System name="plant"><ssd:Connectors><ssd:Connector name="pos" kind="output"><ssc:Real/></ssd:Connector></ssd:Connectors>
        <ssd:Elements>{OSC}</ssd:Elements><ssd:Connections><ssd:Connection startElement="osc" startConnector="x0" endConnector="pos"><ssc:LinearTransformation factor="2"/></ssd:Connection></ssd:Connections></ssd:System>"#
    );
    let link = r#"<ssd:Connection startElement="gain" startConnector="u" endElement="plant" endConnector="pos"><ssc:LinearTransformation factor="1.5" offset="0.25"/></ssd:Connection>"#;
    let bind = r#"<ssd:ParameterBindings><ssd:ParameterBinding source="resources/params.ssv"/></ssd:ParameterBindings>"#;
    let body = format!("{bind}<ssd:Elements>{plant}{GAIN}</ssd:Elements><ssd:Connections>{link}</ssd:Connections>{ANNOTATION}");
    let path =
        archive(dir.path(), "plant.ssp", &ssd(&body), &[("resources/params.ssv", params_ssv(&[("gain.k", "4"), ("plant.osc.mu", "1.5")]))]);
    let toml = ssp::load(&path, &opts()).unwrap_or_else(|e| panic!("{e}"));
    assert!(
        toml.contains("name = \"plant_osc\"") && toml.contains("from = \"plant_osc.x0\"\nto = \"gain.u\"\ngain = 3.0\noffset = 0.25"),
        "{toml}"
    );
    let nested = run_ssp(&path);
    let flat = run_ssp(&valid_ssp(&dir.path().join("flat").tap_mkdir()));
    assert_eq!(common::column(&nested, "gain.y"), common::column(&flat, "gain.y"));
}

/// An archive whose SSD is the standard one with `from` replaced by `to`.
fn broken(dir: &Path, from: &str, to: &str) -> String {
    let text = standard(BIND, LINK);
    assert!(text.contains(from), "{from}");
    let path = archive(dir, "plant.ssp", &text.replace(from, to), &[("resources/params.ssv", params_ssv(&[("gain.k", "4")]))]);
    error(&path)
}

#[test]
fn an_unknown_connector_is_named_with_the_connection() {
    let dir = tempfile::tempdir().unwrap();
    let e = broken(dir.path(), r#"startConnector="x0""#, r#"startConnector="y""#);
    assert!(
        e.contains(r#"plant.ssp: SystemStructure.ssd: <ssd:Connection startElement="osc" startConnector="y">: component 'osc' has no connector 'y'"#),
        "{e}"
    );
}

#[test]
fn a_connector_kind_must_match_the_causality() {
    let dir = tempfile::tempdir().unwrap();
    let e = broken(dir.path(), r#"<ssd:Connector name="x0" kind="output">"#, r#"<ssd:Connector name="x0" kind="input">"#);
    assert!(
        e.contains(r#"SystemStructure.ssd: <ssd:Connector name="x0" kind="input">: component 'osc': connector 'x0' has kind="input" but the FMU's variable has causality output"#),
        "{e}"
    );
}

#[test]
fn the_two_ends_must_have_the_same_type() {
    let dir = tempfile::tempdir().unwrap();
    let ft = r#"<ssd:Component name="ft" source="resources/Feedthrough3.fmu"/>"#;
    let link = r#"<ssd:Connection startElement="osc" startConnector="x0" endElement="ft" endConnector="Int32_in"/>"#;
    let body = format!("<ssd:Elements>{OSC}{ft}</ssd:Elements><ssd:Connections>{link}</ssd:Connections>{ANNOTATION}");
    let e = error(&archive(dir.path(), "plant.ssp", &ssd(&body), &[]));
    assert!(e.contains(r#"SystemStructure.ssd: <ssd:Connection startElement="osc" startConnector="x0" endElement="ft" endConnector="Int32_in">: type mismatch: 'osc.x0' is Float64 but 'ft.Int32_in' is Int32"#), "{e}");
    // A connector declared with the wrong type is caught at the declaration.
    let e = broken(
        &dir.path().join("b").tap_mkdir(),
        r#"<ssd:Connector name="u" kind="input"><ssc:Real/>"#,
        r#"<ssd:Connector name="u" kind="input"><ssc:Integer/>"#,
    );
    assert!(e.contains(r#"<ssd:Connector name="u" kind="input">: component 'gain': connector 'u' is declared <ssc:Integer> but the FMU's variable is Float64"#), "{e}");
}

#[test]
fn a_missing_component_or_fmu_is_named() {
    let dir = tempfile::tempdir().unwrap();
    let e = broken(dir.path(), r#"startElement="osc""#, r#"startElement="nosuch""#);
    assert!(e.contains(r#"SystemStructure.ssd: <ssd:Connection startElement="nosuch" startConnector="x0">: there is no component or system 'nosuch' in system 'root'"#), "{e}");
    let e = broken(&dir.path().join("f").tap_mkdir(), "resources/Gain3.fmu", "resources/Missing.fmu");
    assert!(e.contains(r#"SystemStructure.ssd: <ssd:Component name="gain" source="resources/Missing.fmu">: the FMU 'resources/Missing.fmu' is not in the archive"#), "{e}");
}

#[test]
fn a_binding_to_a_variable_that_does_not_exist_is_named() {
    let dir = tempfile::tempdir().unwrap();
    let path = archive(dir.path(), "plant.ssp", &standard(BIND, LINK), &[("resources/params.ssv", params_ssv(&[("gain.kk", "4")]))]);
    let e = error(&path);
    assert!(
        e.contains(r#"plant.ssp: resources/params.ssv: <ssv:Parameter name="gain.kk">: parameter 'gain.kk' names nothing in system 'root': component 'gain' has no variable 'kk'"#),
        "{e}"
    );
    // An output cannot take a start value.
    let path = archive(
        &dir.path().join("o").tap_mkdir(),
        "plant.ssp",
        &standard(BIND, LINK),
        &[("resources/params.ssv", params_ssv(&[("gain.y", "4")]))],
    );
    let e = error(&path);
    assert!(
        e.contains("component 'gain': 'y' is a continuous output variable; FMI allows start values only where initial is exact or approx"),
        "{e}"
    );
}

#[test]
fn a_missing_or_malformed_parameter_file_is_named() {
    let dir = tempfile::tempdir().unwrap();
    let path = archive(dir.path(), "plant.ssp", &standard(BIND, LINK), &[]);
    let e = error(&path);
    assert!(e.contains(r#"plant.ssp: SystemStructure.ssd: <ssd:ParameterBinding source="resources/params.ssv">: the parameter file 'resources/params.ssv' is not in the archive"#), "{e}");
    let path = archive(
        &dir.path().join("m").tap_mkdir(),
        "plant.ssp",
        &standard(BIND, LINK),
        &[("resources/params.ssv", "<ssv:ParameterSet".into())],
    );
    let e = error(&path);
    assert!(e.contains("plant.ssp: resources/params.ssv: not well-formed XML"), "{e}");
    let bad_value = params_ssv(&[("gain.k", "four")]);
    let path = archive(&dir.path().join("v").tap_mkdir(), "plant.ssp", &standard(BIND, LINK), &[("resources/params.ssv", bad_value)]);
    let e = error(&path);
    assert!(e.contains(r#"resources/params.ssv: <ssv:Parameter name="gain.k">: <ssv:Real> value "four" is not a number"#), "{e}");
    let wrong_root = r#"<ParameterSet version="1.0" name="p"><Parameters/></ParameterSet>"#;
    let path =
        archive(&dir.path().join("r").tap_mkdir(), "plant.ssp", &standard(BIND, LINK), &[("resources/params.ssv", wrong_root.into())]);
    let e = error(&path);
    assert!(
        e.contains("resources/params.ssv: the root element is <ParameterSet> in namespace '(none)', expected <ssv:ParameterSet>"),
        "{e}"
    );
}

#[test]
fn mapping_transformations_on_connections_are_refused_by_name() {
    let dir = tempfile::tempdir().unwrap();
    let mapped = r#"<ssd:Connection startElement="osc" startConnector="x0" endElement="gain" endConnector="u"><ssc:BooleanMappingTransformation><ssc:MapEntry source="true" target="false"/></ssc:BooleanMappingTransformation></ssd:Connection>"#;
    let e = broken(dir.path(), LINK, mapped);
    assert!(e.contains(r#"<ssd:Connection startElement="osc" startConnector="x0" endElement="gain" endConnector="u">: <ssc:BooleanMappingTransformation> on a connection is not supported"#), "{e}");
}

#[test]
fn every_problem_is_reported_at_once() {
    let dir = tempfile::tempdir().unwrap();
    let text = standard(BIND, LINK)
        .replace(r#"startConnector="x0""#, r#"startConnector="y""#)
        .replace("resources/Gain3.fmu", "resources/Missing.fmu");
    let path = archive(dir.path(), "plant.ssp", &text, &[("resources/params.ssv", params_ssv(&[("osc.nope", "1")]))]);
    let e = error(&path);
    assert_eq!(e.lines().count(), 3, "{e}");
    assert!(e.lines().all(|l| l.contains("plant.ssp: ")), "{e}");
}

#[test]
fn elements_outside_the_ssp_namespaces_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let text = standard(BIND, LINK).replace("http://ssp-standard.org/SSP1/SystemStructureDescription", "http://example.com/not-ssp");
    let e = error(&archive(dir.path(), "plant.ssp", &text, &[]));
    assert!(
        e.contains(
            "plant.ssp: SystemStructure.ssd: the root element is <SystemStructureDescription> in namespace 'http://example.com/not-ssp'"
        ),
        "{e}"
    );
}

#[test]
fn ssp_2_types_and_differing_units() {
    let dir = tempfile::tempdir().unwrap();
    let text = standard(BIND, LINK)
        .replace(r#"version="1.0" name="vdp_gain""#, r#"version="2.0" name="vdp_gain""#)
        .replace(
            r#"<ssd:Connector name="x0" kind="output"><ssc:Real/>"#,
            r#"<ssd:Connector name="x0" kind="output"><ssc:Float64 unit="m"/>"#,
        )
        .replace(r#"<ssd:Connector name="u" kind="input"><ssc:Real/>"#, r#"<ssd:Connector name="u" kind="input"><ssc:Float64 unit="mm"/>"#);
    let path = archive(dir.path(), "plant.ssp", &text, &[("resources/params.ssv", params_ssv(&[("gain.k", "4")]))]);
    let t = ssp::translate(&path, &opts()).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(t.warnings.len(), 1, "{:?}", t.warnings);
    assert!(t.warnings[0].contains("units differ: 'osc.x0' is [m] and 'gain.u' is [mm]"), "{:?}", t.warnings);
    assert!(t.toml.contains("# warning: "), "{}", t.toml);
}

#[test]
fn a_parameter_on_a_system_connector_reaches_what_it_is_connected_to() {
    let dir = tempfile::tempdir().unwrap();
    // The root's input connector "drive" is bound to 0.5 and connected (factor 2) to
    // gain.u, which nothing else drives: gain.u starts at 1.0.
    let body = format!(
        r#"<ssd:Connectors><ssd:Connector name="drive" kind="input"><ssc:Real/></ssd:Connector></ssd:Connectors>
        <ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues><ssv:ParameterSet version="1.0" name="i"><ssv:Parameters>
        <ssv:Parameter name="drive"><ssv:Real value="0.5"/></ssv:Parameter></ssv:Parameters></ssv:ParameterSet></ssd:ParameterValues></ssd:ParameterBinding></ssd:ParameterBindings>
        <ssd:Elements>{GAIN}</ssd:Elements>
        <ssd:Connections><ssd:Connection startConnector="drive" endElement="gain" endConnector="u"><ssc:LinearTransformation factor="2"/></ssd:Connection></ssd:Connections>{ANNOTATION}"#
    );
    let toml = ssp::load(&archive(dir.path(), "plant.ssp", &ssd(&body), &[]), &opts()).unwrap_or_else(|e| panic!("{e}"));
    assert!(toml.contains("parameters = { u = 1.0 }") && !toml.contains("[[connections]]"), "{toml}");
}

#[test]
fn unit_steps_settings_and_events_survive_the_round_trip() {
    let dir = tempfile::tempdir().unwrap();
    let text = TWIN
        .replace("fmu = \"GAIN\"", "fmu = \"GAIN\"\nstep = \"20ms\"\ninstance = \"g1\"")
        .replace("VDP", &common::fmu("VanDerPol3"))
        .replace("GAIN", &common::fmu("Gain3"))
        + "\n[[events]]\ntime = 0.5\nset = \"gain.u\"\nvalue = 1.0\n";
    let text = text.replace("[[connections]]\nfrom = \"osc.x0\"\nto = \"gain.u\"\ngain = 3.0\noffset = 0.25\n", "");
    let toml = dir.path().join("sys.toml");
    std::fs::write(&toml, &text).unwrap();
    let packed = dir.path().join("sys.ssp");
    ssp::convert_to_ssp(&toml, &packed).unwrap();
    let back = ssp::load(&packed, &opts()).unwrap_or_else(|e| panic!("{e}"));
    assert!(back.contains("step = \"20ms\"\ninstance = \"g1\""), "{back}");
    assert!(back.contains("[[events]]\ntime = 0.5\nset = \"gain.u\"\nvalue = 1.0"), "{back}");
    let generated = dir.path().join("back.toml");
    std::fs::write(&generated, back).unwrap();
    assert_eq!(run_file(&generated, "vdp_gain.csv"), run_file(&toml, "vdp_gain.csv"));
}
