//! Breadth-first search with successor generation shared among threads
//! ([`PlanOptions::threads`](super::PlanOptions::threads) > 1).
//!
//! One thread (the caller's, the *owner*) owns the store, the node table and the queue and
//! does every insertion. The states at the front of the queue are handed out in *jobs* of
//! up to [`CHUNK`] consecutive states (a copy of each, its time step and key sum) that any
//! thread may claim and generate with its own [`Space`]; helpers claim from the front, the
//! owner (while the batch it needs next is still being generated) from the back, so that
//! they rarely want the same job. A helper returns each batch as differences from its
//! parent ([`Diffs`]: a few words per successor rather than whole states, which are slow to
//! move between cores), in the job's slot; the owner inserts the batches strictly in queue
//! order, reading each state through [`Rebuild`].
//!
//! Invariant (what makes the result independent of the thread count and of timing): a
//! state's batch is a pure function of the state and its time step ([`Space::expand`]:
//! each engine's memo is exact, so which engine generated a batch, and what it generated
//! before, changes nothing; a rebuilt state is bit for bit the generated one), and batches
//! are counted and inserted in the order in which sequential BFS pops their states. So
//! expansion order, ids, every count, every limit and the plan are those of
//! [`super::search`]'s BFS with one thread. Jobs in flight hold at most [`DEPTH`] states'
//! successors, outside the memory estimate like the sequential search's lookahead batches.
//!
//! If every helper has ended (they end when the search does, or by a panic), the owner
//! generates what is missing itself.

use super::request::{Limit, PlanOptions};
use super::search::{
    expand_hashed, generate_now, insert_batch, prefetch_rows, prefetch_slots, Generated, Search,
};
use super::space::{Batch, Diffs, Inherit, Rebuild, Space, Store};
use crate::pddl::ground::{Grounded, State};
use std::collections::VecDeque;
use std::sync::atomic::{AtomicBool, AtomicU64, AtomicUsize, Ordering};
use std::sync::{Mutex, PoisonError};

/// Most queued states handed out at once: enough that a helper rarely runs out of work
/// while the owner inserts, few enough that the batches stay in cache.
const DEPTH: usize = 256;

/// States per job: taking and returning a job costs a few cache lines moved between
/// cores, shared by this many expansions. (Measured on the military reference with
/// commutation pruning: 8 → 0.95, 16 → 0.99, 32 → 1.01–1.02 M expansions/s, with
/// `DEPTH` 128, 128, 256; 48 and 64 no better.)
const CHUNK: usize = 32;

/// Queued states whose rows are prefetched before they are handed out.
const ROW_AHEAD: usize = 4;

/// Batches after the next one that the owner takes early when they are back, so that
/// their table slots and rows are prefetched before their insertion.
const COLLECT_AHEAD: usize = 4;

/// One state of a job: its place in the queue order (`seq`), store id, what pruning needs
/// ([`Search::inherit_for`]), time step, key sum and a copy of it; after generation, its
/// batch as differences and the failed count.
struct Item {
    seq: u64,
    id: u32,
    /// [`Search::inherit_for`] of the state.
    inherit: Option<Inherit>,
    k: u64,
    sum: u64,
    parent: State,
    diffs: Diffs,
    failed: u64,
}

impl Item {
    fn rebuild(&self) -> Rebuild<'_> {
        Rebuild {
            diffs: &self.diffs,
            parent: &self.parent,
            held: std::cell::Cell::new(None),
        }
    }
}

/// Items boxed, so that filing and inserting them (several moves each) moves pointers, not
/// 300-byte items.
#[allow(clippy::vec_box)]
type Items = Vec<Box<Item>>;

/// Consecutive states of the queue, numbered in the order they were handed out.
struct Job {
    number: u64,
    items: Items,
}

/// Where a helper leaves a generated job (number modulo [`DEPTH`]: jobs in flight have
/// distinct slots), on a cache line of its own.
#[repr(align(128))]
#[derive(Default)]
struct Slot {
    ready: AtomicBool,
    done: Mutex<Option<Job>>,
}

