//! Closed-loop tests of the whole plant: equilibrium, step responses against the documented
//! time constants, tracking, the double-integrator limit, seeded noise.

use super::analytic;
use super::swarm::QuadrotorPlant;
use planners::dynamics::exact_step;
use planners::scenario::plant::{LinkParams, MocapParams, QuadrotorConfig};
use planners::{UavState, Vec3};

const DT: f64 = 0.04;
const G: f64 = 9.81;

fn quiet(mut c: QuadrotorConfig) -> QuadrotorConfig {
    c.mocap = MocapParams { latency_s: 0.0, position_sigma_m: 0.0, velocity_sigma_m_s: 0.0 };
    c.link = LinkParams { delay_s: 0.0 };
    c
}

fn plant(c: &QuadrotorConfig, p: Vec3, seed: u64) -> QuadrotorPlant {
    QuadrotorPlant::new(c, &[UavState { p, v: Vec3::zeros() }], G, 0.0, DT, seed).unwrap()
}

/// Flies a constant acceleration command and returns (t, true p, true v, roll/pitch) every
/// control step for `steps` steps (`dt` per step).
fn fly_constant(c: &QuadrotorConfig, a: Vec3, steps: usize, dt: f64) -> Vec<(f64, UavState, (f64, f64))> {
    let mut q = plant(c, Vec3::new(0.0, 0.0, 1.0), 1);
    let mut out = Vec::new();
    for k in 0..steps {
        q.apply(&[a], &[], dt);
        let body = q.bodies().next().unwrap();
        let (r, p, _) = body.q.euler_angles();
        out.push(((k + 1) as f64 * dt, q.true_states()[0], (r, p)));
    }
    out
}

#[test]
fn hover_is_an_equilibrium() {
    let c = QuadrotorConfig::default();
    let run = fly_constant(&c, Vec3::zeros(), 250, DT);
    let (_, s, (r, p)) = run.last().unwrap();
    assert!((s.p - Vec3::new(0.0, 0.0, 1.0)).norm() < 1e-9, "{:?}", s.p);
    assert!(s.v.norm() < 1e-9 && r.abs() < 1e-12 && p.abs() < 1e-12);
}

/// The firmware cascade's pitch axis as [`analytic::Axis`] from the cited gains and constants
/// (not from the simulator's types: a wrong default there makes the comparison fail).
fn firmware_axis(axis: usize) -> analytic::Axis {
    // crazyflie-firmware 2025.02 platform_defaults_cf2.h; Förster 2015 tensor and κ
    let j = nalgebra::Matrix3::new(16.571710, 0.830806, 0.718277, 0.830806, 16.655602, 1.800197, 0.718277, 1.800197, 29.261652) * 1e-6;
    let inv = j.try_inverse().unwrap();
    let motor_max = 2.130295e-11 * 65535f64.powi(2) + 1.032633e-6 * 65535.0 + 5.484560e-4;
    let n_per_pwm = motor_max / 65535.0;
    let lever = 0.046 / std::f64::consts::SQRT_2;
    let kappa = 0.005964552;
    let (angle, rate, torque_per_unit) = match axis {
        // legacy mixing: ±u/2 PWM on four motors through the lever; ±u PWM through κ
        0 | 1 => ((6.0, 3.0, 0.0), (250.0, 500.0, 2.5), 2.0 * n_per_pwm * lever),
        _ => ((6.0, 1.0, 0.35), (120.0, 16.7, 0.0), 4.0 * n_per_pwm * kappa),
    };
    analytic::Axis {
        angle,
        rate,
        torque_per_unit,
        inv_inertia: inv[(axis, axis)],
        motor_tau_s: 0.03,
        loop_period_s: 1.0 / 500.0,
        gyro_lpf_hz: 80.0,
        estimator_period_s: 1.0 / 100.0,
    }
}

