//! The `ik_controller` unit through the unit interface: strict priorities hold through the
//! unit (feet untouched by unreachable hand targets), an arm converges to a reachable target,
//! bad input gives typed errors, and a step allocates nothing.

use mimic_cosim::{Duration, InitConfig, ParamValue, Params, Time, Unit, UnitContext, UnitError};
use std::collections::BTreeMap;
use std::path::PathBuf;

use mimic_alloc_count::allocations;

#[global_allocator]
static ALLOCATOR: mimic_alloc_count::CountingAllocator = mimic_alloc_count::CountingAllocator;

fn models() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../py-sims/models")
}

fn build(text: &str) -> Result<Box<dyn Unit>, mimic_cosim::FactoryError> {
    let map: BTreeMap<String, ParamValue> = toml::from_str(text).expect("parameters");
    let params = Params::new(map, models());
    let ctx = UnitContext { system: "t".into(), name: "ik".into(), system_file: None };
    let mut r = mimic_cosim::Registry::with_reference_units();
    mimic_units::register(&mut r);
    (r.get("ik_controller").unwrap().factory)(&ctx, &params)
}

/// The unit refuses `text`, and its error names `culprit`.
fn assert_build_error(text: &str, culprit: &str) {
    let e = build(text).err().expect("the unit must refuse these parameters");
    assert!(e.to_string().contains(culprit), "{e}");
}

fn vr(u: &dyn Unit, name: &str) -> mimic_cosim::ValueRef {
    u.description().by_name(name).unwrap_or_else(|| panic!("no variable {name}")).vr
}

fn get(u: &mut dyn Unit, name: &str, n: usize) -> Vec<f64> {
    let mut v = vec![0.0; n];
    let r = vr(u, name);
    u.get_f64(&[r], &mut v).unwrap();
    v
}

fn init(u: &mut dyn Unit) {
    u.enter_initialization(&InitConfig::at(Time(0))).unwrap();
}

/// The HRP-4 "stand" keyframe: pelvis pose and the 34 joints.
const STAND: [f64; 41] = [
    0.0, 0.0, 0.7708, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, -0.25, 0.5, -0.25, 0.0, 0.0, 0.0, -0.25, 0.5, -0.25, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.1,
    0.0, -0.3, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, -0.1, 0.0, -0.3, 0.0, 0.0, 0.0, 0.0, 0.0,
];

const HUMANOID: &str = "model = \"hrp4.xml\"\ntasks = \"hold_pose:l_sole hold_pose:r_sole | com_xy | position:l_hand position:r_hand\"\ngain = 0.5\nmax_step = 0.05\n";

fn humanoid(hands: Option<([f64; 3], [f64; 3])>) -> (Box<dyn Unit>, Vec<f64>) {
    let mut u = build(HUMANOID).expect("builds");
    let uu = u.as_mut();
    init(uu);
    let (q, bp, bq) = (vr(uu, "q"), vr(uu, "base_pos"), vr(uu, "base_quat"));
    uu.set_f64(&[q], &STAND[7..]).unwrap();
    uu.set_f64(&[bp], &STAND[0..3]).unwrap();
    uu.set_f64(&[bq], &STAND[3..7]).unwrap();
    // during initialization the command follows the measured joints
    assert_eq!(get(uu, "q_cmd", 34), STAND[7..].to_vec());
    uu.exit_initialization().unwrap();
    let (l, r) = (vr(uu, "l_hand.target_pos"), vr(uu, "r_hand.target_pos"));
    let mut errors = vec![];
    let dt = Duration(10_000_000);
    for k in 0..200 {
        if let Some((a, b)) = hands {
            uu.set_f64(&[l], &a).unwrap();
            uu.set_f64(&[r], &b).unwrap();
        }
        uu.do_step(Time(k * dt.0), dt).unwrap();
        errors.push(get(uu, "level_error", 3));
    }
    let last = errors.last().unwrap().clone();
    (u, last)
}

