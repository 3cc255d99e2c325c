//! Independent pieces of work spread over the machine's cores, deterministically: [`map`]
//! gives its results in input order whichever thread computed them, so the output is the
//! same bytes on one core or many.

use std::cmp::Reverse;
use std::num::NonZeroUsize;
use std::sync::OnceLock;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::thread;

/// Below this much estimated work (in terms) a map runs on the calling thread: starting a
/// thread costs about what folding this many terms does.
const PARALLEL_WORK: usize = 1_000;

/// At most this many threads, whatever the machine has: each holds a piece of the result.
pub const MAX_THREADS: usize = 16;

static THREADS: OnceLock<usize> = OnceLock::new();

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

/// [`map`] on `workers` threads (the calling one among them), whatever the cost.
pub fn map_on<T: Sync, R: Send>(
    workers: usize,
    items: &[T],
    cost: impl Fn(&T) -> usize,
    f: impl Fn(&T) -> R + Sync,
) -> Vec<R> {
    let workers = workers.min(items.len());
    if workers < 2 {
        return items.iter().map(f).collect();
    }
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
    let mut slots: Vec<Option<R>> = (0..items.len()).map(|_| None).collect();
    thread::scope(|scope| {
        let helpers: Vec<_> = (1..workers).map(|_| scope.spawn(work)).collect();
        let mut finished = vec![work()];
        for helper in helpers {
            match helper.join() {
                Ok(done) => finished.push(done),
                Err(panic) => std::panic::resume_unwind(panic),
            }
        }
        for (i, r) in finished.into_iter().flatten() {
            slots[i] = Some(r);
        }
    });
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
