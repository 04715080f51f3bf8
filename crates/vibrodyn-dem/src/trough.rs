//! `Trough`: the walls of a bed carried by a trough body, in the body's frame (origin at its
//! centre of mass): a floor line and two end walls, or a floor with a periodic boundary along x.

use crate::error::{positive, DemError};
use crate::walls::Wall;

/// How the bed is closed along the trough.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TroughEnds {
    /// Vertical end walls (segments) at `x_min_m` and `x_max_m`, `height_m` above the floor.
    Walls {
        /// Height of the end walls above the floor \[m\].
        height_m: f64,
    },
    /// Periodic along world x with period `x_max_m − x_min_m`: material leaving at one end
    /// enters at the other. The floor is an infinite line, so this models an endless trough; it
    /// is exact only while the trough does not rotate (its floor stays parallel to world x),
    /// because the periodic images are taken along world x.
    Periodic,
}

/// The working surface of a trough body, in the body frame (metres from its centre of mass).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Trough {
    /// Left end of the surface \[m\].
    pub x_min_m: f64,
    /// Right end of the surface \[m\].
    pub x_max_m: f64,
    /// Height of the floor \[m\].
    pub surface_y_m: f64,
    /// End walls or periodic boundary.
    pub ends: TroughEnds,
}

impl Trough {
    /// Check the geometry.
    pub fn validate(&self) -> Result<(), DemError> {
        if !(self.x_min_m.is_finite() && self.x_max_m.is_finite() && self.surface_y_m.is_finite()) {
            return Err(DemError::config(
                "trough",
                "x_min_m, x_max_m and surface_y_m must be finite",
            ));
        }
        if self.x_max_m <= self.x_min_m {
            return Err(DemError::config(
                "trough.x_max_m",
                format!(
                    "must exceed x_min_m = {}, got {}",
                    self.x_min_m, self.x_max_m
                ),
            ));
        }
        if let TroughEnds::Walls { height_m } = self.ends {
            positive("trough.ends.height_m", height_m)?;
        }
        Ok(())
    }

    /// Length of the surface \[m\].
    pub fn length_m(&self) -> f64 {
        self.x_max_m - self.x_min_m
    }

    /// The walls, in the body frame: the floor line first, then the end walls.
    pub fn walls(&self) -> Vec<Wall> {
        let y = self.surface_y_m;
        let mut walls = vec![Wall::Line {
            point_m: [0.0, y],
            normal: [0.0, 1.0],
        }];
        if let TroughEnds::Walls { height_m } = self.ends {
            walls.push(Wall::Segment {
                a_m: [self.x_min_m, y],
                b_m: [self.x_min_m, y + height_m],
            });
            walls.push(Wall::Segment {
                a_m: [self.x_max_m, y],
                b_m: [self.x_max_m, y + height_m],
            });
        }
        walls
    }

    /// The period along x, if periodic.
    pub fn period_m(&self) -> Option<f64> {
        matches!(self.ends, TroughEnds::Periodic).then(|| self.length_m())
    }
}
