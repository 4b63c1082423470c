//! PLATTE (seed 6.8.3): does a valid continuous path exist, and where does
//! the local planner lose it?
//!
//! Modes (`cargo run --release -p coplan-driver --example platte_path -- ...`):
//!
//! - `--design X,Y,Z,BETA,ALPHA[,DRIFT]`: the certificate. A designed plate
//!   motion ("polar lock", see [`Design`]): the plate turns about its START
//!   normal so that the tool point stays in the world direction `BETA` (deg)
//!   from the plate centre near `(X, Y, Z)` (mm); `DRIFT` (deg) turns that
//!   direction over `t` so that the machining arm takes part of the turn.
//!   The path is START → design(0) at `t = 0` (straight in the pose), then the
//!   design over `t ∈ [0, 1]`, walked in every composite state valid at START
//!   with steps of at most `d_schutz` in the planner's own step measure
//!   (`max_displacement_m`, seed 6.6.1); every configuration is checked. It
//!   prints the joint-6 range unwrapped (the world reports joint 6 inside
//!   the planner state's turn window, so the range is followed from the
//!   start) and the smallest clearance margin. Written to show PLATTE
//!   feasible in the earlier placement (bases at ±500 mm on 800 mm
//!   pedestals, given with `--cell-path`); the planner plans PLATTE in the
//!   shipped cell (docs/benchmarks.md, "PLATTE").
//! - `--scan` (env `T0`, `DRIFT`): a grid of designs, best first.
//! - `--design ...` with env `LOCAL=<state name part>` (`SEG`, `ROT`, `REP`,
//!   `TSCALE`, `FROM_START`, `VERBOSE`): local-planner runs (`local_plan`)
//!   from the design at `t_a` towards the goal spaces `{position of the design
//!   at t_b, t_b}` (rotation free, like the seed's intermediate goal spaces)
//!   and `{t_b}`; prints how far each gets and how far its rotation is off.
//! - no mode: a greedy continuation from START; `--beam N`: a beam search
//!   over object poses per time step (both stop early; kept for comparison).
//!
//! Options: `[TASK] [--cell-path DIR] [--steps N] [--state NAME] [--out FILE]`.

use std::path::{Path, PathBuf};

use coplan_driver::planner::{Config, JointLimits, KinematicStateIndex, MotionValidator};
use coplan_driver::world::{TwoArmScratch, TwoArmWorld, Validity};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    fn normal(&mut self) -> f64 {
        let (u, v) = (self.next().max(1e-12), self.next());
        (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
    }
}

fn wrap(d: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    d - TAU * ((d + PI) / TAU).floor()
}

/// Potential of a valid pose: joint-limit barrier in the state's limits
/// (joint 6 of both arms left out: its range is wider than a turn) and a
/// clearance barrier.
fn cost(
    world: &mut TwoArmWorld<'_>,
    q: &Config,
    k: KinematicStateIndex,
    buf: &mut Vec<f64>,
) -> f64 {
    buf.clear();
    if !world.normalized_joints(q, k, buf) {
        return f64::INFINITY;
    }
    let mut c = 0.0;
    for (i, u) in buf.iter().enumerate() {
        if i % 6 == 5 {
            continue;
        }
        let u = u.clamp(1e-6, 1.0 - 1e-6);
        c += 0.05 / u + 0.05 / (1.0 - u);
    }
    c
}

const CLEAR_M: f64 = 0.15;
const CLEAR_W: f64 = 1.0;

