//! End-to-end tests of identification on synthetic narrated demonstrations: a hand moving in 3-D
//! between the objects of a tire mockup, each primitive a fixed core motion relative to its
//! reference object, joined by context-dependent transitions; narration onsets jittered around the
//! core starts; mocap noise and dropped frames. Test-only (the real data come from `slhap-sim`).

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};

use super::concat::{Occurrence, PrimitiveOccurrences};
use super::evaluate::{OccurrenceTruth, PrimitiveTruth, TruthSpan};

type V3 = [f64; 3];

fn add(a: V3, b: V3) -> V3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}
fn scale(a: V3, s: f64) -> V3 {
    [a[0] * s, a[1] * s, a[2] * s]
}
fn dist(a: V3, b: V3) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

/// Minimum-jerk blend 0..1.
fn min_jerk(s: f64) -> f64 {
    let s = s.clamp(0.0, 1.0);
    s * s * s * (10.0 - 15.0 * s + 6.0 * s * s)
}

/// A reference object: position and approach axis (unit, pointing away from the object).
#[derive(Clone, Copy)]
pub struct Object {
    pub pos: V3,
    pub axis: V3,
}

/// One step of a core motion: target offset (along axis, lateral twist amplitude, lift), duration.
#[derive(Clone, Copy)]
struct CoreStep {
    along: f64,
    twist: f64,
    lift: f64,
    duration: f64,
}

/// The core of each primitive: steps relative to the reference object (step 0 is the start
/// pose); the essential part (the insertion, the twist, the grasp and lift) is the steps
/// `essential.0..essential.1`.
fn core(primitive: &str) -> (Vec<CoreStep>, (usize, usize)) {
    let s = |along, twist, lift, duration| CoreStep { along, twist, lift, duration };
    match primitive {
        "PUT" => (vec![s(0.30, 0.0, 0.0, 0.0), s(0.03, 0.0, 0.0, 1.0), s(0.03, 0.0, 0.0, 0.4), s(0.30, 0.0, 0.08, 0.9)], (2, 4)),
        "PDT" => (vec![s(0.32, 0.0, 0.05, 0.0), s(0.04, 0.0, 0.0, 1.1), s(0.04, 0.0, 0.0, 0.4), s(0.30, 0.0, 0.0, 0.8)], (2, 3)),
        "H" => (
            vec![
                s(0.35, 0.0, 0.0, 0.0),
                s(0.08, 0.0, 0.0, 1.1),
                s(0.08, 0.0, 0.0, 0.3),
                s(0.0, 0.0, 0.0, 0.8),
                s(0.0, 0.0, 0.0, 0.3),
                s(0.30, 0.0, 0.0, 0.9),
            ],
            (3, 5),
        ),
        "UH" => (
            vec![s(0.30, 0.0, 0.0, 0.0), s(0.0, 0.0, 0.0, 1.0), s(0.0, 0.0, 0.0, 0.3), s(0.10, 0.0, 0.0, 0.8), s(0.35, 0.0, 0.04, 0.9)],
            (2, 4),
        ),
        "S" => (
            vec![s(0.25, 0.0, 0.0, 0.0), s(0.03, 0.0, 0.0, 0.9), s(0.0, 0.006, 0.0, 1.6), s(0.0, 0.0, 0.0, 0.2), s(0.20, 0.0, 0.0, 0.7)],
            (2, 3),
        ),
        "US" => (vec![s(0.20, 0.0, 0.0, 0.0), s(0.0, 0.0, 0.0, 0.8), s(0.03, 0.006, 0.0, 1.6), s(0.20, 0.0, 0.0, 0.7)], (2, 3)),
        "PUN" => (vec![s(0.25, 0.0, 0.0, 0.0), s(0.02, 0.0, 0.0, 0.8), s(0.02, 0.0, 0.0, 0.3), s(0.20, 0.0, 0.05, 0.7)], (2, 4)),
        _ => (vec![s(0.25, 0.0, 0.0, 0.0), s(0.02, 0.0, 0.0, 0.8), s(0.02, 0.0, 0.0, 0.3), s(0.20, 0.0, 0.0, 0.7)], (2, 3)),
    }
}

