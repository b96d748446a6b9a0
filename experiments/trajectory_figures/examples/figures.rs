//! Writes the CSV data behind the figures in `docs/lte.md` (thesis Figs. 2.1, 2.2, 2.6, 2.7).
//! Run: `cargo run --release -p mimic-trajectory-figures --example figures -- OUT_DIR`
//! then `python experiments/trajectory_figures/examples/plot_figures.py OUT_DIR docs/img/lte`.

use mimic_lte::multires::{MultiresOptions, Reconstruction, RotationInterp, multires};
use mimic_lte::similarity::{e1, e2, e3, e4};
use mimic_lte::{ArapOptions, CoopProblem, LteProblem, LteSolver, OperatorSpec, Result, Trajectory, Umbrella, arap_problem};
use std::fmt::Write as _;
use std::path::Path;

fn rows(out: &mut String, series: &str, t: &Trajectory) {
    for i in 0..t.len() {
        let p = t.point(i);
        let coords: Vec<String> = p.iter().map(|v| format!("{v:.6}")).collect();
        writeln!(out, "{series},{i},{}", coords.join(",")).unwrap();
    }
}

fn helix(n: usize) -> Trajectory {
    let pts = (0..n).flat_map(|i| {
        let s = i as f64 / (n - 1) as f64 * 4.0 * std::f64::consts::PI;
        [s.cos(), s.sin(), 0.2 * s + 0.15 * (3.0 * s).sin()]
    });
    Trajectory::equitemporal(pts.collect(), 3, 0.01).unwrap()
}

/// Fig. 2.1: a planar path deformed by pinning individual points.
fn fig21(dir: &Path) -> Result<()> {
    let n = 120;
    let pts: Vec<f64> = (0..n)
        .flat_map(|i| {
            let s = i as f64 / (n - 1) as f64;
            [s * 4.0, 0.4 * (6.0 * s).sin()]
        })
        .collect();
    let p = Trajectory::equitemporal(pts, 2, 0.01)?;
    let mut csv = String::from("series,i,x,y\n");
    rows(&mut csv, "original", &p);
    let cases: [&[(usize, [f64; 2])]; 4] = [
        &[(0, [0.0, 0.0]), (119, [4.0, 0.0]), (60, [2.0, 1.2])],
        &[(0, [0.0, 0.0]), (119, [3.0, 1.5])],
        &[(0, [0.0, 0.0]), (40, [1.3, -0.8]), (80, [2.7, 0.9]), (119, [4.0, 0.0])],
        &[(0, [0.0, 0.5]), (119, [4.0, -0.5])],
    ];
    for (k, case) in cases.iter().enumerate() {
        let mut pb = LteProblem::new(p.clone(), OperatorSpec::laplacian())?;
        for (i, c) in case.iter() {
            pb.pin(*i, c)?;
            writeln!(csv, "pins{k},{i},{},{}", c[0], c[1]).unwrap();
        }
        rows(&mut csv, &format!("case{k}"), &pb.eliminated()?.solve()?);
    }
    std::fs::write(dir.join("fig21.csv"), csv).unwrap();
    Ok(())
}

/// Fig. 2.2: a handwriting-like word, rotated constraints: linear LTE shears, ARAP does not.
fn fig22(dir: &Path) -> Result<()> {
    let n = 400;
    let pts: Vec<f64> = (0..n)
        .flat_map(|i| {
            let s = i as f64 / (n - 1) as f64 * 5.0;
            [s + 0.3 * (7.0 * s).sin(), 0.6 * (5.0 * s).sin() * (1.3 * s).cos()]
        })
        .collect();
    let p = Trajectory::equitemporal(pts, 2, 0.01)?;
    let ang: f64 = 0.9;
    let o = p.point(0).to_vec();
    let rot = |q: &[f64]| {
        let (x, y) = (q[0] - o[0], q[1] - o[1]);
        [o[0] + ang.cos() * x - ang.sin() * y, o[1] + ang.sin() * x + ang.cos() * y]
    };
    let mut pb = LteProblem::new(p.clone(), OperatorSpec::laplacian())?;
    let mut csv = String::from("series,i,x,y\n");
    for i in [0usize, 1, 199, 398, 399] {
        let c = if i == 199 { [p.point(i)[0], p.point(i)[1] + 0.8] } else { rot(p.point(i)) };
        pb.pin(i, &c)?;
        writeln!(csv, "pins,{i},{},{}", c[0], c[1]).unwrap();
    }
    rows(&mut csv, "original", &p);
    rows(&mut csv, "linear", &pb.eliminated()?.solve()?);
    rows(&mut csv, "arap", &arap_problem(&pb, ArapOptions { max_iterations: 3000, tolerance: 1e-10 })?.trajectory);
    std::fs::write(dir.join("fig22.csv"), csv).unwrap();
    Ok(())
}

