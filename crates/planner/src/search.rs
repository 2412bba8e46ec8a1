//! The shared search machinery: the 8-connected move set, the cost of a move (paper eq. 1
//! with the rules' directional costs), reusable flat search buffers and the best-first loop
//! that Dijkstra, A* and the improved A* all run with different heuristics (functions of a
//! cell's row and column).
//!
//! # Cost model
//! A move from cell `i` into its 8-neighbour `j`, of length `len` metres and bearing `θ`
//! (degrees clockwise from the grid's up, measured in metres), costs
//!
//! ```text
//! len × w(j) × factor(j) × lane_factor(lane(j), θ)
//! ```
//!
//! (see [`encroute_grid::costs`]): `w` the safety weight when the search is weighted (else
//! 1), `factor` and `lane` the grid's [`RuleCosts`](encroute_grid::RuleCosts), the lane
//! factor 1 outside lanes. A move that runs more than 90° (plus [`LANE_CROSSING_SLACK_DEG`](encroute_grid::costs::LANE_CROSSING_SLACK_DEG)) off the traffic of a lane in `i` or
//! in `j` is not made (COLREG Rule 10 b: never against a lane). The cost depends on the
//! direction, so the graph is directed; every cost is still at least
//! `min_factor × len`, so the Euclidean distance times
//! [`min_factor`](encroute_grid::RuleCosts::min_factor) stays consistent, and
//! [`best_first`] scales every heuristic by it. Each search is then exact for this model: a
//! consistent heuristic closes every cell at its optimal cost on a directed graph as on an
//! undirected one. A grid without rule costs runs a loop without them (one branch per
//! search, not per move).
//!
//! # Memory
//! Per cell the search keeps an `f64` g-cost whose sign bit is the closed flag (8 bytes) and a
//! `u32` parent (4 bytes): **12 bytes per cell**. Costs are never negative, so a closed cell
//! stores `−g`: the test "does this move improve the neighbour" (`g_new < g[j]`) fails for a
//! closed neighbour by itself, and the hot loop reads one array per neighbour instead of two. On top of that come the open list
//! (a 4-ary heap, 16 bytes per queued entry) and the list of touched cells (4 bytes per touched cell), both
//! proportional to the cells the search reaches, not to the grid.
//! [`SearchSpace::memory_bytes`] reports the current total.

use encroute_grid::{lane_factor, safety_weight, NavGrid, RuleCosts};

/// Parent value of a cell without parent (the start, or not reached).
pub(crate) const NO_PARENT: u32 = u32::MAX >> 1;
/// Top bit of a parent entry, free for a search's own flag (Lazy Theta*: the straight segment
/// from the parent is assumed, not yet checked).
pub(crate) const PARENT_FLAG: u32 = 1 << 31;
/// The largest number of cells a search can handle (indices must fit in 31 bits).
pub const MAX_CELLS: usize = NO_PARENT as usize;

/// A path found by a search on the grid.
#[derive(Debug, Clone, PartialEq)]
pub struct GridPath {
    /// Flat cell indices from start to goal. For grid searches every cell of the path (each
    /// step to an 8-neighbour); for any-angle searches the turning points.
    pub cells: Vec<u32>,
    /// The search objective of the path: metres, weighted by the safety weights when the
    /// search ran with weights.
    pub cost: f64,
    /// Number of cells expanded (closed) by the search, the paper's "nodes traversed".
    pub expanded: usize,
}

/// An open-list entry: the open list pops the smallest `f`, then the smallest `h` (the
/// deepest node), then the smallest index. Costs are non-negative, so their IEEE bit patterns
/// order like the numbers: the whole order is one `u128` comparison
/// (`f` bits · `h` as `f32` bits · index), total and branch-free, so every search is
/// deterministic.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub(crate) struct Entry(u128);

impl Entry {
    #[inline]
    pub(crate) fn new(f: f64, h: f64, index: usize) -> Self {
        Self(
            (u128::from(f.to_bits()) << 64)
                | (u128::from((h as f32).to_bits()) << 32)
                | (index as u128 & 0xFFFF_FFFF),
        )
    }

