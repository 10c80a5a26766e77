//! The search grid and the holonomic-with-obstacles heuristic (Dolgov et al. 2010, §2.2).
//!
//! The heuristic is the shortest 8-connected grid distance from each cell to the goal cell
//! around the obstacles, by one Dijkstra from the goal (`pathfinding::dijkstra_all`). It sees
//! dead ends and walls that the Euclidean distance ignores, so the search does not flood the
//! area in front of a wall. A cell counts as blocked only when it lies *entirely* inside an
//! obstacle's safety disc, so that a cell a feasible path can cross is never blocked; cells
//! the Dijkstra cannot reach get +∞ and are pruned, which is what makes an enclosed goal fail
//! at once instead of after the expansion limit.

use ordered_float::OrderedFloat;
use pathfinding::prelude::dijkstra_all;

/// A rectangular grid of square cells over the plane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Grid {
    /// Lower-left corner (m).
    pub origin: [f64; 2],
    /// Cell side (m).
    pub cell: f64,
    pub nx: usize,
    pub ny: usize,
}

impl Grid {
    /// The grid covering [lo, hi] with cells of side `cell`, its origin on a multiple of
    /// `cell` so that grids built for the same area coincide.
    pub fn covering(lo: [f64; 2], hi: [f64; 2], cell: f64) -> Self {
        let ox = (lo[0] / cell).floor() * cell;
        let oy = (lo[1] / cell).floor() * cell;
        let nx = (((hi[0] - ox) / cell).ceil() as usize).max(1);
        let ny = (((hi[1] - oy) / cell).ceil() as usize).max(1);
        Self { origin: [ox, oy], cell, nx, ny }
    }

    pub fn cells(&self) -> usize {
        self.nx * self.ny
    }

    /// The cell containing (x, y), if inside the grid.
    pub fn cell_of(&self, x: f64, y: f64) -> Option<(i32, i32)> {
        let fx = ((x - self.origin[0]) / self.cell).floor();
        let fy = ((y - self.origin[1]) / self.cell).floor();
        let inside = fx >= 0.0 && fy >= 0.0 && fx < self.nx as f64 && fy < self.ny as f64;
        inside.then_some((fx as i32, fy as i32))
    }

    /// Dense index of a cell known to be inside.
    pub fn index(&self, c: (i32, i32)) -> usize {
        c.1 as usize * self.nx + c.0 as usize
    }

    pub fn center(&self, c: (i32, i32)) -> [f64; 2] {
        [self.origin[0] + (c.0 as f64 + 0.5) * self.cell, self.origin[1] + (c.1 as f64 + 0.5) * self.cell]
    }

    fn contains(&self, c: (i32, i32)) -> bool {
        c.0 >= 0 && c.1 >= 0 && (c.0 as usize) < self.nx && (c.1 as usize) < self.ny
    }
}

/// A disc the heuristic routes around: axis (x, y) and radius.
pub type Circle = ([f64; 2], f64);

/// Grid distance from every cell to the cell of `goal` around `circles` (+∞ where
/// unreachable or blocked), indexed by [`Grid::index`].
pub fn holonomic(grid: &Grid, circles: &[Circle], goal: [f64; 2]) -> Vec<f64> {
    let mut out = vec![f64::INFINITY; grid.cells()];
    let Some(goal_cell) = grid.cell_of(goal[0], goal[1]) else {
        return out;
    };
    let half_diag = grid.cell * std::f64::consts::FRAC_1_SQRT_2;
    let blocked: Vec<bool> = (0..grid.cells())
        .map(|k| {
            let c = grid.center(((k % grid.nx) as i32, (k / grid.nx) as i32));
            circles.iter().any(|(o, r)| (c[0] - o[0]).hypot(c[1] - o[1]) + half_diag < *r)
        })
        .collect();
    let straight = OrderedFloat(grid.cell);
    let diagonal = OrderedFloat(grid.cell * std::f64::consts::SQRT_2);
    let reached = dijkstra_all(&goal_cell, |&(x, y)| {
        let mut next = Vec::with_capacity(8);
        for dx in -1..=1 {
            for dy in -1..=1 {
                let c = (x + dx, y + dy);
                if (dx, dy) != (0, 0) && grid.contains(c) && !blocked[grid.index(c)] {
                    next.push((c, if dx != 0 && dy != 0 { diagonal } else { straight }));
                }
            }
        }
        next
    });
    out[grid.index(goal_cell)] = 0.0;
    for (c, (_, d)) in reached {
        out[grid.index(c)] = d.0;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn free_grid_gives_octile_distances() {
        let g = Grid::covering([0.0, 0.0], [1.0, 1.0], 0.1);
        assert_eq!((g.nx, g.ny), (10, 10));
        let h = holonomic(&g, &[], [0.05, 0.05]);
        assert_eq!(h[g.index((0, 0))], 0.0);
        assert!((h[g.index((3, 0))] - 0.3).abs() < 1e-12);
        assert!((h[g.index((3, 3))] - 0.3 * std::f64::consts::SQRT_2).abs() < 1e-12);
    }

    #[test]
    fn a_wall_makes_the_heuristic_go_around() {
        let g = Grid::covering([-2.0, -2.0], [2.0, 2.0], 0.1);
        // A wall of discs along x = 0 from y = −2 to y = 1.2: the way round is over the top.
        let wall: Vec<Circle> = (0..9).map(|k| ([0.0, -2.0 + 0.4 * k as f64], 0.3)).collect();
        let h = holonomic(&g, &wall, [1.0, 0.0]);
        let c = g.cell_of(-1.0, 0.0).unwrap();
        assert!(h[g.index(c)] > 3.0, "{}", h[g.index(c)]);
    }

    #[test]
    fn goal_outside_the_grid_reaches_nothing() {
        let g = Grid::covering([0.0, 0.0], [1.0, 1.0], 0.1);
        assert!(holonomic(&g, &[], [5.0, 5.0]).iter().all(|v| v.is_infinite()));
    }
}
