//! The `reactive_avoider` step allocates nothing: 3D reference, one moving obstacle of every
//! kind (sphere, box, capsule, convex mesh), counted with a counting global allocator.

use mimic_cosim::{Duration, InitConfig, ParamValue, Params, Time};

use mimic_alloc_count::allocations;

#[global_allocator]
static ALLOCATOR: mimic_alloc_count::CountingAllocator = mimic_alloc_count::CountingAllocator;

fn floats(v: &[f64]) -> ParamValue {
    ParamValue::Array(v.iter().map(|&x| ParamValue::Float(x)).collect())
}

#[test]
fn step_allocates_nothing_with_every_obstacle_kind() {
    let dir = std::env::temp_dir().join(format!("mimic-avoider-alloc-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("line3.csv");
    let mut s = String::from("t,x,y,z\n");
    for i in 0..201 {
        let t = i as f64 / 200.0;
        s.push_str(&format!("{},{},0,0\n", 2.0 * t, -1.0 + 2.0 * t));
    }
    std::fs::write(&path, s).unwrap();
    let octahedron = [0.1, 0.0, 0.0, -0.1, 0.0, 0.0, 0.0, 0.1, 0.0, 0.0, -0.1, 0.0, 0.0, 0.0, 0.1, 0.0, 0.0, -0.1];
    let p = Params::from_pairs(&[
        ("reference", ParamValue::Str(path.display().to_string())),
        ("spheres", floats(&[-0.6, 0.0, 0.5, 0.1])),
        ("boxes", floats(&[-0.2, 0.0, 0.5, 0.08, 0.08, 0.08])),
        ("capsules", floats(&[0.2, -0.1, 0.5, 0.2, 0.1, 0.5, 0.05])),
        ("mesh_vertices", floats(&octahedron)),
        ("mesh_counts", floats(&[6.0])),
    ]);
    let mut unit = mimic_units::reactive_avoider::build(&p).unwrap();
    let cfg = InitConfig::at(Time(0));
    unit.enter_initialization(&cfg).unwrap();
    unit.exit_initialization().unwrap();
    let desc = unit.description().clone();
    let vr = |name: &str| desc.by_name(name).unwrap().vr;
    let (sph, bx, cap, mesh, clearance) = (vr("spheres"), vr("boxes"), vr("capsules"), vr("mesh_offsets"), vr("clearance"));
    let step = Duration(1_000_000);
    let mut t = Time(0);
    let mut rec = [0.0; 7];
    let mut c = [0.0];
    let before = allocations();
    for k in 0..1000 {
        // everything comes down onto the path (z from 0.5 to 0.0) during the first 0.8 s
        let z = 0.5 * (1.0 - (k as f64 / 800.0).min(1.0));
        rec[..4].copy_from_slice(&[-0.6, 0.0, z, 0.1]);
        unit.set_f64(&[sph], &rec[..4]).unwrap();
        rec[..6].copy_from_slice(&[-0.2, 0.0, z, 0.08, 0.08, 0.08]);
        unit.set_f64(&[bx], &rec[..6]).unwrap();
        rec.copy_from_slice(&[0.2, -0.1, z, 0.2, 0.1, z, 0.05]);
        unit.set_f64(&[cap], &rec).unwrap();
        rec[..3].copy_from_slice(&[0.6, 0.0, z]);
        unit.set_f64(&[mesh], &rec[..3]).unwrap();
        unit.do_step(t, step).unwrap();
        t += step;
    }
    let allocated = allocations() - before;
    unit.get_f64(&[clearance], &mut c).unwrap();
    println!("reactive_avoider: 1000 steps, 4 obstacle kinds, {allocated} allocations, clearance {:.4}", c[0]);
    assert_eq!(allocated, 0, "the step allocated");
    assert!(c[0] > 0.0, "clearance {}", c[0]);
}
