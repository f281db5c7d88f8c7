//! Named vehicles with the source and standing of every value (docs/REFERENCE_DATA.md):
//! **\[V\]** seen in a public source (named), **\[V-code\]** seen in public code that does not
//! name its original, **\[R\]** recalled from the literature, **\[E\]** an engineering estimate
//! (its basis is given).
//!
//! ```
//! use hump::model::{presets, Vehicle};
//! let names: Vec<_> = presets().iter().map(|p| p.name).collect();
//! assert_eq!(&names[..3], &["car", "truck", "truck-estimate"]);
//! let bus = Vehicle::preset("bus").unwrap();
//! assert_eq!(bus.kind(), "car"); // a bus is a 5-DOF plane model whose "seat" is at the rear
//! ```

use serde::Serialize;

use super::{HalfCar, HalfTruck, Vehicle};
use crate::error::{Error, Result};

/// A named vehicle.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct VehiclePreset {
    /// Identifier on the command line, in links and in the page's pickers, e.g. `fire-engine`.
    pub name: &'static str,
    /// One line: what it is and where the values come from.
    pub title: &'static str,
    /// Who sits on the model's "seat" (the rider whose acceleration is the comfort figure).
    pub rider: &'static str,
    /// The values.
    pub vehicle: Vehicle,
    /// The standing of every value, by key (every key of the vehicle's kind, once).
    pub standing: &'static [(&'static str, &'static str)],
}

impl VehiclePreset {
    /// The standing of one value ("" when the key is unknown).
    pub fn standing(&self, key: &str) -> &'static str {
        self.standing
            .iter()
            .find(|(k, _)| *k == key)
            .map_or("", |(_, s)| s)
    }
}

/// Every vehicle preset, in the order the page and `hump vehicle --list` show them.
pub fn presets() -> Vec<VehiclePreset> {
    vec![
        VehiclePreset {
            name: "car",
            title: "Passenger car, 5-DOF half car with the driver's seat (half-car benchmark of the active-suspension literature)",
            rider: "driver",
            vehicle: Vehicle::Car(car()),
            standing: CAR_STANDING,
        },
        VehiclePreset {
            name: "truck",
            title: "Laden two-axle tipper truck, 18.1 t, cab on mounts, air-suspended driver's seat (Simeon et al. 1994 planar truck, loading area merged into the chassis)",
            rider: "driver",
            vehicle: Vehicle::Truck(truck()),
            standing: TRUCK_STANDING,
        },
        VehiclePreset {
            name: "truck-estimate",
            title: "The earlier 12 t truck built from target frequencies only (seat, cab and body stacked near 2 Hz); kept so that earlier figures and links reproduce",
            rider: "driver",
            vehicle: Vehicle::Truck(truck_estimate()),
            standing: TRUCK_ESTIMATE_STANDING,
        },
        VehiclePreset {
            name: "bus",
            title: "12 m city bus on air suspension, 15.6 t; the rider is a passenger on the rear bench, 2.5 m behind the rear axle",
            rider: "rear passenger",
            vehicle: Vehicle::Car(bus()),
            standing: BUS_STANDING,
        },
        VehiclePreset {
            name: "bus-driver",
            title: "The same city bus; the rider is the driver on an air-suspended seat 1 m ahead of the front axle",
            rider: "driver",
            vehicle: Vehicle::Car(bus_driver()),
            standing: BUS_DRIVER_STANDING,
        },
        VehiclePreset {
            name: "van",
            title: "3.5 t panel delivery van (Sprinter/Transit class), laden to 3.4 t; the rider is the driver",
            rider: "driver",
            vehicle: Vehicle::Car(van()),
            standing: VAN_STANDING,
        },
        VehiclePreset {
            name: "ambulance",
            title: "Type III box ambulance on a 158 in cutaway chassis, 6.2 t; the rider is the patient on the cot, 0.4 m behind the rear axle",
            rider: "patient",
            vehicle: Vehicle::Car(ambulance()),
            standing: AMBULANCE_STANDING,
        },
        VehiclePreset {
            name: "fire-engine",
            title: "Fire engine (pumper), 19 t, on a 180 in wheelbase, crew cab on rubber isolators, air-suspended driver's seat",
            rider: "driver",
            vehicle: Vehicle::Truck(fire_engine()),
            standing: FIRE_ENGINE_STANDING,
        },
        VehiclePreset {
            name: "paper-car",
            title: "The paper's car, recovered: `car` with 14 parameters calibrated to the paper's Table 5 lift-off speeds (58 / 51 / 83 km/h; Case III met, I and II 2.9 and 2.6 km/h off, docs/paper-vehicles.md)",
            rider: "driver",
            vehicle: Vehicle::Car(paper_car()),
            standing: PAPER_CAR_STANDING,
        },
        VehiclePreset {
            name: "paper-truck",
            title: "The paper's truck, recovered: `truck` with 10 parameters calibrated to the paper's Table 5 lift-off speeds (52 / 51 / 101 km/h, each met within 1.3 km/h, docs/paper-vehicles.md)",
            rider: "driver",
            vehicle: Vehicle::Truck(paper_truck()),
            standing: PAPER_TRUCK_STANDING,
        },
    ]
}

/// The `car` preset.
pub(crate) fn car() -> HalfCar {
    HalfCar {
        m_s: 80.0,
        k_d: 50_500.0,
        c_d: 1000.0,
        b3: 0.3,
        m_b: 690.0,
        i_b: 1222.0,
        b1: 1.3,
        b2: 1.5,
        k_sf: 17_000.0,
        c_sf: 1500.0,
        k_sr: 22_000.0,
        c_sr: 1500.0,
        m_wf: 40.0,
        m_wr: 45.0,
        k_tf: 200_000.0,
        c_tf: 0.0,
        k_tr: 200_000.0,
        c_tr: 0.0,
        h_gc: 0.15,
        seat_bump: 0.03,
        seat_rebound: 0.05,
        k_stop_seat: 500_000.0,
        c_stop_seat: 1500.0,
        front_bump: 0.08,
        front_rebound: 0.09,
        k_stop_front: 300_000.0,
        c_stop_front: 900.0,
        rear_bump: 0.08,
        rear_rebound: 0.1,
        k_stop_rear: 300_000.0,
        c_stop_rear: 900.0,
        tire_radius: 0.3,
        contact_length: 0.12,
    }
}

