use super::*;
use crate::scenario::Bounds;

fn env() -> Envelope {
    Envelope {
        bounds: Bounds {
            v_min: Vec3::repeat(-0.4),
            v_max: Vec3::repeat(0.4),
            a_min: Vec3::new(-0.5, -0.5, -0.1),
            a_max: Vec3::new(0.5, 0.5, 0.1),
        },
        xi_pr: 0.35,
    }
}

fn at(p: Vec3, v: Vec3) -> UavState {
    UavState { p, v }
}

fn inside(a: &Vec3, b: &Bounds) -> bool {
    (0..3).all(|k| a[k] >= b.a_min[k] - 1e-15 && a[k] <= b.a_max[k] + 1e-15)
}

#[test]
fn attraction_points_at_the_target() {
    let prm = ApfParams::default();
    let s = at(Vec3::new(0.0, 0.0, 1.0), Vec3::zeros());
    let t = at(Vec3::new(0.1, 0.2, 1.0), Vec3::zeros());
    let a = command(&s, &t, &[], &[], &env(), 0.04, &prm);
    let dir = (t.p - s.p).normalize();
    assert!((a.normalize() - dir).norm() < 1e-12, "{a:?}");
    // Far away the box clips it, still towards the target in the horizontal plane.
    let t = at(Vec3::new(0.0, 5.0, 1.0), Vec3::zeros());
    let a = command(&s, &t, &[], &[], &env(), 0.04, &prm);
    assert!(a.y > 0.0 && a.x == 0.0 && a.z == 0.0, "{a:?}");
}

#[test]
fn repulsion_pushes_away_from_a_close_obstacle() {
    let prm = ApfParams::default();
    let o = ObstacleSnapshot { center: [0.0, 0.6], velocity: [0.0, 0.0], radius: 0.5 };
    // Target straight behind the obstacle; hovering 0.05 m outside its safety radius.
    let s = at(Vec3::new(0.0, 0.05, 1.0), Vec3::zeros());
    let t = at(Vec3::new(0.0, 3.0, 1.0), Vec3::zeros());
    let a = command(&s, &t, &[o], &[], &env(), 0.04, &prm);
    assert!(a.y < 0.0, "should be pushed back, got {a:?}");
    // Outside the influence distance the obstacle does nothing.
    assert_eq!(obstacle_repulsion(&Vec3::new(0.0, -0.3, 1.0), &[o], &prm), Vec3::zeros());
    // A neighbour close below pushes up (3-D).
    let r = neighbour_repulsion(&Vec3::new(0.0, 0.0, 1.0), &[Vec3::new(0.0, 0.0, 0.6)], 0.35, &prm);
    assert!(r.z > 0.0 && r.x == 0.0 && r.y == 0.0, "{r:?}");
}

#[test]
fn output_is_always_inside_the_boxes() {
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
    let prm = ApfParams::default();
    let e = env();
    let dt = 0.04;
    for _ in 0..2000 {
        let mut r3 = |s: f64| Vec3::new(rng.random_range(-s..s), rng.random_range(-s..s), rng.random_range(-s..s));
        let s = at(r3(3.0), r3(0.4));
        let t = at(r3(3.0), Vec3::zeros());
        let nb = [s.p + r3(0.5), s.p + r3(0.5)];
        let o = ObstacleSnapshot { center: [s.p.x + 0.3, s.p.y - 0.2], velocity: [0.0, 0.0], radius: 0.5 };
        let a = command(&s, &t, &[o], &nb, &e, dt, &prm);
        assert!(inside(&a, &e.bounds), "{a:?}");
        let v1 = s.v + a * dt;
        assert!((0..3).all(|k| v1[k] <= e.bounds.v_max[k] + 1e-12 && v1[k] >= e.bounds.v_min[k] - 1e-12), "{v1:?}");
    }
    // Non-finite input still gives a finite command in the box.
    let s = at(Vec3::new(f64::NAN, 0.0, 0.0), Vec3::zeros());
    let a = command(&s, &at(Vec3::zeros(), Vec3::zeros()), &[], &[], &e, dt, &prm);
    assert!(a.iter().all(|x| x.is_finite()) && inside(&a, &e.bounds));
}

#[test]
fn velocity_box_is_respected() {
    let prm = ApfParams::default();
    let e = env();
    let dt = 0.04;
    // At the velocity limit towards a far target: the law must not accelerate further.
    let s = at(Vec3::zeros(), Vec3::new(0.0, 0.4, 0.0));
    let t = at(Vec3::new(0.0, 10.0, 0.0), Vec3::zeros());
    let a = command(&s, &t, &[], &[], &e, dt, &prm);
    assert!(a.y <= 1e-12, "{a:?}");
    // Just under the limit: only what is left to the limit.
    let s = at(Vec3::zeros(), Vec3::new(0.0, 0.39, 0.0));
    let a = command(&s, &t, &[], &[], &e, dt, &prm);
    assert!((s.v.y + a.y * dt - 0.4).abs() < 1e-12, "{a:?}");
    // Beyond the limit (e.g. a disturbance): brake as hard as the box allows.
    let s = at(Vec3::zeros(), Vec3::new(0.0, 0.5, 0.0));
    assert_eq!(command(&s, &t, &[], &[], &e, dt, &prm).y, -0.5);
    // The roll-out keeps every predicted velocity in the box.
    let hz = Horizon { horizon_s: 0.8, stages: 20, control_period_s: 0.04, segments: 2 };
    let tr = rollout(&at(Vec3::zeros(), Vec3::zeros()), &t, &[], &[], &e, &hz, &prm);
    assert_eq!(tr.stages(), 20);
    assert!(tr.v.iter().all(|v| v.amax() <= 0.4 + 1e-12));
}
