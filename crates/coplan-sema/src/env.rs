//! The environment catalogue: what the semantic phase needs to know about a
//! cell (the ENVIRONMENT). The driver fills it from `coplan-world`; this crate
//! does not depend on the world crate.

use nalgebra::Isometry3;
use serde::Serialize;

/// The manipulators, objects and named object frames of one cell.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Environment {
    /// The cell's name (the task's `ENVIRONMENT`).
    pub name: String,
    /// Names of the manipulators (effector frames of a task).
    pub manipulators: Vec<String>,
    /// The manipulated objects.
    pub objects: Vec<EnvObject>,
    /// The fixed obstacles (a table, a box); only their named frames matter
    /// here (`Tisch.Tischkante`).
    pub obstacles: Vec<EnvObject>,
}

/// One object of a cell.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct EnvObject {
    /// The object's name (its origin frame).
    pub name: String,
    /// Its named frames with their fixed pose in the object's origin frame (SI).
    pub frames: Vec<NamedFrame>,
    /// Its pose in the world when the cell fixes it (obstacles), SI.
    pub world_from_object: Option<Isometry3<f64>>,
}

/// A named frame of a cell object (`Tisch.Tischkante`).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct NamedFrame {
    /// The frame's name.
    pub name: String,
    /// Its pose in the object's origin frame, metres and radians.
    pub object_from_frame: Isometry3<f64>,
}

impl Environment {
    /// True when `name` is a manipulator of the cell.
    pub fn has_manipulator(&self, name: &str) -> bool {
        self.manipulators.iter().any(|m| m == name)
    }

    /// The object called `name`.
    pub fn object(&self, name: &str) -> Option<&EnvObject> {
        self.objects.iter().find(|o| o.name == name)
    }

    /// The object (or obstacle) that has a named frame `frame`, with the
    /// frame: objects first, then obstacles, each in catalogue order.
    pub fn named_frame(&self, frame: &str) -> Option<(&EnvObject, &NamedFrame)> {
        self.objects
            .iter()
            .chain(&self.obstacles)
            .find_map(|o| o.frames.iter().find(|f| f.name == frame).map(|f| (o, f)))
    }
}
