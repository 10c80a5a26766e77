//! The linear programs against exhaustive solutions of small random problems.

use super::lines::{Line, V2};
use super::lp::{least_violation, solve, Goal};
use super::lp3d;
use super::planes::{Plane, V3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn random_lines(rng: &mut ChaCha8Rng, n: usize) -> Vec<Line> {
    (0..n)
        .map(|_| {
            let a: f64 = rng.random_range(0.0..std::f64::consts::TAU);
            let point = V2::new(rng.random_range(-0.5..0.5), rng.random_range(-0.5..0.5));
            Line { point, direction: V2::new(a.cos(), a.sin()) }
        })
        .collect()
}

/// The nearest point to `pref` in the disc of radius `max` and all `lines`, by enumerating
/// every candidate vertex of the optimum (the point itself, its projections on each line and
/// on the circle, pairwise line crossings and line–circle crossings).
fn exhaustive(lines: &[Line], max: f64, pref: V2) -> Option<V2> {
    let mut cands = vec![pref, pref * (max / pref.norm())];
    for (k, l) in lines.iter().enumerate() {
        cands.push(l.point + l.direction * l.direction.dot(&(pref - l.point)));
        let b = l.point.dot(&l.direction);
        let disc = b * b + max * max - l.point.norm_squared();
        if disc >= 0.0 {
            cands.push(l.point + l.direction * (-b - disc.sqrt()));
            cands.push(l.point + l.direction * (-b + disc.sqrt()));
        }
        for m in &lines[..k] {
            let d = super::lines::det(&l.direction, &m.direction);
            if d.abs() > 1e-12 {
                cands.push(l.point + l.direction * (super::lines::det(&m.direction, &(l.point - m.point)) / d));
            }
        }
    }
    let ok = |x: &V2| x.norm() <= max + 1e-9 && lines.iter().all(|l| l.violation(x) <= 1e-9);
    cands.into_iter().filter(ok).min_by(|a, b| (a - pref).norm().total_cmp(&(b - pref).norm()))
}

#[test]
fn the_planar_program_finds_the_nearest_admitted_velocity_or_reports_none() {
    let mut rng = ChaCha8Rng::seed_from_u64(33);
    let (mut feasible, mut infeasible) = (0, 0);
    for _ in 0..2000 {
        let n = rng.random_range(1..7);
        let lines = random_lines(&mut rng, n);
        let pref = V2::new(rng.random_range(-0.8..0.8), rng.random_range(-0.8..0.8));
        let mut v = V2::zeros();
        let failed = solve(&lines, 0.4, Goal::Nearest(pref), &mut v);
        match exhaustive(&lines, 0.4, pref) {
            Some(best) => {
                feasible += 1;
                assert_eq!(failed, lines.len());
                assert!((v - best).norm() < 1e-7, "{v:?} vs {best:?} for {lines:?}");
            }
            None => {
                infeasible += 1;
                assert!(failed < lines.len());
                // The fallback minimises the largest violation: no sampled velocity does better.
                least_violation(&lines, 0, failed, 0.4, &mut v);
                let worst = |x: &V2| lines.iter().map(|l| l.violation(x)).fold(f64::NEG_INFINITY, f64::max);
                assert!(v.norm() <= 0.4 + 1e-9);
                for _ in 0..200 {
                    let (r, a) = (0.4 * rng.random_range(0.0f64..1.0).sqrt(), rng.random_range(0.0..std::f64::consts::TAU));
                    let x = V2::new(r * a.cos(), r * a.sin());
                    assert!(worst(&v) <= worst(&x) + 1e-7, "{v:?} ({}) worse than {x:?} ({})", worst(&v), worst(&x));
                }
            }
        }
    }
    assert!(feasible > 200 && infeasible > 200, "{feasible} {infeasible}");
}

#[test]
fn the_3d_program_solves_flat_problems_as_the_planar_one_and_is_optimal_in_space() {
    let mut rng = ChaCha8Rng::seed_from_u64(34);
    for _ in 0..1000 {
        let n = rng.random_range(1..6);
        let lines = random_lines(&mut rng, n);
        let pref = V2::new(rng.random_range(-0.8..0.8), rng.random_range(-0.8..0.8));
        let (mut v2, mut v3) = (V2::zeros(), V3::zeros());
        let planes: Vec<Plane> = lines.iter().map(Plane::vertical).collect();
        let f2 = solve(&lines, 0.4, Goal::Nearest(pref), &mut v2);
        let f3 = lp3d::solve(&planes, 0.4, lp3d::Goal3::Nearest(V3::new(pref.x, pref.y, 0.0)), &mut v3);
        assert_eq!(f2 == lines.len(), f3 == planes.len());
        if f2 == lines.len() {
            assert!((V3::new(v2.x, v2.y, 0.0) - v3).norm() < 1e-7, "{v2:?} {v3:?}");
        }
    }
    // Tilted half-spaces: the result is admitted, and no admitted sample is nearer.
    let mut solved = 0;
    for _ in 0..500 {
        let n = rng.random_range(1..5);
        let planes: Vec<Plane> = (0..n)
            .map(|_| {
                let normal = V3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0)).normalize();
                Plane { point: V3::new(rng.random_range(-0.3..0.3), rng.random_range(-0.3..0.3), rng.random_range(-0.3..0.3)), normal }
            })
            .collect();
        let pref = V3::new(rng.random_range(-0.6..0.6), rng.random_range(-0.6..0.6), rng.random_range(-0.6..0.6));
        let mut v = V3::zeros();
        if lp3d::solve(&planes, 0.4, lp3d::Goal3::Nearest(pref), &mut v) < planes.len() {
            continue;
        }
        solved += 1;
        assert!(v.norm() <= 0.4 + 1e-9 && planes.iter().all(|p| p.violation(&v) <= 1e-9));
        for _ in 0..300 {
            let x = V3::new(rng.random_range(-0.4..0.4), rng.random_range(-0.4..0.4), rng.random_range(-0.4..0.4));
            if x.norm() <= 0.4 && planes.iter().all(|p| p.violation(&x) <= 0.0) {
                assert!((v - pref).norm() <= (x - pref).norm() + 1e-9, "{v:?} farther than {x:?}");
            }
        }
    }
    assert!(solved > 100, "{solved}");
}