fn clearance_cost(
    world: &TwoArmWorld<'_>,
    scratch: &mut TwoArmScratch,
    q: &Config,
    j: &[[f64; 6]; 2],
) -> (f64, f64) {
    let m = world
        .scene()
        .clearance(scratch, j, &q.isometry())
        .map_or(1.0, |c| c.margin_m);
    let m = m.max(1e-6);
    (
        if m < CLEAR_M {
            CLEAR_W * (CLEAR_M / m - 1.0)
        } else {
            0.0
        },
        m,
    )
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut task_path = PathBuf::from("tasks/platte.coplan");
    let mut cells = Vec::new();
    let mut steps = 2000usize;
    let mut only: Option<String> = None;
    let mut out: Option<PathBuf> = None;
    let mut beam = 0usize;
    let mut scan = false;
    let mut design: Option<Design> = None;
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--cell-path" => cells.push(PathBuf::from(it.next().unwrap())),
            "--steps" => steps = it.next().unwrap().parse().unwrap(),
            "--state" => only = Some(it.next().unwrap().clone()),
            "--out" => out = Some(PathBuf::from(it.next().unwrap())),
            "--beam" => beam = it.next().unwrap().parse().unwrap(),
            "--scan" => scan = true,
            "--design" => {
                let v: Vec<f64> = it
                    .next()
                    .unwrap()
                    .split(',')
                    .map(|x| x.parse().unwrap())
                    .collect();
                design = Some(Design {
                    c0: Vector3::new(v[0], v[1], v[2]) * 1e-3,
                    beta: v[3].to_radians(),
                    alpha: v[4],
                    drift: v.get(5).copied().unwrap_or(0.0).to_radians(),
                });
            }
            p => task_path = PathBuf::from(p),
        }
    }
    let path = Path::new(&task_path);
    let text = std::fs::read_to_string(path).unwrap();
    let search = coplan_driver::cell_search_path(Some(path), &cells).unwrap();
    let analysis = coplan_driver::check_source_at(&text, Some(path), &search);
    let task = coplan_driver::bridge::prepare(&analysis, Some(path), &search).unwrap();
    let mut world = task.world().unwrap();
    let d_max = task.d_schutz_m;
    let tool_arm = task.robots.iter().position(|r| r == "Puma_2").unwrap();
    if scan || design.is_some() {
        let r0 = task.problem.start.isometry().rotation;
        let curve = &task.grasps[tool_arm];
        let rim = Rim::new(r0, |t| curve.at(t).translation.vector);
        let t0: f64 = std::env::var("T0").map_or(1.0 / 7.0, |v| v.parse().unwrap());
        let ks: Vec<_> = world
            .state_indices()
            .into_iter()
            .filter(|k| matches!(world.check(&task.problem.start, *k), Validity::Valid { .. }))
            .collect();
        let scan_drift: f64 =
            std::env::var("DRIFT").map_or(0.0, |v| v.parse::<f64>().unwrap().to_radians());
        let designs: Vec<Design> = match design {
            Some(d) => vec![d],
            None => {
                let mut v = Vec::new();
                for z in [1000.0, 1100.0, 1200.0] {
                    for x in (-6..=6).map(|i| i as f64 * 50.0) {
                        for y in (-10..=-2).map(|i| i as f64 * 50.0) {
                            for b in (0..24).map(|i| i as f64 * 15.0) {
                                v.push(Design {
                                    c0: Vector3::new(x, y, z) * 1e-3,
                                    beta: b.to_radians(),
                                    alpha: 0.5,
                                    drift: scan_drift,
                                });
                            }
                        }
                    }
                }
                v
            }
        };
        if std::env::var("LOCAL").is_ok() {
            // local planner runs along the designed path: from the design at
            // t_a towards the goal space {position of the design at t_b, t_b}
            // (rotation free, as the seed's intermediate goal spaces), and
            // towards "any configuration at t = 1".
            use coplan_driver::planner::{Coordinate, Dof, GoalSpace, TimeDirection, local_plan};
            let d = designs[0];
            let k = ks
                .iter()
                .copied()
                .find(|k| {
                    task.state_name(*k)
                        .contains(&std::env::var("LOCAL").unwrap())
                })
                .unwrap_or(ks[0]);
            println!("state {}", task.state_name(k));
            let mut opts = task.default_options();
            if let Ok(v) = std::env::var("REP") {
                opts.local.repulsion_weight = v.parse().unwrap();
            }
            let mut space = task.problem.space.clone();
            if let Ok(v) = std::env::var("ROT") {
                space.rotation_scale_m_per_rad = v.parse().unwrap();
            }
            if let Ok(v) = std::env::var("TSCALE") {
                space.time_scale_m = v.parse().unwrap();
            }
            let cancel = std::sync::atomic::AtomicBool::new(false);
            let seg: f64 = std::env::var("SEG").map_or(0.05, |v| v.parse().unwrap());
            let mut ta = 0.0;
            while ta < 1.0 - 1e-9 {
                let tb: f64 = (ta + seg).min(1.0);
                let qa = if ta == 0.0 && std::env::var("FROM_START").is_ok() {
                    task.problem.start
                } else {
                    Config::from_isometry(&rim.pose(&d, ta), ta)
                };
                let qb = Config::from_isometry(&rim.pose(&d, tb), tb);
                let goal = GoalSpace::at_time(tb)
                    .with(Coordinate::Pose(Dof::Tx), qb.pose[0])
                    .with(Coordinate::Pose(Dof::Ty), qb.pose[1])
                    .with(Coordinate::Pose(Dof::Tz), qb.pose[2]);
                for (name, g) in [("position", goal), ("t only", GoalSpace::at_time(tb))] {
                    let (path, stats) = local_plan(
                        &space,
                        &mut world,
                        &opts,
                        k,
                        &qa,
                        &g,
                        TimeDirection::Forward,
                        &cancel,
                    );
                    let last = path.configs.last().unwrap();
                    let xl = last.isometry();
                    let xd = rim.pose(&d, last.t);
                    let dyaw = (xd.rotation.inverse() * xl.rotation).angle().to_degrees();
                    let why = match world.check(last, k) {
                        Validity::Valid { .. } => String::new(),
                        Validity::Invalid(r) => r.to_string(),
                    };
                    println!(
                        "  {ta:.2}->{tb:.2} [{name}]: {:?} after {} steps ({} sliding), reached t={:.4}, best distance {:.1} mm, rotation off the design {dyaw:.1}°, pos off {:.0} mm {why}",
                        path.outcome,
                        path.configs.len(),
                        stats.sliding_steps,
                        last.t,
                        path.best_distance_m * 1e3,
                        (xl.translation.vector - xd.translation.vector).norm() * 1e3
                    );
                    if std::env::var("VERBOSE").is_ok()
                        && path.outcome != coplan_driver::planner::LocalOutcome::Arrived
                    {
                        let mut nj = Vec::new();
                        world.normalized_joints(last, k, &mut nj);
                        let j = world.joints(last, k).unwrap();
                        println!(
                            "     joints {:?}\n     normalised {:?}",
                            j.iter()
                                .map(|a| a
                                    .iter()
                                    .map(|v| format!("{:.1}", v.to_degrees()))
                                    .collect::<Vec<_>>())
                                .collect::<Vec<_>>(),
                            nj.iter().map(|v| format!("{v:.3}")).collect::<Vec<_>>()
                        );
                        // the last few configurations
                        let n = path.configs.len();
                        for c in &path.configs[n.saturating_sub(4)..] {
                            println!(
                                "     t={:.5} pose {:?}",
                                c.t,
                                c.pose.iter().map(|v| format!("{v:.4}")).collect::<Vec<_>>()
                            );
                        }
                    }
                }
                ta = tb;
            }
            return;
        }
        if !scan {
            let mut scratch = world.scene().scratch();
            let d = designs[0];
            let a = task.problem.start.isometry();
            let pose_at = |u: f64| -> (Isometry3<f64>, f64) {
                // u in [0, 2]: 0..1 connection at t = 0, 1..2 the design over t
                if u <= 1.0 {
                    (a.lerp_slerp(&rim.pose(&d, 0.0), u), 0.0)
                } else {
                    (rim.pose(&d, u - 1.0), u - 1.0)
                }
            };
            for &k in &ks {
                let mut trace: Trace = Vec::new();
                let mut u: f64 = 0.0;
                let mut du: f64 = 1e-3;
                let mut max_s: f64 = 0.0;
                let mut min_margin = f64::INFINITY;
                let mut fail = None;
                let (x0, t0) = pose_at(0.0);
                let mut prev = Config::from_isometry(&x0, t0);
                let mut checks = 0u64;
                match world.check(&prev, k) {
                    Validity::Valid { q } => trace.push((0.0, x0, q)),
                    Validity::Invalid(r) => fail = Some(r.to_string()),
                }
                while fail.is_none() && u < 2.0 {
                    let un = (u + du).min(2.0);
                    let (x, t) = pose_at(un);
                    let q = Config::from_isometry(&x, t);
                    checks += 1;
                    let j = match world.check(&q, k) {
                        Validity::Valid { q } => q,
                        Validity::Invalid(r) => {
                            fail = Some(format!("at u={un:.5}: {r}"));
                            break;
                        }
                    };
                    let s = world.max_displacement_m(&prev, &q, k);
                    if s > d_max {
                        du *= 0.5;
                        if du < 1e-9 {
                            fail = Some(format!("at u={un:.5}: step {s} does not shrink"));
                        }
                        continue;
                    }
                    max_s = max_s.max(s);
                    let (_, m) = clearance_cost(&world, &mut scratch, &q, &j);
                    min_margin = min_margin.min(m);
                    trace.push((t, x, j));
                    prev = q;
                    u = un;
                    if s < 0.5 * d_max {
                        du *= 1.3;
                    }
                }
                report(&task.state_name(k), (u - 1.0).max(0.0), &trace, fail);
                println!(
                    "    {} configurations, {checks} checks, largest step {:.2} mm (guard layer {:.0} mm), smallest clearance margin {:.1} mm",
                    trace.len(),
                    max_s * 1e3,
                    d_max * 1e3,
                    min_margin * 1e3
                );
                if let Some(o) = &out {
                    write_trace(o, &trace);
                }
            }
            return;
        }
        let mut results = Vec::new();
        for d in &designs {
            for &k in &ks {
                let n = 400;
                let mut reached = t0;
                let mut why = None;
                for i in 0..=n {
                    let t = t0 + (1.0 - t0) * i as f64 / n as f64;
                    let q = Config::from_isometry(&rim.pose(d, t), t);
                    if let Validity::Invalid(r) = world.check(&q, k) {
                        why = Some(r.to_string());
                        break;
                    }
                    reached = t;
                }
                // straight connection START -> design(t0) at t = 0..t0? (pose lerp at t = 0)
                let a = task.problem.start.isometry();
                let b = rim.pose(d, 0.0);
                let mut conn = 1.0;
                if reached >= 1.0 - 1e-9 {
                    for i in 0..=200 {
                        let l = i as f64 / 200.0;
                        let x = a.lerp_slerp(&b, l);
                        if !matches!(
                            world.check(&Config::from_isometry(&x, 0.0), k),
                            Validity::Valid { .. }
                        ) {
                            conn = l;
                            break;
                        }
                    }
                }
                let why = Some(format!("{} conn={conn:.3}", why.unwrap_or_default()));
                results.push((reached + conn * 1e-3, *d, k, why));
            }
        }
        results.sort_by(|a, b| b.0.total_cmp(&a.0));
        for (reached, d, k, why) in results.iter().take(if scan { 25 } else { 64 }) {
            println!(
                "t0={t0:.3}..{reached:.4} c0=({:.0},{:.0},{:.0}) beta={:.0} alpha={} {}: {}",
                d.c0.x * 1e3,
                d.c0.y * 1e3,
                d.c0.z * 1e3,
                d.beta.to_degrees(),
                d.alpha,
                task.state_name(*k),
                why.clone().unwrap_or_default()
            );
        }
        return;
    }
    let start = task.problem.start;
    let mut buf = Vec::new();
    let mut scratch = world.scene().scratch();
    let mut best_overall: Option<(f64, String)> = None;
    for k in world.state_indices() {
        let name = task.state_name(k);
        if only.as_ref().is_some_and(|o| !name.contains(o.as_str())) {
            continue;
        }
        let Validity::Valid { q: j0 } = world.check(&start, k) else {
            continue;
        };
        if beam > 0 {
            let (t, why, trace) = beam_search(&mut world, k, &start, steps, beam, d_max);
            report(&name, t, &trace, why);
            if best_overall.as_ref().is_none_or(|b| t > b.0) {
                best_overall = Some((t, name.clone()));
                if let Some(o) = &out {
                    write_trace(o, &trace);
                }
            }
            continue;
        }
        let mut rng = Rng(0x9E37_79B9_7F4A_7C15 ^ (k.0 as u64 + 1));
        let mut x = start.isometry();
        let mut jprev = j0;
        let mut j6 = [j0[0][5], j0[1][5]];
        let mut j6_range = [(j6[0], j6[0]), (j6[1], j6[1])];
        let mut t = 0.0;
        let mut dt = 1.0 / steps as f64;
        let mut min_margin = f64::INFINITY;
        let mut trace: Vec<(f64, Isometry3<f64>, [[f64; 6]; 2])> = vec![(0.0, x, j0)];
        let mut fail = None;
        let mut evals = 0u64;
        while t < 1.0 - 1e-12 {
            let tn = (t + dt).min(1.0);
            let from = Config::from_isometry(&x, t);
            // candidate evaluation: valid, step within the guard layer
            let mut eval = |world: &mut TwoArmWorld<'_>, cand: &Isometry3<f64>| {
                evals += 1;
                let q = Config::from_isometry(cand, tn);
                let Validity::Valid { q: j } = world.check(&q, k) else {
                    return None;
                };
                let s = world.max_displacement_m(&from, &q, k);
                if s > d_max {
                    return None;
                }
                let (cc, m) = clearance_cost(world, &mut scratch, &q, &j);
                let mut smooth = 0.0;
                for a in 0..2 {
                    for b in 0..6 {
                        smooth += wrap(j[a][b] - jprev[a][b]).powi(2);
                    }
                }
                let c =
                    cost(world, &q, k, &mut buf) + cc + 20.0 * smooth / (dt * steps as f64).powi(2);
                Some((c, j, m))
            };
            let mut best: Option<(f64, Isometry3<f64>, Joints, f64)> =
                eval(&mut world, &x).map(|(c, j, m)| (c, x, j, m));
            let mut sigma_p = 0.008;
            let mut sigma_r = 0.012;
            for round in 0..6 {
                let centre = best.as_ref().map_or(x, |b| b.1);
                for _ in 0..12 {
                    let dp = Vector3::new(rng.normal(), rng.normal(), rng.normal()) * sigma_p;
                    let dr = Vector3::new(rng.normal(), rng.normal(), rng.normal()) * sigma_r;
                    let cand =
                        Isometry3::from_parts(Translation3::from(dp), UnitQuaternion::identity())
                            * centre
                            * Isometry3::from_parts(
                                Translation3::identity(),
                                UnitQuaternion::from_scaled_axis(dr),
                            );
                    if let Some((c, j, m)) = eval(&mut world, &cand) {
                        if best.as_ref().is_none_or(|b| c < b.0) {
                            best = Some((c, cand, j, m));
                        }
                    }
                }
                if best.is_some() && round >= 2 {
                    sigma_p *= 0.6;
                    sigma_r *= 0.6;
                }
            }
            match best {
                Some((_, xb, j, m)) => {
                    for a in 0..2 {
                        j6[a] += wrap(j[a][5] - jprev[a][5]);
                        j6_range[a].0 = j6_range[a].0.min(j6[a]);
                        j6_range[a].1 = j6_range[a].1.max(j6[a]);
                    }
                    min_margin = min_margin.min(m);
                    x = xb;
                    jprev = j;
                    t = tn;
                    trace.push((t, x, j));
                    dt = (dt * 1.5).min(1.0 / steps as f64);
                }
                None => {
                    dt *= 0.5;
                    if dt < 1e-3 / steps as f64 {
                        let q = Config::from_isometry(&x, (t + 1.0 / steps as f64).min(1.0));
                        let why = match world.check(&q, k) {
                            Validity::Valid { .. } => "no small valid step".to_string(),
                            Validity::Invalid(r) => r.to_string(),
                        };
                        fail = Some(why);
                        break;
                    }
                }
            }
        }
        let (lo, hi) = (-266f64.to_radians(), 266f64.to_radians());
        let j6_ok = j6_range.iter().all(|(a, b)| *a >= lo && *b <= hi);
        println!(
            "{name}: reached t={t:.4} ({} poses, {evals} checks), min margin {:.1} mm, \
             joint 6 unwrapped Puma_1 {:.0}..{:.0}°, Puma_2 {:.0}..{:.0}° ({}){}",
            trace.len(),
            min_margin * 1e3,
            j6_range[0].0.to_degrees(),
            j6_range[0].1.to_degrees(),
            j6_range[1].0.to_degrees(),
            j6_range[1].1.to_degrees(),
            if j6_ok {
                "within ±266°"
            } else {
                "BEYOND ±266°"
            },
            fail.map_or(String::new(), |f| format!(" — stops: {f}"))
        );
        if best_overall.as_ref().is_none_or(|b| t > b.0) {
            best_overall = Some((t, name.clone()));
            if let Some(o) = &out {
                let mut s = String::new();
                for (t, x, j) in &trace {
                    let p = x.translation.vector * 1e3;
                    let (r, pch, y) = x.rotation.euler_angles();
                    s += &format!(
                        "{t:.5} {:.1} {:.1} {:.1} {:.2} {:.2} {:.2} | {} | {}\n",
                        p.x,
                        p.y,
                        p.z,
                        r.to_degrees(),
                        pch.to_degrees(),
                        y.to_degrees(),
                        j[0].iter()
                            .map(|v| format!("{:.1}", v.to_degrees()))
                            .collect::<Vec<_>>()
                            .join(" "),
                        j[1].iter()
                            .map(|v| format!("{:.1}", v.to_degrees()))
                            .collect::<Vec<_>>()
                            .join(" "),
                    );
                }
                std::fs::write(o, s).unwrap();
            }
        }
    }
    if let Some((t, name)) = best_overall {
        println!("furthest: {name} t={t:.4}");
    }
}