#[test]
fn humanoid_priorities_hold_through_the_unit() {
    // reachable hand targets: every level converges
    let (_, e) = humanoid(Some(([0.30, 0.25, 0.85], [0.30, -0.25, 0.85])));
    println!("reachable: feet {:.1e}, com {:.1e}, hands {:.1e}", e[0], e[1], e[2]);
    assert!(e[0] < 1e-9 && e[1] < 1e-6 && e[2] < 1e-4, "{e:?}");
    // unreachable hands (2 m away): the hands saturate, feet and COM stay at their targets
    // (velocity residuals of feet and COM stay at round-off; their position errors stay at the
    // second-order linearization error of a lower level that moves at max_step every step)
    let (mut u, e) = humanoid(Some(([2.0, 1.5, 2.5], [2.0, -1.5, 2.5])));
    // (max_step scales the whole step, so the residuals of every level scale with it: the
    // direction keeps the priorities, the speed of the higher levels is reduced)
    let res = get(u.as_mut(), "level_residual", 3);
    println!("unreachable: feet {:.1e}, com {:.1e}, hands {:.2}; residuals {res:?}", e[0], e[1], e[2]);
    assert!(res[0] < 2e-2 * res[2] && res[1] < 2e-2 * res[2], "higher levels disturbed: {res:?}");
    assert!(e[0] < 5e-3 && e[1] < 1e-2, "feet / COM drift: {e:?}");
    assert!(e[2] > 1.0, "the unreachable hands saturate: {e:?}");
    let q = get(u.as_mut(), "q_cmd", 34);
    assert!(q.iter().all(|x| x.is_finite()));
}

/// The arm (a position level and the COM level) steps without allocating.
#[test]
fn arm_step_allocates_nothing() {
    let mut u = build("model = \"iiwa7.xml\"\ntasks = \"position:iiwa_tcp | com_xy\"\n").expect("builds");
    let uu = u.as_mut();
    init(uu);
    uu.exit_initialization().unwrap();
    let p = vr(uu, "iiwa_tcp.target_pos");
    let dt = Duration(10_000_000);
    uu.do_step(Time(0), dt).unwrap();
    let (mut in_set, mut in_step) = (0, 0);
    for k in 1..50 {
        let b = allocations();
        uu.set_f64(&[p], &[0.5, 0.1, 0.6 + 0.002 * k as f64]).unwrap();
        in_set += allocations() - b;
        let b = allocations();
        uu.do_step(Time(k * dt.0), dt).unwrap();
        in_step += allocations() - b;
    }
    assert_eq!((in_set, in_step), (0, 0), "allocations in set_f64, do_step");
}

/// The humanoid (feet: 18 rows, COM, two hands) steps without allocating: the products
/// inside the IK are `linalg::gemm_into`, not nalgebra's `mul_to`, whose `matrixmultiply`
/// path allocates packing buffers for levels of 6 rows or more.
#[test]
fn humanoid_step_allocates_nothing() {
    let (mut u, _) = humanoid(Some(([0.3, 0.25, 0.95], [0.3, -0.25, 0.95])));
    let uu = u.as_mut();
    let (l, r) = (vr(uu, "l_hand.target_pos"), vr(uu, "r_hand.target_pos"));
    let dt = Duration(10_000_000);
    let mut in_step = 0;
    for k in 200..260 {
        uu.set_f64(&[l], &[0.3, 0.25, 0.95 + 0.001 * (k - 200) as f64]).unwrap();
        uu.set_f64(&[r], &[0.3, -0.25, 0.95]).unwrap();
        let b = allocations();
        uu.do_step(Time(k * dt.0), dt).unwrap();
        in_step += allocations() - b;
    }
    assert_eq!(in_step, 0, "allocations in 60 humanoid do_step calls");
}

#[test]
fn fixed_base_arm_reaches_position_and_orientation() {
    let mut u = build("model = \"iiwa7.xml\"\ntasks = \"position:iiwa_tcp orientation:iiwa_tcp\"\ngain = 0.5\n").expect("builds");
    let uu = u.as_mut();
    init(uu);
    uu.exit_initialization().unwrap();
    assert!(uu.description().by_name("base_pos").is_none(), "a fixed-base model has no base input");
    let (p, r) = (vr(uu, "iiwa_tcp.target_pos"), vr(uu, "iiwa_tcp.target_rot"));
    // a tool pointing down, 0.5 m in front of the base at 0.6 m height
    let down = [1.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, -1.0];
    let dt = Duration(10_000_000);
    for k in 0..300 {
        uu.set_f64(&[p], &[0.5, 0.1, 0.6]).unwrap();
        uu.set_f64(&[r], &down).unwrap();
        uu.do_step(Time(k * dt.0), dt).unwrap();
    }
    let e = get(uu, "level_error", 1);
    println!("iiwa7 pose error {:.1e}", e[0]);
    assert!(e[0] < 1e-6, "{e:?}");
}