const CAR_STANDING: &[(&str, &str)] = &[
    ("m_s", "[E] driver ~75 kg plus seat share"),
    ("k_d", "[E] seat mode ≈ 4 Hz (foam seat resonance ≈ 4 Hz [V], Zhang et al.)"),
    ("c_d", "[E] ζ ≈ 0.25"),
    ("b3", "[E]"),
    ("m_b", "[V-code] half-car benchmark of the active-suspension literature"),
    ("i_b", "[V-code] same benchmark"),
    ("b1", "[V-code] same benchmark"),
    ("b2", "[V-code] same benchmark"),
    ("k_sf", "[V-code] same benchmark (a variant has 18 000)"),
    ("c_sf", "[V-code] same benchmark (a variant has 1000)"),
    ("k_sr", "[V-code] same benchmark"),
    ("c_sr", "[V-code] same benchmark"),
    ("m_wf", "[V-code] same benchmark"),
    ("m_wr", "[V-code] same benchmark"),
    ("k_tf", "[V-code] same benchmark"),
    ("c_tf", "not given by the source (0)"),
    ("k_tr", "[V-code] same benchmark"),
    ("c_tr", "not given by the source (0)"),
    ("h_gc", "[E] typical 0.13–0.16 m"),
    ("seat_bump", "[E] foam cushion compressed through to the seat pan, 30 mm beyond its 15.5 mm static deflection"),
    ("seat_rebound", "[E] no top stop: the driver leaves the cushion at 15.5 mm and the lap belt catches at about 50 mm"),
    ("k_stop_seat", "[E] seat pan through the compressed foam (about 10 × k_d)"),
    ("c_stop_seat", "[E] elastomer, c ≈ 0.003 k"),
    ("front_bump", "[R] wheel travel of road cars 150–200 mm in all; Project Chrono's ADAMS/Car-derived stops [V-code]"),
    ("front_rebound", "[R] same"),
    ("k_stop_front", "[V-code] Project Chrono's ADAMS/Car bump-stop table, 100–500 N/mm a corner, linearised for the axle"),
    ("c_stop_front", "[E] elastomer, c ≈ 0.003 k"),
    ("rear_bump", "[R] as the front"),
    ("rear_rebound", "[R] as the front"),
    ("k_stop_rear", "[V-code] as the front"),
    ("c_stop_rear", "[E] elastomer, c ≈ 0.003 k"),
    ("tire_radius", "[E] a 195/65 R15 tire is about 0.32 m unloaded; 0.30 m loaded"),
    ("contact_length", "[E] 0.10–0.15 m (REFERENCE_DATA.md 5)"),
];

/// The `truck` preset.
pub(crate) fn truck() -> HalfTruck {
    HalfTruck {
        m_s: 90.0,
        k_d: 6005.0,
        c_d: 588.0,
        s: 0.0,
        m_c: 1100.0,
        i_c: 948.0,
        k_cf: 135_700.0,
        c_cf: 12_218.0,
        k_cr: 135_700.0,
        c_cr: 12_218.0,
        c1: 0.9,
        c2: 0.8,
        e: 3.8721,
        m_b: 14_850.0,
        i_b: 52_825.0,
        b1: 3.5721,
        b2: 0.9279,
        k_sf: 271_100.0,
        c_sf: 38_537.0,
        k_sr: 824_700.0,
        c_sr: 21_593.0,
        m_wf: 600.0,
        m_wr: 1450.0,
        k_tf: 2_200_000.0,
        c_tf: 300.0,
        k_tr: 4_400_000.0,
        c_tr: 600.0,
        h_gc: 0.3,
        seat_bump: 0.05,
        seat_rebound: 0.05,
        k_stop_seat: 300_000.0,
        c_stop_seat: 1000.0,
        front_bump: 0.08,
        front_rebound: 0.08,
        k_stop_front: 1_400_000.0,
        c_stop_front: 4000.0,
        rear_bump: 0.08,
        rear_rebound: 0.1,
        k_stop_rear: 4_100_000.0,
        c_stop_rear: 12_000.0,
        tire_radius: 0.5,
        contact_length: 0.22,
    }
}

