//! The dendrogram criterion of Table 3.10: for every pair of classes, the samples of both
//! are clustered by group-average agglomerative clustering (UPGMA); the pair counts as
//! correctly classified when the top level of the dendrogram separates the two classes
//! exactly. Distances are symmetrized as `(D_ij + D_ji) / 2`, since `l_f` is not symmetric.

use super::matrix::{DistanceMatrix, check_labels};
use crate::error::{ClassifyError, Result};

/// The two clusters joined by the last merge of group-average agglomerative clustering of
/// `items` (indices into `matrix`), each sorted. With fewer than 2 items the second is
/// empty. Fails with [`ClassifyError::IndexOutOfRange`] for an item `>= matrix.n`.
pub fn top_split(matrix: &DistanceMatrix, items: &[usize]) -> Result<(Vec<usize>, Vec<usize>)> {
    if let Some(&index) = items.iter().find(|&&i| i >= matrix.n) {
        return Err(ClassifyError::IndexOutOfRange { what: "item", index, len: matrix.n });
    }
    let dist = |a: usize, b: usize| 0.5 * (matrix.get(a, b) + matrix.get(b, a));
    let mut clusters: Vec<Vec<usize>> = items.iter().map(|&i| vec![i]).collect();
    let linkage = |x: &[usize], y: &[usize]| -> f64 {
        x.iter().flat_map(|&a| y.iter().map(move |&b| dist(a, b))).sum::<f64>() / (x.len() * y.len()) as f64
    };
    while clusters.len() > 2 {
        let mut best = (f64::INFINITY, 0, 1);
        for i in 0..clusters.len() {
            for j in i + 1..clusters.len() {
                let l = linkage(&clusters[i], &clusters[j]);
                if l < best.0 {
                    best = (l, i, j);
                }
            }
        }
        let merged = clusters.swap_remove(best.2);
        clusters[best.1].extend(merged);
    }
    let mut second = clusters.pop().unwrap_or_default();
    let mut first = clusters.pop().unwrap_or_default();
    first.sort_unstable();
    second.sort_unstable();
    Ok((first, second))
}

/// Share of class pairs `(c1, c2)`, `c1 < c2 < n_classes`, whose top dendrogram split
/// equals the class partition. Fails unless there is one label per item.
pub fn dendrogram_accuracy(matrix: &DistanceMatrix, labels: &[usize], n_classes: usize) -> Result<f64> {
    check_labels(matrix, labels)?;
    let mut pairs = 0usize;
    let mut correct = 0usize;
    for c1 in 0..n_classes {
        for c2 in c1 + 1..n_classes {
            let items: Vec<usize> = (0..labels.len()).filter(|&i| labels[i] == c1 || labels[i] == c2).collect();
            if items.len() < 2 {
                continue;
            }
            pairs += 1;
            let (a, b) = top_split(matrix, &items)?;
            let pure = |s: &[usize]| s.iter().all(|&i| labels[i] == labels[s[0]]);
            if !a.is_empty() && !b.is_empty() && pure(&a) && pure(&b) && labels[a[0]] != labels[b[0]] {
                correct += 1;
            }
        }
    }
    Ok(correct as f64 / pairs.max(1) as f64)
}
