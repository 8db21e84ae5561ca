//! Lookup tables: 1-D and 2-D linear interpolation on monotone axes.
//!
//! An [`Axis`] is a strictly increasing list of breakpoints. When the breakpoints are uniformly spaced
//! (to a relative tolerance of 1e-9) the cell index is computed in O(1) with one multiply; otherwise it is
//! found by binary search (the ADVISOR maps have at most a few dozen breakpoints, so this is a handful of
//! comparisons). Queries outside the axis are **clamped** to the first or last breakpoint: maps are never
//! extrapolated. Callers that care whether a query fell outside (for a recorded violation) use
//! [`Axis::contains`].
//!
//! Tables are validated once in their constructors (`Err` names the table, the axis and the offending
//! value); lookups never fail and never allocate.

use crate::error::SimError;

/// `a.max(b)` for numbers that are not NaN (one `maxsd`; `f64::max` adds the NaN handling).
#[inline(always)]
pub(crate) fn fmax(a: f64, b: f64) -> f64 {
    if a > b {
        a
    } else {
        b
    }
}

/// `a.min(b)` for numbers that are not NaN (one `minsd`).
#[inline(always)]
pub(crate) fn fmin(a: f64, b: f64) -> f64 {
    if a < b {
        a
    } else {
        b
    }
}

/// A strictly increasing axis of breakpoints.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    points: Vec<f64>,
    /// `Some(1/step)` when the breakpoints are uniformly spaced.
    inv_step: Option<f64>,
    /// `1 / (x[i+1] − x[i])` per cell: the fraction within a cell is one multiply, not a division.
    inv_width: Vec<f64>,
    /// First and last breakpoints, and the index of the last cell (`len − 2`) as an integer and as a
    /// float: cached so that [`Axis::locate`] reads four scalars instead of converting per lookup.
    first: f64,
    last: f64,
    last_cell: usize,
    last_cell_f: f64,
}

impl Axis {
    /// Builds an axis; `what` names it in errors (for example `"engine map speed_rad_s"`).
    ///
    /// ```
    /// let axis = hevco_sim::table::Axis::new(vec![0.0, 1.0, 2.0], "demo").unwrap();
    /// assert!(axis.is_uniform());
    /// ```
    pub fn new(points: Vec<f64>, what: &str) -> Result<Self, SimError> {
        if points.len() < 2 {
            return Err(SimError::invalid(
                what,
                format!("{} breakpoint(s)", points.len()),
                "at least 2 breakpoints",
            ));
        }
        for (idx, pair) in points.windows(2).enumerate() {
            if !pair[0].is_finite() || !pair[1].is_finite() {
                return Err(SimError::invalid(
                    format!("{what}[{}]", if pair[0].is_finite() { idx + 1 } else { idx }),
                    "a non-finite value",
                    "finite numbers",
                ));
            }
            if pair[1] <= pair[0] {
                return Err(SimError::invalid(
                    format!("{what}[{}]", idx + 1),
                    format!("{} after {}", pair[1], pair[0]),
                    "strictly increasing breakpoints",
                ));
            }
        }
        let n = points.len();
        let span = points[n - 1] - points[0];
        let step = span / (n - 1) as f64;
        let uniform = points
            .iter()
            .enumerate()
            .all(|(i, p)| (p - (points[0] + step * i as f64)).abs() <= 1e-9 * span.abs().max(1.0));
        Ok(Self {
            inv_step: uniform.then(|| 1.0 / step),
            inv_width: points.windows(2).map(|pair| 1.0 / (pair[1] - pair[0])).collect(),
            first: points[0],
            last: points[n - 1],
            last_cell: n - 2,
            last_cell_f: (n - 2) as f64,
            points,
        })
    }

    /// Breakpoints.
    pub fn points(&self) -> &[f64] {
        &self.points
    }

    /// Number of breakpoints.
    pub fn len(&self) -> usize {
        self.points.len()
    }

