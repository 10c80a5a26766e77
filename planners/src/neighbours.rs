//! A uniform-grid spatial hash over 3-D points, for "who is within r of whom" in O(n·k).
//!
//! Large swarms cannot afford the all-pairs scan the paper's three UAVs allow: communication,
//! the per-UAV NLPs and the separation metric all only need the points within a radius. Points
//! are bucketed into cubic cells of side `cell` (chosen ≥ the query radius, so a query visits
//! the 27 cells around its own); a query returns exactly the points a brute-force scan would,
//! in ascending index order, so results do not depend on the index (tested against brute
//! force in `tests`). A k-d tree would serve too; no such crate is a dependency, and a grid is
//! the simpler structure when the query radius is fixed and the points are roughly uniform.
//!
//! **No spinning on huge extents.** A grid only helps while cell keys are small integers and
//! a query visits few cells. With a coordinate near 1e120, an infinite radius or a cell side
//! that overflowed to ∞, keys saturate and the cell loop would run (2·reach + 1)³ ≈ ∞ times.
//! So the grid checks both at build and query time and falls back to a brute-force scan
//! (same answer, O(n) per query) whenever the keys would leave ±[`MAX_KEY`] or a query would
//! visit more cells than there are points.

use crate::geometry::Vec3;
use std::collections::HashMap;

/// Integer cell coordinates.
type Cell = (i64, i64, i64);

/// The largest |cell key| the grid uses (2⁴⁰): keys and key ± reach stay far from i64 overflow
/// and every key is an exactly represented integer.
pub const MAX_KEY: f64 = 1_099_511_627_776.0;

/// Points bucketed by cell.
#[derive(Debug, Clone)]
pub struct SpatialGrid<'a> {
    points: &'a [Vec3],
    cell: f64,
    /// `None`: the extent is too large for a grid (see the module doc); queries scan all points.
    cells: Option<Buckets>,
}

/// The cells' contents. A swarm's bounding box usually holds few cells per point, and then a
/// dense array over the box (compressed rows: each cell's points contiguous, in ascending
/// index order) answers a cell lookup with index arithmetic instead of hashing a key; a
/// sparse cloud whose box would need many more cells than points is hashed instead.
#[derive(Debug, Clone)]
enum Buckets {
    Dense {
        /// The smallest cell key in each axis, and the box's size in cells.
        lo: Cell,
        dims: Cell,
        /// Points of cell c (row-major index): `ids[start[c]..start[c + 1]]`.
        start: Vec<usize>,
        ids: Vec<usize>,
    },
    Hashed(HashMap<Cell, Vec<usize>>),
}

/// Dense cells per point allowed before hashing instead (and at least this many in all).
const DENSE_CELLS_PER_POINT: i64 = 8;
const DENSE_MIN_CELLS: i64 = 64;

impl Buckets {
    fn build(points: &[Vec3], cell: f64) -> Self {
        Self::build_with(points, cell, DENSE_CELLS_PER_POINT)
    }

