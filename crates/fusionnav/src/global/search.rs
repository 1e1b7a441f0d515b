//! The one grid search core shared by the grid planners: the reusable search workspace, its
//! open lists, the terrain a search steps on, and the search loop (`SearchCore`, with the
//! problem passed in as closures and the open list ordered by an [`OpenPolicy`]).
//!
//! A [`SearchWorkspace`] holds, for every search *state* (a cell for the conventional A*, a
//! `(cell, incoming direction)` pair for a direction-aware search, or anything else numbered
//! `0..states`), its best cost `g`, its parent state and a generation stamp, in one flat array
//! sized to the largest query seen so far. Each query bumps a `u32` generation counter instead of
//! clearing the array, so starting a query costs O(1) (amortised), and no node ever allocates or
//! hashes.
//!
//! The open list inside it is a 4-ary min-heap whose 16-byte entries carry their own key
//! (`f`, then the larger `g` first, then the smaller state index: a total, deterministic order,
//! compared as one integer). Decrease-key is done by *lazy deletion*: an improved state is pushed
//! again, and [`SearchWorkspace::pop`] drops the entries of states that are closed by then.
//!
//! **Why entries carry their keys.** A heap whose comparisons read `g[state]` from the mutable
//! cost array breaks its own invariant the moment a queued state's `g` decreases: the entry sits
//! where its *old* key put it, so the heap can hand out a state that is not the minimum. The
//! search still finds *a* path, but not always the shortest: on Moving AI maze maps about 1% of the
//! queries come back `2 - sqrt(2)` cells too long (one straight-straight detour instead of a
//! diagonal). Entries that own their keys never move under the heap's feet.
//!
//! ```
//! use fusionnav::global::search::{SearchWorkspace, NO_PARENT};
//! // A tiny line graph 0 - 1 - 2 with unit edges, searched with Dijkstra's order.
//! let mut ws = SearchWorkspace::new(3);
//! ws.set(0, 0.0, NO_PARENT);
//! ws.push(0, 0.0, 0.0);
//! while let Some(e) = ws.pop() {
//!     ws.close(e.state);
//!     if e.state == 2 {
//!         break;
//!     }
//!     for next in [e.state.wrapping_sub(1), e.state + 1] {
//!         if next < 3 {
//!             ws.relax(next, e.g + 1.0, e.state, || 0.0);
//!         }
//!     }
//! }
//! let mut path = Vec::new();
//! ws.path_to(2, &mut path);
//! assert_eq!(path, vec![0, 1, 2]);
//! assert_eq!(ws.g(2), 2.0);
//!
//! // The next query reuses the arrays: nothing from the last one is visible.
//! ws.begin_query(5);
//! assert_eq!(ws.g(2), f64::INFINITY);
//! assert!(!ws.is_closed(2));
//! ```

use super::limits::{Budget, LimitHit};
use super::SearchStats;
use crate::grid::costmap::{INSCRIBED_INFLATED_OBSTACLE, MAX_NON_OBSTACLE, NO_INFORMATION};
use crate::grid::{
    Cell, CellState, Costmap, DiagonalRule, Direction, OccupancyGrid, UnknownPolicy,
};

/// Cost of a straight step inside the search (fixed point, see
/// [`astar`](super::astar)'s module docs).
pub const UNIT: f64 = 67_108_864.0;
/// Cost of a diagonal step inside the search: `round(sqrt(2) * UNIT)`.
pub const DIAG_UNITS: f64 = 94_906_266.0;

/// The parent of a root state (the start).
pub const NO_PARENT: u32 = u32::MAX;

/// The index offset of a step in each direction of [`Direction::ALL`] on a grid `width` cells
/// wide (row-major, y up: north is `+width`).
#[inline]
pub fn step_offsets(width: u32) -> [i64; 8] {
    Direction::ALL.map(|d| {
        let (dx, dy) = d.delta();
        dy as i64 * width as i64 + dx as i64
    })
}

/// Per cell, the steps the grid allows from it: bit `d` is set when the step in direction
/// `Direction::from_index(d)` stays inside the grid, enters a passable cell and, if diagonal,
/// obeys `rule` (exactly [`OccupancyGrid::step`]). Built once per grid, it answers a search's
/// "which neighbours can I enter" with one byte instead of eight cell reads and their bounds
/// checks. Blocked cells get the steps out of them too (a search never expands them).
///
/// ```
/// use fusionnav::global::search::move_masks;
/// use fusionnav::grid::{Cell, CellState, DiagonalRule, OccupancyGrid};
/// let mut grid = OccupancyGrid::new(3, 2, 1.0).unwrap();
/// grid.set(Cell::new(1, 1), CellState::Occupied);
/// let m = move_masks(&grid, DiagonalRule::NoCornerCutting);
/// assert_eq!(m[grid.index(Cell::new(0, 0))], 0b0000_0101); // E and N; NE is blocked
/// assert_eq!(m[grid.index(Cell::new(1, 0))], 0b0001_0001); // E and W; NE and NW would cut the corner
/// ```
pub fn move_masks(grid: &OccupancyGrid, rule: DiagonalRule) -> Vec<u8> {
    let (w, h) = (grid.width() as i64, grid.height() as i64);
    let blocked = grid.blocked_mask();
    let free =
        |x: i64, y: i64| x >= 0 && y >= 0 && x < w && y < h && !blocked[(y * w + x) as usize];
    let mut masks = vec![0u8; grid.len()];
    for y in 0..h {
        for x in 0..w {
            masks[(y * w + x) as usize] = mask_at(&free, x, y, rule);
        }
    }
    masks
}

/// [`move_masks`] brought up to date after the cells `changed` of `grid` changed state: the
/// masks of those cells and of their eight neighbours (the only ones a cell's state enters)
/// are recomputed. Equal to a fresh `move_masks(grid, rule)` (tested).
pub fn update_move_masks(
    masks: &mut [u8],
    grid: &OccupancyGrid,
    rule: DiagonalRule,
    changed: &[Cell],
) {
    let (w, h) = (grid.width() as i64, grid.height() as i64);
    let free = |x: i64, y: i64| {
        x >= 0 && y >= 0 && x < w && y < h && !grid.is_blocked(Cell::new(x as u32, y as u32))
    };
    for c in changed {
        for y in (c.y as i64 - 1).max(0)..=(c.y as i64 + 1).min(h - 1) {
            for x in (c.x as i64 - 1).max(0)..=(c.x as i64 + 1).min(w - 1) {
                if let Some(m) = masks.get_mut((y * w + x) as usize) {
                    *m = mask_at(&free, x, y, rule);
                }
            }
        }
    }
}

