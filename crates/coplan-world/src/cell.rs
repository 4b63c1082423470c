//! Cells (the seed's ENVIRONMENTs, 5.1): robots at their bases, obstacles and
//! manipulated objects with named frames, loaded from TOML (`docs/cells.md`).
//!
//! Every length in a cell file is millimetres and every angle degrees, as in
//! the task language; poses are `[x, y, z, rx, ry, rz]` (Paul RPY). The loader
//! converts everything once to SI. Every error names the file, the line and
//! column, and the field (`robot[1].base`).

use std::collections::BTreeMap;
use std::ops::Range;
use std::sync::Arc;

use coplan_robot::{JointLimits, JointVector, Robot};
use nalgebra::{Point3, Vector3};
use serde::Deserialize;
use toml::Spanned;

use crate::geometry::{Geometry, Solid, obj_vertices};
use crate::pose::{Pose, pose_from_language};

/// Guard layer used when a cell does not set `guard_layer_mm` (metres).
pub const DEFAULT_GUARD_LAYER_M: f64 = 0.010;

/// A loaded cell: everything in SI units.
#[derive(Debug, Clone)]
pub struct Cell {
    /// The ENVIRONMENT name (the file stem).
    pub name: String,
    /// Where the cell came from, as used in messages (`robots/cells/Zwei_Pumas.toml`).
    pub file: String,
    pub description: String,
    /// The guard layer `d_schutz` (seed 6.6.1) planners use by default, metres.
    pub guard_layer_m: f64,
    /// The cube both arms reach, for free-space measurements (seed 6.8).
    pub workspace: Option<WorkspaceBox>,
    pub robots: Vec<CellRobot>,
    pub obstacles: Vec<Obstacle>,
    pub objects: Vec<CellObject>,
    /// Pairs of body names that may touch (`"Block"`, `"Puma_1/tool"`; a bare
    /// robot name stands for all its links).
    pub allowed_contacts: Vec<(String, String)>,
}

/// An axis-aligned box in world coordinates (metres).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WorkspaceBox {
    pub min_m: Point3<f64>,
    pub max_m: Point3<f64>,
}

/// A robot placed in a cell.
#[derive(Clone)]
pub struct CellRobot {
    /// The name tasks use as EFFECTOR (`Puma_1`).
    pub name: String,
    /// The URDF reference as written in the cell (`puma560`).
    pub urdf: String,
    /// Where the URDF was found, for messages.
    pub urdf_file: String,
    pub robot: Arc<Robot>,
    pub world_from_base: Pose,
    /// Flange → tool centre point (the EFFECTOR frame of the task).
    pub flange_from_tcp: Pose,
    /// Collision solids of the tool (gripper), in the flange frame.
    pub tool: Vec<Solid>,
    /// Effective limits of the actuated joints (URDF, then the cell's overrides).
    pub limits: Vec<JointLimits>,
}

impl std::fmt::Debug for CellRobot {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("CellRobot")
            .field("name", &self.name)
            .field("urdf", &self.urdf)
            .field("urdf_file", &self.urdf_file)
            .field("world_from_base", &self.world_from_base)
            .field("flange_from_tcp", &self.flange_from_tcp)
            .field("tool", &self.tool)
            .field("limits", &self.limits)
            .finish_non_exhaustive()
    }
}

impl CellRobot {
    /// Lower position limits of the actuated joints (radians).
    pub fn lower_rad(&self) -> JointVector {
        let mut q = [f64::NEG_INFINITY; 6];
        for (slot, l) in q.iter_mut().zip(&self.limits) {
            *slot = l.lower_rad;
        }
        q
    }
    /// Upper position limits of the actuated joints (radians).
    pub fn upper_rad(&self) -> JointVector {
        let mut q = [f64::INFINITY; 6];
        for (slot, l) in q.iter_mut().zip(&self.limits) {
            *slot = l.upper_rad;
        }
        q
    }
}

/// A fixed obstacle.
#[derive(Debug, Clone, PartialEq)]
pub struct Obstacle {
    pub name: String,
    pub world_from_obstacle: Pose,
    pub solids: Vec<Solid>,
    /// Named frames on the obstacle (`Tisch.Tischkante`): `obstacle_from_frame`.
    pub frames: BTreeMap<String, Pose>,
}

