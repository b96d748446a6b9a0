//! Zenoh key expressions of a remote unit (planned transport; see `fmu-spec/wire.md`).
//!
//! Unit `u` of system `s` answers queries on `mimic/s/u/rpc` and declares a liveliness
//! token on `mimic/s/u/alive`.

/// Why a system or unit name cannot be a key-expression chunk.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum KeyError {
    #[error("{what} name is empty")]
    Empty { what: &'static str },
    #[error("{what} name '{name}' contains '{ch}', which a key-expression chunk cannot hold (forbidden: / * $ ? # and whitespace)")]
    Forbidden { what: &'static str, name: String, ch: char },
}

/// The key expressions of one unit.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct UnitKeys {
    /// `mimic/<system>/<unit>/rpc`: the queryable that takes requests.
    pub rpc: String,
    /// `mimic/<system>/<unit>/alive`: the liveliness token.
    pub alive: String,
}

impl UnitKeys {
    /// The keys of unit `unit` in system `system`; both names must be single chunks.
    pub fn new(system: &str, unit: &str) -> Result<Self, KeyError> {
        check("system", system)?;
        check("unit", unit)?;
        Ok(UnitKeys { rpc: format!("mimic/{system}/{unit}/rpc"), alive: format!("mimic/{system}/{unit}/alive") })
    }
}

fn check(what: &'static str, name: &str) -> Result<(), KeyError> {
    if name.is_empty() {
        return Err(KeyError::Empty { what });
    }
    match name.chars().find(|&c| matches!(c, '/' | '*' | '$' | '?' | '#') || c.is_whitespace()) {
        Some(ch) => Err(KeyError::Forbidden { what, name: name.to_string(), ch }),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_and_bad_names() {
        let k = UnitKeys::new("arm-demo", "plant_1").unwrap();
        assert_eq!(k.rpc, "mimic/arm-demo/plant_1/rpc");
        assert_eq!(k.alive, "mimic/arm-demo/plant_1/alive");
        assert_eq!(UnitKeys::new("", "u"), Err(KeyError::Empty { what: "system" }));
        assert_eq!(UnitKeys::new("s", "a/b"), Err(KeyError::Forbidden { what: "unit", name: "a/b".into(), ch: '/' }));
        assert!(UnitKeys::new("s", "x*").is_err());
        assert!(UnitKeys::new("s", "x y").is_err());
    }
}