/// The allowed steps from cell (`x`, `y`) (see [`move_masks`]), `free` telling passable cells.
#[inline]
fn mask_at(free: &impl Fn(i64, i64) -> bool, x: i64, y: i64, rule: DiagonalRule) -> u8 {
    // The four straight neighbours: E, N, W, S.
    let side = [
        free(x + 1, y),
        free(x, y + 1),
        free(x - 1, y),
        free(x, y - 1),
    ];
    let mut m = 0u8;
    for (d, dir) in Direction::ALL.into_iter().enumerate() {
        let (dx, dy) = dir.delta();
        let passable = if d % 2 == 1 {
            // Direction d lies between the straight ones d - 1 and d + 1.
            rule.allows(side[d / 2], side[(d / 2 + 1) % 4]) && free(x + dx as i64, y + dy as i64)
        } else {
            side[d / 2]
        };
        m |= u8::from(passable) << d;
    }
    m
}

/// What the workspace keeps per state: 16 bytes, so one cache line holds four.
#[derive(Clone, Copy, Debug, Default)]
struct Record {
    /// Best cost found so far, valid when `stamp >= generation`.
    g: f64,
    /// Parent state of that best cost.
    parent: u32,
    /// `< generation`: untouched this query; `== generation`: reached (open);
    /// `== generation + 1`: closed.
    stamp: u32,
}

/// Search state of every node, reused across queries (see the [module docs](self)).
#[derive(Clone, Debug)]
pub struct SearchWorkspace {
    records: Vec<Record>,
    /// States in use by the current query.
    states: usize,
    /// Even; bumped by 2 per query.
    generation: u32,
    open: OpenList,
}

impl Default for SearchWorkspace {
    fn default() -> Self {
        Self::new(0)
    }
}

impl SearchWorkspace {
    /// A workspace for `states` states, ready for a first query (no need to call
    /// [`begin_query`](Self::begin_query) before it).
    pub fn new(states: usize) -> Self {
        Self {
            records: vec![Record::default(); states],
            states,
            generation: 2,
            open: OpenList::default(),
        }
    }

    /// Starts a new query over states `0..states`: forgets every cost, parent and closed mark of
    /// the last query and empties the open list, in O(1) unless the arrays must grow (or, once
    /// every four billion queries, when the generation counter wraps and the stamps are reset).
    pub fn begin_query(&mut self, states: usize) {
        if self.records.len() < states {
            self.records.resize(states, Record::default());
        }
        self.states = states;
        self.open.clear();
        if self.generation >= u32::MAX - 3 {
            for r in &mut self.records {
                r.stamp = 0;
            }
            self.generation = 2;
        } else {
            self.generation += 2;
        }
    }

    /// Number of states of the current query.
    pub fn states(&self) -> usize {
        self.states
    }

    /// Best cost found so far for `state` in this query, `f64::INFINITY` if not reached.
    ///
    /// States are indices below [`states`](Self::states); larger ones panic.
    #[inline]
    pub fn g(&self, state: u32) -> f64 {
        let r = &self.records[state as usize];
        if r.stamp >= self.generation {
            r.g
        } else {
            f64::INFINITY
        }
    }

    /// Parent of `state` on its best known path, `None` for a root or an unreached state.
    #[inline]
    pub fn parent(&self, state: u32) -> Option<u32> {
        let r = &self.records[state as usize];
        (r.stamp >= self.generation && r.parent != NO_PARENT).then_some(r.parent)
    }

    /// Whether `state` has been reached (given a cost) in this query.
    #[inline]
    pub fn is_reached(&self, state: u32) -> bool {
        self.records[state as usize].stamp >= self.generation
    }

    /// Records cost `g` and `parent` ([`NO_PARENT`] for a root) for `state` and marks it open,
    /// re-opening it if it was closed. Does not touch the open list: follow with
    /// [`push`](Self::push).
    #[inline]
    pub fn set(&mut self, state: u32, g: f64, parent: u32) {
        self.records[state as usize] = Record {
            g,
            parent,
            stamp: self.generation,
        };
    }

    /// Marks `state` closed (expanded). It keeps its cost and parent.
    #[inline]
    pub fn close(&mut self, state: u32) {
        self.records[state as usize].stamp = self.generation + 1;
    }

    /// Whether `state` has been closed in this query.
    #[inline]
    pub fn is_closed(&self, state: u32) -> bool {
        self.records[state as usize].stamp == self.generation + 1
    }

    /// Records `g` and `parent` for `state` if it is not closed and `g` beats its best cost;
    /// returns whether it did. The caller then pushes the state (onto this open list with
    /// [`push`](Self::push), or onto a queue of its own). For searches whose heuristic is
    /// consistent, so that closed states are final.
    #[inline]
    pub fn improve(&mut self, state: u32, g: f64, parent: u32) -> bool {
        let generation = self.generation;
        let r = &mut self.records[state as usize];
        let better = r.stamp < generation || (r.stamp == generation && g < r.g);
        if better {
            *r = Record {
                g,
                parent,
                stamp: generation,
            };
        }
        better
    }

    /// [`improve`](Self::improve), then on success [`push`](Self::push) with key `g + h()`;
    /// returns whether it pushed. `h` is only called when the push happens.
    #[inline]
    pub fn relax(&mut self, state: u32, g: f64, parent: u32, h: impl FnOnce() -> f64) -> bool {
        let better = self.improve(state, g, parent);
        if better {
            self.push(state, g, g + h());
        }
        better
    }

    /// Pushes `state` onto the open list with cost `g` and key `f`. `g` must be the cost just
    /// recorded with [`set`](Self::set), or the entry is stale at once and [`pop`](Self::pop)
    /// skips it.
    #[inline]
    pub fn push(&mut self, state: u32, g: f64, f: f64) {
        self.open.push(f, g, state);
    }

    /// Takes the open entry that comes first (smallest `f`, then larger `g`, then smaller
    /// state) whose state is not closed, dropping entries of closed states on the way; the
    /// returned `g` is the state's best cost now. Does not close the state.
    ///
    /// An entry whose state has since been improved is *stale*. When the estimate `f - g`
    /// depends on the state alone (as for every heuristic here), the improved entry has a
    /// smaller `f` and comes off first, and closing the state then drops the stale one. (Were a
    /// stale entry served first, its state would be expanded with its current, better cost: the
    /// search stays correct.)
    #[inline]
    pub fn pop(&mut self) -> Option<OpenEntry> {
        while let Some((f, state)) = self.open.pop() {
            let r = &self.records[state as usize];
            if r.stamp == self.generation {
                return Some(OpenEntry { f, g: r.g, state });
            }
        }
        None
    }