    /// [`build`](Self::build) with `per_point` dense cells allowed per point (tests force the
    /// hashed layout with 0).
    fn build_with(points: &[Vec3], cell: f64, per_point: i64) -> Self {
        let keys: Vec<Cell> = points.iter().map(|p| key(p, cell)).collect();
        let (lo, hi) = keys.iter().fold(((i64::MAX, i64::MAX, i64::MAX), (i64::MIN, i64::MIN, i64::MIN)), |(lo, hi), k| {
            ((lo.0.min(k.0), lo.1.min(k.1), lo.2.min(k.2)), (hi.0.max(k.0), hi.1.max(k.1), hi.2.max(k.2)))
        });
        let budget = if per_point == 0 { 0 } else { (points.len() as i64).saturating_mul(per_point).max(DENSE_MIN_CELLS) };
        // Keys are within ±MAX_KEY (2⁴⁰), so each side fits; the product is checked.
        let dims = (hi.0 - lo.0 + 1, hi.1 - lo.1 + 1, hi.2 - lo.2 + 1);
        let total = dims.0.checked_mul(dims.1).and_then(|c| c.checked_mul(dims.2)).filter(|&c| !points.is_empty() && c <= budget);
        let Some(total) = total else {
            let mut cells: HashMap<Cell, Vec<usize>> = HashMap::with_capacity(points.len());
            for (i, k) in keys.into_iter().enumerate() {
                cells.entry(k).or_default().push(i);
            }
            return Buckets::Hashed(cells);
        };
        let index = |k: &Cell| (((k.0 - lo.0) * dims.1 + (k.1 - lo.1)) * dims.2 + (k.2 - lo.2)) as usize;
        // Counting sort by cell: stable, so each cell's points stay in ascending order.
        let mut start = vec![0usize; total as usize + 1];
        for k in &keys {
            start[index(k) + 1] += 1;
        }
        for c in 0..total as usize {
            start[c + 1] += start[c];
        }
        let mut fill = start.clone();
        let mut ids = vec![0usize; points.len()];
        for (i, k) in keys.iter().enumerate() {
            let c = index(k);
            ids[fill[c]] = i;
            fill[c] += 1;
        }
        Buckets::Dense { lo, dims, start, ids }
    }

    /// Calls `visit` with the points of every cell within `reach` cells of `c` in each axis.
    fn around(&self, c: Cell, reach: i64, mut visit: impl FnMut(&[usize])) {
        match self {
            Buckets::Dense { lo, dims, start, ids } => {
                // The query's cube clipped to the box (a query point may lie outside it).
                let span = |c: i64, lo: i64, d: i64| ((c - reach).max(lo), (c + reach).min(lo + d - 1));
                let (x0, x1) = span(c.0, lo.0, dims.0);
                let (y0, y1) = span(c.1, lo.1, dims.1);
                let (z0, z1) = span(c.2, lo.2, dims.2);
                for x in x0..=x1 {
                    for y in y0..=y1 {
                        // Along z the cells are contiguous: one slice for the whole run.
                        if z0 > z1 {
                            continue;
                        }
                        let row = ((x - lo.0) * dims.1 + (y - lo.1)) * dims.2 - lo.2;
                        visit(&ids[start[(row + z0) as usize]..start[(row + z1) as usize + 1]]);
                    }
                }
            }
            Buckets::Hashed(cells) => {
                for dx in -reach..=reach {
                    for dy in -reach..=reach {
                        for dz in -reach..=reach {
                            if let Some(ids) = cells.get(&(c.0 + dx, c.1 + dy, c.2 + dz)) {
                                visit(ids);
                            }
                        }
                    }
                }
            }
        }
    }
}

impl<'a> SpatialGrid<'a> {
    /// Buckets `points` into cells of side `cell` (> 0; clamped to at least 1e-9). A cell that
    /// is not finite, or a point whose key would exceed [`MAX_KEY`], makes a brute-force grid.
    pub fn new(points: &'a [Vec3], cell: f64) -> Self {
        let cell = cell.max(1e-9);
        let fits = cell.is_finite() && points.iter().all(|p| p.iter().all(|x| (x / cell).abs() < MAX_KEY));
        let cells = fits.then(|| Buckets::build(points, cell));
        Self { points, cell, cells }
    }

    /// Indices of the points within `r` (3-D, inclusive) of `p`, ascending. Exact for any `r`;
    /// visits (2·⌈r/cell⌉ + 1)³ cells, or scans every point when that is more (or the query
    /// point is off the grid).
    pub fn within(&self, p: &Vec3, r: f64) -> Vec<usize> {
        let mut out = Vec::new();
        self.within_into(p, r, &mut out);
        out
    }

    /// [`within`](Self::within) into a caller's buffer (cleared first), for loops over many
    /// queries.
    pub fn within_into(&self, p: &Vec3, r: f64, out: &mut Vec<usize>) {
        out.clear();
        let reach = (r / self.cell).ceil().max(0.0);
        let on_grid = p.iter().all(|x| (x / self.cell).abs() < MAX_KEY);
        let visits = (2.0 * reach + 1.0).powi(3);
        let cells = match &self.cells {
            Some(c) if on_grid && reach < MAX_KEY && visits <= (self.points.len() as f64).max(27.0) => c,
            _ => {
                out.extend((0..self.points.len()).filter(|&j| (self.points[j] - p).norm() <= r));
                return;
            }
        };
        cells.around(key(p, self.cell), reach as i64, |ids| out.extend(ids.iter().copied().filter(|&j| (self.points[j] - p).norm() <= r)));
        out.sort_unstable();
    }

