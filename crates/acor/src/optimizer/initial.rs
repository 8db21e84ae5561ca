//! Starting points: an optimizer whose initial archive holds solutions the caller already knows
//! (e.g. a default setting, or the best of a neighbouring problem), the rest drawn uniformly as usual.

use super::Acor;
use crate::params::Params;
use crate::AcorError;

impl Acor {
    /// A new optimizer like [`Acor::new`] whose first batch (the initial archive) starts with
    /// `starts` (each clamped into the bounds; at most `archive_size` of them are used). The other
    /// initial solutions are the uniform draws [`Acor::new`] would make, in the same places, so with
    /// no starts the run is exactly that of [`Acor::new`].
    ///
    /// ```
    /// let mut opt = acor::Acor::with_starts(&[(0.0, 1.0), (0.0, 1.0)], &acor::Params::default(), 1,
    ///     &[vec![0.25, 2.0]])?;
    /// let first = opt.ask();
    /// assert_eq!(first[0], vec![0.25, 1.0]);
    /// let mut plain = acor::Acor::new(&[(0.0, 1.0), (0.0, 1.0)], &acor::Params::default(), 1)?;
    /// assert_eq!(first[1..], plain.ask()[1..]);
    /// assert!(acor::Acor::with_starts(&[(0.0, 1.0)], &acor::Params::default(), 1, &[vec![]]).is_err());
    /// # Ok::<(), acor::AcorError>(())
    /// ```
    pub fn with_starts(
        bounds: &[(f64, f64)],
        params: &Params,
        seed: u64,
        starts: &[Vec<f64>],
    ) -> Result<Self, AcorError> {
        let mut opt = Self::new(bounds, params, seed)?;
        if let Some(bad) = starts
            .iter()
            .find(|s| s.len() != bounds.len() || s.iter().any(|v| !v.is_finite()))
        {
            return Err(AcorError::InvalidState(format!(
                "a starting solution must have {} finite values, got {bad:?}",
                bounds.len()
            )));
        }
        opt.ask_borrowed();
        for (ant, start) in opt.state.pending.iter_mut().zip(starts) {
            for ((slot, &v), &(lo, hi)) in ant.iter_mut().zip(start).zip(bounds) {
                *slot = v.clamp(lo, hi);
            }
        }
        Ok(opt)
    }
}