    /// Entries on the open list, stale ones included.
    pub fn open_len(&self) -> usize {
        self.open.len()
    }

    /// Writes the states from the root to `state` (both included) into `out`, replacing its
    /// contents. Empty if `state` was not reached. Stops after [`states`](Self::states) steps, so
    /// a parent cycle (impossible when costs are positive) cannot hang it.
    pub fn path_to(&self, state: u32, out: &mut Vec<u32>) {
        out.clear();
        if !self.is_reached(state) {
            return;
        }
        let mut s = state;
        out.push(s);
        while let Some(p) = self.parent(s) {
            if out.len() > self.states {
                break;
            }
            out.push(p);
            s = p;
        }
        out.reverse();
    }
}

/// An entry taken off the open list by [`SearchWorkspace::pop`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OpenEntry {
    /// The priority it was pushed with: `g + h` for A*, `g` for Dijkstra.
    pub f: f64,
    /// The state's best cost at the time of the pop.
    pub g: f64,
    /// The state.
    pub state: u32,
}

/// A heap entry in 16 bytes: the bits of a non-negative `f64` order as the numbers do, so the
/// whole key `(f, larger g first, smaller state)` compares as one `u128`: two instructions, no
/// branch (a mispredicted branch per heap level would be most of the cost of a pop).
#[derive(Clone, Copy, Debug)]
struct Slot {
    /// `f.to_bits()`.
    f: u64,
    /// High half: `!(g as f32).to_bits()`, so larger `g` sorts first (to `f32` precision: this
    /// is only the tie-break); low half: the state.
    tie: u64,
}

impl Slot {
    #[inline]
    fn new(f: f64, g: f64, state: u32) -> Self {
        // `+ 0.0` turns -0.0 into 0.0, whose bits are the smallest.
        let g32 = (g + 0.0) as f32;
        Self {
            f: (f + 0.0).to_bits(),
            tie: (!g32.to_bits() as u64) << 32 | state as u64,
        }
    }

    #[inline]
    fn key(&self) -> u128 {
        (self.f as u128) << 64 | self.tie as u128
    }

    #[inline]
    fn precedes(&self, other: &Slot) -> bool {
        self.key() < other.key()
    }
}

/// Children per heap node: a 4-ary heap is half as deep as a binary one, and a node's four
/// 16-byte children fill one or two cache lines.
const ARITY: usize = 4;

/// The open list: a 4-ary min-heap of slots that carry their own keys (see the
/// [module docs](self)), and in front of it at most one slot that precedes every slot of the
/// heap. A search that heads for its goal usually pushes the next node to expand last: that slot
/// then never enters the heap (a push and a pop saved), and the order in which slots come off is
/// the same as without it. Nothing here knows about staleness.
#[derive(Clone, Debug, Default)]
struct OpenList {
    heap: Vec<Slot>,
    /// Precedes every slot of `heap`.
    first: Option<Slot>,
}

impl OpenList {
    fn len(&self) -> usize {
        self.heap.len() + usize::from(self.first.is_some())
    }

    fn clear(&mut self) {
        self.heap.clear();
        self.first = None;
    }

    #[inline]
    fn push(&mut self, f: f64, g: f64, state: u32) {
        let slot = Slot::new(f, g, state);
        match self.first {
            Some(first) if slot.precedes(&first) => {
                self.first = Some(slot);
                self.heap_push(first);
            }
            Some(_) => self.heap_push(slot),
            None if self.heap.first().is_none_or(|top| slot.precedes(top)) => {
                self.first = Some(slot);
            }
            None => self.heap_push(slot),
        }
    }

    /// Removes the first slot; returns its `f` and state.
    #[inline]
    fn pop(&mut self) -> Option<(f64, u32)> {
        let slot = match self.first.take() {
            Some(first) => first,
            None => self.heap_pop()?,
        };
        Some((f64::from_bits(slot.f), slot.tie as u32))
    }

    #[inline]
    fn heap_push(&mut self, slot: Slot) {
        let mut hole = self.heap.len();
        self.heap.push(slot);
        // Sift up, moving parents down into the hole.
        while hole > 0 {
            let parent = (hole - 1) / ARITY;
            let p = self.heap[parent];
            if !slot.precedes(&p) {
                break;
            }
            self.heap[hole] = p;
            hole = parent;
        }
        self.heap[hole] = slot;
    }

    /// Removes the heap's first slot.
    ///
    /// Moves the hole from the root down to a leaf along the preceding children, then sifts the
    /// last slot up from there: the last slot usually belongs near the bottom, so this does
    /// fewer comparisons than the textbook sift-down.
    #[inline]
    fn heap_pop(&mut self) -> Option<Slot> {
        let last = self.heap.pop()?;
        let top = match self.heap.first() {
            Some(&top) => top,
            None => last,
        };
        let heap = &mut self.heap[..];
        let len = heap.len();
        if len > 0 {
            let mut hole = 0;
            loop {
                let first = ARITY * hole + 1;
                if first + ARITY > len {
                    break;
                }
                let best = first + best_of_four(&heap[first..first + ARITY]);
                heap[hole] = heap[best];
                hole = best;
            }
            let first = ARITY * hole + 1;
            if first < len {
                let mut best = first;
                for i in first + 1..len {
                    if heap[i].precedes(&heap[best]) {
                        best = i;
                    }
                }
                heap[hole] = heap[best];
                hole = best;
            }
            while hole > 0 {
                let parent = (hole - 1) / ARITY;
                let p = heap[parent];
                if !last.precedes(&p) {
                    break;
                }
                heap[hole] = p;
                hole = parent;
            }
            heap[hole] = last;
        }
        Some(top)
    }
}

/// Index of the slot that precedes the other three, without branches.
#[inline]
fn best_of_four(c: &[Slot]) -> usize {
    let a = c[1].precedes(&c[0]) as usize;
    let b = 2 + c[3].precedes(&c[2]) as usize;
    if c[b].precedes(&c[a]) {
        b
    } else {
        a
    }
}

