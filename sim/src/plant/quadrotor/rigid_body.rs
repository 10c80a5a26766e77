//! Rigid-body quadrotor dynamics with first-order motors, integrated by fixed-step RK4.
//!
//! World frame z up, body frame FLU (x forward, y left, z up, thrust along body z):
//!   ṗ = v,  v̇ = R(q)·(k·(0, 0, Σf) + F_drag)/m − g e_z + d,  q̇ = ½ q ⊗ (0, ω),
//!   ω̇ = J⁻¹(k·τ(f) − ω × Jω),  ḟ = (f_cmd − f)/τ_m,
//! with J the full inertia tensor, f the thrusts the controller's map assigns to the motors'
//! state, k the true-thrust factor (thrust-map scale, battery sag, ground effect) and d an
//! external acceleration (the scenario's disturbance plus downwash), both held over the step;
//! F_drag = K_aero (Σω_i) Rᵀv, ω_i = √(k f_i / c_T) (Förster 2015, see
//! `planners::scenario::plant::effects`) when rotor drag is on.
//! The quaternion is integrated as four numbers and renormalised after every step.

use super::mixer::Mixer;
use nalgebra::{Matrix3, Quaternion, UnitQuaternion};
use planners::scenario::plant::{AeroParams, VehicleParams};
use planners::Vec3;

/// The full state of one vehicle.
#[derive(Debug, Clone, PartialEq)]
pub struct BodyState {
    pub p: Vec3,
    pub v: Vec3,
    /// Body-to-world rotation.
    pub q: UnitQuaternion<f64>,
    /// Body rates in the body frame, rad/s.
    pub w: Vec3,
    /// Actual motor thrusts, N.
    pub f: [f64; 4],
}

impl BodyState {
    /// At `p` with velocity `v`, level, motors at hover thrust under gravity `g`.
    pub fn hover(p: Vec3, v: Vec3, params: &VehicleParams, g: f64) -> Self {
        Self { p, v, q: UnitQuaternion::identity(), w: Vec3::zeros(), f: [params.hover_motor_n(g); 4] }
    }
}

/// The time derivative of a state (the quaternion's as raw coordinates).
#[derive(Debug, Clone, Copy)]
struct Deriv {
    p: Vec3,
    v: Vec3,
    q: Quaternion<f64>,
    w: Vec3,
    f: [f64; 4],
}

/// A state with a raw (not yet normalised) quaternion, for the RK4 stages.
#[derive(Debug, Clone, Copy)]
struct Raw {
    p: Vec3,
    v: Vec3,
    q: Quaternion<f64>,
    w: Vec3,
    f: [f64; 4],
}

impl Raw {
    fn plus(&self, d: &Deriv, h: f64) -> Raw {
        Raw {
            p: self.p + d.p * h,
            v: self.v + d.v * h,
            q: self.q + d.q * h,
            w: self.w + d.w * h,
            f: std::array::from_fn(|i| self.f[i] + d.f[i] * h),
        }
    }
}

/// What acts on a vehicle from outside its own motor model over one tick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Environment {
    /// True thrust / the controller's map (thrust-map scale × battery × ground effect).
    pub thrust_factor: f64,
    /// External acceleration, m/s² (disturbance, downwash).
    pub accel: Vec3,
}

impl Environment {
    pub fn nominal() -> Self {
        Self { thrust_factor: 1.0, accel: Vec3::zeros() }
    }

    pub fn with_accel(accel: Vec3) -> Self {
        Self { thrust_factor: 1.0, accel }
    }
}

/// The dynamics of one vehicle: its parameters, mixer, gravity and rotor drag.
#[derive(Debug, Clone)]
pub struct RigidBody {
    pub params: VehicleParams,
    pub mixer: Mixer,
    pub gravity: f64,
    inertia: Matrix3<f64>,
    inertia_inv: Matrix3<f64>,
    /// K_aero diagonal and thrust coefficient c_T, when rotor drag is on.
    drag: Option<(Vec3, f64)>,
}

