//! The nominal path of a sensor-guided relation (decision 0013).
//!
//! A relation with a START (written, or the relative pose of its two frames
//! in the cell) whose DOF are each
//! - *given*: a value or a function of t, as in a determined relation;
//! - *held*: under a FORCE/TORQUE set-point, `TRACK(dof)`, `SPEED(dof) = 0`,
//!   or not mentioned at all: the DOF keeps its START value in the nominal
//!   path, and the controller's compliance moves it at run time;
//! - *advanced*: `SPEED(dof) = v` with v ≠ 0: the DOF moves at v for a
//!   bounded guard length, a guarded move whose end the relation's
//!   termination condition (e.g. `STEHT_AN : FORCE(TZ) > F N`) decides at
//!   run time.
//!
//! The guard length is [`GUARD_LENGTH_M`] for a translation and
//! [`GUARD_ANGLE_RAD`] for a rotation: the cells model no holes or contact
//! surfaces to measure the distance to contact in, and the bound is what the
//! controller travels at most before it reports that the condition never
//! came. The nominal path covers `[0, guard]` over t ∈ [0, 1]; the motion's
//! duration follows from the speed (`guard / |v|`, the shortest over several
//! advanced DOF so that none passes its guard), which time scaling takes as
//! the relation's DURATION ([`GuardedMotion::duration_s`]).

use std::sync::Arc;

use coplan_diagnostics::{Diagnostic, Span};
use coplan_sema::ir::{FrameId, FrameRole, RealTimeKind, Relation, TaskIr};
use coplan_values::Dof;
use coplan_world::{Cell, Pose, PoseCurve};

use super::{codes, curves, unsupported};

/// The guard length of an advanced translation (m).
pub const GUARD_LENGTH_M: f64 = 0.050;

/// The guard length of an advanced rotation (rad): 45°.
pub const GUARD_ANGLE_RAD: f64 = std::f64::consts::FRAC_PI_4;

/// Why a DOF holds its START value in the nominal path.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum HeldBy {
    /// A FORCE or TORQUE set-point on it.
    SetPoint,
    /// `TRACK(dof)`.
    Track,
    /// `SPEED(dof) = 0`.
    ZeroSpeed,
    /// Nothing constrains it.
    Unmentioned,
}

/// How one DOF moves in the nominal path.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum DofMotion {
    /// A value or function of t.
    Given,
    /// Keeps its START value; the controller's compliance moves it.
    Held(HeldBy),
    /// Moves at `speed` (m/s or rad/s) until the termination condition, at
    /// most its guard length.
    Advanced {
        /// The set speed.
        speed: f64,
    },
}

/// What the nominal path of a sensor-guided relation does per DOF, for the
/// program's guarded phase.
#[derive(Clone, Debug, PartialEq)]
pub struct GuardedMotion {
    /// The relation's name.
    pub relation: String,
    /// Per DOF (`Dof::index` order).
    pub dofs: [DofMotion; 6],
    /// The relation's pose at t = 0, six DOF in SI.
    pub start: [f64; 6],
    /// The duration of the guarded move (s), `None` when nothing advances.
    pub duration_s: Option<f64>,
}

impl GuardedMotion {
    /// Whether a DOF advances (the motion is a guarded move).
    pub fn is_guarded(&self) -> bool {
        self.dofs
            .iter()
            .any(|d| matches!(d, DofMotion::Advanced { .. }))
    }

    /// How far DOF `i` travels over the nominal path (m or rad).
    pub fn travel(&self, i: usize) -> f64 {
        match (self.dofs[i], self.duration_s) {
            (DofMotion::Advanced { speed }, Some(d)) => speed * d,
            _ => 0.0,
        }
    }
}