/// Which job to claim.
#[derive(Clone, Copy, PartialEq)]
enum Pick {
    /// The lowest unclaimed one.
    First,
    /// The lowest, only if it is this one.
    Exactly(u64),
    /// The highest.
    Last,
}

/// What the threads share.
struct Shared {
    /// Unclaimed jobs, ascending numbers.
    jobs: Mutex<VecDeque<Job>>,
    /// How many jobs are unclaimed and the lowest unclaimed number (updated under the
    /// lock, read without it), so that a thread looking for work, or for whether its
    /// batch is taken, does not hold up the others by taking the lock.
    unclaimed: AtomicUsize,
    front: AtomicU64,
    slots: Vec<Slot>,
    /// Helpers still running.
    helpers: AtomicUsize,
    stop: AtomicBool,
}

impl Shared {
    fn claim(&self, pick: Pick) -> Option<Job> {
        if self.unclaimed.load(Ordering::Acquire) == 0 {
            return None;
        }
        if let Pick::Exactly(n) = pick {
            if self.front.load(Ordering::Acquire) != n {
                return None;
            }
        }
        let mut jobs = self.jobs.lock().unwrap_or_else(PoisonError::into_inner);
        let job = match pick {
            Pick::First => jobs.pop_front(),
            Pick::Exactly(n) if jobs.front().is_some_and(|j| j.number == n) => jobs.pop_front(),
            Pick::Exactly(_) => None,
            Pick::Last => jobs.pop_back(),
        };
        self.publish(&jobs);
        job
    }

    /// Update the lock-free view after a change to `jobs` (called with the lock held).
    fn publish(&self, jobs: &VecDeque<Job>) {
        self.unclaimed.store(jobs.len(), Ordering::Release);
        if let Some(j) = jobs.front() {
            self.front.store(j.number, Ordering::Release);
        }
    }

    fn slot(&self, number: u64) -> Option<&Slot> {
        self.slots.get((number % DEPTH as u64) as usize)
    }

    /// Leave a generated job in its slot.
    fn deliver(&self, job: Job) {
        if let Some(slot) = self.slot(job.number) {
            *slot.done.lock().unwrap_or_else(PoisonError::into_inner) = Some(job);
            slot.ready.store(true, Ordering::Release);
        }
    }

    /// Take generated job `number` from its slot, if it is there.
    fn collect(&self, number: u64) -> Option<Job> {
        let slot = self.slot(number)?;
        if !slot.ready.load(Ordering::Acquire) {
            return None;
        }
        let mut done = slot.done.lock().unwrap_or_else(PoisonError::into_inner);
        if done.as_ref().is_some_and(|j| j.number == number) {
            slot.ready.store(false, Ordering::Release);
            done.take()
        } else {
            None
        }
    }
}

/// Generate `item` into `batch` with `space` (`keys` supplies the key for the key sums);
/// returns how many successors failed.
fn generate_item(space: &mut Space<'_>, keys: &Store, item: &mut Item, batch: &mut Batch) -> u64 {
    std::mem::swap(&mut space.cur, &mut item.parent);
    let failed = expand_hashed(space, keys, (item.k, item.sum, item.inherit), batch);
    std::mem::swap(&mut space.cur, &mut item.parent);
    failed
}

/// Counts a helper out when it ends, however it ends.
struct Running<'a>(&'a AtomicUsize);

impl Drop for Running<'_> {
    fn drop(&mut self) {
        self.0.fetch_sub(1, Ordering::AcqRel);
    }
}

