//! Optimizer tests: exact operator results, reproducibility, resume, convergence on a known
//! optimum, a real short hump run and constraint handling.

use hump::optim::de::{De, DeSettings, DeState, Strategy};
use hump::optim::ga::{
    crossover_at, gray_decode, ranking, reinsert, sus_pointers, Chromosome, Ga, GaSettings, GaState,
};
use hump::optim::objective::{Constraints, HumpProblem, HumpSettings, UK_HEIGHT_ENVELOPE_M};
use hump::optim::{run, BestHistory, Evaluation, Problem, Solver, Sphere};
use hump::profile::{preset, Profile};

fn ev(f: f64) -> Evaluation {
    Evaluation::feasible(f)
}

fn bits(s: &str) -> Vec<bool> {
    s.chars().map(|c| c == '1').collect()
}

#[test]
fn gray_decoding_of_known_patterns() {
    let b = (-1.0, 6.0);
    assert_eq!(gray_decode(&bits("000"), b), -1.0); // binary 000 = 0
    assert_eq!(gray_decode(&bits("100"), b), 6.0); // binary 111 = 7
    assert_eq!(gray_decode(&bits("011"), b), 1.0); // binary 010 = 2 → −1 + 2
    assert_eq!(gray_decode(&bits("110"), b), 3.0); // binary 100 = 4
    assert_eq!(gray_decode(&bits("001"), b), 0.0); // binary 001 = 1
}

#[test]
fn decoding_hits_the_bounds_at_all_zeros_and_all_ones() {
    let ga = Ga::new(GaSettings::default()).unwrap();
    let bounds = [(-0.2, 0.2), (0.5, 6.0)];
    let zeros = Chromosome(vec![false; 48]);
    assert_eq!(ga.decode(&zeros, &bounds), vec![-0.2, 0.5]);
    // All ones in Gray code is binary 1010…: 0xAAAAAA / 0xFFFFFF of the range.
    let ones = Chromosome(vec![true; 48]);
    let frac = 0xAA_AAAA as f64 / 0xFF_FFFF as f64;
    let x = ga.decode(&ones, &bounds);
    assert_eq!(x, vec![-0.2 + 0.4 * frac, 0.5 + 5.5 * frac]);
    // The upper bound is Gray 1000…0 (binary all ones).
    let mut top = vec![false; 24];
    top[0] = true;
    assert_eq!(gray_decode(&top, (0.5, 6.0)), 6.0);
}

#[test]
fn ranking_values_are_the_toolbox_formula() {
    // 5 individuals, SP 2: fitness 0, 0.5, 1, 1.5, 2 from worst to best.
    let f = ranking(&[ev(10.0), ev(30.0), ev(20.0), ev(50.0), ev(40.0)], 2.0);
    assert_eq!(f, vec![2.0, 1.0, 1.5, 0.0, 0.5]);
    // SP 1.5: 2 − SP + 2(SP − 1)(pos − 1)/(N − 1) = 0.5, 0.75, 1, 1.25, 1.5.
    let f = ranking(&[ev(10.0), ev(30.0), ev(20.0), ev(50.0), ev(40.0)], 1.5);
    assert_eq!(f, vec![1.5, 1.0, 1.25, 0.5, 0.75]);
    // An infeasible individual ranks below every feasible one, whatever its objective.
    let bad = Evaluation {
        objective: 0.0,
        violation: 1.0,
    };
    let f = ranking(&[bad, ev(3.0), ev(1.0)], 2.0);
    assert_eq!(f, vec![0.0, 1.0, 2.0]);
}

