//! Loading a cell: TOML to [`Cell`], checking names, sizes, poses and the
//! bodies that allowed contacts name; every error with file, line, column and field.

use std::collections::BTreeMap;
use std::ops::Range;

use nalgebra::{Point3, Vector3};
use toml::Spanned;

use super::raw::{RawBody, RawCell, RawContact, RawWorkspace, SVec};
use super::robot::load_robot;
use super::shape::shapes;
use super::{
    Cell, CellError, CellErrorKind, CellObject, CellRobot, DEFAULT_GUARD_LAYER_M, Obstacle,
    Resolve, WorkspaceBox,
};
use crate::geometry::Solid;
use crate::pose::{Pose, pose_from_language};

/// The file being loaded, for errors with line, column and field.
pub(super) struct Ctx<'a> {
    file: &'a str,
    text: &'a str,
}

impl Ctx<'_> {
    pub(super) fn line_col(&self, offset: usize) -> (usize, usize) {
        let offset = offset.min(self.text.len());
        let before = self.text.get(..offset).unwrap_or(self.text);
        let line = before.matches('\n').count() + 1;
        let line_start = before.rfind('\n').map_or(0, |i| i + 1);
        let column = before
            .get(line_start..)
            .map_or(1, |s| s.chars().count() + 1);
        (line, column)
    }

    pub(super) fn err(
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

    pub(super) fn pose(&self, v: &SVec, field: &str) -> Result<Pose, CellError> {
        let arr = self.six(
            v,
            field,
            "a pose is [x_mm, y_mm, z_mm, rx_deg, ry_deg, rz_deg]",
        )?;
        Ok(pose_from_language(&arr))
    }

    /// An optional pose field; the identity when it is absent.
    pub(super) fn pose_or_identity(
        &self,
        v: Option<&SVec>,
        field: &str,
    ) -> Result<Pose, CellError> {
        v.map_or(Ok(Pose::identity()), |v| self.pose(v, field))
    }

    pub(super) fn six(&self, v: &SVec, field: &str, what: &str) -> Result<[f64; 6], CellError> {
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

    pub(super) fn finite(&self, v: &SVec, field: &str) -> Result<(), CellError> {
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

    pub(super) fn positive(&self, v: &Spanned<f64>, field: &str) -> Result<f64, CellError> {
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
    o: &RawBody,
    i: usize,
    resolve: &dyn Resolve,
) -> Result<Obstacle, CellError> {
    let f = |s: &str| format!("obstacle[{i}].{s}");
    let world_from_obstacle = ctx.pose_or_identity(o.pose.as_ref(), &f("pose"))?;
    let (solids, frames) = shapes_and_frames(ctx, o, &f, resolve)?;
    Ok(Obstacle {
        name: o.name.get_ref().clone(),
        world_from_obstacle,
        solids,
        frames,
    })
}

fn load_object(
    ctx: &Ctx<'_>,
    o: &RawBody,
    i: usize,
    resolve: &dyn Resolve,
) -> Result<CellObject, CellError> {
    let f = |s: &str| format!("object[{i}].{s}");
    let (solids, frames) = shapes_and_frames(ctx, o, &f, resolve)?;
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

/// The shapes and named frames of an obstacle or object; `f` names its fields.
fn shapes_and_frames(
    ctx: &Ctx<'_>,
    o: &RawBody,
    f: &dyn Fn(&str) -> String,
    resolve: &dyn Resolve,
) -> Result<(Vec<Solid>, BTreeMap<String, Pose>), CellError> {
    let solids = shapes(ctx, &o.shape, &f("shape"), o.name.span(), resolve)?;
    let frames = named_frames(ctx, &o.frames, &f("frames"))?;
    Ok((solids, frames))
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

/// Three finite numbers (`[x, y, z]`).
pub(super) fn three(ctx: &Ctx<'_>, v: &SVec, field: &str) -> Result<Vector3<f64>, CellError> {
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
