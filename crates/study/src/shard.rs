//! Shards of a study (docs/studies.md §4): `--shard K/N` (`0 ≤ K < N`) runs the runs with
//! `run mod N = K`. Shards cut with different `N` may be merged together as long as every run
//! of the study is in exactly one of them ([`check_cover`]).

use core::fmt;

use crate::error::{DirectoryError, StudyError};

/// The runs `run mod n = k`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Shard {
    /// this shard's index `K`
    pub k: u64,
    /// the number of shards `N` it was cut with
    pub n: u64,
}

impl Shard {
    /// The whole study, `0/1`.
    pub const WHOLE: Shard = Shard { k: 0, n: 1 };

    /// Parses `K/N`; the error names the argument.
    pub fn parse(text: &str) -> Result<Self, StudyError> {
        let bad = |message| StudyError::Shard {
            value: text.to_owned(),
            message,
        };
        let (k, n) = text
            .split_once('/')
            .ok_or_else(|| bad("expected K/N, e.g. 0/4"))?;
        let k: u64 = k
            .trim()
            .parse()
            .map_err(|_| bad("K must be an integer ≥ 0"))?;
        let n: u64 = n
            .trim()
            .parse()
            .map_err(|_| bad("N must be an integer ≥ 1"))?;
        if n == 0 {
            return Err(bad("N must be an integer ≥ 1"));
        }
        if k >= n {
            return Err(bad("need 0 ≤ K < N"));
        }
        Ok(Self { k, n })
    }

    /// Whether run `run` belongs to this shard.
    pub fn contains(&self, run: u64) -> bool {
        run % self.n == self.k
    }

    /// The shard's runs among `0 … total−1`, ascending.
    pub fn runs(&self, total: u64) -> impl Iterator<Item = u64> + use<> {
        let (k, n) = (self.k, self.n);
        (0..self.count(total)).map(move |i| k + i * n)
    }

    /// How many of `0 … total−1` belong to the shard.
    pub fn count(&self, total: u64) -> u64 {
        if self.k >= total {
            0
        } else {
            (total - self.k - 1) / self.n + 1
        }
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.k, self.n)
    }
}

/// Checks that `shards` (each with the name it is reported under, e.g. its directory) cover
/// the runs `0 … total−1` exactly once; the error names the first run missing or covered
/// twice, and the shards.
pub fn check_cover(shards: &[(String, Shard)], total: u64) -> Result<(), StudyError> {
    for run in 0..total {
        let mut owner: Option<&(String, Shard)> = None;
        for s in shards {
            if s.1.contains(run) {
                if let Some(o) = owner {
                    return Err(DirectoryError::Overlap {
                        run,
                        a: o.0.clone(),
                        a_shard: o.1.to_string(),
                        b: s.0.clone(),
                        b_shard: s.1.to_string(),
                    }
                    .into());
                }
                owner = Some(s);
            }
        }
        if owner.is_none() {
            let have: Vec<String> = shards
                .iter()
                .map(|s| format!("{} ({})", s.0, s.1))
                .collect();
            return Err(DirectoryError::MissingShard {
                run,
                have: have.join(", "),
            }
            .into());
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parse_and_runs() {
        let s = Shard::parse("1/3").unwrap();
        assert_eq!(s.runs(8).collect::<Vec<_>>(), [1, 4, 7]);
        assert_eq!(s.count(8), 3);
        assert_eq!(Shard::parse("2/3").unwrap().count(2), 0);
        assert_eq!(Shard::WHOLE.runs(3).collect::<Vec<_>>(), [0, 1, 2]);
        assert_eq!(s.to_string(), "1/3");
        for bad in ["3", "3/3", "-1/3", "a/3", "0/0", "1/x"] {
            let e = Shard::parse(bad).unwrap_err().to_string();
            assert!(e.starts_with(&format!("--shard {bad}: ")), "{e}");
        }
    }

    #[test]
    fn cover_with_mixed_n() {
        let sh = |name: &str, t: &str| (name.to_owned(), Shard::parse(t).unwrap());
        // 0/2 covers the even runs, 1/4 and 3/4 the odd ones
        check_cover(&[sh("a", "0/2"), sh("b", "1/4"), sh("c", "3/4")], 10).unwrap();
        let e = check_cover(&[sh("a", "0/2"), sh("b", "1/4")], 10).unwrap_err();
        assert_eq!(
            e.to_string(),
            "a shard is missing: run 3 is in none of a (0/2), b (1/4)"
        );
        let e = check_cover(&[sh("a", "0/2"), sh("b", "0/4"), sh("c", "1/2")], 10).unwrap_err();
        assert_eq!(
            e.to_string(),
            "shards overlap: run 0 is in both a (shard 0/2) and b (shard 0/4)"
        );
    }
}