#[test]
fn sus_pointers_for_a_fixed_offset() {
    // Fitness 2, 1.5, 1, 0.5, 0 (sum 5), 4 pointers at (0.3 + j)·1.25 = 0.375, 1.625, 2.875,
    // 4.125; cumulative sums 2, 3.5, 4.5, 5, 5.
    assert_eq!(
        sus_pointers(&[2.0, 1.5, 1.0, 0.5, 0.0], 4, 0.3),
        vec![0, 0, 1, 2]
    );
    // 27 of 30 with linear ranking: the best gets 2·27/30 = 1.8 expected copies → 1 or 2.
    let f: Vec<f64> = (0..30).map(|i| 2.0 * i as f64 / 29.0).collect();
    let chosen = sus_pointers(&f, 27, 0.999);
    assert_eq!(chosen.len(), 27);
    assert_eq!(chosen.iter().filter(|&&i| i == 29).count(), 2);
    assert_eq!(chosen.iter().filter(|&&i| i == 0).count(), 0);
}

#[test]
fn crossover_cut_at_a_known_point() {
    let mut a = bits("000000");
    let mut b = bits("111111");
    crossover_at(&mut a, &mut b, 2);
    assert_eq!((a, b), (bits("001111"), bits("110000")));
    let mut a = bits("101010");
    let mut b = bits("010101");
    crossover_at(&mut a, &mut b, 5);
    assert_eq!((a, b), (bits("101011"), bits("010100")));
}

#[test]
fn reinsertion_keeps_the_best_parents() {
    let mut pop: Vec<Chromosome> = (0..5).map(|i| Chromosome(vec![i % 2 == 0; 3])).collect();
    let mut evals = vec![ev(5.0), ev(1.0), ev(4.0), ev(2.0), ev(3.0)];
    let off = vec![
        Chromosome(bits("010")),
        Chromosome(bits("011")),
        Chromosome(bits("001")),
    ];
    let off_evals = vec![ev(9.0), ev(0.5), ev(7.0)];
    reinsert(&mut pop, &mut evals, off, off_evals);
    // The best NIND − NSel = 2 parents (f 1 at index 1, f 2 at index 3) survive; the worst three
    // (indices 0, 2, 4 with f 5, 4, 3) are replaced in that order.
    assert_eq!(evals, vec![ev(9.0), ev(1.0), ev(0.5), ev(2.0), ev(7.0)]);
    assert_eq!(pop[0].0, bits("010"));
    assert_eq!(pop[2].0, bits("011"));
    assert_eq!(pop[4].0, bits("001"));
}

fn sphere() -> Sphere {
    Sphere::new(vec![(-1.0, 1.0); 3], vec![0.3, -0.2, 0.55])
}

fn small_ga(maxgen: usize) -> Ga {
    Ga::new(GaSettings {
        maxgen,
        preci: 20,
        ..GaSettings::default()
    })
    .unwrap()
}

#[test]
fn same_seed_same_run() {
    let p = sphere();
    let ga = small_ga(40);
    let a = run(&ga, &p, ga.init(&p, 42).unwrap(), &mut []).unwrap();
    let b = run(&ga, &p, ga.init(&p, 42).unwrap(), &mut []).unwrap();
    assert_eq!(a, b);
    let c = run(&ga, &p, ga.init(&p, 43).unwrap(), &mut []).unwrap();
    assert_ne!(a.population, c.population);
    let de = De::new(DeSettings {
        maxgen: 40,
        ..DeSettings::default()
    })
    .unwrap();
    let a = run(&de, &p, de.init(&p, 42).unwrap(), &mut []).unwrap();
    let b = run(&de, &p, de.init(&p, 42).unwrap(), &mut []).unwrap();
    assert_eq!(a, b);
}

#[test]
fn ga_stop_serialise_resume_equals_one_run() {
    let p = sphere();
    let ga = small_ga(30);
    let whole = run(&ga, &p, ga.init(&p, 9).unwrap(), &mut []).unwrap();
    let mut state = ga.init(&p, 9).unwrap();
    for _ in 0..12 {
        state = ga.next(&p, state).unwrap();
    }
    let json = serde_json::to_string(&state).unwrap();
    let restored: GaState = serde_json::from_str(&json).unwrap();
    assert_eq!(restored, state);
    let resumed = run(&ga, &p, restored, &mut []).unwrap();
    assert_eq!(resumed, whole);
    assert_eq!(resumed.generation, 30);
    assert_eq!(resumed.evaluations, 30 + 30 * 27);
    assert_eq!(resumed.history.len(), 31);
}