/// A monotone priority queue (a radix heap) for integer keys that never fall below the last key
/// popped: true of `f` in an A* with a consistent heuristic and exact integer costs (such as the
/// conventional A*'s fixed-point octile search). Push is an append; pop moves entries down at most
/// once per bit of the key range, with sequential memory access. Entries with equal keys come off
/// last-in first-out (the most recently reached, usually the deepest, first). Stale entries are
/// the caller's business, as with the heap.
///
/// ```
/// use fusionnav::global::search::RadixQueue;
/// let mut q = RadixQueue::default();
/// q.push(5, 1);
/// q.push(3, 2);
/// q.push(5, 3);
/// assert_eq!(q.pop(), Some((3, 2)));
/// q.push(4, 4); // not below 3, the last key popped
/// let rest: Vec<(u64, u32)> = std::iter::from_fn(|| q.pop()).collect();
/// assert_eq!(rest, vec![(4, 4), (5, 3), (5, 1)]);
/// ```
#[derive(Clone, Debug)]
pub struct RadixQueue {
    /// Bucket `b > 0` holds keys whose highest bit differing from `last` is bit `b - 1`;
    /// bucket 0 holds keys equal to `last`.
    buckets: Vec<Vec<(u64, u32)>>,
    last: u64,
    len: usize,
}

impl Default for RadixQueue {
    fn default() -> Self {
        Self {
            buckets: vec![Vec::new(); 65],
            last: 0,
            len: 0,
        }
    }
}

impl RadixQueue {
    /// Removes every entry (keeping the allocations) and resets the last key to 0.
    pub fn clear(&mut self) {
        for b in &mut self.buckets {
            b.clear();
        }
        self.last = 0;
        self.len = 0;
    }

    /// Number of entries.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether the queue is empty.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    #[inline]
    fn bucket(last: u64, key: u64) -> usize {
        (64 - (key ^ last).leading_zeros()) as usize
    }

    /// Adds `state` with `key`. A key below the last key popped breaks monotonicity and is
    /// raised to it (so the queue stays valid; the entry then comes off early).
    #[inline]
    pub fn push(&mut self, key: u64, state: u32) {
        let key = key.max(self.last);
        self.buckets[Self::bucket(self.last, key)].push((key, state));
        self.len += 1;
    }

    /// Removes an entry of least key.
    #[inline]
    pub fn pop(&mut self) -> Option<(u64, u32)> {
        if self.buckets[0].is_empty() {
            let i = self.buckets.iter().position(|b| !b.is_empty())?;
            let mut moved = std::mem::take(&mut self.buckets[i]);
            let min = moved.iter().map(|e| e.0).min().unwrap_or(self.last);
            self.last = min;
            // Every entry of bucket i lands in a lower bucket relative to the new `last`.
            for &e in &moved {
                self.buckets[Self::bucket(min, e.0)].push(e);
            }
            moved.clear();
            self.buckets[i] = moved;
        }
        let e = self.buckets[0].pop()?;
        self.len -= 1;
        Some(e)
    }
}

/// How the search core orders its open states, and whether a closed state may re-open.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OpenPolicy {
    /// A consistent heuristic whose `f` is an exact integer in fixed point (octile, Dijkstra's
    /// zero), so `f` never decreases: a [`RadixQueue`] (equal keys last-in first-out), with the
    /// successors whose `f` equals the `f` being expanded on a LIFO stack drained first
    /// ([`astar`](super::astar)'s module docs); closed states are final.
    Radix,
    /// A consistent heuristic whose `f` is not an integer (Euclidean): the workspace's heap with
    /// the same tie stack; closed states are final.
    Heap,
    /// A heuristic that may be inconsistent (eq. 15): the workspace's heap alone, and a state
    /// whose cost improves after it was expanded is re-opened.
    Reopening,
}

/// The one grid search loop (best-first with fixed-point costs: A*, Dijkstra's algorithm),
/// shared by the conventional and the improved A*. The problem enters as closures, as in the
/// `pathfinding` crate: the heuristic of a cell, what an expansion records (and whether the
/// expanded state is the goal), and the successors of a state, which the successor closure hands
/// to [`Relax::offer`]. It keeps the [`SearchWorkspace`], the queues and the last path.
#[derive(Clone, Debug, Default)]
pub(crate) struct SearchCore {
    workspace: SearchWorkspace,
    /// Open states whose `f` equals the `f` being expanded ([`OpenPolicy::Radix`], `Heap`).
    ties: Vec<u32>,
    radix: RadixQueue,
    /// The states from the root to the goal of the last search that reached one.
    path: Vec<u32>,
}

/// What a successor closure offers successors to (see [`SearchCore::search`]).
pub(crate) struct Relax<'a, H> {
    ws: &'a mut SearchWorkspace,
    ties: &'a mut Vec<u32>,
    radix: &'a mut RadixQueue,
    policy: OpenPolicy,
    heuristic: &'a H,
    /// The state being expanded and its `f`.
    parent: u32,
    f: f64,
    pushed: &'a mut usize,
}

impl<H: Fn(Cell) -> f64> Relax<'_, H> {
    /// Offers `state` (lying in `cell`, whose heuristic it has) at cost `g` through the state
    /// being expanded: recorded and queued when `g` beats its best cost (under
    /// [`OpenPolicy::Reopening`] also when it is closed). Returns whether it was. The heuristic
    /// is only evaluated then.
    #[inline(always)]
    pub(crate) fn offer(&mut self, state: u32, cell: Cell, g: f64) -> bool {
        if self.policy == OpenPolicy::Reopening {
            if g >= self.ws.g(state) {
                return false;
            }
            self.ws.set(state, g, self.parent);
            self.ws.push(state, g, g + (self.heuristic)(cell));
            *self.pushed += 1;
            return true;
        }
        if !self.ws.improve(state, g, self.parent) {
            return false;
        }
        *self.pushed += 1;
        let f = g + (self.heuristic)(cell);
        if f <= self.f {
            self.ties.push(state);
        } else if self.policy == OpenPolicy::Radix {
            self.radix.push(f as u64, state);
        } else {
            self.ws.push(state, g, f);
        }
        true
    }
}

impl SearchCore {
    /// The workspace of the last search (costs and parents of its states).
    pub(crate) fn workspace(&self) -> &SearchWorkspace {
        &self.workspace
    }

