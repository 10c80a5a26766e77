//! Resolution of the formation section into the offset table θ_ij.

use super::Scenario;
use crate::geometry::Vec3;

/// θ_ij for every ordered pair (i, j), `None` where the pair carries no formation cost.
#[derive(Debug, Clone, PartialEq)]
pub struct FormationOffsets {
    n: usize,
    theta: Vec<Option<Vec3>>,
}

impl FormationOffsets {
    /// Builds the table; assumes a validated scenario (indices in range).
    pub fn from_scenario(s: &Scenario) -> Self {
        let n = s.uavs.len();
        let mut theta = vec![None; n * n];
        if s.formation.from_targets {
            for i in 0..n {
                for j in 0..n {
                    if i != j {
                        theta[i * n + j] =
                            Some(s.uavs[i].target_position - s.uavs[j].target_position);
                    }
                }
            }
        } else {
            for o in &s.formation.offsets {
                theta[(o.i - 1) * n + (o.j - 1)] = Some(o.theta);
            }
        }
        Self { n, theta }
    }

    /// θ_ij (0-based indices): the desired position of UAV i relative to UAV j.
    pub fn get(&self, i: usize, j: usize) -> Option<Vec3> {
        self.theta[i * self.n + j]
    }

    /// Number of UAVs the table covers.
    pub fn len(&self) -> usize {
        self.n
    }

    pub fn is_empty(&self) -> bool {
        self.n == 0
    }
}
