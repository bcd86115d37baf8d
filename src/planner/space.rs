//! The search space: successor generation under discretised time and the store of
//! visited states with ε-duplicate detection.
//!
//! Successor semantics are those of [`crate::pddl::validate`], reproduced call for call
//! with the [`Grounded`] functions (in their compiled form, [`super::engine`], which is
//! bit-identical) so that states (and their floating-point values) are bit-identical to the
//! validator's replay of the plan:
//! - the initial state is `init` after events fire to a fixed point (validator step 1);
//! - an *action* successor applies one applicable ground action at the current time and
//!   then fires events to a fixed point (step 3: happenings at one time point run in
//!   order, each followed by events, so several actions at one time are allowed);
//! - the *wait* successor lets Δt pass: [`Grounded::step_processes`], then events to a fixed
//!   point, at time `(k + 1)·Δt` (step 2).
//!
//! A successor whose event cascade does not settle within the round limit, whose effects
//! conflict, or which violates a global state constraint (ENHSP's `:constraint`, checked
//! after the cascade, as the validator does), is discarded (the validator would reject
//! such a plan); an initial state that violates one leaves nothing to search.
//!
//! The store keeps every state once, as raw words (atom bitset, then fluent bit patterns).
//! Duplicates are detected on a *key*: the atoms, each fluent quantised to `trunc(v/ε)`
//! (exact bits if ε = 0, `-0` = `+0`, all NaNs equal), and the time step when a horizon is
//! set (otherwise time is not part of the key: no condition can read the clock, so two
//! states with equal atoms and fluents have the same futures). The hash is a fixed
//! function (a sum of mixed per-word terms, updated incrementally from the parent's), so
//! lookups are deterministic; hash values never order anything.

use super::engine::{copy_state, has_bit, set_bit, Cause, Engine};
use crate::pddl::ground::{Grounded, Scratch, State};

/// Marks a wait successor in [`Successor::action`].
pub const WAIT: u32 = u32::MAX;

/// Generates successors of states; owns the scratch buffers so that expansion never
/// allocates.
pub struct Space<'g> {
    g: &'g Grounded,
    delta: f64,
    rounds: usize,
    /// Last time step a state may have (`None` = unbounded).
    max_k: Option<u64>,
    scratch: Scratch,
    engine: Engine<'g>,
    /// The state being expanded.
    pub cur: State,
    /// The successor being built.
    pub next: State,
    /// The actions applicable in `cur`.
    applicable: Vec<u32>,
    /// Whether [`Space::expand`] prunes commuting actions when asked to.
    pruning: bool,
}

/// What the expansion of a state `X·a`, for a quiet action `a`, takes over from the
/// expansion of `X` ([`Space::expand`]).
#[derive(Debug, Clone, Copy)]
pub struct Inherit {
    /// The action `a`.
    pub after: u32,
    /// The actions applicable in `X` ([`Batch::applicable`]).
    pub applicable: Quiet,
    /// Those of them whose successors were quiet ([`Batch::quiet`]).
    pub quiet: Quiet,
}

/// Words of a [`Quiet`] set.
pub const QUIET_WORDS: usize = 4;

/// A set of actions (bit `i % 64` of word `i / 64` for action `i`).
pub type Quiet = [u64; QUIET_WORDS];

/// What produced a successor.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Successor {
    /// Action index, or [`WAIT`].
    pub action: u32,
    /// Time step of the successor.
    pub k: u64,
    /// Whether the happening's event cascade fired nothing (an action successor that
    /// differs from its parent only where the action writes).
    pub quiet: bool,
}

impl<'g> Space<'g> {
    /// A space over `g` with time step `delta`, cascade limit `rounds` and an optional
    /// horizon (latest time a state may have).
    pub fn new(g: &'g Grounded, delta: f64, rounds: usize, horizon: Option<f64>) -> Space<'g> {
        // A tiny slack so that a horizon on the grid (e.g. 5 with Δt 0.1) is included.
        let max_k = horizon.map(|h| ((h / delta) * (1.0 + 1e-12) + 1e-9).floor() as u64);
        Space {
            g,
            delta,
            rounds,
            max_k,
            scratch: g.scratch(),
            engine: Engine::new(g),
            cur: g.init.clone(),
            next: g.init.clone(),
            applicable: Vec::new(),
            pruning: false,
        }
    }

    /// Prune commuting actions in [`Space::expand`] (in models with at most `64 ·`
    /// [`QUIET_WORDS`] actions). Returns whether it will. Which actions commute is worked out
    /// at the first quiet successor (a search that never meets one does not pay for it).
    pub fn prune_commuting(&mut self) -> bool {
        self.pruning = self.engine.action_count() <= 64 * QUIET_WORDS;
        self.pruning
    }

    /// The atom words and fluents action `i`'s effects can write.
    pub fn writes(&self, i: usize) -> (&[u32], &[u32]) {
        self.engine.writes(i)
    }

    /// The grounded model.
    pub fn grounded(&self) -> &'g Grounded {
        self.g
    }

