//! Walls: infinite lines (floors) and line segments, defined in the wall frame.

use crate::error::DemError;
use crate::frame::WallFrame;

/// One wall, in the local coordinates of the [`WallFrame`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Wall {
    /// Half-plane bounded by the line through `point_m` with unit `normal` pointing to the
    /// particle side. A particle of radius `r` whose centre is at signed distance `s < r` from the
    /// line overlaps by `r − s` (also when it has sunk below the line). This is the "floor as a
    /// particle of infinite radius and mass" of LAMMPS' `fix wall/gran ... yplane`.
    Line {
        /// A point of the line \[m\] (local).
        point_m: [f64; 2],
        /// Unit normal into the particle side (local).
        normal: [f64; 2],
    },
    /// Two-sided segment from `a_m` to `b_m` with rounded ends: contact with the closest point.
    Segment {
        /// First end \[m\] (local).
        a_m: [f64; 2],
        /// Second end \[m\] (local).
        b_m: [f64; 2],
    },
}

impl Wall {
    /// The floor `y_local = 0`, particles above.
    pub fn floor() -> Self {
        Self::Line {
            point_m: [0.0, 0.0],
            normal: [0.0, 1.0],
        }
    }

    /// Check the geometry (finite, unit normal, non-degenerate segment).
    pub fn validate(&self) -> Result<(), DemError> {
        match *self {
            Self::Line { point_m, normal } => {
                let n2 = normal[0] * normal[0] + normal[1] * normal[1];
                if !(point_m.iter().chain(normal.iter()).all(|x| x.is_finite())) {
                    return Err(DemError::config(
                        "walls.line",
                        "point and normal must be finite",
                    ));
                }
                if (n2 - 1.0).abs() > 1e-12 {
                    return Err(DemError::config(
                        "walls.line.normal",
                        format!("must be a unit vector, |n|^2 = {n2}"),
                    ));
                }
                Ok(())
            }
            Self::Segment { a_m, b_m } => {
                if !(a_m.iter().chain(b_m.iter()).all(|x| x.is_finite())) {
                    return Err(DemError::config("walls.segment", "ends must be finite"));
                }
                let d = [b_m[0] - a_m[0], b_m[1] - a_m[1]];
                if d[0] * d[0] + d[1] * d[1] <= 0.0 {
                    return Err(DemError::config("walls.segment", "ends must differ"));
                }
                Ok(())
            }
        }
    }

    /// This wall placed in world coordinates by `frame`.
    pub fn to_world(&self, frame: &WallFrame) -> WorldWall {
        match *self {
            Self::Line { point_m, normal } => WorldWall::Line {
                point_m: frame.to_world(point_m),
                normal: frame.rotate(normal),
            },
            Self::Segment { a_m, b_m } => WorldWall::Segment {
                a_m: frame.to_world(a_m),
                b_m: frame.to_world(b_m),
            },
        }
    }
}

/// A wall in world coordinates (see [`Wall`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum WorldWall {
    /// Line through `point_m` with unit `normal`.
    Line {
        /// A point of the line \[m\].
        point_m: [f64; 2],
        /// Unit normal into the particle side.
        normal: [f64; 2],
    },
    /// Segment `a_m`–`b_m`.
    Segment {
        /// First end \[m\].
        a_m: [f64; 2],
        /// Second end \[m\].
        b_m: [f64; 2],
    },
}

/// Geometry of one particle–wall contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WallContact {
    /// Unit normal from the wall to the particle centre.
    pub normal: [f64; 2],
    /// Overlap δ > 0 \[m\].
    pub overlap_m: f64,
}

impl WorldWall {
    /// Contact of a particle of radius `radius_m` centred at `c_m`, if it overlaps.
    #[inline]
    pub fn contact(&self, c_m: [f64; 2], radius_m: f64) -> Option<WallContact> {
        match *self {
            Self::Line { point_m, normal } => {
                let s = (c_m[0] - point_m[0]) * normal[0] + (c_m[1] - point_m[1]) * normal[1];
                if s < radius_m {
                    Some(WallContact {
                        normal,
                        overlap_m: radius_m - s,
                    })
                } else {
                    None
                }
            }
            Self::Segment { a_m, b_m } => {
                let d = [b_m[0] - a_m[0], b_m[1] - a_m[1]];
                let w = [c_m[0] - a_m[0], c_m[1] - a_m[1]];
                let t = ((w[0] * d[0] + w[1] * d[1]) / (d[0] * d[0] + d[1] * d[1])).clamp(0.0, 1.0);
                let q = [a_m[0] + t * d[0], a_m[1] + t * d[1]];
                let e = [c_m[0] - q[0], c_m[1] - q[1]];
                let r2 = e[0] * e[0] + e[1] * e[1];
                if r2 < radius_m * radius_m && r2 > 0.0 {
                    let r = r2.sqrt();
                    Some(WallContact {
                        normal: [e[0] / r, e[1] / r],
                        overlap_m: radius_m - r,
                    })
                } else {
                    None
                }
            }
        }
    }
}