/// Fig. 2.6: helix with four constraints, all methods, and E1-E4.
fn fig26(dir: &Path) -> Result<()> {
    let n = 400;
    let p = helix(n);
    let pins = vec![(0, vec![1.0, 0.0, 0.0]), (130, vec![0.2, 1.6, 1.4]), (270, vec![-1.2, 0.8, 2.2]), (399, vec![1.5, -0.5, 3.0])];
    let mut pb = LteProblem::new(p.clone(), OperatorSpec::laplacian())?;
    for (i, c) in &pins {
        pb.pin(*i, c)?;
    }
    let mut csv = String::from("series,i,x,y,z\n");
    let mut table = String::from("method,E1,E2,E3,E4\n");
    let methods: Vec<(&str, Trajectory)> = vec![
        ("original LTE", pb.eliminated()?.solve()?),
        ("ARAP optimisation", arap_problem(&pb, ArapOptions { max_iterations: 5000, tolerance: 1e-11 })?.trajectory),
        ("multires Laplacian (40)", multires(&p, &pins, &MultiresOptions { support_points: 40, ..Default::default() })?.trajectory),
        (
            "multires affine (40)",
            multires(&p, &pins, &MultiresOptions { support_points: 40, reconstruction: Reconstruction::Affine, ..Default::default() })?
                .trajectory,
        ),
        (
            "multires affine + kappa (40)",
            multires(
                &p,
                &pins,
                &MultiresOptions {
                    support_points: 40,
                    reconstruction: Reconstruction::Affine,
                    condition_weights: Some((1.0, 1e-3)),
                    ..Default::default()
                },
            )?
            .trajectory,
        ),
        (
            "multires Laplacian NLERP (40)",
            multires(
                &p,
                &pins,
                &MultiresOptions {
                    support_points: 40,
                    reconstruction: Reconstruction::Laplacian(RotationInterp::Nlerp),
                    ..Default::default()
                },
            )?
            .trajectory,
        ),
    ];
    rows(&mut csv, "original", &p);
    for (name, t) in &methods {
        rows(&mut csv, name, t);
        writeln!(
            table,
            "{name},{:.6e},{:.6e},{:.6e},{:.6e}",
            e1(&p, t, &OperatorSpec::laplacian())?,
            e2(&p, t, Umbrella::Uniform)?,
            e3(&p, t, Umbrella::Uniform)?,
            e4(&p, t)?
        )
        .unwrap();
    }
    for (i, c) in &pins {
        writeln!(csv, "pins,{i},{},{},{}", c[0], c[1], c[2]).unwrap();
    }
    std::fs::write(dir.join("fig26.csv"), csv).unwrap();
    std::fs::write(dir.join("fig26_similarity.csv"), table).unwrap();
    Ok(())
}

/// Fig. 2.7: two and three coupled agents, only agent 0 constrained.
fn fig27(dir: &Path) -> Result<()> {
    let n = 300;
    let line =
        |dy: f64, dz: f64| Trajectory::equitemporal((0..n).flat_map(|i| [i as f64 / (n - 1) as f64 * 6.0, dy, dz]).collect(), 3, 0.01);
    let agents = [line(0.0, 0.0)?, line(0.6, 0.0)?, line(0.3, 0.5)?];
    let mut csv = String::from("series,i,x,y,z\n");
    let mut dist = String::from("pair,i,reference,deformed\n");
    for l in [2usize, 3] {
        let mut pb = CoopProblem::new(agents[..l].to_vec(), OperatorSpec::laplacian())?;
        for a in 0..l {
            for b in a + 1..l {
                pb.couple(a, b, 1e6)?;
            }
        }
        pb.pin(0, 0, &[0.0, 0.0, 0.0])?;
        pb.pin(0, 100, &[2.0, 1.2, 0.0])?;
        pb.pin(0, 200, &[4.0, -1.0, 0.3])?;
        pb.pin(0, n - 1, &[6.0, 0.0, 0.0])?;
        let out = pb.weighted(1e6)?.solve()?;
        for a in 0..l {
            rows(&mut csv, &format!("{l}agents_ref{a}"), &agents[a]);
            rows(&mut csv, &format!("{l}agents_def{a}"), &out[a]);
            for b in a + 1..l {
                for i in 0..n {
                    let d0 = agents[a].point(i).iter().zip(agents[b].point(i)).map(|(x, y)| (x - y).powi(2)).sum::<f64>().sqrt();
                    let d1 = out[a].point(i).iter().zip(out[b].point(i)).map(|(x, y)| (x - y).powi(2)).sum::<f64>().sqrt();
                    writeln!(dist, "{l}:{a}-{b},{i},{d0:.12},{d1:.12}").unwrap();
                }
            }
        }
    }
    std::fs::write(dir.join("fig27.csv"), csv).unwrap();
    std::fs::write(dir.join("fig27_distance.csv"), dist).unwrap();
    Ok(())
}

fn main() -> Result<()> {
    let dir = std::env::args().nth(1).unwrap_or_else(|| "/tmp/lte-figures".into());
    let dir = Path::new(&dir);
    std::fs::create_dir_all(dir).expect("create output directory");
    fig21(dir)?;
    fig22(dir)?;
    fig26(dir)?;
    fig27(dir)?;
    println!("wrote CSV files to {}", dir.display());
    Ok(())
}
