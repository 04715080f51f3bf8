//! The overlap of a convex polygon with a convex region (another polygon, or the solid side of
//! a wall), and the derivatives of its area that make the area-potential contact force.
//!
//! The polygon `P` is clipped by the region's half-planes (Sutherland–Hodgman) and every edge of
//! the result `C = P ∩ R` is tagged as a piece of `P`'s boundary or of the region's. Moving `P`
//! by `dx` and turning it by `dθ` about its reference point `c` changes the area by
//!
//! ```text
//! dA = Σ_{edges of C on ∂P} N_e · dx + Σ_{edges of C on ∂P} ((m_e − c) × N_e) dθ
//! ```
//!
//! with `N_e` the outward edge normal times the edge length and `m_e` the edge midpoint (the
//! rest of `∂P` is outside `R` and sweeps no overlap). The same sum over the region's edges gives
//! the derivatives with respect to the region's own motion. See docs/dem.md, "Convex polygons".

use crate::polygon::MAX_POLYGON_VERTICES;

/// Vertex capacity of a clipped polygon (each half-plane adds at most one vertex).
const CAP: usize = 2 * MAX_POLYGON_VERTICES + 4;

/// The half-plane `n · x ≤ d` (`n` need not be unit length).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct HalfPlane {
    pub(crate) n: [f64; 2],
    pub(crate) d: f64,
}

/// Overlap of a polygon `P` (reference point `c_p`) with a region `R` (reference point `c_r`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Overlap {
    /// Area of `P ∩ R` \[m²\].
    pub(crate) area_m2: f64,
    /// `∂A/∂x_P` \[m\]: points out of `P` into `R`; its length is the length of the chord(s).
    pub(crate) grad_m: [f64; 2],
    /// `∂A/∂θ_P` about `c_p` \[m²\].
    pub(crate) dtheta_p_m2: f64,
    /// `∂A/∂θ_R` about `c_r` \[m²\].
    pub(crate) dtheta_r_m2: f64,
    /// Centroid of `P ∩ R` \[m\].
    pub(crate) centroid_m: [f64; 2],
}

/// Vertex capacity that covers two hexagons, or a hexagon and a wall: the common contacts get
/// buffers of this size (zeroing the full [`CAP`] buffers cost about a tenth of a polygon
/// bed's force evaluation).
const SMALL_CAP: usize = 12;

/// The overlap of the counter-clockwise polygon `p` with the intersection of `planes`, or None
/// if it is empty. Coordinates should be taken relative to a point near the contact (the caller
/// uses `P`'s centre) so that small overlaps keep their digits.
#[inline]
pub(crate) fn clip(
    p: &[[f64; 2]],
    c_p: [f64; 2],
    planes: &[HalfPlane],
    c_r: [f64; 2],
) -> Option<Overlap> {
    // Each half-plane adds at most one vertex: `p.len() + planes.len()` bounds every clipped
    // polygon. The same arithmetic either way; only the buffers' size differs.
    if p.len() + planes.len() <= SMALL_CAP {
        clip_in::<SMALL_CAP>(p, c_p, planes, c_r)
    } else {
        clip_in::<CAP>(p, c_p, planes, c_r)
    }
}

