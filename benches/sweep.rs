//! Benchmark harness (prints figures; not a timed test): one car + truck sweep at 5–100 km/h
//! step 5 for a 5-term Fourier hump (paper Case I), as the optimizer evaluates it, and the
//! sweeps the page draws (both vehicles, 5–120 km/h step 1): seat + tire loads, what a drag
//! recomputes for the seat chart and the lift-off speeds, and every figure; the bottoming
//! speeds the page shows beside the lift-off speeds; the watched crossings and their comfort
//! figures, which a drag recomputes while their views are in view.
//!
//! Run: `cargo bench --bench sweep` (or `cargo bench --bench sweep -- <text>`: only the
//! benchmarks whose label holds <text>).

use std::hint::black_box;
use std::time::Instant;

use hump::chart::{self, History};
use hump::metrics::travel::LinearTravel;
use hump::metrics::{speed_grid, Evaluator};
use hump::model::Vehicle;
use hump::profile::preset;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters_backend::{
    BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingErrorKind,
};

fn time<F: FnMut()>(label: &str, iters: usize, mut f: F) -> f64 {
    // `cargo bench --bench sweep -- <text>` runs only the benchmarks whose label holds <text>
    // (handy under a profiler); cargo's own flags start with '-'.
    let filters: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with('-'))
        .collect();
    if !filters.iter().all(|f| label.contains(f.as_str())) {
        return f64::NAN;
    }
    // Warm up, then take the best of 5 rounds of `iters` runs (least disturbed by other load).
    for _ in 0..iters.min(20) {
        f();
    }
    let mut best = f64::INFINITY;
    for _ in 0..5 {
        let t0 = Instant::now();
        for _ in 0..iters {
            f();
        }
        best = best.min(t0.elapsed().as_secs_f64() / iters as f64);
    }
    println!("{label:<64} {:>10.1} µs", best * 1e6);
    best
}

fn main() {
    let car = Evaluator::new(&Vehicle::preset("car").expect("preset")).expect("car");
    let truck = Evaluator::new(&Vehicle::preset("truck").expect("preset")).expect("truck");
    let hump = preset("case1").expect("preset");
    let grid = speed_grid(5.0, 100.0, 5.0).expect("grid");
    time(
        "objective sweep: car + truck, 20 speeds, peak seat acceleration",
        200,
        || {
            for ev in [&car, &truck] {
                black_box(ev.peak_seats(black_box(&hump), &grid).expect("eval"));
            }
        },
    );
    time(
        "constrained objective: car + truck, 20 speeds, seat + tire loads",
        200,
        || {
            for ev in [&car, &truck] {
                black_box(ev.seats_and_loads(black_box(&hump), &grid).expect("eval"));
            }
        },
    );
    time(
        "full report sweep: car + truck, 20 speeds, every figure + gap",
        50,
        || {
            for ev in [&car, &truck] {
                black_box(ev.sweep(black_box(&hump), &grid).expect("sweep"));
            }
        },
    );
    let page = speed_grid(5.0, 120.0, 1.0).expect("grid");
    time(
        "page drag sweep: car + truck, 116 speeds, seat + tire loads",
        20,
        || {
            for ev in [&car, &truck] {
                black_box(ev.seats_and_loads(black_box(&hump), &page).expect("eval"));
            }
        },
    );
    // What one lane's drag sweep costs, per preset: the page sweeps each lane's vehicle, and
    // the fleet's presets differ in how long their crossing lasts (wheelbase, slow modes).
    for name in hump::model::preset_names() {
        let ev = Evaluator::new(&Vehicle::preset(name).expect("preset")).expect("evaluator");
        time(
            &format!("page drag sweep, one lane: {name}, 116 speeds, seat + tire loads"),
            20,
            || {
                black_box(ev.seats_and_loads(black_box(&hump), &page).expect("eval"));
            },
        );
    }
    time(
        "page sweep: car + truck, 116 speeds, every figure + gap",
        10,
        || {
            for ev in [&car, &truck] {
                black_box(ev.sweep(black_box(&hump), &page).expect("sweep"));
            }
        },
    );
    time(
        "page bottoming speeds (linear travel): car + truck, 116 speeds + bisection",
        10,
        || {
            for (ev, v) in [(&car, "car"), (&truck, "truck")] {
                let limits = Vehicle::preset(v).expect("preset").travel_limits();
                let lin = LinearTravel::new(ev, &limits).expect("travel");
                black_box(
                    lin.bottoming_speed(black_box(&hump), &page, 0.05)
                        .expect("bottoming"),
                );
            }
        },
    );
    let std_hump = preset("round-top").expect("preset");
    time(
        "general engine: car + truck, 20 speeds (round-top arc)",
        3,
        || {
            for ev in [&car, &truck] {
                black_box(ev.sweep(black_box(&std_hump), &grid).expect("sweep"));
            }
        },
    );
    // What every frame of a drag adds while the comfort table, the side view or the time
    // histories is in view: each lane's watched crossing (the general engine's time histories,
    // 30 km/h, the page's default) and its ISO 2631 comfort figures.
    time(
        "page watched crossings: car + truck, case1 at 30 km/h, time histories",
        50,
        || {
            for ev in [&car, &truck] {
                black_box(ev.crossing(black_box(&hump), 30.0).expect("crossing"));
            }
        },
    );
    let watched = [&car, &truck].map(|ev| ev.crossing(&hump, 30.0).expect("crossing"));
    time(
        "page comfort figures: car + truck, case1 at 30 km/h (Wk, 4 kHz, 1 s tail)",
        50,
        || {
            for c in &watched {
                black_box(hump::metrics::comfort::comfort(black_box(c)));
            }
        },
    );
    // What drawing them costs the page's own code each frame (plotters' layout, ticks,
    // labels, the reduction of each line to the vertices it needs), into a backend that
    // draws nothing: the part of a frame's drawing that is not the browser's raster.
    time(
        "page time histories drawn: 6 panels of 450 x 187 px (no raster)",
        50,
        || {
            let area: DrawingArea<_, Shift> = NullBackend { size: (900, 560) }.into_drawing_area();
            let cells = area.split_evenly((3, 2));
            let kinds = [History::SeatAcc, History::TireLoads, History::Gap];
            for (row, what) in kinds.iter().enumerate() {
                for (k, c) in watched.iter().enumerate() {
                    let color = if k == 0 { chart::CAR } else { chart::TRUCK };
                    let ch = chart::history_chart(*what, "car", color, c, Some(1.0));
                    black_box(chart::draw_xy(&cells[row * 2 + k], &ch).expect("draw"));
                }
            }
        },
    );
    println!(
        "(machine: {} logical cores)",
        std::thread::available_parallelism().map_or(0, |n| n.get())
    );
}