const TRUCK_STANDING: &[(&str, &str)] = &[
    ("m_s", "[E] driver's share carried by the seat (≈ 64 kg) plus the suspended seat top (≈ 25 kg)"),
    ("k_d", "[E] air seat at 1.3 Hz: passive seats cannot isolate below about 1.1 Hz [V, Sage 2024]; air seats are tuned to 1.0–1.5 Hz [R]"),
    ("c_d", "[E] ζ 0.4, the range in which seats pass the ISO 7096 damping test [R]"),
    ("s", "[E] driver at the cab CG, over the front axle of a cab-over"),
    ("m_c", "[V-code] Simeon et al. 1994 (Eich-Soellner & Führer 1998 test problem, public transcription): cab m4"),
    ("i_c", "[V-code] same: cab l4"),
    ("k_cf", "[V-code] same: front cab mount k42"),
    ("c_cf", "[V-code] same: d42"),
    ("k_cr", "[V-code] same: rear cab mount k24"),
    ("c_cr", "[V-code] same: d24"),
    ("c1", "[V-code] same: b42"),
    ("c2", "[V-code] same: −b24"),
    ("e", "[V-code] same: cab CG at chassis x = 2.74 m, measured from the merged body's CG (−1.1321 m) [E]"),
    ("m_b", "[V-code] same: chassis m2 3335 + loading area m5 11 515, merged rigidly [E]"),
    ("i_b", "[V-code] same: l2 + l5 + the parallel-axis terms about the merged CG [E]"),
    ("b1", "[V-code] same: front axle a23 = 2.44 m from the chassis CG; merged CG [E]"),
    ("b2", "[V-code] same: rear axle a12 = −2.06 m; merged CG [E] (loading-area CG at −1.46 m, its static equilibrium)"),
    ("k_sf", "[V-code] same: k23"),
    ("c_sf", "[V-code] same: d23"),
    ("k_sr", "[V-code] same: k12"),
    ("c_sr", "[V-code] same: d12"),
    ("m_wf", "[V-code] same: front wheel m3"),
    ("m_wr", "[V-code] same: rear wheel m1"),
    ("k_tf", "[V-code] same: k30"),
    ("c_tf", "[V-code] same: d30"),
    ("k_tr", "[V-code] same: k10"),
    ("c_tr", "[V-code] same: d10"),
    ("h_gc", "[E] the model's wheel centres are 0.50 m and its suspension points 0.66 m above the road; tanks and cross-members lower"),
    ("seat_bump", "[R] half of the ≈ 100 mm stroke of truck air seats (Grammer MSG 90.6/95 class); they re-level to mid-stroke"),
    ("seat_rebound", "[R] same"),
    ("k_stop_seat", "[E] rubber end buffers [V: Grammer MSG45 manual], sized to stop a 1 m/s bottoming in 15–20 mm"),
    ("c_stop_seat", "[E] same"),
    ("front_bump", "[V-code] Project Chrono's two-axle truck leaf axle, ±0.08 m"),
    ("front_rebound", "[V-code] same"),
    ("k_stop_front", "[E] 5 × k_sf (a leaf spring is stiff already)"),
    ("c_stop_front", "[E] elastomer, c ≈ 0.003 k"),
    ("rear_bump", "[V-code] Project Chrono's two-axle truck leaf axle, ±0.08 m, as the front"),
    ("rear_rebound", "[E] 0.10 m: a laden axle sits lower, with more room to extend"),
    ("k_stop_rear", "[E] 5 × k_sr"),
    ("c_stop_rear", "[E] elastomer, c ≈ 0.003 k"),
    ("tire_radius", "[V-code] the model's equilibrium wheel-centre height, 0.50 m"),
    ("contact_length", "[E] 2√(R₀δ) at the static load: 0.21 m front, 0.25 m rear"),
];

/// The `truck-estimate` preset: the `truck` preset of the project until 2026-12-16, built from
/// target frequencies (REFERENCE_DATA.md 2b); its model values stay as they were.
pub(crate) fn truck_estimate() -> HalfTruck {
    HalfTruck {
        m_s: 100.0,
        k_d: 15_800.0,
        c_d: 750.0,
        s: 0.4,
        m_c: 1000.0,
        i_c: 750.0,
        k_cf: 80_000.0,
        c_cf: 3000.0,
        k_cr: 80_000.0,
        c_cr: 3000.0,
        c1: 0.8,
        c2: 0.8,
        e: 2.7,
        m_b: 9500.0,
        i_b: 40_000.0,
        b1: 2.6,
        b2: 1.6,
        k_sf: 600_000.0,
        c_sf: 20_000.0,
        k_sr: 750_000.0,
        c_sr: 25_000.0,
        m_wf: 550.0,
        m_wr: 800.0,
        k_tf: 1_750_000.0,
        c_tf: 5000.0,
        k_tr: 3_500_000.0,
        c_tr: 10_000.0,
        h_gc: 0.25,
        // It had no travel limits or tire geometry of its own: the truck's.
        ..truck()
    }
}

const TRUCK_ESTIMATE_STANDING: &[(&str, &str)] = &[
    ("m_s", "[E] air seat"),
    ("k_d", "[E] seat ≈ 2 Hz"),
    ("c_d", "[E] ζ ≈ 0.3"),
    ("s", "[E]"),
    ("m_c", "[E] 2.2 m × 2 m box"),
    ("i_c", "[E] 2.2 m × 2 m box"),
    ("k_cf", "[E] cab ≈ 2 Hz"),
    ("c_cf", "[E] ζ ≈ 0.24"),
    ("k_cr", "[E] cab ≈ 2 Hz"),
    ("c_cr", "[E] ζ ≈ 0.24"),
    ("c1", "[E]"),
    ("c2", "[E]"),
    ("e", "[E] cab-over, just ahead of the front axle"),
    ("m_b", "[E] GVW ≈ 12 t"),
    ("i_b", "[E]"),
    ("b1", "[E]"),
    ("b2", "[E] wheelbase 4.2 m"),
    ("k_sf", "[E] ≈ 1.8 Hz"),
    ("c_sf", "[E] ζ ≈ 0.2"),
    ("k_sr", "[E] ≈ 1.8 Hz"),
    ("c_sr", "[E] ζ ≈ 0.2"),
    ("m_wf", "[V] D. Cantero, VBI-2D example input"),
    ("m_wr", "[V] same source"),
    ("k_tf", "[V] same source"),
    ("c_tf", "[V] same source"),
    ("k_tr", "[V] same source, mapped to a dual-tire axle [E]"),
    ("c_tr", "[V] same source"),
    ("h_gc", "[E]"),
    ("seat_bump", "[E] as `truck` (this set had none)"),
    ("seat_rebound", "[E] as `truck` (this set had none)"),
    ("k_stop_seat", "[E] as `truck` (this set had none)"),
    ("c_stop_seat", "[E] as `truck` (this set had none)"),
    ("front_bump", "[E] as `truck` (this set had none)"),
    ("front_rebound", "[E] as `truck` (this set had none)"),
    ("k_stop_front", "[E] as `truck` (this set had none)"),
    ("c_stop_front", "[E] as `truck` (this set had none)"),
    ("rear_bump", "[E] as `truck` (this set had none)"),
    ("rear_rebound", "[E] as `truck` (this set had none)"),
    ("k_stop_rear", "[E] as `truck` (this set had none)"),
    ("c_stop_rear", "[E] as `truck` (this set had none)"),
    ("tire_radius", "[E] as `truck` (this set had none)"),
    ("contact_length", "[E] as `truck` (this set had none)"),
];

