//! The status of a plane sweep: the edges across the sweep line, bottom to top, for the
//! sweeps that look for crossings ([`super::find_crossing`], and the SVG reader's count of
//! crossings before a union).
//!
//! A sorted `Vec` moves every edge above an insertion, so n edges that all span the drawing
//! (a zigzag polyline of 200,000 rows took 5 s) cost O(n²); blocks bound each insertion or
//! removal by a block's size.

/// Blocks hold between `BLOCK / 2` and `BLOCK` edges after a split.
const BLOCK: usize = 128;

/// The edges across the sweep line, bottom to top, as a list of blocks: inserting or
/// removing moves at most a block's edges, and every edge knows its block, so finding an edge
/// never depends on comparisons that rounding may have made inconsistent.
pub(crate) struct Status {
    /// Blocks by id; ids in `free` are unused.
    blocks: Vec<Vec<u32>>,
    free: Vec<u32>,
    /// Block ids, bottom to top; no block in it is empty.
    order: Vec<u32>,
    /// Block id → its index in `order`.
    rank: Vec<usize>,
    /// Edge → the id of its block, while it is in the status.
    block_of: Vec<u32>,
}

impl Status {
    /// An empty status for edges numbered below `edges`.
    pub(crate) fn new(edges: usize) -> Status {
        Status {
            blocks: Vec::new(),
            free: Vec::new(),
            order: Vec::new(),
            rank: Vec::new(),
            block_of: vec![0; edges],
        }
    }

    fn new_block(&mut self, content: Vec<u32>) -> u32 {
        let id = match self.free.pop() {
            Some(id) => {
                self.blocks[id as usize] = content;
                id
            }
            None => {
                self.blocks.push(content);
                self.rank.push(0);
                (self.blocks.len() - 1) as u32
            }
        };
        for &e in &self.blocks[id as usize] {
            self.block_of[e as usize] = id;
        }
        id
    }

    fn renumber_from(&mut self, from: usize) {
        for (k, &id) in self.order.iter().enumerate().skip(from) {
            self.rank[id as usize] = k;
        }
    }

    /// Inserts `s` before the first edge for which `below` is false.
    pub(crate) fn insert(&mut self, s: u32, below: impl Fn(u32) -> bool) {
        if self.order.is_empty() {
            let id = self.new_block(vec![s]);
            self.order.push(id);
            self.renumber_from(0);
            return;
        }
        let last = self.order.len() - 1;
        let at = self
            .order
            .partition_point(|&id| below(*self.blocks[id as usize].last().expect("non-empty")))
            .min(last);
        let id = self.order[at];
        let block = &mut self.blocks[id as usize];
        let k = block.partition_point(|&e| below(e));
        block.insert(k, s);
        self.block_of[s as usize] = id;
        self.split_if_full(at);
    }

    /// Inserts `s` right above `anchor`, which is in the status.
    pub(crate) fn insert_above(&mut self, s: u32, anchor: u32) {
        let (at, k) = self.locate(anchor);
        let id = self.order[at];
        self.blocks[id as usize].insert(k + 1, s);
        self.block_of[s as usize] = id;
        self.split_if_full(at);
    }

    /// Splits the block at index `at` of `order` when it has grown past [`BLOCK`].
    fn split_if_full(&mut self, at: usize) {
        let id = self.order[at];
        if self.blocks[id as usize].len() > BLOCK {
            let upper = self.blocks[id as usize].split_off(BLOCK / 2);
            let new = self.new_block(upper);
            self.order.insert(at + 1, new);
            self.renumber_from(at + 1);
        }
    }

    /// Where `s` is: its block's index in `order` and its index in the block.
    fn locate(&self, s: u32) -> (usize, usize) {
        let id = self.block_of[s as usize];
        let block = &self.blocks[id as usize];
        let k = block
            .iter()
            .position(|&e| e == s)
            .expect("an edge in the status is in its block");
        (self.rank[id as usize], k)
    }

    /// The edges just below and just above position (`at`, `k`), which may be one past the
    /// end of its block.
    fn around(&self, at: usize, k: usize, gap: bool) -> (Option<u32>, Option<u32>) {
        let block = &self.blocks[self.order[at] as usize];
        let below = if k > 0 {
            Some(block[k - 1])
        } else if at > 0 {
            self.blocks[self.order[at - 1] as usize].last().copied()
        } else {
            None
        };
        let next = if gap { k } else { k + 1 };
        let above = if next < block.len() {
            Some(block[next])
        } else if at + 1 < self.order.len() {
            self.blocks[self.order[at + 1] as usize].first().copied()
        } else {
            None
        };
        (below, above)
    }

    pub(crate) fn neighbours(&self, s: u32) -> (Option<u32>, Option<u32>) {
        let (at, k) = self.locate(s);
        self.around(at, k, false)
    }

    /// Removes `s`; returns the edges that were just below and just above it.
    pub(crate) fn remove(&mut self, s: u32) -> (Option<u32>, Option<u32>) {
        let (at, k) = self.locate(s);
        let id = self.order[at];
        self.blocks[id as usize].remove(k);
        if self.blocks[id as usize].is_empty() {
            self.order.remove(at);
            self.free.push(id);
            self.renumber_from(at);
            // The edges on either side are now the ends of the neighbouring blocks.
            let below = at
                .checked_sub(1)
                .and_then(|b| self.blocks[self.order[b] as usize].last().copied());
            let above = self
                .order
                .get(at)
                .and_then(|&b| self.blocks[b as usize].first().copied());
            return (below, above);
        }
        self.around(at, k, true)
    }
}