    #[inline]
    pub(crate) fn index(&self) -> usize {
        (self.0 & 0xFFFF_FFFF) as usize
    }

    /// The `f` the entry was queued with.
    #[inline]
    pub(crate) fn f(&self) -> f64 {
        f64::from_bits((self.0 >> 64) as u64)
    }
}

/// A 4-ary min-heap of [`Entry`]s: shallower than a binary heap, its four children share a
/// cache line, and the smallest of four is picked without branches.
#[derive(Debug, Default)]
struct Heap4 {
    items: Vec<Entry>,
}

impl Heap4 {
    #[inline]
    pub(crate) fn clear(&mut self) {
        self.items.clear();
    }

    fn capacity(&self) -> usize {
        self.items.capacity()
    }

    #[inline]
    fn push(&mut self, e: Entry) {
        let mut at = self.items.len();
        self.items.push(e);
        while at > 0 {
            let up = (at - 1) / 4;
            let parent = self.items[up];
            if parent <= e {
                break;
            }
            self.items[at] = parent;
            at = up;
        }
        self.items[at] = e;
    }

    #[inline]
    fn pop(&mut self) -> Option<Entry> {
        let top = *self.items.first()?;
        // cannot fail: the list is not empty
        let last = self.items.pop().unwrap_or(top);
        let n = self.items.len();
        if n == 0 {
            return Some(top);
        }
        let mut at = 0;
        loop {
            let first = 4 * at + 1;
            let (best, best_e) = if let Some(c) = self.items.get(first..first + 4) {
                let (i01, e01) = if c[1] < c[0] { (1, c[1]) } else { (0, c[0]) };
                let (i23, e23) = if c[3] < c[2] { (3, c[3]) } else { (2, c[2]) };
                if e23 < e01 {
                    (first + i23, e23)
                } else {
                    (first + i01, e01)
                }
            } else if first < n {
                let mut best = first;
                let mut best_e = self.items[first];
                for k in first + 1..n {
                    if self.items[k] < best_e {
                        best = k;
                        best_e = self.items[k];
                    }
                }
                (best, best_e)
            } else {
                break;
            };
            if best_e >= last {
                break;
            }
            self.items[at] = best_e;
            at = best;
        }
        self.items[at] = last;
        Some(top)
    }
}

/// Number of bucket slots in the ring of the open list (a power of two).
const RING: u64 = 4096;
/// End of a ring slot's list of nodes.
const NIL: u32 = u32::MAX;

/// The open list: an exact priority queue of [`Entry`]s shaped for best-first search.
///
/// Entries are grouped in buckets of `f` width `Δ` (`bucket = ⌊f / Δ⌋`). Only the current
/// bucket is a heap; the buckets after it, up to `RING`, are unsorted lists in a ring, and
/// farther ones share one unsorted overflow vector. The ring's lists are threaded through one
/// pool of nodes with a free list, so the ring holds memory for the entries it holds at once
/// (a few thousand), not for the most each of its slots ever held. A bucket becomes the heap when the search
/// reaches it, so pops sift through a few dozen entries instead of the thousands a single
/// heap holds (the heap was two thirds of the search's instructions).
///
/// The order is exactly that of one heap of all entries: every entry outside the current
/// heap lies in a later bucket, hence has a larger `f`. An `f` below the current bucket
/// (rounding, or the non-monotone `f` of Theta*) simply joins the current heap.
#[derive(Debug)]
pub(crate) struct OpenList {
    /// `1 / Δ`.
    inv_width: f64,
    /// Every entry of `cur` lies in a bucket ≤ `cur_bucket`; every other entry in a later one.
    cur_bucket: u64,
    cur: Heap4,
    /// First node of slot `b % RING`, which lists the entries of bucket `b`,
    /// `cur_bucket < b < cur_bucket + RING` (`NIL` when empty).
    heads: Vec<u32>,
    /// The pool of ring nodes: an entry each, and the next node of its slot (or of the free
    /// list).
    entries: Vec<Entry>,
    next: Vec<u32>,
    /// First free node of the pool (`NIL` when none).
    free: u32,
    /// Number of entries in the ring.
    ring_len: usize,
    /// Entries of buckets from `cur_bucket + RING` on (at the time they were pushed).
    far: Vec<Entry>,
    /// Smallest bucket in `far` (`u64::MAX` when empty).
    far_min: u64,
}