    /// Whether time is part of the duplicate key (a horizon is set).
    pub fn timed_key(&self) -> bool {
        self.max_k.is_some()
    }

    /// The initial state: `init`, then events at time 0. `None` if the cascade fails or
    /// the state violates a global constraint.
    pub fn initial(&mut self) -> Option<State> {
        let mut s = self.g.init.clone();
        self.g
            .fire_events(&mut s, self.rounds, &mut self.scratch)
            .ok()?;
        self.g.constraints_hold(&s).then_some(s)
    }

    /// Append every successor of `self.cur` at time step `k` to `batch`: actions in index
    /// order, then the wait step. Returns how many successors failed. `self.cur` must be an
    /// event fixed point (every state [`Space::initial`] returns or `expand` produces is
    /// one), which lets the cascades check only the events a happening can wake
    /// ([`Engine::fire_events_after`]). Successors are built in the batch's own buffers, so
    /// none is copied.
    ///
    /// `inherit`: when the caller wants commuting actions pruned ([`Space::prune_commuting`])
    /// and `self.cur` was made by a quiet action from a state `X` at the same time step,
    /// what `X`'s expansion found ([`Inherit`]). An action independent of that action is
    /// applicable here exactly when in `X`, so it is not tested again; one that comes
    /// before it and was quiet in `X` is left out: its successor is, bit for bit, `X` with
    /// the two applied the other way round (see docs/planner.md, "Commuting actions", for
    /// why breadth-first search loses nothing by it). The batch's sets are filled when
    /// pruning is on.
    pub fn expand(&mut self, k: u64, inherit: Option<&Inherit>, batch: &mut Batch) -> u64 {
        let mut failed = 0;
        let mut applicable = std::mem::take(&mut self.applicable);
        // (An inherited set means some engine found commuting pairs: this one works them
        // out too, so that every thread prunes alike.)
        let inherit =
            inherit.filter(|h| h.after != WAIT && self.pruning && self.engine.find_commuting());
        self.engine.applicable(
            &self.cur,
            &mut applicable,
            inherit.map(|h| (h.after as usize, &h.applicable[..])),
        );
        if self.pruning {
            for &i in &applicable {
                set_bit(&mut batch.applicable, i as usize);
            }
        }
        for &i in &applicable {
            if let Some(h) = inherit {
                if has_bit(&h.quiet, i as usize)
                    && self.engine.commutes_before(h.after as usize, i as usize)
                {
                    // Applicable and quiet here too (see [`Commute`](super::engine)).
                    set_bit(&mut batch.quiet, i as usize);
                    batch.pruned += 1;
                    continue;
                }
            }
            let i = i as usize;
            let next = batch.slot(&self.cur);
            if self.engine.apply_action(i, &self.cur, next).is_err()
                || self
                    .engine
                    .fire_events_after(next, self.rounds, Cause::Action(i))
                    .is_err()
                // A state violating a global constraint is no state of a plan. (Before the
                // quiet test: a violating successor is never taken as commuting.)
                || !self.g.constraints_hold(next)
            {
                failed += 1;
                continue;
            }
            // Without events, only the action's effects changed anything.
            let quiet = !self.engine.cascade_fired();
            if quiet && self.pruning && self.engine.find_commuting() {
                set_bit(&mut batch.quiet, i);
                // The sets serve `cur·i`'s expansion only if some action applicable here
                // is independent of `i`.
                batch.useful |= self
                    .engine
                    .independent_of(i)
                    .is_some_and(|row| row.iter().zip(&batch.applicable).any(|(r, a)| r & a != 0));
            }
            batch.commit(Successor {
                action: i as u32,
                k,
                quiet,
            });
        }
        self.applicable = applicable;
        if self.max_k.is_none_or(|m| k < m) {
            let next = batch.slot(&self.cur);
            copy_state(next, &self.cur);
            self.engine.step_processes(next, self.delta);
            if self
                .engine
                .fire_events_after(next, self.rounds, Cause::Wait)
                .is_err()
                || !self.g.constraints_hold(next)
            {
                failed += 1;
            } else {
                batch.commit(Successor {
                    action: WAIT,
                    k: k + 1,
                    quiet: false,
                });
            }
        }
        failed
    }
}

