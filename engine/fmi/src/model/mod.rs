//! What an FMU's `modelDescription.xml` says, in one form for FMI 2.0 and 3.0.
//!
//! Parsing is strict where mimic depends on a value (value references, types, causality,
//! array sizes) and names the variable and the archive in every message.

mod fmi2;
mod fmi3;
#[cfg(test)]
mod tests;

use crate::archive::Extracted;
use crate::error::FmiError;
use mimic_cosim::{Causality, Initial, Value, VarType, Variability};

/// The FMI version of an FMU.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FmiVersion {
    V2,
    V3,
}

impl std::fmt::Display for FmiVersion {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            FmiVersion::V2 => "2.0",
            FmiVersion::V3 => "3.0",
        })
    }
}

/// An FMI base type. Each maps losslessly onto one of mimic's value lanes: floats onto
/// `f64` (a `Float32` widens exactly), integers and enumerations onto `i64` (a `UInt64`
/// above `i64::MAX` is refused with an error naming the variable, never wrapped).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum FmiType {
    Float32,
    Float64,
    Int8,
    UInt8,
    Int16,
    UInt16,
    Int32,
    UInt32,
    Int64,
    UInt64,
    Boolean,
    String,
    Binary,
    Enumeration,
}

impl FmiType {
    /// The mimic lane that carries this type.
    pub fn lane(self) -> VarType {
        use FmiType::*;
        match self {
            Float32 | Float64 => VarType::F64,
            Int8 | UInt8 | Int16 | UInt16 | Int32 | UInt32 | Int64 | UInt64 | Enumeration => VarType::I64,
            Boolean => VarType::Bool,
            String => VarType::Str,
            Binary => VarType::Bytes,
        }
    }
    /// The element name in an FMI 3.0 `modelDescription.xml`.
    pub fn name(self) -> &'static str {
        use FmiType::*;
        match self {
            Float32 => "Float32",
            Float64 => "Float64",
            Int8 => "Int8",
            UInt8 => "UInt8",
            Int16 => "Int16",
            UInt16 => "UInt16",
            Int32 => "Int32",
            UInt32 => "UInt32",
            Int64 => "Int64",
            UInt64 => "UInt64",
            Boolean => "Boolean",
            String => "String",
            Binary => "Binary",
            Enumeration => "Enumeration",
        }
    }
    /// The smallest and largest value of an integer type (for range checks on set).
    pub fn int_range(self) -> Option<(i128, i128)> {
        use FmiType::*;
        Some(match self {
            Int8 => (i8::MIN as i128, i8::MAX as i128),
            UInt8 => (0, u8::MAX as i128),
            Int16 => (i16::MIN as i128, i16::MAX as i128),
            UInt16 => (0, u16::MAX as i128),
            Int32 | Enumeration => (i32::MIN as i128, i32::MAX as i128),
            UInt32 => (0, u32::MAX as i128),
            Int64 => (i64::MIN as i128, i64::MAX as i128),
            UInt64 => (0, u64::MAX as i128),
            _ => return None,
        })
    }
}

/// One variable of the FMU.
#[derive(Clone, Debug, PartialEq)]
pub struct FmuVariable {
    pub name: String,
    /// The FMU's own value reference (FMI 2.0: unique per base type only).
    pub vr: u32,
    pub ty: FmiType,
    pub causality: Causality,
    pub variability: Variability,
    pub initial: Option<Initial>,
    /// Start value in mimic's lane form (arrays flattened).
    pub start: Option<Value>,
    /// The start value as written, for integers that do not fit the lane (UInt64 > i64::MAX).
    pub start_text: Option<String>,
    pub unit: Option<String>,
    pub description: Option<String>,
    /// Array dimensions (FMI 3.0); empty for a scalar.
    pub dims: Vec<usize>,
    pub min: Option<f64>,
    pub max: Option<f64>,
    /// For outputs: indices (into [`FmuModel::variables`]) of the inputs it depends on
    /// directly (`<ModelStructure>`; all inputs when the FMU gives no dependencies).
    pub depends_on: Vec<usize>,
}

