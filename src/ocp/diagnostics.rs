//! What a trajectory does physically, whatever its task asked for (PROBLEM.md §6): how low
//! the leg goes in flight, whether the ground pulls or the foot would slip, how hard the
//! actuators work, whether angular momentum is conserved in flight, how high the centre of
//! mass goes and how far the knee bends. Written into every solution file as its
//! `diagnostics` object and shown in the summary line and the report.

use serde::{Deserialize, Serialize};

use crate::model::{Actuation, Control, Force, Mode, Params, State, kinematics, quantities};

/// The lowest point of the leg at one knot.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LowestPoint {
    /// Height above the ground, m (negative: below it).
    pub height: f64,
    /// Which point of the leg: `foot`, `knee` or `hip` (the links are straight, so the
    /// lowest point is one of their ends).
    pub point: String,
    /// The knot.
    pub knot: usize,
}

/// Angular momentum about the centre of mass over one flight phase.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FlightMomentum {
    /// The last stance knot before the flight (take-off), from which the leg flies free.
    pub take_off_knot: usize,
    /// The first stance knot after it (landing), `None` if the trajectory ends in flight.
    pub landing_knot: Option<usize>,
    /// Angular momentum about the centre of mass at take-off, kg·m²/s (counter-clockwise
    /// positive).
    pub take_off: f64,
    /// Its spread (max − min) over the take-off knot and the flight knots, kg·m²/s. A real
    /// leg conserves it (zero spread); the seed actuation need not.
    pub spread: f64,
    /// The spread relative to the largest |L| over the same knots, `None` where that is
    /// below 1e-9 kg·m²/s (a flight without rotation).
    pub spread_relative: Option<f64>,
}

/// The highest point of the whole leg's centre of mass.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Apex {
    /// Height of the centre of mass, m.
    pub height: f64,
    /// The knot.
    pub knot: usize,
}

/// Physical facts of a trajectory (the solution file's `diagnostics` object).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Diagnostics {
    /// Lowest point of the leg over the flight knots (`None` without flight knots).
    pub lowest_flight_point: Option<LowestPoint>,
    /// Lowest foot height over the flight knots, m (`None` without flight knots).
    pub min_flight_foot_height: Option<f64>,
    /// Smallest λy over the steps into stance knots, N (negative: the ground pulls).
    pub min_stance_lambda_y: Option<f64>,
    /// Largest |λx| / λy over the steps into stance knots with λy > 0 (the friction
    /// coefficient the contact needs); steps with λy ≤ 0 show in `min_stance_lambda_y`.
    pub max_friction_ratio: Option<f64>,
    /// Names of the two controls (`τ1`, `τ2` or `τa`, `τk`).
    pub controls: [String; 2],
    /// Largest |u_k,i| over the steps per control, N·m.
    pub max_abs_torque: [f64; 2],
    /// One entry per flight phase, in order.
    pub flights: Vec<FlightMomentum>,
    /// Highest point of the centre of mass.
    pub com_apex: Apex,
    /// Smallest and largest knee angle θ1 − θ2 over all knots, rad.
    pub knee_angle: [f64; 2],
}

/// Below this |L| (kg·m²/s) a relative spread of angular momentum is not meaningful.
const NO_ROTATION: f64 = 1e-9;

