//! The plan a UAV flies when its cell QP is infeasible and it has no plan left to follow:
//! brake, on every axis, as hard as the acceleration box allows without reversing,
//! u_k = clamp(−v_k/h, a_min, a_max). Each axis's speed falls monotonically to zero, so a
//! velocity inside its box stays inside it.

use crate::dynamics::clamp_box;
use crate::geometry::Vec3;
use crate::luis_qp::ZohPlan;
use crate::scenario::Bounds;

/// K braking inputs of length h from velocity `v0`.
pub fn braking_plan(v0: &Vec3, bounds: &Bounds, h: f64, steps: usize) -> ZohPlan {
    let mut v = *v0;
    let inputs = (0..steps)
        .map(|_| {
            let u = clamp_box(&(-v / h), &bounds.a_min, &bounds.a_max);
            v += u * h;
            u
        })
        .collect();
    ZohPlan { h, inputs }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn braking_stops_without_reversing() {
        let b = crate::testing::scenario("paper_3uav.toml").bounds;
        let v0 = Vec3::new(0.4, -0.25, 0.1);
        let plan = braking_plan(&v0, &b, 0.2, 15);
        let mut v = v0;
        for u in &plan.inputs {
            assert!((0..3).all(|k| u[k] >= b.a_min[k] && u[k] <= b.a_max[k]), "{u:?}");
            let next = v + u * 0.2;
            assert!((0..3).all(|k| next[k].abs() <= v[k].abs() && next[k] * v[k] >= 0.0), "{v:?} → {next:?}");
            v = next;
        }
        assert!(v.norm() < 1e-12, "{v:?}");
    }
}
