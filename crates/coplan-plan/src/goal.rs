//! Goal spaces (thesis 6.4).
//!
//! A goal space `ZR(sel, q_zr)` fixes some coordinates to given values and
//! leaves the others free. A goal configuration is a goal space of dimension
//! 0; "any configuration at t = 1" fixes only the time. The attractive
//! potential of thesis 6.6.3 is the weighted distance in the selected
//! coordinates only, so side moves in free coordinates do not increase it
//! (the reason goal spaces help sliding, Abb. 32).

use serde::Serialize;

use crate::space::{COORDS, Config, Coordinate, StateSpace, TIME};

/// A goal space: per coordinate either a required value or free.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct GoalSpace {
    /// `Some(v)`: the coordinate is selected and must equal `v`; index 6 is time.
    pub values: [Option<f64>; COORDS],
}

impl GoalSpace {
    /// The unconstrained space (every configuration is in it).
    pub fn anything() -> Self {
        Self {
            values: [None; COORDS],
        }
    }

    /// The goal space of dimension 0 around one configuration.
    pub fn configuration(q: &Config) -> Self {
        let mut values = [None; COORDS];
        for (i, v) in values.iter_mut().enumerate() {
            *v = Some(q.coord(i));
        }
        Self { values }
    }

    /// "Any configuration at formal time `t`".
    pub fn at_time(t: f64) -> Self {
        Self::anything().with(Coordinate::Time, t)
    }

    /// Additionally selects `coordinate = value`.
    pub fn with(mut self, coordinate: Coordinate, value: f64) -> Self {
        self.values[coordinate.index()] = Some(value);
        self
    }

    /// Frees a coordinate.
    pub fn without(mut self, coordinate: Coordinate) -> Self {
        self.values[coordinate.index()] = None;
        self
    }

    /// The required formal time, if selected.
    pub fn time(&self) -> Option<f64> {
        self.values[TIME]
    }

    /// Dimension of the goal space inside `space` (free coordinates not selected).
    pub fn dimension(&self, space: &StateSpace) -> usize {
        (0..COORDS)
            .filter(|&i| space.is_free(i) && self.values[i].is_none())
            .count()
    }

    /// Whether the goal space is a single configuration of `space`.
    pub fn is_configuration(&self, space: &StateSpace) -> bool {
        self.dimension(space) == 0
    }

    /// `POT_anziehend` of thesis 6.6.3: weighted distance of `q` to the goal
    /// space over the selected coordinates, metres.
    pub fn distance(&self, space: &StateSpace, q: &Config) -> f64 {
        self.squared_distance(space, q).sqrt()
    }

    /// Square of [`GoalSpace::distance`].
    pub fn squared_distance(&self, space: &StateSpace, q: &Config) -> f64 {
        let mut s = 0.0;
        for i in 0..COORDS {
            if let Some(v) = self.values[i] {
                let d = space.weight(i) * (q.coord(i) - v);
                s += d * d;
            }
        }
        s
    }

    /// The nearest point of the goal space to `q`: the selected coordinates set
    /// to their values, the others kept (fixed DOF of the space are never
    /// changed).
    pub fn project(&self, space: &StateSpace, q: &Config) -> Config {
        let mut p = *q;
        for i in 0..COORDS {
            if let (Some(v), true) = (self.values[i], space.is_free(i)) {
                p.set_coord(i, v);
            }
        }
        p
    }

    /// Whether `q` lies in the goal space up to `tolerance` (metric metres).
    pub fn contains(&self, space: &StateSpace, q: &Config, tolerance: f64) -> bool {
        self.distance(space, q) <= tolerance
    }
}