/// The `bus` preset.
pub(crate) fn bus() -> HalfCar {
    HalfCar {
        m_s: 70.0,
        k_d: 55_961.0,
        c_d: 1188.0,
        b3: -5.5,
        m_b: 13_598.0,
        i_b: 101_640.0,
        b1: 2.7617,
        b2: 3.0383,
        k_sf: 340_300.0,
        c_sf: 24_620.0,
        k_sr: 368_100.0,
        c_sr: 24_410.0,
        m_wf: 700.0,
        m_wr: 1300.0,
        k_tf: 2_000_000.0,
        c_tf: 4000.0,
        k_tr: 4_000_000.0,
        c_tr: 8000.0,
        h_gc: 0.22,
        seat_bump: 0.02,
        seat_rebound: 0.1,
        k_stop_seat: 1_000_000.0,
        c_stop_seat: 3000.0,
        front_bump: 0.08,
        front_rebound: 0.08,
        k_stop_front: 3_400_000.0,
        c_stop_front: 10_000.0,
        rear_bump: 0.08,
        rear_rebound: 0.08,
        k_stop_rear: 3_700_000.0,
        c_stop_rear: 11_000.0,
        tire_radius: 0.45,
        contact_length: 0.22,
    }
}

const BUS_STANDING: &[(&str, &str)] = &[
    ("m_s", "[E] the share of a 75 kg passenger carried by the seat"),
    ("k_d", "[E] rigid frame and thin foam, ≈ 4.5 Hz (cushion seats ≈ 4 Hz [V])"),
    ("c_d", "[E] ζ 0.3"),
    ("b3", "[E] rear bench 2.5 m behind the rear axle (rear overhang 3.3–3.5 m)"),
    ("m_b", "[V-code] a public vehicle configuration of a 12 m city bus (15 598 kg, pitch inertia 118 722 kg·m², CG 2.891 m behind the front axle, wheelbase 5.80 m), less the axles [E]"),
    ("i_b", "[V-code] same, less the axles' parallel-axis parts, about the sprung CG [E]"),
    ("b1", "[V-code] same, the sprung CG with the axles' masses at the axles [E]; the front axle then carries 7.8 t, high for a rear-engined bus"),
    ("b2", "[V-code] same"),
    ("k_sf", "[E] air suspension at 1.10 Hz on the front's 7124 kg; coaches ≈ 1 Hz [V, AutoSpeed 2015]"),
    ("c_sf", "[E] ζ 0.25"),
    ("k_sr", "[E] 1.20 Hz on the rear's 6474 kg (rear slightly stiffer, Olley)"),
    ("c_sr", "[E] ζ 0.25"),
    ("m_wf", "[E] steer axle, wheels and brakes, 500–700 kg [R]"),
    ("m_wr", "[E] drive axle with twin wheels, 1000–1500 kg [R]"),
    ("k_tf", "[E] 2 × 1.0 MN/m, 22.5\" radial tires (Simeon: 1.1 MN/m a tire [V-code])"),
    ("c_tf", "[E] order of D. Cantero's VBI-2D input [V]"),
    ("k_tr", "[E] 4 tires"),
    ("c_tr", "[E] same"),
    ("h_gc", "[E] low-floor city bus, underbody between the axles"),
    ("seat_bump", "[E] thin shell-seat foam through to the frame"),
    ("seat_rebound", "[E] unbelted: the passenger leaves the cushion at its 12 mm static deflection and nothing holds him within 0.10 m"),
    ("k_stop_seat", "[E] the seat frame"),
    ("c_stop_seat", "[E] c ≈ 0.003 k"),
    ("front_bump", "[V-code] Project Chrono's city bus: ±0.10 m; air-suspended buses 70–90 mm [R]"),
    ("front_rebound", "[V-code] same"),
    ("k_stop_front", "[E] rubber stop inside the air spring, 10 × k_sf"),
    ("c_stop_front", "[E] elastomer, c ≈ 0.003 k"),
    ("rear_bump", "[V-code] same as the front"),
    ("rear_rebound", "[V-code] same"),
    ("k_stop_rear", "[E] 10 × k_sr"),
    ("c_stop_rear", "[E] elastomer, c ≈ 0.003 k"),
    ("tire_radius", "[E] 275/70 R22.5 at the static load"),
    ("contact_length", "[E] 2√(R₀δ): 0.27 m front (overloaded tires), 0.19 m rear"),
];

/// The `bus-driver` preset.
pub(crate) fn bus_driver() -> HalfCar {
    // The same bus; only the rider and the seat differ.
    HalfCar {
        m_s: 90.0,
        k_d: 6005.0,
        c_d: 588.0,
        b3: 3.7617,
        seat_bump: 0.05,
        seat_rebound: 0.05,
        k_stop_seat: 300_000.0,
        c_stop_seat: 1000.0,
        ..bus()
    }
}

