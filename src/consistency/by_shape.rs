//! The frontier of a shortest-path search indexed by shape number, so that the scan of
//! [`super::PathTrees`] (which keeps, in increasing shape number, every shape *better* than its
//! pick) can jump from one replacement to the next instead of visiting every shape.

/// Reached, unsettled shapes and their (length, edges), in a segment tree over the shape
/// numbers whose every subtree keeps its shortest length and its fewest edges.
///
/// A question "the first shape after `p` that passes a test" descends only into subtrees whose
/// shortest length and fewest edges could pass it, and decides at the shapes themselves
/// exactly. The tests asked here pass a shape when its length is short enough, or short
/// enough and its edges few enough: a subtree where neither bound holds for its best values
/// holds no such shape.
#[derive(Debug)]
pub(super) struct ByShape {
    /// The number of leaves: a power of two, at least the number of shapes.
    leaves: usize,
    /// Node `k`'s shortest length (`k = 1` the root, `2k` and `2k + 1` its halves, leaf
    /// `leaves + v` shape `v`); infinite where the subtree holds no shape.
    length: Vec<f64>,
    /// Node `k`'s fewest edges; `u32::MAX` where the subtree holds no shape.
    hops: Vec<u32>,
}

impl ByShape {
    /// An empty frontier over `n` shapes.
    pub(super) fn new(n: usize) -> ByShape {
        let leaves = n.max(1).next_power_of_two();
        ByShape {
            leaves,
            length: vec![f64::INFINITY; 2 * leaves],
            hops: vec![u32::MAX; 2 * leaves],
        }
    }

    /// Puts shape `v` in at (`length`, `hops`), replacing what it had.
    ///
    /// # Complexity
    /// O(log n), less where an ancestor's bests do not change.
    pub(super) fn set(&mut self, v: usize, length: f64, hops: u32) {
        let mut k = self.leaves + v;
        self.length[k] = length;
        self.hops[k] = hops;
        while k > 1 {
            k /= 2;
            let l = self.length[2 * k].min(self.length[2 * k + 1]);
            let h = self.hops[2 * k].min(self.hops[2 * k + 1]);
            if l.to_bits() == self.length[k].to_bits() && h == self.hops[k] {
                break;
            }
            self.length[k] = l;
            self.hops[k] = h;
        }
    }

    /// Takes shape `v` out (nothing happens if it is not in).
    pub(super) fn clear(&mut self, v: usize) {
        if self.hops[self.leaves + v] != u32::MAX {
            self.set(v, f64::INFINITY, u32::MAX);
        }
    }

    /// The lowest-numbered shape at `from` or later whose length is at most `bound`.
    pub(super) fn first_within(&self, from: usize, bound: f64) -> Option<usize> {
        self.first(1, 0, self.leaves, from, &|l, _| l <= bound)
    }

    /// The lowest-numbered shape after `after` that is shorter than `shorter`, or at most
    /// `within` long with fewer than `fewer` edges.
    pub(super) fn first_better(
        &self,
        after: usize,
        shorter: f64,
        within: f64,
        fewer: u32,
    ) -> Option<usize> {
        self.first(1, 0, self.leaves, after + 1, &|l, h| {
            l < shorter || (l <= within && h < fewer)
        })
    }

    /// The first shape numbered `from` or later in node `k` (shapes `lo..hi`) that `test`
    /// passes. `test` applied to a subtree's shortest length and fewest edges must pass
    /// whenever it passes one of its shapes.
    fn first(
        &self,
        k: usize,
        lo: usize,
        hi: usize,
        from: usize,
        test: &impl Fn(f64, u32) -> bool,
    ) -> Option<usize> {
        if hi <= from || !test(self.length[k], self.hops[k]) {
            return None;
        }
        if k >= self.leaves {
            return Some(k - self.leaves);
        }
        let mid = (lo + hi) / 2;
        self.first(2 * k, lo, mid, from, test)
            .or_else(|| self.first(2 * k + 1, mid, hi, from, test))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The same questions answered by a pass over every shape.
    fn slow_first(
        shapes: &[Option<(f64, u32)>],
        from: usize,
        test: impl Fn(f64, u32) -> bool,
    ) -> Option<usize> {
        (from..shapes.len()).find(|&v| shapes[v].is_some_and(|(l, h)| test(l, h)))
    }

    #[test]
    fn answers_as_a_pass_over_every_shape() {
        let n = 37;
        let mut state = 7u64;
        let mut next = |m: u64| {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 33) % m
        };
        let mut tree = ByShape::new(n);
        let mut shapes: Vec<Option<(f64, u32)>> = vec![None; n];
        for step in 0..2000 {
            let v = next(n as u64) as usize;
            if next(3) == 0 {
                tree.clear(v);
                shapes[v] = None;
            } else {
                let (l, h) = (next(20) as f64 / 4.0, next(6) as u32);
                tree.set(v, l, h);
                shapes[v] = Some((l, h));
            }
            let from = next(n as u64) as usize;
            let (shorter, within, fewer) =
                (next(20) as f64 / 4.0, next(20) as f64 / 4.0, next(7) as u32);
            assert_eq!(
                tree.first_within(from, within),
                slow_first(&shapes, from, |l, _| l <= within),
                "step {step}"
            );
            assert_eq!(
                tree.first_better(from, shorter, within, fewer),
                slow_first(&shapes, from + 1, |l, h| l < shorter
                    || (l <= within && h < fewer)),
                "step {step}"
            );
        }
    }

    #[test]
    fn an_empty_frontier_has_nothing() {
        let mut tree = ByShape::new(5);
        assert_eq!(tree.first_within(0, f64::MAX), None);
        tree.set(3, 1.0, 2);
        assert_eq!(tree.first_within(0, 1.0), Some(3));
        assert_eq!(tree.first_within(4, 1.0), None);
        assert_eq!(tree.first_within(0, 0.5), None);
        assert_eq!(tree.first_better(0, 0.5, 1.0, 3), Some(3));
        assert_eq!(tree.first_better(0, 0.5, 1.0, 2), None);
        tree.clear(3);
        tree.clear(3);
        assert_eq!(tree.first_within(0, f64::MAX), None);
    }
}