/// Flies the cascade and rigid body alone from level hover towards the attitude setpoint
/// (roll, pitch, yaw) at hover thrust; returns the Euler angles every physics tick.
fn attitude_step(c: &QuadrotorConfig, target: (f64, f64, f64), ticks: usize) -> Vec<(f64, f64, f64)> {
    use super::controller::Cascade;
    use super::reference::Setpoint;
    use super::rigid_body::{BodyState, Environment, RigidBody};
    let body = RigidBody::with_aero(c.vehicle.clone(), G, &c.aero);
    let mut cascade = Cascade::new(&c.gains, &c.firmware, body.mixer.clone(), &c.vehicle, c.physics_hz, G);
    let mut s = BodyState::hover(Vec3::zeros(), Vec3::zeros(), &c.vehicle, G);
    let sp = Setpoint { roll: target.0, pitch: target.1, yaw: target.2, thrust: 4.0 * c.vehicle.hover_motor_n(G) };
    (0..ticks)
        .map(|k| {
            let cmd = cascade.motor_commands(k as u64, &s, &sp);
            s = body.rk4(&s, &cmd, &Environment::nominal(), 1.0 / c.physics_hz);
            s.q.euler_angles()
        })
        .collect()
}

/// The first physics tick (in s, the end of the tick) at which `x` reaches `level`.
fn first(run: &[f64], level: f64, h: f64) -> f64 {
    run.iter().position(|&x| x >= level).map(|k| (k + 1) as f64 * h).unwrap()
}

const T63: f64 = 0.632_120_558_828_557_7;

/// The attitude step of the paper's largest lateral command, θ_c = atan(0.5/g) = 2.9°, on
/// the firmware cascade: 63 % and 90 % times against the closed-loop transfer function of
/// the firmware gains (`analytic`), ±2 ms. Measured: the transfer function gives
/// t63 = 0.1498 s and t90 = 0.2925 s, the simulation agrees to 1 ms.
#[test]
fn attitude_step_matches_the_firmware_closed_loop() {
    let c = QuadrotorConfig::default();
    let target = (0.5f64 / G).atan();
    let h = 1.0 / c.physics_hz;
    let run: Vec<f64> = attitude_step(&c, (0.0, target, 0.0), 1500).iter().map(|a| a.1 / target).collect();
    let axis = firmware_axis(1);
    let model = |s| axis.closed_loop(s);
    for level in [T63, 0.9] {
        let want = analytic::first_crossing(model, level, 1.5).unwrap();
        let got = first(&run, level, h);
        assert!((got - want).abs() < 2e-3, "{level}: simulated {got} s, transfer function {want} s");
    }
    let t63 = analytic::first_crossing(model, T63, 1.5).unwrap();
    assert!((0.145..0.155).contains(&t63), "{t63}");
    // the PI angle loop overshoots; the simulated peak matches the transfer function's
    let peak_sim = run.iter().cloned().fold(f64::MIN, f64::max);
    let peak_tf = (1..1500).map(|k| analytic::step(model, k as f64 * 1e-3)).fold(f64::MIN, f64::max);
    assert!((peak_sim - peak_tf).abs() < 0.01, "peak {peak_sim} vs {peak_tf}");
}

