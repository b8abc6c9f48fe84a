//! Shards: shard `i` of `n` of a list of rows (poses, grid points, samples), for spreading
//! one batch over processes or machines (`--shard i/n` on the command line, `cdpr.dask` in
//! Python).
//!
//! A shard is a contiguous block of rows, `[(i − 1)·N/n, i·N/n)` for `N` rows (rounded down):
//! the shards of `1/n … n/n` cover every row once, in order, and their sizes differ by at
//! most one row. Concatenating the shards' outputs in shard order gives the whole batch's
//! output, so reassembling is concatenation.

use std::ops::Range;

/// Shard `number` of `count` (1-based: `1/4` … `4/4`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Shard {
    number: usize,
    count: usize,
}

impl Shard {
    /// Shard `number` of `count`; `None` unless `1 ≤ number ≤ count`.
    pub fn new(number: usize, count: usize) -> Option<Shard> {
        (number >= 1 && number <= count).then_some(Shard { number, count })
    }

    /// The whole batch (`1/1`).
    pub fn whole() -> Shard {
        Shard {
            number: 1,
            count: 1,
        }
    }

    /// The shard's number, 1-based.
    pub fn number(self) -> usize {
        self.number
    }

    /// How many shards there are.
    pub fn count(self) -> usize {
        self.count
    }

    /// Whether this is the whole batch (`1/1`).
    pub fn is_whole(self) -> bool {
        self.count == 1
    }

    /// The rows of this shard among `len` rows.
    pub fn range(self, len: usize) -> Range<usize> {
        let at = |k: usize| (k as u128 * len as u128 / self.count as u128) as usize;
        at(self.number - 1)..at(self.number)
    }
}

impl std::fmt::Display for Shard {
    /// `i/n`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.number, self.count)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_cover_every_row_once_in_order() {
        for len in [0, 1, 2, 7, 100, 2049] {
            for n in 1..=9 {
                let mut next = 0;
                for i in 1..=n {
                    let r = Shard::new(i, n).unwrap().range(len);
                    assert_eq!(r.start, next);
                    assert!(r.len() == len / n || r.len() == len / n + 1);
                    next = r.end;
                }
                assert_eq!(next, len);
            }
        }
        assert_eq!(Shard::whole().range(5), 0..5);
        assert_eq!(Shard::new(2, 3).unwrap().to_string(), "2/3");
        assert!(Shard::new(0, 3).is_none() && Shard::new(4, 3).is_none());
        assert_eq!(Shard::new(3, 3).unwrap().range(usize::MAX).end, usize::MAX);
    }
}
