//! What the trajectory figures (x-y map and 3-D view) share: the flown paths, the obstacles as
//! drawn, the extent of the scene and the legend rows for markers and obstacles.

use super::data::{path, uav_label};
use super::legend::{Entry, Swatch};
use super::run_series::run_label;
use super::style::{self, SeriesStyle};
use planners::scenario::{Motion, Scenario};
use planners::Vec3;
use sim::records::RunRecord;

/// One flown path with its style and legend label.
pub struct Flown {
    pub label: String,
    pub style: SeriesStyle,
    pub points: Vec<Vec3>,
}

/// Every UAV's path of every run (at most [`super::budget::MAX_UAV_SERIES`] UAVs per run,
/// each path decimated): one colour per UAV for one run, one colour per run and one dash per
/// UAV for several.
pub fn flown(runs: &[RunRecord]) -> Vec<Flown> {
    let n = runs.len();
    runs.iter()
        .enumerate()
        .flat_map(|(k, run)| {
            super::budget::shown_uavs(run.n_uavs).into_iter().map(move |i| Flown {
                label: run_label(run, n, &uav_label(i)),
                style: SeriesStyle::of(k, n, i),
                points: super::budget::decimate_path(path(run, i)),
            })
        })
        .collect()
}

/// Colour of UAV `i`'s start and target markers: its line colour for one run, black when
/// several runs share the markers.
pub fn marker_colour(i: usize, n_runs: usize) -> plotters::style::RGBColor {
    if n_runs <= 1 {
        style::colour(i)
    } else {
        style::REFERENCE
    }
}

/// An obstacle as drawn: its axis at t = 0, its safety radius, and for a moving one the far
/// end of its travel.
pub struct Drawn {
    pub center: [f64; 2],
    pub radius: f64,
    pub travel_to: Option<[f64; 2]>,
}

pub fn obstacles(scenario: &Scenario) -> Vec<Drawn> {
    scenario
        .obstacles
        .iter()
        .map(|o| Drawn {
            center: o.center,
            radius: o.radius,
            travel_to: o.motion.as_ref().map(|m| match m {
                Motion::BackAndForth { to, .. } => *to,
            }),
        })
        .collect()
}

/// Horizontal extent ((x0, x1), (y0, y1)) holding every path, start, target and obstacle disc
/// (over its whole travel), widened by 5 %.
pub fn extent_xy(flown: &[Flown], scenario: &Scenario) -> ((f64, f64), (f64, f64)) {
    let mut pts: Vec<(f64, f64)> = flown.iter().flat_map(|f| f.points.iter().map(|p| (p.x, p.y))).collect();
    for u in &scenario.uavs {
        pts.push((u.position.x, u.position.y));
        pts.push((u.target_position.x, u.target_position.y));
    }
    for o in obstacles(scenario) {
        for c in std::iter::once(o.center).chain(o.travel_to) {
            pts.push((c[0] - o.radius, c[1] - o.radius));
            pts.push((c[0] + o.radius, c[1] + o.radius));
        }
    }
    let range = |f: fn(&(f64, f64)) -> f64| {
        let r = super::data::finite_range(pts.iter().map(f));
        super::panel::padded(r, super::panel::Scale::Linear, 0.05)
    };
    (range(|p| p.0), range(|p| p.1))
}

/// Legend rows: one per path, then start, target and the obstacle kinds present.
pub fn legend(flown: &[Flown], scenario: &Scenario) -> Vec<Entry> {
    let mut e: Vec<Entry> = flown.iter().map(|f| Entry::new(f.label.clone(), Swatch::Line(f.style))).collect();
    e.push(Entry::new("start", Swatch::Circle(style::REFERENCE)));
    e.push(Entry::new("target", Swatch::Cross(style::REFERENCE)));
    let obs = obstacles(scenario);
    let radii: Vec<f64> = obs.iter().filter(|o| o.travel_to.is_none()).map(|o| o.radius).collect();
    if let Some(r) = radii.first() {
        let label = if radii.iter().all(|x| (x - r).abs() < 1e-9) {
            format!("obstacle, r = {} m", super::data::num(*r))
        } else {
            "obstacle (safety radius)".into()
        };
        e.push(Entry::new(label, Swatch::Patch(style::OBSTACLE, style::OBSTACLE_ALPHA)));
    }
    if obs.iter().any(|o| o.travel_to.is_some()) {
        e.push(Entry::new("moving obstacle at t = 0", Swatch::Patch(style::MOVING, style::OBSTACLE_ALPHA)));
        e.push(Entry::new("its travel", Swatch::Line(SeriesStyle { colour: style::MOVING, dash: style::Dash::Dotted })));
    }
    e
}