const BUS_DRIVER_STANDING: &[(&str, &str)] = &[
    ("m_s", "[E] as `truck`'s air seat"),
    ("k_d", "[E] air seat at 1.3 Hz, as `truck`"),
    ("c_d", "[E] ζ 0.4, as `truck`"),
    ("b3", "[E] driver beside the front door, 1 m ahead of the front axle"),
    ("m_b", "[V-code] a public vehicle configuration of a 12 m city bus (15 598 kg, pitch inertia 118 722 kg·m², CG 2.891 m behind the front axle, wheelbase 5.80 m), less the axles [E]"),
    ("i_b", "[V-code] same, less the axles' parallel-axis parts, about the sprung CG [E]"),
    ("b1", "[V-code] same, the sprung CG with the axles' masses at the axles [E]; the front axle then carries 7.8 t, high for a rear-engined bus"),
    ("b2", "[V-code] same"),
    ("k_sf", "[E] air suspension at 1.10 Hz on the front's 7124 kg; coaches ≈ 1 Hz [V, AutoSpeed 2015]"),
    ("c_sf", "[E] ζ 0.25"),
    ("k_sr", "[E] 1.20 Hz on the rear's 6474 kg (rear slightly stiffer, Olley)"),
    ("c_sr", "[E] ζ 0.25"),
    ("m_wf", "[E] steer axle, wheels and brakes, 500–700 kg [R]"),
    ("m_wr", "[E] drive axle with twin wheels, 1000–1500 kg [R]"),
    ("k_tf", "[E] 2 × 1.0 MN/m, 22.5\" radial tires (Simeon: 1.1 MN/m a tire [V-code])"),
    ("c_tf", "[E] order of D. Cantero's VBI-2D input [V]"),
    ("k_tr", "[E] 4 tires"),
    ("c_tr", "[E] same"),
    ("h_gc", "[E] low-floor city bus, underbody between the axles"),
    ("seat_bump", "[R] as `truck`'s air seat"),
    ("seat_rebound", "[R] same"),
    ("k_stop_seat", "[E] as `truck`'s air seat"),
    ("c_stop_seat", "[E] same"),
    ("front_bump", "[V-code] Project Chrono's city bus: ±0.10 m; air-suspended buses 70–90 mm [R]"),
    ("front_rebound", "[V-code] same"),
    ("k_stop_front", "[E] rubber stop inside the air spring, 10 × k_sf"),
    ("c_stop_front", "[E] elastomer, c ≈ 0.003 k"),
    ("rear_bump", "[V-code] same as the front"),
    ("rear_rebound", "[V-code] same"),
    ("k_stop_rear", "[E] 10 × k_sr"),
    ("c_stop_rear", "[E] elastomer, c ≈ 0.003 k"),
    ("tire_radius", "[E] 275/70 R22.5 at the static load"),
    ("contact_length", "[E] 2√(R₀δ): 0.27 m front (overloaded tires), 0.19 m rear"),
];

/// The `van` preset.
pub(crate) fn van() -> HalfCar {
    HalfCar {
        m_s: 80.0,
        k_d: 50_500.0,
        c_d: 1010.0,
        b3: 1.576,
        m_b: 3090.0,
        i_b: 9170.0,
        b1: 2.0756,
        b2: 1.5894,
        k_sf: 89_400.0,
        c_sf: 5470.0,
        k_sr: 176_900.0,
        c_sr: 8800.0,
        m_wf: 110.0,
        m_wr: 200.0,
        k_tf: 600_000.0,
        c_tf: 0.0,
        k_tr: 600_000.0,
        c_tr: 0.0,
        h_gc: 0.18,
        seat_bump: 0.03,
        seat_rebound: 0.05,
        k_stop_seat: 500_000.0,
        c_stop_seat: 1500.0,
        front_bump: 0.07,
        front_rebound: 0.09,
        k_stop_front: 900_000.0,
        c_stop_front: 2700.0,
        rear_bump: 0.06,
        rear_rebound: 0.1,
        k_stop_rear: 1_800_000.0,
        c_stop_rear: 5300.0,
        tire_radius: 0.33,
        contact_length: 0.18,
    }
}

const VAN_STANDING: &[(&str, &str)] = &[
    ("m_s", "[E] driver on a foam seat, as `car`"),
    ("k_d", "[E] 4.0 Hz (foam seats ≈ 4 Hz [V])"),
    ("c_d", "[E] ζ 0.25"),
    ("b3", "[E] driver's H-point 0.5 m behind the front axle"),
    ("m_b", "[E] 3400 kg laden, less the axles"),
    (
        "i_b",
        "[E] dynamic index 0.9 (radius of gyration 1.72 m ≈ 0.29 × the 5.9 m length)",
    ),
    (
        "b1",
        "[E] lever rule on the sprung axle shares 1340 / 1750 kg; wheelbase 3.665 m [R]",
    ),
    ("b2", "[E] same"),
    ("k_sf", "[E] 1.3 Hz on 1340 kg"),
    ("c_sf", "[E] ζ 0.25"),
    (
        "k_sr",
        "[E] 1.6 Hz on 1750 kg (leaf-sprung rigid axle, stiff for payload)",
    ),
    ("c_sr", "[E] ζ 0.25"),
    ("m_wf", "[E] independent front, two wheels"),
    ("m_wr", "[E] rigid rear axle, single tires"),
    ("k_tf", "[E] 2 × 300 kN/m, 235/65 R16C at 4.5–5 bar [R]"),
    ("c_tf", "[E] 0, as `car`"),
    ("k_tr", "[E] same"),
    ("c_tr", "[E] 0, as `car`"),
    ("h_gc", "[R] vans 0.17–0.19 m"),
    ("seat_bump", "[E] as `car`"),
    ("seat_rebound", "[E] as `car`: the lap belt"),
    ("k_stop_seat", "[E] as `car`"),
    ("c_stop_seat", "[E] as `car`"),
    ("front_bump", "[E] light-commercial jounce travel"),
    ("front_rebound", "[E]"),
    ("k_stop_front", "[E] 10 × k_sf"),
    ("c_stop_front", "[E] c ≈ 0.003 k"),
    ("rear_bump", "[E] a laden leaf axle sits low"),
    ("rear_rebound", "[E]"),
    ("k_stop_rear", "[E] 10 × k_sr"),
    ("c_stop_rear", "[E] c ≈ 0.003 k"),
    ("tire_radius", "[E] 235/65 R16C at the static load"),
    ("contact_length", "[E] 2√(R₀δ) ≈ 0.19–0.21 m"),
];

/// The `ambulance` preset.
pub(crate) fn ambulance() -> HalfCar {
    HalfCar {
        m_s: 110.0,
        k_d: 108_600.0,
        c_d: 1380.0,
        b3: -1.882,
        m_b: 5470.0,
        i_b: 20_520.0,
        b1: 2.5312,
        b2: 1.482,
        k_sf: 156_300.0,
        c_sf: 8880.0,
        k_sr: 441_300.0,
        c_sr: 19_510.0,
        m_wf: 180.0,
        m_wr: 450.0,
        k_tf: 700_000.0,
        c_tf: 0.0,
        k_tr: 1_400_000.0,
        c_tr: 0.0,
        h_gc: 0.2,
        seat_bump: 0.03,
        seat_rebound: 0.05,
        k_stop_seat: 1_100_000.0,
        c_stop_seat: 3300.0,
        front_bump: 0.07,
        front_rebound: 0.08,
        k_stop_front: 1_600_000.0,
        c_stop_front: 4700.0,
        rear_bump: 0.06,
        rear_rebound: 0.09,
        k_stop_rear: 4_400_000.0,
        c_stop_rear: 13_000.0,
        tire_radius: 0.34,
        contact_length: 0.2,
    }
}

