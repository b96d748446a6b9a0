//! The seam between engine and experiments, checked: `engine/units` registers exactly the
//! generic kinds, every experiment kind is tagged with its experiment, and no kind is on
//! both sides. A kind moved into `engine/units` that belongs to one scene fails here.

use mimic_cosim::{Origin, Registry};

/// The generic algorithm units of `engine/units` (each usable in more than one scene).
const GENERIC: [&str; 8] = [
    "lte_planner",
    "ik_controller",
    "pl_field_controller",
    "reactive_avoider",
    "rrt_planner",
    "pool_table",
    "pool_referee",
    "pool_strategist",
];

fn names(r: &Registry) -> Vec<String> {
    let mut v: Vec<String> = r.kinds().map(|k| k.name.clone()).collect();
    v.sort();
    v
}

#[test]
fn engine_units_register_only_generic_kinds() {
    let mut r = Registry::empty();
    mimic_units::register(&mut r);
    let mut expected: Vec<String> = GENERIC.iter().map(|s| s.to_string()).collect();
    expected.sort();
    assert_eq!(names(&r), expected, "engine/units must hold the generic kinds and nothing else");
    assert!(r.kinds().all(|k| k.origin == Origin::Engine));
}

#[test]
fn experiment_kinds_are_tagged_and_apart_from_the_engine() {
    let mut engine = Registry::with_reference_units();
    mimic_units::register(&mut engine);
    let mut exp = Registry::empty();
    mimic_experiments::register(&mut exp);
    for k in exp.kinds() {
        assert!(matches!(k.origin, Origin::Experiment(_)), "kind '{}' is registered by an experiment without its tag", k.name);
        assert!(engine.get(&k.name).is_none(), "kind '{}' is both generic and an experiment's", k.name);
    }
}
