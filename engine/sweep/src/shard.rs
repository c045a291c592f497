//! `--shard K/N`: a deterministic 1/N slice of a sweep's variants, for job arrays.

use crate::axes::Variant;
use std::fmt;
use std::str::FromStr;

/// Shard `index` (1-based) of `count`: the variants whose index mod `count` is `index - 1`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// 1-based shard number K, in `1..=count`.
    pub index: usize,
    /// The number of shards N, at least 1.
    pub count: usize,
}

impl Shard {
    /// Whether the variant at `variant_index` belongs to this shard.
    pub fn contains(&self, variant_index: usize) -> bool {
        variant_index % self.count == self.index - 1
    }

    /// The variants of this shard, in order.
    pub fn select<'a>(&self, variants: &'a [Variant]) -> Vec<&'a Variant> {
        variants.iter().filter(|v| self.contains(v.index)).collect()
    }
}

impl FromStr for Shard {
    type Err = String;

    /// `K/N` with 1 ≤ K ≤ N.
    fn from_str(s: &str) -> Result<Self, String> {
        let bad = || format!("`{s}` is not K/N with 1 <= K <= N (e.g. 3/8)");
        let (k, n) = s.split_once('/').ok_or_else(bad)?;
        let index: usize = k.trim().parse().map_err(|_| bad())?;
        let count: usize = n.trim().parse().map_err(|_| bad())?;
        if index == 0 || index > count {
            return Err(bad());
        }
        Ok(Self { index, count })
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}
