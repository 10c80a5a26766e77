//! Figure tests on a short real run (1 s of DNMPC on the paper scenario, flown once per process).

use super::*;
use planners::scenario::{Motion, ObstacleSpec};
use planners::Scenario;
use sim::records::RunRecord;
use sim::runner::{run, Quiet, RunOptions};
use std::path::Path;
use std::sync::OnceLock;

const SCENARIO: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../experiments/scenarios/paper_3uav.toml");

fn scenario(cap_s: f64) -> Scenario {
    let mut s = Scenario::load(Path::new(SCENARIO)).expect("paper scenario loads");
    s.termination.time_cap_s = cap_s;
    s
}

fn dnmpc_run(s: &Scenario, label: &str) -> RunRecord {
    let mut params = toml::Table::new();
    params.insert("update".into(), toml::Value::String("jacobi".into()));
    let mut planner = sim::registry::planner("dnmpc", s, &params).expect("dnmpc builds");
    run(s, planner.as_mut(), label, &RunOptions::default(), &mut Quiet).expect("run succeeds")
}

/// The paper scenario capped at 1 s, and its run.
fn short_run() -> &'static (Scenario, RunRecord) {
    static RUN: OnceLock<(Scenario, RunRecord)> = OnceLock::new();
    RUN.get_or_init(|| {
        let s = scenario(1.0);
        let r = dnmpc_run(&s, "dnmpc");
        (s, r)
    })
}

fn svg(path: &Path) -> String {
    std::fs::read_to_string(path.with_extension("svg")).expect("svg written")
}

/// Number of `<text>` elements whose content is exactly `label`.
fn texts(svg: &str, label: &str) -> usize {
    svg.matches(&format!(">\n{}\n</text>", xml(label))).count()
}