#[test]
fn de_stop_serialise_resume_equals_one_run() {
    let p = sphere();
    for strategy in [Strategy::Rand1Bin, Strategy::CurrentToBest1Bin] {
        let de = De::new(DeSettings {
            maxgen: 25,
            strategy,
            ..DeSettings::default()
        })
        .unwrap();
        let whole = run(&de, &p, de.init(&p, 5).unwrap(), &mut []).unwrap();
        let mut state = de.init(&p, 5).unwrap();
        for _ in 0..10 {
            state = de.next(&p, state).unwrap();
        }
        let json = serde_json::to_string(&state).unwrap();
        let restored: DeState = serde_json::from_str(&json).unwrap();
        let resumed = run(&de, &p, restored, &mut []).unwrap();
        assert_eq!(resumed, whole);
        assert_eq!(resumed.evaluations, 30 * 26);
    }
}

#[test]
fn resume_with_other_bounds_is_an_error() {
    let p = sphere();
    let ga = small_ga(5);
    let state = ga.init(&p, 1).unwrap();
    let other = Sphere::new(vec![(-2.0, 2.0); 3], vec![0.0; 3]);
    assert!(ga.next(&other, state).is_err());
}

#[test]
fn ga_and_de_find_a_known_optimum() {
    let p = sphere();
    let ga = small_ga(200);
    let mut hist = BestHistory::default();
    let s = run(&ga, &p, ga.init(&p, 3).unwrap(), &mut [&mut hist]).unwrap();
    let best = ga.best(&s);
    assert!(best.objective < 1e-3, "GA best {}", best.objective);
    assert_eq!(hist.best.len(), 201);
    assert!(
        hist.best.windows(2).all(|w| w[1] <= w[0]),
        "elitism: best never worsens"
    );
    let de = De::new(DeSettings {
        maxgen: 200,
        ..DeSettings::default()
    })
    .unwrap();
    let s = run(&de, &p, de.init(&p, 3).unwrap(), &mut []).unwrap();
    let best = de.best(&s);
    assert!(best.objective < 1e-8, "DE best {}", best.objective);
    assert!((best.x[0] - 0.3).abs() < 1e-4);
}

#[test]
fn constrained_optimum_on_the_boundary() {
    // Minimum at x0 = 0.3 but x0 ≥ 0.5 is required: the optimum is f = 0.04 at x0 = 0.5.
    let mut p = sphere();
    p.x0_at_least = Some(0.5);
    let de = De::new(DeSettings {
        maxgen: 200,
        ..DeSettings::default()
    })
    .unwrap();
    let s = run(&de, &p, de.init(&p, 11).unwrap(), &mut []).unwrap();
    let best = de.best(&s);
    assert_eq!(best.violation, 0.0);
    assert!((best.objective - 0.04).abs() < 1e-4, "{}", best.objective);
    let ga = small_ga(200);
    let s = run(&ga, &p, ga.init(&p, 11).unwrap(), &mut []).unwrap();
    let best = ga.best(&s);
    assert_eq!(best.violation, 0.0);
    assert!((best.objective - 0.04).abs() < 5e-3, "{}", best.objective);
}

#[test]
fn deb_rules_order() {
    let feasible_bad = ev(100.0);
    let feasible_good = ev(1.0);
    let slightly = Evaluation {
        objective: 0.0,
        violation: 0.1,
    };
    let badly = Evaluation {
        objective: -5.0,
        violation: 2.0,
    };
    assert!(feasible_good.deb_cmp(&feasible_bad).is_lt());
    assert!(feasible_bad.deb_cmp(&slightly).is_lt());
    assert!(slightly.deb_cmp(&badly).is_lt());
}

#[test]
fn hump_ga_short_run_beats_the_initial_population() {
    let problem = HumpProblem::with_presets(HumpSettings::default()).unwrap();
    let ga = Ga::new(GaSettings {
        nind: 12,
        maxgen: 15,
        ..GaSettings::default()
    })
    .unwrap();
    let init = ga.init(&problem, 2024).unwrap();
    let first = ga.report(&init).best_objective;
    let s = run(&ga, &problem, init, &mut []).unwrap();
    let best = ga.best(&s);
    assert!(best.objective < first, "{} !< {first}", best.objective);
    assert_eq!(best.x.len(), 6);
    assert!(best.x[5] >= 0.5 && best.x[5] <= 6.0);
}

