//! The column names a cycle CSV may use: the quantity (time, speed, grade) and its unit, in the
//! spellings people use. A header is compared after lower-casing and turning spaces, `-`, `/`,
//! brackets and parentheses into `_` (so `Speed (km/h)`, `speed [m/s]`, `vehicle_speed_mph` and
//! `Time [s]` are all understood); FASTSim's `time_seconds`, `speed_meters_per_second`, `cycSecs`,
//! `cycMps`, `cycGrade` too.

/// What a column holds, with the factor to SI (s, m/s, fraction).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Column {
    /// Time, s (factor 1).
    Time,
    /// Speed, multiplied by the factor to give m/s.
    Speed(f64),
    /// Grade, multiplied by the factor to give a fraction (rise over run).
    Grade(f64),
}

/// m/s per mile per hour (1 mi = 1609.344 m).
pub(super) const MPS_PER_MPH: f64 = 1609.344 / 3600.0;

fn normalise(header: &str) -> String {
    let mut out = String::new();
    for c in header.trim().chars().flat_map(char::to_lowercase) {
        let c = match c {
            ' ' | '-' | '/' | '(' | ')' | '[' | ']' | '.' => '_',
            '%' => {
                out.push_str(if out.is_empty() || out.ends_with('_') {
                    "pct"
                } else {
                    "_pct"
                });
                continue;
            }
            c => c,
        };
        if !(c == '_' && (out.is_empty() || out.ends_with('_'))) {
            out.push(c);
        }
    }
    out.trim_end_matches('_').to_string()
}

/// The column of a header, or `None` when it is not a cycle column.
pub(super) fn column(header: &str) -> Option<Column> {
    let h = normalise(header);
    let h = h.strip_prefix("vehicle_").unwrap_or(&h);
    match h {
        "time_s" | "time_seconds" | "time_sec" | "time_secs" | "time" | "t" | "t_s" | "seconds"
        | "cycsecs" => return Some(Column::Time),
        "cycmps" => return Some(Column::Speed(1.0)),
        "cycmph" => return Some(Column::Speed(MPS_PER_MPH)),
        "grade_pct" | "grade_percent" | "slope_pct" | "slope_percent" => return Some(Column::Grade(0.01)),
        "grade" | "cycgrade" | "grade_fraction" | "slope" => return Some(Column::Grade(1.0)),
        _ => {}
    }
    let unit = ["speed_", "velocity_", "v_"]
        .iter()
        .find_map(|p| h.strip_prefix(p))?;
    match unit {
        "mps" | "m_s" | "ms" | "meters_per_second" | "metres_per_second" | "m_per_s" => {
            Some(Column::Speed(1.0))
        }
        "kmh" | "km_h" | "kph" | "kmph" | "km_per_h" | "kilometers_per_hour" | "kilometres_per_hour" => {
            Some(Column::Speed(1.0 / 3.6))
        }
        "mph" | "mi_h" | "miles_per_hour" => Some(Column::Speed(MPS_PER_MPH)),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn common_spellings_are_understood() {
        for (h, c) in [
            ("time_s", Column::Time),
            ("Time [s]", Column::Time),
            ("cycSecs", Column::Time),
            ("speed_mps", Column::Speed(1.0)),
            ("speed_m_s", Column::Speed(1.0)),
            ("Speed (m/s)", Column::Speed(1.0)),
            ("speed_meters_per_second", Column::Speed(1.0)),
            ("speed_kmh", Column::Speed(1.0 / 3.6)),
            ("Speed (km/h)", Column::Speed(1.0 / 3.6)),
            ("vehicle speed [kph]", Column::Speed(1.0 / 3.6)),
            ("speed_mph", Column::Speed(MPS_PER_MPH)),
            ("Speed (mph)", Column::Speed(MPS_PER_MPH)),
            ("grade_pct", Column::Grade(0.01)),
            ("Grade (%)", Column::Grade(0.01)),
            ("grade", Column::Grade(1.0)),
        ] {
            assert_eq!(column(h), Some(c), "{h}");
        }
        for h in ["speed", "speed_furlongs", "temperature", ""] {
            assert_eq!(column(h), None, "{h}");
        }
    }
}
