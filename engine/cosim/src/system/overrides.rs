//! Overrides of a system file's settings, as the command line's `--set KEY=VALUE` and
//! Python's `System.load(path, set={...})` give them.
//!
//! `system.KEY` sets a key of `[system]`; `UNIT.KEY` sets parameter `KEY` of the unit named
//! `UNIT` (inside its `parameters` table, or a top-level key of its section such as `step`
//! when that key is already there). The document is changed before it is validated, so a
//! wrong value is reported exactly as if the file said it.

/// Why an override cannot be applied.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum OverrideError {
    /// The key (given in full) is not `SECTION.KEY` with both parts non-empty.
    #[error("'{0}': expected SECTION.KEY (e.g. system.stop or arm.substeps)")]
    Syntax(String),
    /// The section is neither `system` nor the name of a unit of the file.
    #[error("'{key}': no unit named '{unit}' in the system; units: {known}")]
    NoSuchUnit {
        /// The key as given.
        key: String,
        /// The unit name it starts with.
        unit: String,
        /// The units of the file, comma-separated.
        known: String,
    },
}

/// Sets `key` (`system.KEY` or `UNIT.KEY`) to `value` in a parsed system file.
pub fn apply(doc: &mut toml::Table, key: &str, value: toml::Value) -> Result<(), OverrideError> {
    let (section, field) = key.trim().split_once('.').ok_or_else(|| OverrideError::Syntax(key.into()))?;
    if section.is_empty() || field.is_empty() {
        return Err(OverrideError::Syntax(key.into()));
    }
    if section == "system" {
        let sys = doc.entry("system").or_insert_with(|| toml::Value::Table(Default::default()));
        if let toml::Value::Table(t) = sys {
            t.insert(field.into(), value);
        }
        return Ok(());
    }
    let names = |doc: &toml::Table| -> String {
        let units = doc.get("units").and_then(|u| u.as_array());
        let names: Vec<&str> = units.into_iter().flatten().filter_map(|u| u.get("name").and_then(|n| n.as_str())).collect();
        names.join(", ")
    };
    let known = names(doc);
    let units = doc.get_mut("units").and_then(|u| u.as_array_mut());
    let unit = units
        .into_iter()
        .flatten()
        .filter_map(|u| u.as_table_mut())
        .find(|u| u.get("name").and_then(|n| n.as_str()) == Some(section))
        .ok_or_else(|| OverrideError::NoSuchUnit { key: key.into(), unit: section.into(), known })?;
    if unit.contains_key(field) && field != "parameters" {
        unit.insert(field.into(), value);
    } else {
        let params = unit.entry("parameters").or_insert_with(|| toml::Value::Table(Default::default()));
        if let toml::Value::Table(t) = params {
            t.insert(field.into(), value);
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn doc() -> toml::Table {
        toml::from_str(
            "[system]\nstop = 1.0\nstep = 0.1\n[[units]]\nname = \"a\"\nkind = \"signal\"\nstep = 0.1\nparameters = { shape = \"sine\" }\n",
        )
        .unwrap()
    }

    #[test]
    fn sets_system_unit_parameters_and_top_level_keys() {
        let mut d = doc();
        apply(&mut d, "system.stop", toml::Value::Float(2.5)).unwrap();
        apply(&mut d, "a.amplitude", toml::Value::Integer(3)).unwrap();
        apply(&mut d, "a.shape", toml::Value::String("step".into())).unwrap();
        apply(&mut d, "a.step", toml::Value::Float(0.05)).unwrap();
        assert_eq!(d["system"]["stop"].as_float(), Some(2.5));
        let u = &d["units"].as_array().unwrap()[0];
        assert_eq!(u["parameters"]["amplitude"].as_integer(), Some(3));
        assert_eq!(u["parameters"]["shape"].as_str(), Some("step"));
        assert_eq!(u["step"].as_float(), Some(0.05));
    }

    #[test]
    fn names_the_culprit() {
        let mut d = doc();
        let e = apply(&mut d, "nobody.x", toml::Value::Integer(1)).unwrap_err();
        assert_eq!(e.to_string(), "'nobody.x': no unit named 'nobody' in the system; units: a");
        assert!(matches!(apply(&mut d, "stop", toml::Value::Integer(1)), Err(OverrideError::Syntax(_))));
        assert!(matches!(apply(&mut d, ".x", toml::Value::Integer(1)), Err(OverrideError::Syntax(_))));
    }
}
