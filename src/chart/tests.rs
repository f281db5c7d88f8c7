//! Chart tests: every chart rendered into an SVG string natively.

use super::*;
use crate::metrics::Evaluator;
use plotters::backend::SVGBackend;
use plotters::coord::Shift;

#[test]
fn plain_numbers_carry_only_their_decimals() {
    for (v, want) in [
        (20.0, "20"),
        (0.25, "0.25"),
        (0.1 + 0.2, "0.3"),
        (-0.0, "0"),
        (-1.5, "-1.5"),
        (1e-7, "0"),
        (120.0, "120"),
    ] {
        assert_eq!(plain_number(v), want, "{v}");
    }
}

fn svg<F: FnOnce(&DrawingArea<SVGBackend<'_>, Shift>)>(w: u32, h: u32, f: F) -> String {
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, (w, h)).into_drawing_area();
        f(&root);
    }
    out
}

#[test]
fn decimate_keeps_the_peaks_and_the_ends() {
    let pts: Vec<(f64, f64)> = (0..=10_000)
        .map(|i| {
            let x = i as f64 / 10_000.0;
            (x, (40.0 * x).sin() + if i == 4321 { 5.0 } else { 0.0 })
        })
        .collect();
    let out = decimate(pts.clone(), (0.0, 1.0), 100);
    assert!(out.len() <= 404, "{} points", out.len());
    assert_eq!(out.first(), pts.first());
    assert_eq!(out.last(), pts.last());
    assert!(out.iter().any(|p| *p == pts[4321]), "the spike survives");
    assert!(out.windows(2).all(|w| w[0].0 <= w[1].0), "in order");
    let short = pts[..150].to_vec();
    assert_eq!(decimate(short.clone(), (0.0, 1.0), 100), short);
}

/// The text nodes of an SVG document, trimmed.
fn texts(svg: &str) -> Vec<String> {
    svg.split('>')
        .filter_map(|part| part.split('<').next())
        .map(|t| t.trim().to_string())
        .filter(|t| !t.is_empty())
        .collect()
}

fn standard() -> Profile {
    crate::profile::preset("standard").unwrap()
}

#[test]
fn sweep_chart_shows_liftoff_marks_and_both_legends() {
    let p = standard();
    let speeds: Vec<f64> = (1..=24).map(|i| 5.0 * i as f64).collect();
    let car = Vehicle::preset("car").unwrap();
    let truck = Vehicle::preset("truck").unwrap();
    let ec = Evaluator::new(&car).unwrap();
    let et = Evaluator::new(&truck).unwrap();
    let sc = ec.sweep(&p, &speeds).unwrap();
    let st = et.sweep(&p, &speeds).unwrap();
    let lc = ec.liftoff_speed_from_sweep(&p, &sc, 0.05).unwrap();
    let lt = et.liftoff_speed_from_sweep(&p, &st, 0.05).unwrap();
    let chart = sweep_chart(
        Figure::SeatAcc,
        &[
            SweepLine {
                name: "car",
                color: CAR,
                sweep: &sc,
                liftoff_kmh: lc.or(Some(50.0)),
                comfort_kmh: Some(23.4),
                references: vec![],
                values: None,
            },
            SweepLine {
                name: "truck",
                color: TRUCK,
                sweep: &st,
                liftoff_kmh: lt,
                comfort_kmh: None,
                references: vec![],
                values: None,
            },
        ],
        Some(Desired {
            design_kmh: 30.0,
            above_g: 0.6,
        }),
    );
    let text = svg(800, 500, |a| {
        draw_xy(a, &chart).unwrap();
    });
    assert!(text.contains("car lift-off"), "no lift-off marker");
    assert!(
        text.contains("car comfort-limited 23.4 km/h"),
        "no comfort-limited mark"
    );
    assert!(
        !text.contains("truck comfort-limited"),
        "a mark not asked for"
    );
    let beyond = sweep_chart(
        Figure::SeatAcc,
        &[SweepLine {
            name: "car",
            color: CAR,
            sweep: &sc,
            liftoff_kmh: None,
            comfort_kmh: Some(500.0),
            references: vec![],
            values: None,
        }],
        None,
    );
    assert!(
        beyond.vlines.is_empty() && beyond.markers.is_empty(),
        "a mark off the chart"
    );
    let t = texts(&text);
    assert!(t.iter().any(|s| s == "car"), "no car legend: {t:?}");
    assert!(t.iter().any(|s| s == "truck"), "no truck legend");
    assert!(text.contains("speed (km/h)"));
    assert!(text.contains("peak seat acceleration (g)"));
    assert!(text.contains("desired"));
}