#[test]
fn planar_arm_reaches_in_its_plane() {
    // planar3 moves in the x-y plane (hinges about z): control x and y only
    let mut u = build("model = \"planar3.xml\"\ntasks = \"position:p3_ee@xy\"\ngain = 0.5\n").expect("builds");
    let uu = u.as_mut();
    init(uu);
    uu.exit_initialization().unwrap();
    let p = vr(uu, "p3_ee.target_pos");
    let dt = Duration(10_000_000);
    for k in 0..200 {
        uu.set_f64(&[p], &[0.4, 0.3, 123.0]).unwrap(); // z is not controlled
        uu.do_step(Time(k * dt.0), dt).unwrap();
    }
    let e = get(uu, "level_error", 1);
    println!("planar3 x-y error {:.1e}", e[0]);
    assert!(e[0] < 1e-6, "{e:?}");
    let err = build("model = \"planar3.xml\"\ntasks = \"position:p3_ee@xw\"\n").err().unwrap().to_string();
    assert!(err.contains("axes 'xw'"), "{err}");
}

#[test]
fn bad_input_is_a_typed_error() {
    let (mut u, _) = humanoid(None);
    let uu = u.as_mut();
    let q = vr(uu, "q");
    let mut bad = STAND[7..].to_vec();
    bad[3] = f64::NAN;
    match uu.set_f64(&[q], &bad) {
        Err(UnitError::NotFinite { name, .. }) => assert_eq!(name, "q"),
        other => panic!("NaN joints: {other:?}"),
    }
    match uu.set_f64(&[q], &STAND[7..20]) {
        Err(UnitError::WrongLength { expected: 34, got: 13, .. }) => {}
        other => panic!("wrong size: {other:?}"),
    }
    let l = vr(uu, "l_hand.target_pos");
    assert!(matches!(uu.set_f64(&[l], &[0.0, f64::INFINITY, 0.0]), Err(UnitError::NotFinite { .. })));
    // parameters
    let err = |text: &str| build(text).err().expect("must fail").to_string();
    let e = err("model = \"hrp4.xml\"\ntasks = \"position:no_such_site\"\n");
    assert!(e.contains("no_such_site") && e.contains("l_hand"), "{e}");
    let e = err("model = \"hrp4.xml\"\ntasks = \"hold_pose:l_sole | | position:l_hand\"\n");
    assert!(e.contains("level 1"), "{e}");
    let e = err("model = \"hrp4.xml\"\ntasks = \"reach:l_hand\"\n");
    assert!(e.contains("unknown task kind 'reach'"), "{e}");
    let e = err("model = \"hrp4.xml\"\ntasks = \"position:l_hand\"\ngain = 3.0\n");
    assert!(e.contains("gain"), "{e}");
    let e = err("model = \"missing.xml\"\ntasks = \"position:l_hand\"\n");
    assert!(e.contains("missing.xml"), "{e}");
    let e = err("model = \"hrp4.xml\"\ntasks = \"position:l_hand position:l_hand\"\n");
    assert!(e.contains("twice"), "{e}");
    // level_gains: one per level, each in (0, 1]
    let e = err("model = \"hrp4.xml\"\ntasks = \"hold_pose:l_sole | position:l_hand\"\nlevel_gains = [0.05, 0.3, 1.0]\n");
    assert!(e.contains("level_gains") && e.contains("2 levels"), "{e}");
    let e = err("model = \"hrp4.xml\"\ntasks = \"hold_pose:l_sole | position:l_hand\"\nlevel_gains = [0.05, 1.5]\n");
    assert!(e.contains("level_gains") && e.contains("1.5"), "{e}");
    assert!(build("model = \"hrp4.xml\"\ntasks = \"hold_pose:l_sole | position:l_hand\"\nlevel_gains = [0.05, 1.0]\n").is_ok());
}