#[test]
fn hump_de_short_run_beats_the_initial_population() {
    let problem = HumpProblem::with_presets(HumpSettings {
        weights: [3.5, 3.5, 1.0, 1.0],
        ..HumpSettings::default()
    })
    .unwrap();
    let de = De::new(DeSettings {
        np: 10,
        maxgen: 15,
        ..DeSettings::default()
    })
    .unwrap();
    let init = de.init(&problem, 7).unwrap();
    let first = de.report(&init).best_objective;
    let s = run(&de, &problem, init, &mut []).unwrap();
    assert!(de.best(&s).objective < first);
}

#[test]
fn objective_is_eq6_by_hand() {
    let problem = HumpProblem::with_presets(HumpSettings {
        weights: [2.0, 1.0, 0.5, 3.0],
        ..HumpSettings::default()
    })
    .unwrap();
    let hump = preset("standard").unwrap();
    let e = problem.evaluate_profile(&hump).unwrap();
    let d = 0.6 * hump::G;
    let mut s = [0.0; 4];
    for v in 1..=20 {
        let v = 5.0 * v as f64;
        let pc = problem.car().peak_seat(&hump, v).unwrap();
        let pt = problem.truck().peak_seat(&hump, v).unwrap();
        if v <= 30.0 {
            s[0] += pc * pc / 6.0;
            s[1] += pt * pt / 6.0;
        } else {
            s[2] += (d - pc).powi(2) / 14.0;
            s[3] += (d - pt).powi(2) / 14.0;
        }
    }
    let f = 2.0 * s[0].sqrt() + s[1].sqrt() + 0.5 * s[2].sqrt() + 3.0 * s[3].sqrt();
    assert!(
        (e.objective - f).abs() < 1e-12 * f,
        "{} vs {f}",
        e.objective
    );
    assert_eq!(e.violation, 0.0);
}

#[test]
fn geometric_constraints() {
    let with = |c: Constraints| {
        HumpProblem::with_presets(HumpSettings {
            constraints: c,
            speeds_kmh: vec![10.0, 40.0],
            ..HumpSettings::default()
        })
        .unwrap()
    };
    let dipping = Profile::Fourier {
        coefficients_m: vec![0.05, 0.04],
        length_m: 4.0,
    };
    // h = sin θ (a_1 + 2 a_2 cos θ) with θ = πx/L: negative near x = L since 2 a_2 > a_1.
    let p = with(Constraints {
        no_dip: true,
        ..Constraints::default()
    });
    let e = p.evaluate_profile(&dipping).unwrap();
    assert!(e.violation > 0.0);
    assert_eq!(e.violated, vec!["no_dip".to_string()]);
    let e = p.evaluate_profile(&preset("standard").unwrap()).unwrap();
    assert_eq!(e.violation, 0.0);

    let p = with(Constraints {
        height_envelope_m: Some(UK_HEIGHT_ENVELOPE_M),
        min_length_m: Some(3.0),
        ..Constraints::default()
    });
    let tall_short = Profile::Fourier {
        coefficients_m: vec![0.12],
        length_m: 2.0,
    };
    let e = p.evaluate_profile(&tall_short).unwrap();
    // 2 cm too tall → 2 units; 1 m too short → 10 units.
    assert!((e.violation - 12.0).abs() < 1e-6, "{}", e.violation);
    assert_eq!(
        e.violated,
        vec!["height_envelope_m".to_string(), "min_length_m".to_string()]
    );
}