/// The nominal path of sensor-guided relation `r` as `target_from_source(t)`,
/// and what it does per DOF. `cell_start` is the relative pose of the two
/// frames in the cell ([`cell_start`]), used when `r` has no START.
#[allow(clippy::result_large_err)]
pub fn nominal_curve(
    r: &Relation,
    cell_start: Option<&Pose>,
) -> Result<(PoseCurve, GuardedMotion), Diagnostic> {
    let c = &r.constraints;
    let start = match (&c.start, cell_start) {
        (Some(p), _) => p
            .dofs_si
            .ok_or_else(|| unsupported(p.span, "the START is not a constant pose"))?,
        (None, Some(p)) => coplan_values::pose::dofs_from_pose(p),
        (None, None) => return Err(missing_start(r)),
    };
    let mut dofs = [DofMotion::Held(HeldBy::Unmentioned); 6];
    let mut given: [Option<curves::DofValue>; 6] = Default::default();
    for s in &c.set_points {
        dofs[s.dof.index()] = DofMotion::Held(HeldBy::SetPoint);
    }
    for t in &c.track {
        dofs[t.dof.index()] = DofMotion::Held(HeldBy::Track);
    }
    for rt in c
        .real_time
        .iter()
        .filter(|rt| rt.kind == RealTimeKind::Speed)
    {
        let Some(dof) = rt.dof else { continue };
        if rt.op != coplan_values::CompareOp::Eq {
            continue;
        }
        let v = rt.value_si.ok_or_else(|| {
            unsupported(
                rt.span,
                format!("the speed of `{dof}` in `{}` is not a constant", r.name),
            )
        })?;
        dofs[dof.index()] = if v == 0.0 {
            DofMotion::Held(HeldBy::ZeroSpeed)
        } else {
            DofMotion::Advanced { speed: v }
        };
    }
    for (i, v) in curves::given_dofs(r)?.into_iter().enumerate() {
        if v.is_some() {
            dofs[i] = DofMotion::Given;
            given[i] = v;
        }
    }
    let duration_s = guarded_duration(&dofs);
    let motion = GuardedMotion {
        relation: r.name.clone(),
        dofs,
        start,
        duration_s,
    };
    let travel: [f64; 6] = std::array::from_fn(|i| motion.travel(i));
    let given = Arc::new(given);
    let curve = if given.iter().all(Option::is_none) && travel.iter().all(|d| *d == 0.0) {
        PoseCurve::Fixed(coplan_values::pose::pose_from_dofs(&start))
    } else {
        PoseCurve::Dofs(Arc::new(move |t| {
            std::array::from_fn(|i| match &given[i] {
                Some(v) => v.at(t),
                None => start[i] + travel[i] * t,
            })
        }))
    };
    Ok((curve, motion))
}

/// The shortest time in which an advanced DOF covers its guard length.
fn guarded_duration(dofs: &[DofMotion; 6]) -> Option<f64> {
    dofs.iter()
        .enumerate()
        .filter_map(|(i, d)| match d {
            DofMotion::Advanced { speed } => {
                let guard = if Dof::ALL[i].is_translation() {
                    GUARD_LENGTH_M
                } else {
                    GUARD_ANGLE_RAD
                };
                Some(guard / speed.abs())
            }
            _ => None,
        })
        .reduce(f64::min)
}

/// `CP5011` at a sensor-guided relation without START whose frames have no
/// poses in the cell.
fn missing_start(r: &Relation) -> Diagnostic {
    let span: Span = r.span;
    Diagnostic::error(
        codes::GUARDED_START_MISSING.code,
        span,
        format!(
            "`{}` has no START, and its two frames have no poses in the cell to start from: the nominal path of its guarded motion has no beginning",
            r.name
        ),
    )
    .with_help(format!(
        "write the pose the motion begins at: `{} : START : (x, y, z, rx, ry, rz) AND …`",
        r.name
    ))
}

/// The relative pose `target_from_source` of relation `r`'s two frames in
/// `cell`, when both have a pose there (the world, a cell obstacle, a placed
/// cell object, or a named frame of one).
pub fn cell_start(ir: &TaskIr, cell: &Cell, r: &Relation) -> Option<Pose> {
    let source = cell_pose(ir, cell, r.source)?;
    let target = cell_pose(ir, cell, r.target)?;
    Some(target.inverse() * source)
}

