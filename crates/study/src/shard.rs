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

/// How many missing shards an error lists before "…".
const MISSING_LISTED: usize = 8;

/// The least common multiple of the shards' counts `N`, or `None` beyond `u64`.
fn period(shards: &[(String, Shard)]) -> Option<u64> {
    fn gcd(a: u64, b: u64) -> u64 {
        if b == 0 { a } else { gcd(b, a % b) }
    }
    shards
        .iter()
        .try_fold(1u64, |l, s| (l / gcd(l, s.1.n)).checked_mul(s.1.n))
}

/// Checks that `shards` (each with the name it is reported under, e.g. its directory) cover
/// the runs `0 … total−1` exactly once. The error names a shard given twice (and both places
/// it was given), two shards that share a run, or every shard that is missing: as `K/N` when
/// the shards given all have the same `N`, else as `K/L` for the runs `≡ K mod L`, `L` the
/// least common multiple of their `N`s.
pub fn check_cover(shards: &[(String, Shard)], total: u64) -> Result<(), StudyError> {
    for (i, b) in shards.iter().enumerate() {
        if let Some(a) = shards[..i].iter().find(|a| a.1 == b.1) {
            return Err(DirectoryError::GivenTwice {
                shard: b.1.to_string(),
                first: a.0.clone(),
                second: b.0.clone(),
            }
            .into());
        }
    }
    // which shards hold a run depends only on the run modulo the period: one period suffices
    let l = period(shards).unwrap_or(total);
    let mut missing = Vec::new();
    for run in 0..total.min(l) {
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
            missing.push(run);
        }
    }
    if missing.is_empty() {
        return Ok(());
    }
    let n = match shards.first() {
        Some(first) if shards.iter().all(|s| s.1.n == first.1.n) => first.1.n,
        _ => l,
    };
    let mut listed: Vec<String> = missing
        .iter()
        .take(MISSING_LISTED)
        .map(|k| format!("{k}/{n}"))
        .collect();
    if missing.len() > MISSING_LISTED {
        listed.push(format!("… ({} in all)", missing.len()));
    }
    let have: Vec<String> = shards
        .iter()
        .map(|s| format!("{} ({})", s.0, s.1))
        .collect();
    Err(DirectoryError::MissingShard {
        missing: listed.join(", "),
        run: missing[0],
        have: if have.is_empty() {
            "none".to_owned()
        } else {
            have.join(", ")
        },
    }
    .into())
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
            "shards missing: 3/4 (run 3 is in none of the shards given: a (0/2), b (1/4))"
        );
        // one N: the missing indexes by name
        let e = check_cover(&[sh("s1", "1/4")], 10).unwrap_err();
        assert_eq!(
            e.to_string(),
            "shards missing: 0/4, 2/4, 3/4 (run 0 is in none of the shards given: s1 (1/4))"
        );
        // a shard given twice is named with both places
        let e = check_cover(&[sh("s1", "1/2"), sh("again/s1", "1/2")], 10).unwrap_err();
        assert_eq!(e.to_string(), "shard 1/2 is given twice: s1 and again/s1");
        // many missing: listed up to a bound
        let e = check_cover(&[sh("a", "0/20")], 100)
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("shards missing: 1/20, 2/20, "), "{e}");
        assert!(e.contains("… (19 in all)"), "{e}");
        // a study of fewer runs than shards: only the shards that hold a run are needed
        check_cover(&[sh("a", "0/4"), sh("b", "1/4")], 2).unwrap();
        // a huge study is checked over one period, not run by run
        check_cover(&[sh("a", "0/2"), sh("b", "1/2")], u64::MAX).unwrap();
        let e = check_cover(&[sh("a", "0/2"), sh("b", "0/4"), sh("c", "1/2")], 10).unwrap_err();
        assert_eq!(
            e.to_string(),
            "shards overlap: run 0 is in both a (shard 0/2) and b (shard 0/4)"
        );
    }
}