#[test]
fn liftoff_constraint_uses_the_grid_speeds_below_the_minimum() {
    let standard = preset("standard").unwrap();
    let plain = HumpProblem::with_presets(HumpSettings::default()).unwrap();
    let [car_lift, _] = plain.liftoff_speeds(&standard).unwrap();
    let car_lift = car_lift.expect("the standard hump lifts the car off below 150 km/h");
    // A minimum below the lift-off speed is met; one well above it is violated.
    let ok = HumpProblem::with_presets(HumpSettings {
        constraints: Constraints {
            min_liftoff_car_kmh: Some(car_lift - 5.0),
            ..Constraints::default()
        },
        ..HumpSettings::default()
    })
    .unwrap();
    assert_eq!(ok.evaluate_profile(&standard).unwrap().violation, 0.0);
    let bad = HumpProblem::with_presets(HumpSettings {
        constraints: Constraints {
            min_liftoff_car_kmh: Some(car_lift + 15.0),
            ..Constraints::default()
        },
        ..HumpSettings::default()
    })
    .unwrap();
    let e = bad.evaluate_profile(&standard).unwrap();
    assert!(e.violation >= 1.0);
    assert_eq!(e.violated, vec!["min_liftoff_car_kmh".to_string()]);
    // Beyond the grid (100 km/h) extra speeds at the grid step are checked.
    let beyond = HumpProblem::with_presets(HumpSettings {
        speeds_kmh: vec![5.0, 10.0],
        constraints: Constraints {
            min_liftoff_car_kmh: Some(car_lift + 6.0),
            ..Constraints::default()
        },
        ..HumpSettings::default()
    })
    .unwrap();
    assert!(beyond.evaluate_profile(&standard).unwrap().violation >= 1.0);
}

#[test]
fn invalid_settings_are_errors_not_panics() {
    assert!(Ga::new(GaSettings {
        nind: 1,
        ..GaSettings::default()
    })
    .is_err());
    assert!(Ga::new(GaSettings {
        ggap: 0.0,
        ..GaSettings::default()
    })
    .is_err());
    assert!(De::new(DeSettings {
        np: 3,
        ..DeSettings::default()
    })
    .is_err());
    for s in [
        HumpSettings {
            weights: [0.0; 4],
            ..HumpSettings::default()
        },
        HumpSettings {
            length_bounds_m: (0.0, 6.0),
            ..HumpSettings::default()
        },
        HumpSettings {
            speeds_kmh: vec![],
            ..HumpSettings::default()
        },
    ] {
        assert!(s.validate().is_err());
    }
    let problem = HumpProblem::with_presets(HumpSettings::default()).unwrap();
    assert!(problem.evaluate(&[0.1, 0.2]).is_err());
    assert!(serde_json::from_str::<Chromosome>("\"01x\"").is_err());
}

#[test]
fn saved_run_round_trips_and_resumes_exactly() {
    use hump::optim::saved::SavedRun;
    let p = sphere();
    let ga = GaSettings {
        maxgen: 20,
        preci: 20,
        ..GaSettings::default()
    };
    let mut whole = SavedRun::new_ga(HumpSettings::default(), ga.clone(), &p, 77).unwrap();
    whole.run(&p, None, &mut []).unwrap();
    let mut part = SavedRun::new_ga(HumpSettings::default(), ga, &p, 77).unwrap();
    part.run(&p, Some(7), &mut []).unwrap();
    assert_eq!(part.generation(), 7);
    let text = serde_json::to_string(&part).unwrap();
    let mut back: SavedRun = serde_json::from_str(&text).unwrap();
    back.run(&p, None, &mut []).unwrap();
    assert_eq!(back, whole);
}

