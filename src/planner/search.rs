//! Search algorithms over [`Space`]: breadth-first, depth-first, greedy best-first, A* and
//! weighted A*, with duplicate detection in a [`Store`] and node/time/memory limits.
//!
//! Every successor costs 1 (an action or a wait step), so BFS finds plans with the fewest
//! steps and A* with a consistent heuristic likewise. The goal is tested when a state is
//! generated for BFS, DFS and GBFS (the first goal state found is returned) and when it is
//! expanded for A* and weighted A* (so A* keeps its optimality). States are never
//! re-opened. Ties in the open list are broken by (lower h, then insertion order), which
//! makes the search deterministic. A state the heuristic calls a dead end is stored (so it
//! is not evaluated again) but never opened.
//!
//! Limits: node limit (expansions), wall-clock time (checked every 256 expansions; it only
//! ends a search) and an estimate of the bytes stored (states, nodes, open list, hash
//! table), checked before each insertion.

use super::heuristic::Heuristic;
use super::request::{Limit, PlanOptions, SearchKind};
use super::result::{make_plan, Happening, Outcome, SearchResult, Stats};
use super::space::{Batch, Inherit, Quiet, Space, Store, Successor, Successors, QUIET_WORDS, WAIT};
use crate::pddl::ground::{Grounded, State};
use std::cmp::Ordering;
use std::collections::{BinaryHeap, VecDeque};
use std::time::Instant;

/// A stored state's node: its parent, the happening that made it, its depth. `action` is
/// [`WAIT`], or an action index with [`QUIET`] set when the action's cascade fired nothing
/// (what commutation pruning needs to know, kept in a bit so nodes stay 12 bytes).
#[derive(Debug, Clone, Copy)]
struct Node {
    parent: u32,
    action: u32,
    g: u32,
}

/// The bit of [`Node::action`] marking a quiet action (action indices are below it:
/// [`run`] prunes nothing in models with more actions).
const QUIET: u32 = 1 << 31;

impl Node {
    fn new(parent: u32, succ: Successor, g: u32) -> Node {
        // (`WAIT` is above `QUIET`, so it is never marked.)
        let quiet = succ.quiet && succ.action < QUIET;
        Node {
            parent,
            action: if quiet {
                succ.action | QUIET
            } else {
                succ.action
            },
            g,
        }
    }

    /// The action index, or [`WAIT`].
    fn action(&self) -> u32 {
        if self.action == WAIT {
            WAIT
        } else {
            self.action & !QUIET
        }
    }

    /// Whether the node's action was quiet.
    fn quiet(&self) -> bool {
        self.action != WAIT && self.action & QUIET != 0
    }
}

/// Open-list entry of the best-first searches: smallest (f, h, seq) first.
#[derive(Debug, Clone, Copy)]
struct Entry {
    f: f64,
    h: f64,
    seq: u64,
    id: u32,
}

