//! The built-in selectors and functions of the language.

use coplan_values::Dof;

use super::{
    Argument, Builtin, BuiltinKind, Component, Function, Measure, Quantity, RealTimeKind,
    SetPointKind,
};

const TRANSLATIONS: &[Dof] = &[Dof::Tx, Dof::Ty, Dof::Tz];
const ROTATIONS: &[Dof] = &[Dof::Rx, Dof::Ry, Dof::Rz];

#[allow(clippy::too_many_arguments)]
const fn builtin(
    name: &'static str,
    aliases: &'static [&'static str],
    kind: BuiltinKind,
    argument: Argument,
    result: Quantity,
    signature: &'static str,
    doc: &'static str,
    thesis: &'static str,
) -> Builtin {
    Builtin {
        name,
        aliases,
        kind,
        argument,
        result,
        signature,
        doc,
        thesis,
    }
}

const fn dof(name: &'static str, dof: Dof, signature: &'static str, doc: &'static str) -> Builtin {
    builtin(
        name,
        &[],
        BuiltinKind::Dof(dof),
        Argument::Time,
        Quantity::OfDof,
        signature,
        doc,
        "5.2.1",
    )
}

const fn component(
    name: &'static str,
    component: Component,
    result: Quantity,
    signature: &'static str,
    doc: &'static str,
) -> Builtin {
    builtin(
        name,
        &[],
        BuiltinKind::Component(component),
        Argument::None,
        result,
        signature,
        doc,
        "5.2.2",
    )
}

const fn function(
    name: &'static str,
    alias: &'static [&'static str],
    function: Function,
    (argument, result): (Argument, Quantity),
    signature: &'static str,
    doc: &'static str,
) -> Builtin {
    builtin(
        name,
        alias,
        BuiltinKind::Function(function),
        argument,
        result,
        signature,
        doc,
        "5.2.1",
    )
}

