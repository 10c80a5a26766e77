//! `paper_layouts`: every sign pattern of the base scenario's obstacle centres whose safety
//! circles do not overlap — the paper's own ambiguity made explicit.
//!
//! The paper prints the obstacle centres of Section 4.1 without reliable signs (ERRATA,
//! "The scenario (Section 4.1), signs reconstructed"); the corrected layout of
//! `paper_3uav.toml` is one reading. This family holds every reading: each non-zero
//! coordinate of each centre takes the sign + or − (a zero coordinate has one sign), the
//! magnitudes |x|, |y| and radii stay as printed, and a pattern is a member when no two
//! safety circles overlap (centre distance ≥ r_a + r_b) and the scenario validates (no start
//! or target inside a circle, see [`super::draw::problems`]). With the paper's file as base:
//! 11 free signs (the centre (−0.06, 0) has one zero), 2048 patterns, 48 members; the
//! corrected layout itself is member 33 (pattern 1476).
//!
//! Members are numbered in increasing pattern number, where bit j of the pattern is the sign
//! of the j-th non-zero coordinate in file order (obstacle[0].x, obstacle[0].y,
//! obstacle[1].x, …), set = negative. Starts, targets, formation offsets and all parameters
//! are the base's. Deterministic: no parameters, no random numbers (`seed` only chooses the
//! subset when `instances` < the member count).

use super::{params, Built, Family};
use planners::{FieldError, Scenario};
use rand_chacha::ChaCha8Rng;
use serde::Deserialize;

/// More free signs than this would make the enumeration itself the experiment.
pub const MAX_FREE_SIGNS: usize = 20;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Params {}

/// The enumerated members over one base scenario.
pub struct PaperLayouts {
    base: Scenario,
    /// Index (2·obstacle + axis) of every non-zero centre coordinate, in file order.
    free: Vec<usize>,
    /// Pattern numbers of the members, increasing.
    members: Vec<u64>,
    /// Number of sign patterns tried (2^free).
    patterns: u64,
}

impl PaperLayouts {
    pub fn new(base: &Scenario, table: &toml::Table) -> Result<Self, FieldError> {
        let Params {} = params(table)?;
        if base.obstacles.is_empty() {
            return Err(FieldError::new("family.kind", "paper_layouts needs a base scenario with obstacles"));
        }
        if base.obstacles.iter().any(|o| o.motion.is_some()) {
            return Err(FieldError::new("family.kind", "paper_layouts flips the signs of static centres; the base has a moving obstacle"));
        }
        let free: Vec<usize> = (0..2 * base.obstacles.len()).filter(|&c| base.obstacles[c / 2].center[c % 2] != 0.0).collect();
        if free.len() > MAX_FREE_SIGNS {
            return Err(FieldError::new(
                "family.kind",
                format!("paper_layouts enumerates 2^{} sign patterns here, expected at most 2^{MAX_FREE_SIGNS}", free.len()),
            ));
        }
        let mut fam = Self { base: base.clone(), free, members: Vec::new(), patterns: 0 };
        fam.patterns = 1u64 << fam.free.len();
        fam.members = (0..fam.patterns).filter(|&p| super::problems(&fam.layout(p)).is_none()).collect();
        Ok(fam)
    }

    /// The base scenario with sign pattern `p` applied to the magnitudes of its centres.
    pub fn layout(&self, p: u64) -> Scenario {
        let mut s = self.base.clone();
        for (bit, &c) in self.free.iter().enumerate() {
            let m = self.base.obstacles[c / 2].center[c % 2].abs();
            s.obstacles[c / 2].center[c % 2] = if p >> bit & 1 == 1 { -m } else { m };
        }
        s
    }

    /// The sign pattern of a set of centres (each sign bit as [`Self::layout`] numbers them).
    pub fn pattern_of(&self, centres: &[[f64; 2]]) -> u64 {
        self.free.iter().enumerate().map(|(bit, &c)| u64::from(centres[c / 2][c % 2] < 0.0) << bit).sum()
    }

    /// The member index of the base's own layout, `None` if it is not a member.
    pub fn base_member(&self) -> Option<usize> {
        let centres: Vec<[f64; 2]> = self.base.obstacles.iter().map(|o| o.center).collect();
        self.members.binary_search(&self.pattern_of(&centres)).ok()
    }

    /// Number of sign patterns enumerated (2^free signs).
    pub fn patterns(&self) -> u64 {
        self.patterns
    }

    /// Pattern number of member `k`.
    pub fn member_pattern(&self, k: usize) -> u64 {
        self.members[k]
    }
}

impl Family for PaperLayouts {
    fn size(&self) -> Option<usize> {
        Some(self.members.len())
    }

    fn build(&self, k: usize, _rng: &mut ChaCha8Rng) -> Result<Built, FieldError> {
        Ok(Built { scenario: self.layout(self.members[k]), rejected_draws: 0 })
    }
}
