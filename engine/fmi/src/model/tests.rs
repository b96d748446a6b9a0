//! Parsing `modelDescription.xml` of both versions, and the messages for broken ones.

use super::*;
use crate::archive::Extracted;
use mimic_cosim::{Causality, Initial, Value, Variability};

fn parse(xml: &str) -> Result<FmuModel, FmiError> {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("modelDescription.xml"), xml).unwrap();
    let fmu = Extracted { archive: "test.fmu".into(), dir: dir.path().to_path_buf(), sha256: String::new() };
    FmuModel::read(&fmu)
}

const FMI3: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="M" instantiationToken="{tok}" generationTool="hand">
  <CoSimulation modelIdentifier="m" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUState="true"
                canSerializeFMUState="true" canReturnEarlyAfterIntermediateUpdate="true"/>
  <UnitDefinitions><Unit name="m"/></UnitDefinitions>
  <TypeDefinitions><Float64Type name="Length" unit="m"/></TypeDefinitions>
  <DefaultExperiment startTime="0" stopTime="2" stepSize="0.01"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous"/>
    <Float64 name="x" valueReference="1" causality="output" initial="exact" start="1.5" declaredType="Length"/>
    <Float32 name="u" valueReference="2" causality="input" start="0.25"/>
    <Int8 name="i8" valueReference="3" causality="input" start="-128"/>
    <UInt64 name="big" valueReference="4" causality="input" start="18446744073709551615"/>
    <Int64 name="i64" valueReference="5" causality="parameter" variability="fixed" start="-9007199254740993"/>
    <UInt32 name="n" valueReference="6" causality="structuralParameter" variability="fixed" start="3"/>
    <Float64 name="a" valueReference="7" causality="output"><Dimension valueReference="6"/></Float64>
    <Float64 name="b" valueReference="8" causality="input" start="1 2 3"><Dimension start="3"/></Float64>
    <String name="s" valueReference="9" causality="input"><Start value="hello"/></String>
    <Binary name="bin" valueReference="10" causality="input"><Start value="0a0b"/></Binary>
    <Boolean name="flag" valueReference="11" causality="output"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="1" dependencies=""/>
    <Output valueReference="7" dependencies="2 8"/>
    <Output valueReference="11"/>
  </ModelStructure>
</fmiModelDescription>"#;

#[test]
fn fmi3_variables_types_starts_dimensions_and_dependencies() {
    let m = parse(FMI3).unwrap();
    assert_eq!(m.version, FmiVersion::V3);
    assert_eq!(m.token, "{tok}");
    assert!(m.cosim.can_return_early && m.cosim.can_get_and_set_state && m.cosim.can_serialize_state);
    assert_eq!(m.default_experiment.step, Some(0.01));
    assert!(m.by_name("time").is_none(), "the independent variable is left out");
    let x = m.by_name("x").unwrap();
    assert_eq!((x.vr, x.ty, x.causality, x.initial), (1, FmiType::Float64, Causality::Output, Some(Initial::Exact)));
    assert_eq!(x.unit.as_deref(), Some("m"), "unit from the declared type");
    assert_eq!(x.start, Some(Value::F64(vec![1.5])));
    assert_eq!(m.by_name("u").unwrap().start, Some(Value::F64(vec![0.25])));
    assert_eq!(m.by_name("i8").unwrap().start, Some(Value::I64(vec![-128])));
    let big = m.by_name("big").unwrap();
    assert_eq!(big.start, None, "UInt64 beyond i64 keeps the FMU's start, shown as text");
    assert_eq!(big.start_text.as_deref(), Some("18446744073709551615"));
    assert_eq!(m.by_name("i64").unwrap().start, Some(Value::I64(vec![-9007199254740993])), "exact beyond 2^53");
    assert_eq!(m.by_name("i64").unwrap().variability, Variability::Fixed);
    assert_eq!(m.by_name("a").unwrap().dims, vec![3], "size from the structural parameter");
    assert_eq!(m.by_name("b").unwrap().start, Some(Value::F64(vec![1.0, 2.0, 3.0])));
    assert_eq!(m.by_name("s").unwrap().start, Some(Value::Str(vec!["hello".into()])));
    assert_eq!(m.by_name("bin").unwrap().start, Some(Value::Bytes(vec![vec![0x0a, 0x0b]])));
    let idx = |n: &str| m.variables.iter().position(|v| v.name == n).unwrap();
    assert!(m.by_name("x").unwrap().depends_on.is_empty());
    assert_eq!(m.by_name("a").unwrap().depends_on, vec![idx("u"), idx("b")]);
    let all_inputs: Vec<usize> = m.variables.iter().enumerate().filter(|(_, v)| v.causality == Causality::Input).map(|(i, _)| i).collect();
    assert_eq!(m.by_name("flag").unwrap().depends_on, all_inputs, "no dependencies attribute: every input");
}