/// A helper thread: claim and generate jobs until the search stops.
fn helper(g: &Grounded, opts: &PlanOptions, keys: &Store, shared: &Shared) {
    let _running = Running(&shared.helpers);
    let mut space = Space::new(g, opts.delta, opts.max_cascade_rounds, opts.horizon);
    if opts.prune_commuting {
        space.prune_commuting();
    }
    let mut batch = Batch::default();
    let mut idle = 0u32;
    while !shared.stop.load(Ordering::Acquire) {
        match shared.claim(Pick::First) {
            Some(mut job) => {
                idle = 0;
                for item in &mut job.items {
                    item.failed = generate_item(&mut space, keys, item, &mut batch);
                    batch.diff_into(&item.parent, &mut item.diffs, |a| space.writes(a as usize));
                }
                shared.deliver(job);
            }
            None => {
                idle = idle.saturating_add(1);
                if idle < 256 {
                    std::hint::spin_loop();
                } else {
                    std::thread::yield_now();
                }
            }
        }
    }
}

/// BFS with `threads - 1` helper threads (see the module documentation).
pub(super) fn bfs(
    s: &mut Search<'_, '_>,
    g: &Grounded,
    init: u32,
    threads: usize,
) -> Result<u32, Option<Limit>> {
    let keys = s.store.keys_only();
    let helpers = threads.saturating_sub(1);
    let shared = Shared {
        jobs: Mutex::new(VecDeque::new()),
        unclaimed: AtomicUsize::new(0),
        front: AtomicU64::new(0),
        slots: (0..DEPTH).map(|_| Slot::default()).collect(),
        helpers: AtomicUsize::new(helpers),
        stop: AtomicBool::new(false),
    };
    let opts = s.opts;
    std::thread::scope(|scope| {
        for _ in 0..helpers {
            let (keys, shared) = (&keys, &shared);
            scope.spawn(move || helper(g, opts, keys, shared));
        }
        let result = owner(s, g, init, &keys, &shared);
        shared.stop.store(true, Ordering::Release);
        result
    })
}

/// A batch waiting for insertion: generated here, or by a helper (as differences).
enum Ready {
    Here(Generated),
    Helper(Box<Item>),
}

/// A batch waiting for insertion, and how far its memory is prefetched: 0 its own data
/// (differences from another core), 1 also its table slots, 2 also the stored rows those
/// point to. Each stage reads what the one before prefetched, so they are spread over
/// consecutive insertions.
struct Waiting {
    ready: Ready,
    stage: u8,
}

impl Waiting {
    fn new(ready: Ready) -> Waiting {
        if let Ready::Helper(item) = &ready {
            item.diffs.prefetch();
        }
        Waiting { ready, stage: 0 }
    }

    /// Prefetch the next stage, or every stage up to `upto`.
    fn advance(&mut self, store: &Store, upto: u8) {
        while self.stage < upto {
            match (&self.ready, self.stage) {
                (Ready::Here(gen), 0) => prefetch_slots(store, &gen.batch),
                (Ready::Here(gen), _) => prefetch_rows(store, &gen.batch),
                (Ready::Helper(item), 0) => prefetch_slots(store, &item.rebuild()),
                (Ready::Helper(item), _) => prefetch_rows(store, &item.rebuild()),
            }
            self.stage += 1;
        }
    }
}

/// A job handed out and not yet back: its number, first seq and size.
#[derive(Clone, Copy)]
struct Out {
    number: u64,
    first: u64,
    len: usize,
}

/// The owner's side: the queue, the jobs out, the batches back, and buffers to reuse.
struct Owner {
    queue: VecDeque<u32>,
    /// Jobs exist for `queue[..submitted]`, seqs `want..want + submitted`.
    submitted: usize,
    want: u64,
    jobs_made: u64,
    out: VecDeque<Out>,
    /// `waiting[j]` holds the batch of seq `want + j` once the owner has it.
    waiting: VecDeque<Option<Waiting>>,
    batches: Vec<Batch>,
    /// Items to reuse (their state and difference buffers with them).
    spare: Items,
    item_lists: Vec<Items>,
    /// Jobs made by one [`Owner::hand_out`], before they are published.
    made: Vec<Job>,
}

