//! The small program every field in this module runs: a tree of min, max and negation over
//! leaf distances, kept both as an arena (for interval passes and pruning) and as postfix
//! code for a stack machine (for sampling).
//!
//! Union is min, intersection max, difference `max(a, −b, −c, …)` (Keeter 2020, §2: the
//! same min/max "tape" that Fidget and libfive evaluate and simplify). The arena lists
//! children before parents; the code is its depth-first post-order with two fusions that
//! keep the stack shallow and the loop tight: a leaf that is not the first child of a min
//! or max is folded into the parent as `MinLeaf`/`MaxLeaf`, and a negated leaf under a max
//! as `MaxNegLeaf`. The stack depth is then the nesting depth of the tree, not its width.
//! Pure arithmetic: nothing here knows about geometry, files, the language, ray tracing or
//! rendering.

use smallvec::SmallVec;

/// A node of the min/max tree. Leaves index the field's leaf table.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum TNode {
    Leaf(u32),
    Min(Vec<u32>),
    Max(Vec<u32>),
    Neg(u32),
}

impl TNode {
    /// `a − b − c …` as `max(a, −b, −c, …)`: pushes the negations of the subtrahends
    /// (indices into `nodes`) and returns the max node over the minuend and them.
    pub(crate) fn difference(
        nodes: &mut Vec<TNode>,
        minuend: u32,
        subtrahends: impl Iterator<Item = u32>,
    ) -> TNode {
        let mut kids = vec![minuend];
        for s in subtrahends {
            nodes.push(TNode::Neg(s));
            kids.push(nodes.len() as u32 - 1);
        }
        TNode::Max(kids)
    }

    pub(crate) fn children(&self) -> &[u32] {
        match self {
            TNode::Leaf(_) => &[],
            TNode::Min(c) | TNode::Max(c) => c,
            TNode::Neg(c) => std::slice::from_ref(c),
        }
    }
}

/// One instruction of the stack machine.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Op {
    /// Push the leaf's value.
    Leaf(u32),
    /// `top = min(top, leaf)`.
    MinLeaf(u32),
    /// `top = max(top, leaf)`.
    MaxLeaf(u32),
    /// `top = max(top, −leaf)`.
    MaxNegLeaf(u32),
    /// Pop b: `top = min(top, b)`.
    Min,
    /// Pop b: `top = max(top, b)`.
    Max,
    /// `top = −top`.
    Neg,
}

/// What the machine computes with: distances, or ranges of distances over a box.
pub(crate) trait Value: Copy {
    fn min(self, other: Self) -> Self;
    fn max(self, other: Self) -> Self;
    fn neg(self) -> Self;
}

impl Value for f64 {
    #[inline]
    fn min(self, other: f64) -> f64 {
        f64::min(self, other)
    }
    #[inline]
    fn max(self, other: f64) -> f64 {
        f64::max(self, other)
    }
    #[inline]
    fn neg(self) -> f64 {
        -self
    }
}

/// Runs postfix code; `None` for empty code.
#[inline]
pub(crate) fn run<T: Value>(code: &[Op], mut leaf: impl FnMut(u32) -> T) -> Option<T> {
    let mut stack: SmallVec<[T; 16]> = SmallVec::new();
    for op in code {
        match *op {
            Op::Leaf(i) => stack.push(leaf(i)),
            Op::MinLeaf(i) => {
                let v = leaf(i);
                if let Some(t) = stack.last_mut() {
                    *t = t.min(v);
                }
            }
            Op::MaxLeaf(i) => {
                let v = leaf(i);
                if let Some(t) = stack.last_mut() {
                    *t = t.max(v);
                }
            }
            Op::MaxNegLeaf(i) => {
                let v = leaf(i).neg();
                if let Some(t) = stack.last_mut() {
                    *t = t.max(v);
                }
            }
            Op::Min | Op::Max => {
                if let Some(b) = stack.pop()
                    && let Some(top) = stack.last_mut()
                {
                    *top = if *op == Op::Min {
                        top.min(b)
                    } else {
                        top.max(b)
                    };
                }
            }
            Op::Neg => {
                if let Some(t) = stack.last_mut() {
                    *t = t.neg();
                }
            }
        }
    }
    stack.pop()
}