#[test]
fn fmi2_scalar_variables_and_one_based_structure_indices() {
    let xml = r#"<fmiModelDescription fmiVersion="2.0" modelName="M2" guid="{g}">
      <CoSimulation modelIdentifier="m2" canGetAndSetFMUstate="true"/>
      <ModelVariables>
        <ScalarVariable name="time" valueReference="0" causality="independent"><Real/></ScalarVariable>
        <ScalarVariable name="u" valueReference="1" causality="input"><Real start="2"/></ScalarVariable>
        <ScalarVariable name="n" valueReference="1" causality="input"><Integer start="-7"/></ScalarVariable>
        <ScalarVariable name="y" valueReference="2" causality="output" initial="calculated"><Real/></ScalarVariable>
        <ScalarVariable name="on" valueReference="0" causality="output"><Boolean/></ScalarVariable>
        <ScalarVariable name="e" valueReference="3" causality="parameter" variability="fixed"><Enumeration declaredType="E" start="2"/></ScalarVariable>
      </ModelVariables>
      <ModelStructure><Outputs><Unknown index="4" dependencies="2"/><Unknown index="5"/></Outputs></ModelStructure>
    </fmiModelDescription>"#;
    let m = parse(xml).unwrap();
    assert_eq!((m.version, m.token.as_str(), m.cosim.model_identifier.as_str()), (FmiVersion::V2, "{g}", "m2"));
    assert!(m.cosim.can_get_and_set_state && !m.cosim.can_return_early);
    assert_eq!(m.variables.len(), 5);
    assert_eq!(m.by_name("n").unwrap().ty, FmiType::Int32);
    assert_eq!(m.by_name("n").unwrap().start, Some(Value::I64(vec![-7])));
    assert_eq!(m.by_name("e").unwrap().ty, FmiType::Enumeration);
    assert_eq!(m.by_name("y").unwrap().depends_on, vec![0], "index 2 is 'u' (1-based, time counted)");
    assert_eq!(m.by_name("on").unwrap().depends_on, vec![0, 1], "no dependencies: every input");
}

#[test]
fn broken_descriptions_name_the_archive_the_file_and_the_variable() {
    let err = |xml: &str| parse(xml).unwrap_err().to_string();
    let e = err("<fmiModelDescription fmiVersion=\"3.0\"");
    assert!(e.contains("test.fmu") && e.contains("modelDescription.xml") && e.contains("not well-formed"), "{e}");
    let e = err(
        r#"<fmiModelDescription fmiVersion="3.0" modelName="M" instantiationToken="t"><ModelExchange modelIdentifier="m"/></fmiModelDescription>"#,
    );
    assert!(e.contains("no Co-Simulation interface") && e.contains("ModelExchange"), "{e}");
    let e = err(r#"<fmiModelDescription fmiVersion="1.0"/>"#);
    assert!(e.contains("fmiVersion \"1.0\" is not supported"), "{e}");
    let bad_start = FMI3.replace(r#"start="-128""#, r#"start="-129""#);
    let e = err(&bad_start);
    assert!(e.contains("variable 'i8'") && e.contains("outside the range of Int8"), "{e}");
    let dup = FMI3.replace(r#"name="u" valueReference="2""#, r#"name="u" valueReference="1""#);
    let e = err(&dup);
    assert!(e.contains("value reference 1 is used twice"), "{e}");
    let dangling = FMI3.replace(r#"dependencies="2 8""#, r#"dependencies="2 99""#);
    let e = err(&dangling);
    assert!(e.contains("output 'a'") && e.contains("\"99\" names no variable"), "{e}");
    let arr = FMI3.replace(r#"start="1 2 3""#, r#"start="1 2""#);
    let e = err(&arr);
    assert!(e.contains("variable 'b': 2 start values for an array of 3 elements"), "{e}");
}

#[test]
fn hex_text_of_binary_values() {
    assert_eq!(parse_hex("0a0B"), Some(vec![10, 11]));
    assert_eq!(parse_hex(""), Some(vec![]));
    assert_eq!(parse_hex("0x01"), Some(vec![1]));
    assert_eq!(parse_hex("abc"), None);
    assert_eq!(parse_hex("zz"), None);
}