impl PartialEq for Entry {
    fn eq(&self, o: &Self) -> bool {
        self.cmp(o) == Ordering::Equal
    }
}
impl Eq for Entry {}
impl PartialOrd for Entry {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Entry {
    fn cmp(&self, o: &Self) -> Ordering {
        // BinaryHeap is a max-heap: reverse so the smallest key pops first.
        o.f.total_cmp(&self.f)
            .then(o.h.total_cmp(&self.h))
            .then(o.seq.cmp(&self.seq))
    }
}

const NODE_BYTES: usize = std::mem::size_of::<Node>();

/// The memory estimate: the store, the node array, an open list of capacity `open_cap`
/// and the kept quiet sets, by capacity.
fn bytes_in_use(store: &Store, nodes: &Vec<Node>, open_cap: usize, quiet: &VecDeque<u64>) -> usize {
    store.bytes() + NODE_BYTES * nodes.capacity() + ENTRY_BYTES * open_cap + 8 * quiet.capacity()
}
const ENTRY_BYTES: usize = std::mem::size_of::<Entry>();

pub(super) struct Search<'a, 'g> {
    pub(super) opts: &'a PlanOptions,
    pub(super) space: Space<'g>,
    pub(super) store: Store,
    nodes: Vec<Node>,
    stats: Stats,
    start: Instant,
    per_state: usize,
    /// Successors of the expansion in progress.
    batch: Batch,
    /// A state buffer for insertion ([`Successors::state`]).
    tmp: State,
    /// Words of a quiet set kept per expanded state when expansions prune commuting
    /// actions ([`PlanOptions::prune_commuting`], BFS); 0 when they do not.
    quiet_words: usize,
    /// The applicable and quiet sets of expanded states whose successors may still ask for
    /// them: per state its id, then `2 * quiet_words` words ([`Search::keep_quiet`]).
    quiet: VecDeque<u64>,
    /// The entry of `quiet` the last [`Search::inherit_for`] found (a hint only).
    quiet_hint: std::cell::Cell<usize>,
    /// Most heuristic work ([`Heuristic::work`]) a best-first search may do before it ends
    /// with [`Limit::Nodes`] (a portfolio stage's budget); `None` = unbounded.
    pub(super) work_limit: Option<u64>,
}

impl Search<'_, '_> {
    /// What [`Space::expand`] needs to prune commuting actions in the expansion of `id`,
    /// when pruning is on and `id` was made by a quiet action: that action and its parent's
    /// applicable and quiet sets.
    pub(super) fn inherit_for(&self, id: u32) -> Option<Inherit> {
        if self.quiet_words == 0 {
            return None;
        }
        let n = self.nodes.get(id as usize).filter(|n| n.quiet())?;
        let w = self.quiet_words;
        let stride = 1 + 2 * w;
        // Entries are in increasing parent order, and successive calls mostly ask for the
        // same parent or the next ones: look from where the last call found its entry,
        // else search.
        let entries = self.quiet.len() / stride;
        let parent = u64::from(n.parent);
        let at = |e: usize| self.quiet.get(e * stride).copied();
        let mut e = self.quiet_hint.get().min(entries);
        if at(e).is_none_or(|p| p > parent) {
            e = 0;
        }
        let mut steps = 0;
        while at(e).is_some_and(|p| p < parent) && steps < 8 {
            e += 1;
            steps += 1;
        }
        if at(e).is_some_and(|p| p < parent) {
            let (mut lo, mut hi) = (e, entries);
            while lo < hi {
                let mid = (lo + hi) / 2;
                if at(mid)? < parent {
                    lo = mid + 1;
                } else {
                    hi = mid;
                }
            }
            e = lo;
        }
        if at(e)? != parent {
            return None;
        }
        self.quiet_hint.set(e);
        let mut h = Inherit {
            after: n.action(),
            applicable: [0; QUIET_WORDS],
            quiet: [0; QUIET_WORDS],
        };
        let base = e * stride + 1;
        for j in 0..w {
            *h.applicable.get_mut(j)? = *self.quiet.get(base + j)?;
            *h.quiet.get_mut(j)? = *self.quiet.get(base + w + j)?;
        }
        Some(h)
    }

    /// Keep the applicable and quiet sets of expanded state `id` for its successors'
    /// expansions (only if they can serve one: [`Batch::useful`]), and forget the
    /// sets no later expansion asks for. BFS expands in id order, and its queue holds the
    /// successors of consecutive states in that order, so every state still to be expanded
    /// (or handed out) after `id` has a parent at least `id`'s parent.
    fn keep_quiet(&mut self, id: u32, sets: Option<(&Quiet, &Quiet)>) {
        let w = self.quiet_words;
        let stride = 1 + 2 * w;
        // (The root's parent is `u32::MAX`: nothing is forgotten then.)
        let oldest = self.nodes.get(id as usize).map_or(0, |n| n.parent).min(id);
        while self.quiet.front().is_some_and(|&p| p < u64::from(oldest)) {
            self.quiet.drain(..stride.min(self.quiet.len()));
            self.quiet_hint.set(self.quiet_hint.get().saturating_sub(1));
        }
        if let Some((applicable, quiet)) = sets {
            self.quiet.push_back(u64::from(id));
            self.quiet.extend(applicable.iter().take(w));
            self.quiet.extend(quiet.iter().take(w));
        }
    }

    /// Estimated bytes in use; `open_cap` is the open list's capacity.
    fn memory(&self, open_cap: usize) -> usize {
        bytes_in_use(&self.store, &self.nodes, open_cap, &self.quiet)
    }

    /// Whether one more state fits in the memory limit, given the open list's length and
    /// capacity (a full open list doubles on its next push).
    pub(super) fn fits(&self, open_len: usize, open_cap: usize) -> bool {
        match self.opts.memory_limit {
            None => true,
            Some(limit) => {
                let grow = if open_len == open_cap {
                    ENTRY_BYTES * open_cap.max(4)
                } else {
                    0
                };
                self.memory(open_cap) + self.per_state + grow <= limit
            }
        }
    }

