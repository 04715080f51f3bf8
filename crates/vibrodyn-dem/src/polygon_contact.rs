//! Contacts of polygonal particles: the overlap of a pair (minimum image along a periodic x) or
//! of a particle with a wall, in coordinates centred on the particle, and the area-law force
//! and torques on both partners.
//!
//! A wall's solid side is a convex region: below a [`crate::Wall::Line`], or for a
//! [`crate::Wall::Segment`] the half-strip behind the segment, on the side away from the
//! particle's centre and between the normals through its ends (a thick end wall).

use crate::frame::WallFrame;
use crate::law::area::{evaluate, AreaForce, AreaLaw, PairMotion};
use crate::law::History;
use crate::neighbor::min_image;
use crate::overlap::{clip, cutting_planes, HalfPlane, Overlap};
use crate::polygon::{Polygon, MAX_POLYGON_VERTICES};
use crate::walls::WorldWall;

/// Every polygon's vertices turned by its angle, relative to its centre (made once per force
/// evaluation, read by every contact of the particle).
#[derive(Debug, Clone, Default)]
pub(crate) struct Rotated {
    offsets: Vec<u32>,
    vertices: Vec<[f64; 2]>,
}

impl Rotated {
    /// Turn every polygon by its angle in `q`.
    pub(crate) fn update(&mut self, polys: &[Polygon], q: &[f64]) {
        if self.offsets.len() != polys.len() + 1 {
            self.offsets.clear();
            self.offsets.push(0);
            let mut total = 0u32;
            for p in polys {
                total += p.vertices_m().len() as u32;
                self.offsets.push(total);
            }
            self.vertices.resize(total as usize, [0.0; 2]);
        }
        for (k, p) in polys.iter().enumerate() {
            let (a, b) = (self.offsets[k] as usize, self.offsets[k + 1] as usize);
            p.place(0.0, 0.0, q[3 * k + 2], &mut self.vertices[a..b]);
        }
    }

    /// The turned vertices of particle `k`.
    #[inline]
    pub(crate) fn of(&self, k: usize) -> &[[f64; 2]] {
        &self.vertices[self.offsets[k] as usize..self.offsets[k + 1] as usize]
    }
}

/// Overlap of polygons `i` and `j` in coordinates centred on `i`, and `j`'s centre there.
#[inline]
pub(crate) fn pair_overlap(
    rot: &Rotated,
    polys: &[Polygon],
    q: &[f64],
    i: usize,
    j: usize,
    period: Option<f64>,
) -> Option<(Overlap, [f64; 2])> {
    let dx = min_image(q[3 * i] - q[3 * j], period);
    let dy = q[3 * i + 1] - q[3 * j + 1];
    let reach = polys[i].circumradius_m() + polys[j].circumradius_m();
    let d2 = dx * dx + dy * dy;
    if d2 >= reach * reach {
        return None;
    }
    let (vi, vj) = (rot.of(i), rot.of(j));
    // Extents along the centre line: separated if they do not meet (most neighbours).
    let toward_j = vi
        .iter()
        .fold(f64::MIN, |m, v| m.max(-(v[0] * dx + v[1] * dy)));
    let toward_i = vj
        .iter()
        .fold(f64::MIN, |m, v| m.max(v[0] * dx + v[1] * dy));
    if toward_i + toward_j <= d2 {
        return None;
    }
    let c_j = [-dx, -dy];
    let mut planes = [HalfPlane {
        n: [0.0; 2],
        d: 0.0,
    }; MAX_POLYGON_VERTICES];
    let np = cutting_planes(vj, c_j, polys[i].circumradius_m(), &mut planes);
    clip(vi, [0.0; 2], &planes[..np], c_j).map(|o| (o, c_j))
}

