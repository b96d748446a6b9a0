//! The `pl_field_controller` unit on the tunnel/button demonstrations
//! (scenarios/data/tunnel_demos.csv): closed loop with a kinematic hand (x' = v) reaches the
//! moved goal through the moved tunnel from both scenario starts; `do_step` allocates nothing,
//! also when the obstacle moves and the field is re-adapted; bad parameters are typed errors.

use mimic_cosim::{Duration, InitConfig, ParamError, ParamValue, Params, Time, Unit};
use std::collections::BTreeMap;
use std::path::PathBuf;

use mimic_alloc_count::allocations;

#[global_allocator]
static ALLOCATOR: mimic_alloc_count::CountingAllocator = mimic_alloc_count::CountingAllocator;

const SCENARIO: &str = r#"
demonstrations = "data/tunnel_demos.csv"
samples = 60
components = 8
kappa_min = 2.5
kappa_max = 10.0
max_speed = 0.4
obstacle_demo = [0.47, 0.20, 0.72]
obstacle_half_extent = [0.11, 0.06, 0.16]
goal_demo = [0.62, 0.20, 0.72]
"#;

fn scenarios_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenarios")
}

fn build(text: &str) -> Result<Box<dyn Unit>, ParamError> {
    let map: BTreeMap<String, ParamValue> = toml::from_str(text).expect("parameters");
    mimic_units::pl_field_controller::build(&Params::new(map, scenarios_dir()))
}

fn vr(u: &dyn Unit, name: &str) -> mimic_cosim::ValueRef {
    u.description().by_name(name).unwrap().vr
}

fn start(u: &mut dyn Unit) {
    let cfg = InitConfig::at(Time(0));
    u.enter_initialization(&cfg).unwrap();
    u.exit_initialization().unwrap();
}