/// A manipulated object: its origin frame is the object's name in tasks.
#[derive(Debug, Clone, PartialEq)]
pub struct CellObject {
    pub name: String,
    /// Where the object rests when no task relation moves it (`world_from_object`),
    /// for tasks whose object pose "comes from the ENVIRONMENT".
    pub world_from_object: Option<Pose>,
    pub solids: Vec<Solid>,
    /// Named auxiliary frames: `object_from_frame`.
    pub frames: BTreeMap<String, Pose>,
}

impl Cell {
    pub fn robot(&self, name: &str) -> Option<&CellRobot> {
        self.robots.iter().find(|r| r.name == name)
    }
    pub fn object(&self, name: &str) -> Option<&CellObject> {
        self.objects.iter().find(|o| o.name == name)
    }
    pub fn obstacle(&self, name: &str) -> Option<&Obstacle> {
        self.obstacles.iter().find(|o| o.name == name)
    }
    /// A named frame of an object (`object_from_frame`) or an obstacle
    /// (`obstacle_from_frame`), as tasks write `Owner.Frame`.
    pub fn named_frame(&self, owner: &str, frame: &str) -> Option<&Pose> {
        self.object(owner)
            .and_then(|o| o.frames.get(frame))
            .or_else(|| self.obstacle(owner).and_then(|o| o.frames.get(frame)))
    }
    /// Whether `name` is a robot, an obstacle or an object of the cell.
    pub fn has_name(&self, name: &str) -> bool {
        self.robot(name).is_some() || self.object(name).is_some() || self.obstacle(name).is_some()
    }
}

/// What went wrong in a cell file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum CellErrorKind {
    Syntax,
    UnknownField,
    MissingField,
    WrongType,
    UnknownRobot,
    BadUrdf,
    DuplicateName,
    BadPoseLength,
    NegativeSize,
    UnknownGeometryKind,
    MissingGeometryField,
    UnknownName,
    BadMesh,
    BadValue,
}

/// Errors of cell lookup and loading. `Invalid` always carries file, line,
/// column (1-based) and the field path.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum CellError {
    #[error("invalid environment name `{name}`: {reason}")]
    InvalidName { name: String, reason: &'static str },
    #[error("no cell named `{name}` in the cell search path (searched: {})", searched.join(", "))]
    NotFound { name: String, searched: Vec<String> },
    #[error("{file}: cannot read: {message}")]
    Io { file: String, message: String },
    #[error("{file}:{line}:{column}: `{field}`: {message}")]
    Invalid {
        file: String,
        line: usize,
        column: usize,
        field: String,
        kind: CellErrorKind,
        message: String,
    },
}

impl CellError {
    /// The kind of an `Invalid` error.
    pub fn kind(&self) -> Option<CellErrorKind> {
        match self {
            CellError::Invalid { kind, .. } => Some(*kind),
            _ => None,
        }
    }
}

// ---------------------------------------------------------------------------
// Raw (file) representation