#[test]
fn profile_chart_flags_a_dip_and_maps_pixels_back() {
    let p = Profile::Fourier {
        coefficients_m: vec![0.05, 0.0, -0.06],
        length_m: 4.0,
    };
    let chart = profile_chart(&p, &ProfileOverlays::default());
    let mut frame = None;
    let text = svg(700, 350, |a| {
        frame = Some(draw_xy(a, &chart).unwrap());
    });
    assert!(text.contains("dip"), "dip not flagged");
    assert!(text.contains("height h (cm)"));
    let f = frame.unwrap();
    let (x, y) = f.to_data(f.px.0 as f64, f.py.1 as f64);
    assert!((x - f.x.0).abs() < 1e-9 && (y - f.y.0).abs() < 1e-9);
}

#[test]
fn side_view_marks_contact_and_liftoff() {
    let p = standard();
    let car = Vehicle::preset("car").unwrap();
    let g = SideGeometry::of(&car);
    // Body pushed down 20 cm: the underbody touches the hump top.
    let q = [0.0, -0.2, 0.0, 0.0, 0.05];
    let view = SideView {
        geometry: &g,
        profile: &p,
        x_front: 3.0,
        q: &q,
        loads_n: [-10.0, 3000.0],
        exaggeration: 1.0,
        vertical_scale: 4.0,
        extent: None,
        x_range: side_range(&p, 2.8),
        caption: "30 km/h".into(),
        stops: SideStops::default(),
    };
    let mut r = None;
    let text = svg(800, 300, |a| r = Some(draw_side_view(a, &view).unwrap()));
    let r = r.unwrap();
    assert!(r.contact && r.lifted == [true, false]);
    assert!(text.contains("LIFT-OFF") && text.contains("touches"));
    assert!(!text.contains("STOP"));
}

#[test]
fn side_view_marks_engaged_stops_and_a_rider_off_the_seat() {
    let p = standard();
    let car = Vehicle::preset("car").unwrap();
    let g = SideGeometry::of(&car);
    let q = [0.0, -0.05, 0.0, 0.02, 0.0];
    let view = |stops| SideView {
        geometry: &g,
        profile: &p,
        x_front: 2.0,
        q: &q,
        loads_n: [3000.0, 3000.0],
        exaggeration: 1.0,
        vertical_scale: 4.0,
        extent: None,
        x_range: side_range(&p, 2.8),
        caption: String::new(),
        stops,
    };
    let red = |svg: &str| svg.matches("#CC1010").count() + svg.matches("#cc1010").count();
    let free = svg(800, 300, |a| {
        draw_side_view(
            a,
            &view(SideStops {
                shown: true,
                ..SideStops::default()
            }),
        )
        .unwrap();
    });
    assert!(!free.contains("STOP"));
    let hit = svg(800, 300, |a| {
        draw_side_view(
            a,
            &view(SideStops {
                engaged: [Some(StopMark::Rebound), Some(StopMark::Bump), None],
                rider_off: false,
                shown: true,
            }),
        )
        .unwrap();
    });
    assert!(
        hit.contains("BUMP STOP") && hit.contains("SEAT REBOUND STOP"),
        "{hit}"
    );
    assert!(red(&hit) > red(&free));
    let off = svg(800, 300, |a| {
        draw_side_view(
            a,
            &view(SideStops {
                rider_off: true,
                shown: true,
                ..SideStops::default()
            }),
        )
        .unwrap();
    });
    assert!(off.contains("RIDER OFF THE SEAT"));
}

#[test]
fn a_long_body_reaches_past_its_rear_seat() {
    // The bus's rider sits 2.5 m behind the rear axle: the body is drawn past the seat.
    let bus = Vehicle::preset("bus").unwrap();
    let g = SideGeometry::of(&bus);
    let road = |_x: f64| 0.0;
    let pose = SidePose::of(&g, &[0.0; 5], 1.0, 10.0, &road);
    let rear_end = pose.outline[0].0.min(pose.outline[3].0);
    assert!(
        rear_end < pose.seat.0 - 0.3,
        "body ends at {rear_end}, seat at {}",
        pose.seat.0
    );
}