/// A yaw step of 10° against the yaw axis's transfer function (angle PID with D on the
/// measured yaw, rate PI, κ = 0.005964552 m): the early response is the rate loop's, so the
/// 10 % time and the peak yaw rate see κ. Measured: t10 = 0.075 s (transfer function
/// 0.0751 s), peak rate 4.31 rad/s per rad at 0.130 s (4.33 at 0.131 s), t63 = 0.213 s. With
/// κ = 0.0251 m (4.2× too large, km/kf of gym-pybullet-drones' cf2x.urdf) the transfer
/// function gives t10 = 0.045 s and a peak of 6.44 at 0.062 s: the test fails.
#[test]
fn yaw_step_matches_its_rate_loop_and_sees_kappa() {
    let c = QuadrotorConfig::default();
    let target = 10f64.to_radians();
    let h = 1.0 / c.physics_hz;
    let run: Vec<f64> = attitude_step(&c, (0.0, 0.0, target), 600).iter().map(|a| a.2 / target).collect();
    let peak = |rates: &mut dyn Iterator<Item = (f64, f64)>| rates.fold((0.0, 0.0), |acc, (t, r)| if r > acc.1 { (t, r) } else { acc });
    let sim_peak = peak(&mut run.windows(2).enumerate().map(|(k, w)| ((k + 1) as f64 * h, (w[1] - w[0]) / h)));
    let sim_t10 = first(&run, 0.1, h);
    let tf = |axis: analytic::Axis| {
        let t10 = analytic::first_crossing(|s| axis.closed_loop(s), 0.1, 1.0).unwrap();
        // the rate of the step response is the impulse response
        let p = peak(&mut (1..600).map(|k| (k as f64 * 1e-3, analytic::inverse_laplace(|s| axis.closed_loop(s), k as f64 * 1e-3, 32))));
        (t10, p)
    };
    let axis = firmware_axis(2);
    let (t10, (t_peak, rate_peak)) = tf(axis);
    assert!((sim_t10 / t10 - 1.0).abs() < 0.03, "t10: simulated {sim_t10} s, transfer function {t10} s");
    assert!((sim_peak.1 / rate_peak - 1.0).abs() < 0.03, "peak rate: simulated {sim_peak:?}, transfer function {rate_peak} at {t_peak}");
    assert!((sim_peak.0 - t_peak).abs() < 3e-3, "peak time: simulated {sim_peak:?}, transfer function {t_peak}");
    let wrong = analytic::Axis { torque_per_unit: axis.torque_per_unit * 0.02513 / 0.005964552, ..axis };
    let (w10, (_, w_peak)) = tf(wrong);
    assert!(sim_t10 / w10 > 1.3 && w_peak / sim_peak.1 > 1.3, "κ × 4.2: t10 {w10} s, peak {w_peak}");
}

/// A collective-thrust step (a_z = 0.1 m/s², the paper's bound) on a vehicle whose true
/// thrust is 2 % above the map, with rotor drag, no adaptation: the vertical velocity follows
/// the closed form of v̇ = k (g + a)(1 − e^{−t/τ}) + k g e^{−t/τ} − g − c v, c the drag rate
/// (Förster's K_aero,z Σω / m), within 0.5 %. A wrong scale, lag or drag fails it.
#[test]
fn thrust_step_follows_scale_lag_and_drag() {
    use planners::scenario::plant::{AdaptationParams, ThrustParams};
    let mut c = quiet(QuadrotorConfig::default());
    c.thrust = ThrustParams { scale: 1.02 };
    c.adaptation = AdaptationParams { enabled: false, ..Default::default() };
    c.aero.downwash = false;
    let a = 0.1;
    let run = fly_constant(&c, Vec3::new(0.0, 0.0, a), 50, DT);
    let (k, tau) = (1.02, c.vehicle.motor_tau_s);
    // drag rate at the (nearly constant) hover rotor speed: thrusts ≈ m(g + a)/4 per motor
    let omega = (k * c.vehicle.mass_kg * (G + a) / 4.0 / 1.28192e-8).sqrt();
    let drag = 10.311e-7 * 4.0 * omega / c.vehicle.mass_kg;
    // v(t) = ∫ e^{−c(t−s)} [k(g + a) − k a e^{−s/τ} − g] ds, the motors starting at hover
    let v = |t: f64| {
        let steady = (k * (G + a) - G) * (1.0 - (-drag * t).exp()) / drag;
        let lag = k * a * ((-t / tau).exp() - (-drag * t).exp()) / (drag - 1.0 / tau);
        steady - lag
    };
    for (t, s, _) in &run {
        assert!((s.v.z - v(*t)).abs() < 5e-3 * v(*t).abs().max(0.05), "t {t}: {} vs {}", s.v.z, v(*t));
    }
    // and the error is the scale's: 2 % of g + a ≈ 0.2 m/s² on top of the command
    let (t, s, _) = run.last().unwrap();
    assert!(s.v.z > 0.25 * t * (0.1 + 0.02 * G), "{}", s.v.z);
}