/// The collision level through the unit: hands sent across each other (the forearms would
/// interpenetrate) stay apart with `collision = ...`, and `level_error` gains its entry.
#[test]
fn collision_pairs_keep_the_forearms_apart_through_the_unit() {
    use mimic_control::collision::CollisionAvoidance;
    let pairs = "l_forearm_geom:r_forearm_geom l_upper_arm_geom:r_forearm_geom r_upper_arm_geom:l_forearm_geom";
    let run = |collision: bool| -> (f64, usize) {
        let text = if collision { format!("{HUMANOID}collision = \"{pairs}\"\n") } else { HUMANOID.to_string() };
        let mut u = build(&text).expect("builds");
        let uu = u.as_mut();
        init(uu);
        let (q, bp, bq) = (vr(uu, "q"), vr(uu, "base_pos"), vr(uu, "base_quat"));
        uu.set_f64(&[q], &STAND[7..]).unwrap();
        uu.set_f64(&[bp], &STAND[0..3]).unwrap();
        uu.set_f64(&[bq], &STAND[3..7]).unwrap();
        uu.exit_initialization().unwrap();
        let (l, r) = (vr(uu, "l_hand.target_pos"), vr(uu, "r_hand.target_pos"));
        let model = mimic_kin::Model::from_file(models().join("hrp4.xml")).unwrap();
        let g = |n: &str| model.geom_id(n).unwrap();
        let ca = CollisionAvoidance {
            pairs: vec![
                (g("l_forearm_geom"), g("r_forearm_geom")),
                (g("l_upper_arm_geom"), g("r_forearm_geom")),
                (g("r_upper_arm_geom"), g("l_forearm_geom")),
            ],
            d_act: 0.05,
            gain: 0.5,
        };
        let mut ws = model.workspace();
        let dt = Duration(10_000_000);
        let mut min_gap = f64::INFINITY;
        let levels = uu.description().by_name("level_error").unwrap().dims.iter().product::<usize>();
        for k in 0..150 {
            uu.set_f64(&[l], &[0.30, -0.12, 1.0]).unwrap();
            uu.set_f64(&[r], &[0.30, 0.12, 1.0]).unwrap();
            uu.do_step(Time(k * dt.0), dt).unwrap();
            let q_ref = get(uu, "q_ref", model.nq);
            model.forward(&q_ref, &mut ws).unwrap();
            let gap = (0..3).map(|i| ca.distance(&model, &ws, i).unwrap()).fold(f64::INFINITY, f64::min);
            min_gap = min_gap.min(gap);
        }
        (min_gap, levels)
    };
    let (gap0, levels0) = run(false);
    let (gap1, levels1) = run(true);
    println!("ik_controller, hands crossing: min arm gap {gap0:.4} m without, {gap1:.4} m with the collision level");
    assert!(gap0 < 0.0, "without the level the arms interpenetrate: {gap0}");
    assert!(gap1 > 0.0, "with the level they stay apart: {gap1}");
    assert_eq!((levels0, levels1), (3, 4));
    let e = build(&format!("{HUMANOID}collision = \"l_forearm_geom:nope\"\n")).err().expect("unknown geom");
    assert!(e.to_string().contains("nope"), "{e}");
}