type SVec = Spanned<Vec<f64>>;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawCell {
    #[serde(default)]
    description: Option<String>,
    #[serde(default)]
    guard_layer_mm: Option<Spanned<f64>>,
    #[serde(default)]
    workspace: Option<RawWorkspace>,
    #[serde(default)]
    robot: Vec<RawRobot>,
    #[serde(default)]
    obstacle: Vec<RawObstacle>,
    #[serde(default)]
    object: Vec<RawObject>,
    #[serde(default)]
    allowed_contact: Vec<RawContact>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawWorkspace {
    min_mm: SVec,
    max_mm: SVec,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawRobot {
    name: Spanned<String>,
    urdf: Spanned<String>,
    base: SVec,
    #[serde(default)]
    tool: Option<SVec>,
    #[serde(default)]
    tool_shape: Vec<RawShape>,
    #[serde(default)]
    limits: Option<RawLimits>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawLimits {
    #[serde(default)]
    lower_deg: Option<SVec>,
    #[serde(default)]
    upper_deg: Option<SVec>,
    #[serde(default)]
    velocity_deg_s: Option<SVec>,
    #[serde(default)]
    acceleration_deg_s2: Option<SVec>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawShape {
    kind: Spanned<String>,
    #[serde(default)]
    pose: Option<SVec>,
    #[serde(default)]
    size_mm: Option<SVec>,
    #[serde(default)]
    radius_mm: Option<Spanned<f64>>,
    #[serde(default)]
    length_mm: Option<Spanned<f64>>,
    #[serde(default)]
    file: Option<Spanned<String>>,
    #[serde(default)]
    scale: Option<Spanned<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawObstacle {
    name: Spanned<String>,
    #[serde(default)]
    pose: Option<SVec>,
    shape: Vec<RawShape>,
    #[serde(default)]
    frames: BTreeMap<String, SVec>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawObject {
    name: Spanned<String>,
    #[serde(default)]
    pose: Option<SVec>,
    shape: Vec<RawShape>,
    #[serde(default)]
    frames: BTreeMap<String, SVec>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawContact {
    a: Spanned<String>,
    b: Spanned<String>,
}

// ---------------------------------------------------------------------------
// Resolution of files a cell refers to

/// A text file found for a reference, with a label for messages.
#[derive(Debug, Clone)]
pub(crate) struct Resolved {
    pub label: String,
    pub text: String,
}

/// Finds the URDFs and mesh files a cell refers to. Implemented by the search path.
pub(crate) trait Resolve {
    /// A robot reference such as `puma560` (`Err`: a file was found but
    /// may not or cannot be read, with why).
    fn robot(&self, reference: &str) -> Result<Option<Resolved>, String>;
    /// A file named relative to the cell (meshes).
    fn relative(&self, path: &str) -> Result<Option<Resolved>, String>;
}

/// Refuses references that try to leave the search path.
pub(crate) fn check_reference(name: &str) -> Result<(), &'static str> {
    if name.is_empty() {
        return Err("the name is empty");
    }
    if name.contains("..") {
        return Err("a name must not contain `..`");
    }
    if name.starts_with('/') || name.starts_with('\\') || name.contains(':') {
        return Err("a name must not be an absolute path");
    }
    if name.contains('\0') {
        return Err("a name must not contain NUL");
    }
    Ok(())
}

// ---------------------------------------------------------------------------
// Loader

struct Ctx<'a> {
    file: &'a str,
    text: &'a str,
}

impl Ctx<'_> {
    fn line_col(&self, offset: usize) -> (usize, usize) {
        let offset = offset.min(self.text.len());
        let before = self.text.get(..offset).unwrap_or(self.text);
        let line = before.matches('\n').count() + 1;
        let line_start = before.rfind('\n').map_or(0, |i| i + 1);
        let column = before
            .get(line_start..)
            .map_or(1, |s| s.chars().count() + 1);
        (line, column)
    }

    fn err(
        &self,
        span: Range<usize>,
        field: impl Into<String>,
        kind: CellErrorKind,
        message: impl Into<String>,
    ) -> CellError {
        let (line, column) = self.line_col(span.start);
        CellError::Invalid {
            file: self.file.to_owned(),
            line,
            column,
            field: field.into(),
            kind,
            message: message.into(),
        }
    }

    fn pose(&self, v: &SVec, field: &str) -> Result<Pose, CellError> {
        let arr = self.six(
            v,
            field,
            "a pose is [x_mm, y_mm, z_mm, rx_deg, ry_deg, rz_deg]",
        )?;
        Ok(pose_from_language(&arr))
    }

    fn six(&self, v: &SVec, field: &str, what: &str) -> Result<[f64; 6], CellError> {
        let vals = v.get_ref();
        if vals.len() != 6 {
            return Err(self.err(
                v.span(),
                field,
                CellErrorKind::BadPoseLength,
                format!("expected 6 numbers, found {}: {what}", vals.len()),
            ));
        }
        self.finite(v, field)?;
        let mut out = [0.0; 6];
        out.copy_from_slice(vals);
        Ok(out)
    }

    fn finite(&self, v: &SVec, field: &str) -> Result<(), CellError> {
        if v.get_ref().iter().any(|x| !x.is_finite()) {
            return Err(self.err(
                v.span(),
                field,
                CellErrorKind::BadValue,
                "numbers must be finite",
            ));
        }
        Ok(())
    }

    fn positive(&self, v: &Spanned<f64>, field: &str) -> Result<f64, CellError> {
        let x = *v.get_ref();
        if !x.is_finite() || x <= 0.0 {
            return Err(self.err(
                v.span(),
                field,
                CellErrorKind::NegativeSize,
                format!("must be a positive length, found {x}"),
            ));
        }
        Ok(x)
    }
}

fn serde_error(ctx: &Ctx<'_>, e: serde_path_to_error::Error<toml::de::Error>) -> CellError {
    let path = clean_path(&e.path().to_string());
    let inner = e.into_inner();
    let message = inner.message().to_owned();
    let span = inner.span().unwrap_or(0..0);
    let backticked = message.split('`').nth(1).map(str::to_owned);
    let (kind, field) = if message.starts_with("unknown field") {
        let f = backticked.unwrap_or_default();
        (CellErrorKind::UnknownField, join_path(&path, &f))
    } else if message.starts_with("missing field") {
        let f = backticked.unwrap_or_default();
        (CellErrorKind::MissingField, join_path(&path, &f))
    } else if message.starts_with("invalid type") || message.starts_with("invalid value") {
        (CellErrorKind::WrongType, path)
    } else {
        (CellErrorKind::BadValue, path)
    };
    ctx.err(span, field, kind, message)
}

/// Drops serde_spanned's private segments from a serde path.
fn clean_path(path: &str) -> String {
    let kept: Vec<&str> = path
        .split('.')
        .filter(|seg| !seg.starts_with("$__serde_spanned"))
        .collect();
    let joined = kept.join(".");
    if joined == "." { String::new() } else { joined }
}

fn join_path(path: &str, field: &str) -> String {
    let path = path.trim_start_matches('.');
    if path == field || path.ends_with(&format!(".{field}")) {
        return path.to_owned();
    }
    if path.is_empty() || path == "." {
        field.to_owned()
    } else {
        format!("{path}.{field}")
    }
}

/// Parses and checks a cell. `name` is the ENVIRONMENT name, `file` the label
/// used in messages.
pub(crate) fn load_cell(
    name: &str,
    file: &str,
    text: &str,
    resolve: &dyn Resolve,
) -> Result<Cell, CellError> {
    let ctx = Ctx { file, text };
    let de = toml::Deserializer::parse(text).map_err(|e| {
        let span = e.span().unwrap_or(0..0);
        ctx.err(
            span,
            "",
            CellErrorKind::Syntax,
            e.message().trim().to_owned(),
        )
    })?;
    let raw: RawCell = serde_path_to_error::deserialize(de).map_err(|e| serde_error(&ctx, e))?;
    let guard_layer_m = guard_layer(&ctx, raw.guard_layer_mm.as_ref())?;
    let workspace = raw
        .workspace
        .as_ref()
        .map(|w| workspace(&ctx, w))
        .transpose()?;
    let mut names = Names::default();
    let mut robots = Vec::new();
    for (i, r) in raw.robot.iter().enumerate() {
        names.claim(&ctx, &r.name, &format!("robot[{i}].name"))?;
        robots.push(load_robot(&ctx, r, i, resolve)?);
    }
    let mut obstacles = Vec::new();
    for (i, o) in raw.obstacle.iter().enumerate() {
        names.claim(&ctx, &o.name, &format!("obstacle[{i}].name"))?;
        obstacles.push(load_obstacle(&ctx, o, i, resolve)?);
    }
    let mut objects = Vec::new();
    for (i, o) in raw.object.iter().enumerate() {
        names.claim(&ctx, &o.name, &format!("object[{i}].name"))?;
        objects.push(load_object(&ctx, o, i, resolve)?);
    }
    let known = BodyNames {
        robots: &robots,
        obstacles: &obstacles,
        objects: &objects,
    };
    let allowed_contacts = allowed_contacts(&ctx, &raw.allowed_contact, &known)?;
    Ok(Cell {
        name: name.to_owned(),
        file: file.to_owned(),
        description: raw.description.unwrap_or_default(),
        guard_layer_m,
        workspace,
        robots,
        obstacles,
        objects,
        allowed_contacts,
    })
}

/// The names of a cell's robots, obstacles and objects, each used once.
#[derive(Default)]
struct Names(BTreeMap<String, Range<usize>>);

impl Names {
    fn claim(&mut self, ctx: &Ctx<'_>, n: &Spanned<String>, field: &str) -> Result<(), CellError> {
        let s = n.get_ref();
        if s.is_empty() || s.contains('/') {
            return Err(ctx.err(
                n.span(),
                field,
                CellErrorKind::BadValue,
                "a name must be non-empty and without `/`",
            ));
        }
        if let Some(first) = self.0.get(s) {
            let (l, c) = ctx.line_col(first.start);
            return Err(ctx.err(
                n.span(),
                field,
                CellErrorKind::DuplicateName,
                format!("the name `{s}` is already used at {l}:{c}"),
            ));
        }
        self.0.insert(s.clone(), n.span());
        Ok(())
    }
}

/// `guard_layer_mm` in metres, [`DEFAULT_GUARD_LAYER_M`] when absent.
fn guard_layer(ctx: &Ctx<'_>, raw: Option<&Spanned<f64>>) -> Result<f64, CellError> {
    let Some(g) = raw else {
        return Ok(DEFAULT_GUARD_LAYER_M);
    };
    let v = *g.get_ref();
    if !v.is_finite() || v < 0.0 {
        return Err(ctx.err(
            g.span(),
            "guard_layer_mm",
            CellErrorKind::NegativeSize,
            "must be ≥ 0",
        ));
    }
    Ok(v / 1000.0)
}

fn workspace(ctx: &Ctx<'_>, w: &RawWorkspace) -> Result<WorkspaceBox, CellError> {
    let lo = three(ctx, &w.min_mm, "workspace.min_mm")?;
    let hi = three(ctx, &w.max_mm, "workspace.max_mm")?;
    if (0..3).any(|i| hi[i] <= lo[i]) {
        return Err(ctx.err(
            w.max_mm.span(),
            "workspace.max_mm",
            CellErrorKind::NegativeSize,
            "every coordinate of max_mm must exceed min_mm",
        ));
    }
    Ok(WorkspaceBox {
        min_m: Point3::from(lo / 1000.0),
        max_m: Point3::from(hi / 1000.0),
    })
}

fn load_obstacle(
    ctx: &Ctx<'_>,
    o: &RawObstacle,
    i: usize,
    resolve: &dyn Resolve,
) -> Result<Obstacle, CellError> {
    let f = |s: &str| format!("obstacle[{i}].{s}");
    let world_from_obstacle = match &o.pose {
        Some(p) => ctx.pose(p, &f("pose"))?,
        None => Pose::identity(),
    };
    let solids = shapes(ctx, &o.shape, &f("shape"), o.name.span(), resolve)?;
    let frames = named_frames(ctx, &o.frames, &f("frames"))?;
    Ok(Obstacle {
        name: o.name.get_ref().clone(),
        world_from_obstacle,
        solids,
        frames,
    })
}

fn load_object(
    ctx: &Ctx<'_>,
    o: &RawObject,
    i: usize,
    resolve: &dyn Resolve,
) -> Result<CellObject, CellError> {
    let f = |s: &str| format!("object[{i}].{s}");
    let solids = shapes(ctx, &o.shape, &f("shape"), o.name.span(), resolve)?;
    let frames = named_frames(ctx, &o.frames, &f("frames"))?;
    let world_from_object = match &o.pose {
        Some(p) => Some(ctx.pose(p, &f("pose"))?),
        None => None,
    };
    Ok(CellObject {
        world_from_object,
        name: o.name.get_ref().clone(),
        solids,
        frames,
    })
}

/// The named frames of an obstacle or object, as poses in its frame.
fn named_frames(
    ctx: &Ctx<'_>,
    raw: &BTreeMap<String, SVec>,
    field: &str,
) -> Result<BTreeMap<String, Pose>, CellError> {
    let mut frames = BTreeMap::new();
    for (k, v) in raw {
        frames.insert(k.clone(), ctx.pose(v, &format!("{field}.{k}"))?);
    }
    Ok(frames)
}

/// The pairs of bodies that may touch, each side a body of the cell.
fn allowed_contacts(
    ctx: &Ctx<'_>,
    raw: &[RawContact],
    known: &BodyNames<'_>,
) -> Result<Vec<(String, String)>, CellError> {
    let mut allowed = Vec::new();
    for (i, c) in raw.iter().enumerate() {
        for (side, v) in [("a", &c.a), ("b", &c.b)] {
            if !known.contains(v.get_ref()) {
                return Err(ctx.err(
                    v.span(),
                    format!("allowed_contact[{i}].{side}"),
                    CellErrorKind::UnknownName,
                    format!(
                        "`{}` is no body of this cell (use an obstacle, an object, a robot, `Robot/link` or `Robot/tool`)",
                        v.get_ref()
                    ),
                ));
            }
        }
        allowed.push((c.a.get_ref().clone(), c.b.get_ref().clone()));
    }
    Ok(allowed)
}

struct BodyNames<'a> {
    robots: &'a [CellRobot],
    obstacles: &'a [Obstacle],
    objects: &'a [CellObject],
}

impl BodyNames<'_> {
    fn contains(&self, name: &str) -> bool {
        if self.obstacles.iter().any(|o| o.name == name)
            || self.objects.iter().any(|o| o.name == name)
        {
            return true;
        }
        let (robot, link) = match name.split_once('/') {
            Some((r, l)) => (r, Some(l)),
            None => (name, None),
        };
        self.robots.iter().any(|r| {
            r.name == robot
                && match link {
                    None => true,
                    Some("tool") => true,
                    Some(l) => r.robot.links().iter().any(|k| k.name == l),
                }
        })
    }
}

fn three(ctx: &Ctx<'_>, v: &SVec, field: &str) -> Result<Vector3<f64>, CellError> {
    if v.get_ref().len() != 3 {
        return Err(ctx.err(
            v.span(),
            field,
            CellErrorKind::BadPoseLength,
            format!("expected 3 numbers, found {}", v.get_ref().len()),
        ));
    }
    ctx.finite(v, field)?;
    let s = v.get_ref();
    Ok(Vector3::new(s[0], s[1], s[2]))
}

fn shapes(
    ctx: &Ctx<'_>,
    raw: &[RawShape],
    field: &str,
    owner_span: Range<usize>,
    resolve: &dyn Resolve,
) -> Result<Vec<Solid>, CellError> {
    if raw.is_empty() {
        return Err(ctx.err(
            owner_span,
            field,
            CellErrorKind::MissingField,
            "needs at least one shape",
        ));
    }
    raw.iter()
        .enumerate()
        .map(|(i, s)| shape(ctx, s, &format!("{field}[{i}]"), resolve))
        .collect()
}

fn shape(
    ctx: &Ctx<'_>,
    s: &RawShape,
    field: &str,
    resolve: &dyn Resolve,
) -> Result<Solid, CellError> {
    let f = |x: &str| format!("{field}.{x}");
    let body_from_shape = match &s.pose {
        Some(p) => ctx.pose(p, &f("pose"))?,
        None => Pose::identity(),
    };
    let missing = |what: &str| {
        ctx.err(
            s.kind.span(),
            f(what),
            CellErrorKind::MissingGeometryField,
            format!("a `{}` needs `{what}`", s.kind.get_ref()),
        )
    };
    let refuse = |present: bool, what: &str, span: Option<Range<usize>>| -> Result<(), CellError> {
        if present {
            return Err(ctx.err(
                span.unwrap_or_else(|| s.kind.span()),
                f(what),
                CellErrorKind::UnknownField,
                format!("a `{}` has no `{what}`", s.kind.get_ref()),
            ));
        }
        Ok(())
    };
    let geometry = match s.kind.get_ref().as_str() {
        "box" => {
            refuse(
                s.radius_mm.is_some(),
                "radius_mm",
                s.radius_mm.as_ref().map(Spanned::span),
            )?;
            refuse(
                s.length_mm.is_some(),
                "length_mm",
                s.length_mm.as_ref().map(Spanned::span),
            )?;
            refuse(s.file.is_some(), "file", s.file.as_ref().map(Spanned::span))?;
            let size = s.size_mm.as_ref().ok_or_else(|| missing("size_mm"))?;
            let v = three(ctx, size, &f("size_mm"))?;
            if v.iter().any(|x| *x <= 0.0) {
                return Err(ctx.err(
                    size.span(),
                    f("size_mm"),
                    CellErrorKind::NegativeSize,
                    format!(
                        "every edge must be positive, found [{}, {}, {}]",
                        v.x, v.y, v.z
                    ),
                ));
            }
            Geometry::Box {
                half_extents_m: v / 2000.0,
            }
        }
        "cylinder" => {
            refuse(
                s.size_mm.is_some(),
                "size_mm",
                s.size_mm.as_ref().map(Spanned::span),
            )?;
            refuse(s.file.is_some(), "file", s.file.as_ref().map(Spanned::span))?;
            let r = ctx.positive(
                s.radius_mm.as_ref().ok_or_else(|| missing("radius_mm"))?,
                &f("radius_mm"),
            )?;
            let l = ctx.positive(
                s.length_mm.as_ref().ok_or_else(|| missing("length_mm"))?,
                &f("length_mm"),
            )?;
            Geometry::Cylinder {
                radius_m: r / 1000.0,
                length_m: l / 1000.0,
            }
        }
        "sphere" => {
            refuse(
                s.size_mm.is_some(),
                "size_mm",
                s.size_mm.as_ref().map(Spanned::span),
            )?;
            refuse(
                s.length_mm.is_some(),
                "length_mm",
                s.length_mm.as_ref().map(Spanned::span),
            )?;
            refuse(s.file.is_some(), "file", s.file.as_ref().map(Spanned::span))?;
            let r = ctx.positive(
                s.radius_mm.as_ref().ok_or_else(|| missing("radius_mm"))?,
                &f("radius_mm"),
            )?;
            Geometry::Sphere {
                radius_m: r / 1000.0,
            }
        }
        "mesh" => {
            let file = s.file.as_ref().ok_or_else(|| missing("file"))?;
            let scale = match &s.scale {
                Some(sc) => ctx.positive(sc, &f("scale"))?,
                None => 1.0,
            };
            if let Err(why) = check_reference(file.get_ref()) {
                return Err(ctx.err(file.span(), f("file"), CellErrorKind::BadValue, why));
            }
            let bad_mesh =
                |message: String| ctx.err(file.span(), f("file"), CellErrorKind::BadMesh, message);
            let found = resolve
                .relative(file.get_ref())
                .map_err(&bad_mesh)?
                .ok_or_else(|| {
                    bad_mesh(format!(
                        "mesh file `{}` not found next to the cell",
                        file.get_ref()
                    ))
                })?;
            // OBJ coordinates are millimetres, like every length in a cell.
            let vertices = obj_vertices(&found.text, scale / 1000.0).map_err(|m| {
                ctx.err(
                    file.span(),
                    f("file"),
                    CellErrorKind::BadMesh,
                    format!("{}: {m}", found.label),
                )
            })?;
            Geometry::ConvexMesh {
                vertices_m: Arc::new(vertices),
                source: found.label,
            }
        }
        other => {
            return Err(ctx.err(
                s.kind.span(),
                f("kind"),
                CellErrorKind::UnknownGeometryKind,
                format!("unknown geometry kind `{other}`, expected one of `box`, `cylinder`, `sphere`, `mesh`"),
            ));
        }
    };
    Ok(Solid {
        body_from_shape,
        geometry,
    })
}

fn load_robot(
    ctx: &Ctx<'_>,
    r: &RawRobot,
    i: usize,
    resolve: &dyn Resolve,
) -> Result<CellRobot, CellError> {
    let f = |s: &str| format!("robot[{i}].{s}");
    let (mut robot, urdf_file) = robot_of(ctx, &r.urdf, &f("urdf"), resolve)?;
    let world_from_base = ctx.pose(&r.base, &f("base"))?;
    let flange_from_tcp = match &r.tool {
        Some(t) => ctx.pose(t, &f("tool"))?,
        None => Pose::identity(),
    };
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
    Ok(CellRobot {
        name: r.name.get_ref().clone(),
        urdf: r.urdf.get_ref().clone(),
        urdf_file,
        robot: Arc::new(robot),
        world_from_base,
        flange_from_tcp,
        tool,
        limits,
    })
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