impl Owner {
    /// An item for stored state `id` at queue position `seq`.
    fn item(&mut self, g: &Grounded, s: &Search<'_, '_>, seq: u64, id: u32) -> Box<Item> {
        let store = &s.store;
        let mut item = self.spare.pop().unwrap_or_else(|| {
            Box::new(Item {
                seq,
                id,
                inherit: None,
                k: 0,
                sum: 0,
                parent: g.init.clone(),
                diffs: Diffs::default(),
                failed: 0,
            })
        });
        store.load(id, &mut item.parent);
        item.seq = seq;
        item.id = id;
        item.inherit = s.inherit_for(id);
        item.k = store.k(id);
        item.sum = store.sum(id);
        item.failed = 0;
        item
    }

    /// Hand out the front of the queue: whole jobs while there is room, a smaller one
    /// only when nothing is out (so that the queue's last states are not held back).
    fn hand_out(&mut self, g: &Grounded, s: &Search<'_, '_>, shared: &Shared) {
        let store = &s.store;
        loop {
            let left = self.queue.len() - self.submitted.min(self.queue.len());
            let room = DEPTH.saturating_sub(self.submitted);
            let len = CHUNK.min(left).min(room);
            if len == 0 || (len < CHUNK && self.submitted > 0) {
                break;
            }
            let mut items = self.item_lists.pop().unwrap_or_default();
            let first = self.want + self.submitted as u64;
            for j in 0..len {
                let pos = self.submitted + j;
                if let Some(&ahead) = self.queue.get(pos + ROW_AHEAD) {
                    store.prefetch_state(ahead);
                }
                if let Some(&id) = self.queue.get(pos) {
                    items.push(self.item(g, s, first + j as u64, id));
                }
            }
            self.submitted += len;
            self.waiting.extend((0..len).map(|_| None));
            self.out.push_back(Out {
                number: self.jobs_made,
                first,
                len,
            });
            self.made.push(Job {
                number: self.jobs_made,
                items,
            });
            self.jobs_made += 1;
        }
        if !self.made.is_empty() {
            let mut jobs = shared.jobs.lock().unwrap_or_else(PoisonError::into_inner);
            jobs.extend(self.made.drain(..));
            shared.publish(&jobs);
        }
    }

    /// Keep the batch of seq `seq` for its insertion.
    fn place(&mut self, seq: u64, ready: Ready) {
        let j = seq.wrapping_sub(self.want) as usize;
        if let Some(w) = self.waiting.get_mut(j) {
            *w = Some(Waiting::new(ready));
        }
    }

    /// Job `number` is back from a helper: keep its batches, forget it as out.
    fn file(&mut self, number: u64, mut items: Items) {
        self.out.retain(|o| o.number != number);
        for item in items.drain(..) {
            self.place(item.seq, Ready::Helper(item));
        }
        self.item_lists.push(items);
    }

    /// Generate job `job` here, keep its batches, forget it as out.
    fn run_here(&mut self, space: &mut Space<'_>, keys: &Store, mut job: Job) {
        self.out.retain(|o| o.number != job.number);
        for mut item in job.items.drain(..) {
            let mut batch = self.batches.pop().unwrap_or_default();
            let failed = generate_item(space, keys, &mut item, &mut batch);
            let gen = Generated {
                of: item.id,
                failed,
                batch,
            };
            self.place(item.seq, Ready::Here(gen));
            self.spare.push(item);
        }
        self.item_lists.push(job.items);
    }

    /// Take the jobs that are back and cover the next batches.
    fn collect(&mut self, shared: &Shared) {
        let horizon = self.want + 1 + COLLECT_AHEAD as u64;
        // Jobs cover consecutive seqs, so at most this many start below the horizon.
        let mut due = [u64::MAX; 1 + COLLECT_AHEAD];
        for (d, o) in due
            .iter_mut()
            .zip(self.out.iter().filter(|o| o.first < horizon))
        {
            *d = o.number;
        }
        for number in due.into_iter().filter(|&n| n != u64::MAX) {
            if let Some(job) = shared.collect(number) {
                self.file(job.number, job.items);
            }
        }
    }

