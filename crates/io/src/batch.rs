//! Several scenarios generated at once, the longest first.
//!
//! Splitting a list in halves (as a parallel iterator does) can leave one thread the two
//! longest walks of four and the other the two shortest. Taking the items one at a time from a
//! queue sorted by their cost, longest first (longest-processing-time-first scheduling), ends
//! with short ones filling in beside the long: on 2 threads the four built-in walks finish in
//! about half the time one thread takes.

use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

/// `work` on every item on `pool`'s threads, each thread taking the next item from a queue in
/// descending `cost` (ties in the order given), one item per task. The results come back in
/// the items' order.
///
/// ```
/// let pool = rayon::ThreadPoolBuilder::new().num_threads(2).build()?;
/// let lengths = [1, 5, 3];
/// assert_eq!(wrenchwalk_io::longest_first(&pool, &lengths, |n| *n, |n| n * 10), [10, 50, 30]);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn longest_first<T: Sync, R: Send>(
    pool: &rayon::ThreadPool,
    items: &[T],
    cost: impl Fn(&T) -> usize,
    work: impl Fn(&T) -> R + Sync,
) -> Vec<R> {
    let mut order: Vec<usize> = (0..items.len()).collect();
    order.sort_by_key(|&i| std::cmp::Reverse(cost(&items[i])));
    let next = AtomicUsize::new(0);
    let results: Vec<Mutex<Option<R>>> = items.iter().map(|_| Mutex::new(None)).collect();
    pool.scope(|scope| {
        for _ in 0..pool.current_num_threads().min(items.len()) {
            scope.spawn(|_| {
                while let Some(&i) = order.get(next.fetch_add(1, Ordering::Relaxed)) {
                    let answer = work(&items[i]);
                    *results[i].lock().unwrap_or_else(|e| e.into_inner()) = Some(answer);
                }
            });
        }
    });
    results
        .into_iter()
        .map(|slot| {
            slot.into_inner()
                .unwrap_or_else(|e| e.into_inner())
                // The scope returns once every queued item is worked (a panic in `work`
                // propagates out of it first).
                .expect("every item is worked")
        })
        .collect()
}