/// A user's style.
#[derive(Clone, Copy)]
pub struct Style {
    speed: f64,
    arc: f64,
    pause: f64,
}

/// Generated demonstrations: per primitive its occurrences and their ground truth, plus plans.
pub struct Dataset {
    pub problems: Vec<PrimitiveOccurrences>,
    pub truth: Vec<PrimitiveTruth>,
    pub plans: Vec<Vec<String>>,
    pub seconds: f64,
}

fn objects(name: &str) -> Object {
    let hub_a = Object { pos: [1.0, 0.0, 0.9], axis: [-1.0, 0.0, 0.0] };
    let hub_b = Object { pos: [-1.0, 0.0, 0.9], axis: [1.0, 0.0, 0.0] };
    match name {
        "hubA" => hub_a,
        "hubB" => hub_b,
        "studA" => Object { pos: [0.98, 0.06, 0.95], axis: hub_a.axis },
        "studB" => Object { pos: [-0.98, 0.06, 0.95], axis: hub_b.axis },
        "tireSpot" => Object { pos: [0.0, 0.9, 0.75], axis: [0.0, 0.0, 1.0] },
        _ => Object { pos: [0.3, 0.85, 0.75], axis: [0.0, 0.0, 1.0] },
    }
}

/// The four sequences of the study with each step's reference object.
pub fn sequences() -> Vec<(&'static str, Vec<(&'static str, &'static str)>)> {
    vec![
        (
            "main1",
            vec![
                ("PUT", "tireSpot"),
                ("H", "hubA"),
                ("PUN", "nutSpot"),
                ("S", "studA"),
                ("US", "studA"),
                ("PDN", "nutSpot"),
                ("UH", "hubA"),
                ("H", "hubB"),
                ("PUN", "nutSpot"),
                ("S", "studB"),
                ("US", "studB"),
                ("PDN", "nutSpot"),
                ("UH", "hubB"),
                ("PDT", "tireSpot"),
            ],
        ),
        (
            "main2",
            vec![
                ("PUT", "tireSpot"),
                ("H", "hubA"),
                ("US", "studB"),
                ("S", "studA"),
                ("US", "studA"),
                ("S", "studB"),
                ("UH", "hubA"),
                ("PDT", "tireSpot"),
            ],
        ),
        ("nut", vec![("PUN", "nutSpot"), ("PDN", "nutSpot")]),
        ("tire", vec![("PUT", "tireSpot"), ("PDT", "tireSpot")]),
    ]
}

/// Hand path as a list of (time, position) waypoints joined by minimum-jerk segments.
struct Path {
    knots: Vec<(f64, V3)>,
}

impl Path {
    fn at(&self, t: f64) -> V3 {
        let k = self.knots.partition_point(|(kt, _)| *kt <= t);
        if k == 0 {
            return self.knots[0].1;
        }
        if k >= self.knots.len() {
            return self.knots[self.knots.len() - 1].1;
        }
        let (t0, a) = self.knots[k - 1];
        let (t1, b) = self.knots[k];
        let s = min_jerk((t - t0) / (t1 - t0));
        add(a, scale(add(b, scale(a, -1.0)), s))
    }
}