/// [`clip`] with vertex buffers of `N` entries (`N >= p.len() + planes.len()`).
fn clip_in<const N: usize>(
    p: &[[f64; 2]],
    c_p: [f64; 2],
    planes: &[HalfPlane],
    c_r: [f64; 2],
) -> Option<Overlap> {
    // `own[k]`: the edge leaving vertex k lies on ∂P.
    let mut pts_a = [[0.0; 2]; N];
    let mut own_a = [true; N];
    let mut pts_b = [[0.0; 2]; N];
    let mut own_b = [true; N];
    let (mut src_pts, mut src_own) = (&mut pts_a, &mut own_a);
    let (mut dst_pts, mut dst_own) = (&mut pts_b, &mut own_b);
    let mut len = p.len();
    src_pts[..len].copy_from_slice(p);
    let mut dist = [0.0; N];
    for plane in planes {
        let mut inside = 0;
        for k in 0..len {
            let v = src_pts[k];
            dist[k] = plane.n[0] * v[0] + plane.n[1] * v[1] - plane.d;
            inside += usize::from(dist[k] <= 0.0);
        }
        if inside == len {
            continue;
        }
        if inside == 0 {
            return None;
        }
        let mut out = 0;
        for k in 0..len {
            let k1 = if k + 1 == len { 0 } else { k + 1 };
            let (s0, s1) = (dist[k], dist[k1]);
            let (in0, in1) = (s0 <= 0.0, s1 <= 0.0);
            if in0 {
                dst_pts[out] = src_pts[k];
                dst_own[out] = src_own[k];
                out += 1;
            }
            if in0 != in1 {
                let (v0, v1) = (src_pts[k], src_pts[k1]);
                let t = s0 / (s0 - s1);
                dst_pts[out] = [v0[0] + t * (v1[0] - v0[0]), v0[1] + t * (v1[1] - v0[1])];
                // Leaving the region: the next edge runs along the clip line.
                dst_own[out] = if in0 { false } else { src_own[k] };
                out += 1;
            }
        }
        if out < 3 {
            return None;
        }
        std::mem::swap(&mut src_pts, &mut dst_pts);
        std::mem::swap(&mut src_own, &mut dst_own);
        len = out;
    }
    let (pts, own) = (&src_pts[..len], &src_own[..len]);
    let mut twice_area = 0.0;
    let mut cx = 0.0;
    let mut cy = 0.0;
    let mut grad = [0.0; 2];
    let mut dtheta_p = 0.0;
    let mut dtheta_r = 0.0;
    for k in 0..len {
        let u = pts[k];
        let w = pts[if k + 1 == len { 0 } else { k + 1 }];
        let cross = u[0] * w[1] - u[1] * w[0];
        twice_area += cross;
        cx += (u[0] + w[0]) * cross;
        cy += (u[1] + w[1]) * cross;
        let n = [w[1] - u[1], u[0] - w[0]];
        let mid = [0.5 * (u[0] + w[0]), 0.5 * (u[1] + w[1])];
        if own[k] {
            grad[0] += n[0];
            grad[1] += n[1];
            dtheta_p += (mid[0] - c_p[0]) * n[1] - (mid[1] - c_p[1]) * n[0];
        } else {
            dtheta_r += (mid[0] - c_r[0]) * n[1] - (mid[1] - c_r[1]) * n[0];
        }
    }
    if twice_area.is_nan() || twice_area <= 0.0 {
        return None;
    }
    Some(Overlap {
        area_m2: 0.5 * twice_area,
        grad_m: grad,
        dtheta_p_m2: dtheta_p,
        dtheta_r_m2: dtheta_r,
        centroid_m: [cx / (3.0 * twice_area), cy / (3.0 * twice_area)],
    })
}

/// The half-planes of the interior of the counter-clockwise polygon `v` moved by `shift`
/// (written to `out`; returns their number). The contacts use [`cutting_planes`]; this full set
/// is their reference in the tests.
#[cfg(test)]
pub(crate) fn polygon_planes(v: &[[f64; 2]], shift: [f64; 2], out: &mut [HalfPlane]) -> usize {
    let n = v.len();
    for k in 0..n {
        let (a, b) = (v[k], v[if k + 1 == n { 0 } else { k + 1 }]);
        let normal = [b[1] - a[1], a[0] - b[0]];
        out[k] = HalfPlane {
            n: normal,
            d: normal[0] * (a[0] + shift[0]) + normal[1] * (a[1] + shift[1]),
        };
    }
    n
}

