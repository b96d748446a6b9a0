//! The data-set generator (sizes, ranges, determinism, pauses) and the evaluation harness
//! (1-NN, dendrogram criterion) on hand-made distance matrices.

use mimic_classify::dataset::{Dataset, DatasetConfig, N_BASE_SHAPES, PAUSED_BASES};
use mimic_classify::eval::{DistanceMatrix, dendrogram_accuracy, one_nn_accuracy, top_split};
use std::time::Duration;

fn matrix(n: usize, f: impl Fn(usize, usize) -> f64) -> DistanceMatrix {
    DistanceMatrix {
        n,
        values: (0..n * n).map(|k| f(k / n, k % n)).collect(),
        prepare_time: Duration::ZERO,
        compare_time: Duration::from_micros(n as u64 * n as u64),
    }
}

#[test]
fn sets_have_the_thesis_sizes() {
    let cfg = DatasetConfig::default();
    let base = Dataset::base_3d(cfg).unwrap();
    assert_eq!((base.len(), base.n_classes), (160, 32));
    let paused = Dataset::with_pauses(cfg).unwrap();
    assert_eq!((paused.len(), paused.n_classes), (200, 40));
    let six = Dataset::six_d(cfg).unwrap();
    assert_eq!((six.len(), six.paths[0].dim()), (160, 6));
    for set in [&base, &paused, &six] {
        for (i, p) in set.paths.iter().enumerate() {
            assert!((62..=564).contains(&p.n_points()), "path {i}: {} points", p.n_points());
            assert_eq!(set.labels[i], i / 5);
        }
    }
    assert_eq!(N_BASE_SHAPES + PAUSED_BASES.len(), 40);
}

#[test]
fn same_seed_same_set_other_seed_other_set() {
    let cfg = DatasetConfig::default();
    assert_eq!(Dataset::base_3d(cfg).unwrap(), Dataset::base_3d(cfg).unwrap());
    let other = Dataset::base_3d(DatasetConfig { seed: cfg.seed + 1, ..cfg }).unwrap();
    assert_ne!(Dataset::base_3d(cfg).unwrap().paths[0], other.paths[0]);
}

#[test]
fn paused_classes_repeat_a_point_and_base_classes_do_not() {
    let set = Dataset::with_pauses(DatasetConfig::default()).unwrap();
    let longest_run = |k: usize| {
        let p = &set.paths[k];
        let mut best = 0;
        let mut run = 0;
        for i in 1..p.n_points() {
            run = if p.point(i) == p.point(i - 1) { run + 1 } else { 0 };
            best = best.max(run);
        }
        best
    };
    for k in 0..160 {
        assert_eq!(longest_run(k), 0, "base path {k} repeats a point");
    }
    for k in 160..200 {
        let share = longest_run(k) as f64 / set.paths[k].n_points() as f64;
        assert!((0.2..0.45).contains(&share), "paused path {k}: pause share {share}");
    }
}

#[test]
fn noise_has_the_requested_deviation() {
    let cfg = DatasetConfig::default();
    let clean = Dataset::base_3d(cfg).unwrap();
    let noisy = Dataset::noisy(cfg, 0.01).unwrap();
    let diffs: Vec<f64> = clean
        .paths
        .iter()
        .zip(&noisy.paths)
        .flat_map(|(a, b)| a.as_slice().iter().zip(b.as_slice()).map(|(x, y)| y - x).collect::<Vec<_>>())
        .collect();
    let n = diffs.len() as f64;
    let mean = diffs.iter().sum::<f64>() / n;
    let sd = (diffs.iter().map(|d| (d - mean).powi(2)).sum::<f64>() / n).sqrt();
    assert!(mean.abs() < 3e-4 && (sd - 0.01).abs() < 3e-4, "mean {mean}, sd {sd}");
    assert!(Dataset::noisy(cfg, -1.0).is_err());
}

