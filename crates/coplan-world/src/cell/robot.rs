//! A cell's robots: the URDF found on the search path, the base and tool
//! poses, the tool shapes and the overrides of the joint limits.

use std::sync::Arc;

use coplan_robot::{JointLimits, JointVector, Robot};
use toml::Spanned;

use super::load::Ctx;
use super::raw::{RawLimits, RawRobot, SVec};
use super::shape::shape;
use super::{CellError, CellErrorKind, CellRobot, Resolve, check_reference};

/// A robot of the cell: its URDF, base, tool and limit overrides.
pub(super) fn load_robot(
    ctx: &Ctx<'_>,
    r: &RawRobot,
    i: usize,
    resolve: &dyn Resolve,
) -> Result<CellRobot, CellError> {
    let f = |s: &str| format!("robot[{i}].{s}");
    let (mut robot, urdf_file) = robot_of(ctx, &r.urdf, &f("urdf"), resolve)?;
    let world_from_base = ctx.pose(&r.base, &f("base"))?;
    let flange_from_tcp = ctx.pose_or_identity(r.tool.as_ref(), &f("tool"))?;
    let tool = r
        .tool_shape
        .iter()
        .enumerate()
        .map(|(k, s)| shape(ctx, s, &f(&format!("tool_shape[{k}]")), resolve))
        .collect::<Result<Vec<_>, _>>()?;
    let mut limits: Vec<JointLimits> = robot.joints().iter().map(|j| j.limits).collect();
    if let Some(raw) = &r.limits {
        let overrides = LimitOverrides {
            ctx,
            raw,
            field: f("limits"),
            dof: robot.dof(),
        };
        overrides.narrow_positions(&robot, &mut limits)?;
        overrides.set_rates(&mut robot, &mut limits)?;
    }
    let rest_rad = rest_joints(ctx, r.rest_deg.as_ref(), &f("rest_deg"), &limits)?;
    Ok(CellRobot {
        name: r.name.get_ref().clone(),
        urdf: r.urdf.get_ref().clone(),
        urdf_file,
        robot: Arc::new(robot),
        world_from_base,
        flange_from_tcp,
        tool,
        limits,
        rest_rad,
    })
}

/// The joints an idle arm holds: `rest_deg` (one number per joint, inside the
/// limits), else the zero position clamped into the limits.
fn rest_joints(
    ctx: &Ctx<'_>,
    rest: Option<&SVec>,
    field: &str,
    limits: &[JointLimits],
) -> Result<JointVector, CellError> {
    let mut q = [0.0; 6];
    let Some(v) = rest else {
        for (slot, l) in q.iter_mut().zip(limits) {
            *slot = 0.0f64.clamp(l.lower_rad, l.upper_rad);
        }
        return Ok(q);
    };
    if v.get_ref().len() != limits.len() {
        return Err(ctx.err(
            v.span(),
            field,
            CellErrorKind::BadPoseLength,
            format!(
                "expected {} numbers (one per joint), found {}",
                limits.len(),
                v.get_ref().len()
            ),
        ));
    }
    ctx.finite(v, field)?;
    for (k, ((slot, x), l)) in q.iter_mut().zip(v.get_ref()).zip(limits).enumerate() {
        *slot = x.to_radians();
        if *slot < l.lower_rad - 1e-12 || *slot > l.upper_rad + 1e-12 {
            return Err(ctx.err(
                v.span(),
                field,
                CellErrorKind::BadValue,
                format!(
                    "joint {}: {x}° lies outside its limits [{:.1}°, {:.1}°]",
                    k + 1,
                    l.lower_rad.to_degrees(),
                    l.upper_rad.to_degrees()
                ),
            ));
        }
    }
    Ok(q)
}

/// The robot a cell's `urdf` reference names, and the label of its file.
fn robot_of(
    ctx: &Ctx<'_>,
    urdf: &Spanned<String>,
    field: &str,
    resolve: &dyn Resolve,
) -> Result<(Robot, String), CellError> {
    let reference = urdf.get_ref();
    if let Err(why) = check_reference(reference) {
        return Err(ctx.err(urdf.span(), field, CellErrorKind::UnknownRobot, why));
    }
    let found = resolve
        .robot(reference)
        .map_err(|message| ctx.err(urdf.span(), field, CellErrorKind::BadUrdf, message))?
        .ok_or_else(|| {
            ctx.err(
                urdf.span(),
                field,
                CellErrorKind::UnknownRobot,
                format!("no robot `{reference}` in the robot search path (expected `{reference}/{reference}.urdf`)"),
            )
        })?;
    let robot = Robot::from_urdf_str(&found.text).map_err(|e| {
        ctx.err(
            urdf.span(),
            field,
            CellErrorKind::BadUrdf,
            format!("{}: {e}", found.label),
        )
    })?;
    Ok((robot, found.label))
}