/// Generates `users` x the four sequences. `noise` is the mocap noise (m).
pub fn generate(users: usize, seed: u64, noise: f64) -> Dataset {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut problems: Vec<PrimitiveOccurrences> = Vec::new();
    let mut truth: Vec<PrimitiveTruth> = Vec::new();
    let mut plans = Vec::new();
    let mut seconds = 0.0;
    let mut demo = 0;
    let gauss = Normal::new(0.0, 1.0).unwrap();
    for _ in 0..users {
        let style = Style { speed: rng.random_range(0.5..0.9), arc: rng.random_range(0.05..0.35), pause: rng.random_range(0.0..0.6) };
        for (_, steps) in sequences() {
            plans.push(steps.iter().map(|s| s.0.to_string()).collect::<Vec<_>>());
            let rest: V3 = [0.0, -0.4, 1.0];
            let mut knots = vec![(0.0, rest)];
            let mut t = 0.5;
            knots.push((t, rest));
            let mut cores = Vec::new(); // (start, end, essential lo, hi)
            for (prim, obj) in &steps {
                let o = objects(obj);
                let (template, ess) = core(prim);
                let lateral: V3 = if o.axis[2].abs() > 0.5 { [1.0, 0.0, 0.0] } else { [0.0, 1.0, 0.0] };
                let point = |st: &CoreStep, phase: f64| {
                    add(add(add(o.pos, scale(o.axis, st.along)), scale(lateral, st.twist * phase)), [0.0, 0.0, st.lift])
                };
                // Transition: from wherever the hand is, through a random via point.
                let from = knots[knots.len() - 1].1;
                let to = point(&template[0], 0.0);
                let d = dist(from, to);
                let mid = add(
                    scale(add(from, to), 0.5),
                    [rng.random_range(-0.2..0.2), rng.random_range(-0.2..0.2), style.arc * rng.random_range(0.5..1.5)],
                );
                let travel = (0.6 + d / style.speed) * rng.random_range(0.85..1.2);
                t += style.pause * rng.random_range(0.0..1.0);
                knots.push((t, from));
                knots.push((t + travel * 0.5, mid));
                t += travel;
                knots.push((t, to));
                let start = t;
                let mut ess_span = (start, start);
                for (k, st) in template.iter().enumerate().skip(1) {
                    if k == ess.0 {
                        ess_span.0 = t;
                    }
                    let dur = st.duration * rng.random_range(0.85..1.15);
                    if st.twist > 0.0 {
                        // Twisting: lateral oscillation while advancing.
                        let n = 8;
                        let (a0, a1) = (template[k - 1].along, st.along);
                        for i in 1..=n {
                            let f = i as f64 / n as f64;
                            let p = CoreStep { along: a0 + (a1 - a0) * f, ..*st };
                            knots.push((t + dur * f, point(&p, if i % 2 == 0 { 0.0 } else { 1.0 })));
                        }
                    } else {
                        let jitter = [rng.random_range(-0.004..0.004), rng.random_range(-0.004..0.004), rng.random_range(-0.004..0.004)];
                        knots.push((t + dur, add(point(st, 0.0), jitter)));
                    }
                    t += dur;
                    if k + 1 == ess.1 {
                        ess_span.1 = t;
                    }
                }
                cores.push((start, t, ess_span, o));
            }
            t += 0.6;
            knots.push((t + 1.0, rest));
            let end_time = t + 1.5;
            let path = Path { knots };
            // Narration: onset around the core start, 1.0-1.5 s long.
            let utter: Vec<(f64, f64)> = cores
                .iter()
                .map(|c| {
                    let on = c.0 + rng.random_range(-0.5..0.4);
                    (on, on + rng.random_range(1.0..1.5))
                })
                .collect();
            let n = (end_time / 0.01) as usize;
            let times: Vec<f64> = (0..n).map(|i| i as f64 * 0.01).collect();
            let hand: Vec<V3> = times
                .iter()
                .map(|&tt| {
                    let p = path.at(tt);
                    [p[0] + noise * gauss.sample(&mut rng), p[1] + noise * gauss.sample(&mut rng), p[2] + noise * gauss.sample(&mut rng)]
                })
                .collect();
            let keep: Vec<bool> = (0..n).map(|_| !rng.random_bool(0.01)).collect();
            for (k, ((prim, _), c)) in steps.iter().zip(&cores).enumerate() {
                let sec_start = if k == 0 { 0.0 } else { utter[k - 1].1 };
                let sec_end = if k + 1 == steps.len() { end_time - 0.02 } else { utter[k + 1].0 };
                let (mut ts, mut vs) = (Vec::new(), Vec::new());
                for i in 0..n {
                    if times[i] >= sec_start && times[i] <= sec_end && keep[i] {
                        ts.push(times[i]);
                        vs.push(dist(hand[i], c.3.pos));
                    }
                }
                let occ = Occurrence { demo, times: ts, values: vs, step: None };
                let band = 0.15;
                let tr = OccurrenceTruth {
                    demo,
                    section: (sec_start, sec_end),
                    span: TruthSpan {
                        start: c.0,
                        end: c.1,
                        start_band: (c.0 - band, c.0 + band),
                        end_band: (c.1 - band, c.1 + band),
                        essential: c.2,
                    },
                };
                match problems.iter().position(|p| p.primitive == *prim) {
                    Some(i) => {
                        problems[i].occurrences.push(occ);
                        truth[i].occurrences.push(tr);
                    }
                    None => {
                        problems.push(PrimitiveOccurrences { primitive: prim.to_string(), occurrences: vec![occ] });
                        truth.push(PrimitiveTruth { primitive: prim.to_string(), occurrences: vec![tr] });
                    }
                }
            }
            seconds += end_time;
            demo += 1;
        }
    }
    Dataset { problems, truth, plans, seconds }
}

