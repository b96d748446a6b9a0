//! ILQR (Sec. 3.4.2) rejects a zero horizon, non-finite joints and wrongly sized references,
//! and saturates on an unreachable reference with finite steps.
mod common;

#[test]
fn ilqr_rejects_bad_input() {
    use mimic_control::ControlError;
    use mimic_control::ilqr::{Ilqr, IlqrParams};
    use mimic_control::lqr_ik::LqrIkParams;
    use mimic_control::task_map::PlanarPose;
    let zero_h = IlqrParams { lqr: LqrIkParams { horizon: 0, ..LqrIkParams::default() }, ..IlqrParams::default() };
    assert!(matches!(Ilqr::new(3, 3, zero_h), Err(ControlError::Parameter(_))));
    let mut task = PlanarPose::new(common::model("planar3.xml"), "p3_ee").unwrap();
    let mut c = Ilqr::new(3, 3, IlqrParams::default()).unwrap();
    let mut dq = [0.0; 3];
    let (pr, dr) = (vec![0.5; 33], vec![0.0; 30]);
    assert!(matches!(c.control(&mut task, &[0.1, f64::NAN, 0.0], &pr, &dr, &mut dq), Err(ControlError::NonFinite(_))));
    assert!(matches!(c.control(&mut task, &[0.1, 0.2, 0.0], &pr[..30], &dr, &mut dq), Err(ControlError::Dimension { .. })));
    let mut wrong = Ilqr::new(2, 3, IlqrParams::default()).unwrap();
    assert!(matches!(wrong.control(&mut task, &[0.1, 0.2, 0.0], &pr[..22], &dr, &mut dq), Err(ControlError::Dimension { .. })));
    // an unreachable reference (3 m away): saturating, finite steps, no error
    let far = vec![3.0; 33];
    let r = c.control(&mut task, &[0.1, 0.2, 0.0], &far, &dr, &mut dq).unwrap();
    assert!(dq.iter().all(|x| x.is_finite()) && r.cost.is_finite());
    assert!(PlanarPose::new(common::model("planar3.xml"), "nope").is_err());
}