    /// The cells of the path of the last search that reached its goal (root first), each state
    /// mapped to its cell by `cell_of`.
    pub(crate) fn path_cells(&self, cell_of: impl Fn(u32) -> Cell) -> Vec<Cell> {
        self.path.iter().map(|&s| cell_of(s)).collect()
    }

    /// Searches states `0..states` from `root` (lying in `root_cell`): pops the open state that
    /// comes first under `policy`, closes it, counts it in `stats.expanded`, calls `expanded`
    /// with it (true: it is a goal; stop), stops when `budget` is hit, else calls
    /// `successors(state, g, relax)`, which offers each successor with [`Relax::offer`] (counted
    /// in `stats.pushed`). Returns the goal state reached (its path is then
    /// [`path_cells`](Self::path_cells)), `None` when the open list ran empty, or the limit hit.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn search<H, E, S>(
        &mut self,
        states: usize,
        root: u32,
        root_cell: Cell,
        policy: OpenPolicy,
        heuristic: H,
        mut expanded: E,
        mut successors: S,
        budget: Budget,
        stats: &mut SearchStats,
    ) -> Result<Option<u32>, LimitHit>
    where
        H: Fn(Cell) -> f64,
        E: FnMut(u32) -> bool,
        S: FnMut(u32, f64, &mut Relax<'_, H>),
    {
        let Self {
            workspace: ws,
            ties,
            radix,
            path,
        } = self;
        ws.begin_query(states);
        ties.clear();
        radix.clear();
        ws.set(root, 0.0, NO_PARENT);
        let mut f = heuristic(root_cell);
        if policy == OpenPolicy::Radix {
            radix.push(f as u64, root);
        } else {
            ws.push(root, 0.0, f);
        }
        // Counted in locals (registers), added to `stats` at the end.
        let (expanded_before, mut expanded_n, mut pushed) = (stats.expanded, 0usize, 0usize);
        let mut found = Ok(None);
        loop {
            let (s, g) = if policy == OpenPolicy::Reopening {
                match ws.pop() {
                    Some(e) => (e.state, e.g),
                    None => break,
                }
            } else {
                // Ties first. With a consistent heuristic nothing improves a node of least `f`,
                // so they are never stale; the check guards against rounding in the Euclidean one.
                match ties.pop() {
                    Some(s) if ws.is_closed(s) => continue,
                    Some(s) => (s, ws.g(s)),
                    None if policy == OpenPolicy::Radix => match radix.pop() {
                        Some((_, s)) if ws.is_closed(s) => continue,
                        Some((key, s)) => {
                            f = key as f64;
                            (s, ws.g(s))
                        }
                        None => break,
                    },
                    None => match ws.pop() {
                        Some(e) => {
                            f = e.f;
                            (e.state, e.g)
                        }
                        None => break,
                    },
                }
            };
            ws.close(s);
            expanded_n += 1;
            if expanded(s) {
                found = Ok(Some(s));
                break;
            }
            if let Some(hit) = budget.hit(expanded_before + expanded_n) {
                found = Err(hit);
                break;
            }
            let mut relax = Relax {
                ws: &mut *ws,
                ties: &mut *ties,
                radix: &mut *radix,
                policy,
                heuristic: &heuristic,
                parent: s,
                f,
                pushed: &mut pushed,
            };
            successors(s, g, &mut relax);
        }
        stats.expanded += expanded_n;
        stats.pushed += pushed;
        if let Ok(Some(goal)) = found {
            ws.path_to(goal, path);
        }
        found
    }
}

/// Where a grid search may step and what a step costs, in the fixed-point units of
/// [`astar`](super::astar) ([`UNIT`] per cell): the one place the cost of a cell enters the
/// grid searches. [`UniformTerrain`] is the occupancy grid as it is (every step its length);
/// [`CostTerrain`] is a [`Costmap`].
pub trait Terrain {
    /// Whether the cell with this row-major index may be entered (and, for the diagonal rule,
    /// counts as free).
    fn passable(&self, index: usize) -> bool;
    /// Cost of a straight step into the cell `to`.
    fn straight(&self, to: usize) -> f64;
    /// Cost of a diagonal step into the cell `to`.
    fn diagonal(&self, to: usize) -> f64;

    /// `moves`, the [`move_masks`] byte of the cell `index` on the grid under this terrain, less
    /// the steps this terrain forbids: those into cells it does not let pass, and diagonals whose
    /// side cells fail `rule` once the terrain's passability counts too (`offsets` from
    /// [`step_offsets`]). So a search reads the grid's masks and stays exact on any terrain.
    /// Exact because every rule is monotone (a blocked side never allows more): a diagonal the
    /// terrain allows is one the grid allows.
    #[inline]
    fn restrict_moves(
        &self,
        moves: u8,
        index: usize,
        offsets: &[i64; 8],
        rule: DiagonalRule,
    ) -> u8 {
        let enters =
            |d: usize| moves & (1 << d) != 0 && self.passable((index as i64 + offsets[d]) as usize);
        // The four straight neighbours: E, N, W, S.
        let side = [enters(0), enters(2), enters(4), enters(6)];
        let mut out = 0u8;
        for k in 0..4 {
            out |= u8::from(side[k]) << (2 * k);
            // Direction 2k + 1 lies between the straight ones 2k and 2k + 2.
            let d = 2 * k + 1;
            out |= u8::from(rule.allows(side[k], side[(k + 1) % 4]) && enters(d)) << d;
        }
        out
    }
}

/// The occupancy grid as it is: free cells passable (unknown ones as the grid's policy says),
/// straight steps [`UNIT`], diagonal ones [`DIAG_UNITS`].
#[derive(Clone, Copy, Debug)]
pub struct UniformTerrain<'a> {
    states: &'a [CellState],
    mask: u8,
}

impl<'a> UniformTerrain<'a> {
    /// The terrain of `grid`.
    pub fn new(grid: &'a OccupancyGrid) -> Self {
        // A cell is passable iff `state as u8 & mask == 0`: Free = 0, Occupied = 1, Unknown = 2.
        let mask: u8 = match grid.unknown_policy() {
            UnknownPolicy::Blocked => CellState::Occupied as u8 | CellState::Unknown as u8,
            UnknownPolicy::Free => CellState::Occupied as u8,
        };
        Self {
            states: grid.states(),
            mask,
        }
    }
}

