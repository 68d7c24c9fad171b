//! Argument parsers for counts with a stated range, checked before any work.

use clap::builder::RangedU64ValueParser;

/// A count in `lo..=hi` (the parser's error names the option and the range).
pub fn count(lo: u64, hi: u64) -> RangedU64ValueParser<usize> {
    RangedU64ValueParser::<usize>::new().range(lo..=hi)
}