/// The half-planes of [`polygon_planes`] that can cut a polygon lying within `radius_m` of the
/// origin, in the same order (returns their number). A plane whose line is farther than
/// `radius_m` from the origin (with a margin of 1e-9 of it, far above rounding) holds every
/// vertex of such a polygon, so [`clip`] would pass over it unchanged: leaving it out gives the
/// same overlap to the bit, for less work.
#[inline]
pub(crate) fn cutting_planes(
    v: &[[f64; 2]],
    shift: [f64; 2],
    radius_m: f64,
    out: &mut [HalfPlane],
) -> usize {
    let r2 = radius_m * radius_m * (1.0 + 1e-9);
    let n = v.len();
    let mut kept = 0;
    for k in 0..n {
        let (a, b) = (v[k], v[if k + 1 == n { 0 } else { k + 1 }]);
        let normal = [b[1] - a[1], a[0] - b[0]];
        let d = normal[0] * (a[0] + shift[0]) + normal[1] * (a[1] + shift[1]);
        // The line's distance from the origin is d / |normal|.
        if d > 0.0 && d * d > (normal[0] * normal[0] + normal[1] * normal[1]) * r2 {
            continue;
        }
        out[kept] = HalfPlane { n: normal, d };
        kept += 1;
    }
    kept
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::polygon::Polygon;
    use crate::rng::SplitMix64;
    use parry2d_f64::math::Vector;
    use parry2d_f64::transformation::convex_polygons_intersection_points;

    fn placed(p: &Polygon, x: f64, y: f64, th: f64) -> Vec<[f64; 2]> {
        let mut out = [[0.0; 2]; MAX_POLYGON_VERTICES];
        let n = p.place(x, y, th, &mut out);
        out[..n].to_vec()
    }

    fn overlap_of(a: &Polygon, qa: [f64; 3], b: &Polygon, qb: [f64; 3]) -> Option<Overlap> {
        let pa = placed(a, qa[0], qa[1], qa[2]);
        let pb = placed(b, qb[0], qb[1], qb[2]);
        let mut planes = [HalfPlane {
            n: [0.0; 2],
            d: 0.0,
        }; MAX_POLYGON_VERTICES];
        let np = polygon_planes(&pb, [0.0; 2], &mut planes);
        clip(&pa, [qa[0], qa[1]], &planes[..np], [qb[0], qb[1]])
    }

    fn area(a: &Polygon, qa: [f64; 3], b: &Polygon, qb: [f64; 3]) -> f64 {
        overlap_of(a, qa, b, qb).map_or(0.0, |o| o.area_m2)
    }

    /// Random overlapping pairs of random convex polygons.
    fn cases() -> Vec<(Polygon, [f64; 3], Polygon, [f64; 3])> {
        let mut rng = SplitMix64::new(7);
        let mut out = Vec::new();
        while out.len() < 200 {
            let shape = |rng: &mut SplitMix64| {
                let n = 3 + (rng.next_f64() * 6.0) as usize;
                let pts: Vec<[f64; 2]> = (0..n)
                    .map(|_| {
                        let a = rng.next_f64() * std::f64::consts::TAU;
                        let r = 0.5 + 0.5 * rng.next_f64();
                        [r * a.cos(), 0.7 * r * a.sin()]
                    })
                    .collect();
                Polygon::from_points(&pts).ok()
            };
            let (Some(a), Some(b)) = (shape(&mut rng), shape(&mut rng)) else {
                continue;
            };
            let qa = [0.0, 0.0, rng.next_f64() * 6.3];
            let d = 0.6 + 0.8 * rng.next_f64();
            let phi = rng.next_f64() * 6.3;
            let qb = [d * phi.cos(), d * phi.sin(), rng.next_f64() * 6.3];
            if area(&a, qa, &b, qb) > 1e-3 {
                out.push((a, qa, b, qb));
            }
        }
        out
    }

    #[test]
    fn area_agrees_with_parry_intersection() {
        for (a, qa, b, qb) in cases() {
            let pa: Vec<Vector> = placed(&a, qa[0], qa[1], qa[2])
                .iter()
                .map(|p| Vector::new(p[0], p[1]))
                .collect();
            let pb: Vec<Vector> = placed(&b, qb[0], qb[1], qb[2])
                .iter()
                .map(|p| Vector::new(p[0], p[1]))
                .collect();
            let mut inter = Vec::new();
            convex_polygons_intersection_points(&pa, &pb, &mut inter);
            let n = inter.len();
            let parry: f64 = 0.5
                * (0..n)
                    .map(|k| {
                        let (u, w) = (inter[k], inter[(k + 1) % n]);
                        u.x * w.y - u.y * w.x
                    })
                    .sum::<f64>()
                    .abs();
            let ours = area(&a, qa, &b, qb);
            assert!((ours - parry).abs() < 1e-12, "{ours} vs parry {parry}");
        }
    }

    #[test]
    fn derivatives_match_finite_differences() {
        let h = 1e-6;
        for (a, qa, b, qb) in cases() {
            let o = overlap_of(&a, qa, &b, qb).unwrap();
            let shift = |q: [f64; 3], k: usize, s: f64| {
                let mut q = q;
                q[k] += s;
                q
            };
            let d_a = |k: usize| {
                (area(&a, shift(qa, k, h), &b, qb) - area(&a, shift(qa, k, -h), &b, qb)) / (2.0 * h)
            };
            let d_b = |k: usize| {
                (area(&a, qa, &b, shift(qb, k, h)) - area(&a, qa, &b, shift(qb, k, -h))) / (2.0 * h)
            };
            let fd = [d_a(0), d_a(1), d_a(2), d_b(0), d_b(2)];
            let ours = [
                o.grad_m[0],
                o.grad_m[1],
                o.dtheta_p_m2,
                -o.grad_m[0],
                o.dtheta_r_m2,
            ];
            for (k, (o, f)) in ours.iter().zip(fd).enumerate() {
                assert!(
                    (o - f).abs() < 1e-6,
                    "component {k}: {o} vs finite difference {f}"
                );
            }
        }
    }

    /// Clipping by the cutting planes alone gives every overlap of the random pairs to the bit,
    /// and leaves planes out on most of them.
    #[test]
    fn cutting_planes_give_the_same_bits() {
        let mut left_out = 0;
        for (a, qa, b, qb) in cases() {
            let pa = placed(&a, 0.0, 0.0, qa[2]);
            let pb = placed(&b, 0.0, 0.0, qb[2]);
            let shift = [qb[0] - qa[0], qb[1] - qa[1]];
            let mut all = [HalfPlane {
                n: [0.0; 2],
                d: 0.0,
            }; MAX_POLYGON_VERTICES];
            let mut cut = all;
            let n_all = polygon_planes(&pb, shift, &mut all);
            let n_cut = cutting_planes(&pb, shift, a.circumradius_m(), &mut cut);
            left_out += n_all - n_cut;
            assert_eq!(
                clip(&pa, [0.0; 2], &all[..n_all], shift),
                clip(&pa, [0.0; 2], &cut[..n_cut], shift)
            );
        }
        assert!(left_out > 200, "{left_out} planes left out over 200 pairs");
    }

    #[test]
    fn face_on_face_gives_the_rectangle() {
        // Two unit squares, one sunk 0.1 into the other along y.
        let s = Polygon::from_points(&[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]).unwrap();
        let o = overlap_of(&s, [0.0, 0.9, 0.0], &s, [0.0, 0.0, 0.0]).unwrap();
        assert!((o.area_m2 - 0.1).abs() < 1e-12);
        assert!(o.grad_m[0].abs() < 1e-12 && (o.grad_m[1] + 1.0).abs() < 1e-12);
        assert!(o.dtheta_p_m2.abs() < 1e-12 && o.dtheta_r_m2.abs() < 1e-12);
        assert!((o.centroid_m[1] - 0.45).abs() < 1e-12 && o.centroid_m[0].abs() < 1e-12);
        assert!(overlap_of(&s, [0.0, 1.0 + 1e-9, 0.0], &s, [0.0; 3]).is_none());
    }
}