/// The successors of one expansion, kept so that they can be hashed and their store
/// memory prefetched together before they are inserted. The states are reused buffers, so
/// collecting allocates only while the largest expansion so far grows.
#[derive(Default)]
pub struct Batch {
    succ: Vec<Successor>,
    states: Vec<State>,
    /// Key sums ([`Store::key_sum`]), filled by the caller.
    pub hashes: Vec<u64>,
    /// The actions applicable in the parent, when pruning is on ([`Space::expand`]).
    pub applicable: Quiet,
    /// Those whose successors are quiet (pruned ones included), when pruning is on.
    pub quiet: Quiet,
    /// Whether the sets can serve a successor's expansion (a quiet successor by an action
    /// independent of another applicable one).
    pub useful: bool,
    /// Successors pruned as commuting.
    pub pruned: u64,
}

impl Batch {
    /// Forget the successors (keeping the buffers).
    pub fn clear(&mut self) {
        self.succ.clear();
        self.hashes.clear();
        self.applicable = [0; QUIET_WORDS];
        self.quiet = [0; QUIET_WORDS];
        self.useful = false;
        self.pruned = 0;
    }

    /// The buffer of the next successor (shaped like `like`, contents unspecified until
    /// written); it becomes successor [`Batch::len`] on [`Batch::commit`].
    pub fn slot(&mut self, like: &State) -> &mut State {
        let n = self.succ.len();
        if self.states.len() <= n {
            self.states.resize(n + 1, like.clone());
        }
        // `resize` made index `n` exist; the fallback is never taken.
        match self.states.get_mut(n) {
            Some(s) => s,
            None => unreachable!("slot {n} was just created"),
        }
    }

    /// Keep the state written into [`Batch::slot`] as successor `succ` (if `succ.quiet`,
    /// it differs from its parent only where the action's effects write,
    /// [`Space::writes`]).
    pub fn commit(&mut self, succ: Successor) {
        self.succ.push(succ);
    }

    /// Whether successor `i` differs from its parent only where its action writes.
    pub fn is_local(&self, i: usize) -> bool {
        self.succ.get(i).is_some_and(|s| s.quiet)
    }

    /// Number of successors.
    pub fn len(&self) -> usize {
        self.succ.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.succ.is_empty()
    }

    /// Successor `i` in generation order.
    pub fn get(&self, i: usize) -> Option<(Successor, &State)> {
        Some((*self.succ.get(i)?, self.states.get(i)?))
    }
}

/// A [`Batch`] written as differences from its parent, to move it to another thread cheaply:
/// per successor, the places (atom words, then fluents, numbered as in a stored row) whose
/// bits differ from the parent's, with the new bits, and the key sums. Read through
/// [`Rebuild`], it is the batch it was made from.
#[derive(Default)]
pub struct Diffs {
    succ: Vec<Successor>,
    hashes: Vec<u64>,
    /// One past each successor's last entry of `words`.
    ends: Vec<u32>,
    words: Vec<(u32, u64)>,
    /// [`Batch::applicable`], [`Batch::quiet`], [`Batch::useful`] and [`Batch::pruned`].
    applicable: Quiet,
    quiet: Quiet,
    useful: bool,
    pruned: u64,
}

impl Diffs {
    /// Prefetch every cache line of the lists (a read of them soon, typically by another
    /// thread than the one that wrote them). A hint only.
    pub fn prefetch(&self) {
        prefetch_lines(&self.succ);
        prefetch_lines(&self.hashes);
        prefetch_lines(&self.ends);
        prefetch_lines(&self.words);
    }
}

impl Batch {
    /// Write this batch, whose successors have parent `parent`, into `out` as differences.
    /// A successor marked local ([`Batch::commit`]) is compared only where its action
    /// writes (`writes`: the action's atom words and fluents, [`Space::writes`]), the
    /// others everywhere.
    pub fn diff_into<'w>(
        &self,
        parent: &State,
        out: &mut Diffs,
        writes: impl Fn(u32) -> (&'w [u32], &'w [u32]),
    ) {
        out.succ.clone_from(&self.succ);
        out.hashes.clone_from(&self.hashes);
        out.applicable = self.applicable;
        out.quiet = self.quiet;
        out.useful = self.useful;
        out.pruned = self.pruned;
        out.ends.clear();
        out.words.clear();
        let base = parent.atoms.len();
        for (i, st) in self.states.iter().take(self.succ.len()).enumerate() {
            let words = &mut out.words;
            match self.succ.get(i) {
                Some(succ) if self.is_local(i) => {
                    let (ws, fs) = writes(succ.action);
                    push_atoms(words, parent, st, ws.iter().map(|&j| j as usize));
                    push_fluents(words, base, parent, st, fs.iter().map(|&f| f as usize));
                }
                _ => {
                    push_atoms(words, parent, st, 0..parent.atoms.len());
                    push_fluents(words, base, parent, st, 0..parent.fluents.len());
                }
            }
            out.ends.push(out.words.len() as u32);
        }
    }
}