/// Every built-in selector and function: the DOFs, the frame components,
/// the sensors and real-time selectors, the measures, the real functions.
pub const BUILTINS: &[Builtin] = {
    use Argument as A;
    use Quantity as Q;
    &[
        dof(
            "TX",
            Dof::Tx,
            "Real, mm",
            "Translation along X of the relation's transform (in the reference frame); `TX(t)`, `TX(0)`, `TX(1)`.",
        ),
        dof(
            "TY",
            Dof::Ty,
            "Real, mm",
            "Translation along Y of the relation's transform; `TY(t)`, `TY(0)`, `TY(1)`.",
        ),
        dof(
            "TZ",
            Dof::Tz,
            "Real, mm",
            "Translation along Z of the relation's transform; `TZ(t)`, `TZ(0)`, `TZ(1)`.",
        ),
        dof(
            "RX",
            Dof::Rx,
            "Real, degrees",
            "Roll: rotation about X (Paul's roll-pitch-yaw); `RX(t)`, `RX(0)`, `RX(1)`.",
        ),
        dof(
            "RY",
            Dof::Ry,
            "Real, degrees",
            "Pitch: rotation about Y (Paul's roll-pitch-yaw); `RY(t)`, `RY(0)`, `RY(1)`.",
        ),
        dof(
            "RZ",
            Dof::Rz,
            "Real, degrees",
            "Yaw: rotation about Z (Paul's roll-pitch-yaw); `RZ(t)`, `RZ(0)`, `RZ(1)`.",
        ),
        component(
            "ORIGIN",
            Component::Origin,
            Q::Point,
            "Point / Vector, mm",
            "`F.ORIGIN`: the frame's origin (in world coordinates; for a relation, in its reference frame).",
        ),
        component(
            "X_VECTOR",
            Component::Vector(0),
            Q::Vector,
            "Vector, unitless",
            "`F.X_VECTOR`: the frame's X unit vector.",
        ),
        component(
            "Y_VECTOR",
            Component::Vector(1),
            Q::Vector,
            "Vector, unitless",
            "`F.Y_VECTOR`: the frame's Y unit vector.",
        ),
        component(
            "Z_VECTOR",
            Component::Vector(2),
            Q::Vector,
            "Vector, unitless",
            "`F.Z_VECTOR`: the frame's Z unit vector.",
        ),
        component(
            "X_AXIS",
            Component::Axis(0),
            Q::Axis,
            "Axis",
            "`F.X_AXIS`: the line through the origin along X.",
        ),
        component(
            "Y_AXIS",
            Component::Axis(1),
            Q::Axis,
            "Axis",
            "`F.Y_AXIS`: the line through the origin along Y.",
        ),
        component(
            "Z_AXIS",
            Component::Axis(2),
            Q::Axis,
            "Axis",
            "`F.Z_AXIS`: the line through the origin along Z.",
        ),
        component(
            "XY_PLANE",
            Component::Plane(2),
            Q::Plane,
            "Plane",
            "`F.XY_PLANE`: the plane through the origin with normal Z.",
        ),
        component(
            "XZ_PLANE",
            Component::Plane(1),
            Q::Plane,
            "Plane",
            "`F.XZ_PLANE`: the plane through the origin with normal Y.",
        ),
        component(
            "YZ_PLANE",
            Component::Plane(0),
            Q::Plane,
            "Plane",
            "`F.YZ_PLANE`: the plane through the origin with normal X.",
        ),
        builtin(
            "FORCE",
            &[],
            BuiltinKind::Sensor(SetPointKind::Force),
            A::Dof {
                dofs: TRANSLATIONS,
                optional: false,
            },
            Q::Force,
            "Real, N",
            "`FORCE(TX|TY|TZ)`: the measured force along an axis of the relation's frame (set-point with `=`, bound otherwise).",
            "5.5",
        ),
        builtin(
            "TORQUE",
            &[],
            BuiltinKind::Sensor(SetPointKind::Torque),
            A::Dof {
                dofs: ROTATIONS,
                optional: false,
            },
            Q::Torque,
            "Real, Nm",
            "`TORQUE(RX|RY|RZ)`: the measured torque about an axis of the relation's frame (set-point with `=`, bound otherwise).",
            "5.5",
        ),
        builtin(
            "SPEED",
            &[],
            BuiltinKind::RealTime(RealTimeKind::Speed),
            A::Dof {
                dofs: &Dof::ALL,
                optional: true,
            },
            Q::Speed,
            "Real, mm/s or deg/s",
            "`SPEED[(dof)]`: speed of one DOF, or without a DOF the speed of the moving frame's origin.",
            "5.4",
        ),
        builtin(
            "ACCELERATION",
            &[],
            BuiltinKind::RealTime(RealTimeKind::Acceleration),
            A::Dof {
                dofs: &Dof::ALL,
                optional: true,
            },
            Q::Acceleration,
            "Real, mm/s² or deg/s²",
            "`ACCELERATION[(dof)]`: acceleration of one DOF, or of the moving frame's origin.",
            "5.4",
        ),
        builtin(
            "DURATION",
            &[],
            BuiltinKind::RealTime(RealTimeKind::Duration),
            A::None,
            Q::Time,
            "Real, s",
            "The real time the task takes (after time scaling).",
            "5.4",
        ),
        builtin(
            "DIST",
            &["DISTANCE"],
            BuiltinKind::Measure(Measure::Dist),
            A::Components,
            Q::Length,
            "Real, mm",
            "`DIST(a, b)`: distance between two frame components (points, axes, planes; appendix B). Alias `DISTANCE`.",
            "5.2.2, appendix B",
        ),
        builtin(
            "ANGLE",
            &[],
            BuiltinKind::Measure(Measure::Angle),
            A::Components,
            Q::Angle,
            "Real, degrees",
            "`ANGLE(a, b)`: angle between two axes or planes (a point has no angle).",
            "5.2.2, appendix B",
        ),
        builtin(
            "CROSS",
            &[],
            BuiltinKind::Cross,
            A::Components,
            Q::Vector,
            "Vector",
            "`CROSS(a, b)`: the cross product (also `a × b`).",
            "5.2.2",
        ),
        function(
            "EXP",
            &["exp"],
            Function::Exp,
            (A::PureNumber, Q::PureNumber),
            "Real → Real",
            "The exponential function.",
        ),
        function(
            "SQRT",
            &["sqrt"],
            Function::Sqrt,
            (A::Real, Q::SquareRoot),
            "Real → Real",
            "The square root.",
        ),
        function(
            "SIN",
            &["sin"],
            Function::Sin,
            (A::Angle, Q::PureNumber),
            "angle → Real",
            "Sine; a unitless argument is radians, an angle argument is converted.",
        ),
        function(
            "COS",
            &["cos"],
            Function::Cos,
            (A::Angle, Q::PureNumber),
            "angle → Real",
            "Cosine; a unitless argument is radians, an angle argument is converted.",
        ),
        function(
            "TAN",
            &["tan"],
            Function::Tan,
            (A::Angle, Q::PureNumber),
            "angle → Real",
            "Tangent; a unitless argument is radians, an angle argument is converted.",
        ),
        function(
            "ACOS",
            &["acos"],
            Function::Acos,
            (A::PureNumber, Q::Angle),
            "Real → angle",
            "Arc cosine; returns an angle.",
        ),
        function(
            "ASIN",
            &["asin"],
            Function::Asin,
            (A::PureNumber, Q::Angle),
            "Real → angle",
            "Arc sine; returns an angle.",
        ),
        function(
            "ATAN",
            &["atan"],
            Function::Atan,
            (A::PureNumber, Q::Angle),
            "Real → angle",
            "Arc tangent; returns an angle.",
        ),
        function(
            "LOG",
            &["log"],
            Function::Log,
            (A::PureNumber, Q::PureNumber),
            "Real → Real",
            "The natural logarithm.",
        ),
    ]
};
