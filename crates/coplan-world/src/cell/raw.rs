//! The file representation of a cell: the TOML tables as serde reads them,
//! every value with its span for messages.

use std::collections::BTreeMap;

use serde::Deserialize;
use toml::Spanned;

pub(super) type SVec = Spanned<Vec<f64>>;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawCell {
    #[serde(default)]
    pub(super) description: Option<String>,
    #[serde(default)]
    pub(super) guard_layer_mm: Option<Spanned<f64>>,
    #[serde(default)]
    pub(super) workspace: Option<RawWorkspace>,
    #[serde(default)]
    pub(super) robot: Vec<RawRobot>,
    #[serde(default)]
    pub(super) obstacle: Vec<RawBody>,
    #[serde(default)]
    pub(super) object: Vec<RawBody>,
    #[serde(default)]
    pub(super) allowed_contact: Vec<RawContact>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawWorkspace {
    pub(super) min_mm: SVec,
    pub(super) max_mm: SVec,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawRobot {
    pub(super) name: Spanned<String>,
    pub(super) urdf: Spanned<String>,
    pub(super) base: SVec,
    #[serde(default)]
    pub(super) tool: Option<SVec>,
    #[serde(default)]
    pub(super) tool_shape: Vec<RawShape>,
    #[serde(default)]
    pub(super) limits: Option<RawLimits>,
    #[serde(default)]
    pub(super) rest_deg: Option<SVec>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawLimits {
    #[serde(default)]
    pub(super) lower_deg: Option<SVec>,
    #[serde(default)]
    pub(super) upper_deg: Option<SVec>,
    #[serde(default)]
    pub(super) velocity_deg_s: Option<SVec>,
    #[serde(default)]
    pub(super) acceleration_deg_s2: Option<SVec>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawShape {
    pub(super) kind: Spanned<String>,
    #[serde(default)]
    pub(super) pose: Option<SVec>,
    #[serde(default)]
    pub(super) size_mm: Option<SVec>,
    #[serde(default)]
    pub(super) radius_mm: Option<Spanned<f64>>,
    #[serde(default)]
    pub(super) length_mm: Option<Spanned<f64>>,
    #[serde(default)]
    pub(super) file: Option<Spanned<String>>,
    #[serde(default)]
    pub(super) scale: Option<Spanned<f64>>,
}

/// An obstacle or an object: both are named bodies with shapes and named frames.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawBody {
    pub(super) name: Spanned<String>,
    #[serde(default)]
    pub(super) pose: Option<SVec>,
    pub(super) shape: Vec<RawShape>,
    #[serde(default)]
    pub(super) frames: BTreeMap<String, SVec>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawContact {
    pub(super) a: Spanned<String>,
    pub(super) b: Spanned<String>,
}
