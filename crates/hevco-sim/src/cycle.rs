//! Drive cycles: speed (and grade) over time.
//!
//! [`DriveCycle::nedc`] builds the New European Driving Cycle exactly from the regulation's segment table
//! (UNECE R83/R101 Annex 4a: 4 × ECE-15 of 195 s + EUDC of 400 s = 1180 s, 11.03 km by the trapezoid
//! rule, 120 km/h maximum). Each segment is a constant acceleration between its breakpoints; the 2 s gear
//! change at 176–178 s of each ECE-15 is **held at 35 km/h** (the reading of the regulation's table; some
//! sources let the speed sag to 32 km/h there). Sampled at 1 s.
//!
//! CSV import ([`DriveCycle::from_csv_reader`]): a header row naming the columns, then one row per
//! sample. Accepted columns:
//! * time: `time_s` (or FASTSim's `time_seconds`, `cycSecs`);
//! * speed: `speed_mps` (or `speed_m_s`, FASTSim's `speed_meters_per_second`, `cycMps`), `speed_kmh`
//!   (`speed_kph`, …) or `speed_mph`; case, spaces and brackets are ignored (`Speed (km/h)`; see
//!   `cycle/columns.rs`);
//! * grade, optional: `grade_pct` (percent) or FASTSim's `grade` (a fraction, rise over run).
//!
//! Other columns are rejected by name (so that a mistyped column is not silently ignored). Any time step
//! is allowed, not only 1 s, and it may vary. A UTF-8 byte-order mark and CRLF line ends are accepted.
//! Times must be finite, within ±10⁷ s and strictly increasing, with steps of at most 3600 s; speeds finite, ≥ 0 and ≤ 500 km/h; grades finite with
//! |grade| ≤ 50 %.

use std::io::Read;

use crate::error::SimError;

mod columns;

/// Highest speed accepted in a cycle, m/s (500 km/h).
pub const MAX_SPEED_MPS: f64 = 500.0 / 3.6;
/// Largest |time| accepted, s.
pub const MAX_TIME_S: f64 = 1.0e7;
/// Longest time step accepted, s.
pub const MAX_STEP_S: f64 = 3600.0;
/// Largest |grade| accepted, as a fraction.
pub const MAX_GRADE: f64 = 0.5;

/// A drive cycle: samples of time, speed and grade.
#[derive(Debug, Clone, PartialEq)]
pub struct DriveCycle {
    /// Name shown in outputs (`"NEDC"`, or the file name).
    pub name: String,
    time_s: Vec<f64>,
    speed_mps: Vec<f64>,
    grade: Vec<f64>,
}

/// The regulation's ECE-15 elementary urban cycle: (segment end time s, speed at end km/h), starting at
/// (0 s, 0 km/h). Constant acceleration between breakpoints.
const ECE15_BREAKPOINTS: [(f64, f64); 25] = [
    (11.0, 0.0),
    (15.0, 15.0),
    (23.0, 15.0),
    (25.0, 10.0),
    (28.0, 0.0),
    (49.0, 0.0),
    (54.0, 15.0),
    (56.0, 15.0),
    (61.0, 32.0),
    (85.0, 32.0),
    (93.0, 10.0),
    (96.0, 0.0),
    (117.0, 0.0),
    (122.0, 15.0),
    (124.0, 15.0),
    (133.0, 35.0),
    (135.0, 35.0),
    (143.0, 50.0),
    (155.0, 50.0),
    (163.0, 35.0),
    (176.0, 35.0),
    (178.0, 35.0),
    (185.0, 10.0),
    (188.0, 0.0),
    (195.0, 0.0),
];

/// The regulation's EUDC extra-urban cycle (times from its own start).
const EUDC_BREAKPOINTS: [(f64, f64); 21] = [
    (20.0, 0.0),
    (25.0, 15.0),
    (27.0, 15.0),
    (36.0, 35.0),
    (38.0, 35.0),
    (46.0, 50.0),
    (48.0, 50.0),
    (61.0, 70.0),
    (111.0, 70.0),
    (119.0, 50.0),
    (188.0, 50.0),
    (201.0, 70.0),
    (251.0, 70.0),
    (286.0, 100.0),
    (316.0, 100.0),
    (336.0, 120.0),
    (346.0, 120.0),
    (362.0, 80.0),
    (370.0, 50.0),
    (380.0, 0.0),
    (400.0, 0.0),
];