impl Default for OpenList {
    fn default() -> Self {
        Self {
            inv_width: 1.0,
            cur_bucket: 0,
            cur: Heap4::default(),
            heads: vec![NIL; RING as usize],
            entries: Vec::new(),
            next: Vec::new(),
            free: NIL,
            ring_len: 0,
            far: Vec::new(),
            far_min: u64::MAX,
        }
    }
}

impl OpenList {
    /// Empties the list and sets the bucket width `Δ` (units of `f`). Any positive width
    /// gives the same order; a width near the typical rise of `f` between pops is fastest.
    pub(crate) fn reset(&mut self, width: f64) {
        self.cur.clear();
        if self.ring_len > 0 {
            self.heads.fill(NIL);
        }
        self.entries.clear();
        self.next.clear();
        self.free = NIL;
        self.ring_len = 0;
        self.far.clear();
        self.far_min = u64::MAX;
        self.cur_bucket = 0;
        self.inv_width = if width > 0.0 && width.is_finite() {
            1.0 / width
        } else {
            1.0
        };
    }

    /// Bytes held by the list's buffers.
    pub(crate) fn memory_bytes(&self) -> usize {
        (self.cur.capacity() + self.entries.capacity() + self.far.capacity())
            * std::mem::size_of::<Entry>()
            + (self.next.capacity() + self.heads.capacity()) * std::mem::size_of::<u32>()
    }

    #[inline]
    fn bucket(&self, e: Entry) -> u64 {
        // f ≥ 0; the cast saturates for huge values and infinity.
        (e.f() * self.inv_width) as u64
    }

    #[inline]
    pub(crate) fn push(&mut self, e: Entry) {
        let b = self.bucket(e);
        self.place(e, b);
    }

    #[inline]
    fn place(&mut self, e: Entry, b: u64) {
        if b <= self.cur_bucket {
            self.cur.push(e);
        } else if b - self.cur_bucket < RING && self.entries.len() < NIL as usize {
            let slot = (b % RING) as usize;
            // cannot fail: slots are below RING, the length of `heads`; node indices come
            // from the pool or are its new last node
            let node = if self.free != NIL {
                let node = self.free;
                self.free = self.next[node as usize];
                self.entries[node as usize] = e;
                self.next[node as usize] = self.heads[slot];
                node
            } else {
                self.entries.push(e);
                self.next.push(self.heads[slot]);
                (self.entries.len() - 1) as u32
            };
            self.heads[slot] = node;
            self.ring_len += 1;
        } else {
            self.far.push(e);
            self.far_min = self.far_min.min(b);
        }
    }

    /// Pops the smallest entry. Entries that `dead` reports (their cell was closed since they
    /// were queued, so the search would skip them) may be dropped, unseen, when their bucket
    /// comes up instead of being sifted through the heap.
    #[inline]
    pub(crate) fn pop(&mut self, dead: impl Fn(usize) -> bool) -> Option<Entry> {
        loop {
            if let Some(e) = self.cur.pop() {
                return Some(e);
            }
            if self.ring_len == 0 && self.far.is_empty() {
                return None;
            }
            self.advance(&dead);
        }
    }

    /// Makes the next non-empty bucket the current heap (the current heap is empty), leaving
    /// out the entries `dead` reports.
    #[cold]
    fn advance(&mut self, dead: &impl Fn(usize) -> bool) {
        let next = if self.ring_len > 0 {
            // A non-empty slot lies within RING − 1 steps; stop early at the overflow's first
            // bucket, whose entries must come before later ones.
            let mut b = self.cur_bucket + 1;
            while b < self.far_min && self.heads[(b % RING) as usize] == NIL {
                b += 1;
            }
            b
        } else {
            self.far_min
        };
        self.cur_bucket = next;
        let slot = (next % RING) as usize;
        let mut node = std::mem::replace(&mut self.heads[slot], NIL);
        while node != NIL {
            let n = node as usize;
            let e = self.entries[n];
            if !dead(e.index()) {
                self.cur.push(e);
            }
            node = std::mem::replace(&mut self.next[n], self.free);
            self.free = n as u32;
            self.ring_len -= 1;
        }
        if next >= self.far_min {
            let far = std::mem::take(&mut self.far);
            self.far_min = u64::MAX;
            for &e in &far {
                let b = self.bucket(e);
                self.place(e, b);
            }
            if self.far.is_empty() {
                // Keep the larger buffer for the next overflow.
                self.far = far;
                self.far.clear();
            }
        }
    }
}