impl RigidBody {
    /// A body without rotor drag.
    pub fn new(params: VehicleParams, gravity: f64) -> Self {
        Self::with_aero(params, gravity, &AeroParams::none())
    }

    pub fn with_aero(params: VehicleParams, gravity: f64, aero: &AeroParams) -> Self {
        let mixer = Mixer::new(&params);
        let j = params.inertia_tensor();
        let inertia = Matrix3::from_fn(|r, c| j[r][c]);
        let inertia_inv = inertia.try_inverse().expect("validated: positive definite");
        let drag = aero.rotor_drag.then(|| (Vec3::from(aero.drag_kg_per_rad), aero.thrust_coeff_n_s2));
        Self { params, mixer, gravity, inertia, inertia_inv, drag }
    }

    /// Rotor-drag force in the body frame for body velocity `v_body` and motor thrusts `f`.
    fn drag_force(&self, f: &[f64; 4], k: f64, v_body: &Vec3) -> Vec3 {
        match self.drag {
            Some((kd, ct)) => {
                let omega_sum: f64 = f.iter().map(|&fi| (k * fi).max(0.0) / ct).map(f64::sqrt).sum();
                kd.component_mul(v_body) * omega_sum
            }
            None => Vec3::zeros(),
        }
    }

    fn deriv(&self, s: &Raw, f_cmd: &[f64; 4], env: &Environment) -> Deriv {
        let m = &self.params;
        let qn = UnitQuaternion::from_quaternion(s.q);
        let (thrust, torque) = self.mixer.wrench(&s.f);
        let k = env.thrust_factor;
        let body_force = Vec3::new(0.0, 0.0, k * thrust) + self.drag_force(&s.f, k, &qn.inverse_transform_vector(&s.v));
        let acc = qn * body_force / m.mass_kg - Vec3::new(0.0, 0.0, self.gravity) + env.accel;
        let jw = self.inertia * s.w;
        let w_dot = self.inertia_inv * (torque * k - s.w.cross(&jw));
        let q_dot = s.q * Quaternion::from_parts(0.0, s.w) * 0.5;
        Deriv { p: s.v, v: acc, q: q_dot, w: w_dot, f: std::array::from_fn(|i| (f_cmd[i] - s.f[i]) / m.motor_tau_s) }
    }