/// Append to `words` the atom words among `which` that differ between `parent` and `st`.
fn push_atoms(
    words: &mut Vec<(u32, u64)>,
    parent: &State,
    st: &State,
    which: impl Iterator<Item = usize>,
) {
    for j in which {
        if let (Some(&a), Some(&b)) = (parent.atoms.get(j), st.atoms.get(j)) {
            if a != b {
                words.push((j as u32, b));
            }
        }
    }
}

/// Append to `words` the fluents among `which` whose bits differ between `parent` and `st`
/// (as row places: `base` + fluent).
fn push_fluents(
    words: &mut Vec<(u32, u64)>,
    base: usize,
    parent: &State,
    st: &State,
    which: impl Iterator<Item = usize>,
) {
    for f in which {
        if let (Some(&a), Some(&b)) = (parent.fluents.get(f), st.fluents.get(f)) {
            if a.to_bits() != b.to_bits() {
                words.push(((base + f) as u32, b.to_bits()));
            }
        }
    }
}

/// Word `w` of `s` numbered as in a stored row (atom words, then fluents' bits).
fn row_word(s: &State, w: usize) -> Option<u64> {
    match w.checked_sub(s.atoms.len()) {
        None => s.atoms.get(w).copied(),
        Some(f) => s.fluents.get(f).map(|v| v.to_bits()),
    }
}

/// Write word `w` of `s` (numbered as in [`row_word`]).
fn set_row_word(s: &mut State, w: usize, bits: u64) {
    match w.checked_sub(s.atoms.len()) {
        None => {
            if let Some(a) = s.atoms.get_mut(w) {
                *a = bits;
            }
        }
        Some(f) => {
            if let Some(v) = s.fluents.get_mut(f) {
                *v = f64::from_bits(bits);
            }
        }
    }
}

/// The successors of one expansion as insertion reads them: in generation order, each with
/// its key sum, and its state (which a source that does not keep whole states builds in a
/// buffer of the caller's).
pub trait Successors {
    /// Number of successors.
    fn count(&self) -> usize;
    /// Successor `i` and its key sum.
    fn key(&self, i: usize) -> Option<(Successor, u64)>;
    /// The state of successor `i`, in `self` or built in `tmp` (shaped like the parent).
    fn state<'a>(&'a self, i: usize, tmp: &'a mut State) -> Option<&'a State>;
    /// The parent's applicable and quiet sets if they are useful, and the number of
    /// successors pruned ([`Batch::quiet`]).
    fn quiet(&self) -> (Option<(&Quiet, &Quiet)>, u64);
}

impl Successors for Batch {
    fn count(&self) -> usize {
        self.len()
    }

    fn key(&self, i: usize) -> Option<(Successor, u64)> {
        Some((*self.succ.get(i)?, *self.hashes.get(i)?))
    }

    fn state<'a>(&'a self, i: usize, _: &'a mut State) -> Option<&'a State> {
        self.states.get(i).filter(|_| i < self.succ.len())
    }

    fn quiet(&self) -> (Option<(&Quiet, &Quiet)>, u64) {
        let sets = self.useful.then_some((&self.applicable, &self.quiet));
        (sets, self.pruned)
    }
}

/// A [`Diffs`] with its parent: each successor's state is the parent with the differences
/// written over it, bit for bit the state it was made from.
///
/// [`Successors::state`] builds successor `i` in `tmp` from the one built there before (it
/// puts the parent's bits back where that one differed, then writes `i`'s differences), so
/// a successor costs its few differences rather than a copy of the whole state. That
/// relies on `tmp` being left as the last call made it: whoever calls must not change it
/// between calls on one `Rebuild` (the first call copies the parent).
pub struct Rebuild<'a> {
    /// The differences.
    pub diffs: &'a Diffs,
    /// The parent they were taken from.
    pub parent: &'a State,
    /// The successor `tmp` holds (as built by the last call).
    pub held: std::cell::Cell<Option<usize>>,
}

impl Rebuild<'_> {
    /// Entries `start..end` of the differences of successor `i`.
    fn range(&self, i: usize) -> Option<std::ops::Range<usize>> {
        let end = *self.diffs.ends.get(i)? as usize;
        let start = match i {
            0 => 0,
            _ => *self.diffs.ends.get(i - 1)? as usize,
        };
        Some(start..end)
    }
}