/// Reusable search buffers for one grid size: g-costs with closed flags, parents, the open
/// list and the touched-cell list. Reusing one `SearchSpace` across searches avoids
/// allocating and clearing per search: only the cells the previous search touched are reset.
#[derive(Debug, Default)]
pub struct SearchSpace {
    pub(crate) g: Vec<f64>,
    pub(crate) parent: Vec<u32>,
    pub(crate) heap: OpenList,
    pub(crate) touched: Vec<u32>,
    /// The fast search's arrival directions (a bit per move), sized on its first use; it
    /// writes a cell's byte whenever it first reaches it, so nothing is reset.
    pub(crate) dirs: Vec<u8>,
}

impl SearchSpace {
    /// Empty buffers; they grow to the grid on first use.
    pub fn new() -> Self {
        Self::default()
    }

    /// Buffers sized for `grid`.
    pub fn for_grid(grid: &NavGrid) -> Self {
        let mut s = Self::new();
        s.prepare(grid.len(), 1.0);
        s
    }

    /// Number of cells the last search reached (queued, expanded, or recorded by the fast
    /// search's runs).
    pub fn reached(&self) -> usize {
        self.touched.len()
    }

    /// Bytes currently held by the buffers (capacity, not length).
    pub fn memory_bytes(&self) -> usize {
        self.g.capacity() * std::mem::size_of::<f64>()
            + self.parent.capacity() * std::mem::size_of::<u32>()
            + self.heap.memory_bytes()
            + self.touched.capacity() * std::mem::size_of::<u32>()
            + self.dirs.capacity()
    }

    /// Resets what the previous search touched and sizes the buffers for `n` cells; `step`
    /// is the typical rise of `f` between pops (the open list's bucket width).
    pub(crate) fn prepare(&mut self, n: usize, step: f64) {
        if self.g.len() != n {
            self.g.clear();
            self.g.resize(n, f64::INFINITY);
            self.parent.clear();
            self.parent.resize(n, NO_PARENT);
        } else {
            for &t in &self.touched {
                let t = t as usize;
                // cannot fail: touched cells were indices of this grid
                self.g[t] = f64::INFINITY;
                self.parent[t] = NO_PARENT;
            }
        }
        self.touched.clear();
        self.heap.reset(step);
    }

    /// Marks a cell as reached with cost `g` from `parent`.
    #[inline]
    pub(crate) fn reach(&mut self, j: usize, g: f64, parent: u32) {
        if self.g[j] == f64::INFINITY {
            self.touched.push(j as u32);
        }
        self.g[j] = g;
        self.parent[j] = parent;
    }

    /// True when the cell has been expanded (its stored cost is negated, `−0.0` included).
    #[inline]
    pub(crate) fn is_closed(&self, j: usize) -> bool {
        self.g[j].is_sign_negative()
    }

    /// Marks a reached cell as expanded.
    #[inline]
    pub(crate) fn close(&mut self, j: usize) {
        self.g[j] = -self.g[j];
    }

    /// The cost of the best path found to a cell so far (infinity when not reached).
    #[inline]
    pub(crate) fn cost(&self, j: usize) -> f64 {
        self.g[j].abs()
    }

    /// The path from the start to `goal` by following parents.
    pub(crate) fn trace(&self, goal: usize) -> Vec<u32> {
        let mut cells = vec![goal as u32];
        let mut at = goal;
        loop {
            let p = self.parent[at] & !PARENT_FLAG;
            if p == NO_PARENT {
                break;
            }
            cells.push(p);
            at = p as usize;
        }
        cells.reverse();
        cells
    }
}

