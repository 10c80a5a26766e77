//! The swarm of quadrotors the closed loop flies: per UAV a rigid body, its on-board cascade
//! and the radio queue of setpoints; one motion-capture system for all.
//!
//! Per control step the runner (1) reads [`QuadrotorPlant::measured`], (2) plans, (3) calls
//! [`QuadrotorPlant::apply`] with every UAV's saturated acceleration. `apply` turns each
//! acceleration into the setpoint of eq. (2)–(3), sends it over the link (it reaches the
//! vehicle `link.delay_s` later; until then the previous setpoint is flown) and integrates
//! `Δ·physics_hz` RK4 ticks, running the cascade at its firmware rates inside. Before that,
//! the ground station's hover-thrust adaptation (`[plant.adaptation]`) updates each UAV's
//! thrust bias from what the planner's model promised and what motion capture then measured.
//! Every tick, each vehicle's true thrust is the controller's times the thrust-map scale,
//! the battery factor and the ground effect, and it feels the downwash of every vehicle above
//! it (`planners::scenario::plant::effects`; the jets are taken vertical).

use super::controller::Cascade;
use super::reference::Setpoint;
use super::rigid_body::{BodyState, Environment, RigidBody};
use super::sensing::Mocap;
use nalgebra::UnitQuaternion;
use planners::scenario::plant::QuadrotorConfig;
use planners::FieldError;
use planners::{UavState, Vec3};
use std::collections::VecDeque;

struct Vehicle {
    state: BodyState,
    cascade: Cascade,
    /// Setpoints in flight on the radio: (arrival tick, setpoint).
    radio: VecDeque<(u64, Setpoint)>,
    active: Setpoint,
    /// The adaptation's thrust bias, m/s².
    bias: f64,
}

/// What the ground station remembers of the last control step: the measured state and the
/// acceleration it then sent, per UAV.
#[derive(Debug, Clone)]
struct LastStep {
    measured: Vec<UavState>,
    /// The accelerations sent and the step length they were held for.
    sent: Option<(Vec<Vec3>, f64)>,
}

pub struct QuadrotorPlant {
    config: QuadrotorConfig,
    body: RigidBody,
    yaw: f64,
    vehicles: Vec<Vehicle>,
    /// The true translational states, kept in step with `vehicles` for the metrics.
    truth: Vec<UavState>,
    mocap: Mocap,
    link_ticks: u64,
    tick: u64,
    last: Option<LastStep>,
}

impl QuadrotorPlant {
    /// Every UAV starts level (heading `yaw`, the scenario's ψ) with motors at hover thrust,
    /// at its scenario state. `control_period_s` is Δ (checked against the physics rate).
    pub fn new(
        config: &QuadrotorConfig,
        initial: &[UavState],
        gravity: f64,
        yaw: f64,
        control_period_s: f64,
        seed: u64,
    ) -> Result<Self, FieldError> {
        config.validate("plant", control_period_s, gravity)?;
        let body = RigidBody::with_aero(config.vehicle.clone(), gravity, &config.aero);
        let hover = Setpoint { roll: 0.0, pitch: 0.0, yaw, thrust: 4.0 * config.vehicle.hover_motor_n(gravity) };
        let vehicles = initial
            .iter()
            .map(|s| {
                let mut state = BodyState::hover(s.p, s.v, &config.vehicle, gravity);
                state.q = UnitQuaternion::from_euler_angles(0.0, 0.0, yaw);
                Vehicle {
                    state,
                    cascade: Cascade::new(&config.gains, &config.firmware, body.mixer.clone(), &config.vehicle, config.physics_hz, gravity),
                    radio: VecDeque::new(),
                    active: hover,
                    bias: 0.0,
                }
            })
            .collect();
        let latency = config.ticks(config.mocap.latency_s).expect("validated") as usize;
        let link_ticks = config.ticks(config.link.delay_s).expect("validated");
        Ok(Self {
            body,
            yaw,
            vehicles,
            truth: initial.to_vec(),
            mocap: Mocap::new(&config.mocap, latency, initial, seed),
            link_ticks,
            tick: 0,
            last: None,
            config: config.clone(),
        })
    }

    /// The states the planners see (motion capture: late and noisy).
    pub fn measured(&mut self) -> Vec<UavState> {
        let m = self.mocap.measure();
        self.adapt(&m);
        self.last = Some(LastStep { measured: m.clone(), sent: None });
        m
    }