#[test]
fn history_chart_of_a_crossing() {
    let p = standard();
    let truck = Vehicle::preset("truck").unwrap();
    let c = Evaluator::new(&truck).unwrap().crossing(&p, 30.0).unwrap();
    let ch = history_chart(History::TireLoads, "truck", TRUCK, &c, Some(0.2));
    let text = svg(600, 300, |a| {
        draw_xy(a, &ch).unwrap();
    });
    assert!(text.contains("tire load (kN)") && texts(&text).iter().any(|s| s == "front"));
    let g = SideGeometry::of(&truck);
    let i = c.t.len() / 2;
    let view = SideView {
        geometry: &g,
        profile: &p,
        x_front: c.speed_ms * c.t[i],
        q: &c.q[i],
        loads_n: [
            c.probes[probe::LOAD_FRONT][i],
            c.probes[probe::LOAD_REAR][i],
        ],
        exaggeration: 5.0,
        vertical_scale: 4.0,
        extent: None,
        x_range: side_range(&p, 4.2),
        caption: String::new(),
        stops: SideStops::default(),
    };
    let r = svg(800, 300, |a| {
        draw_side_view(a, &view).unwrap();
    });
    assert!(r.contains("underbody gap"));
}

/// y coordinates (px) of every polygon, polyline and circle top in an SVG.
fn svg_ys(svg: &str) -> Vec<f64> {
    let mut ys = Vec::new();
    for part in svg.split("points=\"").skip(1) {
        let pts = part.split('"').next().unwrap_or("");
        for pair in pts.split_whitespace() {
            if let Some((_, y)) = pair.split_once(',') {
                ys.push(y.parse::<f64>().unwrap());
            }
        }
    }
    for part in svg.split("<circle").skip(1) {
        let attr = |name: &str| -> f64 {
            let v = part.split(&format!("{name}=\"")).nth(1).unwrap();
            v.split('"').next().unwrap().parse().unwrap()
        };
        ys.push(attr("cy") - attr("r"));
    }
    ys
}

#[test]
fn side_view_keeps_the_truck_cab_and_seat_in_view_at_any_exaggeration() {
    // The cab and the seat were drawn above the top of the canvas (vertical scale ×4
    // whatever the room).
    let p = standard();
    let truck = Vehicle::preset("truck").unwrap();
    let c = Evaluator::new(&truck).unwrap().crossing(&p, 30.0).unwrap();
    let g = SideGeometry::of(&truck);
    for (w, h) in [(1181, 295), (363, 180)] {
        for ex in [1.0, 5.0, 50.0] {
            let extent = side_extent(
                &g,
                &p,
                c.t.iter()
                    .zip(&c.q)
                    .map(|(t, q)| (c.speed_ms * t, q.as_slice())),
                ex,
            );
            assert!(
                extent.high_m >= g.h_gc + 0.3 + 0.55,
                "cab top left out: {extent:?}"
            );
            for i in [0, c.t.len() / 8, c.t.len() / 4] {
                let view = SideView {
                    geometry: &g,
                    profile: &p,
                    x_front: c.speed_ms * c.t[i],
                    q: &c.q[i],
                    loads_n: [1.0, 1.0],
                    exaggeration: ex,
                    vertical_scale: 4.0,
                    extent: Some(extent),
                    x_range: side_range(&p, g.b1 + g.b2),
                    caption: "truck".into(),
                    stops: SideStops::default(),
                };
                let text = svg(w, h, |a| {
                    draw_side_view(a, &view).unwrap();
                });
                let ys = svg_ys(&text);
                assert!(ys.len() > 10);
                // Below the two caption lines (wide) or three (narrow), above the bottom.
                let top = if w < 560 { 40.0 } else { 30.0 };
                for y in ys {
                    assert!(
                        (top..=f64::from(h) + 0.5).contains(&y),
                        "y = {y} px outside {top}..{h} ({w} px wide, motion ×{ex}, sample {i})"
                    );
                }
            }
        }
    }
}

/// The y of the SVG text element whose content is `label`.
/// An attribute (`x`, `y`) of the `<text>` element whose content is `label`.
fn text_attr(svg: &str, label: &str, attr: &str) -> Option<f64> {
    svg.split("<text").skip(1).find_map(|part| {
        let (tag, rest) = part.split_once('>')?;
        let content = rest.split("</text>").next()?.trim();
        if content != label {
            return None;
        }
        tag.split(&format!(" {attr}=\""))
            .nth(1)?
            .split('"')
            .next()?
            .parse()
            .ok()
    })
}