/// The pose of frame `f` in the world as the cell gives it.
fn cell_pose(ir: &TaskIr, cell: &Cell, f: FrameId) -> Option<Pose> {
    match &ir.frames.get(f)?.role {
        FrameRole::World => Some(Pose::identity()),
        FrameRole::Object { cell_object } => cell
            .obstacle(cell_object)
            .map(|o| o.world_from_obstacle)
            .or_else(|| cell.object(cell_object)?.world_from_object),
        FrameRole::NamedFrame {
            world_from_frame, ..
        } => *world_from_frame,
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use coplan_world::CellSearchPath;

    const INSERTION: &str = "TASK: Einsetzen_Test
ENVIRONMENT: Zwei_Pumas
GRAPH:
  EFFECTOR Puma_1, Puma_2
  OBJECT   Bolzen, Passung
  FRAME    Welt
  Greifpunkt_1 : Puma_1 -> Bolzen
  Greifpunkt_2 : Puma_2 -> Passung
  Einsetzen    : Bolzen -> Passung
  Ablegen      : Passung -> Welt
RELATIONS:
  Greifpunkt_1 : FIXED : (0, 0, -40, 0, 0, 0)
  Greifpunkt_2 : FIXED : (40, 20, 10, 0, 90, 0)
  Einsetzen :
    START : (0, 0, 50, 180, 0, 0) AND
    FORCE(TX) = 0 N AND
    TRACK(TY) AND
    SPEED(TZ) = -4 mm/s AND
    SPEED(RZ) = 0 grad/s
    TERMINATION:
      STEHT_AN : FORCE(TZ) < -10 N
  Ablegen : FORCE(TZ) = 5 N
TERMINATION_CONDITIONS:
  FERTIG : STEHT_AN
";

    fn ir(text: &str) -> TaskIr {
        crate::check_source_at(text, None, &CellSearchPath::new())
            .ir
            .expect("the task has an IR")
    }

    fn relation<'a>(ir: &'a TaskIr, name: &str) -> &'a Relation {
        &ir.relations[ir.relation_id(name).expect("relation")]
    }

    fn cell() -> Cell {
        super::super::load_cell("Zwei_Pumas", None, &CellSearchPath::new()).unwrap()
    }

    #[test]
    fn held_dofs_stay_at_start_and_the_advanced_one_moves_v_times_the_duration() {
        let ir = ir(INSERTION);
        let (curve, motion) = nominal_curve(relation(&ir, "Einsetzen"), None).unwrap();
        assert_eq!(
            motion.dofs,
            [
                DofMotion::Held(HeldBy::SetPoint),
                DofMotion::Held(HeldBy::Track),
                DofMotion::Advanced { speed: -0.004 },
                DofMotion::Held(HeldBy::Unmentioned),
                DofMotion::Held(HeldBy::Unmentioned),
                DofMotion::Held(HeldBy::ZeroSpeed),
            ]
        );
        assert!(motion.is_guarded());
        let duration = motion.duration_s.unwrap();
        assert!((duration - GUARD_LENGTH_M / 0.004).abs() < 1e-9);
        assert!((motion.travel(2) + 0.004 * duration).abs() < 1e-12);
        let start = curve.at(0.0);
        for t in [0.25, 0.5, 1.0] {
            let p = curve.at(t);
            let d = p.translation.vector - start.translation.vector;
            assert!(d.x.abs() < 1e-12 && d.y.abs() < 1e-12, "{d:?}");
            assert!((d.z - motion.travel(2) * t).abs() < 1e-12, "{d:?}");
            assert!(p.rotation.angle_to(&start.rotation) < 1e-12);
        }
        assert!((start.translation.vector.z - 0.05).abs() < 1e-12);
    }

    #[test]
    fn without_start_the_cell_poses_give_it_or_cp5011_names_the_start_to_write() {
        let text = INSERTION.replace("    START : (0, 0, 50, 180, 0, 0) AND\n", "");
        let ir = ir(&text);
        let cell = cell();
        let einsetzen = relation(&ir, "Einsetzen");
        // The bolt is carried: it has no pose in the cell.
        assert!(cell_start(&ir, &cell, einsetzen).is_none());
        let d = nominal_curve(einsetzen, None).unwrap_err();
        assert_eq!(d.code.code, "CP5011");
        assert!(
            d.help.iter().any(|h| h.contains("Einsetzen : START")),
            "{d:?}"
        );
        // The fit lies in the cell: its relation to the world starts there.
        let ablegen = relation(&ir, "Ablegen");
        let start = cell_start(&ir, &cell, ablegen).expect("both frames placed");
        let (curve, motion) = nominal_curve(ablegen, Some(&start)).unwrap();
        assert!(!motion.is_guarded() && motion.duration_s.is_none());
        let p = curve.at(0.7).translation.vector;
        assert!(
            (p - nalgebra::Vector3::new(-0.15, -0.15, 1.0)).norm() < 1e-9,
            "{p:?}"
        );
    }
}
