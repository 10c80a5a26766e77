//! The centralized NLP: every UAV's segments and one penalty variable in one program,
//!
//!   min over σ^u ∈ [a_min, a_max]^M (u = 0…n−1), ω ∈ [ω_min, ω_max] of
//!       Σ_u h·Σ_q L̂_u(τ_q) + δ·ω^β,
//!
//! where L̂_u holds the same terms as the distributed problem (`nlp::objective::add_own_terms`
//! and `add_pair_terms`), but the other UAVs' positions are their predictions from the same
//! decision vector, not broadcasts: formation and collision terms couple the pairs. Each
//! ordered pair (u, j) contributes its own terms, exactly as Σ_u of the distributed objectives
//! would. The penalty term δ·ω^β appears once.

use super::stage_map::{map_to_x, Placement};
use crate::cost::{Need, StageModel, StageVars};
use crate::geometry::Vec3;
use crate::nlp::objective::{add_own_terms, add_pair_terms, sigma};
use crate::nlp::sensitivity::Sensitivities;
use crate::nlp::NlpParams;
use crate::obstacle::ObstacleSnapshot;
use crate::planner::UavState;
use crate::scenario::FormationOffsets;
use nalgebra::{DMatrix, DVector};

/// The data of one joint solve.
#[derive(Debug, Clone)]
pub struct Joint {
    pub params: NlpParams,
    /// Current states, one per UAV.
    pub states: Vec<UavState>,
    pub targets: Vec<UavState>,
    pub obstacles: Vec<ObstacleSnapshot>,
    pub formation: FormationOffsets,
}

impl Joint {
    pub fn n_uavs(&self) -> usize {
        self.states.len()
    }

    /// 3M·n + 1.
    pub fn dim(&self) -> usize {
        3 * self.params.horizon.segments * self.n_uavs() + 1
    }

    /// Index of ω in x.
    pub fn omega_index(&self) -> usize {
        self.dim() - 1
    }

    /// UAV u's segments σ^u_1…σ^u_M in x.
    pub fn segments_of<'x>(&self, x: &'x [f64], u: usize) -> &'x [f64] {
        let m3 = 3 * self.params.horizon.segments;
        &x[m3 * u..m3 * (u + 1)]
    }
}

/// Preallocated buffers for one (n, N, M).
#[derive(Debug, Clone)]
pub struct JointWorkspace {
    n: usize,
    sens: Sensitivities,
    stage: StageModel,
    /// Joint stage gradient and curvature, 9n + 1.
    g: DVector<f64>,
    hs: DMatrix<f64>,
    p: Vec<Vec3>,
    v: Vec<Vec3>,
    /// Gradient and curvature (model or exact Hessian) in x of the last evaluation that asked
    /// for them.
    pub grad: DVector<f64>,
    pub hess: DMatrix<f64>,
}

impl JointWorkspace {
    pub fn for_problem(jp: &Joint) -> Self {
        let n = jp.n_uavs();
        let hz = &jp.params.horizon;
        let nz = 9 * n + 1;
        Self {
            n,
            sens: Sensitivities::new(hz.stages, hz.segments, jp.params.h()),
            stage: StageModel::default(),
            g: DVector::zeros(nz),
            hs: DMatrix::zeros(nz, nz),
            p: vec![Vec3::zeros(); n],
            v: vec![Vec3::zeros(); n],
            grad: DVector::zeros(jp.dim()),
            hess: DMatrix::zeros(jp.dim(), jp.dim()),
        }
    }

    /// Whether this workspace fits `jp`'s sizes.
    pub fn fits(&self, jp: &Joint) -> bool {
        let hz = &jp.params.horizon;
        self.n == jp.n_uavs() && self.sens.stages == hz.stages && self.sens.segments == hz.segments && self.sens.h == jp.params.h()
    }
}

/// The joint objective at x; with `need` ≥ Gradient also `ws.grad`, with Hessian `ws.hess`
/// (the curvature model; with [`Need::ExactHessian`] the exact Hessian: the terms' exact stage
/// Hessians, placed by [`Placement`] — a pair term is a function of p_i − p_j, so its
/// curvature in (p_i, p_j) is exactly [H, −H; −H, H] — and mapped through the linear
/// prediction).
pub fn evaluate(jp: &Joint, x: &[f64], need: Need, ws: &mut JointWorkspace) -> f64 {
    debug_assert!(ws.fits(jp));
    let n = jp.n_uavs();
    let m = jp.params.horizon.segments;
    let h = jp.params.h();
    let iw = jp.omega_index();
    let omega = x[iw];
    if need >= Need::Gradient {
        ws.grad.fill(0.0);
    }
    if need >= Need::Hessian {
        ws.hess.fill(0.0);
    }
    for u in 0..n {
        ws.p[u] = jp.states[u].p;
        ws.v[u] = jp.states[u].v;
    }
    let mut total = 0.0;
    let mut st = std::mem::take(&mut ws.stage);
    for q in 0..ws.sens.stages {
        let k = ws.sens.segment(q);
        if need >= Need::Gradient {
            ws.g.fill(0.0);
        }
        if need >= Need::Hessian {
            ws.hs.fill(0.0);
        }
        for i in 0..n {
            let z = StageVars { p: ws.p[i], v: ws.v[i], a: sigma(x, i * m + k), omega };
            st.clear(need);
            add_own_terms(&jp.params, &jp.targets[i], &jp.obstacles, q, &z, need, &mut st);
            total += h * st.value;
            if need >= Need::Gradient {
                Placement::own(i, n).scatter(&st, need, &mut ws.g, &mut ws.hs);
            }
            for j in (0..n).filter(|&j| j != i) {
                st.clear(need);
                add_pair_terms(&jp.params, &ws.p[j], jp.formation.get(i, j).as_ref(), &z, need, &mut st);
                total += h * st.value;
                if need >= Need::Gradient {
                    Placement::pair(i, j, n).scatter(&st, need, &mut ws.g, &mut ws.hs);
                }
            }
        }
        if need >= Need::Gradient {
            map_to_x(&ws.sens, n, q, &ws.g, &ws.hs, need, &mut ws.grad, &mut ws.hess);
        }
        for u in 0..n {
            let a = sigma(x, u * m + k);
            (ws.p[u], ws.v[u]) = crate::dynamics::euler_step(&ws.p[u], &ws.v[u], &a, h);
        }
    }
    ws.stage = st;
    total + crate::cost::omega::add_omega_cost(&jp.params.penalty, omega, iw, need, &mut ws.grad, &mut ws.hess)
}
