//! `<contact>`: `<exclude body1 body2>` and `<pair geom1 geom2>`, by name.

use crate::collision_pairs::ContactRules;
use crate::error::{KinError, Result};
use crate::model::Model;
use crate::xml::Element;

fn named<'a>(el: &'a Element, attribute: &'static str) -> Result<&'a str> {
    el.attr(attribute).ok_or_else(|| KinError::MissingAttribute { at: el.at(), element: el.tag.clone(), attribute })
}

pub(crate) fn contact_rules(root: &Element, model: &Model) -> Result<ContactRules> {
    let mut rules = ContactRules { exclude: Vec::new(), pairs: Vec::new() };
    for section in root.children.iter().filter(|c| c.tag == "contact") {
        for el in &section.children {
            match el.tag.as_str() {
                "exclude" => rules.exclude.push((model.body_id(named(el, "body1")?)?, model.body_id(named(el, "body2")?)?)),
                "pair" => rules.pairs.push((model.geom_id(named(el, "geom1")?)?, model.geom_id(named(el, "geom2")?)?)),
                _ => {}
            }
        }
    }
    Ok(rules)
}
