//! `mimic describe KIND`: instantiate with the given parameters and print the XML; with
//! `--parameters`, the kind's parameter list (from its typed parameter struct).

use anyhow::{Result, anyhow, bail};
use mimic_cosim::{ParamValue, Params, Registry, UnitContext, params::typed, xml};
use std::collections::BTreeMap;

/// `key=value` pairs (TOML values: 3, 1.5, true, "text", [1, 2]; anything else is a
/// string) as unit parameters.
pub fn parse_params(pairs: &[String]) -> Result<BTreeMap<String, ParamValue>> {
    let mut map = BTreeMap::new();
    for pair in pairs {
        let (key, value) = pair.split_once('=').ok_or_else(|| anyhow!("--param '{pair}': expected KEY=VALUE"))?;
        let parsed: ParamValue = toml::from_str::<BTreeMap<String, ParamValue>>(&format!("v = {value}"))
            .ok()
            .and_then(|mut m| m.remove("v"))
            .unwrap_or_else(|| ParamValue::Str(value.to_string()));
        map.insert(key.trim().to_string(), parsed);
    }
    Ok(map)
}

pub fn describe(registry: &Registry, kind: &str, pairs: &[String]) -> Result<String> {
    let Some(k) = registry.get(kind) else {
        bail!("unknown unit kind '{kind}'; known kinds: {}", registry.names().join(", "));
    };
    let map = parse_params(pairs)?;
    let params = Params::new(map, ".".into());
    let ctx = UnitContext { system: "describe".into(), name: kind.into(), system_file: None };
    let hint = if k.params.is_some() { format!(" (`mimic describe {kind} --parameters` lists its parameters)") } else { String::new() };
    let unit = (k.factory)(&ctx, &params).map_err(|e| anyhow!("cannot instantiate '{kind}': {e}{hint}"))?;
    if let Some(key) = params.unread().first() {
        bail!("unknown parameter '{key}' for '{kind}'; accepted: {}", params.asked().join(", "));
    }
    Ok(xml::model_description_xml(unit.description()))
}

/// The parameter table of `kind` (Markdown: key, type, default, meaning).
pub fn parameters(registry: &Registry, kind: &str) -> Result<String> {
    let Some(k) = registry.get(kind) else {
        bail!("unknown unit kind '{kind}'; known kinds: {}", registry.names().join(", "));
    };
    let Some(docs) = k.params else {
        bail!(
            "unit kind '{kind}' does not declare its parameters; its documentation lists them (an unknown key's error names the accepted ones)"
        );
    };
    Ok(typed::table(&docs()))
}
