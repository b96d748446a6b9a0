//! Fig. 3.2 / Table 3.2: WDLS vs LQR-IK vs ILQR on the shifted trajectory through the
//! singularity: LQR and ILQR leave the singular region faster than WDLS; offsets, peak
//! velocities and compute time per method.
mod common;
use mimic_control_studies::singularity::{Config, Method, run};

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
    assert!(lqr.singular_steps > 0 && ilqr.singular_steps > 0, "the runs pass the singular region");
    assert!(lqr.leave_step < wdls.leave_step, "LQR leaves before WDLS");
    assert!(ilqr.leave_step < wdls.leave_step, "ILQR leaves before WDLS");
    assert!(lqr.final_offset < 1e-3 && ilqr.final_offset < 1e-3, "both track again");
    assert!(wdls.final_offset > 10.0 * lqr.final_offset, "WDLS keeps an offset");
    assert!(lqr.peak_speed < 5.0 && ilqr.peak_speed < 5.0, "bounded joint speeds");
    println!(
        "compute time ILQR / LQR = {:.1} (thesis ~50), LQR / WDLS = {:.1} (thesis ~2)",
        ilqr.mean_compute_us / lqr.mean_compute_us,
        lqr.mean_compute_us / wdls.mean_compute_us
    );
}

#[test]
fn ilqr_without_shift_tracks_exactly() {
    let cfg = Config { shift: [0.0, 0.0], steps: 60, ..Config::default() };
    let tr = run(Method::Ilqr, &cfg, common::model("planar3.xml")).unwrap();
    let sm = tr.summary(0, 0.05);
    println!("ILQR, unshifted reference: mean offset {:.2e} m", sm.mean_offset);
    assert!(sm.mean_offset < 1e-9);
}

#[test]
fn bad_method_name_is_an_error() {
    assert!(Method::parse("pinv").is_err());
    assert_eq!(Method::parse("ilqr").unwrap(), Method::Ilqr);
}
