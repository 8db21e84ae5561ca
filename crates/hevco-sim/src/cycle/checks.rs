//! The checks every cycle passes, whatever it was read from (a CSV file, a Python dict, samples): finite
//! numbers, strictly increasing times, and plausible values for a road vehicle (speeds up to
//! 250 km/h, time steps up to 10 s, grades within ±50 %). A value beyond them is refused with the
//! unit it most likely is in (km/h under a m/s column, milliseconds under a seconds column).

use crate::error::SimError;

use super::columns::Scales;
use super::{MAX_GRADE, MAX_SPEED_MPS, MAX_STEP_S, MAX_TIME_S};

/// Which quantity of a sample a message is about.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Field {
    /// The time.
    Time,
    /// The speed.
    Speed,
    /// The grade.
    Grade,
}

/// Samples in SI units (s, m/s, fraction).
pub(super) type Samples = (Vec<f64>, Vec<f64>, Vec<f64>);

/// The samples `raw` (time, speed, grade, in the units of `scales`) checked and converted to SI; `at`
/// names a sample's field in a message (file, line and column; or sample index).
pub(super) fn checked(
    raw: (&[f64], &[f64], &[f64]),
    scales: &Scales,
    at: impl Fn(usize, Field) -> String,
) -> Result<Samples, SimError> {
    let (raw_t, raw_v, raw_g) = raw;
    let n = raw_t.len();
    let (mut time_s, mut speed_mps, mut grade) = (
        Vec::with_capacity(n),
        Vec::with_capacity(n),
        Vec::with_capacity(n),
    );
    for i in 0..n {
        let t = time(i, raw_t, scales, &at)?;
        time_s.push(t);
        speed_mps.push(speed(raw_v[i], scales, || at(i, Field::Speed))?);
        grade.push(slope(raw_g[i], scales, || at(i, Field::Grade))?);
    }
    Ok((time_s, speed_mps, grade))
}

fn time(
    i: usize,
    raw_t: &[f64],
    scales: &Scales,
    at: &impl Fn(usize, Field) -> String,
) -> Result<f64, SimError> {
    let unit = scales.time_unit();
    let (t_raw, t) = (raw_t[i], raw_t[i] * scales.time);
    if !t_raw.is_finite() || t.abs() > MAX_TIME_S {
        return Err(SimError::invalid(
            at(i, Field::Time),
            show(t_raw),
            "a finite time within ±10 000 000 s",
        ));
    }
    let Some(&prev_raw) = i.checked_sub(1).map(|j| &raw_t[j]) else {
        return Ok(t);
    };
    let value = || format!("{} after {}", show(t_raw), show(prev_raw));
    if t_raw <= prev_raw {
        return Err(SimError::invalid(
            at(i, Field::Time),
            value(),
            "strictly increasing times",
        ));
    }
    let step_s = t - prev_raw * scales.time;
    if step_s > MAX_STEP_S {
        let hint = if unit == "s" && (100.0..=MAX_STEP_S * 1000.0).contains(&step_s) {
            format!(
                "; hint: a step of {} looks like milliseconds: name the column time_ms (or divide the times by 1000)",
                show(step_s)
            )
        } else {
            "; hint: resample the cycle (1 s is usual)".to_string()
        };
        return Err(SimError::invalid(
            at(i, Field::Time),
            format!("{} (a step of {} s)", value(), show(step_s)),
            format!("time steps of at most 10 s{hint}"),
        ));
    }
    Ok(t)
}

fn speed(v_raw: f64, scales: &Scales, at: impl Fn() -> String) -> Result<f64, SimError> {
    let v = v_raw * scales.speed;
    if v_raw.is_finite() && v_raw >= 0.0 && v <= MAX_SPEED_MPS * (1.0 + 1e-12) {
        return Ok(v);
    }
    let unit = scales.speed_unit();
    let max = match unit {
        "m/s" => format!("{MAX_SPEED_MPS:.2} m/s (250 km/h)"),
        "mph" => format!("{:.1} mph (250 km/h)", MAX_SPEED_MPS / scales.speed),
        _ => "250 km/h".to_string(),
    };
    let hint = if unit != "km/h" && v_raw.is_finite() && v_raw > 0.0 && v_raw <= 250.0 * (1.0 + 1e-12) {
        format!(
            "; hint: {} km/h would be plausible: if the speeds are in km/h, name the column speed_kmh",
            show(v_raw)
        )
    } else {
        String::new()
    };
    Err(SimError::invalid(
        at(),
        format!("{} {unit}", show(v_raw)),
        format!("a finite speed from 0 to {max}{hint}"),
    ))
}

fn slope(g_raw: f64, scales: &Scales, at: impl Fn() -> String) -> Result<f64, SimError> {
    let g = g_raw * scales.grade;
    if g_raw.is_finite() && g.abs() <= MAX_GRADE * (1.0 + 1e-12) {
        return Ok(g);
    }
    let (value, allowed) = if scales.grade == 1.0 {
        (
            show(g_raw),
            "a finite grade within ±0.5 (a fraction, rise over run: ±50 %)",
        )
    } else {
        (format!("{} %", show(g_raw)), "a finite grade within ±50 %")
    };
    Err(SimError::invalid(at(), value, allowed))
}

/// A number as a person would write it: plain for ordinary magnitudes, scientific for huge or tiny ones
/// (so that `1e300` does not print as 301 digits).
pub(super) fn show(x: f64) -> String {
    if x != 0.0 && x.is_finite() && !(1e-6..1e9).contains(&x.abs()) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}
