//! Contracts of the variable store that every store-backed unit inherits, and of
//! `Master::step` at the stop time.

use mimic_cosim::store::{Phase, VarStore};
use mimic_cosim::{DescriptionBuilder, Registry, RunError, UnitError, ValueRef, VarSpec, VarType, system};
use std::path::Path;

fn store() -> VarStore {
    let mut b = DescriptionBuilder::new("double", "test double");
    b.var(VarSpec::input("u", VarType::F64).start_f64(0.0));
    b.var(VarSpec::input("w", VarType::F64).dims(&[2]).start_f64(0.0));
    b.var(VarSpec::output("y", VarType::F64));
    VarStore::new(&b.build())
}

#[test]
fn an_unknown_value_reference_is_named_before_the_length_is_checked() {
    let mut s = store();
    s.phase = Phase::Stepping;
    let e = s.set_f64(&[ValueRef(0), ValueRef(99)], &[1.0, 2.0]).unwrap_err();
    assert!(matches!(e, UnitError::UnknownValueReference { vr: ValueRef(99), .. }), "{e:?}");
    let mut u = [0.0];
    s.get_f64(&[ValueRef(0)], &mut u).unwrap();
    assert_eq!(u[0], 0.0, "nothing was written before the refusal");
    let e = s.set_f64(&[ValueRef(1)], &[1.0]).unwrap_err();
    assert!(matches!(e, UnitError::WrongLength { expected: 2, got: 1, .. }), "{e:?}");
    let e = s.set_i64(&[ValueRef(0)], &[1]).unwrap_err();
    assert!(matches!(e, UnitError::UnknownValueReference { ty: VarType::I64, .. }), "a vr of another type: {e:?}");
}

#[test]
fn step_at_the_stop_time_is_refused_without_calling_a_unit() {
    let text = "[system]\nname = \"s\"\nstop = 0.002\nstep = 0.001\n[[units]]\nname = \"a\"\nkind = \"signal\"\n";
    let mut m = system::load_str(text, Path::new("s.toml"), &Registry::with_reference_units()).unwrap();
    let dir = tempfile::tempdir().unwrap();
    m.begin(dir.path()).unwrap();
    m.step().unwrap();
    m.step().unwrap();
    assert!(matches!(m.step(), Err(RunError::AtStop { .. })));
    assert_eq!(m.time(), m.stop_time());
    m.finish().unwrap();
}
