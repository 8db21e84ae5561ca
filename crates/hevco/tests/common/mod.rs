//! Helpers shared by the study library's integration tests.

use hevco::config::Config;
use hevco::study::Study;
use hevco_sim::cycle::DriveCycle;
use hevco_sim::maps::{default_engine_map, default_motor_map};

/// The study of `config` on the NEDC with the default maps.
pub fn study(config: Config) -> Study {
    Study::new(
        config,
        default_engine_map(),
        default_motor_map(),
        DriveCycle::nedc(),
    )
    .expect("valid study")
}
