//! `<default>` classes: per element tag, the attribute values a class supplies.
//!
//! A nested `<default class="c">` starts from a copy of its parent class and overrides it.
//! Every top-level `<default>` (the main file's and included files') adds to class `main`.
//! An element uses its own `class`, else the `childclass` of the nearest enclosing body that
//! sets one, else `main`.

use std::collections::HashMap;

use crate::error::{KinError, Result};
use crate::xml::Element;

/// One class: tag -> attributes.
#[derive(Debug, Clone, Default)]
pub(crate) struct ClassDefaults {
    by_tag: HashMap<String, Vec<(String, String)>>,
}

impl ClassDefaults {
    /// The value this class sets for `attr` on elements of kind `tag`.
    pub fn get(&self, tag: &str, attr: &str) -> Option<&str> {
        let tag = if tag == "freejoint" { "joint" } else { tag };
        self.by_tag.get(tag)?.iter().find(|(k, _)| k == attr).map(|(_, v)| v.as_str())
    }

    fn merge(&mut self, el: &Element) {
        let entry = self.by_tag.entry(el.tag.clone()).or_default();
        for (k, v) in &el.attrs {
            if k == "class" {
                continue;
            }
            match entry.iter_mut().find(|(ek, _)| ek == k) {
                Some(slot) => slot.1 = v.clone(),
                None => entry.push((k.clone(), v.clone())),
            }
        }
    }
}

/// All classes of a model by name (`main` always present).
#[derive(Debug, Clone)]
pub(crate) struct Defaults {
    classes: HashMap<String, ClassDefaults>,
}

impl Defaults {
    /// Collects the classes from the `<default>` children of the `<mujoco>` root.
    pub fn from_root(root: &Element) -> Result<Defaults> {
        let mut d = Defaults { classes: HashMap::from([("main".to_string(), ClassDefaults::default())]) };
        for top in root.children.iter().filter(|c| c.tag == "default") {
            d.add("main", top)?;
        }
        Ok(d)
    }

    fn add(&mut self, name: &str, el: &Element) -> Result<()> {
        let mut class = self.classes.get(name).cloned().unwrap_or_default();
        for child in el.children.iter().filter(|c| c.tag != "default") {
            class.merge(child);
        }
        self.classes.insert(name.to_string(), class);
        for sub in el.children.iter().filter(|c| c.tag == "default") {
            let Some(sub_name) = sub.attr("class") else {
                return Err(KinError::MissingAttribute { at: sub.at(), element: "default".into(), attribute: "class" });
            };
            let parent = self.classes[name].clone();
            self.classes.entry(sub_name.to_string()).or_insert(parent);
            self.add(sub_name, sub)?;
        }
        Ok(())
    }

    /// The class an element uses, given the innermost enclosing `childclass`.
    pub fn class_for<'a>(&'a self, el: &Element, childclass: Option<&str>) -> Result<&'a ClassDefaults> {
        let name = el.attr("class").or(childclass).unwrap_or("main");
        self.classes.get(name).ok_or_else(|| KinError::UnknownClass { at: el.at(), element: el.tag.clone(), class: name.to_string() })
    }
}
