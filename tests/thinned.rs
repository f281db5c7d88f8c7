//! The drag's thinned sweep (`metrics::thinned`): the thinned grid's sweep merged with the
//! sweep of the speeds it left out is the whole grid's sweep, report for report and bit for
//! bit (each speed's crossing is independent of the others), and the lift-off speed refined
//! from it is the whole grid's.

use hump::metrics::thinned::{kept, merge, split, stride_for, MAX_STRIDE};
use hump::metrics::{speed_grid, Evaluator};
use hump::model::Vehicle;
use hump::profile::{preset, Profile};
use hump::sim::closed_form::Want;

fn fourier() -> Profile {
    // The paper's Case I optimum (as in the README's simulate example).
    Profile::Fourier {
        coefficients_m: vec![0.0691, 0.0031, 0.0008, 0.0023, -0.0002],
        length_m: 5.99,
    }
}

#[test]
fn merged_sweep_is_the_whole_grid_sweep() {
    let grid = speed_grid(5.0, 120.0, 1.0).expect("grid");
    for name in ["car", "truck", "fire-engine"] {
        let ev = Evaluator::new(&Vehicle::preset(name).expect("preset")).expect("evaluator");
        for hump in [preset("standard").expect("preset"), fourier()] {
            let whole = ev
                .sweep_with(&hump, &grid, Want::SeatAndLoads)
                .expect("sweep");
            for stride in 1..=MAX_STRIDE + 1 {
                let (a, b) = split(&grid, stride);
                assert_eq!(a.len() + b.len(), grid.len());
                assert_eq!(a.first(), grid.first());
                assert_eq!(
                    a.last(),
                    grid.last(),
                    "the thinned grid keeps the last speed"
                );
                let thin = ev.sweep_with(&hump, &a, Want::SeatAndLoads).expect("thin");
                let rest = ev.sweep_with(&hump, &b, Want::SeatAndLoads).expect("rest");
                let merged = merge(&thin, &rest);
                assert_eq!(
                    merged.speeds_kmh, whole.speeds_kmh,
                    "{name} stride {stride}"
                );
                for (m, w) in merged.reports.iter().zip(&whole.reports) {
                    assert_eq!(
                        format!("{m:?}"),
                        format!("{w:?}"),
                        "{name}, stride {stride}, {} km/h",
                        w.speed_kmh
                    );
                }
                let l_whole = ev
                    .liftoff_speed_from_sweep(&hump, &whole, 0.05)
                    .expect("lift-off");
                let l_merged = ev
                    .liftoff_speed_from_sweep(&hump, &merged, 0.05)
                    .expect("lift-off");
                assert_eq!(l_whole, l_merged, "{name}, stride {stride}");
                // The thinned grid alone brackets the same lift-off speed, within the
                // bisection's tolerance (the drag shows it so).
                let l_thin = ev
                    .liftoff_speed_from_sweep(&hump, &thin, 0.05)
                    .expect("lift-off");
                match (l_whole, l_thin) {
                    (Some(w), Some(t)) => assert!((w - t).abs() <= 0.1, "{name}: {w} vs {t}"),
                    (w, t) => assert_eq!(w, t, "{name}, stride {stride}"),
                }
            }
        }
    }
}

#[test]
fn kept_indices_are_ascending_unique_and_end_at_the_last() {
    for n in 0..40 {
        for stride in 1..=6 {
            let k = kept(n, stride);
            assert!(
                k.windows(2).all(|w| w[0] < w[1]),
                "n {n} stride {stride}: {k:?}"
            );
            if n > 0 {
                assert_eq!(k[0], 0);
                assert_eq!(*k.last().unwrap(), n - 1);
                // No gap wider than the stride.
                assert!(k.windows(2).all(|w| w[1] - w[0] <= stride));
            } else {
                assert!(k.is_empty());
            }
        }
    }
}

#[test]
fn stride_is_the_smallest_within_the_budget() {
    // 116 speeds at 0.075 ms: every speed 8.7 ms, every 2nd (59) 4.4 ms, every 3rd (40) 3.0 ms.
    assert_eq!(stride_for(116, 0.075, 4.0), 3);
    assert_eq!(stride_for(116, 0.075, 4.5), 2);
    assert_eq!(stride_for(116, 0.075, 9.0), 1);
    // Beyond the largest stride's cost: the largest stride, never more.
    assert_eq!(stride_for(116, 1.0, 4.0), MAX_STRIDE);
    // Unknown or absurd costs, tiny grids: every speed.
    for c in [f64::NAN, 0.0, -1.0, f64::INFINITY] {
        assert_eq!(stride_for(116, c, 4.0), 1);
    }
    assert_eq!(stride_for(1, 10.0, 4.0), 1);
}