    pub(super) fn check_limits(&self) -> Option<Limit> {
        if self
            .opts
            .node_limit
            .is_some_and(|n| self.stats.expanded >= n)
        {
            return Some(Limit::Nodes);
        }
        if self.stats.expanded & 255 == 0 {
            if let Some(t) = self.opts.time_limit {
                if self.start.elapsed() >= t {
                    return Some(Limit::Time);
                }
            }
        }
        None
    }

    fn path(&self, mut id: u32) -> Vec<Happening> {
        let delta = self.opts.delta;
        let mut out = Vec::new();
        while let Some(n) = self.nodes.get(id as usize) {
            if n.parent == u32::MAX {
                break;
            }
            let parent_k = self.store.k(n.parent);
            let time = parent_k as f64 * delta;
            out.push(if n.action() == WAIT {
                Happening::Wait { time }
            } else {
                Happening::Action {
                    action: n.action() as usize,
                    time,
                }
            });
            id = n.parent;
        }
        out.reverse();
        out
    }
}

/// A search over `g` with `opts`, nothing stored yet (the first stage of a search; the
/// planner's driver picks the algorithm).
pub(super) fn start<'a, 'g>(g: &'g Grounded, opts: &'a PlanOptions) -> Search<'a, 'g> {
    let space = Space::new(g, opts.delta, opts.max_cascade_rounds, opts.horizon);
    let store = Store::new(g, opts.epsilon, space.timed_key());
    let per_state = store.bytes_per_state() + NODE_BYTES + ENTRY_BYTES;
    let mut s = Search {
        opts,
        space,
        store,
        nodes: Vec::new(),
        stats: Stats::default(),
        start: Instant::now(),
        per_state,
        batch: Batch::default(),
        tmp: g.init.clone(),
        quiet_words: 0,
        quiet: VecDeque::new(),
        quiet_hint: std::cell::Cell::new(0),
        work_limit: None,
    };
    if opts.prune_commuting && opts.search == SearchKind::Bfs && s.space.prune_commuting() {
        s.quiet_words = g.actions.len().div_ceil(64);
    }
    s
}

/// Stores the initial state `init` as the root; its id.
pub(super) fn root(s: &mut Search<'_, '_>, init: &State) -> u32 {
    let (id, _) = s.store.insert(init, 0);
    s.nodes.push(Node {
        parent: u32::MAX,
        action: WAIT,
        g: 0,
    });
    id
}

/// The result of a search that ended with `found`: `None` when there was no initial state,
/// else the goal's id or why it stopped (a limit, or `None`: the space was exhausted).
pub(super) fn finish(
    mut s: Search<'_, '_>,
    g: &Grounded,
    found: Option<Result<u32, Option<Limit>>>,
) -> SearchResult {
    let outcome = match found {
        None | Some(Err(None)) => Outcome::Unsolvable,
        Some(Err(Some(l))) => Outcome::LimitReached(l),
        Some(Ok(goal)) => {
            let path = s.path(goal);
            Outcome::Solved(make_plan(g, path, s.opts.delta, s.store.k(goal)))
        }
    };
    s.stats.stored = s.store.len() as u64;
    s.stats.memory_bytes = s.memory(0);
    s.stats.search_time = s.start.elapsed();
    SearchResult {
        outcome,
        stats: s.stats,
    }
}

/// The successors of stored state `of`, generated ([`generate`]) but not yet counted or
/// inserted; `failed` of them failed.
pub(super) struct Generated {
    pub(super) of: u32,
    pub(super) failed: u64,
    pub(super) batch: Batch,
}

/// Generate the successors of stored state `id` into `batch` with their key sums, and
/// prefetch their table slots. Returns how many successors failed. Nothing is counted
/// and the store is not changed: the expansion is counted when its batch is inserted
/// ([`insert_batch`]), so a batch that BFS generated ahead and never inserted (the search
/// ended first) leaves no trace. Expanding states in the same order is all the engine's
/// memo needs ([`Space::expand`]), however the insertions are interleaved. (This and
/// [`insert_batch`] are always inlined so that [`expand_into`] compiles to one loop as
/// before they were split: ≈ 1–2 % on small BFS searches.) What commutation pruning
/// takes over from `id`'s parent is looked up here ([`Search::inherit_for`]).
#[inline(always)]
fn generate(s: &mut Search<'_, '_>, id: u32, batch: &mut Batch) -> u64 {
    let inherit = s.inherit_for(id);
    let (space, store) = (&mut s.space, &s.store);
    store.load(id, &mut space.cur);
    let failed = expand_hashed(space, store, (store.k(id), store.sum(id), inherit), batch);
    prefetch_slots(store, batch);
    failed
}

/// The successors of `space.cur` (at time step `k`, key sum `parent_sum`) into `batch`,
/// with their key sums (`store` supplies the key only: [`Store::keys_only`] will do).
/// Returns how many successors failed.
#[inline(always)]
pub(super) fn expand_hashed(
    space: &mut Space<'_>,
    store: &Store,
    (k, parent_sum, inherit): (u64, u64, Option<Inherit>),
    batch: &mut Batch,
) -> u64 {
    batch.clear();
    let failed = space.expand(k, inherit.as_ref(), batch);
    hash_batch(space, store, parent_sum, batch);
    failed
}

/// Fill `batch.hashes` with the key sums of the successors of `space.cur`, whose key sum
/// is `parent_sum`.
#[inline(always)]
fn hash_batch(space: &Space<'_>, store: &Store, parent_sum: u64, batch: &mut Batch) {
    for i in 0..batch.len() {
        if let Some((succ, st)) = batch.get(i) {
            let sum = if batch.is_local(i) {
                let (words, fluents) = space.writes(succ.action as usize);
                store.key_sum_local(&space.cur, parent_sum, st, words, fluents)
            } else {
                store.key_sum_from(&space.cur, parent_sum, st)
            };
            batch.hashes.push(sum);
        }
    }
}

/// Prefetch the table slots the insertion of `batch` reads first, all in one loop so
/// that the misses overlap.
#[inline(always)]
pub(super) fn prefetch_slots<B: Successors>(store: &Store, batch: &B) {
    for i in 0..batch.count() {
        if let Some((succ, sum)) = batch.key(i) {
            store.prefetch_slot(store.finish(sum, succ.k));
        }
    }
}

/// Prefetch the stored rows the insertion of `batch` will compare first. It reads the
/// successors' table slots, so it pays off some time after [`generate`] prefetched those.
#[inline(always)]
pub(super) fn prefetch_rows<B: Successors>(store: &Store, batch: &B) {
    for i in 0..batch.count() {
        if let Some((succ, sum)) = batch.key(i) {
            store.prefetch_row(store.finish(sum, succ.k));
        }
    }
}

/// The successors of `id` generated into `batch` for insertion right away: slots and rows
/// prefetched back to back (nothing was generated ahead to hide them behind).
#[inline(always)]
pub(super) fn generate_now(s: &mut Search<'_, '_>, id: u32, mut batch: Batch) -> Generated {
    let failed = generate(s, id, &mut batch);
    prefetch_rows(&s.store, &batch);
    Generated {
        of: id,
        failed,
        batch,
    }
}

/// Generate and insert the successors of `id`, appending the new states to `out`. Returns
/// a goal id if one was generated and `goal_on_generation`.
fn expand_into(
    s: &mut Search<'_, '_>,
    g: &Grounded,
    id: u32,
    goal_on_generation: bool,
    out: &mut Vec<u32>,
    open_len: usize,
) -> Result<Option<u32>, Limit> {
    let batch = std::mem::take(&mut s.batch);
    let gen = generate_now(s, id, batch);
    let result = insert_batch(
        s,
        g,
        (id, gen.failed),
        &gen.batch,
        goal_on_generation,
        out,
        open_len,
    );
    s.batch = gen.batch;
    result
}

/// Count the expansion whose successors are `gen` and insert them in generation order,
/// appending the new states to `out`. Returns a goal id if one was generated and
/// `goal_on_generation`.
#[inline(always)]
pub(super) fn insert_batch<B: Successors>(
    s: &mut Search<'_, '_>,
    g: &Grounded,
    (id, failed): (u32, u64),
    batch: &B,
    goal_on_generation: bool,
    out: &mut Vec<u32>,
    open_len: usize,
) -> Result<Option<u32>, Limit> {
    let depth = s.nodes.get(id as usize).map_or(0, |n| n.g);
    s.stats.expanded += 1;
    if s.quiet_words > 0 {
        let (sets, pruned) = batch.quiet();
        s.keep_quiet(id, sets);
        s.stats.pruned += pruned;
    }
    let mut goal = None;
    let mut out_of_memory = false;
    let Search {
        store,
        nodes,
        stats,
        tmp,
        quiet,
        ..
    } = s;
    let limit = s.opts.memory_limit;
    let n = batch.count();
    stats.generated += n as u64;
    // The memory test before each insertion passes for the whole batch when the most it
    // can grow fits (each vector doubles at most once in it): then it is not repeated.
    let limit = limit.filter(|&limit| {
        let bound = store
            .growth_bound(n)
            .filter(|_| n <= nodes.capacity())
            .map(|b| b + n * NODE_BYTES + NODE_BYTES * nodes.capacity().max(4) + ENTRY_BYTES);
        let used = bytes_in_use(store, nodes, open_len, quiet);
        bound.is_none_or(|b| used + b > limit)
    });
    for i in 0..n {
        let (Some((succ, h)), Some(st)) = (batch.key(i), batch.state(i, tmp)) else {
            break;
        };
        // State ids are u32: the id space is a memory limit too.
        if store.len() >= (u32::MAX - 1) as usize {
            out_of_memory = true;
            break;
        }
        if let Some(limit) = limit {
            let used = bytes_in_use(store, nodes, open_len, quiet);
            let grow = store.next_insert_bytes()
                + if nodes.len() == nodes.capacity() {
                    NODE_BYTES * nodes.capacity().max(4)
                } else {
                    NODE_BYTES
                };
            if used + grow + ENTRY_BYTES > limit {
                out_of_memory = true;
                break;
            }
        }
        let (nid, new) = store.insert_hashed(st, succ.k, h);
        if !new {
            stats.duplicates += 1;
            continue;
        }
        nodes.push(Node::new(id, succ, depth + 1));
        if goal_on_generation && g.goal_holds(st) {
            goal = Some(nid);
            break;
        }
        out.push(nid);
    }
    s.stats.failed_successors += failed;
    if out_of_memory && goal.is_none() {
        return Err(Limit::Memory);
    }
    Ok(goal)
}

/// States BFS generates ahead of the one it expands.
const LOOKAHEAD: usize = 2;

/// Store size (bytes) from which BFS generates ahead. In a smaller store most slots and
/// rows are in cache, and the bookkeeping of generating ahead cost more than it saved
/// (≈ 5 % on car and descent BFS rows of a few MiB); it paid on stores of ≈ 75 MiB and
/// more (BENCHMARKS.md, military third round).
const LOOKAHEAD_BYTES: usize = 32 << 20;

/// BFS (FIFO) or DFS (LIFO, first successor explored first).
///
/// BFS generates [`LOOKAHEAD`] expansions ahead: a batch's table slots are prefetched two
/// expansions before its insertion reads them, and its stored rows (found through those
/// slots) one expansion before, so that the misses overlap with the work of generating
/// and inserting other batches instead of stalling the insertion. The states generated
/// ahead are the first ones in the queue, which stay there (insertions append at the
/// back) until they are popped in that order; a batch is counted and inserted only when
/// its state is popped. So expansion order, insertion order, ids, counts and limits are
/// those of generating and inserting one state at a time. DFS cannot look ahead: its next
/// state is a successor not yet inserted. Generating ahead starts once the store holds
/// [`LOOKAHEAD_BYTES`] (which changes nothing but speed).
pub(super) fn blind(
    s: &mut Search<'_, '_>,
    g: &Grounded,
    init: u32,
    dfs: bool,
) -> Result<u32, Option<Limit>> {
    let mut queue: VecDeque<u32> = VecDeque::from([init]);
    let mut succ = Vec::new();
    // Invariant: `ahead[j]` holds the successors of `queue[j]`.
    let mut ahead: VecDeque<Generated> = VecDeque::new();
    let mut spare: Vec<Batch> = Vec::new();
    loop {
        let next = if dfs {
            queue.pop_back()
        } else {
            queue.pop_front()
        };
        let Some(id) = next else {
            return Err(None);
        };
        if let Some(l) = s.check_limits() {
            return Err(Some(l));
        }
        succ.clear();
        if !s.fits(queue.len(), queue.capacity()) {
            return Err(Some(Limit::Memory));
        }
        let open_len = queue.capacity();
        // Once on, generating ahead stays on (the store never shrinks).
        let ahead_on = !dfs && (!ahead.is_empty() || s.store.bytes() >= LOOKAHEAD_BYTES);
        let expanded = if !ahead_on {
            expand_into(s, g, id, true, &mut succ, open_len)
        } else {
            let gen = match ahead.pop_front() {
                Some(gen) if gen.of == id => gen,
                // Nothing generated ahead: the queue was empty at the last expansion.
                // (A batch of another state cannot be there, by the invariant; if it were,
                // it and the rest are dropped, which is also correct.)
                stale => {
                    spare.extend(stale.into_iter().chain(ahead.drain(..)).map(|a| a.batch));
                    let batch = spare.pop().unwrap_or_default();
                    generate_now(s, id, batch)
                }
            };
            while let Some(&front) = queue.get(ahead.len()).filter(|_| ahead.len() < LOOKAHEAD) {
                let mut batch = spare.pop().unwrap_or_default();
                let failed = generate(s, front, &mut batch);
                ahead.push_back(Generated {
                    of: front,
                    failed,
                    batch,
                });
            }
            // The next batch's slots were prefetched an expansion ago: now its rows.
            if let Some(next) = ahead.front() {
                prefetch_rows(&s.store, &next.batch);
            }
            let expanded = insert_batch(
                s,
                g,
                (gen.of, gen.failed),
                &gen.batch,
                true,
                &mut succ,
                open_len,
            );
            spare.push(gen.batch);
            expanded
        };
        match expanded {
            Ok(Some(goal)) => return Ok(goal),
            Ok(None) => {}
            Err(l) => return Err(Some(l)),
        }
        if dfs {
            queue.extend(succ.iter().rev());
        } else {
            queue.extend(succ.iter());
        }
    }
}

/// GBFS, A* or weighted A*.
pub(super) fn best_first(
    s: &mut Search<'_, '_>,
    g: &Grounded,
    h: &mut dyn Heuristic,
    init: u32,
    init_state: &State,
) -> Result<u32, Option<Limit>> {
    let before = h.work();
    let r = best_first_search(s, g, h, init, init_state);
    s.stats.heuristic_work = h.work().saturating_sub(before);
    r
}

fn best_first_search(
    s: &mut Search<'_, '_>,
    g: &Grounded,
    h: &mut dyn Heuristic,
    init: u32,
    init_state: &State,
) -> Result<u32, Option<Limit>> {
    let (wg, wh, goal_on_generation) = match s.opts.search {
        SearchKind::Gbfs => (0.0, 1.0, true),
        SearchKind::Astar => (1.0, 1.0, false),
        SearchKind::WeightedAstar(w) => (1.0, w, false),
        _ => (0.0, 1.0, true),
    };
    let work0 = h.work();
    s.stats.evaluated += 1;
    let h0 = h.estimate(g, init_state);
    s.stats.initial_h = h0;
    if goal_on_generation && g.goal_holds(init_state) {
        return Ok(init);
    }
    let Some(h0) = h0 else {
        return Err(None);
    };
    let mut open = BinaryHeap::new();
    let mut seq = 0u64;
    open.push(Entry {
        f: wh * h0,
        h: h0,
        seq,
        id: init,
    });
    let mut succ = Vec::new();
    let mut eval_state = g.init.clone();
    while let Some(e) = open.pop() {
        if !goal_on_generation {
            s.store.load(e.id, &mut eval_state);
            if g.goal_holds(&eval_state) {
                return Ok(e.id);
            }
        }
        if let Some(l) = s.check_limits() {
            return Err(Some(l));
        }
        if s.work_limit
            .is_some_and(|w| h.work().saturating_sub(work0) >= w)
        {
            return Err(Some(Limit::Nodes));
        }
        succ.clear();
        let open_len = open.capacity();
        match expand_into(s, g, e.id, goal_on_generation, &mut succ, open_len) {
            Ok(Some(goal)) => return Ok(goal),
            Ok(None) => {}
            Err(l) => return Err(Some(l)),
        }
        for &id in &succ {
            s.store.load(id, &mut eval_state);
            s.stats.evaluated += 1;
            let Some(hv) = h.estimate(g, &eval_state) else {
                continue;
            };
            let depth = s.nodes.get(id as usize).map_or(0, |n| n.g) as f64;
            seq += 1;
            open.push(Entry {
                f: wg * depth + wh * hv,
                h: hv,
                seq,
                id,
            });
        }
        if !s.fits(open.len(), open.capacity()) {
            return Err(Some(Limit::Memory));
        }
    }
    Err(None)
}
