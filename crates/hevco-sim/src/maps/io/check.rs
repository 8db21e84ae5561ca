//! The checks both map readers share: axes (finite, increasing), magnitudes, grids and curves of
//! accepted values, positive scalars, a lowest rated power; errors name the file, the key and what is
//! allowed.

use crate::error::{fmt_num, SimError};

pub(super) fn invalid_at(
    source: &str,
    key: &str,
    value: impl ToString,
    allowed: impl Into<String>,
) -> SimError {
    SimError::invalid(format!("{source}, key `{key}`"), value, allowed)
}

/// Finite, strictly increasing breakpoints, at least two.
pub(super) fn check_axis(source: &str, key: &str, points: &[f64]) -> Result<(), SimError> {
    if points.len() < 2 {
        return Err(invalid_at(
            source,
            key,
            format!("{} breakpoint(s)", points.len()),
            "at least 2 breakpoints",
        ));
    }
    for (idx, value) in points.iter().enumerate() {
        if !value.is_finite() {
            return Err(invalid_at(
                source,
                &format!("{key}[{idx}]"),
                fmt_num(*value),
                "finite numbers",
            ));
        }
        if idx > 0 && *value <= points[idx - 1] {
            return Err(invalid_at(
                source,
                &format!("{key}[{idx}]"),
                fmt_num(*value),
                format!(
                    "strictly increasing breakpoints (greater than {key}[{}] = {})",
                    idx - 1,
                    fmt_num(points[idx - 1])
                ),
            ));
        }
    }
    check_magnitude(source, key, points)
}

/// Largest |value| of an axis or a torque limit (rad/s, rpm, N·m): far beyond any vehicle, and small
/// enough that products of speeds, torques and the sizing scale stay finite.
pub(crate) const MAX_MAP_MAGNITUDE: f64 = 1e6;
/// Lowest efficiency accepted in a motor map: a lower one makes the electrical power (mechanical power
/// ÷ efficiency) unbounded, and interpolation rounding could turn it into 0.
pub(crate) const MIN_MAP_EFFICIENCY: f64 = 0.01;
/// Highest fuel rate accepted in an engine map, g/s (a 100 MW engine at 10 % efficiency burns 23 kg/s).
pub(crate) const MAX_FUEL_RATE_G_S: f64 = 1e5;
/// Lowest rated power (largest ω·T_max of the limit curve) of a map, W: the sizing scale is
/// `rated power / this`, so a map of almost no power would make every scaled torque and fuel rate
/// overflow.
pub(crate) const MIN_MAP_RATED_POWER_W: f64 = 1.0;

/// Every value within ±[`MAX_MAP_MAGNITUDE`].
pub(super) fn check_magnitude(source: &str, key: &str, values: &[f64]) -> Result<(), SimError> {
    if let Some((idx, value)) = values
        .iter()
        .enumerate()
        .find(|(_, v)| v.abs() > MAX_MAP_MAGNITUDE)
    {
        return Err(invalid_at(
            source,
            &format!("{key}[{idx}]"),
            fmt_num(*value),
            "values within ±1e6 (rad/s, rpm or N·m)",
        ));
    }
    Ok(())
}

/// The largest ω·T of a limit curve is at least [`MIN_MAP_RATED_POWER_W`].
pub(super) fn check_rated_power(
    source: &str,
    key: &str,
    speeds: &[f64],
    torques: &[f64],
) -> Result<(), SimError> {
    let rated_w = speeds.iter().zip(torques).map(|(w, t)| w * t).fold(0.0, f64::max);
    if rated_w >= MIN_MAP_RATED_POWER_W {
        Ok(())
    } else {
        Err(invalid_at(
            source,
            key,
            format!("a rated power (largest ω·T) of {} W", fmt_num(rated_w)),
            "a limit curve reaching at least 1 W",
        ))
    }
}

/// A grid of `rows.len() == row_axis.len()` rows of `col_axis.len()` values each, every value accepted
/// by `accept` (described by `allowed`); returns the row-major values.
#[allow(clippy::too_many_arguments)]
pub(super) fn check_grid(
    source: &str,
    key: &str,
    rows: &[Vec<f64>],
    (row_key, n_rows): (&str, usize),
    (col_key, n_cols): (&str, usize),
    accept: impl Fn(f64) -> bool,
    allowed: &str,
) -> Result<Vec<f64>, SimError> {
    if rows.len() != n_rows {
        return Err(invalid_at(
            source,
            key,
            format!("{} rows", rows.len()),
            format!("{n_rows} rows, one per `{row_key}` breakpoint"),
        ));
    }
    for (ix, row) in rows.iter().enumerate() {
        if row.len() != n_cols {
            return Err(invalid_at(
                source,
                &format!("{key}[{ix}]"),
                format!("{} columns", row.len()),
                format!("{n_cols} columns, one per `{col_key}` breakpoint"),
            ));
        }
        if let Some((iy, value)) = row.iter().enumerate().find(|(_, v)| !accept(**v)) {
            return Err(invalid_at(
                source,
                &format!("{key}[{ix}][{iy}]"),
                fmt_num(*value),
                allowed,
            ));
        }
    }
    Ok(rows.concat())
}

/// One value per breakpoint of the axis named `axis_key`, each accepted by `accept`.
pub(super) fn check_curve(
    source: &str,
    key: &str,
    values: &[f64],
    (axis_key, n_points): (&str, usize),
    accept: impl Fn(f64) -> bool,
    allowed: &str,
) -> Result<(), SimError> {
    if values.len() != n_points {
        return Err(invalid_at(
            source,
            key,
            format!("{} values", values.len()),
            format!("{n_points} values, one per `{axis_key}` breakpoint"),
        ));
    }
    if let Some((idx, value)) = values.iter().enumerate().find(|(_, v)| !accept(**v)) {
        return Err(invalid_at(
            source,
            &format!("{key}[{idx}]"),
            fmt_num(*value),
            allowed,
        ));
    }
    Ok(())
}

pub(super) fn check_scalar_positive(
    source: &str,
    key: &str,
    value: f64,
    unit: &str,
) -> Result<f64, SimError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(invalid_at(
            source,
            key,
            fmt_num(value),
            format!("a finite number > 0 {unit}"),
        ))
    }
}

pub(super) fn is_efficiency(v: f64) -> bool {
    v.is_finite() && v > 0.0 && v <= 1.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn magnitudes_up_to_a_million_pass_and_the_first_beyond_is_named() {
        // ±1e6 itself is accepted (rad/s, rpm or N·m of any real machine are far below it); the
        // first value beyond it is refused with its index.
        assert!(check_magnitude("m.toml", "t", &[1e6, -1e6, 0.0]).is_ok());
        let err = check_magnitude("m.toml", "max_torque_nm", &[1.0, -2e6, 3e6])
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("m.toml, key `max_torque_nm[1]`") && err.contains("±1e6"),
            "{err}"
        );
    }
}