#[test]
fn one_nn_counts_leave_one_out_hits() {
    // items 0,1 (class 0) close; 2,3 (class 1) close; item 4 (class 1) nearest to item 0
    let pos: [f64; _] = [0.0, 0.1, 5.0, 5.1, 0.05];
    let m = matrix(5, |i, j| (pos[i] - pos[j]).abs());
    let labels = [0, 0, 1, 1, 1];
    // 0 -> 4 (wrong), 1 -> 4 (wrong), 2 -> 3, 3 -> 2, 4 -> 0 (wrong)
    assert!((one_nn_accuracy(&m, &labels).unwrap() - 0.4).abs() < 1e-12);
    assert_eq!(m.time_per_comparison(), Duration::from_micros(1));
}

#[test]
fn dendrogram_top_split_separates_well_separated_classes() {
    let pos: [f64; _] = [0.0, 0.2, 0.1, 10.0, 10.3, 9.9];
    let labels = [0, 0, 0, 1, 1, 1];
    let m = matrix(6, |i, j| (pos[i] - pos[j]).abs());
    assert_eq!(top_split(&m, &[0, 1, 2, 3, 4, 5]).unwrap(), (vec![0, 1, 2], vec![3, 4, 5]));
    assert_eq!(dendrogram_accuracy(&m, &labels, 2).unwrap(), 1.0);
    // an outlier of class 1 at 30 becomes its own top cluster: the pair fails
    let pos: [f64; _] = [0.0, 0.2, 0.1, 10.0, 10.3, 30.0];
    let m = matrix(6, |i, j| (pos[i] - pos[j]).abs());
    assert_eq!(top_split(&m, &[0, 1, 2, 3, 4, 5]).unwrap().1, vec![5]);
    assert_eq!(dendrogram_accuracy(&m, &labels, 2).unwrap(), 0.0);
}

#[test]
fn curvature_tree_classifies_the_generated_set_far_above_chance() {
    use mimic_classify::{BasisMethod, CurvatureTreeMeasure, TreeConfig};
    let set = Dataset::base_3d(DatasetConfig::default()).unwrap();
    let measure = CurvatureTreeMeasure { config: TreeConfig::new(5, BasisMethod::Neighbor), depth: 5 };
    let m = DistanceMatrix::compute(&measure, &set.paths).unwrap();
    let acc = one_nn_accuracy(&m, &set.labels).unwrap();
    // chance is 1/32; docs/classify.md reports 93.1% for this set
    assert!(acc > 0.85, "1-NN accuracy {acc}");
}

#[test]
fn arbitrary_orientation_changes_no_curvature_tree_distance() {
    // Theorem 5 on the data set: the generator draws the same stream and only scales the
    // rotation angle, so the two sets differ by one rigid motion per path.
    use mimic_classify::{BasisMethod, CurvatureTreeMeasure, TreeConfig};
    let cfg = DatasetConfig { samples_per_class: 2, ..DatasetConfig::default() };
    let small = Dataset::base_3d(cfg).unwrap();
    let any_pose = Dataset::base_3d(DatasetConfig { max_rotation_deg: 180.0, ..cfg }).unwrap();
    for method in BasisMethod::ALL {
        let measure = CurvatureTreeMeasure { config: TreeConfig::new(5, method), depth: 5 };
        let a = DistanceMatrix::compute(&measure, &small.paths).unwrap();
        let b = DistanceMatrix::compute(&measure, &any_pose.paths).unwrap();
        let worst = a.values.iter().zip(&b.values).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
        assert!(worst < 1e-9, "{method:?}: largest change {worst}");
    }
}

#[test]
fn harness_rejects_mismatched_labels_and_items() {
    use mimic_classify::ClassifyError;
    let m = matrix(3, |i, j| (i as f64 - j as f64).abs());
    let err = one_nn_accuracy(&m, &[0, 1]).unwrap_err();
    assert_eq!(err, ClassifyError::LengthMismatch { what: "labels", len: 2, expected: 3 });
    assert!(dendrogram_accuracy(&m, &[0; 4], 1).is_err());
    let err = top_split(&m, &[0, 7]).unwrap_err();
    assert_eq!(err, ClassifyError::IndexOutOfRange { what: "item", index: 7, len: 3 });
    assert!(err.to_string().contains("expected < 3"));
}