/// A stand-in planner: PD on the measured state towards a reference p_r(t), v_r(t),
/// acceleration clamped to the paper's box. Returns the tracking errors of the true states.
fn track(c: &QuadrotorConfig, reference: impl Fn(f64) -> (Vec3, Vec3), steps: usize, seed: u64) -> (Vec<f64>, Vec<UavState>) {
    let (p0, _) = reference(0.0);
    let mut q = plant(c, p0, seed);
    let (mut errors, mut states) = (Vec::new(), Vec::new());
    for k in 0..steps {
        let t = k as f64 * DT;
        let m = q.measured().remove(0);
        let a = pd(&m, &reference(t));
        q.apply(&[a], &[], DT);
        let s = q.true_states()[0];
        errors.push((s.p - reference(t + DT).0).norm());
        states.push(s);
    }
    (errors, states)
}

fn pd(m: &UavState, (pr, vr): &(Vec3, Vec3)) -> Vec3 {
    let a = (pr - m.p) * 2.0 + (vr - m.v) * 2.5;
    Vec3::new(a.x.clamp(-0.5, 0.5), a.y.clamp(-0.5, 0.5), a.z.clamp(-0.1, 0.1))
}

/// The straight line of the paper's flight: 0.3 m/s along y (below v_max = 0.4) at z = 1.
fn line(t: f64) -> (Vec3, Vec3) {
    let v = Vec3::new(0.1, 0.3, 0.0);
    (Vec3::new(0.0, -3.0, 1.0) + v * t, v)
}

#[test]
fn cascade_tracks_a_straight_line_with_bounded_error() {
    // Default plant: firmware gains, noise, latency, link delay, rotor drag. The vehicle starts
    // at rest on the line's start; after the 0.32 m/s ramp-up (≤ 3 s) the error stays below
    // 7 cm: rotor drag (0.31/s × 0.32 m/s ≈ 0.10 m/s²) against the stand-in's kp = 2/s² costs
    // ≈ 5 cm of steady lag. Without drag it stays below 3 cm.
    let late = |c: &QuadrotorConfig| {
        let (errors, _) = track(c, line, 500, 7);
        (errors[75..].iter().cloned().fold(0.0, f64::max), errors.iter().cloned().fold(0.0, f64::max))
    };
    let (worst_late, worst) = late(&QuadrotorConfig::default());
    assert!((0.04..0.07).contains(&worst_late), "late {worst_late}");
    assert!(worst < 0.25, "worst {worst}");
    let mut no_drag = QuadrotorConfig::default();
    no_drag.aero.rotor_drag = false;
    let (worst_late, _) = late(&no_drag);
    assert!(worst_late < 0.03, "late without drag {worst_late}");
}

/// With noise and delays off and the fast inner loop of [`QuadrotorConfig::ideal`], the
/// quadrotor flies what the exact double integrator flies under the same feedback law:
/// positions agree within 1 cm over 20 s of a 5 m curved flight (measured: 5.2 mm).
#[test]
fn ideal_quadrotor_reproduces_the_double_integrator() {
    let curve = |t: f64| {
        let w = 0.25;
        (Vec3::new((w * t).sin(), -3.0 + 0.25 * t, 1.0 + 0.1 * (w * t).sin()), Vec3::new(w * (w * t).cos(), 0.25, 0.1 * w * (w * t).cos()))
    };
    let steps = 500;
    let (_, quad) = track(&QuadrotorConfig::ideal(), curve, steps, 3);
    let mut s = UavState { p: curve(0.0).0, v: Vec3::zeros() };
    let mut worst: f64 = 0.0;
    for (k, q) in quad.iter().enumerate() {
        let a = pd(&s, &curve(k as f64 * DT));
        let (p, v) = exact_step(&s.p, &s.v, &a, DT);
        s = UavState { p, v };
        worst = worst.max((q.p - s.p).norm());
    }
    assert!(worst < 1e-2, "worst {worst}");
    // and the firmware plant does not (the test can fail): its attitude lag costs centimetres
    let (_, fw) = track(&quiet(QuadrotorConfig::default()), curve, steps, 3);
    let fw_worst = fw.iter().zip(&quad).map(|(a, b)| (a.p - b.p).norm()).fold(0.0, f64::max);
    assert!(fw_worst > 4.0 * worst, "firmware {fw_worst} vs ideal {worst}");
}

