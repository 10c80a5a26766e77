//! One ORCA query in 3-D velocity space (RVO2-3D's rule) for UAVs that do not share one
//! altitude: neighbours are spheres and count by their 3-D distance, so a UAV passing well
//! above or below is not in the way. Cylinders are vertical and unbounded: their half-planes
//! are the planar ones ([`super::velocity`]) on the horizontal velocity, as vertical
//! half-spaces, and the polygons' stay hard as in the plane.

use super::lines::pair_line;
use super::lines::Pair;
use super::lp3d::{least_violation, solve, Goal3};
use super::planes::{pair_plane, Pair3, Plane, V3};
use super::velocity::{finite, half_planes, share, v2, Disc, Query};

/// A sphere with its velocity: the UAV itself or a neighbour.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sphere {
    pub p: [f64; 3],
    pub v: [f64; 3],
    pub radius: f64,
    /// As [`Disc::responsibility`].
    pub responsibility: f64,
}

impl Sphere {
    /// The horizontal section through the centre.
    fn disc(&self) -> Disc {
        Disc { p: [self.p[0], self.p[1]], v: [self.v[0], self.v[1]], radius: self.radius, responsibility: self.responsibility }
    }
}

fn v3(x: [f64; 3]) -> V3 {
    V3::new(x[0], x[1], x[2])
}

/// The 3-D ORCA velocity of `own` among the `neighbours` (nearest first, already selected),
/// the static polygon `obstacles` and the moving cylinders `movers` (non-reactive discs): the
/// velocity nearest `pref_velocity` in the ball of radius `q.max_speed` (`q.pref_velocity` is
/// unused). Returns `own.v` when an input is not finite.
pub fn orca_velocity_3d(
    own: &Sphere,
    pref_velocity: [f64; 3],
    neighbours: &[Sphere],
    obstacles: &[Vec<[f64; 2]>],
    movers: &[Disc],
    q: &Query,
) -> [f64; 3] {
    let flat = own.disc();
    let ok = finite(&flat, movers, obstacles, &pref_velocity)
        && own.p.iter().chain(&own.v).all(|x| x.is_finite())
        && neighbours.iter().all(|s| s.p.iter().chain(&s.v).chain([&s.radius]).all(|x| x.is_finite()));
    if !ok {
        return own.v;
    }
    let (lines, hard) = half_planes(&flat, &[], obstacles, q);
    let mut planes: Vec<Plane> = lines.iter().map(Plane::vertical).collect();
    let (p, v) = (v3(own.p), v3(own.v));
    for m in movers {
        let pair = Pair { rel_p: v2(m.p) - v2(flat.p), rel_v: v2(flat.v) - v2(m.v), combined_radius: own.radius + m.radius };
        planes.extend(pair_line(&pair, &v2(flat.v), q.time_horizon_s, q.time_step_s, share(&flat, m)).map(|l| Plane::vertical(&l)));
    }
    for nb in neighbours {
        let pair = Pair3 { rel_p: v3(nb.p) - p, rel_v: v - v3(nb.v), combined_radius: own.radius + nb.radius };
        planes.extend(pair_plane(&pair, &v, q.time_horizon_s, q.time_step_s, share(&flat, &nb.disc())));
    }
    let mut out = V3::zeros();
    let failed = solve(&planes, q.max_speed, Goal3::Nearest(v3(pref_velocity)), &mut out);
    if failed < planes.len() {
        least_violation(&planes, hard, failed, q.max_speed, &mut out);
    }
    if out.iter().all(|x| x.is_finite()) {
        [out.x, out.y, out.z]
    } else {
        own.v
    }
}