impl DriveCycle {
    /// Builds a cycle from samples; `grade` is a fraction (rise over run) per sample.
    ///
    /// ```
    /// let c = hevco_sim::cycle::DriveCycle::new("ramp", vec![0.0, 1.0, 2.0], vec![0.0, 1.0, 2.0], vec![0.0; 3]).unwrap();
    /// assert_eq!(c.distance_m(), 2.0);
    /// ```
    pub fn new(name: &str, time_s: Vec<f64>, speed_mps: Vec<f64>, grade: Vec<f64>) -> Result<Self, SimError> {
        if time_s.len() < 2 {
            return Err(SimError::invalid(
                format!("{name}: samples"),
                time_s.len(),
                "at least 2 samples",
            ));
        }
        if speed_mps.len() != time_s.len() || grade.len() != time_s.len() {
            return Err(SimError::invalid(
                format!("{name}: sample counts"),
                format!(
                    "{} times, {} speeds, {} grades",
                    time_s.len(),
                    speed_mps.len(),
                    grade.len()
                ),
                "one speed and one grade per time",
            ));
        }
        for i in 0..time_s.len() {
            validate_sample(
                i,
                time_s[i],
                if i > 0 { Some(time_s[i - 1]) } else { None },
                speed_mps[i],
                grade[i],
            )
            .map_err(|e| e.within(name))?;
        }
        Ok(Self {
            name: name.to_string(),
            time_s,
            speed_mps,
            grade,
        })
    }

    /// The NEDC from the regulation's segment table, 1 s samples, 0–1180 s (1181 samples).
    ///
    /// ```
    /// let nedc = hevco_sim::cycle::DriveCycle::nedc();
    /// assert_eq!(nedc.duration_s(), 1180.0);
    /// assert!((nedc.distance_m() - 11_028.0).abs() < 1.0);
    /// ```
    pub fn nedc() -> Self {
        let mut breakpoints: Vec<(f64, f64)> = vec![(0.0, 0.0)];
        for rep in 0..4 {
            let t0 = 195.0 * f64::from(rep);
            breakpoints.extend(ECE15_BREAKPOINTS.iter().map(|(t, v)| (t0 + t, *v)));
        }
        breakpoints.extend(EUDC_BREAKPOINTS.iter().map(|(t, v)| (780.0 + t, *v)));
        let n = 1181;
        let mut time_s = Vec::with_capacity(n);
        let mut speed_mps = Vec::with_capacity(n);
        let mut seg = 0;
        for i in 0..n {
            let t = i as f64;
            while seg + 1 < breakpoints.len() - 1 && breakpoints[seg + 1].0 < t {
                seg += 1;
            }
            let (t_a, v_a) = breakpoints[seg];
            let (t_b, v_b) = breakpoints[seg + 1];
            let v_kmh = if t_b > t_a {
                v_a + (v_b - v_a) * (t - t_a) / (t_b - t_a)
            } else {
                v_b
            };
            time_s.push(t);
            speed_mps.push(v_kmh / 3.6);
        }
        Self {
            name: "NEDC".to_string(),
            time_s,
            speed_mps,
            grade: vec![0.0; n],
        }
    }