/// Metric geometry of the 8 moves on a grid: index offsets and lengths in metres.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Moves {
    pub(crate) width: usize,
    pub(crate) height: usize,
    /// Cell width (west–east) in metres.
    pub(crate) dx: f64,
    /// Cell height (south–north) in metres.
    pub(crate) dy: f64,
    /// Diagonal length in metres.
    pub(crate) dd: f64,
    /// The safety weight by number of blocked neighbours (paper eq. 1).
    pub(crate) weight_of_count: [f64; 9],
    /// The bearing of each move of [`for_each_move`](Self::for_each_move), in its order
    /// (N, S, W, E, NW, NE, SW, SE): degrees clockwise from the grid's up, in metres.
    pub(crate) bearing: [f64; 8],
}

/// Row and column steps of the 8 moves, in the order of [`Moves::bearing`].
pub(crate) const STEPS: [(i64, i64); 8] = [
    (-1, 0),
    (1, 0),
    (0, -1),
    (0, 1),
    (-1, -1),
    (-1, 1),
    (1, -1),
    (1, 1),
];

/// The bearing (degrees clockwise from up, 0..360) of a displacement of `dcol` columns and
/// `drow` rows (south) on cells `dx` × `dy` metres.
#[inline]
pub(crate) fn bearing_deg(dx: f64, dy: f64, dcol: f64, drow: f64) -> f64 {
    (dcol * dx).atan2(-drow * dy).to_degrees().rem_euclid(360.0)
}

impl Moves {
    pub(crate) fn new(grid: &NavGrid) -> Self {
        let (dx, dy) = grid.cell_size_m();
        let mut weight_of_count = [1.0; 9];
        for (n, w) in weight_of_count.iter_mut().enumerate() {
            *w = f64::from(safety_weight(n as u8));
        }
        Self {
            width: grid.width() as usize,
            height: grid.height() as usize,
            dx,
            dy,
            dd: dx.hypot(dy),
            weight_of_count,
            bearing: STEPS.map(|(dr, dc)| bearing_deg(dx, dy, dc as f64, dr as f64)),
        }
    }

    /// The index (into [`bearing`](Self::bearing)) of the move of `dr` rows and `dc` columns,
    /// when it is one of the 8.
    pub(crate) fn dir_of(dr: i64, dc: i64) -> Option<usize> {
        STEPS.iter().position(|&s| s == (dr, dc))
    }

    /// The rules' factor on the move of direction `dir` from `i` into `j` (see the module
    /// doc): `factor(j) × lane_factor(lane(j), bearing)`, `None` when the move runs against
    /// the traffic of a lane in `i` or in `j`.
    #[inline]
    pub(crate) fn rule_factor(
        &self,
        costs: &RuleCosts,
        i: usize,
        j: usize,
        dir: usize,
    ) -> Option<f64> {
        let b = self.bearing.get(dir).copied().unwrap_or(0.0);
        if let Some(l) = costs.lane(i) {
            lane_factor(f64::from(l), b)?;
        }
        let lane = match costs.lane(j) {
            Some(l) => lane_factor(f64::from(l), b)?,
            None => 1.0,
        };
        Some(f64::from(costs.factor(j)) * lane)
    }

    /// The factor on each metre of a segment of bearing `b` inside cell `k`: its cost factor
    /// times its lane factor, `None` against the cell's lane.
    #[inline]
    pub(crate) fn cell_factor(costs: &RuleCosts, k: usize, b: f64) -> Option<f64> {
        let lane = match costs.lane(k) {
            Some(l) => lane_factor(f64::from(l), b)?,
            None => 1.0,
        };
        Some(f64::from(costs.factor(k)) * lane)
    }

    /// The bearing of the segment between the centres of cells `a` and `b`.
    #[inline]
    pub(crate) fn bearing_between(&self, a: usize, b: usize) -> f64 {
        let w = self.width;
        let dc = (b % w) as f64 - (a % w) as f64;
        let dr = (b / w) as f64 - (a / w) as f64;
        bearing_deg(self.dx, self.dy, dc, dr)
    }

