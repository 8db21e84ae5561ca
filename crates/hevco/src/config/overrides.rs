//! The overrides every front-end offers on top of a configuration file: the seed and the budgets
//! (`--seed`, `--outer-evaluations`, `--inner-evaluations` of the CLI; the keyword arguments of the
//! Python bindings, which also set `[outer] n_ants`), applied in one place so that both mean the same.

use super::Config;

/// Values that replace the configuration's (`None`: keep it).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Overrides {
    /// The study seed.
    pub seed: Option<u64>,
    /// `[outer] max_evaluations`.
    pub outer_evaluations: Option<usize>,
    /// The inner budget per design: `[inner] max_evaluations` when τ alone is tuned, and for a
    /// control vector the candidates per searched parameter (`[control] evaluations_per_parameter`,
    /// this budget over the parameters searched, rounded up).
    pub inner_evaluations: Option<usize>,
    /// `[outer] n_ants`.
    pub outer_n_ants: Option<usize>,
}

impl Overrides {
    /// True when nothing is overridden.
    pub fn is_empty(&self) -> bool {
        *self == Self::default()
    }

    /// Applies the overrides to `config` (validating it is the caller's, whose message says where
    /// the values came from).
    ///
    /// ```
    /// use hevco::config::{Config, Overrides};
    /// let mut config = Config::default();
    /// Overrides { seed: Some(7), inner_evaluations: Some(30), ..Overrides::default() }.apply(&mut config);
    /// assert_eq!((config.seed, config.inner.max_evaluations), (7, 30));
    /// config.validate()?;
    /// # Ok::<(), hevco_sim::error::SimError>(())
    /// ```
    pub fn apply(&self, config: &mut Config) {
        if let Some(seed) = self.seed {
            config.seed = seed;
        }
        if let Some(n) = self.outer_evaluations {
            config.outer.max_evaluations = n;
        }
        if let Some(n) = self.inner_evaluations {
            config.inner.max_evaluations = n;
            let searched = config.control.tune.len().saturating_sub(1).max(1);
            config.control.evaluations_per_parameter = n.div_ceil(searched).max(1);
        }
        if let Some(n) = self.outer_n_ants {
            config.outer.n_ants = n;
        }
    }
}