    /// Never true: an axis has at least two breakpoints.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// First breakpoint.
    #[inline]
    pub fn min(&self) -> f64 {
        self.first
    }

    /// Last breakpoint.
    #[inline]
    pub fn max(&self) -> f64 {
        self.last
    }

    /// True when the breakpoints are uniformly spaced (O(1) lookups).
    pub fn is_uniform(&self) -> bool {
        self.inv_step.is_some()
    }

    /// True when `x` lies within `[min, max]`.
    pub fn contains(&self, x: f64) -> bool {
        x >= self.min() && x <= self.max()
    }

    /// Cell index `i` and fraction `f` in `[0, 1]` such that the value at `x` is
    /// `(1 − f)·y[i] + f·y[i+1]`, with `x` clamped to the axis. A NaN query maps to the first breakpoint.
    #[inline(always)]
    pub fn locate(&self, x: f64) -> (usize, f64) {
        let x0 = self.first;
        // Written so that NaN takes this branch too.
        #[allow(clippy::neg_cmp_op_on_partial_ord)]
        if !(x > x0) {
            return (0, 0.0);
        }
        let idx = match self.inv_step {
            Some(inv) => {
                // The cell is trunc(pos) capped at the last cell. Comparing first makes the cap and the
                // truncation one compare and one `cvttsd2si`.
                let pos = (x - x0) * inv;
                if pos < self.last_cell_f {
                    debug_assert!(
                        (0.0..self.last_cell_f).contains(&pos),
                        "position {pos} outside the axis"
                    );
                    // SAFETY: here 0 < pos < len − 2 (x0 < x, and the compare is false for NaN), so pos
                    // is finite and its truncation fits an i64: `to_int_unchecked` is defined for it.
                    unsafe { pos.to_int_unchecked::<i64>() as usize }
                } else if x >= self.last {
                    return (self.last_cell, 1.0);
                } else {
                    self.last_cell
                }
            }
            None => {
                if x >= self.last {
                    return (self.last_cell, 1.0);
                }
                self.search(x)
            }
        };
        debug_assert!(
            idx + 1 < self.points.len() && idx < self.inv_width.len(),
            "cell {idx} of {} points",
            self.points.len()
        );
        // SAFETY: idx ≤ last_cell = len − 2 on every path above (the truncation is below last_cell_f
        // and `search` caps at len − 2), and `points` has len entries, `inv_width` len − 1.
        let (lo, inv_width) = unsafe {
            (
                *self.points.get_unchecked(idx),
                *self.inv_width.get_unchecked(idx),
            )
        };
        // Within 1 ulp of `(x − lo) / (hi − lo)` (the reciprocal is rounded once).
        (idx, fmin(fmax((x - lo) * inv_width, 0.0), 1.0))
    }

    /// [`Axis::locate`] trying the cell `hint` first (the cell of the previous query, for a slowly
    /// moving `x`): when `x` lies inside it, its fraction is the same expression as in `locate`.
    #[inline(always)]
    pub(crate) fn locate_from(&self, x: f64, hint: usize) -> (usize, f64) {
        let idx = hint.min(self.last_cell);
        debug_assert!(
            idx + 1 < self.points.len() && idx < self.inv_width.len(),
            "cell {idx} of {} points",
            self.points.len()
        );
        // SAFETY: idx ≤ last_cell = len − 2; `points` has len entries, `inv_width` len − 1.
        let (lo, inv_width) = unsafe {
            (
                *self.points.get_unchecked(idx),
                *self.inv_width.get_unchecked(idx),
            )
        };
        let f = (x - lo) * inv_width;
        if (0.0..1.0).contains(&f) {
            (idx, f)
        } else {
            self.locate(x)
        }
    }

    /// Binary search of the cell of `x` on a non-uniform axis.
    #[inline]
    fn search(&self, x: f64) -> usize {
        self.points
            .partition_point(|p| *p <= x)
            .saturating_sub(1)
            .min(self.points.len() - 2)
    }
}