    /// The hover-thrust adaptation: each UAV's bias grows by gain × (the vertical velocity
    /// the planner's model promised for now − the one measured now).
    fn adapt(&mut self, now: &[UavState]) {
        let a = &self.config.adaptation;
        if !a.enabled {
            return;
        }
        let Some(LastStep { measured, sent: Some((sent, dt)) }) = &self.last else { return };
        for ((v, (m0, a0)), m1) in self.vehicles.iter_mut().zip(measured.iter().zip(sent)).zip(now) {
            let promised = m0.v.z + a0.z * dt;
            v.bias = (v.bias + a.gain_per_s * (promised - m1.v.z)).clamp(-a.limit_m_s2, a.limit_m_s2);
        }
    }

    /// Each UAV's hover-thrust bias, m/s².
    pub fn thrust_bias(&self) -> Vec<f64> {
        self.vehicles.iter().map(|v| v.bias).collect()
    }

    /// The true translational states, for the metrics.
    pub fn true_states(&self) -> &[UavState] {
        &self.truth
    }

    /// The full states (attitude, rates, motor thrusts) of every vehicle.
    pub fn bodies(&self) -> impl Iterator<Item = &BodyState> {
        self.vehicles.iter().map(|v| &v.state)
    }

    /// Sends every UAV's acceleration `inputs[i]` and flies `dt` (a whole number of physics
    /// ticks: Δ is checked at construction) under the external accelerations `disturbance`
    /// (none if shorter). Returns each UAV's mean acceleration over the step, Δv/dt.
    pub fn apply(&mut self, inputs: &[Vec3], disturbance: &[Vec3], dt: f64) -> Vec<Vec3> {
        let c = &self.config;
        let max_thrust = self.body.mixer.max_thrust();
        for (v, a) in self.vehicles.iter_mut().zip(inputs) {
            let asked = a + Vec3::new(0.0, 0.0, v.bias);
            let sp = Setpoint::from_acceleration(&asked, c.vehicle.mass_kg, self.yaw, self.body.gravity, max_thrust);
            v.radio.push_back((self.tick + self.link_ticks, sp));
        }
        if let Some(last) = &mut self.last {
            last.sent = Some((inputs.to_vec(), dt));
        }
        let ticks = (dt * c.physics_hz).round() as u64;
        let h = 1.0 / c.physics_hz;
        for _ in 0..ticks {
            let t = self.tick as f64 * h;
            let envs = self.environments(t, disturbance);
            for (i, v) in self.vehicles.iter_mut().enumerate() {
                while v.radio.front().is_some_and(|(arrival, _)| *arrival <= self.tick) {
                    v.active = v.radio.pop_front().expect("checked").1;
                }
                let cmd = v.cascade.motor_commands(self.tick, &v.state, &v.active);
                v.state = self.body.rk4(&v.state, &cmd, &envs[i], h);
                self.mocap.record(i, UavState { p: v.state.p, v: v.state.v });
            }
            self.tick += 1;
        }
        let before = std::mem::replace(&mut self.truth, self.vehicles.iter().map(|v| UavState { p: v.state.p, v: v.state.v }).collect());
        before.iter().zip(&self.truth).map(|(a, b)| (b.v - a.v) / dt).collect()
    }

    /// Every vehicle's environment at time `t` of the flight, from the states at its start:
    /// thrust factor (map scale × battery × ground effect) and external acceleration
    /// (disturbance + the downwash of every vehicle above).
    fn environments(&self, t: f64, disturbance: &[Vec3]) -> Vec<Environment> {
        let c = &self.config;
        let factor = |s: &BodyState| c.thrust.scale * c.battery.thrust_factor(t) * c.aero.ground_factor(s.p.z);
        let thrusts: Vec<f64> = self.vehicles.iter().map(|v| factor(&v.state) * v.state.f.iter().sum::<f64>()).collect();
        self.vehicles
            .iter()
            .enumerate()
            .map(|(i, v)| {
                let mut accel = disturbance.get(i).copied().unwrap_or_else(Vec3::zeros);
                if c.aero.downwash {
                    for (j, above) in self.vehicles.iter().enumerate().filter(|(j, _)| *j != i) {
                        let d = above.state.p - v.state.p;
                        let force = c.aero.downwash_force(thrusts[j], d.z, d.xy().norm());
                        accel.z -= force / c.vehicle.mass_kg;
                    }
                }
                Environment { thrust_factor: factor(&v.state), accel }
            })
            .collect()
    }
}
