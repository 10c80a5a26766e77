//! The joint NLP as a [`BoxProblem`], its starting points and its predictions.

use super::joint::{evaluate, Joint, JointWorkspace};
use crate::cost::Need;
use crate::nlp::objective::predict_segments;
use crate::nlp::shift_segments;
use crate::solver::BoxProblem;
use crate::trajectory::Trajectory;
use nalgebra::DMatrix;

/// The joint NLP: σ of every UAV in the acceleration box, ω in [ω_min, ω_max] and searched in
/// ln ω by the native backend (Ipopt sees ω itself). `eval` passes `need` through, so Ipopt's
/// [`Need::ExactHessian`] gets the exact joint Hessian, 3M·n + 1 variables (19 on the paper
/// scenario), dense: ω couples every variable and the collision terms every pair of UAVs.
pub struct JointNlp<'a> {
    pub jp: &'a Joint,
    pub ws: &'a mut JointWorkspace,
}

impl BoxProblem for JointNlp<'_> {
    fn dim(&self) -> usize {
        self.jp.dim()
    }

    fn bounds(&self, lower: &mut [f64], upper: &mut [f64]) {
        self.jp.params.box_bounds(self.jp.omega_index() / 3, lower, upper);
    }

    fn eval(&mut self, x: &[f64], need: Need, grad: &mut [f64], hess: &mut DMatrix<f64>) -> f64 {
        let f = evaluate(self.jp, x, need, self.ws);
        if need >= Need::Gradient {
            grad.copy_from_slice(self.ws.grad.as_slice());
        }
        if need >= Need::Hessian {
            hess.copy_from(&self.ws.hess);
        }
        f
    }

    fn log_scaled(&self, i: usize) -> bool {
        i == self.jp.omega_index()
    }
}

/// Hover for every UAV (σ = 0 clamped into the box), ω at its upper bound.
pub fn cold_start(jp: &Joint) -> Vec<f64> {
    let b = &jp.params.bounds;
    let iw = jp.omega_index();
    let mut x: Vec<f64> = (0..iw).map(|i| 0.0f64.clamp(b.a_min[i % 3], b.a_max[i % 3])).collect();
    x.push(jp.params.penalty.omega_max);
    x
}

/// The previous joint solution advanced by `delta_s`: each UAV's segments shifted as in
/// DNMPC ([`shift_segments`]), ω kept.
pub fn shifted(jp: &Joint, x: &[f64], delta_s: f64) -> Vec<f64> {
    let hz = &jp.params.horizon;
    let iw = jp.omega_index();
    let mut out = Vec::with_capacity(x.len());
    for u in 0..jp.n_uavs() {
        let mut one = jp.segments_of(x, u).to_vec();
        one.push(x[iw]);
        let s = shift_segments(&one, hz.segments, hz.horizon_s, delta_s);
        out.extend_from_slice(&s[..3 * hz.segments]);
    }
    out.push(x[iw]);
    out
}

/// Each UAV's forward-Euler prediction for x.
pub fn predictions(jp: &Joint, x: &[f64]) -> Vec<Trajectory> {
    (0..jp.n_uavs()).map(|u| predict_segments(&jp.states[u], jp.segments_of(x, u), &jp.params.horizon)).collect()
}