/// `com_support` and `imitation` through the unit: the hands pull forward out of reach;
/// with the inequality the COM projection stays inside the feet's polygon by the margin; with
/// reachable hands the head follows a demonstrated posture on the lowest level.
#[test]
fn support_polygon_and_imitation_through_the_unit() {
    use mimic_control::support::{convex_hull_ccw, edge_distance};
    let model = mimic_kin::Model::from_file(models().join("hrp4.xml")).unwrap();
    let margin_of = |q: &[f64]| -> f64 {
        let mut ws = model.workspace();
        model.forward(q, &mut ws).unwrap();
        let mut pts = Vec::new();
        for f in ["l_sole", "r_sole"] {
            let s = model.site_id(f).unwrap();
            let (p, r) = (ws.site_position(s), ws.site_rotation(s));
            for (x, y) in [(0.1, 0.05), (0.1, -0.05), (-0.1, -0.05), (-0.1, 0.05)] {
                let c = p + r * nalgebra::Vector3::new(x, y, 0.0);
                pts.push([c.x, c.y]);
            }
        }
        let (mut order, mut hull) = (Vec::new(), Vec::new());
        let nh = convex_hull_ccw(&pts, &mut order, &mut hull);
        let c = ws.subtree_com(mimic_kin::BodyId(0));
        (0..nh).map(|e| edge_distance(pts[hull[e]], pts[hull[(e + 1) % nh]], [c.x, c.y]).unwrap().0).fold(f64::INFINITY, f64::min)
    };
    let neck: Vec<usize> = ["neck_yaw", "neck_pitch"].iter().map(|n| model.joints[model.joint_id(n).unwrap().0].qpos_adr).collect();
    let run = |balance: bool, hand_x: f64| -> (f64, f64, f64) {
        let tasks = if balance {
            "hold_pose:l_sole hold_pose:r_sole | com_support | position:l_hand position:r_hand | imitation:neck_yaw,neck_pitch"
        } else {
            "hold_pose:l_sole hold_pose:r_sole | position:l_hand position:r_hand | imitation:neck_yaw,neck_pitch"
        };
        let text =
            format!("model = \"hrp4.xml\"\ntasks = \"{tasks}\"\ngain = 0.5\nmax_step = 0.02\nsupport_margin = 0.03\nsupport_band = 0.02\n");
        let mut u = build(&text).expect("builds");
        let uu = u.as_mut();
        init(uu);
        let (q, bp, bq) = (vr(uu, "q"), vr(uu, "base_pos"), vr(uu, "base_quat"));
        uu.set_f64(&[q], &STAND[7..]).unwrap();
        uu.set_f64(&[bp], &STAND[0..3]).unwrap();
        uu.set_f64(&[bq], &STAND[3..7]).unwrap();
        uu.exit_initialization().unwrap();
        let (l, r, im) = (vr(uu, "l_hand.target_pos"), vr(uu, "r_hand.target_pos"), vr(uu, "imitation.reference"));
        let dt = Duration(10_000_000);
        let (mut worst, mut head) = (f64::INFINITY, 0.0f64);
        for k in 0..300 {
            let demo = [0.3 * (0.02 * k as f64).sin(), 0.2];
            uu.set_f64(&[l], &[hand_x, 0.25, 0.7]).unwrap();
            uu.set_f64(&[r], &[hand_x, -0.25, 0.7]).unwrap();
            uu.set_f64(&[im], &demo).unwrap();
            uu.do_step(Time(k * dt.0), dt).unwrap();
            let q_ref = get(uu, "q_ref", model.nq);
            worst = worst.min(margin_of(&q_ref));
            if k >= 100 {
                head = head.max((q_ref[neck[0]] - demo[0]).abs().max((q_ref[neck[1]] - demo[1]).abs()));
            }
        }
        let q_ref = get(uu, "q_ref", model.nq);
        (worst, margin_of(&q_ref), head)
    };
    let (w0, _, _) = run(false, 0.9);
    let (w1, last, _) = run(true, 0.9);
    // with the hands out of reach every step is cut to `max_step` as a whole (the imitation's
    // share too): the head is checked with reachable hands
    let (_, _, head) = run(true, 0.3);
    println!(
        "ik_controller, hands pulling forward: COM margin min {w0:.4} m without com_support, min {w1:.4} / final {last:.4} m with it (margin 0.03); head off the demonstration {head:.1e} rad"
    );
    assert!(w0 < 0.0, "without the inequality the COM leaves the polygon: {w0}");
    assert!(last >= 0.03 - 1e-4 && w1 >= 0.03 - 3e-3, "{w1} {last}");
    assert!(head < 0.02, "the head follows the demonstration: {head}");
    assert_build_error("model = \"hrp4.xml\"\ntasks = \"position:l_hand | com_support\"\n", "support polygon");
    assert_build_error("model = \"hrp4.xml\"\ntasks = \"position:l_hand | imitation:root\"\n", "root");
}

