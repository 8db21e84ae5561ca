//! Drive cycles: speed (and grade) over time.
//!
//! [`DriveCycle::nedc`] builds the New European Driving Cycle exactly from the regulation's segment table
//! (UNECE R83/R101 Annex 4a: 4 × ECE-15 of 195 s + EUDC of 400 s = 1180 s, 11.03 km by the trapezoid
//! rule, 120 km/h maximum). Each segment is a constant acceleration between its breakpoints; the 2 s gear
//! change at 176–178 s of each ECE-15 is **held at 35 km/h** (the reading of the regulation's table; some
//! sources let the speed sag to 32 km/h there). Sampled at 1 s.
//!
//! CSV import ([`DriveCycle::read_csv`], [`DriveCycle::from_csv_reader`]): a header row naming the
//! columns, then one row per sample, delimited by `,`, `;` or tab (found from the header line).
//! Columns by name, in any order:
//! * time: `time_s` (or FASTSim's `time_seconds`, `cycSecs`), or `time_ms` (milliseconds);
//! * speed: `speed_mps` (or `speed_m_s`, FASTSim's `speed_meters_per_second`, `cycMps`), `speed_kmh`
//!   (`speed_kph`, …) or `speed_mph`; case, spaces and brackets are ignored (`Speed (km/h)`; see
//!   `cycle/columns.rs`);
//! * grade, optional: `grade_pct` (percent) or FASTSim's `grade` (a fraction, rise over run).
//!
//! Other columns (`road_type`, FASTSim-2's `cycRoadType`, `gear`, …) are ignored, and the note
//! [`CycleRead::notes`] names them (the CLI prints it, Python warns), so that a mistyped column is not
//! silently lost. The same columns, by the same names, make a cycle from a Python dict or DataFrame
//! ([`DriveCycle::from_columns`]). Any time step up to 10 s is allowed, and it may vary. A UTF-8
//! byte-order mark and CRLF line ends are accepted.
//!
//! Every cycle, whatever it is read from, passes the same checks (`cycle/checks.rs`): times finite,
//! within ±10⁷ s, strictly increasing, steps of at most 10 s; speeds finite, from 0 to 250 km/h;
//! grades finite with |grade| ≤ 50 %. A value beyond them is refused naming the file, line and column
//! (or sample), with the unit it most likely is in: km/h under a m/s column, milliseconds under a
//! seconds column.

use crate::error::SimError;

mod checks;
mod columns;
mod csv_file;

use checks::Field;
use columns::Scales;

/// Highest speed accepted in a cycle, m/s (250 km/h: above any road cycle; km/h written under a m/s
/// column usually lands beyond it).
pub const MAX_SPEED_MPS: f64 = 250.0 / 3.6;
/// Largest |time| accepted, s.
pub const MAX_TIME_S: f64 = 1.0e7;
/// Longest time step accepted, s (cycles are sampled at 1 s or faster; milliseconds written under a
/// seconds column give steps of 100 or more).
pub const MAX_STEP_S: f64 = 10.0;
/// Largest |grade| accepted, as a fraction.
pub const MAX_GRADE: f64 = 0.5;

/// A cycle as read from a file or from columns, with the notes a front-end shows its user (columns
/// ignored).
#[derive(Debug, Clone, PartialEq)]
pub struct CycleRead {
    /// The cycle.
    pub cycle: DriveCycle,
    /// One line each, naming the source: what was read differently from what was written.
    pub notes: Vec<String>,
}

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
        checks::checked((&time_s, &speed_mps, &grade), &Scales::SI, |i, field| {
            let column = match field {
                Field::Time => "time_s",
                Field::Speed => "speed_mps",
                Field::Grade => "grade",
            };
            format!("sample {i}, {column}")
        })
        .map_err(|e| e.within(name))?;
        Ok(Self {
            name: name.to_string(),
            time_s,
            speed_mps,
            grade,
        })
    }

    /// A cycle from named columns (a Python dict or DataFrame): the columns and units of a CSV file
    /// (module docs), each `None` when its values are not numbers (refused if it is a column the cycle
    /// needs, ignored otherwise). `name` names the source in messages.
    ///
    /// ```
    /// use hevco_sim::cycle::DriveCycle;
    /// let cols = [("time_s", Some(vec![0.0, 1.0])), ("speed_mph", Some(vec![0.0, 10.0])), ("road", None)];
    /// let read = DriveCycle::from_columns("dict", &cols).unwrap();
    /// assert!((read.cycle.speed_mps()[1] - 4.4704).abs() < 1e-12);
    /// assert_eq!(read.notes.len(), 1);
    /// ```
    pub fn from_columns<S: AsRef<str>>(
        name: &str,
        columns: &[(S, Option<Vec<f64>>)],
    ) -> Result<CycleRead, SimError> {
        let headers: Vec<&str> = columns.iter().map(|(h, _)| h.as_ref().trim()).collect();
        let layout = columns::layout(&headers, |i| format!("{name}, column `{}`", headers[i]), name)?;
        let values = |col: usize| -> Result<&[f64], SimError> {
            columns[col].1.as_deref().ok_or_else(|| {
                SimError::invalid(
                    format!("{name}, column `{}`", headers[col]),
                    "values that are not all numbers",
                    "numbers",
                )
            })
        };
        let (t, v) = (values(layout.time)?, values(layout.speed)?);
        let zeros = vec![0.0; t.len()];
        let g = layout.grade.map(values).transpose()?.unwrap_or(&zeros);
        for (col, len) in [
            (layout.speed, v.len()),
            (layout.grade.unwrap_or(layout.time), g.len()),
        ] {
            if len != t.len() {
                return Err(SimError::invalid(
                    format!("{name}, column `{}`", headers[col]),
                    format!("{len} values beside {} times", t.len()),
                    "one value per time",
                ));
            }
        }
        if t.len() < 2 {
            return Err(SimError::invalid(
                name,
                format!("{} sample(s)", t.len()),
                "at least 2 samples",
            ));
        }
        let (time_s, speed_mps, grade) = checks::checked((t, v, g), &layout.scales, |i, field| {
            format!("{name}, row {i}, column `{}`", headers[layout.column_of(field)])
        })?;
        Ok(layout.read(name, &headers, (time_s, speed_mps, grade)))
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

#[cfg(test)]
mod tests;

/// The road load of a CSV grade (inline: it reads `vehicle`, which reads cycles).
#[cfg(test)]
mod grade_tests {
    use super::*;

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
}