const AMBULANCE_STANDING: &[(&str, &str)] = &[
    ("m_s", "[E] patient 80 kg + cot top and mattress ≈ 30 kg"),
    ("k_d", "[E] 5 Hz: a recumbent body on a cot is stiffer than a seated one (4–8 Hz)"),
    ("c_d", "[E] ζ 0.2"),
    ("b3", "[E] the patient's torso 0.4 m behind the rear axle"),
    ("m_b", "[E] 6100 kg less the axles"),
    ("i_b", "[E] dynamic index 1.0 (cab forward, box aft)"),
    ("b1", "[E] lever rule on the sprung shares 2020 / 3450 kg; wheelbase 158 in = 4.013 m [V, Portland (Maine) fire department trials, 1998]"),
    ("b2", "[E] same"),
    ("k_sf", "[E] 1.4 Hz, coil-sprung twin-I-beam front"),
    ("c_sf", "[E] ζ 0.25"),
    ("k_sr", "[E] 1.8 Hz, leaf rear with dual wheels (ambulances ride hard at the rear)"),
    ("c_sr", "[E] ζ 0.25"),
    ("m_wf", "[E] twin I-beam with wheels"),
    ("m_wr", "[E] dual-wheel axle"),
    ("k_tf", "[E] 2 × 350 kN/m (LT225/75 R16E)"),
    ("c_tf", "[E] 0"),
    ("k_tr", "[E] 4 tires"),
    ("c_tr", "[E] 0"),
    ("h_gc", "[E] cutaway chassis on 16 in wheels"),
    ("seat_bump", "[E] the mattress bottoms on the cot"),
    ("seat_rebound", "[E] the patient leaves the mattress at its 10 mm static deflection; the straps catch at about 50 mm"),
    ("k_stop_seat", "[E] the cot frame"),
    ("c_stop_seat", "[E] c ≈ 0.003 k"),
    ("front_bump", "[E]"),
    ("front_rebound", "[E]"),
    ("k_stop_front", "[E] 10 × k_sf"),
    ("c_stop_front", "[E] c ≈ 0.003 k"),
    ("rear_bump", "[E] the laden box sits near the jounce bumpers"),
    ("rear_rebound", "[E]"),
    ("k_stop_rear", "[E] 10 × k_sr"),
    ("c_stop_rear", "[E] c ≈ 0.003 k"),
    ("tire_radius", "[E] LT225/75 R16 at the static load"),
    ("contact_length", "[E] 2√(R₀δ)"),
];

/// The `fire-engine` preset.
pub(crate) fn fire_engine() -> HalfTruck {
    HalfTruck {
        m_s: 90.0,
        k_d: 6005.0,
        c_d: 588.0,
        s: 0.6,
        m_c: 2600.0,
        i_c: 2400.0,
        k_cf: 2_112_000.0,
        c_cf: 11_200.0,
        k_cr: 1_584_000.0,
        c_cr: 8400.0,
        c1: 0.9,
        c2: 1.2,
        e: 2.3486,
        m_b: 14_100.0,
        i_b: 58_900.0,
        b1: 3.0486,
        b2: 1.5234,
        k_sf: 882_600.0,
        c_sf: 31_210.0,
        k_sr: 1_547_600.0,
        c_sr: 49_260.0,
        m_wf: 800.0,
        m_wr: 1500.0,
        k_tf: 2_000_000.0,
        c_tf: 5000.0,
        k_tr: 3_600_000.0,
        c_tr: 10_000.0,
        h_gc: 0.27,
        seat_bump: 0.05,
        seat_rebound: 0.05,
        k_stop_seat: 300_000.0,
        c_stop_seat: 1000.0,
        front_bump: 0.07,
        front_rebound: 0.08,
        k_stop_front: 4_400_000.0,
        c_stop_front: 13_000.0,
        rear_bump: 0.07,
        rear_rebound: 0.08,
        k_stop_rear: 7_700_000.0,
        c_stop_rear: 23_000.0,
        tire_radius: 0.5,
        contact_length: 0.27,
    }
}