impl Successors for Rebuild<'_> {
    fn count(&self) -> usize {
        self.diffs.succ.len()
    }

    fn key(&self, i: usize) -> Option<(Successor, u64)> {
        Some((*self.diffs.succ.get(i)?, *self.diffs.hashes.get(i)?))
    }

    fn quiet(&self) -> (Option<(&Quiet, &Quiet)>, u64) {
        let d = self.diffs;
        (d.useful.then_some((&d.applicable, &d.quiet)), d.pruned)
    }

    fn state<'a>(&'a self, i: usize, tmp: &'a mut State) -> Option<&'a State> {
        let range = self.range(i)?;
        let base = self.parent.atoms.len();
        let same_shape = tmp.atoms.len() == base && tmp.fluents.len() == self.parent.fluents.len();
        match self.held.get().and_then(|j| self.range(j)) {
            Some(held) if same_shape => {
                for &(w, _) in self.diffs.words.get(held).unwrap_or(&[]) {
                    if let Some(bits) = row_word(self.parent, w as usize) {
                        set_row_word(tmp, w as usize, bits);
                    }
                }
            }
            _ => copy_state(tmp, self.parent),
        }
        for &(w, bits) in self.diffs.words.get(range)? {
            set_row_word(tmp, w as usize, bits);
        }
        self.held.set(Some(i));
        Some(tmp)
    }
}

/// Visited states, stored once each, with an open-addressing hash table over their keys.
pub struct Store {
    atom_words: usize,
    fluents: usize,
    words: usize,
    /// `1/ε`, or 0 for exact comparison.
    inv_eps: f64,
    timed: bool,
    data: Vec<u64>,
    ks: Vec<u64>,
    /// Key sums ([`Store::key_sum`]).
    sums: Vec<u64>,
    /// Slots: the high 32 bits of the state's hash, then its id; probing compares the hash
    /// bits in the slot itself, so a collision costs no random read of `sums` (those
    /// reads were the largest cost of the store on big searches).
    table: Vec<u64>,
    mask: usize,
}

const EMPTY: u64 = u64::MAX;
const HASH_BITS: u64 = 0xffff_ffff_0000_0000;
/// Slots [`Store::prefetch_row`] looks at: at half load at most, a probe sequence is
/// rarely longer.
const PROBE_HINT: usize = 4;

/// A hint that the cache line holding `x` will be read soon: a prefetch, which (unlike a
/// load) does not hold up the instructions after it, so the miss overlaps with other
/// work. It has no effect on any value. `safe_arch` wraps the SSE instruction (baseline
/// on x86-64) safely; elsewhere it is a no-op.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn prefetch<T>(x: &T) {
    safe_arch::prefetch_t0(x);
}

#[cfg(not(target_arch = "x86_64"))]
#[inline(always)]
fn prefetch<T>(_: &T) {}

/// [`prefetch`] every cache line `v` spans: one element per 64 bytes from the first (so
/// every line it starts on, whatever the alignment), then the last.
#[inline(always)]
fn prefetch_lines<T>(v: &[T]) {
    let per_line = (64 / std::mem::size_of::<T>().max(1)).max(1);
    v.iter().step_by(per_line).for_each(prefetch);
    if let Some(last) = v.last() {
        prefetch(last);
    }
}

#[inline]
fn mix(h: u64, w: u64) -> u64 {
    (h.rotate_left(5) ^ w).wrapping_mul(0x51_7c_c1_b7_27_22_0a_95)
}

impl Store {
    /// An empty store for states of `g`.
    pub fn new(g: &Grounded, epsilon: f64, timed: bool) -> Store {
        let atom_words = g.init.atoms.len();
        let fluents = g.init.fluents.len();
        Store {
            atom_words,
            fluents,
            words: atom_words + fluents,
            inv_eps: if epsilon > 0.0 { 1.0 / epsilon } else { 0.0 },
            timed,
            data: Vec::new(),
            ks: Vec::new(),
            sums: Vec::new(),
            table: vec![EMPTY; 1024],
            mask: 1023,
        }
    }

    /// A store with the same key (atoms, ε, timed) and no states: what a thread that only
    /// generates successors needs to compute their key sums ([`Store::key_sum_local`],
    /// [`Store::key_sum_from`]), which depend on the key alone.
    pub fn keys_only(&self) -> Store {
        Store {
            atom_words: self.atom_words,
            fluents: self.fluents,
            words: self.words,
            inv_eps: self.inv_eps,
            timed: self.timed,
            data: Vec::new(),
            ks: Vec::new(),
            sums: Vec::new(),
            table: vec![EMPTY; 1],
            mask: 0,
        }
    }