    /// For every point i, the other points within `r` of it, ascending (i excluded).
    pub fn neighbour_lists(&self, r: f64) -> Vec<Vec<usize>> {
        (0..self.points.len())
            .map(|i| {
                let mut v = self.within(&self.points[i], r);
                v.retain(|&j| j != i);
                v
            })
            .collect()
    }
}

fn key(p: &Vec3, cell: f64) -> Cell {
    let k = |x: f64| (x / cell).floor() as i64;
    (k(p.x), k(p.y), k(p.z))
}

/// The exact minimum 3-D distance between two distinct points (∞ for fewer than two).
///
/// Bucketing at a cutoff c finds every pair closer than c; if none is, the cutoff doubles.
/// The first cutoff is a typical spacing (the side of a cube holding one point on average in
/// the bounding box), so a swarm in formation settles in one or two passes.
pub fn min_pair_distance(points: &[Vec3]) -> f64 {
    if points.len() < 2 {
        return f64::INFINITY;
    }
    let (lo, hi) = points.iter().fold((points[0], points[0]), |(lo, hi), p| (lo.inf(p), hi.sup(p)));
    let extent = hi - lo;
    let diag = extent.norm();
    if diag == 0.0 || !diag.is_finite() {
        // All points coincide (distance 0) or a coordinate is not finite: scan directly.
        return brute_min(points);
    }
    let volume: f64 = extent.iter().map(|e| e.max(diag * 1e-3)).product();
    let mut cutoff = (volume / points.len() as f64).cbrt().max(diag * 1e-6);
    if !cutoff.is_finite() {
        // The volume overflowed (coordinates near 1e100 and beyond): no grid is meaningful.
        return brute_min(points);
    }
    loop {
        let grid = SpatialGrid::new(points, cutoff);
        let mut best = f64::INFINITY;
        for (i, p) in points.iter().enumerate() {
            for j in grid.within(p, cutoff) {
                if j > i {
                    best = best.min((points[j] - p).norm());
                }
            }
        }
        if best <= cutoff || cutoff > diag {
            return best;
        }
        cutoff *= 2.0;
    }
}

