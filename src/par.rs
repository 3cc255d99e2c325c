//! Independent pieces of work spread over the machine's cores, deterministically: [`map`]
//! gives its results in input order whichever thread computed them, so the output is the
//! same bytes on one core or many.
//!
//! The helpers are a rayon-core pool, built by the first map that spreads its work and kept
//! for the process. Measured on a two-core virtual machine: a thread spawned for each map is
//! queued on the spawning thread's core and starts only when that core blocks, a millisecond
//! or more later, in about one run in three; a sleeping thread is woken on its waker's core
//! and then shares it. So after a map each helper spins a while ([`LINGER`]) for the next,
//! the calling thread spins (as long) rather than sleeps while the helpers finish, and the
//! command line has each helper leave the calling thread's core ([`on_helper_start`]).

use std::cmp::Reverse;
use std::num::NonZeroUsize;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Mutex, OnceLock};
use std::thread;
use std::time::{Duration, Instant};

/// Below this much estimated work (in terms) a map runs on the calling thread: handing work
/// to a helper costs about what folding this many terms does.
const PARALLEL_WORK: usize = 1_000;

/// At most this many threads, whatever the machine has: each holds a piece of the result.
pub const MAX_THREADS: usize = 16;

static THREADS: OnceLock<usize> = OnceLock::new();

/// The helpers: `threads() − 1` of them, none on one core (or when the pool cannot start,
/// and then every map runs on the calling thread).
static HELPERS: OnceLock<Option<rayon_core::ThreadPool>> = OnceLock::new();

/// How long a helper spins after a map for the next one before it lets its core go. The
/// serial stretches between a derivation's maps are under a millisecond; the spinning
/// costs at most this much of one core after the last map.
const LINGER: Duration = Duration::from_millis(5);

/// Counts the maps begun: a lingering helper stops spinning when it changes.
static MAPS: AtomicUsize = AtomicUsize::new(0);

/// Keeps every helper running on its core for a while ([`LINGER`]), until the next map.
fn linger(pool: &rayon_core::ThreadPool) {
    let map = MAPS.load(Ordering::Acquire);
    for _ in 0..pool.current_num_threads() {
        pool.spawn(move || {
            let since = Instant::now();
            while MAPS.load(Ordering::Acquire) == map && since.elapsed() < LINGER {
                std::hint::spin_loop();
            }
        });
    }
}

/// Sets how many threads [`map`] uses (1 = the calling thread only), once, before the first
/// map; `false` when the number was already fixed (set, or taken from the machine).
pub fn set_threads(threads: NonZeroUsize) -> bool {
    THREADS.set(threads.get().min(MAX_THREADS)).is_ok()
}

/// The threads [`map`] uses: as set, else the cores this process may run on.
pub fn threads() -> usize {
    *THREADS.get_or_init(|| {
        thread::available_parallelism()
            .map_or(1, NonZeroUsize::get)
            .min(MAX_THREADS)
    })
}

/// What each helper thread runs first.
pub type Init = Box<dyn Fn() + Send + Sync>;

static INIT: OnceLock<fn() -> Option<Init>> = OnceLock::new();

/// Sets how the helpers start: when the first map that spreads its work builds them, `make`
/// runs on that map's thread, and what it gives runs first on each helper. (A process that
/// never spreads work stays on one thread, and glibc's allocator keeps its single-thread fast
/// path.) The command line moves each helper off the core the map's thread is on. `false`
/// when it was already set.
pub fn on_helper_start(make: fn() -> Option<Init>) -> bool {
    INIT.set(make).is_ok()
}

/// Starts the helpers now, when work that will be spread is about to begin (the equations of
/// motion call it first): a new thread can take a millisecond or more to be running, and
/// this gives it the derivation's first, serial steps to get there.
pub fn warm() {
    if let Some(pool) = helpers() {
        linger(pool);
    }
}

fn helpers() -> Option<&'static rayon_core::ThreadPool> {
    HELPERS
        .get_or_init(|| {
            let n = threads().saturating_sub(1);
            if n == 0 {
                return None;
            }
            let mut pool = rayon_core::ThreadPoolBuilder::new()
                .num_threads(n)
                .thread_name(|k| format!("dhomega-{}", k + 1));
            if let Some(init) = INIT.get().and_then(|make| make()) {
                pool = pool.start_handler(move |_| init());
            }
            pool.build().ok()
        })
        .as_ref()
}

/// One helper counted in a map's `busy` while it lives, a panic included.
struct Busy<'a>(&'a AtomicUsize);

impl<'a> Busy<'a> {
    fn enter(count: &'a AtomicUsize) -> Busy<'a> {
        count.fetch_add(1, Ordering::AcqRel);
        Busy(count)
    }
}

impl Drop for Busy<'_> {
    fn drop(&mut self) {
        self.0.fetch_sub(1, Ordering::AcqRel);
    }
}

