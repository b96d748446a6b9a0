//! Variable references in system files: `unit.var`, `unit.var[i]`, `unit.*`.
//!
//! Parsing only splits the text; [`crate::system`] resolves the parts against the units'
//! descriptions. Unit names cannot contain `.`, so the first `.` ends the unit name and a
//! variable name may contain dots (`arm.joint.q`).

/// A parsed reference, before it is resolved against the units.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct VarRef<'a> {
    /// The unit name, before the first `.`.
    pub unit: &'a str,
    /// `None` for the wildcard `unit.*`.
    pub variable: Option<&'a str>,
    /// Element index for `unit.var[i]`.
    pub index: Option<usize>,
}

/// Splits at the first `.`: unit names cannot contain dots, variable names may.
pub fn parse(text: &str) -> Result<VarRef<'_>, &'static str> {
    let (unit, rest) = text.split_once('.').ok_or("expected 'unit.variable'")?;
    if unit.is_empty() {
        return Err("the unit name before '.' is empty");
    }
    if rest == "*" {
        return Ok(VarRef { unit, variable: None, index: None });
    }
    if rest.is_empty() {
        return Err("the variable name after '.' is empty");
    }
    if let Some(open) = rest.rfind('[') {
        let close = rest.strip_suffix(']').ok_or("an index must end with ']'")?;
        let index: usize = close[open + 1..].parse().map_err(|_| "the index in [..] must be a non-negative integer")?;
        let variable = &rest[..open];
        if variable.is_empty() {
            return Err("the variable name before '[' is empty");
        }
        return Ok(VarRef { unit, variable: Some(variable), index: Some(index) });
    }
    Ok(VarRef { unit, variable: Some(rest), index: None })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn forms() {
        assert_eq!(parse("a.x").unwrap(), VarRef { unit: "a", variable: Some("x"), index: None });
        assert_eq!(parse("a.q[2]").unwrap(), VarRef { unit: "a", variable: Some("q"), index: Some(2) });
        assert_eq!(parse("a.*").unwrap(), VarRef { unit: "a", variable: None, index: None });
        assert_eq!(parse("a.b.c").unwrap().variable, Some("b.c"));
        assert!(parse("ax").is_err());
        assert!(parse(".x").is_err());
        assert!(parse("a.").is_err());
        assert!(parse("a.q[x]").is_err());
        assert!(parse("a.q[1").is_err());
    }
}
