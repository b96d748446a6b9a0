//! The data of the field figure (thesis Fig. 3.9) on a planar trajectory: the field on a grid,
//! its parallel and orthogonal parts, the convergence region (3.30) and integral curves; the
//! curves started inside the region must reach the end point. With `MIMIC_PL_FIGURE_DIR` set,
//! the data is written there as CSV for `scripts/plots/control_pl_field.py`.
mod pl_common;
use mimic_control::pl_field::PlField;
use pl_common::dist;
use std::fmt::Write;

fn field() -> PlField {
    let p: [f64; 10] = [0.0, 0.0, 0.3, 0.05, 0.55, 0.2, 0.7, 0.45, 0.75, 0.7];
    let mut t = vec![0.0];
    for i in 1..5 {
        let l = ((p[2 * i] - p[2 * i - 2]).powi(2) + (p[2 * i + 1] - p[2 * i - 1]).powi(2)).sqrt();
        t.push(t[i - 1] + l / 0.3);
    }
    PlField::new(&p, &t, &[3.0, 3.0, 3.0, 3.0], 2).unwrap()
}

#[test]
fn figure_3_9_data_and_convergence_from_the_region() {
    let f = field();
    let (mut grid, mut curves) = (String::from("x,y,vx,vy,par_x,par_y,perp_x,perp_y,in_region\n"), String::from("curve,x,y\n"));
    let mut v = [0.0; 2];
    for a in 0..41 {
        for b in 0..41 {
            let x = [-0.15 + 1.05 * a as f64 / 40.0, -0.25 + 1.05 * b as f64 / 40.0];
            let e = f.velocity(&x, &mut v).unwrap();
            // parts of the segment system that carries the larger weight
            let i = if e.weight >= 0.5 || e.toward_end { e.segment } else { e.segment + 1 };
            let par = f.parallel_system(i.min(f.segments() - 1)).b;
            let perp = f.orthogonal_system(i.min(f.segments() - 1)).eval(&nalgebra::DVector::from_column_slice(&x));
            let inside = f.in_convergence_region(&x).unwrap() as u8;
            writeln!(grid, "{},{},{},{},{},{},{},{},{inside}", x[0], x[1], v[0], v[1], par[0], par[1], perp[0], perp[1]).unwrap();
        }
    }
    let starts = [[-0.1, 0.15], [0.05, -0.2], [0.25, 0.25], [0.45, -0.1], [0.4, 0.45], [0.85, 0.3], [-0.1, -0.15], [0.6, 0.7]];
    let mut converged = 0;
    for (k, s) in starts.iter().enumerate() {
        let inside = f.in_convergence_region(s).unwrap();
        let c = f.integral_curve(s, 0.005, 2000).unwrap();
        for row in c.chunks(2).step_by(4) {
            writeln!(curves, "{k},{},{}", row[0], row[1]).unwrap();
        }
        let miss = dist(&c[c.len() - 2..], f.end());
        if inside {
            assert!(miss < 1e-3, "start {s:?} inside (3.30) ended {miss} m from p_n");
            converged += 1;
        }
    }
    assert!(converged >= 6, "most starts lie inside the region ({converged})");
    if let Ok(dir) = std::env::var("MIMIC_PL_FIGURE_DIR") {
        let dir = std::path::PathBuf::from(dir);
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("pl_grid.csv"), grid).unwrap();
        std::fs::write(dir.join("pl_curves.csv"), curves).unwrap();
        let pts: String = f.points().chunks(2).map(|p| format!("{},{}\n", p[0], p[1])).collect();
        std::fs::write(dir.join("pl_points.csv"), format!("x,y\n{pts}")).unwrap();
    }
}