    /// Estimated bytes per stored state (data, time, hash, two table slots).
    pub fn bytes_per_state(&self) -> usize {
        8 * self.words + 8 + 8 + 2 * 8 * 2
    }

    /// Bytes in use (by capacity).
    pub fn bytes(&self) -> usize {
        8 * (self.data.capacity() + self.ks.capacity() + self.sums.capacity())
            + 8 * self.table.capacity()
    }

    /// Bytes the next insertion may add: the vectors that are full double, the table
    /// doubles when it reaches half load, otherwise one state's worth.
    pub fn next_insert_bytes(&self) -> usize {
        let mut b = 8 * self.words + 16;
        if self.data.len() + self.words > self.data.capacity() {
            b += 8 * self.data.capacity().max(self.words);
        }
        if self.ks.len() == self.ks.capacity() {
            b += 16 * self.ks.capacity().max(4);
        }
        if (self.ks.len() + 1) * 2 > self.table.len() {
            b += 8 * 2 * self.table.len();
        }
        b
    }

    /// An upper bound on what `n` more insertions can add to [`Store::bytes`], counting
    /// [`Store::next_insert_bytes`] for each (so every one of those estimates, made along
    /// the way, is at most the bound): `n` states' worth plus one doubling of each vector.
    /// `None` when `n` is too large for that (a vector could double twice).
    pub fn growth_bound(&self, n: usize) -> Option<usize> {
        let fits = n * self.words <= self.data.capacity()
            && n <= self.ks.capacity()
            && 2 * n <= self.table.len();
        fits.then(|| {
            n * (8 * self.words + 16)
                + 8 * self.data.capacity().max(self.words)
                + 16 * self.ks.capacity().max(4)
                + 8 * 2 * self.table.len()
        })
    }

    /// Number of stored states.
    pub fn len(&self) -> usize {
        self.ks.len()
    }

    /// Whether nothing is stored.
    pub fn is_empty(&self) -> bool {
        self.ks.is_empty()
    }

    #[inline]
    fn quantise(&self, v: f64) -> u64 {
        // Key layout (ε > 0): buckets of |v/ε| < 4.6e18 as i64 (so in [0, 2^62) or
        // (2^64 - 2^62, 2^64)); NaN at 3·2^62; larger values at 2^62 + bits/2 (in
        // [2^62, 3·2^62)), i.e. compared exactly, so huge values never collapse into one
        // saturated bucket.
        if v.is_nan() {
            // (With ε = 0 the key is the bit pattern and the canonical NaN is unambiguous.)
            return if self.inv_eps > 0.0 {
                3 << 62
            } else {
                0x7ff8_0000_0000_0000
            };
        }
        if self.inv_eps > 0.0 {
            let x = v * self.inv_eps;
            // Truncation is one instruction, unlike `round` (a libm call on baseline x86-64).
            if x.abs() < 4.6e18 {
                return (x as i64) as u64;
            }
            return (1 << 62) + (v.to_bits() >> 1);
        }
        // `+ 0.0` turns -0 into +0.
        (v + 0.0).to_bits()
    }