    /// Reads a cycle from CSV (see the module docs for the columns). `name` names the source in errors.
    ///
    /// ```
    /// let csv = "time_s,speed_kmh\n0,0\n1,3.6\n2,7.2\n";
    /// let c = hevco_sim::cycle::DriveCycle::from_csv_reader(csv.as_bytes(), "demo.csv").unwrap();
    /// assert_eq!(c.speed_mps()[2], 2.0);
    /// ```
    pub fn from_csv_reader<R: Read>(reader: R, name: &str) -> Result<Self, SimError> {
        let mut rdr = csv::ReaderBuilder::new().trim(csv::Trim::All).from_reader(reader);
        let headers = rdr
            .headers()
            .map_err(|e| SimError::parse(format!("{name}, line 1"), format!("cannot read the header: {e}")))?
            .clone();
        if headers.is_empty()
            || headers
                .iter()
                .all(|h| h.trim_start_matches('\u{feff}').is_empty())
        {
            return Err(SimError::parse(
                name,
                "empty file; expected a header such as `time_s,speed_mps` and at least 2 rows",
            ));
        }
        let mut time_col = None;
        let mut speed_col: Option<(usize, f64)> = None;
        let mut grade_col: Option<(usize, f64)> = None;
        for (idx, raw) in headers.iter().enumerate() {
            let h = raw.trim_start_matches('\u{feff}').trim();
            let slot_taken = |taken: bool| -> Result<(), SimError> {
                if taken {
                    Err(SimError::invalid(
                        format!("{name}, line 1, column {}", idx + 1),
                        format!("`{}`", excerpt(h)),
                        "each of time, speed and grade given once",
                    ))
                } else {
                    Ok(())
                }
            };
            match columns::column(h) {
                Some(columns::Column::Time) => {
                    slot_taken(time_col.is_some())?;
                    time_col = Some(idx);
                }
                Some(columns::Column::Speed(factor)) => {
                    slot_taken(speed_col.is_some())?;
                    speed_col = Some((idx, factor));
                }
                Some(columns::Column::Grade(factor)) => {
                    slot_taken(grade_col.is_some())?;
                    grade_col = Some((idx, factor));
                }
                None => {
                    return Err(SimError::invalid(
                        format!("{name}, line 1, column {}", idx + 1),
                        format!("unknown column `{}`", excerpt(h)),
                        "time_s (or `time`, `Time [s]`), a speed in m/s, km/h or mph (speed_mps, speed_m_s, \
                         speed_kmh, speed_kph, speed_mph, `Speed (km/h)`, …), optional grade_pct (percent) or \
                         grade (fraction)",
                    ))
                }
            }
        }
        let Some(time_col) = time_col else {
            return Err(SimError::invalid(
                format!("{name}, line 1"),
                "no time column",
                "a column named time_s (or time_seconds)",
            ));
        };
        let Some((speed_col, speed_factor)) = speed_col else {
            return Err(SimError::invalid(
                format!("{name}, line 1"),
                "no speed column",
                "a column named speed_mps (or speed_meters_per_second) or speed_kmh",
            ));
        };
        let column_name = |col: usize| headers[col].trim_start_matches('\u{feff}').trim().to_string();
        let time_name = column_name(time_col);
        let speed_name = column_name(speed_col);
        let grade_name = grade_col.map(|(col, _)| column_name(col));
        let speed_kmh = speed_factor != 1.0;
        let (speed_unit, speed_max) = if speed_kmh {
            ("km/h", "500 km/h".to_string())
        } else {
            ("m/s", format!("{MAX_SPEED_MPS:.2} m/s (500 km/h)"))
        };
        let (mut time_s, mut speed_mps, mut grade) = (Vec::new(), Vec::new(), Vec::new());
        for (row_idx, record) in rdr.records().enumerate() {
            let record = record.map_err(|e| {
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
                    csv::ErrorKind::Utf8 { .. } => {
                        SimError::parse(location, "the row is not UTF-8 text".to_string())
                    }
                    _ => SimError::parse(location, format!("malformed row: {e}")),
                }
            })?;
            let line = record.position().map_or(row_idx + 2, |p| p.line() as usize);
            let at = |col_name: &str| format!("{name}, line {line}, column {col_name}");
            let cell = |col: usize, col_name: &str| -> Result<f64, SimError> {
                let text = record.get(col).unwrap_or("");
                text.parse::<f64>()
                    .map_err(|_| SimError::invalid(at(col_name), format!("`{}`", excerpt(text)), "a number"))
            };
            let t = cell(time_col, &time_name)?;
            if !t.is_finite() || t.abs() > MAX_TIME_S {
                return Err(SimError::invalid(
                    at(&time_name),
                    show(t),
                    "a finite time within ±10 000 000 s",
                ));
            }
            if let Some(&prev) = time_s.last() {
                if t <= prev {
                    return Err(SimError::invalid(
                        at(&time_name),
                        format!("{} after {}", show(t), show(prev)),
                        "strictly increasing times",
                    ));
                }
                if t - prev > MAX_STEP_S {
                    return Err(SimError::invalid(
                        at(&time_name),
                        format!("{} after {}", show(t), show(prev)),
                        "time steps of at most 3600 s",
                    ));
                }
            }
            let v_raw = cell(speed_col, &speed_name)?;
            let v = v_raw * speed_factor;
            if !(v_raw.is_finite() && v_raw >= 0.0 && v <= MAX_SPEED_MPS * (1.0 + 1e-12)) {
                return Err(SimError::invalid(
                    at(&speed_name),
                    format!("{} {speed_unit}", show(v_raw)),
                    format!("a finite speed from 0 to {speed_max}"),
                ));
            }
            let g = match (grade_col, &grade_name) {
                (Some((col, factor)), Some(col_name)) => {
                    let g_raw = cell(col, col_name)?;
                    let g = g_raw * factor;
                    if !(g_raw.is_finite() && g.abs() <= MAX_GRADE * (1.0 + 1e-12)) {
                        let (value, allowed) = if factor == 1.0 {
                            (
                                show(g_raw),
                                "a finite grade within ±0.5 (a fraction, rise over run: ±50 %)",
                            )
                        } else {
                            (format!("{} %", show(g_raw)), "a finite grade within ±50 %")
                        };
                        return Err(SimError::invalid(at(col_name), value, allowed));
                    }
                    g
                }
                _ => 0.0,
            };
            time_s.push(t);
            speed_mps.push(v);
            grade.push(g);
        }
        if time_s.len() < 2 {
            return Err(SimError::invalid(
                name,
                format!("{} data row(s)", time_s.len()),
                "at least 2 data rows after the header",
            ));
        }
        Ok(Self {
            name: name.to_string(),
            time_s,
            speed_mps,
            grade,
        })
    }

    /// Times, s.
    pub fn time_s(&self) -> &[f64] {
        &self.time_s
    }

    /// Speeds, m/s.
    pub fn speed_mps(&self) -> &[f64] {
        &self.speed_mps
    }

    /// Grades, fraction (rise over run).
    pub fn grade(&self) -> &[f64] {
        &self.grade
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.time_s.len()
    }

    /// Never true (a cycle has at least two samples).
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Number of simulation steps (samples − 1).
    pub fn n_steps(&self) -> usize {
        self.time_s.len() - 1
    }

    /// Duration, s.
    pub fn duration_s(&self) -> f64 {
        self.time_s[self.time_s.len() - 1] - self.time_s[0]
    }

    /// Distance by the trapezoid rule, m.
    pub fn distance_m(&self) -> f64 {
        self.time_s
            .windows(2)
            .zip(self.speed_mps.windows(2))
            .map(|(t, v)| 0.5 * (v[0] + v[1]) * (t[1] - t[0]))
            .sum()
    }

    /// Highest speed, m/s.
    pub fn max_speed_mps(&self) -> f64 {
        self.speed_mps.iter().copied().fold(0.0, f64::max)
    }
}