fn xml(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

fn assert_texts(svg: &str, labels: &[&str]) {
    for l in labels {
        assert!(texts(svg, l) > 0, "SVG lacks the text {l:?}");
    }
}

/// (width, height) from a PNG's IHDR chunk, after checking the signature.
fn png_size(path: &Path) -> (u32, u32) {
    let b = std::fs::read(path).expect("png written");
    assert_eq!(&b[..8], b"\x89PNG\r\n\x1a\n", "{} is not a PNG", path.display());
    assert_eq!(&b[12..16], b"IHDR");
    let be = |k: usize| u32::from_be_bytes([b[k], b[k + 1], b[k + 2], b[k + 3]]);
    (be(16), be(20))
}

/// (width, height) of an SVG's root element.
fn svg_size(svg: &str) -> (u32, u32) {
    let attr = |name: &str| -> u32 {
        let head = &svg[..svg.find('>').unwrap_or(svg.len())];
        let k = head.find(&format!(" {name}=\"")).unwrap_or_else(|| panic!("svg root has no {name}")) + name.len() + 3;
        head[k..].split('"').next().and_then(|v| v.parse().ok()).expect("numeric size")
    };
    (attr("width"), attr("height"))
}

#[test]
fn run_figures_are_written_as_matching_png_and_svg() {
    let (s, r) = short_run();
    let dir = tempfile::tempdir().unwrap();
    let files = write_run_figures(dir.path(), s, std::slice::from_ref(r)).unwrap();
    let stems = ["trajectories_3d", "states", "distances", "cost_formation", "attitude", "trajectories_xy"];
    assert_eq!(files.len(), 2 * stems.len(), "{files:?}");
    for stem in stems {
        let png = dir.path().join(format!("{stem}.png"));
        assert!(files.contains(&png), "{stem}.png not reported");
        let (w, h) = png_size(&png);
        assert_eq!((w, h), svg_size(&svg(&png)), "{stem}: PNG and SVG sizes differ");
        assert!(w >= 800 && h >= 600, "{stem}: {w}x{h} too small to read");
    }
    // No temporary files left behind.
    let names: Vec<String> =
        std::fs::read_dir(dir.path()).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    assert!(names.iter().all(|n| !n.starts_with('.')), "{names:?}");
}

#[test]
fn several_runs_get_prefixed_files_and_one_shared_map() {
    let (s, r) = short_run();
    let mut other = r.clone();
    other.planner = "dnmpc gs".into();
    let dir = tempfile::tempdir().unwrap();
    let files = write_run_figures(dir.path(), s, &[r.clone(), other]).unwrap();
    assert_eq!(files.len(), 2 * (5 + 5 + 1));
    assert!(dir.path().join("dnmpc_states.svg").exists() && dir.path().join("dnmpc_gs_states.svg").exists());
    let map = svg(&dir.path().join("trajectories_xy"));
    assert_texts(&map, &["dnmpc · UAV 1", "dnmpc gs · UAV 3"]);
}

#[test]
fn requested_pixel_size_is_the_png_size() {
    let dir = tempfile::tempdir().unwrap();
    let stem = dir.path().join("sweep");
    let p = SeriesPanel {
        y_label: "average trajectory cost (dimensionless)".into(),
        series: vec![NamedSeries { name: "DNMPC".into(), points: vec![(1.0, 1.6), (2.0, 1.5)] }],
    };
    xy_series(&stem, "", "M (segments)", &[p.clone(), p], false).unwrap();
    // Two panels side by side, 900 px each, 700 px plus the title strip.
    assert_eq!(png_size(&stem.with_extension("png")), (1800, 700 + 2 * style::size::TITLE));
}

#[test]
fn states_have_units_one_entry_per_uav_per_panel_and_the_bounds() {
    let (s, r) = short_run();
    let dir = tempfile::tempdir().unwrap();
    let stem = dir.path().join("states");
    states_per_axis(&stem, "states", r, &s.bounds).unwrap();
    let t = svg(&stem);
    assert_texts(&t, &["time (s)", "v_x (m/s)", "v_y (m/s)", "v_z (m/s)", "a_x (m/s²)", "a_y (m/s²)", "a_z (m/s²)"]);
    for i in 1..=3 {
        assert_eq!(texts(&t, &format!("UAV {i}")), 6, "one legend entry for UAV {i} in each of the 6 panels");
    }
    assert_eq!(texts(&t, "bounds ±0.4 m/s"), 3);
    assert_eq!(texts(&t, "bounds ±0.5 m/s²"), 2);
    assert_eq!(texts(&t, "bounds ±0.1 m/s²"), 1);
}

#[test]
fn distances_show_pairs_and_thresholds() {
    let (s, r) = short_run();
    let dir = tempfile::tempdir().unwrap();
    let stem = dir.path().join("distances");
    distances(&stem, "", r, &s.obstacles, s.safety.xi_pr).unwrap();
    let t = svg(&stem);
    assert_texts(&t, &["time (s)", "distance to axis (m)", "inter-UAV distance (m)", "UAV 1", "UAV 2", "UAV 3"]);
    assert_texts(&t, &["UAV 1–2", "UAV 1–3", "UAV 2–3", "safety radius = 0.5 m", "ξ_pr = 0.35 m"]);
    assert!(!t.contains("moving obstacle"), "no moving obstacle in this scenario");
}

#[test]
fn a_moving_obstacle_gets_its_own_distance_panel() {
    let mut s = scenario(0.2);
    s.obstacles.push(ObstacleSpec {
        center: [-1.5, 0.65],
        radius: 0.15,
        motion: Some(Motion::BackAndForth { to: [1.5, 0.65], speed_m_s: 0.5 }),
    });
    let r = dnmpc_run(&s, "dnmpc");
    let dir = tempfile::tempdir().unwrap();
    let stem = dir.path().join("distances");
    distances(&stem, "", &r, &s.obstacles, s.safety.xi_pr).unwrap();
    let t = svg(&stem);
    assert_texts(&t, &["distance to moving obstacle 7", "safety radius = 0.15 m", "distance to the nearest static obstacle"]);
    trajectories_xy(&dir.path().join("map"), "", std::slice::from_ref(&r), &s).unwrap();
    assert_texts(&svg(&dir.path().join("map")), &["moving obstacle at t = 0", "its travel"]);
}

#[test]
fn cost_and_formation_of_several_runs_name_each_run() {
    let (s, r) = short_run();
    let mut sin = r.clone();
    sin.planner = "sinusoidal".into();
    let mut und = r.clone();
    und.planner = "undisturbed".into();
    let dir = tempfile::tempdir().unwrap();
    let stem = dir.path().join("cost");
    cost_and_formation(&stem, "", &[und, sin], &s.formation_offsets()).unwrap();
    let t = svg(&stem);
    assert_texts(&t, &["time (s)", "J_i(t) (dimensionless)", "‖p_i − p_j − θ_ij‖ (m)"]);
    for run in ["undisturbed", "sinusoidal"] {
        for i in 1..=3 {
            assert_eq!(texts(&t, &format!("{run} · UAV {i}")), 1);
        }
        assert_eq!(texts(&t, &format!("{run} · UAV 1–2")), 1);
    }
}

#[test]
fn attitude_is_in_degrees() {
    let (_, r) = short_run();
    let dir = tempfile::tempdir().unwrap();
    let stem = dir.path().join("att");
    attitude(&stem, "", r).unwrap();
    let t = svg(&stem);
    assert_texts(&t, &["time (s)", "φ_c (deg)", "θ_c (deg)"]);
    assert_eq!(texts(&t, "UAV 1"), 2);
}

#[test]
fn trajectories_3d_draws_axes_markers_and_cylinders() {
    let (s, r) = short_run();
    let dir = tempfile::tempdir().unwrap();
    let stem = dir.path().join("t3d");
    trajectories_3d(&stem, "", r, s).unwrap();
    let t = svg(&stem);
    assert_texts(&t, &["x (m)", "y (m)", "z (m)", "UAV 1", "UAV 2", "UAV 3", "start", "target", "obstacle, r = 0.5 m"]);
    // 3 rings + 8 rods per cylinder, 6 cylinders, plus 3 paths.
    assert!(t.matches("<polyline").count() >= 6 * 11 + 3, "too few lines for the cylinders");
}

/// (value, pixel) of the numeric tick labels whose element has `attr` equal on all of them:
/// the x axis labels share their `y`, the y axis labels their `x`.
fn ticks(svg: &str, anchor: &str) -> Vec<(f64, f64, f64)> {
    svg.split("<text")
        .skip(1)
        .filter_map(|el| {
            let (head, rest) = el.split_once('>')?;
            let value: f64 = rest.split("</text>").next()?.trim().parse().ok()?;
            if !head.contains(&format!("text-anchor=\"{anchor}\"")) {
                return None;
            }
            let num = |a: &str| -> Option<f64> { head.split(&format!(" {a}=\"")).nth(1)?.split('"').next()?.parse().ok() };
            Some((value, num("x")?, num("y")?))
        })
        .collect()
}

/// Pixels per unit from the first and last of a set of (value, pixel) ticks.
fn scale(t: &[(f64, f64)]) -> f64 {
    let (a, b) = (t.first().unwrap(), t.last().unwrap());
    ((b.1 - a.1) / (b.0 - a.0)).abs()
}

#[test]
fn xy_map_draws_obstacles_to_scale() {
    let (s, r) = short_run();
    let dir = tempfile::tempdir().unwrap();
    let stem = dir.path().join("map");
    trajectories_xy(&stem, "", std::slice::from_ref(r), s).unwrap();
    let t = svg(&stem);
    assert_texts(&t, &["x (m)", "y (m)", "UAV 1", "UAV 2", "UAV 3", "start", "target", "obstacle, r = 0.5 m"]);
    // x ticks are centred under the axis; y ticks are right-aligned to its left.
    let xt: Vec<(f64, f64)> = ticks(&t, "middle").into_iter().map(|(v, x, _)| (v, x)).collect();
    let yt: Vec<(f64, f64)> = ticks(&t, "end").into_iter().map(|(v, _, y)| (v, y)).collect();
    assert!(xt.len() >= 3 && yt.len() >= 3, "ticks: {xt:?} {yt:?}");
    let (sx, sy) = (scale(&xt), scale(&yt));
    assert!((sx - sy).abs() / sx < 0.01, "axes not equally scaled: {sx} vs {sy} px/m");
    // The filled obstacle discs: one per obstacle, radius = 0.5 m at that scale.
    let fill = format!("fill=\"#{:02X}{:02X}{:02X}\"", style::OBSTACLE.0, style::OBSTACLE.1, style::OBSTACLE.2);
    let radii: Vec<f64> = t
        .split("<circle")
        .skip(1)
        .filter(|c| c.contains(&fill) && c.contains("stroke=\"none\""))
        .filter_map(|c| c.split(" r=\"").nth(1)?.split('"').next()?.parse().ok())
        // Larger than the legend's obstacle swatch.
        .filter(|r: &f64| *r > 2.0 * (style::size::MARKER + 3) as f64)
        .collect();
    assert_eq!(radii.len(), s.obstacles.len(), "{radii:?}");
    for r in radii {
        assert!((r - 0.5 * sx).abs() <= 2.0, "disc radius {r} px, expected {} px", 0.5 * sx);
    }
}

#[test]
fn equal_aspect_gives_both_axes_the_same_scale_and_keeps_the_data() {
    let (x, y) = trajectories_xy::equal_aspect((-1.0, 2.0), (-3.0, 3.0), (600, 900));
    let (sx, sy) = (600.0 / (x.1 - x.0), 900.0 / (y.1 - y.0));
    assert!((sx - sy).abs() < 1e-9);
    assert!(x.0 <= -1.0 && x.1 >= 2.0 && y.0 <= -3.0 && y.1 >= 3.0);
    assert!((y.1 - y.0 - 6.0).abs() < 1e-9, "the limiting axis keeps its range");
}

#[test]
fn log_log_series_skips_non_positive_values_and_labels_decades() {
    let dir = tempfile::tempdir().unwrap();
    let stem = dir.path().join("scaling");
    let pts = vec![(0.0, 0.0), (2.0, 0.004), (5.0, 0.02), (20.0, 0.3), (100.0, 7.0)];
    let p = SeriesPanel { y_label: "step time (s)".into(), series: vec![NamedSeries { name: "DNMPC".into(), points: pts }] };
    xy_series(&stem, "scaling", "n (UAVs)", &[p], true).unwrap();
    let t = svg(&stem);
    assert_texts(&t, &["n (UAVs)", "step time (s)", "DNMPC", "10", "1"]);
    // One dot per positive sample.
    assert_eq!(t.matches("<circle").count(), 4);
}

#[test]
fn log_axes_label_at_least_three_ticks() {
    let (labelled, grid) = panel::log_ticks(2.7, 55.0);
    assert_eq!(labelled, vec![5.0, 10.0, 20.0, 50.0]);
    assert_eq!(grid.len(), 7 + 5);
    let (labelled, _) = panel::log_ticks(3.0, 9.0);
    assert_eq!(labelled, vec![3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0]);
}

#[test]
fn tick_labels_drop_trailing_zeros() {
    use panel::{tick_label, Scale::*};
    assert_eq!(tick_label(0.5, 3.0, Linear), "0.5");
    assert_eq!(tick_label(-1.0, 3.0, Linear), "-1");
    assert_eq!(tick_label(0.25, 0.5, Linear), "0.25");
    assert_eq!(tick_label(1e-17, 1.0, Linear), "0");
    assert_eq!(tick_label(0.004, 7.0, Log), "0.004");
    assert_eq!(tick_label(20.0, 100.0, Log), "20");
    assert_eq!(tick_label(1e-4, 1.0, Log), "1e-4");
    // Sub-milli ticks 2e-5 apart stay distinct.
    assert_eq!(tick_label(1.2e-4, 1.05e-4, Linear), "1.2e-4");
    assert_eq!(tick_label(1e-4, 1.05e-4, Linear), "1e-4");
    assert_eq!(tick_label(2e-5, 1.05e-4, Linear), "2e-5");
}

#[test]
fn plotting_errors_become_run_errors() {
    let e: crate::error::Error = plotters::drawing::DrawingAreaErrorKind::<std::io::Error>::LayoutError.into();
    assert!(matches!(e, crate::error::Error::Run(ref m) if m.contains("drawing a figure")), "{e:?}");
    assert!(style::register_font().is_ok() && style::register_font().is_ok(), "registration is idempotent");
}

#[test]
fn path_simplification_keeps_ends_and_visible_wiggles_only() {
    let px = |p: &(i32, i32)| *p;
    // A straight run of 100 points collapses to its ends.
    let line: Vec<(i32, i32)> = (0..100).map(|k| (k, 2 * k)).collect();
    assert_eq!(marks::simplify(line, px), vec![(0, 0), (99, 198)]);
    // A 3-px zig-zag survives point for point.
    let zig: Vec<(i32, i32)> = (0..10).map(|k| (4 * k, 3 * (k % 2))).collect();
    assert_eq!(marks::simplify(zig.clone(), px), zig);
    // 1-px rounding jitter while crawling to a target leaves no short segments.
    let crawl: Vec<(i32, i32)> = (0..40).map(|k| (k / 4, k % 2)).collect();
    let kept = marks::simplify(crawl, px);
    assert!(kept.windows(2).all(|w| (w[1].0 - w[0].0).abs().max((w[1].1 - w[0].1).abs()) >= 3), "{kept:?}");
}

#[test]
fn quartiles_are_numpy_s_linear_interpolation() {
    // numpy.percentile([1, 2, 3, 4], [25, 50, 75]) = [1.75, 2.5, 3.25] (NumPy's default "linear").
    let v = [1.0, 2.0, 3.0, 4.0];
    assert_eq!([box_plot::quantile(&v, 0.25), box_plot::quantile(&v, 0.5), box_plot::quantile(&v, 0.75)], [1.75, 2.5, 3.25]);
    assert!(box_plot::quantile(&[], 0.5).is_nan());
    assert_eq!(box_plot::quantile(&[7.0], 0.9), 7.0);
}

#[test]
fn box_stats_put_points_beyond_1_5_iqr_outside_the_whiskers_and_skip_missing_values() {
    let b = BoxStats::of(&[1.0, 2.0, 3.0, 4.0, 5.0, 100.0, f64::NAN]).expect("finite values");
    assert_eq!(b.n, 6, "the NaN is left out");
    assert_eq!((b.q1, b.median, b.q3), (2.25, 3.5, 4.75));
    assert_eq!(b.outliers, vec![100.0]);
    assert_eq!((b.whisker_lo, b.whisker_hi), (1.0, 5.0));
    assert!(BoxStats::of(&[f64::NAN, f64::INFINITY]).is_none());
    // Skewed: q3 = 2.225e-4 lies above every value inside the fences; the whisker stops at q3.
    let b = BoxStats::of(&[1e-5, 2e-5, 3e-5, 8e-4]).unwrap();
    assert_eq!(b.outliers, vec![8e-4]);
    assert_eq!(b.whisker_hi, b.q3);
}

#[test]
fn box_plots_name_each_group_with_its_n_and_draw_log_axes() {
    let d = tempfile::tempdir().unwrap();
    let stem = d.path().join("box");
    let groups = vec![
        BoxGroup { label: "dnmpc".into(), values: vec![1e-5, 2e-5, 3e-5, 8e-4] },
        BoxGroup { label: "luis_nlp".into(), values: vec![0.01, 0.02, f64::NAN] },
        BoxGroup { label: "none".into(), values: vec![] },
    ];
    let panels = [
        BoxPanel { y_label: "compute time per UAV (s)".into(), y_scale: panel::Scale::Log, groups: groups.clone() },
        BoxPanel { y_label: "cost".into(), y_scale: panel::Scale::Linear, groups },
    ];
    let files = box_plots(&stem, "over 4 layouts", "planner", &panels).unwrap();
    assert_eq!(files.len(), 2);
    let s = svg(&stem);
    assert_texts(
        &s,
        &["over 4 layouts", "planner", "compute time per UAV (s)", "cost", "dnmpc (n = 4)", "luis_nlp (n = 2)", "none (n = 0)"],
    );
    assert_eq!(png_size(&stem.with_extension("png")), svg_size(&s));
}

#[test]
fn rate_bars_show_the_count_and_the_interval() {
    let d = tempfile::tempdir().unwrap();
    let stem = d.path().join("rates");
    let bars = [
        RateBar { label: "dnmpc".into(), count: 47, trials: 48, lo: 0.89, hi: 0.996 },
        RateBar { label: "empty".into(), count: 0, trials: 0, lo: 0.0, hi: 1.0 },
    ];
    rate_bars(&stem, "success", "planner", "success rate (%)", &bars).unwrap();
    let s = svg(&stem);
    assert_texts(&s, &["success", "success rate (%)", "47 / 48", "dnmpc", "empty"]);
    assert_eq!(texts(&s, "0 / 0"), 0, "a planner without trials gets no bar");
}

#[test]
fn band_lines_draw_one_band_per_series_under_its_median_line() {
    let d = tempfile::tempdir().unwrap();
    let stem = d.path().join("bands");
    let line = |name: &str, off: f64| BandSeries {
        name: name.into(),
        points: [4.0, 1.0, 2.0].iter().map(|&x| BandPoint { x, mid: x + off, lo: x + off - 0.5, hi: x + off + 0.5 }).collect(),
    };
    let p = BandPanel {
        y_label: "average trajectory cost".into(),
        y_scale: panel::Scale::Linear,
        series: vec![line("dnmpc", 0.0), line("cnmpc", 3.0)],
    };
    band_lines(&stem, "cost against M", "M (segments)", panel::Scale::Linear, &[p]).unwrap();
    let s = svg(&stem);
    assert_texts(&s, &["cost against M", "M (segments)", "average trajectory cost", "dnmpc", "cnmpc"]);
    assert_eq!(s.matches("<polygon").count(), 2, "one band per series");
}