impl Terrain for UniformTerrain<'_> {
    #[inline]
    fn passable(&self, index: usize) -> bool {
        self.states[index] as u8 & self.mask == 0
    }
    /// The masks already are this terrain's steps.
    #[inline]
    fn restrict_moves(&self, moves: u8, _: usize, _: &[i64; 8], _: DiagonalRule) -> u8 {
        moves
    }
    #[inline]
    fn straight(&self, _: usize) -> f64 {
        UNIT
    }
    #[inline]
    fn diagonal(&self, _: usize) -> f64 {
        DIAG_UNITS
    }
}

/// A search on a [`Costmap`].
///
/// **Passable**: cells the costmap does not [block](Costmap::blocks) (graded costs 0..=252, and
/// unknown cells when `allow_unknown`); inscribed cells ([`INSCRIBED_INFLATED_OBSTACLE`]) only
/// within the inscribed radius of the start or the goal cell *when that cell is itself
/// inscribed*, so that a robot standing (or asked to stop) closer to a wall than its radius can
/// still leave (or reach) that spot; lethal cells never. So a path between endpoints that are not
/// inscribed keeps more than the inscribed radius from every obstacle, cell centre by cell
/// centre.
///
/// **Step cost** (Nav2 Smac's `cost_travel_multiplier` form, scaled by the step's length): a
/// step of length `l` (1 or `sqrt(2)` cells) into a cell of cost `c` costs
/// `l * (1 + cost_travel_multiplier * c / 252)`, rounded to fixed point. Inscribed cells near the
/// endpoints count as 252, allowed unknown cells as 0. Every step costs at least its length, so
/// the octile and Euclidean distances stay admissible (and the octile one consistent): A* keeps
/// returning least-cost paths.
#[derive(Clone, Debug)]
pub struct CostTerrain<'a> {
    costmap: &'a Costmap,
    costs: &'a [u8],
    /// Per cost: 0 passable, 1 inscribed (passable near an endpoint), 2 blocked.
    class: [u8; 256],
    straight: [f64; 256],
    diagonal: [f64; 256],
    width: u32,
    /// The inscribed endpoints (unused slots: `None`).
    endpoints: [Option<Cell>; 2],
    /// Squared inscribed radius in cells.
    r2: f64,
}

impl<'a> CostTerrain<'a> {
    /// The terrain of `costmap` for a query from `start` to `goal`.
    pub fn new(costmap: &'a Costmap, start: Cell, goal: Cell) -> Self {
        let p = costmap.params();
        let mut class = [0u8; 256];
        let mut straight = [0.0; 256];
        let mut diagonal = [0.0; 256];
        for c in 0..=255u8 {
            let (k, weight) = match c {
                INSCRIBED_INFLATED_OBSTACLE => (1, MAX_NON_OBSTACLE),
                NO_INFORMATION if p.allow_unknown => (0, 0),
                c if costmap.blocks(c) => (2, 0),
                c => (0, c),
            };
            let factor = 1.0 + p.cost_travel_multiplier * weight as f64 / MAX_NON_OBSTACLE as f64;
            class[c as usize] = k;
            // Never below the plain step, so the heuristics stay admissible.
            straight[c as usize] = (UNIT * factor).round().max(UNIT);
            diagonal[c as usize] = (DIAG_UNITS * factor).round().max(DIAG_UNITS);
        }
        let r = p.inscribed_radius / costmap.resolution();
        Self {
            costmap,
            costs: costmap.costs(),
            class,
            straight,
            diagonal,
            width: costmap.width().max(1),
            endpoints: [start, goal]
                .map(|c| (costmap.cost(c) == INSCRIBED_INFLATED_OBSTACLE).then_some(c)),
            r2: r * r + 1e-9,
        }
    }

    /// The costmap searched.
    pub fn costmap(&self) -> &'a Costmap {
        self.costmap
    }

    /// Whether the cell with this index lies within the inscribed radius of the start or goal.
    #[inline(never)]
    fn near_endpoint(&self, index: usize) -> bool {
        let (x, y) = (
            (index as u32 % self.width) as f64,
            (index as u32 / self.width) as f64,
        );
        self.endpoints.iter().flatten().any(|e| {
            let (dx, dy) = (x - e.x as f64, y - e.y as f64);
            dx * dx + dy * dy <= self.r2
        })
    }
}

