//! Checks of values the front-ends take from their users (command-line flags, Python keyword
//! arguments), one wording for both: each returns the message's tail, the front-end puts the name of
//! its flag or argument before it.

/// `v` outside `[lo, hi]` (or not finite): "got V; allowed: a number from LO to HI UNIT".
pub fn range_error(v: f64, lo: f64, hi: f64, unit: &str) -> Option<String> {
    (!(v.is_finite() && v >= lo && v <= hi)).then(|| {
        format!(
            "got {}; allowed: a number from {lo} to {hi} {unit}",
            hevco_sim::error::fmt_num(v)
        )
    })
}

/// A cycle argument `FILE[@WEIGHT]` split into the file and its weight (`None` without `@`); the
/// weight must be a number > 0.
pub fn split_cycle_weight(spec: &str) -> Result<(&str, Option<f64>), String> {
    match spec.rsplit_once('@') {
        Some((path, w)) => w
            .trim()
            .parse()
            .ok()
            .filter(|w: &f64| w.is_finite() && *w > 0.0)
            .map(|weight| (path, Some(weight)))
            .ok_or_else(|| format!("got weight `{w}`; allowed: FILE@WEIGHT with a weight > 0")),
        None => Ok((spec, None)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_and_weights() {
        assert_eq!(range_error(5.0, 1.0, 10.0, "kW"), None);
        assert_eq!(
            range_error(f64::NAN, 1.0, 10.0, "kW").unwrap(),
            "got NaN; allowed: a number from 1 to 10 kW"
        );
        assert_eq!(split_cycle_weight("udds@0.4"), Ok(("udds", Some(0.4))));
        assert_eq!(split_cycle_weight("a.csv"), Ok(("a.csv", None)));
        assert!(split_cycle_weight("nedc@0").unwrap_err().contains("weight `0`"));
    }
}
