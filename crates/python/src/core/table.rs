//! A CSV file of a study directory (`runs.csv`, `summary.csv`, `ranking.csv`,
//! `failures.csv`) as typed columns.

use std::path::Path;

use crate::error::Error;

/// One column: unsigned integers for the counting columns ([`INTEGER_COLUMNS`]: run numbers,
/// seeds — 64-bit, exact — and counts), else floats when every cell is a number or empty
/// (empty → NaN: a metric that is "none"; a column of no row is a float column), else text.
#[derive(Debug, Clone, PartialEq)]
pub enum Column {
    /// run numbers, replicates, seeds, counts
    U64(Vec<u64>),
    /// every cell a number (`inf`, `nan` included) or empty (NaN)
    F64(Vec<f64>),
    /// anything else, as written
    Text(Vec<String>),
}

/// The columns of the study tables that hold unsigned integers (docs/studies.md).
pub const INTEGER_COLUMNS: [&str; 6] = ["run", "cell", "replicate", "seed", "n", "n_failed"];

impl Column {
    fn of(name: &str, cells: Vec<String>) -> Column {
        if INTEGER_COLUMNS.contains(&name)
            && let Some(v) = cells.iter().map(|c| c.parse::<u64>().ok()).collect()
        {
            return Column::U64(v);
        }
        let number = |c: &str| -> Option<f64> {
            if c.is_empty() {
                Some(f64::NAN)
            } else {
                c.parse().ok()
            }
        };
        match cells
            .iter()
            .map(|c| number(c))
            .collect::<Option<Vec<f64>>>()
        {
            Some(values) => Column::F64(values),
            None => Column::Text(cells),
        }
    }

    /// Whether two columns hold the same values, NaN equal to NaN (bit for bit otherwise).
    pub fn same(&self, other: &Column) -> bool {
        match (self, other) {
            (Column::F64(a), Column::F64(b)) => {
                a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits())
            }
            (a, b) => a == b,
        }
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        match self {
            Column::U64(v) => v.len(),
            Column::F64(v) => v.len(),
            Column::Text(v) => v.len(),
        }
    }

    /// Whether the column has no row.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// A table: named columns in file order, all of one length.
pub type Table = Vec<(String, Column)>;

/// Reads the CSV file `path` (header, then rows) into columns.
pub fn read(path: &Path) -> Result<Table, Error> {
    let err = |message: String| Error::Table {
        path: path.to_owned(),
        message,
    };
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(true)
        .from_path(path)
        .map_err(|e| err(e.to_string()))?;
    let header: Vec<String> = reader
        .headers()
        .map_err(|e| err(e.to_string()))?
        .iter()
        .map(str::to_owned)
        .collect();
    let mut cells: Vec<Vec<String>> = vec![Vec::new(); header.len()];
    for record in reader.records() {
        let record = record.map_err(|e| err(e.to_string()))?;
        for (c, col) in cells.iter_mut().enumerate() {
            col.push(record.get(c).unwrap_or("").to_owned());
        }
    }
    Ok(header
        .into_iter()
        .zip(cells)
        .map(|(name, c)| {
            let col = Column::of(&name, c);
            (name, col)
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn columns_take_the_narrowest_type() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("t.csv");
        std::fs::write(
            &p,
            "run,seed,iae,status\n0,18446744073709551615,1.5,ok\n1,3,,\"fa,iled\"\n",
        )
        .unwrap();
        let t = read(&p).unwrap();
        assert_eq!(t[0], ("run".into(), Column::U64(vec![0, 1])));
        assert_eq!(t[1].1, Column::U64(vec![u64::MAX, 3]));
        assert!(t[2].1.same(&Column::F64(vec![1.5, f64::NAN])));
        assert!(!t[2].1.same(&Column::F64(vec![1.5, 0.0])));
        assert_eq!(t[3].1, Column::Text(vec!["ok".into(), "fa,iled".into()]));
    }

    #[test]
    fn a_missing_file_names_itself() {
        let e = read(Path::new("/nonexistent/runs.csv")).unwrap_err();
        assert!(e.to_string().contains("/nonexistent/runs.csv"), "{e}");
    }
}