/// `f` of every item, in the items' order. `cost` estimates an item's work: the items are
/// taken largest first, so that the last one started is small, and a map whose whole cost
/// is small runs on the calling thread.
pub fn map<T: Sync, R: Send>(
    items: &[T],
    cost: impl Fn(&T) -> usize,
    f: impl Fn(&T) -> R + Sync,
) -> Vec<R> {
    let total = items.iter().map(&cost).fold(0, usize::saturating_add);
    let workers = if total < PARALLEL_WORK { 1 } else { threads() };
    map_on(workers, items, cost, f)
}

/// [`map`] on `workers` threads (the calling one among them), whatever the cost; on fewer
/// when the pool has fewer helpers.
pub fn map_on<T: Sync, R: Send>(
    workers: usize,
    items: &[T],
    cost: impl Fn(&T) -> usize,
    f: impl Fn(&T) -> R + Sync,
) -> Vec<R> {
    let workers = workers.min(items.len());
    let pool = if workers < 2 { None } else { helpers() };
    let Some(pool) = pool else {
        return items.iter().map(f).collect();
    };
    // Lingering helpers stop spinning and take the work below.
    MAPS.fetch_add(1, Ordering::AcqRel);
    let extra = (workers - 1).min(pool.current_num_threads());
    let mut order: Vec<usize> = (0..items.len()).collect();
    order.sort_by_key(|&i| Reverse(cost(&items[i])));
    let next = AtomicUsize::new(0);
    let work = || {
        let mut done = Vec::new();
        while let Some(&i) = order.get(next.fetch_add(1, Ordering::Relaxed)) {
            done.push((i, f(&items[i])));
        }
        done
    };
    // Each helper's results; the scope returns once every helper is done (and passes a
    // helper's panic on to this thread).
    let finished: Mutex<Vec<Vec<(usize, R)>>> = Mutex::new(Vec::with_capacity(workers));
    // The helpers still computing an item. This thread spins rather than sleeps while they
    // finish: a sleeping thread is woken on the waker's core, and then shares it.
    let busy = AtomicUsize::new(0);
    let own = pool.in_place_scope(|scope| {
        for _ in 0..extra {
            scope.spawn(|_| {
                let _busy = Busy::enter(&busy);
                let done = work();
                finished
                    .lock()
                    .unwrap_or_else(std::sync::PoisonError::into_inner)
                    .push(done);
            });
        }
        let own = work();
        // For a while: past it this thread waits asleep, as the scope does.
        let since = Instant::now();
        while busy.load(Ordering::Acquire) > 0 && since.elapsed() < LINGER {
            std::hint::spin_loop();
        }
        own
    });
    linger(pool);
    let mut slots: Vec<Option<R>> = (0..items.len()).map(|_| None).collect();
    let helpers = finished
        .into_inner()
        .unwrap_or_else(std::sync::PoisonError::into_inner);
    for (i, r) in helpers.into_iter().flatten().chain(own) {
        slots[i] = Some(r);
    }
    slots
        .into_iter()
        .map(|r| r.expect("every item is taken once"))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn results_come_back_in_input_order_on_any_number_of_threads() {
        let items: Vec<u64> = (0..500).map(|i| (i * 7919) % 1009).collect();
        let expected: Vec<u64> = items.iter().map(|x| x * x + 1).collect();
        for workers in [1, 2, 3, 8] {
            let got = map_on(workers, &items, |&x| x as usize, |&x| x * x + 1);
            assert_eq!(got, expected, "{workers} threads");
        }
    }

    #[test]
    fn a_map_inside_a_map_and_maps_from_many_threads_finish_with_every_result() {
        let items: Vec<u64> = (0..40).collect();
        let inner = |&x: &u64| -> u64 {
            let parts: Vec<u64> = (0..x).collect();
            map_on(2, &parts, |_| 1, |&y| y * x).iter().sum()
        };
        // Σ_{y < x} y · x.
        let expected: Vec<u64> = items
            .iter()
            .map(|&x| x * x * x.saturating_sub(1) / 2)
            .collect();
        thread::scope(|s| {
            let runs: Vec<_> = (0..3)
                .map(|_| s.spawn(|| map_on(2, &items, |&x| x as usize, inner)))
                .collect();
            for run in runs {
                assert_eq!(run.join().unwrap(), expected);
            }
        });
    }

    #[test]
    fn every_item_is_computed_exactly_once() {
        let calls = AtomicUsize::new(0);
        let items: Vec<usize> = (0..97).collect();
        let got = map_on(
            4,
            &items,
            |_| 1,
            |&x| {
                calls.fetch_add(1, Ordering::Relaxed);
                x
            },
        );
        assert_eq!(got, items);
        assert_eq!(calls.load(Ordering::Relaxed), items.len());
    }

    #[test]
    fn a_panic_in_a_helper_reaches_the_caller() {
        let items: Vec<usize> = (0..64).collect();
        let caught = std::panic::catch_unwind(|| {
            map_on(
                2,
                &items,
                |_| 1,
                |&x| {
                    assert!(x != 40, "item 40");
                    x
                },
            )
        });
        assert!(caught.is_err());
    }
}