    /// The key's hash is a sum (wrapping) of one well-mixed term per word of the key, so
    /// that a successor's hash follows from its parent's by re-mixing only the words that
    /// changed ([`Store::key_sum_from`]): an action usually changes two or three of them.
    #[inline]
    fn term(pos: usize, x: u64) -> u64 {
        let mut z = x.wrapping_add((pos as u64 + 1).wrapping_mul(0x9e37_79b9_7f4a_7c15));
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// The key sum of `s` (the time is added by [`Store::finish`]).
    fn key_sum(&self, s: &State) -> u64 {
        let mut sum = 0u64;
        for (j, &w) in s.atoms.iter().enumerate() {
            sum = sum.wrapping_add(Self::term(j, w));
        }
        let base = s.atoms.len();
        for (i, &v) in s.fluents.iter().enumerate() {
            sum = sum.wrapping_add(Self::term(base + i, self.quantise(v)));
        }
        sum
    }

    /// The key sum of `s` from that of `parent` (equal to `self.key_sum(s)`: a word whose
    /// bits did not change has the same term).
    pub fn key_sum_from(&self, parent: &State, parent_sum: u64, s: &State) -> u64 {
        if parent.atoms.len() != s.atoms.len() || parent.fluents.len() != s.fluents.len() {
            return self.key_sum(s);
        }
        let mut sum = parent_sum;
        for (j, (&a, &b)) in parent.atoms.iter().zip(&s.atoms).enumerate() {
            if a != b {
                sum = sum
                    .wrapping_sub(Self::term(j, a))
                    .wrapping_add(Self::term(j, b));
            }
        }
        let base = s.atoms.len();
        for (i, (&a, &b)) in parent.fluents.iter().zip(&s.fluents).enumerate() {
            if a.to_bits() != b.to_bits() {
                sum = sum
                    .wrapping_sub(Self::term(base + i, self.quantise(a)))
                    .wrapping_add(Self::term(base + i, self.quantise(b)));
            }
        }
        sum
    }

    /// [`Store::key_sum_from`] for a successor that differs from `parent` at most in atom
    /// words `words` and fluents `fluents` (the places its action writes), looking at those
    /// only.
    pub fn key_sum_local(
        &self,
        parent: &State,
        parent_sum: u64,
        s: &State,
        words: &[u32],
        fluents: &[u32],
    ) -> u64 {
        if parent.atoms.len() != s.atoms.len() || parent.fluents.len() != s.fluents.len() {
            return self.key_sum(s);
        }
        let mut sum = parent_sum;
        for &j in words {
            let j = j as usize;
            if let (Some(&a), Some(&b)) = (parent.atoms.get(j), s.atoms.get(j)) {
                if a != b {
                    sum = sum
                        .wrapping_sub(Self::term(j, a))
                        .wrapping_add(Self::term(j, b));
                }
            }
        }
        let base = s.atoms.len();
        for &i in fluents {
            let i = i as usize;
            if let (Some(&a), Some(&b)) = (parent.fluents.get(i), s.fluents.get(i)) {
                if a.to_bits() != b.to_bits() {
                    sum = sum
                        .wrapping_sub(Self::term(base + i, self.quantise(a)))
                        .wrapping_add(Self::term(base + i, self.quantise(b)));
                }
            }
        }
        sum
    }

    /// Key sum of stored state `id`.
    pub fn sum(&self, id: u32) -> u64 {
        self.sums.get(id as usize).copied().unwrap_or(0)
    }

    /// The table hash of a key sum at time step `k`.
    #[inline]
    pub fn finish(&self, sum: u64, k: u64) -> u64 {
        let mut h = if self.timed { mix(sum, k) } else { sum };
        // Final avalanche so that the low bits used as the table index are well mixed.
        h ^= h >> 29;
        h = h.wrapping_mul(0xbf58_476d_1ce4_e5b9);
        h ^ (h >> 32)
    }

    fn same_key(&self, id: usize, s: &State, k: u64) -> bool {
        let base = id * self.words;
        let Some(row) = self.data.get(base..base + self.words) else {
            return false;
        };
        if self.timed && self.ks.get(id) != Some(&k) {
            return false;
        }
        let (atoms, fluents) = row.split_at(self.atom_words);
        // Equal bits are equal keys; quantising only where they differ makes the common
        // exact duplicate a plain comparison (a fold without early exit, so that it
        // vectorises).
        // (Word by word: `==` on the slices calls `memcmp`, dearer than one or two words.)
        atoms.len() == s.atoms.len()
            && atoms
                .iter()
                .zip(&s.atoms)
                .fold(true, |eq, (a, b)| eq & (a == b))
            && (fluents
                .iter()
                .zip(&s.fluents)
                .fold(true, |eq, (&a, &b)| eq & (a == b.to_bits()))
                || fluents.iter().zip(&s.fluents).all(|(&a, &b)| {
                    a == b.to_bits() || self.quantise(f64::from_bits(a)) == self.quantise(b)
                }))
    }

    /// Prefetch the table slot a lookup of hash `h` reads first. A hint only: it never
    /// changes what a lookup finds.
    #[inline]
    pub fn prefetch_slot(&self, h: u64) {
        if let Some(slot) = self.table.get((h as usize) & self.mask) {
            prefetch(slot);
        }
    }

    /// Prefetch every cache line of the row that a lookup of hash `h` will compare first:
    /// that of the first slot on `h`'s probe sequence (at most [`PROBE_HINT`] slots, up to
    /// an empty one) whose hash bits match. Reads the slots, so it pays off when they were
    /// prefetched ([`Store::prefetch_slot`]) some time before. A hint only.
    #[inline]
    pub fn prefetch_row(&self, h: u64) {
        let tag = h & HASH_BITS;
        let mut i = (h as usize) & self.mask;
        for _ in 0..PROBE_HINT {
            let Some(&slot) = self.table.get(i) else {
                return;
            };
            if slot == EMPTY {
                return;
            }
            if slot & HASH_BITS == tag {
                let id = slot as u32 as usize;
                self.prefetch_state(id as u32);
                if self.timed {
                    if let Some(k) = self.ks.get(id) {
                        prefetch(k);
                    }
                }
                return;
            }
            i = (i + 1) & self.mask;
        }
    }

    /// Prefetch every cache line of stored state `id`'s row (a [`Store::load`] of it soon).
    /// A hint only.
    #[inline]
    pub fn prefetch_state(&self, id: u32) {
        let base = id as usize * self.words;
        if let Some(row) = self.data.get(base..base + self.words) {
            prefetch_lines(row);
        }
    }

    /// Insert `s` (at time step `k`) unless a duplicate is stored. Returns the state's id and
    /// whether it is new.
    pub fn insert(&mut self, s: &State, k: u64) -> (u32, bool) {
        let sum = self.key_sum(s);
        self.insert_hashed(s, k, sum)
    }

    /// [`Store::insert`] with `sum = self.key_sum(s)` already computed.
    pub fn insert_hashed(&mut self, s: &State, k: u64, sum: u64) -> (u32, bool) {
        let h = self.finish(sum, k);
        let tag = h & HASH_BITS;
        let mut i = (h as usize) & self.mask;
        loop {
            let slot = self.table.get(i).copied().unwrap_or(EMPTY);
            if slot == EMPTY {
                break;
            }
            let id = slot as u32;
            if slot & HASH_BITS == tag && self.same_key(id as usize, s, k) {
                return (id, false);
            }
            i = (i + 1) & self.mask;
        }
        let id = self.ks.len() as u32;
        self.data.extend_from_slice(&s.atoms);
        self.data.extend(s.fluents.iter().map(|v| v.to_bits()));
        self.ks.push(k);
        self.sums.push(sum);
        if let Some(slot) = self.table.get_mut(i) {
            *slot = tag | id as u64;
        }
        if self.ks.len() * 2 > self.table.len() {
            self.grow();
        }
        (id, true)
    }

    fn grow(&mut self) {
        let n = self.table.len() * 2;
        self.table = vec![EMPTY; n];
        self.mask = n - 1;
        for (id, (&sum, &k)) in self.sums.iter().zip(&self.ks).enumerate() {
            let h = self.finish(sum, k);
            let mut i = (h as usize) & self.mask;
            while self.table.get(i).is_some_and(|&x| x != EMPTY) {
                i = (i + 1) & self.mask;
            }
            if let Some(slot) = self.table.get_mut(i) {
                *slot = (h & HASH_BITS) | id as u64;
            }
        }
    }

    /// Copy stored state `id` into `out` (which has the model's shape).
    pub fn load(&self, id: u32, out: &mut State) {
        let base = id as usize * self.words;
        if let Some(row) = self.data.get(base..base + self.words) {
            let (atoms, fluents) = row.split_at(self.atom_words);
            out.atoms.copy_from_slice(atoms);
            for (o, &b) in out.fluents.iter_mut().zip(fluents) {
                *o = f64::from_bits(b);
            }
        }
    }

    /// Time step of stored state `id`.
    pub fn k(&self, id: u32) -> u64 {
        self.ks.get(id as usize).copied().unwrap_or(0)
    }

    /// Number of fluents per state.
    pub fn fluent_count(&self) -> usize {
        self.fluents
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn store(eps: f64) -> Store {
        Store {
            atom_words: 0,
            fluents: 0,
            words: 0,
            inv_eps: if eps > 0.0 { 1.0 / eps } else { 0.0 },
            timed: false,
            data: Vec::new(),
            ks: Vec::new(),
            sums: Vec::new(),
            table: vec![EMPTY; 16],
            mask: 15,
        }
    }

    #[test]
    fn quantisation_buckets() {
        let s = store(1e-3);
        assert_eq!(s.quantise(0.0101), s.quantise(0.0109));
        assert_ne!(s.quantise(0.0101), s.quantise(0.0111));
        assert_eq!(s.quantise(-0.0), s.quantise(0.0));
        assert_eq!(s.quantise(f64::NAN), s.quantise(-f64::NAN));
        // Huge values are compared exactly, never in one saturated bucket.
        assert_ne!(s.quantise(1e300), s.quantise(2e300));
        assert_ne!(s.quantise(1e300), s.quantise(-1e300));
        assert_ne!(s.quantise(f64::NAN), s.quantise(-2.0));
        let exact = store(0.0);
        assert_ne!(exact.quantise(0.1 + 0.2), exact.quantise(0.3));
        assert_eq!(exact.quantise(-0.0), exact.quantise(0.0));
        assert_ne!(exact.quantise(f64::NAN), exact.quantise(-2.0));
    }
}