#[cfg(feature = "cli")]
#[test]
fn cli_optimize_json_keys_and_resume() {
    use std::process::Command;
    let exe = env!("CARGO_BIN_EXE_hump");
    let dir = std::env::temp_dir().join(format!("hump-optim-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let state = dir.join("state.json");
    let base = [
        "optimize",
        "--weights",
        "1,1,1,1",
        "--population",
        "8",
        "--generations",
        "6",
        "--seed",
        "5",
        "--speeds",
        "10:60:10",
        "--log-every",
        "0",
        "--json",
    ];
    let whole = Command::new(exe).args(base).output().unwrap();
    assert!(whole.status.success());
    let v: serde_json::Value = serde_json::from_slice(&whole.stdout).unwrap();
    for key in [
        "coefficients_m",
        "length_m",
        "objective",
        "liftoff_speed_kmh",
        "history",
        "seed",
        "evaluations",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    assert_eq!(v["seed"], 5);
    assert_eq!(v["evaluations"], 8 + 6 * 7);
    assert_eq!(v["history"].as_array().unwrap().len(), 7);
    assert!(v["liftoff_speed_kmh"].get("truck").is_some());
    let s = state.to_str().unwrap();
    let part = Command::new(exe)
        .args(base)
        .args(["--stop-after", "2", "--save-state", s])
        .output()
        .unwrap();
    assert!(part.status.success());
    let resumed = Command::new(exe)
        .args(["optimize", "--resume", s, "--log-every", "0", "--json"])
        .output()
        .unwrap();
    assert!(resumed.status.success());
    assert_eq!(resumed.stdout, whole.stdout);
    let bad = Command::new(exe)
        .args(["optimize", "--weights", "1,x,1,1"])
        .output()
        .unwrap();
    assert_eq!(bad.status.code(), Some(2));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn objective_is_even_in_the_coefficients() {
    // The model is linear and p(v) is a peak of |acceleration|: a and −a give the same f.
    let problem = HumpProblem::with_presets(HumpSettings::default()).unwrap();
    let x = [0.06, 0.01, -0.004, 0.002, 0.001, 5.0];
    let y = [-0.06, -0.01, 0.004, -0.002, -0.001, 5.0];
    let (a, b) = (
        problem.evaluate(&x).unwrap().objective,
        problem.evaluate(&y).unwrap().objective,
    );
    assert!((a - b).abs() < 1e-9 * a, "{a} vs {b}");
}

#[test]
fn runs_on_two_threads_equal_runs_on_one() {
    // Evaluations are pure and a batch keeps its order, so GA and DE runs are identical
    // whatever the number of threads.
    let one = HumpProblem::with_presets(HumpSettings::default()).unwrap();
    let two = one.clone().with_threads(2);
    assert_eq!(two.thread_count(), 2);
    let ga = Ga::new(GaSettings {
        maxgen: 4,
        ..GaSettings::default()
    })
    .unwrap();
    let a = run(&ga, &one, ga.init(&one, 3).unwrap(), &mut []).unwrap();
    let b = run(&ga, &two, ga.init(&two, 3).unwrap(), &mut []).unwrap();
    assert_eq!(
        serde_json::to_string(&a).unwrap(),
        serde_json::to_string(&b).unwrap()
    );
    let de = De::new(DeSettings {
        maxgen: 3,
        ..DeSettings::default()
    })
    .unwrap();
    let a = run(&de, &one, de.init(&one, 3).unwrap(), &mut []).unwrap();
    let b = run(&de, &two, de.init(&two, 3).unwrap(), &mut []).unwrap();
    assert_eq!(
        serde_json::to_string(&a).unwrap(),
        serde_json::to_string(&b).unwrap()
    );
}

#[test]
fn a_saved_run_with_no_feasible_member_round_trips_through_json() {
    // A generation without a feasible member has a NaN mean; JSON has no NaN, so it is written
    // as null and read back as NaN (before, --resume could not read such a state).
    let mut problem_sphere = sphere();
    problem_sphere.x0_at_least = Some(1e9); // nothing is ever feasible
    let ga = small_ga(2);
    let s = run(
        &ga,
        &problem_sphere,
        ga.init(&problem_sphere, 9).unwrap(),
        &mut [],
    )
    .unwrap();
    assert!(s.history.iter().all(|r| r.mean_feasible_objective.is_nan()));
    let text = serde_json::to_string(&s).unwrap();
    assert!(text.contains("\"mean_feasible_objective\":null"));
    let back: GaState = serde_json::from_str(&text).unwrap();
    assert!(back
        .history
        .iter()
        .all(|r| r.mean_feasible_objective.is_nan()));
    assert_eq!(serde_json::to_string(&back).unwrap(), text);
}
