//! One place where the `parallel` feature changes how work is spread, never what it computes:
//! every work item writes its pairs to its own buffer, and the caller sorts the union.

use crate::cloud::RawPair;

/// Runs `work` on every item of `items` and gathers the pairs. With the `parallel` feature and
/// at least `min_parallel` items, the items are split into chunks run by rayon; the set of
/// pairs is the same either way, and the collision list sorts it.
pub(crate) fn gather_pairs<T, F>(items: &[T], min_parallel: usize, work: F) -> Vec<RawPair>
where
    T: Sync,
    F: Fn(&T, &mut Vec<RawPair>) + Sync,
{
    let mut out = Vec::new();
    gather_pairs_into(items, min_parallel, work, &mut out);
    out
}

/// As [`gather_pairs`], into `out` (cleared first, its memory reused on the serial path).
pub(crate) fn gather_pairs_into<T, F>(
    items: &[T],
    min_parallel: usize,
    work: F,
    out: &mut Vec<RawPair>,
) where
    T: Sync,
    F: Fn(&T, &mut Vec<RawPair>) + Sync,
{
    out.clear();
    #[cfg(not(feature = "parallel"))]
    let _ = min_parallel;
    #[cfg(feature = "parallel")]
    {
        use rayon::prelude::*;
        // Small inputs are not worth waking the pool (on a loaded machine a hand-off can cost
        // more than the whole search).
        if items.len() >= min_parallel.max(2) && rayon::current_num_threads() > 1 {
            let chunk = items
                .len()
                .div_ceil(4 * rayon::current_num_threads())
                .max(16);
            let parts: Vec<Vec<RawPair>> = items
                .par_chunks(chunk)
                .map(|c| {
                    let mut out = Vec::new();
                    for item in c {
                        work(item, &mut out);
                    }
                    out
                })
                .collect();
            for part in parts {
                out.extend_from_slice(&part);
            }
            return;
        }
    }
    for item in items {
        work(item, out);
    }
}