    /// The job out that holds seq `seq`.
    fn job_of(&self, seq: u64) -> Option<u64> {
        self.out
            .iter()
            .find(|o| o.first <= seq && seq < o.first + o.len as u64)
            .map(|o| o.number)
    }
}

/// The owner's loop: sequential BFS whose batches come from jobs.
fn owner(
    s: &mut Search<'_, '_>,
    g: &Grounded,
    init: u32,
    keys: &Store,
    shared: &Shared,
) -> Result<u32, Option<Limit>> {
    let mut o = Owner {
        queue: VecDeque::from([init]),
        submitted: 0,
        want: 0,
        jobs_made: 0,
        out: VecDeque::new(),
        waiting: VecDeque::new(),
        batches: Vec::new(),
        spare: Vec::new(),
        item_lists: Vec::new(),
        made: Vec::new(),
    };
    let mut succ = Vec::new();
    loop {
        o.hand_out(g, s, shared);
        let Some(id) = o.queue.pop_front() else {
            return Err(None);
        };
        if let Some(l) = s.check_limits() {
            return Err(Some(l));
        }
        succ.clear();
        if !s.fits(o.queue.len(), o.queue.capacity()) {
            return Err(Some(Limit::Memory));
        }
        let open_len = o.queue.capacity();
        // Wait for this state's batch, generating meanwhile: its job if nobody has taken
        // it, else the last job.
        loop {
            o.collect(shared);
            if o.waiting.front().is_some_and(Option::is_some) {
                break;
            }
            let mine = o.job_of(o.want);
            let job = mine
                .and_then(|n| shared.claim(Pick::Exactly(n)))
                .or_else(|| shared.claim(Pick::Last));
            match job {
                Some(job) => o.run_here(&mut s.space, keys, job),
                // A helper that ended may have taken this state's job with it: then its
                // batch is made here.
                None if shared.helpers.load(Ordering::Acquire) == 0 => {
                    let batch = o.batches.pop().unwrap_or_default();
                    let gen = generate_now(s, id, batch);
                    o.place(o.want, Ready::Here(gen));
                }
                None => std::hint::spin_loop(),
            }
        }
        let Some(Some(mut w)) = o.waiting.pop_front() else {
            return Err(None);
        };
        o.want += 1;
        o.submitted = o.submitted.saturating_sub(1);
        w.advance(&s.store, 2);
        for (j, next) in o.waiting.iter_mut().take(2).enumerate() {
            if let Some(next) = next {
                next.advance(&s.store, 2 - j as u8);
            }
        }
        // Jobs follow the queue, so the batch is `id`'s; were it not, generating it here
        // would still be correct.
        let ready = match w.ready {
            Ready::Here(gen) if gen.of == id => Ready::Here(gen),
            Ready::Helper(item) if item.id == id => Ready::Helper(item),
            // (A helper's batch of another state is dropped; its item is not reused.)
            other => {
                let batch = match other {
                    Ready::Here(gen) => gen.batch,
                    Ready::Helper(_) => Batch::default(),
                };
                Ready::Here(generate_now(s, id, batch))
            }
        };
        let expanded = match ready {
            Ready::Here(gen) => {
                let r = insert_batch(
                    s,
                    g,
                    (id, gen.failed),
                    &gen.batch,
                    true,
                    &mut succ,
                    open_len,
                );
                o.batches.push(gen.batch);
                r
            }
            Ready::Helper(item) => {
                let r = insert_batch(
                    s,
                    g,
                    (id, item.failed),
                    &item.rebuild(),
                    true,
                    &mut succ,
                    open_len,
                );
                o.spare.push(item);
                r
            }
        };
        match expanded {
            Ok(Some(goal)) => return Ok(goal),
            Ok(None) => {}
            Err(l) => return Err(Some(l)),
        }
        o.queue.extend(succ.iter());
    }
}
