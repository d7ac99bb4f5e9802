//! The engine's one parallel loop: every item of a slice is updated by a function that writes
//! only that item, so the result is the same for any thread count and any split. With one
//! thread, or too few items to pay for waking the pool, it is a plain iterator: no rayon job,
//! no futex, no work stealing (`--threads 1` never touches the pool).

use rayon::prelude::*;

/// Below this many items a loop runs on the calling thread even with several threads. Waking
/// the sleeping workers and joining them costs tens of microseconds a loop (and the woken
/// workers spin for a while after it); a block's integration or a pair's detection costs about
/// half a microsecond, so a loop must hold a few hundred items before two threads gain. At 64,
/// the 40-cube `decks/perf-pile40.deck` (about 100–200 slots) ran 2.2× slower on 2 threads than
/// on 1 (docs/performance.md).
pub(super) const MIN_PARALLEL: usize = 512;

/// Whether a loop over `len` items goes to the rayon pool.
#[inline]
pub(super) fn parallel(len: usize) -> bool {
    len >= MIN_PARALLEL && rayon::current_num_threads() > 1
}

/// Applies `f` to every item, in parallel when [`parallel`] says so. `f` must write only its
/// item (it gets `&mut T` and nothing else mutable), which makes the order irrelevant.
pub(super) fn for_each_mut<T, F>(items: &mut [T], f: F)
where
    T: Send,
    F: Fn(&mut T) + Sync + Send,
{
    if parallel(items.len()) {
        // A few chunks per thread: enough to balance uneven pairs, few enough steals.
        let chunk = (items.len() / (8 * rayon::current_num_threads())).max(8);
        items.par_iter_mut().with_min_len(chunk).for_each(f);
    } else {
        items.iter_mut().for_each(f);
    }
}