/// Splits a dataset of several users into one identification problem per user (4 demos each).
pub fn per_user(data: &Dataset) -> Vec<(Vec<PrimitiveOccurrences>, Vec<PrimitiveTruth>)> {
    let users = data.plans.len() / 4;
    (0..users)
        .map(|u| {
            let demos = 4 * u..4 * u + 4;
            let pick = |occ: &[Occurrence]| -> Vec<usize> { (0..occ.len()).filter(|&k| demos.contains(&occ[k].demo)).collect() };
            let problems = data
                .problems
                .iter()
                .map(|p| {
                    let idx = pick(&p.occurrences);
                    PrimitiveOccurrences {
                        primitive: p.primitive.clone(),
                        occurrences: idx.iter().map(|&k| p.occurrences[k].clone()).collect(),
                    }
                })
                .collect();
            let truth = data
                .problems
                .iter()
                .zip(&data.truth)
                .map(|(p, t)| {
                    let idx = pick(&p.occurrences);
                    PrimitiveTruth { primitive: t.primitive.clone(), occurrences: idx.iter().map(|&k| t.occurrences[k]).collect() }
                })
                .collect();
            (problems, truth)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::identify::evaluate::{evaluate, table};
    use crate::identify::pipeline::{IdentifyConfig, Variant, identify, identify_variants};

    #[test]
    fn repeated_bumps_with_varying_transitions_are_found() {
        // One primitive, five sections: a fixed bump (dip to 0.1 and back, 2 s) between random
        // transitions (rising or falling to random levels, wobbles, 1-3 s each side).
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let gauss = Normal::new(0.0, 0.002).unwrap();
        let mut occurrences = Vec::new();
        let mut cores = Vec::new();
        for demo in 0..5 {
            let (pre, post) = (rng.random_range(1.0..3.0), rng.random_range(1.0..3.0));
            // Levels above or below the core's end value (0.5): the transitions rise or fall.
            let mut level = || {
                if rng.random_bool(0.5) { rng.random_range(0.1..0.3) } else { rng.random_range(0.8..1.2) }
            };
            let (l0, l1) = (level(), level());
            // Wobbles of random size, pace and phase on both transitions.
            let (wob0, wob1) = (rng.random_range(0.03..0.15), rng.random_range(0.03..0.15));
            let (f0, f1) = (rng.random_range(2.0..5.0), rng.random_range(2.0..5.0));
            let (ph0, ph1) = (rng.random_range(0.0..6.3), rng.random_range(0.0..6.3));
            let t0 = 10.0 * demo as f64;
            let total = pre + 2.0 + post;
            let times: Vec<f64> = (0..(total * 100.0) as usize).map(|i| t0 + i as f64 * 0.01).collect();
            let values = times
                .iter()
                .map(|&t| {
                    let s = t - t0;
                    // Linear ramps: the transitions differ from the first sample next to the core.
                    let v = if s < pre {
                        let r = pre - s;
                        l0 + (0.5 - l0) * (s / pre) + wob0 * (1.0 - (-3.0 * r).exp()) * (f0 * r + ph0).sin()
                    } else if s < pre + 2.0 {
                        let u = (s - pre) / 2.0;
                        0.5 - 0.4 * (std::f64::consts::PI * u).sin().powi(2) + 0.05 * (4.0 * std::f64::consts::PI * u).sin()
                    } else {
                        let r = s - pre - 2.0;
                        0.5 + (l1 - 0.5) * (r / post) + wob1 * (1.0 - (-3.0 * r).exp()) * (f1 * r + ph1).sin()
                    };
                    v + gauss.sample(&mut rng)
                })
                .collect();
            occurrences.push(Occurrence { demo, times, values, step: None });
            cores.push((t0 + pre, t0 + pre + 2.0));
        }
        let problems = vec![PrimitiveOccurrences { primitive: "Bump".into(), occurrences }];
        let id = identify(&problems, &IdentifyConfig::default(), Variant::AbcdeDensity).unwrap();
        let p = &id.primitives[0];
        let motif = p.motif.as_ref().expect("a motif");
        assert!(motif.occurrences.len() >= 4, "motif covers {} of 5 sections", motif.occurrences.len());
        let mut deviation = 0.0;
        for o in &motif.occurrences {
            let (cs, ce) = cores[o.occurrence];
            // Holds the core (to 0.1 s), reaches at most one window (1.5 s) beyond it.
            assert!(o.start <= cs + 0.1 && o.end >= ce - 0.1, "occurrence {} misses the core", o.occurrence);
            assert!(o.start >= cs - 1.5 && o.end <= ce + 1.5, "occurrence {} too long", o.occurrence);
            deviation += (o.start - cs).abs() + (o.end - ce).abs();
        }
        let mean = deviation / (2 * motif.occurrences.len()) as f64;
        assert!(mean < 0.5, "mean boundary deviation {mean:.2} s");
        let s = p.selected[0];
        assert!(motif.occurrences.iter().any(|o| o.occurrence == s.occurrence && o.start == s.start && o.end == s.end));
        assert_eq!(id.selection.method, crate::identify::selection::SelectionMethod::Exhaustive);
        assert!(id.selection.proven_optimal);
    }

    #[test]
    fn synthetic_tire_rotation_user_is_identified() {
        let data = generate(2, 4, 0.001);
        let mut evals = Vec::new();
        for (problems, truth) in per_user(&data) {
            let id = identify(&problems, &IdentifyConfig::default(), Variant::AbcdeDensity).unwrap();
            assert_eq!(id.primitives.len(), 8);
            evals.push(evaluate(&id, &truth).unwrap());
        }
        assert!(data.seconds > 120.0, "two users x four sequences: {} s", data.seconds);
        let t = table(&evals);
        assert_eq!(t.all.total, 16);
        assert!(t.all.viable >= 14, "viable {}/{}: {:#?}", t.all.viable, t.all.total, t.rows);
        assert!(t.all.error_mean < 0.12, "error {}", t.all.error_mean);
    }

    #[test]
    fn variants_share_the_sweep_and_are_deterministic() {
        let data = generate(1, 9, 0.001);
        let (problems, truth) = per_user(&data).remove(0);
        let config = IdentifyConfig::default();
        let ids = identify_variants(&problems, &config, &Variant::ALL).unwrap();
        assert_eq!(ids.len(), 4);
        for id in &ids {
            let e = evaluate(id, &truth).unwrap();
            let expect_items = if id.variant == Variant::AbcdeDensity { 8 } else { 26 };
            assert_eq!(e.items.len(), expect_items);
        }
        assert_eq!(ids[3], identify(&problems, &config, Variant::AbcdeDensity).unwrap());
        let json = serde_json::to_string(&ids[3]).unwrap();
        let back: crate::identify::Identification = serde_json::from_str(&json).unwrap();
        assert_eq!(back.primitives[0].selected, ids[3].primitives[0].selected);
    }
}
