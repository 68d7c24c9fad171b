//! The job queue of `cloth2tex batch` and `cargo xtask gen-data`: sharing
//! out a list of work items across machines ([`parse_shard`],
//! [`take_shard`]: shard `I/N` takes items I, I+N, I+2N, ..., 1-based, so N
//! machines together cover the list once) and across threads on one
//! machine ([`run_queue`]).

/// Parses `I/N` with 1 <= I <= N (for command-line parsers).
pub fn parse_shard(s: &str) -> Result<(usize, usize), String> {
    let bad = || format!("`{s}` is not a shard I/N with 1 <= I <= N");
    let (i, n) = s.split_once('/').ok_or_else(bad)?;
    let (i, n): (usize, usize) = (i.trim().parse().map_err(|_| bad())?, n.trim().parse().map_err(|_| bad())?);
    if i == 0 || i > n {
        return Err(bad());
    }
    Ok((i, n))
}

/// The items of shard `(i, n)` (all of them without a shard).
pub fn take_shard<T>(items: Vec<T>, shard: Option<(usize, usize)>) -> Vec<T> {
    match shard {
        Some((i, n)) => items.into_iter().skip(i - 1).step_by(n).collect(),
        None => items,
    }
}

/// `work` on every item with `jobs` threads pulling from one queue;
/// `done` sees each result as it finishes (for progress bars). Returns the
/// results in the items' order.
pub fn run_queue<T: Sync, R: Send>(items: &[T], jobs: usize, work: impl Fn(&T) -> R + Sync, done: impl Fn(&R) + Sync) -> Vec<R> {
    let next = std::sync::atomic::AtomicUsize::new(0);
    let results = std::sync::Mutex::new(Vec::with_capacity(items.len()));
    std::thread::scope(|s| {
        for _ in 0..jobs.clamp(1, items.len().max(1)) {
            s.spawn(|| loop {
                let k = next.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
                let Some(item) = items.get(k) else { break };
                let r = work(item);
                done(&r);
                results.lock().expect("no worker panicked").push((k, r));
            });
        }
    });
    let mut results = results.into_inner().expect("no worker panicked");
    results.sort_by_key(|(k, _)| *k);
    results.into_iter().map(|(_, r)| r).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_cover_the_list_once() {
        assert_eq!(parse_shard("3/16"), Ok((3, 16)));
        assert!(parse_shard("0/4").is_err() && parse_shard("5/4").is_err() && parse_shard("x").is_err());
        let mut all: Vec<u32> = (1..=3).flat_map(|i| take_shard((0..10).collect(), Some((i, 3)))).collect();
        all.sort();
        assert_eq!(all, (0..10).collect::<Vec<_>>());
        assert_eq!(take_shard(vec![1, 2, 3], Some((2, 2))), vec![2]);
    }

    #[test]
    fn the_queue_keeps_the_items_order() {
        let seen = std::sync::atomic::AtomicUsize::new(0);
        let items: Vec<u64> = (0..50).collect();
        let out = run_queue(&items, 3, |&x| x * x, |_| {
            seen.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
        });
        assert_eq!(out, items.iter().map(|x| x * x).collect::<Vec<_>>());
        assert_eq!(seen.into_inner(), 50);
    }
}
