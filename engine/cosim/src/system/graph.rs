//! The connection graph: algebraic-loop detection and the Gauss-Seidel order.
//!
//! Nodes are variables (unit index, variable index); edges are the connections plus, inside
//! a unit, input -> output wherever the output depends directly on the input
//! (`depends_on`). A cycle is an algebraic loop, refused at load time; the Gauss-Seidel order
//! steps a unit with direct feedthrough after the units that feed it.

/// A connection between variables, by unit index and variable index.
#[derive(Clone, Copy, Debug)]
pub struct Edge {
    pub src_unit: usize,
    pub src_var: usize,
    pub dst_unit: usize,
    pub dst_var: usize,
}

/// Finds a cycle in the variable graph whose edges are the connections plus, inside each
/// unit, input -> output wherever the output depends directly on the input
/// (`feedthrough[u]` lists `(input_var, output_var)` pairs). Returns the cycle's nodes.
pub fn find_algebraic_loop(
    unit_count: usize,
    var_counts: &[usize],
    feedthrough: &[Vec<(usize, usize)>],
    edges: &[Edge],
) -> Option<Vec<(usize, usize)>> {
    let offset: Vec<usize> = var_counts
        .iter()
        .scan(0, |acc, &n| {
            let o = *acc;
            *acc += n;
            Some(o)
        })
        .collect();
    let n: usize = var_counts.iter().sum();
    let mut succ: Vec<Vec<usize>> = vec![Vec::new(); n];
    for e in edges {
        succ[offset[e.src_unit] + e.src_var].push(offset[e.dst_unit] + e.dst_var);
    }
    for u in 0..unit_count {
        for &(i, o) in &feedthrough[u] {
            succ[offset[u] + i].push(offset[u] + o);
        }
    }
    let node = |id: usize| -> (usize, usize) {
        let u = offset.partition_point(|&o| o <= id) - 1;
        (u, id - offset[u])
    };
    // Iterative DFS with colours: 0 = new, 1 = on stack, 2 = done.
    let mut colour = vec![0u8; n];
    let mut parent = vec![usize::MAX; n];
    for root in 0..n {
        if colour[root] != 0 {
            continue;
        }
        let mut stack = vec![(root, 0usize)];
        colour[root] = 1;
        while let Some(&mut (v, ref mut next)) = stack.last_mut() {
            if let Some(&w) = succ[v].get(*next) {
                *next += 1;
                match colour[w] {
                    0 => {
                        colour[w] = 1;
                        parent[w] = v;
                        stack.push((w, 0));
                    }
                    1 => {
                        let mut cycle = vec![w];
                        let mut x = v;
                        while x != w {
                            cycle.push(x);
                            x = parent[x];
                        }
                        cycle.push(w);
                        cycle.reverse();
                        return Some(cycle.into_iter().map(node).collect());
                    }
                    _ => {}
                }
            } else {
                colour[v] = 2;
                stack.pop();
            }
        }
    }
    None
}

/// Gauss-Seidel order: a unit whose outputs depend directly on an input comes after the
/// unit feeding that input (hard constraint); otherwise units with fewer unresolved
/// inputs come first, then declaration order.
pub fn gauss_seidel_order(unit_count: usize, edges: &[Edge], feeds_through: impl Fn(usize, usize) -> bool) -> Vec<usize> {
    let mut placed = vec![false; unit_count];
    let mut order = Vec::with_capacity(unit_count);
    while order.len() < unit_count {
        let pending_hard =
            |u: usize| edges.iter().any(|e| e.dst_unit == u && !placed[e.src_unit] && e.src_unit != u && feeds_through(u, e.dst_var));
        let pending_soft = |u: usize| edges.iter().filter(|e| e.dst_unit == u && !placed[e.src_unit] && e.src_unit != u).count();
        let candidates: Vec<usize> = (0..unit_count).filter(|&u| !placed[u] && !pending_hard(u)).collect();
        let pool = if candidates.is_empty() { (0..unit_count).filter(|&u| !placed[u]).collect() } else { candidates };
        let best = *pool.iter().min_by_key(|&&u| (pending_soft(u), u)).expect("pool is non-empty");
        placed[best] = true;
        order.push(best);
    }
    order
}

#[cfg(test)]
mod tests {
    use super::*;

    fn e(a: usize, av: usize, b: usize, bv: usize) -> Edge {
        Edge { src_unit: a, src_var: av, dst_unit: b, dst_var: bv }
    }

    #[test]
    fn feedthrough_ring_is_a_loop_and_delay_ring_is_not() {
        // Two units, var 0 = input u, var 1 = output y.
        let edges = [e(0, 1, 1, 0), e(1, 1, 0, 0)];
        let ft = vec![vec![(0, 1)], vec![(0, 1)]];
        let cycle = find_algebraic_loop(2, &[2, 2], &ft, &edges).expect("loop");
        assert_eq!(cycle.first(), cycle.last());
        assert_eq!(cycle.len(), 5);
        let one_ft = vec![vec![(0, 1)], vec![]];
        assert!(find_algebraic_loop(2, &[2, 2], &one_ft, &edges).is_none());
    }

    #[test]
    fn order_puts_feedthrough_consumers_after_their_sources() {
        // 0 -> 1 (1 feeds through), 1 -> 0 (0 does not).
        let edges = [e(0, 1, 1, 0), e(1, 1, 0, 0)];
        let order = gauss_seidel_order(2, &edges, |u, _| u == 1);
        assert_eq!(order, vec![0, 1]);
        let order = gauss_seidel_order(2, &edges, |u, _| u == 0);
        assert_eq!(order, vec![1, 0]);
    }
}
