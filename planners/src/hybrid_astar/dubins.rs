//! Dubins curves: the shortest forward paths of bounded curvature between two poses
//! (Dubins 1957), used as Hybrid A*'s analytic expansion to the goal.
//!
//! The six words LSL, RSR, LSR, RSL, RLR, LRL are written in the normalized form of Shkel &
//! Lumelsky (2001): distances in units of the turning radius ρ, headings α, β measured from
//! the start-to-goal direction. Each word's segment lengths (t, p, q) come from its closed
//! form; every result is checked against the goal before it is returned, so a degenerate case
//! (rounding in acos/sqrt) can never produce a path that misses the goal.

use super::primitives::{wrap_angle, Arc, Pose};
use std::f64::consts::TAU;

/// One of the six Dubins words.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Word {
    Lsl,
    Rsr,
    Lsr,
    Rsl,
    Rlr,
    Lrl,
}

impl Word {
    pub const ALL: [Word; 6] = [Word::Lsl, Word::Rsr, Word::Lsr, Word::Rsl, Word::Rlr, Word::Lrl];

    /// Curvature sign of each segment: +1 left, 0 straight, −1 right.
    fn turns(self) -> [f64; 3] {
        match self {
            Word::Lsl => [1.0, 0.0, 1.0],
            Word::Rsr => [-1.0, 0.0, -1.0],
            Word::Lsr => [1.0, 0.0, -1.0],
            Word::Rsl => [-1.0, 0.0, 1.0],
            Word::Rlr => [-1.0, 1.0, -1.0],
            Word::Lrl => [1.0, -1.0, 1.0],
        }
    }
}

/// A Dubins path: its word and its three segments as arcs.
#[derive(Debug, Clone, PartialEq)]
pub struct DubinsPath {
    pub word: Word,
    pub arcs: [Arc; 3],
}

impl DubinsPath {
    pub fn length(&self) -> f64 {
        self.arcs.iter().map(|a| a.length).sum()
    }

    #[cfg(test)]
    pub fn end(&self) -> Pose {
        self.arcs[2].end()
    }
}

fn m2p(a: f64) -> f64 {
    a.rem_euclid(TAU)
}

/// Normalized segment lengths (t, p, q) of `word`, or None when the word does not exist.
fn normalized(word: Word, d: f64, alpha: f64, beta: f64) -> Option<[f64; 3]> {
    let (sa, ca, sb, cb) = (alpha.sin(), alpha.cos(), beta.sin(), beta.cos());
    let cab = (alpha - beta).cos();
    match word {
        Word::Lsl => {
            let p2 = 2.0 + d * d - 2.0 * cab + 2.0 * d * (sa - sb);
            let w = (cb - ca).atan2(d + sa - sb);
            (p2 >= 0.0).then(|| [m2p(w - alpha), p2.sqrt(), m2p(beta - w)])
        }
        Word::Rsr => {
            let p2 = 2.0 + d * d - 2.0 * cab + 2.0 * d * (sb - sa);
            let w = (ca - cb).atan2(d - sa + sb);
            (p2 >= 0.0).then(|| [m2p(alpha - w), p2.sqrt(), m2p(w - beta)])
        }
        Word::Lsr => {
            let p2 = -2.0 + d * d + 2.0 * cab + 2.0 * d * (sa + sb);
            (p2 >= 0.0).then(|| {
                let p = p2.sqrt();
                let w = (-ca - cb).atan2(d + sa + sb) - (-2.0f64).atan2(p);
                [m2p(w - alpha), p, m2p(w - beta)]
            })
        }
        Word::Rsl => {
            let p2 = -2.0 + d * d + 2.0 * cab - 2.0 * d * (sa + sb);
            (p2 >= 0.0).then(|| {
                let p = p2.sqrt();
                let w = (ca + cb).atan2(d - sa - sb) - 2.0f64.atan2(p);
                [m2p(alpha - w), p, m2p(beta - w)]
            })
        }
        Word::Rlr => {
            let c = (6.0 - d * d + 2.0 * cab + 2.0 * d * (sa - sb)) / 8.0;
            (c.abs() <= 1.0).then(|| {
                let p = m2p(TAU - c.acos());
                let t = m2p(alpha - (ca - cb).atan2(d - sa + sb) + p / 2.0);
                [t, p, m2p(alpha - beta - t + p)]
            })
        }
        Word::Lrl => {
            let c = (6.0 - d * d + 2.0 * cab + 2.0 * d * (sb - sa)) / 8.0;
            (c.abs() <= 1.0).then(|| {
                let p = m2p(TAU - c.acos());
                let t = m2p(-alpha - (ca - cb).atan2(d + sa - sb) + p / 2.0);
                [t, p, m2p(beta - alpha - t + p)]
            })
        }
    }
}