/// Points evaluated together by [`run_block`].
pub(crate) const BLOCK: usize = 64;

/// Runs postfix code over a block of up to [`BLOCK`] points at once: `leaf(i, out)` fills
/// `out` with leaf i's values at the block's points, and the combining instructions loop
/// over the block (one dispatch per instruction and block, not per point). Writes
/// `+∞` for empty code.
pub(crate) fn run_block(
    code: &[Op],
    out: &mut [f64],
    stack: &mut Vec<[f64; BLOCK]>,
    mut leaf: impl FnMut(u32, &mut [f64]),
) {
    let n = out.len();
    debug_assert!(n <= BLOCK);
    stack.clear();
    let mut tmp = [0.0; BLOCK];
    for op in code {
        match *op {
            Op::Leaf(i) => {
                stack.push([0.0; BLOCK]);
                if let Some(t) = stack.last_mut() {
                    leaf(i, &mut t[..n]);
                }
            }
            Op::MinLeaf(i) | Op::MaxLeaf(i) | Op::MaxNegLeaf(i) => {
                leaf(i, &mut tmp[..n]);
                if let Some(t) = stack.last_mut() {
                    let (t, v) = (&mut t[..n], &tmp[..n]);
                    match *op {
                        Op::MinLeaf(_) => t.iter_mut().zip(v).for_each(|(a, b)| *a = a.min(*b)),
                        Op::MaxLeaf(_) => t.iter_mut().zip(v).for_each(|(a, b)| *a = a.max(*b)),
                        _ => t.iter_mut().zip(v).for_each(|(a, b)| *a = a.max(-*b)),
                    }
                }
            }
            Op::Min | Op::Max => {
                if let Some(b) = stack.pop()
                    && let Some(t) = stack.last_mut()
                {
                    let it = t[..n].iter_mut().zip(&b[..n]);
                    if *op == Op::Min {
                        it.for_each(|(a, b)| *a = a.min(*b));
                    } else {
                        it.for_each(|(a, b)| *a = a.max(*b));
                    }
                }
            }
            Op::Neg => {
                if let Some(t) = stack.last_mut() {
                    t[..n].iter_mut().for_each(|a| *a = -*a);
                }
            }
        }
    }
    match stack.pop() {
        Some(t) => out.copy_from_slice(&t[..n]),
        None => out.fill(f64::INFINITY),
    }
}

/// Compiled code, and for each arena node the range of code that computes it on its own
/// (`None` for a leaf fused into its parent's instruction).
pub(crate) struct Compiled {
    pub(crate) code: Vec<Op>,
    pub(crate) ranges: Vec<Option<(u32, u32)>>,
}

