//! Fig. 3.2 / Table 3.2: WDLS vs LQR-IK vs ILQR on the shifted trajectory through the
//! singularity: LQR and ILQR leave the singular region faster than WDLS; offsets, peak
//! velocities and compute time per method.
mod common;
use mimic_control::studies::singularity::{Config, Method, run};

#[test]
fn lqr_and_ilqr_leave_the_singular_region_faster_than_wdls() {
    let cfg = Config::default();
    let mut s = Vec::new();
    for m in [Method::Wdls, Method::Lqr, Method::Ilqr] {
        let tr = run(m, &cfg, common::model("planar3.xml")).unwrap();
        let sm = tr.summary(cfg.horizon, 0.05);
        println!(
            "{:6}: in the singular region {:3} steps (left at step {:3}), peak joint speed {:7.3} rad/s, peak EE speed {:.3} m/s, mean offset {:.4} m, final offset {:.2e} m, {:8.2} us/step",
            m.name(),
            sm.singular_steps,
            sm.leave_step,
            sm.peak_speed,
            sm.peak_ee_speed,
            sm.mean_offset,
            sm.final_offset,
            sm.mean_compute_us
        );
        s.push(sm);
    }
    let (wdls, lqr, ilqr) = (s[0], s[1], s[2]);
    assert!(
        lqr.singular_steps > 0 && ilqr.singular_steps > 0,
        "the runs pass the singular region"
    );
    assert!(lqr.leave_step < wdls.leave_step, "LQR leaves before WDLS");
    assert!(ilqr.leave_step < wdls.leave_step, "ILQR leaves before WDLS");
    assert!(
        lqr.final_offset < 1e-3 && ilqr.final_offset < 1e-3,
        "both track again"
    );
    assert!(
        wdls.final_offset > 10.0 * lqr.final_offset,
        "WDLS keeps an offset"
    );
    assert!(
        lqr.peak_speed < 5.0 && ilqr.peak_speed < 5.0,
        "bounded joint speeds"
    );
    println!(
        "compute time ILQR / LQR = {:.1} (thesis ~50), LQR / WDLS = {:.1} (thesis ~2)",
        ilqr.mean_compute_us / lqr.mean_compute_us,
        lqr.mean_compute_us / wdls.mean_compute_us
    );
}

#[test]
fn ilqr_without_shift_tracks_exactly() {
    let cfg = Config {
        shift: [0.0, 0.0],
        steps: 60,
        ..Config::default()
    };
    let tr = run(Method::Ilqr, &cfg, common::model("planar3.xml")).unwrap();
    let sm = tr.summary(0, 0.05);
    println!(
        "ILQR, unshifted reference: mean offset {:.2e} m",
        sm.mean_offset
    );
    assert!(sm.mean_offset < 1e-9);
}

#[test]
fn bad_method_name_is_an_error() {
    assert!(Method::parse("pinv").is_err());
    assert_eq!(Method::parse("ilqr").unwrap(), Method::Ilqr);
}

#[test]
fn ilqr_rejects_bad_input() {
    use mimic_control::ControlError;
    use mimic_control::ilqr::{Ilqr, IlqrParams};
    use mimic_control::lqr_ik::LqrIkParams;
    use mimic_control::task_map::PlanarPose;
    let zero_h = IlqrParams {
        lqr: LqrIkParams {
            horizon: 0,
            ..LqrIkParams::default()
        },
        ..IlqrParams::default()
    };
    assert!(matches!(
        Ilqr::new(3, 3, zero_h),
        Err(ControlError::Parameter(_))
    ));
    let mut task = PlanarPose::new(common::model("planar3.xml"), "p3_ee").unwrap();
    let mut c = Ilqr::new(3, 3, IlqrParams::default()).unwrap();
    let mut dq = [0.0; 3];
    let (pr, dr) = (vec![0.5; 33], vec![0.0; 30]);
    assert!(matches!(
        c.control(&mut task, &[0.1, f64::NAN, 0.0], &pr, &dr, &mut dq),
        Err(ControlError::NonFinite(_))
    ));
    assert!(matches!(
        c.control(&mut task, &[0.1, 0.2, 0.0], &pr[..30], &dr, &mut dq),
        Err(ControlError::Dimension { .. })
    ));
    let mut wrong = Ilqr::new(2, 3, IlqrParams::default()).unwrap();
    assert!(matches!(
        wrong.control(&mut task, &[0.1, 0.2, 0.0], &pr[..22], &dr, &mut dq),
        Err(ControlError::Dimension { .. })
    ));
    // an unreachable reference (3 m away): saturating, finite steps, no error
    let far = vec![3.0; 33];
    let r = c
        .control(&mut task, &[0.1, 0.2, 0.0], &far, &dr, &mut dq)
        .unwrap();
    assert!(dq.iter().all(|x| x.is_finite()) && r.cost.is_finite());
    assert!(PlanarPose::new(common::model("planar3.xml"), "nope").is_err());
}