const FIRE_ENGINE_STANDING: &[(&str, &str)] = &[
    ("m_s", "[E] as `truck`'s air seat"),
    ("k_d", "[E] 1.3 Hz, as `truck`"),
    ("c_d", "[E] ζ 0.4, as `truck`"),
    (
        "s",
        "[E] driver 0.1 m behind the front axle; the cab's CG 0.7 m behind it",
    ),
    (
        "m_c",
        "[E] aluminium crew cab ≈ 1.8 t + four crew + equipment",
    ),
    ("i_c", "[E] 2.5 m × 2.2 m box"),
    (
        "k_cf",
        "[E] 6 Hz on the front isolators' 1486 kg: a tilt cab on rubber, not an air-sprung cab [R]",
    ),
    ("c_cf", "[E] ζ 0.10 (elastomer)"),
    ("k_cr", "[E] 6 Hz on 1114 kg"),
    ("c_cr", "[E] ζ 0.10"),
    ("c1", "[E] front isolator 0.2 m ahead of the front axle"),
    ("c2", "[E] rear isolator 1.9 m behind the front axle"),
    (
        "e",
        "[E] body CG 3.049 m and cab CG 0.70 m behind the front axle",
    ),
    (
        "m_b",
        "[E] 16.7 t sprung, less the cab; GVW ≈ 19 t (a 42 000 lb pumper [V])",
    ),
    ("i_b", "[E] dynamic index 0.9"),
    (
        "b1",
        "[E] from the axle shares 7.7 / 11.3 t and the cab's position",
    ),
    (
        "b2",
        "[E] wheelbase 180 in = 4.572 m [V, Portland (Maine) fire department trials, 1998]",
    ),
    ("k_sf", "[E] 1.8 Hz on 6900 kg (taper-leaf front)"),
    ("c_sf", "[E] ζ 0.2"),
    ("k_sr", "[E] 2.0 Hz on 9800 kg (leaf rear)"),
    ("c_sr", "[E] ζ 0.2"),
    ("m_wf", "[E] 9 t steer axle, 385/65 R22.5"),
    ("m_wr", "[E] drive axle with duals"),
    ("k_tf", "[E] 2 × 1.0 MN/m"),
    ("c_tf", "[E] order of D. Cantero's VBI-2D input [V]"),
    ("k_tr", "[E] 4 × 0.9 MN/m"),
    ("c_tr", "[E] same"),
    (
        "h_gc",
        "[V] road clearance 10⅝ in, Portland (Maine) fire department trials, 1998",
    ),
    ("seat_bump", "[R] as `truck`'s air seat"),
    ("seat_rebound", "[R] same"),
    ("k_stop_seat", "[E] as `truck`"),
    ("c_stop_seat", "[E] same"),
    ("front_bump", "[E]"),
    ("front_rebound", "[E]"),
    ("k_stop_front", "[E] 5 × k_sf"),
    ("c_stop_front", "[E] c ≈ 0.003 k"),
    ("rear_bump", "[E]"),
    ("rear_rebound", "[E]"),
    ("k_stop_rear", "[E] 5 × k_sr"),
    ("c_stop_rear", "[E] c ≈ 0.003 k"),
    (
        "tire_radius",
        "[E] 385/65 and 315/80 R22.5 at the static load",
    ),
    ("contact_length", "[E] 2√(R₀δ): 0.29 m front, 0.26 m rear"),
];

/// The `paper-car` preset: the `car` preset with the parameters of
/// docs/paper-vehicles.md calibrated to the paper's Table 5 lift-off speeds (car 58 / 51 / 83 km/h on Cases I / II / III).
pub(crate) fn paper_car() -> HalfCar {
    HalfCar {
        m_b: 615.25,
        i_b: 714.11,
        b1: 1.2264,
        b2: 1.535,
        k_sf: 49599.0,
        c_sf: 817.85,
        k_sr: 19104.0,
        c_sr: 900.56,
        m_wf: 74.773,
        m_wr: 78.348,
        k_tf: 230170.0,
        c_tf: 86.892,
        k_tr: 380450.0,
        c_tr: 144.76,
        ..car()
    }
}

const PAPER_CAR_STANDING: &[(&str, &str)] = &[
    ("m_s", "as the `car` preset"),
    ("k_d", "as the `car` preset"),
    ("c_d", "as the `car` preset"),
    ("b3", "as the `car` preset"),
    ("m_b", "[C] calibrated to the paper's Table 5 lift-off speeds (docs/paper-vehicles.md), bounds 500–1500 kg; `car` has 690"),
    ("i_b", "[C] calibrated to the paper's Table 5 lift-off speeds (docs/paper-vehicles.md), bounds 600–2500 kg·m²; `car` has 1222"),
    ("b1", "[C] calibrated to the paper's Table 5 lift-off speeds (docs/paper-vehicles.md), bounds 1–1.7 m; `car` has 1.3"),
    ("b2", "[C] calibrated to the paper's Table 5 lift-off speeds (docs/paper-vehicles.md), bounds 1–1.7 m; `car` has 1.5"),
    ("k_sf", "[C] calibrated to the paper's Table 5 lift-off speeds (docs/paper-vehicles.md), bounds 10000–60000 N/m; `car` has 17000"),
    ("c_sf", "[C] calibrated to the paper's Table 5 lift-off speeds (docs/paper-vehicles.md), bounds 500–6000 N·s/m; `car` has 1500"),
    ("k_sr", "[C] calibrated to the paper's Table 5 lift-off speeds (docs/paper-vehicles.md), bounds 10000–60000 N/m; `car` has 22000"),
    ("c_sr", "[C] calibrated to the paper's Table 5 lift-off speeds (docs/paper-vehicles.md), bounds 500–6000 N·s/m; `car` has 1500"),
    ("m_wf", "[C] calibrated to the paper's Table 5 lift-off speeds (docs/paper-vehicles.md), bounds 25–80 kg; `car` has 40"),
    ("m_wr", "[C] calibrated to the paper's Table 5 lift-off speeds (docs/paper-vehicles.md), bounds 25–80 kg; `car` has 45"),
    ("k_tf", "[C] calibrated to the paper's Table 5 lift-off speeds (docs/paper-vehicles.md), bounds 100000–400000 N/m; `car` has 200000"),
    ("c_tf", "[C] calibrated to the paper's Table 5 lift-off speeds (docs/paper-vehicles.md), bounds 0–2000 N·s/m; `car` has 0"),
    ("k_tr", "[C] calibrated to the paper's Table 5 lift-off speeds (docs/paper-vehicles.md), bounds 100000–400000 N/m; `car` has 200000"),
    ("c_tr", "[C] calibrated to the paper's Table 5 lift-off speeds (docs/paper-vehicles.md), bounds 0–2000 N·s/m; `car` has 0"),
    ("h_gc", "as the `car` preset"),
    ("seat_bump", "as the `car` preset"),
    ("seat_rebound", "as the `car` preset"),
    ("k_stop_seat", "as the `car` preset"),
    ("c_stop_seat", "as the `car` preset"),
    ("front_bump", "as the `car` preset"),
    ("front_rebound", "as the `car` preset"),
    ("k_stop_front", "as the `car` preset"),
    ("c_stop_front", "as the `car` preset"),
    ("rear_bump", "as the `car` preset"),
    ("rear_rebound", "as the `car` preset"),
    ("k_stop_rear", "as the `car` preset"),
    ("c_stop_rear", "as the `car` preset"),
    ("tire_radius", "as the `car` preset"),
    ("contact_length", "as the `car` preset"),
];

