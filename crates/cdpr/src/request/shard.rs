//! `shard`: `i/n`, shard `i` of `n` ([`Shard`]).

use super::{opt, RequestError};
use crate::shard::Shard;

/// Parses `i/n` (`1 ≤ i ≤ n`).
pub fn shard(s: &str) -> Result<Shard, RequestError> {
    s.split_once('/')
        .and_then(|(i, n)| Shard::new(i.trim().parse().ok()?, n.trim().parse().ok()?))
        .ok_or_else(|| {
            RequestError::new(
                opt::SHARD,
                format!("expected i/n with 1 ≤ i ≤ n (e.g. 2/8), got `{s}`"),
            )
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_i_of_n() {
        assert_eq!(shard("2/8").unwrap(), Shard::new(2, 8).unwrap());
        assert_eq!(shard(" 1 / 1").unwrap(), Shard::whole());
        for bad in ["0/3", "4/3", "1", "a/b", "1/0", "-1/3"] {
            assert_eq!(
                shard(bad).unwrap_err().to_string(),
                format!("--shard: expected i/n with 1 ≤ i ≤ n (e.g. 2/8), got `{bad}`")
            );
        }
    }
}
