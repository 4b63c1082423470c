//! Cells (the thesis's ENVIRONMENTs, 5.1): robots at their bases, obstacles and
//! manipulated objects with named frames, loaded from TOML (`docs/cells.md`).
//!
//! Every length in a cell file is millimetres and every angle degrees, as in
//! the task language; poses are `[x, y, z, rx, ry, rz]` (Paul RPY). The loader
//! converts everything once to SI. Every error names the file, the line and
//! column, and the field (`robot[1].base`).
//!
//! The file's tables are in `raw`, the loader in `load` (names, sizes,
//! poses, allowed contacts), the bodies' shapes in `shape` and the robots
//! with their limit overrides in `robot`.

mod load;
mod raw;
mod robot;
mod shape;
mod spans;

use std::collections::BTreeMap;
use std::sync::Arc;

use coplan_robot::{JointLimits, JointVector, Robot};
use nalgebra::Point3;

use crate::geometry::Solid;
use crate::pose::Pose;

pub(crate) use load::load_cell;
pub use spans::{CellEntryKind, CellEntrySpan, cell_entry_spans};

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
    /// The guard layer `d_schutz` (thesis 6.6.1) planners use by default, metres.
    pub guard_layer_m: f64,
    /// The cube both arms reach, for free-space measurements (thesis 6.8).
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
    /// The joints an idle arm holds (a robot the task does not name as an
    /// effector): the cell's `rest_deg`, else the zero position moved into
    /// the limits. Radians.
    pub rest_rad: JointVector,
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
            .field("rest_rad", &self.rest_rad)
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