    /// The cost of a move of `len` metres and direction `dir` from `i` into `j` under the
    /// full model (see the module doc); `None` when it runs against a lane.
    #[inline]
    pub(crate) fn move_cost(
        &self,
        grid: &NavGrid,
        weighted: bool,
        (i, j, dir): (usize, usize, usize),
        len: f64,
    ) -> Option<f64> {
        let base = if weighted {
            len * self.weight(grid, j)
        } else {
            len
        };
        let costs = grid.rule_costs();
        if costs.is_none() {
            return Some(base);
        }
        Some(base * self.rule_factor(costs, i, j, dir)?)
    }

    /// The open list's bucket width for searches on this grid: 1/256 of the shorter
    /// cell side (measured fastest of 1/16 to 1/1024 on US4MD81M: a handful of pops per bucket).
    pub(crate) fn bucket_width(&self) -> f64 {
        self.dx.min(self.dy) / 256.0
    }

    /// Weight of a free cell: the paper's safety weight, or the grid's custom weight.
    #[inline]
    pub(crate) fn weight(&self, grid: &NavGrid, j: usize) -> f64 {
        match grid.custom_weights() {
            None => self.weight_of_count[usize::from(grid.blocked_neighbours(j).min(8))],
            Some(w) => w.get(j).map_or(f64::INFINITY, |&w| f64::from(w)),
        }
    }

    /// Metric position of a cell centre: metres east and south of the grid's north-west
    /// corner.
    #[inline]
    pub(crate) fn pos(&self, i: usize) -> (f64, f64) {
        self.pos_rc(i / self.width, i % self.width)
    }

    /// Metric position of the centre of the cell at row `r`, column `c`.
    #[inline]
    pub(crate) fn pos_rc(&self, r: usize, c: usize) -> (f64, f64) {
        ((c as f64 + 0.5) * self.dx, (r as f64 + 0.5) * self.dy)
    }

    /// Metric distance between two cell centres.
    #[inline]
    pub(crate) fn dist(&self, a: usize, b: usize) -> f64 {
        let (ax, ay) = self.pos(a);
        let (bx, by) = self.pos(b);
        ((ax - bx) * (ax - bx) + (ay - by) * (ay - by)).sqrt()
    }

    /// Calls `f(j, row, col, length_m, dir)` for every 8-neighbour `j` (at `row`, `col`) of `i`
    /// that is free and reachable without cutting the corner of a blocked cell (a diagonal
    /// move needs both orthogonal neighbours free); `dir` indexes [`bearing`](Self::bearing).
    #[inline(always)]
    pub(crate) fn for_each_move(
        &self,
        grid: &NavGrid,
        i: usize,
        mut f: impl FnMut(usize, usize, usize, f64, usize),
    ) {
        let w = self.width;
        let r = i / w;
        let c = i % w;
        let n = r > 0 && !grid.is_blocked(i - w);
        let s = r + 1 < self.height && !grid.is_blocked(i + w);
        let west = c > 0 && !grid.is_blocked(i - 1);
        let east = c + 1 < w && !grid.is_blocked(i + 1);
        if n {
            f(i - w, r - 1, c, self.dy, 0);
        }
        if s {
            f(i + w, r + 1, c, self.dy, 1);
        }
        if west {
            f(i - 1, r, c - 1, self.dx, 2);
        }
        if east {
            f(i + 1, r, c + 1, self.dx, 3);
        }
        if n && west && !grid.is_blocked(i - w - 1) {
            f(i - w - 1, r - 1, c - 1, self.dd, 4);
        }
        if n && east && !grid.is_blocked(i - w + 1) {
            f(i - w + 1, r - 1, c + 1, self.dd, 5);
        }
        if s && west && !grid.is_blocked(i + w - 1) {
            f(i + w - 1, r + 1, c - 1, self.dd, 6);
        }
        if s && east && !grid.is_blocked(i + w + 1) {
            f(i + w + 1, r + 1, c + 1, self.dd, 7);
        }
    }
}