type Joints = [[f64; 6]; 2];
type Trace = Vec<(f64, Isometry3<f64>, Joints)>;
/// Pose, joints, potential, index of the parent in the previous layer.
type BeamNode = (Isometry3<f64>, Joints, f64, u32);

fn report(name: &str, t: f64, trace: &Trace, why: Option<String>) {
    let mut j6 = [trace[0].2[0][5], trace[0].2[1][5]];
    let mut r = [(j6[0], j6[0]), (j6[1], j6[1])];
    let mut max_step: f64 = 0.0;
    for w in trace.windows(2) {
        for a in 0..2 {
            j6[a] += wrap(w[1].2[a][5] - w[0].2[a][5]);
            r[a].0 = r[a].0.min(j6[a]);
            r[a].1 = r[a].1.max(j6[a]);
            for b in 0..6 {
                max_step = max_step.max(wrap(w[1].2[a][b] - w[0].2[a][b]).abs());
            }
        }
    }
    let lim = 266f64.to_radians();
    println!(
        "{name}: reached t={t:.4} ({} poses), largest joint step {:.2}°, joint 6 unwrapped \
         Puma_1 {:.0}..{:.0}°, Puma_2 {:.0}..{:.0}° ({}){}",
        trace.len(),
        max_step.to_degrees(),
        r[0].0.to_degrees(),
        r[0].1.to_degrees(),
        r[1].0.to_degrees(),
        r[1].1.to_degrees(),
        if r.iter().all(|(a, b)| *a >= -lim && *b <= lim) {
            "within ±266°"
        } else {
            "BEYOND ±266°"
        },
        why.map_or(String::new(), |f| format!(" — stops: {f}"))
    );
}