#[test]
fn seeded_noise_repeats_exactly_and_seeds_differ() {
    let c = QuadrotorConfig::default();
    let a = track(&c, line, 50, 11).1;
    let b = track(&c, line, 50, 11).1;
    let d = track(&c, line, 50, 12).1;
    assert_eq!(a, b);
    assert_ne!(a, d);
}

fn flight_scenario_text() -> (std::path::PathBuf, String) {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../experiments/scenarios/flight_3uav.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    (path, text)
}

#[test]
fn the_flight_scenario_loads_and_builds_a_quadrotor_plant() {
    let (path, text) = flight_scenario_text();
    let s = planners::Scenario::from_toml_str(&path, &text).unwrap();
    assert_eq!((s.safety.xi_pr, s.obstacles[0].radius), (0.2, 0.4));
    let planners::scenario::PlantSpec::Quadrotor(c) = &s.plant else { panic!("{:?}", s.plant) };
    let initial: Vec<UavState> = s.uavs.iter().map(|u| UavState { p: u.position, v: u.velocity }).collect();
    let q = QuadrotorPlant::new(c, &initial, s.vehicle.gravity_m_s2, s.vehicle.yaw_rad, s.horizon.control_period_s, 0);
    assert_eq!(q.unwrap().true_states(), &initial[..]);
    // a bad plant field is reported with the file and the field path
    let bad = text.replace("motor_tau_s = 0.03", "motor_tau_s = -0.03");
    let e = planners::Scenario::from_toml_str(&path, &bad).unwrap_err().to_string();
    assert!(e.contains("flight_3uav.toml") && e.contains("plant.vehicle.motor_tau_s"), "{e}");
    let bad = text.replace("delay_s = 0.010", "delay_s = 0.0105");
    let e = planners::Scenario::from_toml_str(&path, &bad).unwrap_err().to_string();
    assert!(e.contains("plant.link.delay_s"), "{e}");
    let bad = text.replace("[plant.link]", "[plant.radio]");
    let e = planners::Scenario::from_toml_str(&path, &bad).unwrap_err().to_string();
    assert!(e.contains("radio"), "{e}");
}

/// The default plant with every error source and aerodynamic effect off and no adaptation:
/// the reference against which each effect's sign and size is measured.
fn bare() -> QuadrotorConfig {
    use planners::scenario::plant::{AdaptationParams, AeroParams};
    let mut c = quiet(QuadrotorConfig::default());
    c.aero = AeroParams::none();
    c.adaptation = AdaptationParams { enabled: false, ..Default::default() };
    c
}

/// Holding a hover under a thrust map `scale` off: the vehicle accelerates by (scale − 1)·g.
#[test]
fn thrust_map_error_accelerates_by_its_share_of_g() {
    use planners::scenario::plant::ThrustParams;
    for scale in [0.97, 1.01] {
        let c = QuadrotorConfig { thrust: ThrustParams { scale }, ..bare() };
        let run = fly_constant(&c, Vec3::zeros(), 25, DT); // 1 s
        let (t, s, _) = run.last().unwrap();
        let want = 0.5 * (scale - 1.0) * G * t * t;
        assert!((s.p.z - 1.0 - want).abs() < 1e-3 * want.abs(), "scale {scale}: dz {} vs {want}", s.p.z - 1.0);
    }
}

/// Battery sag without the firmware's compensation: hovering 30 s, the vehicle sinks as
/// ∫∫ (k(t) − 1) g with k(t) = (V(t)/V₀)^1.35, V falling 1.17 mV/s — ≈ 20 m in 30 s, the
/// size of the effect. With the compensation (the default) nothing changes.
#[test]
fn battery_sag_sinks_the_vehicle_as_its_thrust_factor_says() {
    use planners::scenario::plant::BatteryParams;
    let battery = BatteryParams { sag: true, ..Default::default() };
    let c = QuadrotorConfig { battery: battery.clone(), ..bare() };
    let run = fly_constant(&c, Vec3::zeros(), 750, DT);
    let (t_end, s, _) = run.last().unwrap();
    // v(t) = ∫₀ᵗ (k(u) − 1) g du, z − 1 = ∫₀ᵗ v; trapezoids at 1 ms
    let (mut v, mut z, h) = (0.0, 0.0, 1e-3);
    let n = (t_end / h).round() as usize;
    for i in 0..n {
        let (a0, a1) = ((battery.thrust_factor(i as f64 * h) - 1.0) * G, (battery.thrust_factor((i + 1) as f64 * h) - 1.0) * G);
        let v1 = v + 0.5 * (a0 + a1) * h;
        z += 0.5 * (v + v1) * h;
        v = v1;
    }
    assert!(z < -10.0, "{z}");
    assert!((s.p.z - 1.0 - z).abs() < 2e-3 * z.abs(), "{} vs {z}", s.p.z - 1.0);
    let off = fly_constant(&bare(), Vec3::zeros(), 750, DT);
    assert!((off.last().unwrap().1.p.z - 1.0).abs() < 1e-9);
}

