//! Writes the data of the Fig. 3.1, 3.2 and 3.5 reproductions as CSV files into the directory
//! given as the first argument (default `target/control_figures`), for
//! `scripts/plots/control_figures.py`:
//!
//! ```sh
//! cargo run --release -p mimic-control-studies --example control_figures -- /tmp/figs
//! ```
use mimic_control::lqr_lte::Replanning;
use mimic_control_studies::{particle, replanning, singularity};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

fn model() -> mimic_kin::Model {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../py-sims/models/planar3.xml");
    mimic_kin::Model::from_file(p).expect("planar3 model")
}

fn write(dir: &Path, name: &str, text: String) {
    let path = dir.join(name);
    std::fs::write(&path, text).expect("write CSV");
    println!("wrote {}", path.display());
}

fn main() {
    let dir = PathBuf::from(std::env::args().nth(1).unwrap_or_else(|| "target/control_figures".into()));
    std::fs::create_dir_all(&dir).expect("output directory");

    // Fig. 3.1
    for (name, cfg) in [
        ("fig3_1_free.csv", replanning::Config { obstacle: None, ..Default::default() }),
        ("fig3_1_obstacle.csv", replanning::Config::default()),
    ] {
        let tr = replanning::run(&cfg, model(), 20).expect("Fig. 3.1 run");
        let mut s = String::from("step,ee_x,ee_y,ee_phi,plan_x,plan_y,line_x,line_y,wrist_x,wrist_y,clearance,avoiding,q1,q2,q3\n");
        for k in 0..tr.ee.len() {
            let (e, p, l, w, q) = (tr.ee[k], tr.plan[k], tr.line[k], tr.wrist[k], tr.q[k]);
            writeln!(
                s,
                "{k},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
                e[0], e[1], e[2], p[0], p[1], l[0], l[1], w[0], w[1], tr.clearance[k], tr.avoiding[k] as u8, q[0], q[1], q[2]
            )
            .unwrap();
        }
        write(&dir, name, s);
        let mut s = String::from("step,sample,x,y\n");
        for (k, plan) in &tr.plans {
            for (i, p) in plan.iter().enumerate() {
                writeln!(s, "{k},{i},{},{}", p[0], p[1]).unwrap();
            }
        }
        write(&dir, &name.replace(".csv", "_plans.csv"), s);
        if let Some((c, r)) = cfg.obstacle {
            write(&dir, "fig3_1_obstacle_disc.csv", format!("cx,cy,r\n{},{},{}\n", c[0], c[1], r));
        }
    }

    // Fig. 3.2
    let cfg = singularity::Config::default();
    let mut s = String::from("method,step,x,y,phi,ref_x,ref_y,offset,joint_speed,ee_speed,w,compute_ns\n");
    for m in [singularity::Method::Wdls, singularity::Method::Lqr, singularity::Method::Ilqr] {
        let tr = singularity::run(m, &cfg, model()).expect("Fig. 3.2 run");
        for k in 0..tr.w.len() {
            let (p, r) = (tr.p[k + 1], tr.p_ref[k + 1]);
            writeln!(
                s,
                "{},{k},{},{},{},{},{},{},{},{},{},{}",
                m.name(),
                p[0],
                p[1],
                p[2],
                r[0],
                r[1],
                singularity::offset(&p, &r),
                tr.joint_speed[k],
                tr.ee_speed[k],
                tr.w[k],
                tr.compute_ns[k]
            )
            .unwrap();
        }
    }
    write(&dir, "fig3_2.csv", s);

    // Fig. 3.5
    let base = particle::Config::default();
    let mut s = String::from("variant,step,x,v,u,x_ref,x_plan\n");
    let mut plans = String::from("variant,step,sample,x\n");
    for (name, aug, obs) in [("lqr", false, false), ("aug", true, false), ("lqr_obstacle", false, true), ("aug_obstacle", true, true)] {
        let cfg = particle::variant(&base, aug, obs, Replanning::Batch);
        let tr = particle::run(&cfg, 50).expect("Fig. 3.5 run");
        for k in 0..tr.x.len() {
            writeln!(s, "{name},{k},{},{},{},{},{}", tr.x[k], tr.v[k], tr.u[k], tr.x_ref[k], tr.plan_next[k]).unwrap();
        }
        for (k, plan) in &tr.plans {
            for (i, x) in plan.iter().enumerate() {
                writeln!(plans, "{name},{k},{i},{x}").unwrap();
            }
        }
    }
    write(&dir, "fig3_5.csv", s);
    write(&dir, "fig3_5_plans.csv", plans);
}