/// Distance from a 2 cm sphere at `x` to the tunnel's boxes (walls and roof) at `tunnel`.
fn tunnel_clearance(x: &[f64; 3], tunnel: &[f64; 3]) -> f64 {
    let boxes = [([0.0, 0.10, 0.08], [0.08, 0.04, 0.08]), ([0.0, -0.10, 0.08], [0.08, 0.04, 0.08]), ([0.0, 0.0, 0.18], [0.08, 0.14, 0.02])];
    boxes
        .iter()
        .map(|(off, half)| (0..3).map(|d| ((x[d] - tunnel[d] - off[d]).abs() - half[d]).max(0.0).powi(2)).sum::<f64>().sqrt() - 0.02)
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn kinematic_hand_reaches_the_moved_button_through_the_moved_tunnel() {
    let tunnel = [0.49, 0.04, 0.72];
    let button = [0.66, 0.02, 0.72];
    for x0 in [[0.17, 0.0, 0.97], [0.23, 0.33, 0.88]] {
        let mut u = build(SCENARIO).expect("builds");
        let u = u.as_mut();
        let (x, obstacle, goal, v, path, replans) =
            (vr(u, "x"), vr(u, "obstacle"), vr(u, "goal"), vr(u, "v"), vr(u, "path"), vr(u, "replans"));
        start(u);
        u.set_f64(&[obstacle], &tunnel).unwrap();
        u.set_f64(&[goal], &button).unwrap();
        let dt = 0.002;
        let mut p = x0;
        let mut vel = [0.0; 3];
        let mut min_clear = f64::INFINITY;
        let mut allocated = 0;
        for k in 0..3000 {
            u.set_f64(&[x], &p).unwrap();
            let before = allocations();
            u.do_step(Time(k * 2_000_000), Duration(2_000_000)).unwrap();
            if k > 0 {
                allocated += allocations() - before; // step 0 is the re-adaptation, counted below
            }
            u.get_f64(&[v], &mut vel).unwrap();
            for d in 0..3 {
                p[d] += dt * vel[d];
            }
            min_clear = min_clear.min(tunnel_clearance(&p, &tunnel));
        }
        let mut n = [0i64];
        u.get_i64(&[replans], &mut n).unwrap();
        let mut pts = vec![0.0; 180];
        u.get_f64(&[path], &mut pts).unwrap();
        let end = &pts[177..180];
        let miss = (0..3).map(|d| (p[d] - end[d]).powi(2)).sum::<f64>().sqrt();
        println!("start {x0:?}: min clearance {min_clear:.4} m, end {miss:.4} m from the adapted goal, {n:?} replans");
        assert_eq!(allocated, 0, "do_step allocated");
        assert_eq!(n[0], 1);
        assert!(min_clear > 0.005, "clearance {min_clear}");
        assert!(miss < 0.005, "ended {miss} m from the goal");
        // the adapted end moved with the button
        assert!((end[1] - (0.20 + button[1] - 0.20)).abs() < 0.01);
    }
}

#[test]
fn readaptation_inside_do_step_does_not_allocate() {
    let mut u = build(SCENARIO).unwrap();
    let u = u.as_mut();
    let (x, obstacle) = (vr(u, "x"), vr(u, "obstacle"));
    start(u);
    u.set_f64(&[x], &[0.3, 0.2, 0.85]).unwrap();
    u.do_step(Time(0), Duration(2_000_000)).unwrap();
    for k in 1..20u64 {
        u.set_f64(&[obstacle], &[0.47, 0.20 - 0.005 * k as f64, 0.72]).unwrap();
        let before = allocations();
        u.do_step(Time(k * 2_000_000), Duration(2_000_000)).unwrap();
        assert_eq!(allocations() - before, 0, "re-adaptation {k} allocated");
    }
}

#[test]
fn bad_parameters_and_inputs_are_typed_errors() {
    let without = |key: &str| SCENARIO.lines().filter(|l| !l.starts_with(key)).collect::<Vec<_>>().join("\n");
    assert!(matches!(build(&without("demonstrations")), Err(ParamError::Missing { key, .. }) if key == "demonstrations"));
    assert!(matches!(build(&without("goal_demo")), Err(ParamError::Missing { key, .. }) if key == "goal_demo"));
    let short = SCENARIO.replace("obstacle_demo = [0.47, 0.20, 0.72]", "obstacle_demo = [0.47, 0.20]");
    assert!(matches!(build(&short), Err(ParamError::Invalid { key, .. }) if key == "obstacle_demo"));
    let missing = SCENARIO.replace("tunnel_demos.csv", "no_such_file.csv");
    assert!(
        matches!(build(&missing), Err(ParamError::Invalid { key, reason, .. }) if key == "demonstrations" && reason.contains("cannot read"))
    );
    let bad_kappa = SCENARIO.replace("kappa_min = 2.5", "kappa_min = 20.0");
    assert!(matches!(build(&bad_kappa), Err(ParamError::Invalid { key, .. }) if key == "kappa_max"));
    let mut u = build(SCENARIO).unwrap();
    let u = u.as_mut();
    start(u);
    let x = vr(u, "x");
    // a NaN position is refused (by the store or by the unit), never a panic
    let refused = u.set_f64(&[x], &[f64::NAN, 0.0, 0.0]).is_err() || u.do_step(Time(0), Duration(2_000_000)).is_err();
    assert!(refused);
}

/// `target` starts at `x` and integrates `dt v` per step; a blocked hand (x held) lets it lead
/// by at most `max_lead`; a non-positive `max_lead` names the key.
#[test]
fn target_integrates_the_field_velocity_within_max_lead() {
    let text = format!("{SCENARIO}max_lead = 0.03\n");
    let mut u = build(&text).unwrap();
    let u = u.as_mut();
    let (x, v, target) = (vr(u, "x"), vr(u, "v"), vr(u, "target"));
    let x0 = [0.3, 0.2, 0.85];
    u.set_f64(&[x], &x0).unwrap();
    start(u);
    let mut t = [0.0; 3];
    u.get_f64(&[target], &mut t).unwrap();
    assert_eq!(t, x0, "the command starts at the hand");
    let dt = 0.01;
    u.do_step(Time(0), Duration(10_000_000)).unwrap();
    let (mut vel, mut t1) = ([0.0; 3], [0.0; 3]);
    u.get_f64(&[v], &mut vel).unwrap();
    u.get_f64(&[target], &mut t1).unwrap();
    for d in 0..3 {
        assert!((t1[d] - (x0[d] + dt * vel[d])).abs() < 1e-12, "one Euler step of v");
    }
    // the hand does not move: the command leads it by at most max_lead
    for k in 1..200u64 {
        u.do_step(Time(k * 10_000_000), Duration(10_000_000)).unwrap();
    }
    u.get_f64(&[target], &mut t1).unwrap();
    let lead = (0..3).map(|d| (t1[d] - x0[d]).powi(2)).sum::<f64>().sqrt();
    assert!(lead <= 0.03 + 1e-12 && lead > 0.029, "lead {lead}");
    let bad = format!("{SCENARIO}max_lead = 0.0\n");
    assert!(matches!(build(&bad), Err(ParamError::Invalid { key, .. }) if key == "max_lead"));
}