/// The balance inequality and the imitation task step without allocating.
#[test]
fn support_and_imitation_step_allocates_nothing() {
    let mut u = build("model = \"hrp4.xml\"\ntasks = \"hold_pose:l_sole hold_pose:r_sole | com_support | position:l_hand position:r_hand | imitation:neck_yaw,neck_pitch\"\nmax_step = 0.02\nsupport_margin = 0.03\n").expect("builds");
    let uu = u.as_mut();
    init(uu);
    let (q, bp, bq) = (vr(uu, "q"), vr(uu, "base_pos"), vr(uu, "base_quat"));
    uu.set_f64(&[q], &STAND[7..]).unwrap();
    uu.set_f64(&[bp], &STAND[0..3]).unwrap();
    uu.set_f64(&[bq], &STAND[3..7]).unwrap();
    uu.exit_initialization().unwrap();
    let (l, r, im) = (vr(uu, "l_hand.target_pos"), vr(uu, "r_hand.target_pos"), vr(uu, "imitation.reference"));
    let dt = Duration(10_000_000);
    uu.do_step(Time(0), dt).unwrap();
    let mut in_step = 0;
    for k in 1..120 {
        uu.set_f64(&[l], &[0.9, 0.25, 0.7]).unwrap();
        uu.set_f64(&[r], &[0.9, -0.25, 0.7]).unwrap();
        uu.set_f64(&[im], &[0.01 * k as f64, 0.1]).unwrap();
        let b = allocations();
        uu.do_step(Time(k * dt.0), dt).unwrap();
        in_step += allocations() - b;
    }
    assert_eq!(in_step, 0, "allocations in 119 do_step calls");
}

/// `imitation_points` through the unit: the head and the right hand follow demonstrated world
/// points (task space) under the held feet; the step allocates nothing; a bad site is named.
#[test]
fn imitation_points_through_the_unit() {
    let text =
        "model = \"hrp4.xml\"\ntasks = \"hold_pose:l_sole hold_pose:r_sole | imitation_points:head,r_hand\"\ngain = 0.5\nmax_step = 0.05\n";
    let mut u = build(text).expect("builds");
    let uu = u.as_mut();
    init(uu);
    let (q, bp, bq) = (vr(uu, "q"), vr(uu, "base_pos"), vr(uu, "base_quat"));
    uu.set_f64(&[q], &STAND[7..]).unwrap();
    uu.set_f64(&[bp], &STAND[0..3]).unwrap();
    uu.set_f64(&[bq], &STAND[3..7]).unwrap();
    uu.exit_initialization().unwrap();
    // the demonstrated points, from an independent forward kinematics of the stand pose
    let model = mimic_kin::Model::from_file(models().join("hrp4.xml")).unwrap();
    let mut ws = model.workspace();
    let at = |ws: &mimic_kin::Workspace, n: &str| *ws.site_position(model.site_id(n).unwrap());
    model.forward(&STAND, &mut ws).unwrap();
    let (head0, hand0) = (at(&ws, "head"), at(&ws, "r_hand"));
    let (lsole0, rsole0) = (at(&ws, "l_sole"), at(&ws, "r_sole"));
    let reference = vr(uu, "imitation_points.reference");
    let dt = Duration(10_000_000);
    let mut in_step = 0;
    for k in 0..300u64 {
        // the hand moves 12 cm forward and up over the first second, the head stays
        let s = (k as f64 / 100.0).min(1.0);
        let hand = hand0 + nalgebra::Vector3::new(0.08, 0.0, 0.09) * s;
        uu.set_f64(&[reference], &[head0.x, head0.y, head0.z, hand.x, hand.y, hand.z]).unwrap();
        let b = allocations();
        uu.do_step(Time(k * dt.0), dt).unwrap();
        if k > 0 {
            in_step += allocations() - b;
        }
    }
    let qv = get(uu, "q_ref", 41);
    model.forward(&qv, &mut ws).unwrap();
    let target = hand0 + nalgebra::Vector3::new(0.08, 0.0, 0.09);
    let (hand_err, head_err) = ((at(&ws, "r_hand") - target).norm(), (at(&ws, "head") - head0).norm());
    let feet = (at(&ws, "l_sole") - lsole0).norm().max((at(&ws, "r_sole") - rsole0).norm());
    println!(
        "imitation_points unit: right hand {hand_err:.2e} m from the demonstrated point (moved 0.12 m), head {head_err:.2e} m, feet {feet:.1e} m, {in_step} allocations in 299 steps"
    );
    assert!(hand_err < 0.01 && head_err < 0.01, "{hand_err} {head_err}");
    assert!(feet < 1e-4, "{feet}");
    assert_eq!(in_step, 0);
    assert_build_error("model = \"hrp4.xml\"\ntasks = \"imitation_points:head,nosuch\"\n", "nosuch");
    assert_build_error("model = \"hrp4.xml\"\ntasks = \"imitation_points:\"\n", "imitation_points");
}