/// A 1-D table y(x) with linear interpolation and clamped ends.
#[derive(Debug, Clone, PartialEq)]
pub struct Table1 {
    axis: Axis,
    values: Vec<f64>,
}

impl Table1 {
    /// Builds a table; `values` must have one finite entry per breakpoint.
    ///
    /// ```
    /// let t = hevco_sim::table::Table1::new(vec![0.0, 1.0], vec![10.0, 20.0], "demo").unwrap();
    /// assert_eq!(t.eval(0.5), 15.0);
    /// ```
    pub fn new(x: Vec<f64>, values: Vec<f64>, what: &str) -> Result<Self, SimError> {
        let axis = Axis::new(x, &format!("{what} axis"))?;
        if values.len() != axis.len() {
            return Err(SimError::invalid(
                format!("{what} values"),
                format!("{} values", values.len()),
                format!("{} values, one per breakpoint", axis.len()),
            ));
        }
        if let Some(idx) = values.iter().position(|v| !v.is_finite()) {
            return Err(SimError::invalid(
                format!("{what} values[{idx}]"),
                values[idx].to_string(),
                "finite numbers",
            ));
        }
        Ok(Self { axis, values })
    }

    /// The axis.
    pub fn axis(&self) -> &Axis {
        &self.axis
    }

    /// The values, one per breakpoint.
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// Interpolated value at `x` (clamped to the axis).
    #[inline(always)]
    pub fn eval(&self, x: f64) -> f64 {
        self.eval_located(self.axis.locate(x))
    }

    /// Value at a query already located on this table's axis by [`Axis::locate`] (lets tables that
    /// share an axis locate once).
    #[inline(always)]
    pub(crate) fn eval_located(&self, (i, f): (usize, f64)) -> f64 {
        // Capped so that a cell from another axis can never read out of bounds (a no-op for a cell
        // of this axis, or of one with as many breakpoints): one compare instead of a slice check.
        let i = i.min(self.axis.last_cell);
        debug_assert!(
            i + 1 < self.values.len(),
            "cell {i} of {} values",
            self.values.len()
        );
        // SAFETY: i ≤ len − 2 and `values` has len entries (checked in `new`).
        let (y0, y1) = unsafe { (*self.values.get_unchecked(i), *self.values.get_unchecked(i + 1)) };
        y0 + f * (y1 - y0)
    }

    /// Largest value in the table.
    pub fn max_value(&self) -> f64 {
        self.values.iter().copied().fold(f64::NEG_INFINITY, f64::max)
    }

    /// Smallest value in the table.
    pub fn min_value(&self) -> f64 {
        self.values.iter().copied().fold(f64::INFINITY, f64::min)
    }
}

/// A 2-D table z(x, y), row-major (`values[ix * ny + iy]`), bilinear interpolation, clamped edges.
#[derive(Debug, Clone, PartialEq)]
pub struct Table2 {
    x: Axis,
    y: Axis,
    values: Vec<f64>,
}

impl Table2 {
    /// Builds a table from row-major values (rows index `x`, columns index `y`).
    ///
    /// ```
    /// let t = hevco_sim::table::Table2::new(
    ///     vec![0.0, 1.0], vec![0.0, 2.0], vec![0.0, 2.0, 1.0, 3.0], "demo").unwrap();
    /// assert_eq!(t.eval(0.5, 1.0), 1.5);
    /// ```
    pub fn new(x: Vec<f64>, y: Vec<f64>, values: Vec<f64>, what: &str) -> Result<Self, SimError> {
        let x = Axis::new(x, &format!("{what} row axis"))?;
        let y = Axis::new(y, &format!("{what} column axis"))?;
        if values.len() != x.len() * y.len() {
            return Err(SimError::invalid(
                format!("{what} grid"),
                format!("{} values", values.len()),
                format!(
                    "{} rows × {} columns = {} values",
                    x.len(),
                    y.len(),
                    x.len() * y.len()
                ),
            ));
        }
        if let Some(idx) = values.iter().position(|v| !v.is_finite()) {
            return Err(SimError::invalid(
                format!("{what} grid[row {}][column {}]", idx / y.len(), idx % y.len()),
                values[idx].to_string(),
                "finite numbers",
            ));
        }
        Ok(Self { x, y, values })
    }