/// A number as a person would write it: plain for ordinary magnitudes, scientific for huge or tiny ones
/// (so that `1e300` does not print as 301 digits).
fn show(x: f64) -> String {
    if x != 0.0 && x.is_finite() && !(1e-6..1e9).contains(&x.abs()) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

/// A cell or header as quoted in a message: control characters (a quoted CSV field may hold line
/// breaks) escaped and at most 40 characters, so that the message stays one short line.
fn excerpt(text: &str) -> String {
    const MAX_CHARS: usize = 40;
    let mut out = String::new();
    for (i, c) in text.chars().enumerate() {
        if i == MAX_CHARS {
            out.push('…');
            break;
        }
        if c.is_control() {
            out.extend(c.escape_default());
        } else {
            out.push(c);
        }
    }
    out
}

fn validate_sample(idx: usize, t: f64, prev_t: Option<f64>, v: f64, g: f64) -> Result<(), SimError> {
    if !t.is_finite() || t.abs() > MAX_TIME_S {
        return Err(SimError::invalid(
            format!("sample {idx}, time_s"),
            crate::error::fmt_num(t),
            "a finite time within ±10 000 000 s",
        ));
    }
    if let Some(prev) = prev_t {
        if t <= prev {
            return Err(SimError::invalid(
                format!("sample {idx}, time_s"),
                format!("{t} after {prev}"),
                "strictly increasing times",
            ));
        }
        if t - prev > MAX_STEP_S {
            return Err(SimError::invalid(
                format!("sample {idx}, time_s"),
                format!("{t} after {prev}"),
                "time steps of at most 3600 s",
            ));
        }
    }
    if !v.is_finite() || !(0.0..=MAX_SPEED_MPS).contains(&v) {
        return Err(SimError::invalid(
            format!("sample {idx}, speed"),
            format!("{v} m/s"),
            format!("a finite speed from 0 to {MAX_SPEED_MPS:.2} m/s (500 km/h)"),
        ));
    }
    if !g.is_finite() || g.abs() > MAX_GRADE {
        return Err(SimError::invalid(
            format!("sample {idx}, grade"),
            format!("{g} (fraction)"),
            "a finite grade within ±0.5 (±50 %)",
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nedc_matches_regulation_figures() {
        let nedc = DriveCycle::nedc();
        assert_eq!(nedc.len(), 1181);
        assert_eq!(nedc.duration_s(), 1180.0);
        // PROVENANCE: ECE 1018.3 m by trapezoid ×4 + EUDC 6954.9 m = 11 028 m.
        assert!(
            (nedc.distance_m() - 11_028.1).abs() < 0.5,
            "{}",
            nedc.distance_m()
        );
        assert!((nedc.max_speed_mps() * 3.6 - 120.0).abs() < 1e-9);
        // First ECE acceleration: 0 → 15 km/h in 4 s (11–15 s).
        assert!((nedc.speed_mps()[15] * 3.6 - 15.0).abs() < 1e-9);
        assert!((nedc.speed_mps()[13] * 3.6 - 7.5).abs() < 1e-9);
        // Gear change held at 35 km/h at 176–178 s.
        assert!((nedc.speed_mps()[177] * 3.6 - 35.0).abs() < 1e-9);
        assert_eq!(nedc.speed_mps()[1180], 0.0);
    }

    #[test]
    fn nedc_matches_reference_trace() {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../../shared/data/maps/nedc_1hz.csv"
        );
        let Ok(text) = std::fs::read_to_string(path) else {
            panic!("reference data missing at {path}");
        };
        let nedc = DriveCycle::nedc();
        let mut n = 0;
        for (i, line) in text.lines().skip(1).enumerate() {
            let cols: Vec<f64> = line.split(',').map(|c| c.parse().unwrap()).collect();
            assert_eq!(cols[0], nedc.time_s()[i]);
            assert!(
                (cols[2] - nedc.speed_mps()[i]).abs() < 1e-5,
                "t={} {} vs {}",
                cols[0],
                cols[2],
                nedc.speed_mps()[i]
            );
            n += 1;
        }
        assert_eq!(n, 1181);
    }

    #[test]
    fn fastsim_columns_and_bom_crlf_are_accepted() {
        let csv =
            "\u{feff}time_seconds,speed_meters_per_second,grade\r\n0,0,0\r\n0.5,1,0.01\r\n1.0,2,0.02\r\n";
        let c = DriveCycle::from_csv_reader(csv.as_bytes(), "f.csv").unwrap();
        assert_eq!(c.len(), 3);
        assert_eq!(c.grade()[2], 0.02);
        assert_eq!(c.time_s()[1], 0.5);
    }

    #[test]
    fn bad_rows_name_file_line_column_value() {
        let cases = [
            ("time_s,speed_mps\n0,0\n1,-1\n", "line 3", "-1 m/s"),
            ("time_s,speed_mps\n0,0\n0,1\n", "line 3", "strictly increasing"),
            ("time_s,speed_mps\n0,0\n1,abc\n", "column speed_mps", "`abc`"),
            ("time_s,speed_mps\n0,0\n1,NaN\n", "line 3", "NaN"),
            ("time_s,speed_kmh\n0,0\n1,10000\n", "line 3", "500 km/h"),
            ("time_s,velocity\n0,0\n", "unknown column `velocity`", "speed_mps"),
            ("speed_mps\n0\n1\n", "no time column", "time_s"),
            ("time_s,speed_mps\n0,0\n", "1 data row", "at least 2"),
            ("", "empty", "time_s"),
            ("time_s,speed_mps,grade_pct\n0,0,0\n1,1,80\n", "grade", "±50 %"),
        ];
        for (text, want_a, want_b) in cases {
            let err = DriveCycle::from_csv_reader(text.as_bytes(), "c.csv")
                .unwrap_err()
                .to_string();
            assert!(err.starts_with("c.csv"), "{err}");
            assert!(err.contains(want_a) && err.contains(want_b), "{text:?} → {err}");
        }
    }

    #[test]
    fn grade_pct_is_read_as_percent_and_grade_as_a_fraction() {
        // 5 % is a rise of 0.05 per unit run; the same hill given as a fraction is 0.05.
        let pct = "time_s,speed_mps,grade_pct\n0,10,0\n1,10,5\n2,10,-2.5\n3,10,50\n4,10,-50\n";
        let c = DriveCycle::from_csv_reader(pct.as_bytes(), "pct.csv").unwrap();
        let want = [0.0, 0.05, -0.025, 0.5, -0.5];
        for (got, want) in c.grade().iter().zip(want) {
            assert!((got - want).abs() < 1e-15, "grade_pct → {got}, want {want}");
        }
        let frac = "time_s,speed_mps,grade\n0,10,0\n1,10,0.05\n2,10,-0.025\n";
        let c = DriveCycle::from_csv_reader(frac.as_bytes(), "frac.csv").unwrap();
        assert_eq!(c.grade(), &[0.0, 0.05, -0.025]);
        // A fraction column holding a percent figure is too steep and is refused, not scaled.
        let wrong = "time_s,speed_mps,grade\n0,10,0\n1,10,5\n";
        assert!(DriveCycle::from_csv_reader(wrong.as_bytes(), "w.csv").is_err());
        // Just beyond ±50 % is refused in either unit.
        for text in [
            "time_s,speed_mps,grade_pct\n0,0,0\n1,1,50.001\n",
            "time_s,speed_mps,grade_pct\n0,0,0\n1,1,-50.001\n",
            "time_s,speed_mps,grade\n0,0,0\n1,1,0.50001\n",
        ] {
            assert!(
                DriveCycle::from_csv_reader(text.as_bytes(), "c.csv").is_err(),
                "{text:?}"
            );
        }
    }

    #[test]
    fn a_percent_grade_from_csv_gives_the_road_load_of_that_slope() {
        // 6 % at 15 m/s: grade power m·g·sin(atan 0.06)·v, sin(atan 0.06) = 0.06/√1.0036.
        let body = crate::vehicle::BodyParams::default();
        let csv = "time_s,speed_kmh,grade_pct\n0,54,0\n1,54,6\n";
        let c = DriveCycle::from_csv_reader(csv.as_bytes(), "hill.csv").unwrap();
        assert!((c.speed_mps()[1] - 15.0).abs() < 1e-12, "54 km/h is 15 m/s");
        let flat = DriveCycle::new("flat", vec![0.0, 1.0], vec![15.0, 15.0], vec![0.0, 0.0]).unwrap();
        let hill = crate::vehicle::WheelDemand::new(&body, &c).steps[0].pwr_wheel_w;
        let flat = crate::vehicle::WheelDemand::new(&body, &flat).steps[0].pwr_wheel_w;
        let (sin_a, cos_a) = (0.06 / 1.0036f64.sqrt(), 1.0 / 1.0036f64.sqrt());
        let m_g = body.mass_kg * body.gravity_m_s2;
        let roll = body.rolling_resistance_coefficient * m_g * 15.0;
        let want = flat + m_g * sin_a * 15.0 - roll * (1.0 - cos_a);
        assert!((hill - want).abs() < 1e-6, "{hill} W vs {want} W");
    }

    #[test]
    fn speed_units_and_distance() {
        let kmh = "time_s,speed_kmh\n0,0\n2,36\n5,36\n";
        let c = DriveCycle::from_csv_reader(kmh.as_bytes(), "k.csv").unwrap();
        assert_eq!(c.speed_mps()[1], 10.0);
        // Trapezoid: ½·(0 + 10)·2 + 10·3 = 40 m over 5 s.
        assert!((c.distance_m() - 40.0).abs() < 1e-12);
        assert_eq!(c.duration_s(), 5.0);
        assert_eq!(c.n_steps(), 2);
        assert_eq!(c.max_speed_mps(), 10.0);
        // 500 km/h is the limit, inclusive.
        assert!(DriveCycle::from_csv_reader("time_s,speed_kmh\n0,0\n1,500\n".as_bytes(), "k").is_ok());
        assert!(DriveCycle::from_csv_reader("time_s,speed_kmh\n0,0\n1,500.01\n".as_bytes(), "k").is_err());
    }
}