    /// One RK4 step of length `h` with the motor commands `f_cmd` (already within the motor
    /// limits) and the environment `env` held.
    pub fn rk4(&self, s: &BodyState, f_cmd: &[f64; 4], env: &Environment, h: f64) -> BodyState {
        let x = Raw { p: s.p, v: s.v, q: *s.q.quaternion(), w: s.w, f: s.f };
        let d = env;
        let k1 = self.deriv(&x, f_cmd, d);
        let k2 = self.deriv(&x.plus(&k1, h / 2.0), f_cmd, d);
        let k3 = self.deriv(&x.plus(&k2, h / 2.0), f_cmd, d);
        let k4 = self.deriv(&x.plus(&k3, h), f_cmd, d);
        let sum = Deriv {
            p: k1.p + (k2.p + k3.p) * 2.0 + k4.p,
            v: k1.v + (k2.v + k3.v) * 2.0 + k4.v,
            q: k1.q + (k2.q + k3.q) * 2.0 + k4.q,
            w: k1.w + (k2.w + k3.w) * 2.0 + k4.w,
            f: std::array::from_fn(|i| k1.f[i] + 2.0 * (k2.f[i] + k3.f[i]) + k4.f[i]),
        };
        let y = x.plus(&sum, h / 6.0);
        BodyState { p: y.p, v: y.v, q: UnitQuaternion::from_quaternion(y.q), w: y.w, f: y.f }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hover_thrust_holds_the_vehicle_still() {
        let body = RigidBody::new(VehicleParams::default(), 9.81);
        let mut s = BodyState::hover(Vec3::new(0.0, 0.0, 1.0), Vec3::zeros(), &body.params, 9.81);
        let f = s.f;
        for _ in 0..5000 {
            s = body.rk4(&s, &f, &Environment::nominal(), 1e-3);
        }
        assert!((s.p - Vec3::new(0.0, 0.0, 1.0)).norm() < 1e-9, "{:?}", s.p);
        assert!(s.w.norm() < 1e-12 && s.v.norm() < 1e-9);
    }

    #[test]
    fn rk4_is_fourth_order_on_a_spinning_tilted_body() {
        // Error ratio between h and h/2 of ≈ 16 shows the integrator is RK4 on the full state.
        let body = RigidBody::new(VehicleParams::default(), 9.81);
        let mut s0 = BodyState::hover(Vec3::zeros(), Vec3::new(0.1, 0.0, 0.0), &body.params, 9.81);
        s0.w = Vec3::new(2.0, -1.0, 3.0);
        s0.q = UnitQuaternion::from_euler_angles(0.1, -0.2, 0.3);
        let cmd = [0.08, 0.06, 0.07, 0.065];
        let run = |h: f64, n: usize| {
            let mut s = s0.clone();
            for _ in 0..n {
                s = body.rk4(&s, &cmd, &Environment::nominal(), h);
            }
            s
        };
        let exact = run(1e-4, 2000);
        let e1 = (run(4e-3, 50).p - exact.p).norm();
        let e2 = (run(2e-3, 100).p - exact.p).norm();
        let ratio = e1 / e2;
        assert!(ratio > 12.0 && ratio < 20.0, "ratio {ratio} (e1 {e1}, e2 {e2})");
    }

    #[test]
    fn rotor_drag_opposes_motion_with_foersters_coefficient() {
        // level at hover thrust moving 0.4 m/s along x: deceleration K_aero Σω v / m with
        // ω = √(f/c_T) per rotor (Förster 2015: 9.1785e-7 kg/rad, c_T 1.28192e-8)
        let p = VehicleParams::default();
        let body = RigidBody::with_aero(p.clone(), 9.81, &AeroParams::default());
        let s = BodyState::hover(Vec3::zeros(), Vec3::new(0.4, 0.0, 0.0), &p, 9.81);
        let f = s.f;
        let h = 1e-4;
        let next = body.rk4(&s, &f, &Environment::nominal(), h);
        let decel = (next.v.x - s.v.x) / h;
        let omega = (p.hover_motor_n(9.81) / 1.28192e-8).sqrt();
        let expected = -9.1785e-7 * 4.0 * omega * 0.4 / p.mass_kg;
        assert!((decel / expected - 1.0).abs() < 1e-3, "{decel} vs {expected}");
        assert!((-0.14..-0.11).contains(&decel), "{decel}"); // ≈ 0.12 m/s² at 0.4 m/s
        assert_eq!(RigidBody::new(p, 9.81).rk4(&s, &f, &Environment::nominal(), h).v.x, 0.4);
    }

    #[test]
    fn products_of_inertia_couple_the_axes() {
        // a pure roll torque on Förster's full tensor also accelerates pitch and yaw
        let p = VehicleParams::default();
        let body = RigidBody::new(p.clone(), 9.81);
        let s = BodyState::hover(Vec3::zeros(), Vec3::zeros(), &p, 9.81);
        let mut f = s.f;
        f[2] += 0.001;
        f[3] += 0.001;
        let mut s1 = s.clone();
        s1.f = f;
        let n = body.rk4(&s1, &f, &Environment::nominal(), 1e-3);
        assert!(n.w.x > 0.0 && n.w.y.abs() > 1e-3 * n.w.x && n.w.z.abs() > 1e-3 * n.w.x, "{:?}", n.w);
        let diag = VehicleParams { inertia_products_kg_m2: [0.0; 3], ..p };
        let n = RigidBody::new(diag, 9.81).rk4(&s1, &f, &Environment::nominal(), 1e-3);
        assert!(n.w.y.abs() < 1e-12 && n.w.z.abs() < 1e-12);
    }
}