    /// Builds a table from a list of rows.
    pub fn from_rows(x: Vec<f64>, y: Vec<f64>, rows: &[Vec<f64>], what: &str) -> Result<Self, SimError> {
        if rows.len() != x.len() {
            return Err(SimError::invalid(
                format!("{what} grid"),
                format!("{} rows", rows.len()),
                format!("{} rows, one per row breakpoint", x.len()),
            ));
        }
        if let Some((idx, row)) = rows.iter().enumerate().find(|(_, r)| r.len() != y.len()) {
            return Err(SimError::invalid(
                format!("{what} grid row {idx}"),
                format!("{} columns", row.len()),
                format!("{} columns, one per column breakpoint", y.len()),
            ));
        }
        Self::new(x, y, rows.concat(), what)
    }

    /// Row axis.
    pub fn x_axis(&self) -> &Axis {
        &self.x
    }

    /// Column axis.
    pub fn y_axis(&self) -> &Axis {
        &self.y
    }

    /// Row-major values.
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// Smallest value of the grid.
    pub(crate) fn min_value(&self) -> f64 {
        self.values.iter().copied().fold(f64::INFINITY, f64::min)
    }

    /// Largest value of the grid.
    pub(crate) fn max_value(&self) -> f64 {
        self.values.iter().copied().fold(f64::NEG_INFINITY, f64::max)
    }

    /// Value at grid node (`ix`, `iy`).
    pub fn at(&self, ix: usize, iy: usize) -> f64 {
        self.values[ix * self.y.len() + iy]
    }

    /// Bilinear interpolation at (`x`, `y`), clamped to the axes.
    #[inline(always)]
    pub fn eval(&self, x: f64, y: f64) -> f64 {
        self.eval_x_located(self.x.locate(x), y)
    }