fn text_y(svg: &str, label: &str) -> Option<f64> {
    text_attr(svg, label, "y")
}

fn chart_of(series: Vec<Series>) -> XyChart {
    XyChart {
        title: "t".into(),
        x_label: "x".into(),
        y_label: "y".into(),
        x_range: Some((0.0, 1.0)),
        y_range: Some((0.0, 1.0)),
        series,
        markers: Vec::new(),
        vlines: Vec::new(),
        fine_grid: true,
    }
}

fn line(label: &str, pts: &[(f64, f64)]) -> Series {
    Series {
        label: label.into(),
        x: pts.iter().map(|p| p.0).collect(),
        y: pts.iter().map(|p| p.1).collect(),
        color: BLUE,
        stroke: Stroke::Solid(2),
    }
}

#[test]
fn a_legend_takes_a_free_corner_or_goes_under_the_plot() {
    // Data along the bottom only: the legend sits in the plot's upper left.
    let low = chart_of(vec![line("low", &[(0.0, 0.05), (1.0, 0.05)])]);
    let mut out = String::new();
    let frame = {
        let root = SVGBackend::with_string(&mut out, (600, 300)).into_drawing_area();
        draw_xy(&root, &low).unwrap()
    };
    let y = text_y(&out, "low").expect("legend label drawn");
    assert!(
        y < f64::from(frame.py.0 + frame.py.1) / 2.0,
        "{y} in {frame:?}"
    );
    // Lines along the top and the bottom, inside every corner's box: under the plot.
    let boxed = chart_of(vec![
        line("top", &[(0.0, 0.95), (1.0, 0.95)]),
        line("bottom", &[(0.0, 0.05), (1.0, 0.05)]),
    ]);
    let mut out = String::new();
    let frame = {
        let root = SVGBackend::with_string(&mut out, (600, 300)).into_drawing_area();
        draw_xy(&root, &boxed).unwrap()
    };
    for label in ["top", "bottom"] {
        let y = text_y(&out, label).expect("legend label drawn");
        assert!(
            y > f64::from(frame.py.1),
            "{label} at {y}, plot bottom {}",
            frame.py.1
        );
    }
}

#[test]
fn a_long_legend_label_wraps_inside_a_narrow_chart() {
    let flat = crate::profile::preset("speed-table").unwrap();
    let ch = profile_chart(&flat, &ProfileOverlays::default());
    let text = svg(363, 242, |a| {
        draw_xy(a, &ch).unwrap();
    });
    let t = texts(&text);
    assert!(t.iter().any(|s| s.starts_with("design:")), "{t:?}");
    // The label is split over lines, none as long as the whole description.
    let whole = format!("design: {}", flat.describe());
    assert!(!t.contains(&whole), "not wrapped: {t:?}");
    let rest: Vec<_> = t.iter().filter(|s| whole.contains(s.as_str())).collect();
    assert!(rest.len() >= 2, "{rest:?}");
}

#[test]
fn calibration_overlay_has_a_panel_per_channel_with_units_and_a_legend() {
    use crate::calibrate::{CalibrationOverlay, Channel};
    let t: Vec<f64> = (0..200).map(|i| i as f64 * 0.01).collect();
    let wave: Vec<f64> = t.iter().map(|t| (6.0 * t).sin()).collect();
    let o = CalibrationOverlay {
        t_s: t.clone(),
        channels: vec![Channel::Seat, Channel::Pitch],
        measured: vec![wave.clone(), wave.clone()],
        fitted: vec![wave.clone(), wave.clone()],
        start: vec![wave.clone(), wave],
        fitted_offset_s: 0.25,
        start_offset_s: 0.3,
    };
    let out = svg(800, 600, |a| draw_calibration(a, &o, CAR).unwrap());
    let t = texts(&out);
    for want in [
        "seat acc. (m/s²)",
        "pitch acc. (rad/s²)",
        "Seat acceleration: measured and fitted (seat_acc_ms2)",
        "measured",
        "fitted (hump at 0.250 s)",
        "start vehicle (hump at 0.300 s)",
        // SVG text escapes the apostrophe.
        "time on the record&apos;s clock (s)",
    ] {
        assert!(t.iter().any(|s| s == want), "{want} missing from {t:?}");
    }
    assert!(out.contains("stroke-dasharray") || out.matches("<polyline").count() >= 6);
    // A logger's epoch clock: the axis counts from the first sample and says from where.
    let epoch = CalibrationOverlay {
        t_s: o.t_s.iter().map(|t| t + 1_766_350_000.0).collect(),
        fitted_offset_s: 1_766_350_000.25,
        start_offset_s: 1_766_350_000.3,
        ..o
    };
    let out = svg(800, 600, |a| draw_calibration(a, &epoch, CAR).unwrap());
    let t = texts(&out);
    for want in [
        "fitted (hump at 0.250 s)",
        "time on the record&apos;s clock − 1766350000.000 (s)",
    ] {
        assert!(t.iter().any(|s| s == want), "{want} missing from {t:?}");
    }
    assert!(
        !t.iter().any(|s| s.starts_with("17663")),
        "an epoch tick label: {t:?}"
    );
}