impl FmuVariable {
    /// Number of scalar elements.
    pub fn len(&self) -> usize {
        self.dims.iter().product::<usize>()
    }
    /// Whether the variable has no elements (an array with a zero dimension).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// The `<CoSimulation>` element.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct CoSimulation {
    pub model_identifier: String,
    pub can_handle_variable_step_size: bool,
    pub can_get_and_set_state: bool,
    pub can_serialize_state: bool,
    /// FMI 3.0 `canReturnEarlyAfterIntermediateUpdate`.
    pub can_return_early: bool,
    pub needs_execution_tool: bool,
    pub can_be_instantiated_only_once_per_process: bool,
    /// FMI 3.0 `hasEventMode` (mimic does not use event mode; it instantiates with
    /// `eventModeUsed = false`, which the standard allows for every FMU).
    pub has_event_mode: bool,
}

/// `<DefaultExperiment>`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DefaultExperiment {
    pub start: Option<f64>,
    pub stop: Option<f64>,
    pub tolerance: Option<f64>,
    pub step: Option<f64>,
}

/// A parsed `modelDescription.xml`.
#[derive(Clone, Debug, PartialEq)]
pub struct FmuModel {
    pub version: FmiVersion,
    pub model_name: String,
    pub description: String,
    /// FMI 3.0 `instantiationToken`, FMI 2.0 `guid`.
    pub token: String,
    pub generation_tool: Option<String>,
    pub cosim: CoSimulation,
    pub default_experiment: DefaultExperiment,
    /// Every variable mimic exposes, in file order (the independent variable is left out).
    pub variables: Vec<FmuVariable>,
}

impl FmuModel {
    /// Reads and parses `modelDescription.xml` of an extracted archive.
    pub fn read(fmu: &Extracted) -> Result<FmuModel, FmiError> {
        const FILE: &str = "modelDescription.xml";
        let text = fmu.read_text(FILE)?;
        let doc = roxmltree::Document::parse(&text).map_err(|source| FmiError::Xml {
            archive: fmu.archive.clone(),
            file: FILE.into(),
            source,
        })?;
        let root = doc.root_element();
        let ctx = Ctx { archive: &fmu.archive };
        if root.tag_name().name() != "fmiModelDescription" {
            return Err(ctx.err(format!("the root element is <{}>, not <fmiModelDescription>", root.tag_name().name())));
        }
        let version = root.attribute("fmiVersion").unwrap_or("");
        if version.starts_with("3.") {
            fmi3::parse(&ctx, root)
        } else if version.starts_with("2.") {
            fmi2::parse(&ctx, root)
        } else {
            Err(ctx.err(format!("fmiVersion \"{version}\" is not supported (mimic reads FMI 2.0 and 3.0)")))
        }
    }

    /// The variable called `name`.
    pub fn by_name(&self, name: &str) -> Option<&FmuVariable> {
        self.variables.iter().find(|v| v.name == name)
    }
}

/// Where a message comes from.
pub(crate) struct Ctx<'a> {
    pub archive: &'a std::path::Path,
}

impl Ctx<'_> {
    pub fn err(&self, message: impl Into<String>) -> FmiError {
        FmiError::invalid(self.archive, "modelDescription.xml", message)
    }
}

pub(crate) fn flag(node: roxmltree::Node, name: &str) -> bool {
    node.attribute(name) == Some("true")
}

pub(crate) fn parse_f64_attr(ctx: &Ctx, node: roxmltree::Node, name: &str) -> Result<Option<f64>, FmiError> {
    match node.attribute(name) {
        None => Ok(None),
        Some(s) => {
            s.trim().parse::<f64>().map(Some).map_err(|_| ctx.err(format!("<{}> {name}=\"{s}\" is not a number", node.tag_name().name())))
        }
    }
}

pub(crate) fn causality(ctx: &Ctx, name: &str, text: Option<&str>) -> Result<Option<Causality>, FmiError> {
    Ok(Some(match text.unwrap_or("local") {
        "parameter" => Causality::Parameter,
        "calculatedParameter" => Causality::CalculatedParameter,
        "structuralParameter" => Causality::StructuralParameter,
        "input" => Causality::Input,
        "output" => Causality::Output,
        "local" => Causality::Local,
        "independent" => return Ok(None),
        other => return Err(ctx.err(format!("variable '{name}': unknown causality \"{other}\""))),
    }))
}

