//! The numeric CSV reader of `fis eval --inputs` and `frac apply --input`
//! (`fractrack_results::csv_table`) on arbitrary bytes, read to its end: an error is fine, a panic,
//! hang or unbounded allocation is a bug. Every row it gives has one finite value per column.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(mut table) = fractrack_results::csv_table::CsvTable::new(data, "fuzz.csv") else {
        return;
    };
    let columns = table.header().len();
    while let Ok(Some(row)) = table.next_row() {
        assert_eq!(row.values.len(), columns);
        assert!(row.values.iter().all(|v| v.is_finite()));
        assert!(row.line >= 2);
        for i in 0..columns {
            let _ = row.text(i);
        }
    }
});