fn write_trace(o: &Path, trace: &Trace) {
    let mut s = String::new();
    for (t, x, j) in trace {
        let p = x.translation.vector * 1e3;
        let (r, pch, y) = x.rotation.euler_angles();
        let n = x.rotation * Vector3::z();
        s += &format!(
            "{t:.5} {:.1} {:.1} {:.1} {:.2} {:.2} {:.2} n=({:.2},{:.2},{:.2}) | {} | {}\n",
            p.x,
            p.y,
            p.z,
            r.to_degrees(),
            pch.to_degrees(),
            y.to_degrees(),
            n.x,
            n.y,
            n.z,
            j[0].iter()
                .map(|v| format!("{:.1}", v.to_degrees()))
                .collect::<Vec<_>>()
                .join(" "),
            j[1].iter()
                .map(|v| format!("{:.1}", v.to_degrees()))
                .collect::<Vec<_>>()
                .join(" "),
        );
    }
    std::fs::write(o, s).unwrap();
}

/// Beam search over object poses per time layer: every layer keeps the
/// `width` best valid poses (one per cell of a 20 mm / 3° grid), each reached
/// from one of the previous layer by a step within the guard layer.
fn beam_search(
    world: &mut TwoArmWorld<'_>,
    k: KinematicStateIndex,
    start: &Config,
    steps: usize,
    width: usize,
    d_max: f64,
) -> (f64, Option<String>, Trace) {
    use std::collections::HashMap;
    let mut rng = Rng(0x2545_F491_4F6C_DD1D ^ (k.0 as u64 + 7));
    let mut scratch = world.scene().scratch();
    let mut buf = Vec::new();
    // layers: (pose, joints, cost, parent)
    let mut layers: Vec<Vec<BeamNode>> = Vec::new();
    let Validity::Valid { q: j0 } = world.check(start, k) else {
        return (0.0, Some("START invalid".into()), vec![]);
    };
    layers.push(vec![(start.isometry(), j0, 0.0, 0)]);
    let mut why = None;
    let mut t = 0.0;
    let mut times = vec![0.0];
    let mut dt = 1.0 / steps as f64;
    let mut i = 0usize;
    while t < 1.0 - 1e-12 {
        let tn = (t + dt).min(1.0);
        let prev = layers.last().unwrap();
        let mut cells: HashMap<[i64; 5], usize> = HashMap::new();
        let mut next: Vec<BeamNode> = Vec::new();
        let expand = (4 * width / prev.len().max(1)).clamp(3, 40);
        let mut reasons: HashMap<String, usize> = HashMap::new();
        for (pi, (x, jp, _, _)) in prev.iter().enumerate() {
            let from = Config::from_isometry(x, t);
            for e in 0..expand {
                let cand = if e == 0 {
                    *x
                } else {
                    let dp = Vector3::new(rng.normal(), rng.normal(), rng.normal()) * 0.0025;
                    let dr =
                        Vector3::new(0.3 * rng.normal(), 0.3 * rng.normal(), rng.normal()) * 0.005;
                    Isometry3::from_parts(Translation3::from(dp), UnitQuaternion::identity())
                        * x
                        * Isometry3::from_parts(
                            Translation3::identity(),
                            UnitQuaternion::from_scaled_axis(dr),
                        )
                };
                let q = Config::from_isometry(&cand, tn);
                let j = match world.check(&q, k) {
                    Validity::Valid { q: j } => j,
                    Validity::Invalid(r) => {
                        *reasons.entry(r.to_string()).or_default() += 1;
                        continue;
                    }
                };
                if world.max_displacement_m(&from, &q, k) > d_max {
                    *reasons.entry("step beyond guard layer".into()).or_default() += 1;
                    continue;
                }
                let (cc, _) = clearance_cost(world, &mut scratch, &q, &j);
                let c = cost(world, &q, k, &mut buf) + cc;
                let p = cand.translation.vector;
                let n = cand.rotation * Vector3::z();
                let xa = cand.rotation * Vector3::x();
                let key = [
                    (p.x / 0.02).round() as i64,
                    (p.y / 0.02).round() as i64,
                    (p.z / 0.02).round() as i64,
                    (xa.y.atan2(xa.x) / 0.05).round() as i64,
                    ((n.x * 10.0).round() as i64) * 100 + (n.y * 10.0).round() as i64,
                ];
                match cells.get(&key) {
                    Some(&idx) if next[idx].2 <= c => {}
                    Some(&idx) => next[idx] = (cand, j, c, pi as u32),
                    None => {
                        cells.insert(key, next.len());
                        next.push((cand, j, c, pi as u32));
                    }
                }
                let _ = jp;
            }
        }
        if next.len() < 8.min(width) && dt > 1e-3 / steps as f64 {
            dt *= 0.5;
            continue;
        }
        if next.is_empty() {
            let mut r: Vec<_> = reasons.into_iter().collect();
            r.sort_by_key(|(_, n)| std::cmp::Reverse(*n));
            why = Some(format!("{:?}", &r[..r.len().min(3)]));
            break;
        }
        next.sort_by(|a, b| a.2.total_cmp(&b.2));
        next.truncate(width);
        let full = next.len() >= width;
        layers.push(next);
        t = tn;
        times.push(t);
        i += 1;
        if full {
            dt = (dt * 1.2).min(1.0 / steps as f64);
        }
        if i % 200 == 0 {
            let b = &layers.last().unwrap()[0];
            let p = b.0.translation.vector * 1e3;
            eprintln!(
                "  t={tn:.3} beam {} best cost {:.2} centre ({:.0},{:.0},{:.0})",
                layers.last().unwrap().len(),
                b.2,
                p.x,
                p.y,
                p.z
            );
        }
    }
    // back-trace from the best node of the last layer
    let mut trace = Vec::new();
    let mut idx = 0usize;
    for (li, layer) in layers.iter().enumerate().rev() {
        let (x, j, _, parent) = layer[idx];
        trace.push((times[li], x, j));
        idx = parent as usize;
    }
    trace.reverse();
    (t, why, trace)
}