impl Terrain for CostTerrain<'_> {
    #[inline]
    fn passable(&self, index: usize) -> bool {
        match self.class[self.costs[index] as usize] {
            0 => true,
            1 => self.near_endpoint(index),
            _ => false,
        }
    }
    #[inline]
    fn straight(&self, to: usize) -> f64 {
        self.straight[self.costs[to] as usize]
    }
    #[inline]
    fn diagonal(&self, to: usize) -> f64 {
        self.diagonal[self.costs[to] as usize]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::global::SearchLimits;

    /// The core on a small graph whose heuristic is admissible but inconsistent: S=0 -> A=1
    /// (cost 1), S -> B=2 (4), A -> B (1), B -> G=3 (5); h(A) = 5, else 0. B is first expanded
    /// through S at cost 4; A then finds it at 2. The heap policy keeps B closed (goal cost 9),
    /// the re-opening one re-opens it (the optimum, 7).
    fn inconsistent(policy: OpenPolicy) -> (f64, Vec<Cell>, SearchStats) {
        let edges: [&[(u32, f64)]; 4] = [&[(1, 1.0), (2, 4.0)], &[(2, 1.0)], &[(3, 5.0)], &[]];
        let mut core = SearchCore::default();
        let mut stats = SearchStats::default();
        let budget = Budget::new(SearchLimits::default(), std::time::Instant::now());
        let h = |c: Cell| if c.x == 1 { 5.0 } else { 0.0 };
        let found = core.search(
            4,
            0,
            Cell::new(0, 0),
            policy,
            h,
            |s| s == 3,
            |s, g, relax| {
                for &(t, w) in edges[s as usize] {
                    relax.offer(t, Cell::new(t, 0), g + w);
                }
            },
            budget,
            &mut stats,
        );
        assert_eq!(found, Ok(Some(3)));
        let cells = core.path_cells(|s| Cell::new(s, 0));
        (core.workspace().g(3), cells, stats)
    }

    #[test]
    fn the_core_reopens_only_under_the_reopening_policy() {
        let c = |x| Cell::new(x, 0);
        let (g, path, stats) = inconsistent(OpenPolicy::Reopening);
        assert_eq!((g, path), (7.0, vec![c(0), c(1), c(2), c(3)]));
        assert_eq!((stats.expanded, stats.pushed), (5, 5)); // B twice; G pushed twice
        let (g, path, stats) = inconsistent(OpenPolicy::Heap);
        assert_eq!((g, path), (9.0, vec![c(0), c(2), c(3)]));
        assert_eq!((stats.expanded, stats.pushed), (4, 3));
    }

    #[test]
    fn the_core_stops_at_the_expansion_limit() {
        let mut core = SearchCore::default();
        let mut stats = SearchStats::default();
        let limits = SearchLimits {
            max_expansions: Some(3),
            ..SearchLimits::default()
        };
        let budget = Budget::new(limits, std::time::Instant::now());
        // An endless line 0 -> 1 -> 2 ... with Dijkstra's order.
        let found = core.search(
            100,
            0,
            Cell::new(0, 0),
            OpenPolicy::Radix,
            |_| 0.0,
            |_| false,
            |s, g, relax| {
                relax.offer(s + 1, Cell::new(s + 1, 0), g + 1.0);
            },
            budget,
            &mut stats,
        );
        assert!(matches!(found, Err(LimitHit::Expansions(3))), "{found:?}");
        assert_eq!(stats.expanded, 3);
    }

    #[test]
    fn move_masks_are_the_grids_steps() {
        use crate::grid::{Cell, CellState, UnknownPolicy};
        let mut grid = OccupancyGrid::new(9, 7, 1.0).unwrap();
        let mut k: u32 = 1;
        for i in 0..grid.len() {
            k = k.wrapping_mul(1_103_515_245).wrapping_add(12_345);
            let state = match k >> 29 {
                0 | 1 => CellState::Occupied,
                2 => CellState::Unknown,
                _ => CellState::Free,
            };
            grid.set(grid.cell_of(i), state);
        }
        for policy in [UnknownPolicy::Blocked, UnknownPolicy::Free] {
            let grid = grid.clone().with_unknown_policy(policy);
            for rule in [
                DiagonalRule::NoCornerCutting,
                DiagonalRule::OneFree,
                DiagonalRule::Any,
            ] {
                let masks = move_masks(&grid, rule);
                for (i, &m) in masks.iter().enumerate() {
                    let cell: Cell = grid.cell_of(i);
                    for d in Direction::ALL {
                        let allowed = m & (1 << d.index()) != 0;
                        assert_eq!(allowed, grid.step(cell, d, rule).is_some(), "{cell} {d:?}");
                        if allowed {
                            let j = i as i64 + step_offsets(grid.width())[d.index()];
                            assert_eq!(grid.step(cell, d, rule), Some(grid.cell_of(j as usize)));
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn updated_masks_equal_fresh_ones() {
        use crate::grid::{Cell, CellState, UnknownPolicy};
        let states = [CellState::Free, CellState::Occupied, CellState::Unknown];
        let mut k: u32 = 3;
        let mut next = |n: u32| {
            k = k.wrapping_mul(1_103_515_245).wrapping_add(12_345);
            (k >> 16) % n
        };
        for policy in [UnknownPolicy::Blocked, UnknownPolicy::Free] {
            for rule in [
                DiagonalRule::NoCornerCutting,
                DiagonalRule::OneFree,
                DiagonalRule::Any,
            ] {
                let mut grid = OccupancyGrid::new(13, 8, 1.0)
                    .unwrap()
                    .with_unknown_policy(policy);
                let mut masks = move_masks(&grid, rule);
                for _ in 0..30 {
                    let changed: Vec<Cell> =
                        (0..next(6)).map(|_| Cell::new(next(13), next(8))).collect();
                    for &c in &changed {
                        grid.set(c, states[next(3) as usize]);
                    }
                    update_move_masks(&mut masks, &grid, rule, &changed);
                    assert_eq!(masks, move_masks(&grid, rule), "{policy:?} {rule:?}");
                }
            }
        }
    }

    #[test]
    fn restricted_masks_are_the_costmaps_steps() {
        use crate::grid::CostmapConfig;
        let mut grid = OccupancyGrid::new(24, 19, 0.05).unwrap();
        let mut k: u32 = 7;
        for i in 0..grid.len() {
            k = k.wrapping_mul(1_103_515_245).wrapping_add(12_345);
            let state = match k >> 28 {
                0 => CellState::Occupied,
                1 => CellState::Unknown,
                _ => CellState::Free,
            };
            grid.set(grid.cell_of(i), state);
        }
        let offsets = step_offsets(grid.width());
        let mut inscribed = 0;
        for allow_unknown in [false, true] {
            let policy = if allow_unknown {
                UnknownPolicy::Free
            } else {
                UnknownPolicy::Blocked
            };
            let grid = grid.clone().with_unknown_policy(policy);
            let config = CostmapConfig {
                allow_unknown: Some(allow_unknown),
                ..CostmapConfig::default()
            };
            let costmap = Costmap::new(&grid, config.resolve(0.12, &grid).unwrap());
            // Inscribed endpoints where there are some, so the near-endpoint rule is exercised.
            let mut ends = (0..grid.len())
                .map(|i| grid.cell_of(i))
                .filter(|&c| costmap.cost(c) == INSCRIBED_INFLATED_OBSTACLE);
            let (start, goal) = (ends.next().unwrap(), ends.next_back().unwrap());
            let terrain = CostTerrain::new(&costmap, start, goal);
            for rule in [
                DiagonalRule::NoCornerCutting,
                DiagonalRule::OneFree,
                DiagonalRule::Any,
            ] {
                let masks = move_masks(&grid, rule);
                // Passable on the grid and on the terrain, or outside.
                let open = |c: Cell, d: Direction| {
                    let (dx, dy) = d.delta();
                    let (x, y) = (c.x as i64 + dx as i64, c.y as i64 + dy as i64);
                    let inside =
                        x >= 0 && y >= 0 && x < grid.width() as i64 && y < grid.height() as i64;
                    let i = (y * grid.width() as i64 + x) as usize;
                    inside && !grid.blocks(grid.states()[i]) && terrain.passable(i)
                };
                for (i, &m) in masks.iter().enumerate() {
                    let cell = grid.cell_of(i);
                    let r = terrain.restrict_moves(m, i, &offsets, rule);
                    for (d, dir) in Direction::ALL.into_iter().enumerate() {
                        let expected = open(cell, dir)
                            && (d % 2 == 0
                                || rule.allows(
                                    open(cell, Direction::ALL[d - 1]),
                                    open(cell, Direction::ALL[(d + 1) % 8]),
                                ));
                        assert_eq!(r & (1 << d) != 0, expected, "{cell} {dir:?} {rule:?}");
                        if expected
                            && costmap.costs()[(i as i64 + offsets[d]) as usize]
                                == INSCRIBED_INFLATED_OBSTACLE
                        {
                            inscribed += 1;
                        }
                    }
                }
            }
        }
        assert!(
            inscribed > 0,
            "no step into an inscribed cell near an endpoint"
        );
    }

    #[test]
    fn heap_pops_in_key_order_with_deterministic_ties() {
        let mut open = OpenList::default();
        let mut entries = Vec::new();
        // A scrambled but fixed sequence of keys with many ties.
        for k in 0..500u32 {
            let f = ((k * 37) % 11) as f64 * 0.5;
            let g = ((k * 13) % 5) as f64;
            entries.push((f, g, k));
            open.push(f, g, k);
        }
        assert_eq!(open.len(), 500);
        // Smaller f, then larger g, then smaller state.
        entries.sort_by(|a, b| {
            a.0.total_cmp(&b.0)
                .then(b.1.total_cmp(&a.1))
                .then(a.2.cmp(&b.2))
        });
        let popped: Vec<(f64, u32)> = std::iter::from_fn(|| open.pop()).collect();
        let expected: Vec<(f64, u32)> = entries.iter().map(|e| (e.0, e.2)).collect();
        assert_eq!(popped, expected);
        assert_eq!(open.len(), 0);
    }

    #[test]
    fn radix_queue_pops_in_key_order() {
        let mut q = RadixQueue::default();
        let mut popped = Vec::new();
        let mut k: u64 = 7;
        // Keys pushed never below the last popped: push a few above, pop one, repeat.
        for round in 0..300u32 {
            for j in 0..3u32 {
                k = k
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                let last = popped.last().map(|e: &(u64, u32)| e.0).unwrap_or(0);
                q.push(last + (k >> 40), round * 3 + j);
            }
            popped.push(q.pop().unwrap());
        }
        popped.extend(std::iter::from_fn(|| q.pop()));
        assert_eq!(popped.len(), 900);
        assert!(popped.windows(2).all(|w| w[0].0 <= w[1].0));
        assert!(q.is_empty());
        q.push(3, 1);
        q.clear();
        assert_eq!(q.pop(), None);
        assert_eq!(q.len(), 0);
    }

    #[test]
    fn entries_of_closed_states_are_dropped() {
        let mut ws = SearchWorkspace::new(4);
        ws.set(1, 5.0, NO_PARENT);
        ws.push(1, 5.0, 6.0);
        // Improve state 1: the first entry is now stale, the new one comes first.
        ws.set(1, 2.0, NO_PARENT);
        ws.push(1, 2.0, 3.0);
        ws.set(2, 1.0, NO_PARENT);
        ws.push(2, 1.0, 5.5);
        assert_eq!(ws.open_len(), 3);
        let e = ws.pop().unwrap();
        assert_eq!(
            e,
            OpenEntry {
                f: 3.0,
                g: 2.0,
                state: 1
            }
        );
        ws.close(1);
        let e = ws.pop().unwrap();
        assert_eq!(e.state, 2);
        ws.close(2);
        assert_eq!(ws.pop(), None);
        assert_eq!(ws.open_len(), 0);
    }

    #[test]
    fn a_stale_entry_served_first_carries_the_current_cost() {
        let mut ws = SearchWorkspace::new(2);
        ws.set(0, 5.0, NO_PARENT);
        ws.push(0, 5.0, 1.0);
        ws.set(0, 4.0, NO_PARENT);
        ws.push(0, 4.0, 2.0);
        assert_eq!(
            ws.pop(),
            Some(OpenEntry {
                f: 1.0,
                g: 4.0,
                state: 0
            })
        );
    }

    #[test]
    fn negative_zero_keys_sort_first() {
        let mut open = OpenList::default();
        open.push(1.0, 0.0, 1);
        open.push(-0.0, -0.0, 2);
        assert_eq!(open.pop(), Some((0.0, 2)));
    }

    #[test]
    fn relax_skips_closed_and_worse() {
        let mut ws = SearchWorkspace::new(3);
        assert!(ws.relax(0, 1.0, NO_PARENT, || 0.0));
        assert!(!ws.relax(0, 1.0, NO_PARENT, || 0.0));
        assert!(ws.relax(0, 0.5, NO_PARENT, || 0.0));
        ws.close(0);
        assert!(!ws.relax(0, 0.1, NO_PARENT, || 0.0));
        assert_eq!(ws.g(0), 0.5);
    }

    #[test]
    fn set_reopens_a_closed_state() {
        let mut ws = SearchWorkspace::new(2);
        ws.set(0, 3.0, NO_PARENT);
        ws.push(0, 3.0, 3.0);
        ws.close(0);
        assert_eq!(ws.pop(), None);
        assert!(ws.is_closed(0));
        ws.set(0, 1.0, NO_PARENT);
        ws.push(0, 1.0, 1.0);
        assert!(!ws.is_closed(0));
        assert_eq!(ws.pop().map(|e| e.state), Some(0));
    }

    #[test]
    fn queries_do_not_leak_and_grow() {
        let mut ws = SearchWorkspace::new(2);
        ws.set(1, 1.0, 0);
        ws.close(1);
        ws.push(1, 1.0, 1.0);
        ws.begin_query(10);
        assert_eq!(ws.states(), 10);
        assert!(!ws.is_reached(1));
        assert_eq!(ws.parent(1), None);
        assert_eq!(ws.pop(), None);
        ws.set(9, 4.0, 1);
        assert_eq!(ws.parent(9), Some(1));
        let mut out = vec![42];
        ws.path_to(9, &mut out);
        // State 1 is not reached this query, so the path stops at it.
        assert_eq!(out, vec![1, 9]);
        ws.path_to(3, &mut out);
        assert!(out.is_empty());
    }

    #[test]
    fn generation_wrap_resets_stamps() {
        let mut ws = SearchWorkspace::new(2);
        ws.generation = u32::MAX - 5;
        ws.set(0, 1.0, NO_PARENT);
        ws.close(0);
        ws.begin_query(2);
        ws.set(1, 1.0, NO_PARENT);
        ws.begin_query(2);
        assert_eq!(ws.generation, 2);
        assert!(!ws.is_reached(0));
        assert!(!ws.is_reached(1));
        assert!(!ws.is_closed(0));
    }
}