/// Compiles the subtree of `root` to postfix code (iteratively: no recursion on depth).
pub(crate) fn compile(nodes: &[TNode], root: u32) -> Compiled {
    enum Task {
        Visit(u32),
        End(u32),
        Emit(Op),
    }
    let mut code = Vec::new();
    let mut ranges = vec![None; nodes.len()];
    let mut starts = vec![0u32; nodes.len()];
    let mut tasks = vec![Task::Visit(root)];
    let mut todo: Vec<Task> = Vec::new();
    while let Some(task) = tasks.pop() {
        match task {
            Task::Emit(op) => code.push(op),
            Task::End(n) => ranges[n as usize] = Some((starts[n as usize], code.len() as u32)),
            Task::Visit(n) => {
                starts[n as usize] = code.len() as u32;
                todo.clear();
                match &nodes[n as usize] {
                    TNode::Leaf(l) => todo.push(Task::Emit(Op::Leaf(*l))),
                    TNode::Neg(c) => {
                        todo.push(Task::Visit(*c));
                        todo.push(Task::Emit(Op::Neg));
                    }
                    TNode::Min(cs) | TNode::Max(cs) => {
                        let is_min = matches!(nodes[n as usize], TNode::Min(_));
                        for (k, &c) in cs.iter().enumerate() {
                            let fused = match (&nodes[c as usize], k) {
                                (_, 0) => None,
                                (TNode::Leaf(l), _) => Some(if is_min {
                                    Op::MinLeaf(*l)
                                } else {
                                    Op::MaxLeaf(*l)
                                }),
                                (TNode::Neg(g), _) if !is_min => match nodes[*g as usize] {
                                    TNode::Leaf(l) => Some(Op::MaxNegLeaf(l)),
                                    _ => None,
                                },
                                _ => None,
                            };
                            match fused {
                                Some(op) => todo.push(Task::Emit(op)),
                                None => {
                                    todo.push(Task::Visit(c));
                                    if k > 0 {
                                        todo.push(Task::Emit(if is_min {
                                            Op::Min
                                        } else {
                                            Op::Max
                                        }));
                                    }
                                }
                            }
                        }
                    }
                }
                todo.push(Task::End(n));
                tasks.extend(todo.drain(..).rev());
            }
        }
    }
    Compiled { code, ranges }
}

/// The nodes reachable from `root` in depth-first post-order (each once), without
/// recursion: children come before their parents.
pub(crate) fn post_order(root: u32, children: impl Fn(u32) -> Vec<u32>, len: usize) -> Vec<u32> {
    let mut done = vec![false; len];
    let mut out = Vec::new();
    let mut stack = vec![(root, false)];
    while let Some((id, expanded)) = stack.pop() {
        if done[id as usize] {
            continue;
        }
        if expanded {
            done[id as usize] = true;
            out.push(id);
            continue;
        }
        stack.push((id, true));
        for c in children(id).into_iter().rev() {
            stack.push((c, false));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn leafval(i: u32) -> f64 {
        [3.0, -1.0, 2.0, 5.0][i as usize]
    }

    #[test]
    fn fused_code_matches_the_tree() {
        // max(min(l0, l1, l2), −l3, −min(l0, l2))
        let nodes = vec![
            TNode::Leaf(0),
            TNode::Leaf(1),
            TNode::Leaf(2),
            TNode::Min(vec![0, 1, 2]),
            TNode::Leaf(3),
            TNode::Neg(4),
            TNode::Leaf(0),
            TNode::Leaf(2),
            TNode::Min(vec![6, 7]),
            TNode::Neg(8),
            TNode::Max(vec![3, 5, 9]),
        ];
        let c = compile(&nodes, 10);
        assert_eq!(
            c.code,
            vec![
                Op::Leaf(0),
                Op::MinLeaf(1),
                Op::MinLeaf(2),
                Op::MaxNegLeaf(3),
                Op::Leaf(0),
                Op::MinLeaf(2),
                Op::Neg,
                Op::Max
            ]
        );
        let want = (-1f64).max(-5.0).max(-(2f64));
        assert_eq!(run(&c.code, leafval), Some(want));
        let (s, e) = c.ranges[8].unwrap();
        assert_eq!(run(&c.code[s as usize..e as usize], leafval), Some(2.0));
        assert_eq!(c.ranges[1], None);
        assert_eq!(run::<f64>(&[], leafval), None);
        // The block machine agrees, point by point.
        let mut out = [0.0; 3];
        let mut stack = Vec::new();
        run_block(&c.code, &mut out, &mut stack, |i, o| {
            o.iter_mut()
                .enumerate()
                .for_each(|(k, v)| *v = leafval(i) * (k + 1) as f64)
        });
        for (k, v) in out.iter().enumerate() {
            let s = (k + 1) as f64;
            assert_eq!(Some(*v), run(&c.code, |i| leafval(i) * s));
        }
    }
}