/// Overlap of a polygon centred at `c` (circumradius `radius_m`, turned vertices `verts`) with
/// the solid side of `wall`, in coordinates centred on `c`.
#[inline]
pub(crate) fn wall_overlap(
    verts: &[[f64; 2]],
    radius_m: f64,
    c: [f64; 2],
    wall: &WorldWall,
) -> Option<Overlap> {
    wall.contact(c, radius_m)?;
    let mut planes = [HalfPlane {
        n: [0.0; 2],
        d: 0.0,
    }; 3];
    let np = match *wall {
        WorldWall::Line { point_m, normal } => {
            let p = [point_m[0] - c[0], point_m[1] - c[1]];
            planes[0] = HalfPlane {
                n: normal,
                d: normal[0] * p[0] + normal[1] * p[1],
            };
            1
        }
        WorldWall::Segment { a_m, b_m } => {
            let a = [a_m[0] - c[0], a_m[1] - c[1]];
            let b = [b_m[0] - c[0], b_m[1] - c[1]];
            let d = [b[0] - a[0], b[1] - a[1]];
            let mut ns = [d[1], -d[0]];
            // The solid side is the one away from the centre (the origin here).
            if -(a[0] * ns[0] + a[1] * ns[1]) < 0.0 {
                ns = [-ns[0], -ns[1]];
            }
            planes[0] = HalfPlane {
                n: ns,
                d: ns[0] * a[0] + ns[1] * a[1],
            };
            planes[1] = HalfPlane {
                n: [-d[0], -d[1]],
                d: -(d[0] * a[0] + d[1] * a[1]),
            };
            planes[2] = HalfPlane {
                n: d,
                d: d[0] * b[0] + d[1] * b[1],
            };
            3
        }
    };
    clip(verts, [0.0; 2], &planes[..np], [0.0; 2])
}

/// The area-law contact of pair `(i, j)` (effective mass `m_eff_kg`) from the committed history;
/// the trial history is written to `h`.
#[allow(clippy::too_many_arguments)]
#[inline]
pub(crate) fn pair_contact(
    law: &AreaLaw,
    zeta: f64,
    rot: &Rotated,
    polys: &[Polygon],
    q: &[f64],
    v: &[f64],
    i: usize,
    j: usize,
    m_eff_kg: f64,
    h: &mut History,
    dt_s: f64,
    period: Option<f64>,
) -> Option<AreaForce> {
    let (ov, c_j) = pair_overlap(rot, polys, q, i, j, period)?;
    let p = ov.centroid_m;
    let arm = [p[0] - c_j[0], p[1] - c_j[1]];
    let wj = v[3 * j + 2];
    let motion = PairMotion {
        v_i: [v[3 * i], v[3 * i + 1]],
        w_i: v[3 * i + 2],
        v_j_at_centroid: [v[3 * j] - wj * arm[1], v[3 * j + 1] + wj * arm[0]],
        m_eff_kg,
    };
    Some(evaluate(law, zeta, &ov, c_j, &motion, h, dt_s))
}

/// The area-law contact of particle `k` (mass `m_kg`, circumradius `radius_m`, turned vertices
/// `verts`) with `wall` moving with `frame`; the torque on the wall (`torque_j_n_m`) is about the
/// particle's centre, see [`wall_moment_about_origin`].
#[allow(clippy::too_many_arguments)]
#[inline]
pub(crate) fn wall_contact(
    law: &AreaLaw,
    zeta: f64,
    verts: &[[f64; 2]],
    radius_m: f64,
    q: &[f64],
    v: &[f64],
    k: usize,
    m_kg: f64,
    wall: &WorldWall,
    frame: &WallFrame,
    h: &mut History,
    dt_s: f64,
) -> Option<AreaForce> {
    let c = [q[3 * k], q[3 * k + 1]];
    let ov = wall_overlap(verts, radius_m, c, wall)?;
    let p = ov.centroid_m;
    let motion = PairMotion {
        v_i: [v[3 * k], v[3 * k + 1]],
        w_i: v[3 * k + 2],
        v_j_at_centroid: frame.velocity_at([c[0] + p[0], c[1] + p[1]]),
        m_eff_kg: m_kg,
    };
    Some(evaluate(law, zeta, &ov, [0.0; 2], &motion, h, dt_s))
}

/// Moment \[N·m\] about `origin_m` of the load a particle at `c` puts on a wall when the wall
/// pushes it with `force` and `torque` (about `c`): `−((c − o) × F + τ)`, by the balance of
/// angular momentum.
#[inline]
pub(crate) fn wall_moment_about_origin(
    c: [f64; 2],
    origin_m: [f64; 2],
    force: [f64; 2],
    torque_n_m: f64,
) -> f64 {
    let arm = [c[0] - origin_m[0], c[1] - origin_m[1]];
    -(arm[0] * force[1] - arm[1] * force[0] + torque_n_m)
}