pub(crate) fn variability(ctx: &Ctx, name: &str, text: Option<&str>, ty: FmiType) -> Result<Variability, FmiError> {
    Ok(match text {
        None if matches!(ty, FmiType::Float32 | FmiType::Float64) => Variability::Continuous,
        None => Variability::Discrete,
        Some("constant") => Variability::Constant,
        Some("fixed") => Variability::Fixed,
        Some("tunable") => Variability::Tunable,
        Some("discrete") => Variability::Discrete,
        Some("continuous") => Variability::Continuous,
        Some(other) => return Err(ctx.err(format!("variable '{name}': unknown variability \"{other}\""))),
    })
}

pub(crate) fn initial(ctx: &Ctx, name: &str, text: Option<&str>) -> Result<Option<Initial>, FmiError> {
    Ok(match text {
        None => None,
        Some("exact") => Some(Initial::Exact),
        Some("approx") => Some(Initial::Approx),
        Some("calculated") => Some(Initial::Calculated),
        Some(other) => return Err(ctx.err(format!("variable '{name}': unknown initial \"{other}\""))),
    })
}

/// Parses the whitespace-separated start values of a numeric or boolean variable.
pub(crate) fn parse_start(ctx: &Ctx, name: &str, ty: FmiType, text: &str) -> Result<Value, FmiError> {
    let bad = |item: &str| ctx.err(format!("variable '{name}': start value \"{item}\" is not a valid {}", ty.name()));
    let items: Vec<&str> = text.split_whitespace().collect();
    Ok(match ty.lane() {
        VarType::F64 => Value::F64(items.iter().map(|s| s.parse::<f64>().map_err(|_| bad(s))).collect::<Result<_, _>>()?),
        VarType::I64 => Value::I64(
            items
                .iter()
                .map(|s| {
                    let wide: i128 = s.parse().map_err(|_| bad(s))?;
                    let (lo, hi) = ty.int_range().expect("integer type");
                    if wide < lo || wide > hi {
                        return Err(ctx.err(format!("variable '{name}': start value {s} is outside the range of {}", ty.name())));
                    }
                    i64::try_from(wide).map_err(|_| {
                        ctx.err(format!(
                            "variable '{name}': start value {s} does not fit mimic's integer lane (i64); UInt64 values above {} are not supported",
                            i64::MAX
                        ))
                    })
                })
                .collect::<Result<_, _>>()?,
        ),
        VarType::Bool => Value::Bool(
            items
                .iter()
                .map(|s| match *s {
                    "true" | "1" => Ok(true),
                    "false" | "0" => Ok(false),
                    _ => Err(bad(s)),
                })
                .collect::<Result<_, _>>()?,
        ),
        VarType::Str => Value::Str(vec![text.to_string()]),
        VarType::Bytes => Value::Bytes(items.iter().map(|s| parse_hex(s).ok_or_else(|| bad(s))).collect::<Result<_, _>>()?),
    })
}

/// Hex text (`"0a0b"`, FMI 3.0 Binary start values) to bytes.
pub fn parse_hex(s: &str) -> Option<Vec<u8>> {
    let s = s.strip_prefix("0x").unwrap_or(s);
    if !s.len().is_multiple_of(2) {
        return None;
    }
    (0..s.len()).step_by(2).map(|i| u8::from_str_radix(&s[i..i + 2], 16).ok()).collect()
}

/// Input indices for an output's `dependencies` attribute: `deps` are indices of
/// variables in the model (already translated from the FMU's numbering); `None` means the
/// FMU did not say, and the output depends on every input.
pub(crate) fn resolve_dependencies(variables: &mut [FmuVariable], deps: Vec<(usize, Option<Vec<usize>>)>) {
    let inputs: Vec<usize> = variables.iter().enumerate().filter(|(_, v)| v.causality == Causality::Input).map(|(i, _)| i).collect();
    for (out, listed) in deps {
        let on = match listed {
            None => inputs.clone(),
            Some(list) => list.into_iter().filter(|i| inputs.contains(i)).collect(),
        };
        variables[out].depends_on = on;
    }
}
