//! The search tree `(V, E)` shared by RRT* and Laplacian-RRT*: node positions, parents,
//! children, cumulative costs, and cost propagation after a rewire.

/// Marker for "no parent" (the root).
pub const NO_PARENT: u32 = u32::MAX;

/// One vertex of the tree.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Node {
    /// Sampling-point index along the trajectory (Laplacian-RRT*), or the depth (RRT*).
    pub index: usize,
    /// Parent node or [`NO_PARENT`].
    pub parent: u32,
    /// Cost of the path from the root to this node.
    pub cost: f64,
    /// Version of the node's derived keys (bumped when its parent changes).
    pub stamp: u32,
}

/// The tree: `nodes[i]` with position `pos[i * m..(i + 1) * m]`.
#[derive(Debug, Clone)]
pub struct Tree {
    m: usize,
    pos: Vec<f64>,
    nodes: Vec<Node>,
    children: Vec<Vec<u32>>,
}

impl Tree {
    /// A tree with only the root at `root (m,)`.
    pub fn new(root: &[f64]) -> Self {
        Self {
            m: root.len(),
            pos: root.to_vec(),
            nodes: vec![Node { index: 0, parent: NO_PARENT, cost: 0.0, stamp: 0 }],
            children: vec![Vec::new()],
        }
    }

    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// Never empty (the root).
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Dimension.
    pub fn dim(&self) -> usize {
        self.m
    }

    /// Node `i`.
    pub fn node(&self, i: u32) -> &Node {
        &self.nodes[i as usize]
    }

    /// Position of node `i`.
    pub fn pos(&self, i: u32) -> &[f64] {
        &self.pos[i as usize * self.m..(i as usize + 1) * self.m]
    }

    /// All positions `(len, m)`.
    pub fn positions(&self) -> &[f64] {
        &self.pos
    }

    /// Parent of `i` (`None` at the root).
    pub fn parent(&self, i: u32) -> Option<u32> {
        let p = self.nodes[i as usize].parent;
        (p != NO_PARENT).then_some(p)
    }

    /// Children of `i`.
    pub fn children(&self, i: u32) -> &[u32] {
        &self.children[i as usize]
    }

    /// Adds a node and returns its id.
    pub fn add(&mut self, p: &[f64], index: usize, parent: u32, cost: f64) -> u32 {
        let id = self.nodes.len() as u32;
        self.pos.extend_from_slice(p);
        self.nodes.push(Node { index, parent, cost, stamp: 0 });
        self.children.push(Vec::new());
        self.children[parent as usize].push(id);
        id
    }

    /// Moves `child` under `new_parent` with cumulative cost `cost`, bumps its stamp. The
    /// descendants' costs are the caller's job ([`Tree::shift_subtree_costs`]).
    pub fn reparent(&mut self, child: u32, new_parent: u32, cost: f64) {
        let old = self.nodes[child as usize].parent;
        if old != NO_PARENT {
            let list = &mut self.children[old as usize];
            if let Some(k) = list.iter().position(|&c| c == child) {
                list.swap_remove(k);
            }
        }
        self.children[new_parent as usize].push(child);
        let n = &mut self.nodes[child as usize];
        n.parent = new_parent;
        n.cost = cost;
        n.stamp += 1;
    }

    /// Sets the cost of node `i` (no propagation).
    pub fn set_cost(&mut self, i: u32, cost: f64) {
        self.nodes[i as usize].cost = cost;
    }

    /// Adds `delta` to the cost of every descendant of `i` (not `i` itself), using `stack` as
    /// scratch.
    pub fn shift_subtree_costs(&mut self, i: u32, delta: f64, stack: &mut Vec<u32>) {
        stack.clear();
        stack.extend_from_slice(&self.children[i as usize]);
        while let Some(c) = stack.pop() {
            self.nodes[c as usize].cost += delta;
            stack.extend_from_slice(&self.children[c as usize]);
        }
    }

    /// Node ids from the root to `leaf`.
    pub fn path_to(&self, leaf: u32) -> Vec<u32> {
        let mut ids = vec![leaf];
        let mut cur = leaf;
        while let Some(p) = self.parent(cur) {
            ids.push(p);
            cur = p;
        }
        ids.reverse();
        ids
    }

    /// Parent id of every node (`-1` at the root), for plotting.
    pub fn parents(&self) -> Vec<i64> {
        self.nodes.iter().map(|n| if n.parent == NO_PARENT { -1 } else { n.parent as i64 }).collect()
    }
}