fn brute_min(points: &[Vec3]) -> f64 {
    let mut best = f64::INFINITY;
    for i in 0..points.len() {
        for j in i + 1..points.len() {
            best = best.min((points[i] - points[j]).norm());
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn cloud(rng: &mut ChaCha8Rng, n: usize, extent: f64) -> Vec<Vec3> {
        (0..n)
            .map(|_| Vec3::new(rng.random_range(-extent..extent), rng.random_range(-extent..extent), rng.random_range(0.0..extent * 0.2)))
            .collect()
    }

    #[test]
    fn neighbour_lists_match_brute_force_on_random_clouds() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        for trial in 0..60 {
            let n = rng.random_range(1..300);
            let extent = rng.random_range(0.5..30.0);
            let pts = cloud(&mut rng, n, extent);
            let r = rng.random_range(0.05..5.0);
            // Cells smaller, equal and larger than the radius must all give the same answer.
            let cell = r * [0.3, 1.0, 2.5][trial % 3];
            let lists = SpatialGrid::new(&pts, cell).neighbour_lists(r);
            for i in 0..n {
                let brute: Vec<usize> = (0..n).filter(|&j| j != i && (pts[j] - pts[i]).norm() <= r).collect();
                assert_eq!(lists[i], brute, "trial {trial}, point {i}");
            }
        }
    }

    fn brute_lists(pts: &[Vec3], r: f64) -> Vec<Vec<usize>> {
        (0..pts.len()).map(|i| (0..pts.len()).filter(|&j| j != i && (pts[j] - pts[i]).norm() <= r).collect()).collect()
    }

    proptest::proptest! {
        /// The dense and the hashed cell layouts both give the brute-force neighbour lists, on
        /// random clouds (clustered ones too, by a small extent), radii and cell sides.
        #[test]
        fn dense_and_hashed_cells_match_brute_force(
            seed in 0u64..1_000_000,
            n in 0usize..200,
            extent in 0.05f64..40.0,
            r in 0.01f64..6.0,
            cell_factor in 0.2f64..3.0,
        ) {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            let pts = cloud(&mut rng, n, extent);
            let want = brute_lists(&pts, r);
            let cell = r * cell_factor;
            let dense = SpatialGrid::new(&pts, cell);
            proptest::prop_assert_eq!(dense.neighbour_lists(r), want.clone());
            let hashed = SpatialGrid { points: &pts, cell, cells: Some(Buckets::build_with(&pts, cell, 0)) };
            proptest::prop_assert!(matches!(hashed.cells, Some(Buckets::Hashed(_))));
            proptest::prop_assert_eq!(hashed.neighbour_lists(r), want);
            // A query point off the swarm's box is clipped, not mis-indexed.
            let far = Vec3::new(extent * 3.0, -extent * 2.0, 1.0);
            let brute: Vec<usize> = (0..n).filter(|&j| (pts[j] - far).norm() <= r * 4.0).collect();
            proptest::prop_assert_eq!(dense.within(&far, r * 4.0), brute);
        }
    }

    #[test]
    fn min_pair_distance_is_exact() {
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        for _ in 0..60 {
            let n = rng.random_range(2..400);
            let extent = rng.random_range(0.1..100.0);
            let mut pts = cloud(&mut rng, n, extent);
            if rng.random_bool(0.2) {
                let k = rng.random_range(0..n);
                pts.push(pts[k]); // a duplicate point: distance 0
            }
            assert_eq!(min_pair_distance(&pts), brute_min(&pts));
        }
        assert_eq!(min_pair_distance(&[Vec3::zeros()]), f64::INFINITY);
        // Two far clusters: the first cutoff finds nothing, doubling must.
        let pts = [Vec3::zeros(), Vec3::new(1000.0, 0.0, 0.0), Vec3::new(1000.0, 3.0, 0.0)];
        assert_eq!(min_pair_distance(&pts), 3.0);
    }

    /// Huge but finite extents, infinite radii and overflowing cells must answer (exactly, by
    /// brute force), not spin: each of these looped forever or overflowed a key before.
    #[test]
    fn huge_extents_and_infinite_radii_terminate_with_the_exact_answer() {
        let t0 = std::time::Instant::now();
        let pts = [Vec3::new(1e120, 0.0, 1.0), Vec3::new(0.0, 0.0, 1.0), Vec3::new(0.8, 0.0, 1.0)];
        assert_eq!(min_pair_distance(&pts), brute_min(&pts));
        let pts = [Vec3::new(1e300, -1e300, 1.0), Vec3::new(-1e300, 1e300, 1.0), Vec3::new(0.0, 0.0, 0.0)];
        assert_eq!(min_pair_distance(&pts), brute_min(&pts));
        for cell in [1.0, 1e-9, f64::INFINITY, f64::MAX] {
            let g = SpatialGrid::new(&pts, cell);
            assert_eq!(g.within(&pts[2], f64::INFINITY), vec![0, 1, 2]);
            assert_eq!(g.within(&pts[2], 1e200), vec![2]);
            assert_eq!(g.neighbour_lists(1.0), vec![Vec::<usize>::new(); 3]);
        }
        // A tiny cell with a large radius would visit ~1e27 cells: it must scan instead.
        let near: Vec<Vec3> = (0..50).map(|k| Vec3::new(k as f64 * 0.1, 0.0, 0.0)).collect();
        let g = SpatialGrid::new(&near, 1e-9);
        assert_eq!(g.within(&near[0], 1.0).len(), 11);
        assert!(t0.elapsed().as_secs_f64() < 5.0, "took {:?}", t0.elapsed());
    }
}