/// A robot's `limits` table: per-joint overrides of the URDF's limits.
struct LimitOverrides<'a> {
    ctx: &'a Ctx<'a>,
    raw: &'a RawLimits,
    /// `robot[i].limits`.
    field: String,
    dof: usize,
}

impl LimitOverrides<'_> {
    /// One number per joint, in radians (the file gives degrees).
    fn per_joint(&self, v: &Option<SVec>, name: &str) -> Result<Option<Vec<f64>>, CellError> {
        let Some(v) = v else { return Ok(None) };
        let (ctx, dof) = (self.ctx, self.dof);
        let field = format!("{}.{name}", self.field);
        if v.get_ref().len() != dof {
            return Err(ctx.err(
                v.span(),
                field,
                CellErrorKind::BadPoseLength,
                format!(
                    "expected {dof} numbers (one per joint), found {}",
                    v.get_ref().len()
                ),
            ));
        }
        ctx.finite(v, &field)?;
        Ok(Some(v.get_ref().iter().map(|x| x.to_radians()).collect()))
    }

    /// `lower_deg` and `upper_deg`, which narrow the URDF's range and never widen it.
    fn narrow_positions(&self, robot: &Robot, limits: &mut [JointLimits]) -> Result<(), CellError> {
        let (ctx, l) = (self.ctx, self.raw);
        let urdf_limits = limits.to_vec();
        if let Some(lo) = self.per_joint(&l.lower_deg, "lower_deg")? {
            for (lim, x) in limits.iter_mut().zip(lo) {
                lim.lower_rad = x;
            }
        }
        if let Some(hi) = self.per_joint(&l.upper_deg, "upper_deg")? {
            for (lim, x) in limits.iter_mut().zip(hi) {
                lim.upper_rad = x;
            }
        }
        let Some(v) = &l.lower_deg.as_ref().or(l.upper_deg.as_ref()) else {
            return Ok(());
        };
        if limits.iter().any(|lim| lim.upper_rad < lim.lower_rad) {
            return Err(ctx.err(
                v.span(),
                self.field.as_str(),
                CellErrorKind::BadValue,
                "a lower limit exceeds its upper limit",
            ));
        }
        if let Some((k, _)) = limits
            .iter()
            .zip(&urdf_limits)
            .enumerate()
            .find(|(_, (l, u))| {
                l.lower_rad < u.lower_rad - 1e-12 || l.upper_rad > u.upper_rad + 1e-12
            })
        {
            return Err(ctx.err(
                v.span(),
                self.field.as_str(),
                CellErrorKind::BadValue,
                format!(
                    "joint {} (`{}`): a cell may only narrow the URDF's position limits [{:.1}°, {:.1}°]",
                    k + 1,
                    robot.joints()[k].name,
                    urdf_limits[k].lower_rad.to_degrees(),
                    urdf_limits[k].upper_rad.to_degrees()
                ),
            ));
        }
        Ok(())
    }

    /// `velocity_deg_s` and `acceleration_deg_s2`, each positive; the
    /// accelerations also go to the robot.
    fn set_rates(&self, robot: &mut Robot, limits: &mut [JointLimits]) -> Result<(), CellError> {
        let (ctx, l) = (self.ctx, self.raw);
        for (name, vals, vel) in [
            (
                "velocity_deg_s",
                self.per_joint(&l.velocity_deg_s, "velocity_deg_s")?,
                true,
            ),
            (
                "acceleration_deg_s2",
                self.per_joint(&l.acceleration_deg_s2, "acceleration_deg_s2")?,
                false,
            ),
        ] {
            let Some(vals) = vals else { continue };
            let raw = if vel {
                &l.velocity_deg_s
            } else {
                &l.acceleration_deg_s2
            };
            let span = raw.as_ref().map_or(0..0, Spanned::span);
            let field = format!("{}.{name}", self.field);
            if vals.iter().any(|x| *x <= 0.0) {
                return Err(ctx.err(
                    span,
                    field,
                    CellErrorKind::NegativeSize,
                    "every limit must be positive",
                ));
            }
            for (lim, x) in limits.iter_mut().zip(&vals) {
                if vel {
                    lim.velocity_rad_s = *x;
                } else {
                    lim.acceleration_rad_s2 = Some(*x);
                }
            }
            if !vel {
                robot
                    .set_acceleration_limits(&vals)
                    .map_err(|e| ctx.err(span, field, CellErrorKind::BadValue, e.to_string()))?;
            }
        }
        Ok(())
    }
}