/// The hover-thrust adaptation: hovering on a thrust map 3 % low, a PD "planner" on the
/// measured state sags ≈ 12 cm without it (3 % of g against kp = 2/s²: 0.29/2.5… m) and
/// recovers to within 1 cm with it; the bias converges to the map's error, −0.03 g.
#[test]
fn hover_adaptation_cancels_a_thrust_map_error() {
    use planners::scenario::plant::{AdaptationParams, ThrustParams};
    let hold = |_t: f64| (Vec3::new(0.0, 0.0, 1.0), Vec3::zeros());
    let low = ThrustParams { scale: 0.97 };
    let without = QuadrotorConfig { thrust: low.clone(), ..bare() };
    let (e_off, _) = track(&without, hold, 750, 1);
    let with = QuadrotorConfig { thrust: low, adaptation: AdaptationParams::default(), ..bare() };
    let mut q = plant(&with, Vec3::new(0.0, 0.0, 1.0), 1);
    let mut errors = Vec::new();
    for _ in 0..750 {
        let m = q.measured().remove(0);
        q.apply(&[pd(&m, &hold(0.0))], &[], DT);
        errors.push((q.true_states()[0].p - hold(0.0).0).norm());
    }
    let late = |e: &[f64]| e[500..].iter().cloned().fold(0.0, f64::max);
    assert!(late(&e_off) > 0.05, "without adaptation {}", late(&e_off));
    assert!(late(&errors) < 0.01, "with adaptation {}", late(&errors));
    // thrust asked = m‖a + (g + b) e_z‖ on a 0.97 map: b → g (1/0.97 − 1) ≈ 0.30 m/s²
    let b = q.thrust_bias()[0];
    assert!((b - G * (1.0 / 0.97 - 1.0)).abs() < 0.03, "bias {b}");
}

/// Downwash: a vehicle 0.3 m straight below another hovering one is pushed down by the
/// jet's ½ρC_D A u² (≈ 0.1 N, 3.7 m/s²); the upper one feels nothing.
#[test]
fn downwash_pushes_only_the_vehicle_below() {
    use planners::scenario::plant::AeroParams;
    let aero = AeroParams { downwash: true, ..AeroParams::none() };
    let c = QuadrotorConfig { aero: aero.clone(), ..bare() };
    let starts = [UavState { p: Vec3::new(0.0, 0.0, 1.3), v: Vec3::zeros() }, UavState { p: Vec3::new(0.0, 0.0, 1.0), v: Vec3::zeros() }];
    let mut q = QuadrotorPlant::new(&c, &starts, G, 0.0, DT, 1).unwrap();
    let h = 1e-3;
    let acc = q.apply(&[Vec3::zeros(), Vec3::zeros()], &[], h);
    let want = -aero.downwash_force(c.vehicle.mass_kg * G, 0.3, 0.0) / c.vehicle.mass_kg;
    assert!((acc[1].z / want - 1.0).abs() < 1e-3, "{} vs {want}", acc[1].z);
    assert!((-4.5..-3.0).contains(&want), "{want}");
    assert!(acc[0].norm() < 1e-9, "{:?}", acc[0]);
    // 0.15 m to the side of the jet's axis it is weaker
    let side = aero.downwash_force(c.vehicle.mass_kg * G, 0.3, 0.15) / c.vehicle.mass_kg;
    assert!(side < 0.2 * want.abs(), "{side}");
}
