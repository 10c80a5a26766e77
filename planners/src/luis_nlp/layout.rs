//! The rows of the stagewise NLP's constraint vector, in one place: the problem fills them,
//! the planner counts them for [`crate::planner::Complexity`] and shifts their multipliers
//! for the warm start.
//!
//! Which nodes: the input a_q first moves v at node q + 1 and p at node q + 2 (forward Euler:
//! p_{q+1} = p_q + h v_q, v_{q+1} = v_q + h a_q), so the velocity box is posed at the nodes
//! q = 1…N and the position constraints (obstacles, separation) at q = 2…N. A constraint on
//! node 0, or on p at node 1, would be a constant the solver cannot change — if violated
//! (e.g. by the Euler/plant mismatch) it would make the problem infeasible for nothing.
//!
//! Order: velocity rows first, row 3(q − 1) + axis (each row two-sided, v_min ≤ v ≤ v_max);
//! then, node by node for q = 2…N, one row per obstacle then one per neighbour.

/// Row layout for N stages, N_obs obstacles and N_nbr neighbours.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Layout {
    pub stages: usize,
    pub obstacles: usize,
    pub neighbours: usize,
}

impl Layout {
    /// Number of velocity rows, 3N.
    pub fn velocity_rows(&self) -> usize {
        3 * self.stages
    }

    /// Position rows per node: N_obs + N_nbr.
    pub fn per_node(&self) -> usize {
        self.obstacles + self.neighbours
    }

    /// First node with position rows.
    pub const FIRST_POSITION_NODE: usize = 2;

    /// Number of nodes with position rows, N − 1.
    pub fn position_nodes(&self) -> usize {
        self.stages.saturating_sub(1)
    }

    /// m = 3N + (N − 1)(N_obs + N_nbr).
    pub fn rows(&self) -> usize {
        self.velocity_rows() + self.position_nodes() * self.per_node()
    }

    /// Row of the velocity bound on `axis` at node q (1 ≤ q ≤ N).
    pub fn velocity_row(&self, q: usize, axis: usize) -> usize {
        3 * (q - 1) + axis
    }

    /// Row of obstacle `l` at node q (2 ≤ q ≤ N).
    pub fn obstacle_row(&self, q: usize, l: usize) -> usize {
        self.velocity_rows() + (q - Self::FIRST_POSITION_NODE) * self.per_node() + l
    }

    /// Row of neighbour `j` at node q (2 ≤ q ≤ N).
    pub fn neighbour_row(&self, q: usize, j: usize) -> usize {
        self.obstacle_row(q, self.obstacles + j)
    }

    /// Constraint multipliers of the previous step advanced by one node (the last node's
    /// kept), the counterpart of shifting the inputs by one stage.
    pub fn shift_rows(&self, old: &[f64]) -> Vec<f64> {
        let mut new = old.to_vec();
        let n = self.stages;
        for q in 1..=n {
            let from = (q + 1).min(n);
            for ax in 0..3 {
                new[self.velocity_row(q, ax)] = old[self.velocity_row(from, ax)];
            }
        }
        for q in Self::FIRST_POSITION_NODE..=n {
            let from = (q + 1).min(n);
            for k in 0..self.per_node() {
                new[self.obstacle_row(q, k)] = old[self.obstacle_row(from, k)];
            }
        }
        new
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_are_numbered_without_gaps_or_overlaps() {
        let l = Layout { stages: 5, obstacles: 2, neighbours: 3 };
        let mut seen = vec![false; l.rows()];
        for q in 1..=5 {
            for ax in 0..3 {
                assert!(!std::mem::replace(&mut seen[l.velocity_row(q, ax)], true));
            }
        }
        for q in 2..=5 {
            for k in 0..2 {
                assert!(!std::mem::replace(&mut seen[l.obstacle_row(q, k)], true));
            }
            for j in 0..3 {
                assert!(!std::mem::replace(&mut seen[l.neighbour_row(q, j)], true));
            }
        }
        assert!(seen.iter().all(|&s| s));
        assert_eq!(l.rows(), 15 + 4 * 5);
    }

    #[test]
    fn shifting_moves_each_row_one_node_earlier() {
        let l = Layout { stages: 3, obstacles: 1, neighbours: 0 };
        let old: Vec<f64> = (0..l.rows()).map(|r| r as f64).collect();
        let new = l.shift_rows(&old);
        assert_eq!(new[l.velocity_row(1, 2)], old[l.velocity_row(2, 2)]);
        assert_eq!(new[l.velocity_row(3, 0)], old[l.velocity_row(3, 0)]);
        assert_eq!(new[l.obstacle_row(2, 0)], old[l.obstacle_row(3, 0)]);
    }
}