/// The path of `word` from `start` to `goal` with turning radius `rho`, if the word exists.
pub fn word_path(start: Pose, goal: Pose, rho: f64, word: Word) -> Option<DubinsPath> {
    if !(rho > 0.0 && rho.is_finite()) {
        return None;
    }
    let (dx, dy) = (goal.x - start.x, goal.y - start.y);
    let dist = dx.hypot(dy);
    let phi = dy.atan2(dx);
    let lengths = normalized(word, dist / rho, m2p(start.theta - phi), m2p(goal.theta - phi))?;
    let turns = word.turns();
    let mut pose = start;
    let mut arcs = [Arc { start, kappa: 0.0, length: 0.0 }; 3];
    for k in 0..3 {
        arcs[k] = Arc { start: pose, kappa: turns[k] / rho, length: lengths[k] * rho };
        pose = arcs[k].end();
    }
    // The guard: rounding near a word's existence boundary must not yield a path that misses.
    let tol = 1e-6 * (1.0 + dist + rho);
    let hits = pose.distance_to([goal.x, goal.y]) <= tol && wrap_angle(pose.theta - goal.theta).abs() <= 1e-6;
    hits.then_some(DubinsPath { word, arcs })
}

/// All existing words from `start` to `goal`, shortest first.
pub fn all_paths(start: Pose, goal: Pose, rho: f64) -> Vec<DubinsPath> {
    let mut v: Vec<DubinsPath> = Word::ALL.iter().filter_map(|&w| word_path(start, goal, rho, w)).collect();
    v.sort_by(|a, b| a.length().total_cmp(&b.length()));
    v
}

/// The shortest Dubins path from `start` to `goal`.
pub fn shortest(start: Pose, goal: Pose, rho: f64) -> Option<DubinsPath> {
    all_paths(start, goal, rho).into_iter().next()
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use std::f64::consts::PI;

    /// Every word that exists ends exactly at the goal pose (the closed forms, not only the
    /// guard, are right: each word must also be found for a sizeable share of random cases,
    /// and LSL/RSR, which exist for every pair of poses, must always be found).
    #[test]
    fn every_word_reaches_the_goal_pose() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let mut found = [0usize; 6];
        let trials = 2000;
        for _ in 0..trials {
            let s = Pose::new(rng.random_range(-3.0..3.0), rng.random_range(-3.0..3.0), rng.random_range(-PI..PI));
            let g = Pose::new(rng.random_range(-3.0..3.0), rng.random_range(-3.0..3.0), rng.random_range(-PI..PI));
            let rho = rng.random_range(0.2..1.5);
            for (k, &w) in Word::ALL.iter().enumerate() {
                let d = (g.x - s.x).hypot(g.y - s.y) / rho;
                let (dx, dy) = (g.x - s.x, g.y - s.y);
                let phi = dy.atan2(dx);
                let exists = normalized(w, d, m2p(s.theta - phi), m2p(g.theta - phi)).is_some();
                if let Some(p) = word_path(s, g, rho, w) {
                    found[k] += 1;
                    let e = p.end();
                    assert!(e.distance_to([g.x, g.y]) < 1e-6, "{w:?}");
                    assert!(wrap_angle(e.theta - g.theta).abs() < 1e-6, "{w:?}");
                    assert!(p.arcs.iter().all(|a| a.length >= 0.0 && (a.kappa.abs() - 1.0 / rho).abs() < 1e-12 || a.kappa == 0.0));
                } else {
                    assert!(!exists, "{w:?} exists in closed form but misses the goal: {s:?} -> {g:?}, rho {rho}");
                }
            }
        }
        assert_eq!(found[0], trials, "LSL always exists");
        assert_eq!(found[1], trials, "RSR always exists");
        for (k, &n) in found.iter().enumerate() {
            assert!(n > trials / 20, "{:?} found only {n} times", Word::ALL[k]);
        }
    }

    #[test]
    fn straight_ahead_is_a_straight_line() {
        let p = shortest(Pose::new(0.0, 0.0, 0.3), Pose::new(2.0 * 0.3f64.cos(), 2.0 * 0.3f64.sin(), 0.3), 0.5).unwrap();
        assert!((p.length() - 2.0).abs() < 1e-9, "{}", p.length());
    }

    #[test]
    fn u_turn_is_half_a_circle() {
        // Goal 2ρ to the left, heading reversed: a left half circle of length πρ.
        let rho = 0.4;
        let p = shortest(Pose::new(0.0, 0.0, 0.0), Pose::new(0.0, 2.0 * rho, PI), rho).unwrap();
        assert!((p.length() - PI * rho).abs() < 1e-9, "{:?} {}", p.word, p.length());
    }

    #[test]
    fn shortest_is_the_minimum_over_words_and_never_below_the_distance() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        let mut ccc_won = 0;
        for _ in 0..500 {
            let s = Pose::new(0.0, 0.0, rng.random_range(-PI..PI));
            let g = Pose::new(rng.random_range(-1.5..1.5), rng.random_range(-1.5..1.5), rng.random_range(-PI..PI));
            let best = shortest(s, g, 0.5).expect("LSL always exists");
            let min = Word::ALL.iter().filter_map(|&w| word_path(s, g, 0.5, w)).map(|p| p.length()).fold(f64::INFINITY, f64::min);
            assert_eq!(best.length(), min);
            assert!(best.length() >= g.x.hypot(g.y) - 1e-9);
            ccc_won += usize::from(matches!(best.word, Word::Rlr | Word::Lrl));
        }
        // Close goals with awkward headings are where the CCC words are shortest.
        assert!(ccc_won > 0);
    }

    #[test]
    fn bad_radius_gives_none() {
        let s = Pose::new(0.0, 0.0, 0.0);
        assert!(shortest(s, Pose::new(1.0, 0.0, 0.0), 0.0).is_none());
        assert!(shortest(s, Pose::new(1.0, 0.0, 0.0), f64::NAN).is_none());
    }
}