/// The best-first loop shared by Dijkstra (`h = 0`), A* and the improved A*, open to a
/// caller's own heuristic: expands cells in order of `f = g + h`, never reopens a closed cell,
/// stops when the goal is closed. `h(row, col)` estimates the remaining distance from that
/// cell in metres; the loop multiplies it by the grid's
/// [`min_factor`](encroute_grid::RuleCosts::min_factor) (1 without rule costs), so a
/// distance heuristic stays admissible when some cells cost less than their length.
///
/// Moves cost as the [module](self) says (paper eq. 1 times the rules' directional costs;
/// the weight of `j` only when `weighted`). With a consistent heuristic (all heuristics of
/// this crate are: each is 1-Lipschitz in metres and every move costs at least `min_factor`
/// times its length) the returned cost is optimal; with one that is admissible but not
/// consistent it may exceed the optimum, since closed cells are not reopened.
pub fn best_first(
    grid: &NavGrid,
    space: &mut SearchSpace,
    start: usize,
    goal: usize,
    weighted: bool,
    h: impl Fn(usize, usize) -> f64,
) -> Option<GridPath> {
    if grid.len() > MAX_CELLS || start >= grid.len() || goal >= grid.len() {
        return None;
    }
    if grid.is_blocked(start) || grid.is_blocked(goal) {
        return None;
    }
    let moves = Moves::new(grid);
    let costs = grid.rule_costs();
    if costs.is_none() {
        let cost = |_: usize, j: usize, _: usize, len: f64| {
            Some(if weighted {
                len * moves.weight(grid, j)
            } else {
                len
            })
        };
        return run(grid, space, (start, goal), &moves, h, cost);
    }
    let m = f64::from(costs.min_factor());
    let cost = |i: usize, j: usize, dir: usize, len: f64| {
        let base = if weighted {
            len * moves.weight(grid, j)
        } else {
            len
        };
        Some(base * moves.rule_factor(costs, i, j, dir)?)
    };
    run(grid, space, (start, goal), &moves, |r, c| m * h(r, c), cost)
}

/// The loop of [`best_first`] with the move cost `cost(i, j, dir, len)` (`None`: no move).
#[inline(always)]
fn run(
    grid: &NavGrid,
    space: &mut SearchSpace,
    (start, goal): (usize, usize),
    moves: &Moves,
    h: impl Fn(usize, usize) -> f64,
    cost: impl Fn(usize, usize, usize, f64) -> Option<f64>,
) -> Option<GridPath> {
    space.prepare(grid.len(), moves.bucket_width());
    space.reach(start, 0.0, NO_PARENT);
    let h0 = h(start / moves.width, start % moves.width);
    space.heap.push(Entry::new(h0, h0, start));
    let mut expanded = 0usize;
    while let Some(e) = space.heap.pop(|j| space.g[j].is_sign_negative()) {
        let i = e.index();
        if space.is_closed(i) {
            continue;
        }
        let gi = space.g[i];
        space.close(i);
        expanded += 1;
        if i == goal {
            return Some(GridPath {
                cells: space.trace(goal),
                cost: gi,
                expanded,
            });
        }
        moves.for_each_move(grid, i, |j, rj, cj, len, dir| {
            let Some(c) = cost(i, j, dir, len) else {
                return;
            };
            let ng = gi + c;
            // A closed cell already has its optimal cost (consistent heuristic); its stored
            // cost is negative, so the test fails for it whatever the rounding.
            if ng < space.g[j] {
                space.reach(j, ng, i as u32);
                let hj = h(rj, cj);
                space.heap.push(Entry::new(ng + hj, hj, j));
            }
        });
    }
    None
}

/// The cost of a grid path under the grid-search cost model (the [module](self)'s: paper
/// eq. 1, the weight of the cell moved into only when `weighted`, times the rules'
/// directional costs). Returns infinity when the path enters a blocked cell, makes a move
/// that is not between 8-neighbours or cuts a blocked corner, or runs against a lane.
pub fn grid_path_cost(grid: &NavGrid, cells: &[u32], weighted: bool) -> f64 {
    let moves = Moves::new(grid);
    let mut total = 0.0;
    for pair in cells.windows(2) {
        match step_cost(grid, &moves, (pair[0] as usize, pair[1] as usize), weighted) {
            Some(c) => total += c,
            None => return f64::INFINITY,
        }
    }
    total
}

