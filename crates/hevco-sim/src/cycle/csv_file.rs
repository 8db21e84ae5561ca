//! Reading a cycle from CSV: the delimiter (`,`, `;` or tab) found from the header line, the columns
//! by [`columns::layout`], the cells parsed, then the samples checked by [`checks::checked`].

use std::io::Read;

use crate::error::SimError;

use super::checks;
use super::{columns, excerpt, CycleRead, DriveCycle};

/// The delimiter of a CSV text: the one of `,`, `;` and tab found most often in its first line outside
/// quotes (`,` when none is).
fn delimiter(bytes: &[u8]) -> u8 {
    let first_line = bytes.split(|&b| b == b'\n').next().unwrap_or_default();
    let mut counts = [(b',', 0usize), (b';', 0), (b'\t', 0)];
    let mut quoted = false;
    for &b in first_line {
        if b == b'"' {
            quoted = !quoted;
        } else if !quoted {
            for (d, n) in &mut counts {
                if b == *d {
                    *n += 1;
                }
            }
        }
    }
    counts
        .iter()
        .fold((b',', 0), |best, &(d, n)| if n > best.1 { (d, n) } else { best })
        .0
}

impl DriveCycle {
    /// Reads a cycle from CSV (see the module docs for the columns); the notes (columns ignored) are
    /// dropped: [`DriveCycle::read_csv`] keeps them. `name` names the source in errors.
    ///
    /// ```
    /// let csv = "time_s,speed_kmh\n0,0\n1,3.6\n2,7.2\n";
    /// let c = hevco_sim::cycle::DriveCycle::from_csv_reader(csv.as_bytes(), "demo.csv").unwrap();
    /// assert_eq!(c.speed_mps()[2], 2.0);
    /// ```
    pub fn from_csv_reader<R: Read>(reader: R, name: &str) -> Result<Self, SimError> {
        Self::read_csv(reader, name).map(|read| read.cycle)
    }

    /// Reads a cycle from CSV with the notes a front-end shows (columns ignored).
    ///
    /// ```
    /// let csv = "time_s;speed_kmh;gear\n0;0;1\n1;3.6;1\n";
    /// let read = hevco_sim::cycle::DriveCycle::read_csv(csv.as_bytes(), "demo.csv").unwrap();
    /// assert_eq!(read.cycle.speed_mps()[1], 1.0);
    /// assert!(read.notes[0].contains("`gear` (column 3)"));
    /// ```
    pub fn read_csv<R: Read>(mut reader: R, name: &str) -> Result<CycleRead, SimError> {
        let mut bytes = Vec::new();
        reader
            .read_to_end(&mut bytes)
            .map_err(|e| SimError::parse(name, format!("cannot read: {e}")))?;
        let mut rdr = csv::ReaderBuilder::new()
            .delimiter(delimiter(&bytes))
            .trim(csv::Trim::All)
            .from_reader(bytes.as_slice());
        let headers = rdr
            .headers()
            .map_err(|e| SimError::parse(format!("{name}, line 1"), format!("cannot read the header: {e}")))?
            .clone();
        let headers: Vec<&str> = headers
            .iter()
            .map(|h| h.trim_start_matches('\u{feff}').trim())
            .collect();
        if headers.iter().all(|h| h.is_empty()) {
            return Err(SimError::parse(
                name,
                "empty file; expected a header such as `time_s,speed_mps` and at least 2 rows",
            ));
        }
        let layout = columns::layout(
            &headers,
            |idx| format!("{name}, line 1, column {}", idx + 1),
            &format!("{name}, line 1"),
        )?;
        let cols = [Some(layout.time), Some(layout.speed), layout.grade];
        let mut raw: [Vec<f64>; 3] = Default::default();
        let mut lines = Vec::new();
        for (row_idx, record) in rdr.records().enumerate() {
            let record = record.map_err(|e| row_error(&e, name, row_idx))?;
            let line = record.position().map_or(row_idx + 2, |p| p.line() as usize);
            for (values, col) in raw.iter_mut().zip(cols) {
                let Some(col) = col else {
                    values.push(0.0);
                    continue;
                };
                let text = record.get(col).unwrap_or("");
                let value = text.parse::<f64>().map_err(|_| {
                    SimError::invalid(
                        format!("{name}, line {line}, column {}", headers[col]),
                        format!("`{}`", excerpt(text)),
                        "a number",
                    )
                })?;
                values.push(value);
            }
            lines.push(line);
        }
        let (time_s, speed_mps, grade) =
            checks::checked((&raw[0], &raw[1], &raw[2]), &layout.scales, |i, f| {
                format!(
                    "{name}, line {}, column {}",
                    lines[i],
                    headers[layout.column_of(f)]
                )
            })?;
        if time_s.len() < 2 {
            return Err(SimError::invalid(
                name,
                format!("{} data row(s)", time_s.len()),
                "at least 2 data rows after the header",
            ));
        }
        Ok(layout.read(name, &headers, (time_s, speed_mps, grade)))
    }
}

/// A malformed row's error: the file and line, and what was wrong.
fn row_error(e: &csv::Error, name: &str, row_idx: usize) -> SimError {
    let line = e.position().map_or(row_idx + 2, |p| p.line() as usize);
    let location = format!("{name}, line {line}");
    match e.kind() {
        csv::ErrorKind::UnequalLengths {
            expected_len, len, ..
        } => SimError::invalid(
            location,
            format!("{len} fields"),
            format!("{expected_len} fields, one per header column"),
        ),
        csv::ErrorKind::Utf8 { .. } => SimError::parse(location, "the row is not UTF-8 text".to_string()),
        _ => SimError::parse(location, format!("malformed row: {e}")),
    }
}