    /// Bilinear interpolation with `x` already located on the row axis by [`Axis::locate`] (lets
    /// several lookups at the same speed locate it once).
    #[inline(always)]
    pub(crate) fn eval_x_located(&self, (ix, fx): (usize, f64), y: f64) -> f64 {
        let (iy, fy) = self.y.locate(y);
        let ny = self.y.last_cell + 2;
        // Capped as in `Table1::eval_located` (a no-op for a cell of this row axis).
        let ix = ix.min(self.x.last_cell);
        let base = ix * ny + iy;
        debug_assert!(
            base + ny + 1 < self.values.len(),
            "cell ({ix}, {iy}) of a {}-value table",
            self.values.len()
        );
        // SAFETY: ix ≤ nx − 2 and iy ≤ ny − 2, so base + ny + 1 ≤ (nx − 1)·ny + ny − 1 < nx·ny, the
        // length of `values` (checked in `new`).
        let (z00, z01, z10, z11) = unsafe {
            (
                *self.values.get_unchecked(base),
                *self.values.get_unchecked(base + 1),
                *self.values.get_unchecked(base + ny),
                *self.values.get_unchecked(base + ny + 1),
            )
        };
        let z0 = z00 + fy * (z01 - z00);
        let z1 = z10 + fy * (z11 - z10);
        z0 + fx * (z1 - z0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn non_increasing_axis_is_rejected_with_position() {
        let err = Axis::new(vec![0.0, 2.0, 2.0], "speed_rad_s").unwrap_err();
        let text = err.to_string();
        assert!(text.contains("speed_rad_s[2]"), "{text}");
        assert!(text.contains("strictly increasing"), "{text}");
    }

    #[test]
    fn non_uniform_axis_uses_binary_search() {
        let axis = Axis::new(vec![0.0, 1.0, 3.0, 7.0], "a").unwrap();
        assert!(!axis.is_uniform());
        assert_eq!(axis.locate(2.0), (1, 0.5));
        assert_eq!(axis.locate(7.0), (2, 1.0));
        assert_eq!(axis.locate(-1.0), (0, 0.0));
        assert_eq!(axis.locate(f64::NAN), (0, 0.0));
    }

    #[test]
    fn grid_shape_mismatch_is_rejected() {
        let err = Table2::new(vec![0.0, 1.0], vec![0.0, 1.0], vec![1.0; 3], "map").unwrap_err();
        assert!(err.to_string().contains("2 rows × 2 columns"), "{err}");
    }

    proptest! {
        #[test]
        fn uniform_and_search_paths_agree(x in -2.0f64..12.0) {
            let uniform = Table1::new((0..11).map(f64::from).collect(), (0..11).map(|i| f64::from(i * i)).collect(), "u").unwrap();
            // Same breakpoints, one nudged by 1e-6 so the axis is not uniform.
            let mut pts: Vec<f64> = (0..11).map(f64::from).collect();
            pts[5] += 1e-6;
            let searched = Table1::new(pts, (0..11).map(|i| f64::from(i * i)).collect(), "s").unwrap();
            prop_assert!(uniform.axis().is_uniform());
            prop_assert!(!searched.axis().is_uniform());
            prop_assert!((uniform.eval(x) - searched.eval(x)).abs() < 1e-4);
        }

        #[test]
        fn interpolation_stays_within_node_values(x in -1.0f64..2.0, y in -1.0f64..3.0) {
            let t = Table2::new(vec![0.0, 0.4, 1.0], vec![0.0, 2.0], vec![1.0, 5.0, -2.0, 3.0, 0.5, 4.0], "t").unwrap();
            let z = t.eval(x, y);
            prop_assert!((-2.0..=5.0).contains(&z));
        }

        #[test]
        fn table_reproduces_nodes(i in 0usize..4) {
            let xs = vec![0.0, 0.5, 2.0, 2.5];
            let ys = vec![3.0, -1.0, 4.0, 1.5];
            let t = Table1::new(xs.clone(), ys.clone(), "n").unwrap();
            prop_assert!((t.eval(xs[i]) - ys[i]).abs() < 1e-12);
        }
    }

    #[test]
    fn contains_is_true_on_the_closed_interval_only() {
        for points in [vec![-1.0, 0.5, 2.0], vec![0.0, 1.0, 3.0, 7.0]] {
            let axis = Axis::new(points.clone(), "a").unwrap();
            let (lo, hi) = (points[0], points[points.len() - 1]);
            assert!(axis.contains(lo) && axis.contains(hi), "edges are inside");
            assert!(axis.contains(0.5 * (lo + hi)));
            assert!(!axis.contains(lo.next_down()), "just below the first breakpoint");
            assert!(!axis.contains(hi.next_up()), "just above the last breakpoint");
            assert!(!axis.contains(f64::NAN));
            assert!(!axis.contains(f64::INFINITY) && !axis.contains(f64::NEG_INFINITY));
        }
    }

    /// Linear interpolation by a linear scan, clamped: the definition, for comparison.
    fn scan_interpolate(xs: &[f64], ys: &[f64], x: f64) -> f64 {
        if x <= xs[0] {
            return ys[0];
        }
        for i in 0..xs.len() - 1 {
            if x <= xs[i + 1] {
                let f = (x - xs[i]) / (xs[i + 1] - xs[i]);
                return ys[i] + f * (ys[i + 1] - ys[i]);
            }
        }
        ys[ys.len() - 1]
    }

    #[test]
    fn uniform_lookup_and_binary_search_agree_on_the_same_breakpoints() {
        // The same uniform axis looked up in O(1) and, with the uniform step removed, by binary search.
        let xs: Vec<f64> = (0..13).map(|i| 104.72 + 41.0 * f64::from(i)).collect();
        let ys: Vec<f64> = xs.iter().map(|x| (x / 50.0).sin() * 100.0 + x).collect();
        let uniform = Table1::new(xs.clone(), ys.clone(), "u").unwrap();
        assert!(uniform.axis().is_uniform());
        let mut searched = uniform.clone();
        searched.axis.inv_step = None;
        assert!(!searched.axis().is_uniform());
        let (lo, hi) = (xs[0], xs[xs.len() - 1]);
        let mut queries: Vec<f64> = (0..=2000)
            .map(|i| lo - 30.0 + (hi - lo + 60.0) * f64::from(i) / 2000.0)
            .collect();
        for x in &xs {
            queries.extend([x.next_down(), *x, x.next_up()]);
        }
        for x in queries {
            let (a, b, want) = (uniform.eval(x), searched.eval(x), scan_interpolate(&xs, &ys, x));
            let tol = 1e-12 * want.abs().max(1.0);
            assert!((a - b).abs() <= tol, "x = {x}: uniform {a} vs search {b}");
            assert!((a - want).abs() <= tol, "x = {x}: {a} vs the definition {want}");
            let (i, f) = uniform.axis().locate(x);
            assert!(
                i <= xs.len() - 2 && (0.0..=1.0).contains(&f),
                "x = {x}: cell ({i}, {f})"
            );
        }
        // Clamped at both ends, never extrapolated.
        assert_eq!(uniform.eval(lo - 1e6), ys[0]);
        assert_eq!(uniform.eval(hi + 1e6), ys[ys.len() - 1]);
        assert_eq!(searched.eval(hi + 1e6), ys[ys.len() - 1]);
    }

    #[test]
    fn binary_search_finds_every_cell_of_an_uneven_axis() {
        let xs = vec![0.0, 0.1, 0.5, 2.0, 2.2, 9.0];
        let ys = vec![1.0, -1.0, 4.0, 0.0, 3.0, 2.0];
        let t = Table1::new(xs.clone(), ys.clone(), "s").unwrap();
        assert!(!t.axis().is_uniform());
        for i in 0..xs.len() - 1 {
            for f in [0.0, 0.25, 0.5, 0.99] {
                let x = xs[i] + f * (xs[i + 1] - xs[i]);
                assert_eq!(t.axis().locate(x).0, i, "x = {x}");
                assert!((t.eval(x) - scan_interpolate(&xs, &ys, x)).abs() < 1e-12);
            }
        }
        assert_eq!(t.axis().locate(9.0), (4, 1.0));
        assert_eq!(t.axis().locate(1e9), (4, 1.0));
    }

    #[test]
    fn bilinear_lookup_reproduces_a_bilinear_function_and_clamps() {
        // z = a + b·x + c·y + d·x·y is reproduced exactly by bilinear interpolation on any grid.
        let z = |x: f64, y: f64| 2.0 - 0.5 * x + 3.0 * y + 0.25 * x * y;
        let xs = vec![0.0, 1.0, 4.0, 5.0];
        let ys = vec![-2.0, 0.0, 2.0];
        let values: Vec<f64> = xs
            .iter()
            .flat_map(|x| ys.iter().map(move |y| z(*x, *y)))
            .collect();
        let t = Table2::new(xs.clone(), ys.clone(), values, "bilinear").unwrap();
        for x in [0.0, 0.3, 1.0, 2.5, 4.9, 5.0] {
            for y in [-2.0, -1.1, 0.0, 0.7, 2.0] {
                assert!((t.eval(x, y) - z(x, y)).abs() < 1e-12, "({x}, {y})");
            }
        }
        // Outside the grid the query is clamped to the nearest edge in each axis.
        assert!((t.eval(-3.0, 0.5) - z(0.0, 0.5)).abs() < 1e-12);
        assert!((t.eval(2.0, 9.0) - z(2.0, 2.0)).abs() < 1e-12);
        assert!((t.eval(8.0, -9.0) - z(5.0, -2.0)).abs() < 1e-12);
        assert_eq!(t.at(2, 1), z(4.0, 0.0));
    }
}