/// The cost of the one move `a` → `b` of a grid path, `None` when it is not a move.
fn step_cost(grid: &NavGrid, moves: &Moves, (a, b): (usize, usize), weighted: bool) -> Option<f64> {
    if a >= grid.len() || b >= grid.len() || grid.is_blocked(a) || grid.is_blocked(b) {
        return None;
    }
    let w = moves.width as i64;
    let (ra, ca) = ((a / moves.width) as i64, (a % moves.width) as i64);
    let (rb, cb) = ((b / moves.width) as i64, (b % moves.width) as i64);
    let (dr, dc) = (rb - ra, cb - ca);
    let dir = Moves::dir_of(dr, dc)?;
    let len = match (dr.abs(), dc.abs()) {
        (0, 1) => moves.dx,
        (1, 0) => moves.dy,
        _ => {
            let side1 = (ra * w + cb) as usize;
            let side2 = (rb * w + ca) as usize;
            if grid.is_blocked(side1) || grid.is_blocked(side2) {
                return None;
            }
            moves.dd
        }
    };
    moves.move_cost(grid, weighted, (a, b, dir), len)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// One step of an open-list workout: push an entry with this `f` (and a tie value), or pop.
    #[derive(Debug, Clone)]
    enum Op {
        Push(f64, f64),
        Pop,
    }

    fn op() -> impl Strategy<Value = Op> {
        prop_oneof![
            // Small steps around the current bucket, big jumps past the ring, exact ties.
            3 => (0.0f64..50.0, 0.0f64..10.0).prop_map(|(f, h)| Op::Push(f, h)),
            1 => (0.0f64..1e7, 0.0f64..10.0).prop_map(|(f, h)| Op::Push(f, h)),
            1 => (0u8..4).prop_map(|k| Op::Push(f64::from(k), 1.0)),
            1 => Just(Op::Push(f64::INFINITY, 0.0)),
            3 => Just(Op::Pop),
        ]
    }

    proptest! {
        #[test]
        fn open_list_pops_in_the_order_of_one_heap(
            ops in proptest::collection::vec(op(), 1..400),
            width in prop_oneof![Just(0.05), Just(1.0), Just(7.5), Just(0.0), Just(f64::NAN)],
        ) {
            let mut list = OpenList::default();
            // Reuse after a reset must not see old entries.
            list.push(Entry::new(3.0, 0.0, 99));
            list.reset(width);
            let mut reference = std::collections::BinaryHeap::new();
            let mut next = 0usize;
            for op in ops {
                match op {
                    Op::Push(f, h) => {
                        let e = Entry::new(f, h, next);
                        next += 1;
                        list.push(e);
                        reference.push(std::cmp::Reverse(e));
                    }
                    Op::Pop => {
                        prop_assert_eq!(list.pop(|_| false), reference.pop().map(|r| r.0));
                    }
                }
            }
            while let Some(std::cmp::Reverse(e)) = reference.pop() {
                prop_assert_eq!(list.pop(|_| false), Some(e));
            }
            prop_assert_eq!(list.pop(|_| false), None);
        }

        #[test]
        fn open_list_may_drop_dead_entries_but_keeps_the_order_of_the_others(
            fs in proptest::collection::vec(0.0f64..100.0, 1..300),
        ) {
            // Entries whose index is a multiple of 3 are "dead": they may be dropped, the
            // others must all come out, in the order of one heap.
            let dead = |i: usize| i % 3 == 0;
            let mut list = OpenList::default();
            list.reset(0.5);
            let mut want: Vec<Entry> = Vec::new();
            for (i, &f) in fs.iter().enumerate() {
                let e = Entry::new(f, 0.0, i);
                list.push(e);
                if !dead(i) {
                    want.push(e);
                }
            }
            want.sort();
            let mut got = Vec::new();
            while let Some(e) = list.pop(dead) {
                got.push(e);
            }
            prop_assert!(got.windows(2).all(|w| w[0] <= w[1]), "out of order");
            got.retain(|e| !dead(e.index()));
            prop_assert_eq!(got, want);
        }
    }
}