/// The `paper-truck` preset: the `truck` preset with the parameters of
/// docs/paper-vehicles.md calibrated to the paper's Table 5 lift-off speeds (truck 52 / 51 / 101 km/h on Cases I / II / III).
pub(crate) fn paper_truck() -> HalfTruck {
    HalfTruck {
        m_b: 7961.9,
        i_b: 17863.0,
        k_sf: 547840.0,
        c_sf: 5010.8,
        k_sr: 331070.0,
        c_sr: 7058.9,
        m_wf: 511.28,
        m_wr: 858.29,
        k_tf: 1081900.0,
        k_tr: 2200400.0,
        ..truck()
    }
}

const PAPER_TRUCK_STANDING: &[(&str, &str)] = &[
    ("m_s", "as the `truck` preset"),
    ("k_d", "as the `truck` preset"),
    ("c_d", "as the `truck` preset"),
    ("s", "as the `truck` preset"),
    ("m_c", "as the `truck` preset"),
    ("i_c", "as the `truck` preset"),
    ("k_cf", "as the `truck` preset"),
    ("c_cf", "as the `truck` preset"),
    ("k_cr", "as the `truck` preset"),
    ("c_cr", "as the `truck` preset"),
    ("c1", "as the `truck` preset"),
    ("c2", "as the `truck` preset"),
    ("e", "as the `truck` preset"),
    ("m_b", "[C] calibrated to the paper's Table 5 lift-off speeds (docs/paper-vehicles.md), bounds 5000–20000 kg; `truck` has 14850"),
    ("i_b", "[C] calibrated to the paper's Table 5 lift-off speeds (docs/paper-vehicles.md), bounds 15000–120000 kg·m²; `truck` has 52825"),
    ("b1", "as the `truck` preset"),
    ("b2", "as the `truck` preset"),
    ("k_sf", "[C] calibrated to the paper's Table 5 lift-off speeds (docs/paper-vehicles.md), bounds 150000–1.5e+06 N/m; `truck` has 271100"),
    ("c_sf", "[C] calibrated to the paper's Table 5 lift-off speeds (docs/paper-vehicles.md), bounds 5000–60000 N·s/m; `truck` has 38537"),
    ("k_sr", "[C] calibrated to the paper's Table 5 lift-off speeds (docs/paper-vehicles.md), bounds 300000–3e+06 N/m; `truck` has 824700"),
    ("c_sr", "[C] calibrated to the paper's Table 5 lift-off speeds (docs/paper-vehicles.md), bounds 5000–60000 N·s/m; `truck` has 21593"),
    ("m_wf", "[C] calibrated to the paper's Table 5 lift-off speeds (docs/paper-vehicles.md), bounds 400–1100 kg; `truck` has 600"),
    ("m_wr", "[C] calibrated to the paper's Table 5 lift-off speeds (docs/paper-vehicles.md), bounds 600–2000 kg; `truck` has 1450"),
    ("k_tf", "[C] calibrated to the paper's Table 5 lift-off speeds (docs/paper-vehicles.md), bounds 800000–5e+06 N/m; `truck` has 2.2e+06"),
    ("c_tf", "as the `truck` preset"),
    ("k_tr", "[C] calibrated to the paper's Table 5 lift-off speeds (docs/paper-vehicles.md), bounds 1.5e+06–9e+06 N/m; `truck` has 4.4e+06"),
    ("c_tr", "as the `truck` preset"),
    ("h_gc", "as the `truck` preset"),
    ("seat_bump", "as the `truck` preset"),
    ("seat_rebound", "as the `truck` preset"),
    ("k_stop_seat", "as the `truck` preset"),
    ("c_stop_seat", "as the `truck` preset"),
    ("front_bump", "as the `truck` preset"),
    ("front_rebound", "as the `truck` preset"),
    ("k_stop_front", "as the `truck` preset"),
    ("c_stop_front", "as the `truck` preset"),
    ("rear_bump", "as the `truck` preset"),
    ("rear_rebound", "as the `truck` preset"),
    ("k_stop_rear", "as the `truck` preset"),
    ("c_stop_rear", "as the `truck` preset"),
    ("tire_radius", "as the `truck` preset"),
    ("contact_length", "as the `truck` preset"),
];

/// The names of [`presets`], in order.
pub fn preset_names() -> Vec<&'static str> {
    presets().iter().map(|p| p.name).collect()
}

/// The preset called `name`.
pub fn find(name: &str) -> Result<VehiclePreset> {
    presets()
        .into_iter()
        .find(|p| p.name == name)
        .ok_or_else(|| Error::Parse {
            context: "vehicle".into(),
            message: format!(
                "unknown preset `{name}` (presets: {})",
                preset_names().join(", ")
            ),
        })
}

/// The preset whose values equal `vehicle`'s exactly, if any (a design that still holds a
/// preset's values is shown under its name).
pub fn matching(vehicle: &Vehicle) -> Option<VehiclePreset> {
    presets().into_iter().find(|p| &p.vehicle == vehicle)
}

impl Default for HalfCar {
    /// The `car` preset.
    fn default() -> Self {
        car()
    }
}

impl Default for HalfTruck {
    /// The `truck` preset.
    fn default() -> Self {
        truck()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_preset_gives_every_key_a_standing_once() {
        for p in presets() {
            let keys = match &p.vehicle {
                Vehicle::Car(_) => HalfCar::KEYS,
                Vehicle::Truck(_) => HalfTruck::KEYS,
            };
            let given: Vec<&str> = p.standing.iter().map(|(k, _)| *k).collect();
            assert_eq!(given, keys, "{}: standing keys", p.name);
            assert!(p.vehicle.validate().is_ok(), "{} is valid", p.name);
        }
    }

    #[test]
    fn names_are_unique_and_found() {
        let names = preset_names();
        for (i, n) in names.iter().enumerate() {
            assert!(!names[..i].contains(n), "duplicate {n}");
            assert_eq!(find(n).unwrap().name, *n);
        }
        assert!(find("lorry").is_err());
    }
}
