//! The range constraints of the object relation as the planner takes them
//! (thesis 6.6.6): a bound on one of the relation's own DOF, for every t,
//! with constant bounds. Anything else is refused with a message that names
//! the DOF or the quantity and says what the planner would need.

use coplan_plan::{Coordinate, Dof, RangeConstraint};
use coplan_sema::ir::{At, ExprKind, Qualifier, RangeConstraint as IrRange, RelationId, TaskIr};

/// The planner's range constraint of `r`, a constraint of relation `rel`,
/// or why the planner does not take it.
pub(super) fn range_constraint(
    ir: &TaskIr,
    r: &IrRange,
    rel: RelationId,
) -> Result<RangeConstraint, String> {
    let name = &ir.relations[rel].name;
    let (qualifier, dof, at) = match &r.quantity.kind {
        ExprKind::Dof { qualifier, dof, at } => (qualifier, *dof, *at),
        other => {
            return Err(format!(
                "the range on {} in `{name}` bounds no DOF of `{name}`: the planner takes ranges only on `{name}`'s own TX … RZ",
                quantity(other)
            ));
        }
    };
    match qualifier {
        None => {}
        Some(Qualifier::Relation(q)) if *q == rel => {}
        Some(Qualifier::Relation(q)) => {
            return Err(format!(
                "the range on `{dof}` of `{}` is written in `{name}`: the planner takes ranges only on `{name}`'s own DOF",
                ir.relations[*q].name
            ));
        }
        Some(Qualifier::Frame(f)) => {
            return Err(format!(
                "the range on `{dof}` of the frame `{}` is written in `{name}`: the planner takes ranges only on `{name}`'s own DOF",
                ir.frames[*f].name
            ));
        }
    }
    if at != At::Always {
        let when = if at == At::Start { "0" } else { "1" };
        return Err(format!(
            "`{dof}({when})` of `{name}` is a range at one instant: the planner takes ranges that hold for every t (a GOAL or a value constraint fixes one instant)"
        ));
    }
    let constant = |b: &Option<coplan_sema::ir::Bound>| match b {
        Some(b) => b.value_si.map(Some).ok_or(()),
        None => Ok(None),
    };
    let (Ok(lower), Ok(upper)) = (constant(&r.lower), constant(&r.upper)) else {
        return Err(format!(
            "`{dof}` of `{name}` is a range whose bound is not a constant: the planner takes ranges with constant bounds"
        ));
    };
    Ok(RangeConstraint {
        coordinate: Coordinate::Pose(Dof::ALL[dof.index()]),
        lower,
        upper,
    })
}

/// What a bounded quantity is, for messages.
fn quantity(kind: &ExprKind) -> &'static str {
    match kind {
        ExprKind::Dist(..) => "a distance `DIST(…)`",
        ExprKind::Angle(..) => "an angle `ANGLE(…)`",
        ExprKind::Sensor { .. } => "a sensor value",
        ExprKind::RealTime { .. } => "a speed or acceleration",
        ExprKind::Component { .. } => "a vector component",
        ExprKind::Variable(_) => "a real variable",
        _ => "an expression",
    }
}
