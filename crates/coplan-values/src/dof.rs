//! The six degrees of freedom of a pose.

use serde::{Deserialize, Serialize};

/// One degree of freedom of a pose, along or about an axis of the reference
/// frame, in the order of the language's pose literal `(x, y, z, rx, ry, rz)`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Dof {
    /// Translation along x.
    Tx,
    /// Translation along y.
    Ty,
    /// Translation along z.
    Tz,
    /// Rotation about x.
    Rx,
    /// Rotation about y.
    Ry,
    /// Rotation about z.
    Rz,
}

impl Dof {
    /// All six, in pose order.
    pub const ALL: [Dof; 6] = [Dof::Tx, Dof::Ty, Dof::Tz, Dof::Rx, Dof::Ry, Dof::Rz];

    /// Parses the selector names `TX` … `RZ`.
    pub fn parse(text: &str) -> Option<Dof> {
        Dof::ALL.into_iter().find(|d| d.as_str() == text)
    }

    /// The selector name, `TX` … `RZ`.
    pub fn as_str(self) -> &'static str {
        ["TX", "TY", "TZ", "RX", "RY", "RZ"][self.index()]
    }

    /// Position in a pose 6-tuple (0..6).
    pub fn index(self) -> usize {
        self as usize
    }

    /// The DOF at a position of a pose 6-tuple.
    pub fn from_index(index: usize) -> Option<Dof> {
        Dof::ALL.get(index).copied()
    }

    /// The axis it moves along or turns about: 0 = x, 1 = y, 2 = z.
    pub fn axis(self) -> usize {
        self.index() % 3
    }

    /// True for `TX TY TZ`.
    pub fn is_translation(self) -> bool {
        self.index() < 3
    }

    /// True for `RX RY RZ` (torques, angles).
    pub fn is_rotational(self) -> bool {
        !self.is_translation()
    }
}

impl std::fmt::Display for Dof {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_indices_and_axes_agree() {
        for (i, d) in Dof::ALL.into_iter().enumerate() {
            assert_eq!(d.index(), i);
            assert_eq!(Dof::from_index(i), Some(d));
            assert_eq!(Dof::parse(d.as_str()), Some(d));
            assert_eq!(d.to_string(), d.as_str());
        }
        assert_eq!(Dof::parse("tx"), None);
        assert_eq!(Dof::from_index(6), None);
        assert_eq!(Dof::Ry.axis(), 1);
        assert!(Dof::Tz.is_translation() && !Dof::Tz.is_rotational());
        assert!(Dof::Rx.is_rotational());
    }
}
