//! Zenoh key expressions of a remote unit (see `fmu-spec/wire.md`, "Transport").
//!
//! An unclaimed server of unit `u` of system `s` answers only `Hello`, on keys of its own:
//! `mimic/s/u/free/<server>/rpc` (liveliness token `mimic/s/u/free/<server>/alive`). The `Hello` names the master's run `r`; from then
//! on the server serves that run alone on `mimic/s/u/run/r/rpc` (token
//! `mimic/s/u/run/r/alive`) and watches the master's token `mimic/s/master/r`: two masters
//! of one system file never reach each other's units, and a server whose master is gone
//! exits.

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
    /// The queryable that takes requests: `mimic/<system>/<unit>/rpc` names the unit (in
    /// messages); [`UnitKeys::free`] and [`UnitKeys::for_run`] give the keys servers use.
    pub rpc: String,
    /// `mimic/<system>/<unit>/alive`: the liveliness token.
    pub alive: String,
    /// The system name.
    pub system: String,
    /// The unit's instance name.
    pub unit: String,
    /// The run these keys belong to; `None` for an unclaimed server's keys.
    pub run: Option<String>,
}

impl UnitKeys {
    /// The keys of unit `unit` in system `system`; both names must be single chunks.
    pub fn new(system: &str, unit: &str) -> Result<Self, KeyError> {
        check("system", system)?;
        check("unit", unit)?;
        Ok(UnitKeys {
            rpc: format!("mimic/{system}/{unit}/rpc"),
            alive: format!("mimic/{system}/{unit}/alive"),
            system: system.into(),
            unit: unit.into(),
            run: None,
        })
    }

    /// The keys of one unclaimed server `server` (a random id it draws) of the same unit:
    /// `mimic/<system>/<unit>/free/<server>/rpc` and `.../alive`. Each waiting server has
    /// its own, so a master greets exactly one.
    pub fn free(&self, server: &str) -> Result<Self, KeyError> {
        check("server", server)?;
        let (system, unit) = (&self.system, &self.unit);
        Ok(UnitKeys {
            rpc: format!("mimic/{system}/{unit}/free/{server}/rpc"),
            alive: format!("mimic/{system}/{unit}/free/{server}/alive"),
            system: system.clone(),
            unit: unit.clone(),
            run: None,
        })
    }

    /// The key expression matching the liveliness tokens of every unclaimed server of
    /// this unit: `mimic/<system>/<unit>/free/*/alive`.
    pub fn free_pattern(&self) -> String {
        format!("mimic/{}/{}/free/*/alive", self.system, self.unit)
    }

    /// The server id in a free server's token key (the chunk after `free/`).
    pub fn server_of(&self, token_key: &str) -> Option<String> {
        let prefix = format!("mimic/{}/{}/free/", self.system, self.unit);
        token_key.strip_prefix(&prefix)?.strip_suffix("/alive").filter(|id| !id.contains('/')).map(String::from)
    }

    /// The keys of the same unit serving run `run` only.
    pub fn for_run(&self, run: &str) -> Result<Self, KeyError> {
        check("run", run)?;
        let (system, unit) = (&self.system, &self.unit);
        Ok(UnitKeys {
            rpc: format!("mimic/{system}/{unit}/run/{run}/rpc"),
            alive: format!("mimic/{system}/{unit}/run/{run}/alive"),
            system: system.clone(),
            unit: unit.clone(),
            run: Some(run.into()),
        })
    }

    /// `mimic/<system>/master/<run>`: the liveliness token of run `run`'s master, which a
    /// claimed server watches.
    pub fn master(&self, run: &str) -> String {
        format!("mimic/{}/master/{run}", self.system)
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
        let r = k.for_run("00ff").unwrap();
        assert_eq!(r.rpc, "mimic/arm-demo/plant_1/run/00ff/rpc");
        assert_eq!(r.alive, "mimic/arm-demo/plant_1/run/00ff/alive");
        assert_eq!(k.master("00ff"), "mimic/arm-demo/master/00ff");
        assert!(k.for_run("a/b").is_err());
        let f = k.free("abc").unwrap();
        assert_eq!(f.rpc, "mimic/arm-demo/plant_1/free/abc/rpc");
        assert_eq!(k.free_pattern(), "mimic/arm-demo/plant_1/free/*/alive");
        assert_eq!(k.server_of(&f.alive).as_deref(), Some("abc"));
        assert_eq!(k.server_of("mimic/arm-demo/plant_1/free/a/b/alive"), None);
        assert_eq!(UnitKeys::new("", "u"), Err(KeyError::Empty { what: "system" }));
        assert_eq!(UnitKeys::new("s", "a/b"), Err(KeyError::Forbidden { what: "unit", name: "a/b".into(), ch: '/' }));
        assert!(UnitKeys::new("s", "x*").is_err());
        assert!(UnitKeys::new("s", "x y").is_err());
    }
}