#[test]
fn a_marker_label_stays_in_the_plot_and_off_its_neighbour() {
    let (xs, ys) = ((50, 550), (20, 260));
    let size = (120, 14);
    // Room on the right: right of the mark, above it.
    let b = place_label((200, 150), size, xs, ys, &[], &[]);
    assert_eq!((b.x0, b.y0, b.x1, b.y1), (208, 134, 328, 148));
    // Near the right edge: left of the mark.
    let b = place_label((540, 150), size, xs, ys, &[], &[]);
    assert_eq!((b.x1, b.y0), (532, 134));
    // A label already right-above: left-above instead, then below when both are taken.
    let first = place_label((300, 150), size, xs, ys, &[], &[]);
    let second = place_label((305, 152), size, xs, ys, &[first], &[]);
    assert!(second.x1 <= 297 && second.y1 <= 150, "{second:?}");
    let third = place_label((302, 151), size, xs, ys, &[first, second], &[]);
    assert!(third.y0 > 151, "{third:?}");
    // A curve through the right-above place: another side.
    let curve: Vec<(i32, i32)> = (200..340).map(|x| (x, 140)).collect();
    let b = place_label((200, 150), size, xs, ys, &[], &curve);
    assert!(
        !curve
            .iter()
            .any(|&(x, y)| (b.x0..=b.x1).contains(&x) && (b.y0..=b.y1).contains(&y)),
        "{b:?}"
    );
    // In a corner with no side free: moved inside the area.
    let b = place_label((548, 22), size, xs, ys, &[], &[]);
    assert!(
        b.x0 >= xs.0 && b.x1 <= xs.1 && b.y0 >= ys.0 && b.y1 <= ys.1,
        "{b:?}"
    );
    // Larger than the area: its left and top edges inside.
    let b = place_label((100, 100), (900, 400), xs, ys, &[], &[]);
    assert_eq!((b.x0, b.y0), (xs.0, ys.0));
}

#[test]
fn a_marker_at_the_right_edge_is_labelled_to_its_left() {
    let mut chart = chart_of(vec![line("a", &[(0.0, 0.5), (1.0, 0.5)])]);
    let label = "truck lift-off 104.0 km/h";
    chart.markers.push(Marker {
        x: 0.97,
        y: 0.5,
        label: label.into(),
        color: RED,
    });
    chart.markers.push(Marker {
        x: 0.2,
        y: 0.5,
        label: "car comfort-limited 20.0 km/h".into(),
        color: BLUE,
    });
    let mut out = String::new();
    let frame = {
        let root = SVGBackend::with_string(&mut out, (600, 300)).into_drawing_area();
        draw_xy(&root, &chart).unwrap()
    };
    let mark_x = f64::from(frame.px.0) + 0.97 * f64::from(frame.px.1 - frame.px.0);
    let x = text_attr(&out, label, "x").expect("the lift-off label is drawn");
    assert!(x < mark_x - 8.0, "label at {x}, mark at {mark_x}");
    assert!(x >= f64::from(frame.px.0));
    // The other has room on its right.
    let x = text_attr(&out, "car comfort-limited 20.0 km/h", "x").expect("drawn");
    let mark_x = f64::from(frame.px.0) + 0.2 * f64::from(frame.px.1 - frame.px.0);
    assert!(x > mark_x, "label at {x}, mark at {mark_x}");
}