/// A designed plate motion ("polar lock"): the plate turns about its START
/// normal so that the tool point lies in the fixed world direction `beta`
/// from the plate centre; the centre sits at `c0`, the radial change of the
/// rim distance split `alpha : 1 - alpha` between tool and plate.
#[derive(Debug, Clone, Copy)]
struct Design {
    c0: Vector3<f64>,
    beta: f64,
    alpha: f64,
    /// Turn of `beta` from t = 0 to t = 1 (the tool's heading takes part of
    /// the plate's turn).
    drift: f64,
}

struct Rim {
    r0: UnitQuaternion<f64>,
    n: Vector3<f64>,
    e1: Vector3<f64>,
    e2: Vector3<f64>,
    /// (t, rim point in plate coords, unwrapped angle in the plane) samples
    samples: Vec<(f64, Vector3<f64>, f64)>,
}

impl Rim {
    fn new(r0: UnitQuaternion<f64>, at: impl Fn(f64) -> Vector3<f64>) -> Rim {
        let n = r0 * Vector3::z();
        let e1 = (Vector3::x() - n * n.x).normalize();
        let e2 = n.cross(&e1);
        let mut samples = Vec::new();
        let mut prev: Option<f64> = None;
        let m = 20000;
        for i in 0..=m {
            let t = i as f64 / m as f64;
            let r = at(t);
            let w = r0 * r;
            let a = w.dot(&e2).atan2(w.dot(&e1));
            let a = match prev {
                Some(p) => p + wrap(a - p),
                None => a,
            };
            prev = Some(a);
            samples.push((t, r, a));
        }
        Rim {
            r0,
            n,
            e1,
            e2,
            samples,
        }
    }

    fn pose(&self, d: &Design, t: f64) -> Isometry3<f64> {
        let m = self.samples.len() - 1;
        let i = ((t * m as f64).round() as usize).min(m);
        let (_, r, a) = self.samples[i];
        let beta = d.beta + d.drift * t;
        let phi = beta - a;
        let rot =
            UnitQuaternion::from_axis_angle(&nalgebra::Unit::new_normalize(self.n), phi) * self.r0;
        let u = self.e1 * beta.cos() + self.e2 * beta.sin();
        let rw = rot * r;
        let rho = rw.dot(&u);
        let p = d.c0 + u * 0.483 + u * d.alpha * (rho - 0.483);
        let c = p - rw;
        Isometry3::from_parts(Translation3::from(c), rot)
    }
}
