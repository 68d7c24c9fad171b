//! Sharding a list of work items across machines: shard `I/N` takes items
//! I, I+N, I+2N, ... (1-based), so N machines together cover the list once.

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
}