/// The diagnostics of a trajectory: `x` and `modes` at the N knots, `u` and `lambda` over the
/// N − 1 steps (the caller checks the lengths; N ≥ 1).
pub fn evaluate(
    params: &Params,
    actuation: Actuation,
    modes: &[Mode],
    x: &[State],
    u: &[Control],
    lambda: &[Force],
) -> Diagnostics {
    let coords = |k: usize| -> kinematics::Coords { x[k].fixed_rows::<4>(0).into() };
    let flight_knots = || (0..x.len()).filter(|&k| modes[k] == Mode::Flight);
    let lowest_flight_point = flight_knots()
        .flat_map(|k| {
            let q = coords(k);
            [
                (kinematics::foot(params, &q)[1], "foot", k),
                (kinematics::knee(params, &q)[1], "knee", k),
                (kinematics::hip(params, &q)[1], "hip", k),
            ]
        })
        .reduce(|a, b| if b.0 < a.0 { b } else { a })
        .map(|(height, point, knot)| LowestPoint {
            height,
            point: point.to_string(),
            knot,
        });
    let min_flight_foot_height = flight_knots()
        .map(|k| kinematics::foot(params, &coords(k))[1])
        .reduce(f64::min);
    let stance_forces = || {
        lambda
            .iter()
            .zip(&modes[1..])
            .filter(|(_, m)| **m == Mode::Stance)
            .map(|(l, _)| l)
    };
    let min_stance_lambda_y = stance_forces().map(|l| l[1]).reduce(f64::min);
    let max_friction_ratio = stance_forces()
        .filter(|l| l[1] > 0.0)
        .map(|l| l[0].abs() / l[1])
        .reduce(f64::max);
    let mut max_abs_torque = [0.0_f64; 2];
    for uk in u {
        for i in 0..2 {
            max_abs_torque[i] = max_abs_torque[i].max(uk[i].abs());
        }
    }
    let com_height = |k: usize| kinematics::center_of_mass(params, &coords(k))[1];
    let apex_knot = (0..x.len())
        .reduce(|a, b| if com_height(b) > com_height(a) { b } else { a })
        .unwrap_or(0);
    let knees = x.iter().map(|s| s[2] - s[3]);
    let knee_angle = [
        knees.clone().fold(f64::INFINITY, f64::min),
        knees.fold(f64::NEG_INFINITY, f64::max),
    ];
    Diagnostics {
        lowest_flight_point,
        min_flight_foot_height,
        min_stance_lambda_y,
        max_friction_ratio,
        controls: actuation.control_names().map(str::to_string),
        max_abs_torque,
        flights: flights(params, modes, x),
        com_apex: Apex {
            height: x.first().map_or(f64::NAN, |_| com_height(apex_knot)),
            knot: apex_knot,
        },
        knee_angle,
    }
}

/// Angular momentum over every flight phase (a maximal run of flight knots after a stance
/// knot).
fn flights(params: &Params, modes: &[Mode], x: &[State]) -> Vec<FlightMomentum> {
    let mut out = Vec::new();
    let mut k = 1;
    while k < modes.len() {
        if modes[k] == Mode::Flight && modes[k - 1] == Mode::Stance {
            let take_off_knot = k - 1;
            let mut end = k;
            while end + 1 < modes.len() && modes[end + 1] == Mode::Flight {
                end += 1;
            }
            let momenta: Vec<f64> = (take_off_knot..=end)
                .map(|j| quantities::angular_momentum_about_com(params, &x[j]))
                .collect();
            let max = momenta.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            let min = momenta.iter().copied().fold(f64::INFINITY, f64::min);
            let largest = momenta.iter().fold(0.0_f64, |a, l| a.max(l.abs()));
            out.push(FlightMomentum {
                take_off_knot,
                landing_knot: (end + 1 < modes.len()).then_some(end + 1),
                take_off: momenta[0],
                spread: max - min,
                spread_relative: (largest >= NO_ROTATION).then(|| (max - min) / largest),
            });
            k = end + 1;
        } else {
            k += 1;
        }
    }
    out
}

impl Diagnostics {
    /// A one-line summary: lowest flight point, smallest λy, friction ratio, largest
    /// torques, angular-momentum spread per flight, apex and knee range.
    pub fn summary(&self) -> String {
        let mut parts = Vec::new();
        if let Some(p) = &self.lowest_flight_point {
            parts.push(format!(
                "lowest in flight {:+.4} m ({} @{})",
                p.height, p.point, p.knot
            ));
        }
        if let Some(l) = self.min_stance_lambda_y {
            parts.push(format!("min λy {l:.1} N"));
        }
        if let Some(r) = self.max_friction_ratio {
            parts.push(format!("max |λx|/λy {r:.3}"));
        }
        parts.push(format!(
            "max |{}| {:.1}, |{}| {:.1} N·m",
            self.controls[0], self.max_abs_torque[0], self.controls[1], self.max_abs_torque[1]
        ));
        for f in &self.flights {
            let rel = f
                .spread_relative
                .map_or(String::new(), |r| format!(" ({:.1}%)", 100.0 * r));
            parts.push(format!(
                "L take-off {:+.3}, spread {:.2e}{rel} kg·m²/s",
                f.take_off, f.spread
            ));
        }
        parts.push(format!(
            "CoM apex {:.3} m @{}",
            self.com_apex.height, self.com_apex.knot
        ));
        parts.push(format!(
            "knee θ1−θ2 [{:.2}, {:.2}] rad",
            self.knee_angle[0], self.knee_angle[1]
        ));
        parts.join("; ")
    }
}
