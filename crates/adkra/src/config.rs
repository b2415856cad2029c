//! ADKRA's configuration: which detector and learner, and the per-attribute
//! parameters the paper asks the engineer to supply ("learning parameters
//! for each attribute in the model").
//!
//! Per-attribute maps are keyed by the attribute's canonical text
//! (`(dist_to ?waypoint1 ?waypoint2)`) or by a function name used in it
//! (`dist_to`); the full text wins. A small JSON file can set any of them:
//!
//! ```
//! let config = adkra::Config::from_json(
//!     r#"{"observed": ["dist_to", "hwangle"], "learning_rate": {"dist_to": 1.0}}"#,
//! ).unwrap();
//! assert_eq!(config.observed, ["dist_to", "hwangle"]);
//! ```

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::error::AdkraError;

/// Which anomaly detector runs on a failure (Algorithm 2 and beyond).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum DetectorKind {
    /// The paper's value-not-in-TD test, with a per-attribute resolution:
    /// for reproducing the paper; it misses collective anomalies.
    Paper,
    /// k-nearest-neighbour distance over the TD column.
    Density,
    /// Point anomalies as `density`, plus collective anomalies over
    /// attribute pairs (each value normal alone, the pair outside the hull
    /// of the successful pairs). The default: the one detector that handles
    /// all four fault kinds of the paper (a bound too wide, too narrow, a
    /// group of bounds, a missing relationship).
    #[default]
    Collective,
}

/// How a learned bound value is derived (Algorithm 3 and beyond).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum LearnerKind {
    /// One learning-rate step from the outlier towards its nearest TD
    /// neighbour: for reproducing the paper.
    Paper,
    /// The bound is set to the hull of the successes (N-SAM spirit).
    Safe,
    /// The bound jumps between the last success and the nearest failure.
    VersionSpace,
    /// The bound is the boundary of a noisy threshold classifier fitted to
    /// every success and failure of the bound (maximum likelihood, the
    /// readings' noise estimated from where they overlap), moved inside by
    /// the planned-versus-read noise; re-estimated as evidence arrives, so
    /// a success beyond it gives back what a noisy failure took
    /// ([`crate::learn::estimate`]). The default (issue 25): noise-free it
    /// is the version space (the middle of the gap between the last
    /// success and the first failure); with noise it refuses far fewer
    /// tasks the robot can do than the paper's step.
    #[default]
    Estimate,
}

/// A master/slave relationship between two attributes of an action, given
/// by the engineer (the paper's Figure 13).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RelationshipConfig {
    /// The action.
    pub action: String,
    /// The master attribute (its canonical text).
    pub master: String,
    /// The slave attribute.
    pub slave: String,
}

/// The configuration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Config {
    /// Anomaly detector.
    pub detector: DetectorKind,
    /// Learner.
    pub learner: LearnerKind,
    /// Function names the executor observes (added to those in the experience).
    pub observed: Vec<String>,
    /// Learning rate eta per attribute (default [`Config::DEFAULT_LEARNING_RATE`]).
    pub learning_rate: BTreeMap<String, f64>,
    /// Resolution per attribute: values closer than this are equal
    /// (default [`Config::DEFAULT_RESOLUTION`]).
    pub resolution: BTreeMap<String, f64>,
    /// Margin for sensor noise per attribute, used by the version-space and
    /// linear learners (default 0).
    pub margin: BTreeMap<String, f64>,
    /// The readings' own sensing noise per attribute (two standard
    /// deviations, without execution error; default 0), as
    /// [`crate::Adkra::set_sensor_noise`] sets it: the estimate learner's
    /// least reading noise, and what tells a collective anomaly from noise.
    pub sensor_noise: BTreeMap<String, f64>,
    /// Neighbours of the density detector.
    pub density_k: usize,
    /// Score above which the density detector reports an anomaly.
    pub density_threshold: f64,
    /// Attribute relationships, added to those in the store.
    pub relationships: Vec<RelationshipConfig>,
}

impl Default for Config {
    fn default() -> Config {
        Config {
            detector: DetectorKind::default(),
            learner: LearnerKind::default(),
            observed: Vec::new(),
            learning_rate: BTreeMap::new(),
            resolution: BTreeMap::new(),
            margin: BTreeMap::new(),
            sensor_noise: BTreeMap::new(),
            density_k: 3,
            density_threshold: 3.0,
            relationships: Vec::new(),
        }
    }
}

impl Config {
    /// The paper's examples step by 1 (centimetre, degree).
    pub(crate) const DEFAULT_LEARNING_RATE: f64 = 1.0;
    /// Sensed values are real numbers; two values this close are "the same
    /// value" for the paper's `value in TD` test.
    pub(crate) const DEFAULT_RESOLUTION: f64 = 1e-6;

    /// Parses the JSON form.
    pub fn from_json(text: &str) -> Result<Config, AdkraError> {
        let config: Config =
            serde_json::from_str(text).map_err(|err| AdkraError::Config(err.to_string()))?;
        config.validated()
    }

    /// Checks the values.
    pub fn validated(self) -> Result<Config, AdkraError> {
        for (what, map) in [
            ("learning_rate", &self.learning_rate),
            ("resolution", &self.resolution),
            ("margin", &self.margin),
            ("sensor_noise", &self.sensor_noise),
        ] {
            if let Some((key, value)) = map
                .iter()
                .find(|(_, value)| !(value.is_finite() && **value >= 0.0))
            {
                return Err(AdkraError::Config(format!(
                    "{what} of `{key}` is {value}, expected a finite number >= 0"
                )));
            }
        }
        if self.density_k == 0 {
            return Err(AdkraError::Config(
                "density_k is 0, expected at least 1".into(),
            ));
        }
        if !(self.density_threshold.is_finite() && self.density_threshold > 0.0) {
            return Err(AdkraError::Config(format!(
                "density_threshold is {}, expected a finite number > 0",
                self.density_threshold
            )));
        }
        Ok(self)
    }

    fn lookup(map: &BTreeMap<String, f64>, attribute: &str, default: f64) -> f64 {
        if let Some(value) = map.get(attribute) {
            return *value;
        }
        let functions = crate::attributes::functions_in_text(attribute);
        functions
            .iter()
            .find_map(|function| map.get(function))
            .copied()
            .unwrap_or(default)
    }

    /// Eta of an attribute.
    pub(crate) fn learning_rate_of(&self, attribute: &str) -> f64 {
        Self::lookup(&self.learning_rate, attribute, Self::DEFAULT_LEARNING_RATE)
    }

    /// Resolution of an attribute.
    pub(crate) fn resolution_of(&self, attribute: &str) -> f64 {
        Self::lookup(&self.resolution, attribute, Self::DEFAULT_RESOLUTION)
    }

    /// Noise margin of an attribute.
    pub(crate) fn margin_of(&self, attribute: &str) -> f64 {
        Self::lookup(&self.margin, attribute, 0.0)
    }
}