/// A backend that draws nothing: what is timed is the charts' own work (layout, ticks,
/// labels, the reduction of each line), not a rasteriser's.
struct NullBackend {
    size: (u32, u32),
}

impl DrawingBackend for NullBackend {
    type ErrorType = std::convert::Infallible;
    fn get_size(&self) -> (u32, u32) {
        self.size
    }
    fn ensure_prepared(&mut self) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        Ok(())
    }
    fn present(&mut self) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        Ok(())
    }
    fn draw_pixel(
        &mut self,
        _: BackendCoord,
        _: BackendColor,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        Ok(())
    }
    fn draw_line<S: BackendStyle>(
        &mut self,
        a: BackendCoord,
        b: BackendCoord,
        _: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        black_box((a, b));
        Ok(())
    }
    fn draw_rect<S: BackendStyle>(
        &mut self,
        a: BackendCoord,
        b: BackendCoord,
        _: &S,
        _: bool,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        black_box((a, b));
        Ok(())
    }
    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        _: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        // The page's backend reduces a path to the vertices a line needs.
        black_box(hump::chart::polyline::reduce(path));
        Ok(())
    }
    fn draw_circle<S: BackendStyle>(
        &mut self,
        c: BackendCoord,
        _: u32,
        _: &S,
        _: bool,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        black_box(c);
        Ok(())
    }
    fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        vert: I,
        _: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        black_box(vert.into_iter().count());
        Ok(())
    }
    fn draw_text<TStyle: BackendTextStyle>(
        &mut self,
        text: &str,
        _: &TStyle,
        pos: BackendCoord,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        black_box((text.len(), pos));
        Ok(())
    }
    fn estimate_text_size<TStyle: BackendTextStyle>(
        &self,
        text: &str,
        style: &TStyle,
    ) -> Result<(u32, u32), DrawingErrorKind<Self::ErrorType>> {
        // The page caches the browser's measure; a fixed estimate stands in for it.
        let px = style.size() as u32;
        Ok((text.chars().count() as u32 * px / 2, px))
    }
}
