//! The best continuous state per search cell, kept beside `pathfinding::astar`.
//!
//! Hybrid A* keys nodes by a discretized cell but expands from the continuous pose that
//! reached the cell. `pathfinding`'s `astar` (4.16) stores each node object once: when a
//! cheaper route reaches a cell it already holds, it updates the cost and parent but keeps the
//! *first* object, with its stale pose (shared/DEPENDENCIES.md). So nodes carry only the cell
//! key, and the pose lives here, replaced only on a strictly cheaper arrival — the same rule
//! by which `astar` replaces a parent — and the successor function reads it from here.

use std::collections::HashMap;
use std::hash::Hash;

/// Cost and state of the cheapest arrival at each key so far.
#[derive(Debug, Clone)]
pub struct SideTable<K, S> {
    best: HashMap<K, (f64, S)>,
}

impl<K: Eq + Hash, S> Default for SideTable<K, S> {
    fn default() -> Self {
        Self { best: HashMap::new() }
    }
}

impl<K: Eq + Hash, S> SideTable<K, S> {
    /// Records `state` for `key` if `cost` is strictly cheaper than the stored arrival (or the
    /// key is new). Returns whether it was recorded.
    pub fn offer(&mut self, key: K, cost: f64, state: S) -> bool {
        match self.best.get(&key) {
            Some((c, _)) if *c <= cost => false,
            _ => {
                self.best.insert(key, (cost, state));
                true
            }
        }
    }

    /// Whether an arrival at `cost` would be recorded.
    pub fn improves(&self, key: &K, cost: f64) -> bool {
        self.best.get(key).is_none_or(|(c, _)| cost < *c)
    }

    /// The cheapest arrival at `key`.
    pub fn get(&self, key: &K) -> Option<&(f64, S)> {
        self.best.get(key)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ordered_float::OrderedFloat;
    use pathfinding::prelude::astar;

    /// Cells: 0 start, 1 and 2 intermediate, 3 the cell reached twice, 4 goal. Cell 3 is first
    /// reached through 1 (expensive, pose "via 1"), later through 2 (cheaper, pose "via 2").
    fn edges(cell: u8) -> Vec<(u8, f64)> {
        match cell {
            0 => vec![(1, 1.0), (2, 3.0)],
            1 => vec![(3, 10.0)],
            2 => vec![(3, 1.0)],
            3 => vec![(4, 1.0)],
            _ => vec![],
        }
    }

    #[test]
    fn the_cheaper_later_arrival_is_the_pose_expanded() {
        let mut table: SideTable<u8, &'static str> = SideTable::default();
        table.offer(0, 0.0, "start");
        let mut expanded_from_3 = None;
        let result = astar(
            &0u8,
            |&cell| {
                let (g, pose) = *table.get(&cell).expect("expanded cells are in the table");
                if cell == 3 {
                    expanded_from_3 = Some(pose);
                }
                let mut out = Vec::new();
                for (next, c) in edges(cell) {
                    let pose = match cell {
                        1 => "via 1",
                        2 => "via 2",
                        _ => "other",
                    };
                    if table.offer(next, g + c, pose) {
                        out.push((next, OrderedFloat(c)));
                    }
                }
                out
            },
            |_| OrderedFloat(0.0),
            |&cell| cell == 4,
        );
        let (path, cost) = result.expect("a path exists");
        assert_eq!(path, vec![0, 2, 3, 4]);
        assert_eq!(cost.0, 5.0);
        assert_eq!(expanded_from_3, Some("via 2"));
        assert_eq!(table.get(&3).map(|e| e.1), Some("via 2"));
    }

    /// The catch itself: a node that carries its pose, with Eq/Hash on the cell only, is
    /// expanded with the pose of its first arrival. If a future `pathfinding` changes this,
    /// the side table is still correct, but this test says the note in DEPENDENCIES.md is stale.
    #[test]
    fn astar_keeps_the_first_node_object() {
        #[derive(Clone, Debug)]
        struct Node(u8, &'static str);
        impl PartialEq for Node {
            fn eq(&self, o: &Self) -> bool {
                self.0 == o.0
            }
        }
        impl Eq for Node {}
        impl Hash for Node {
            fn hash<H: std::hash::Hasher>(&self, h: &mut H) {
                self.0.hash(h)
            }
        }
        let mut seen_at_3 = None;
        astar(
            &Node(0, "start"),
            |n| {
                if n.0 == 3 {
                    seen_at_3 = Some(n.1);
                }
                let pose = match n.0 {
                    1 => "via 1",
                    2 => "via 2",
                    _ => "other",
                };
                edges(n.0).into_iter().map(move |(c, w)| (Node(c, pose), OrderedFloat(w))).collect::<Vec<_>>()
            },
            |_| OrderedFloat(0.0),
            |n| n.0 == 4,
        );
        assert_eq!(seen_at_3, Some("via 1"));
    }

    #[test]
    fn offer_only_accepts_strictly_cheaper() {
        let mut t: SideTable<u8, u8> = SideTable::default();
        assert!(t.offer(1, 2.0, 10));
        assert!(!t.offer(1, 2.0, 11));
        assert!(!t.offer(1, 3.0, 12));
        assert!(t.improves(&1, 1.5));
        assert!(t.offer(1, 1.5, 13));
        assert_eq!(t.get(&1), Some(&(1.5, 13)));
    }
}
