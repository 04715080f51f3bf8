//! Forward kinematics of the tree: pose, velocity, bias acceleration and Jacobians of every body.
//!
//! For a body `c` on a joint to its parent `p` (joint point `a_p` in the parent frame, `a_c` in
//! the child frame, joint translation `u` in the parent frame and rotation `psi`):
//!
//! ```text
//! th_c = th_p + th0 + psi
//! r_c  = r_p + R(th_p) (a_p + u) - R(th_c) a_c          (w1 = R(th_p)(a_p + u), w2 = R(th_c) a_c)
//! v_c  = v_p + w_p k x w1 + R(th_p) u' - w_c k x w2
//! a_c  = a_p + al_p k x w1 - w_p^2 w1 + 2 w_p k x R(th_p) u' + R(th_p) u'' - al_c k x w2 + w_c^2 w2
//! ```
//!
//! The Jacobians are the coefficients of `q'` in the velocities; the bias accelerations are the
//! accelerations with `q'' = 0` (centripetal and Coriolis terms, and prescribed accelerations).

use crate::joint::Source;
use crate::{Frame, Model};

/// Kinematic quantities of one body (world frame).
#[derive(Debug, Clone, PartialEq)]
pub struct BodyKinematics {
    /// Position of the centre of mass, m.
    pub r: [f64; 2],
    /// Angle, rad.
    pub theta: f64,
    /// `sin(theta)`, cached (every force element rotates body points by it).
    pub sin_theta: f64,
    /// `cos(theta)`, cached.
    pub cos_theta: f64,
    /// Velocity of the centre of mass, m/s.
    pub v: [f64; 2],
    /// Angular velocity, rad/s.
    pub omega: f64,
    /// Acceleration of the centre of mass with `q'' = 0`, m/s^2.
    pub a_bias: [f64; 2],
    /// Angular acceleration with `q'' = 0`, rad/s^2.
    pub alpha_bias: f64,
    /// `d v_x / d q'`.
    pub jx: Vec<f64>,
    /// `d v_y / d q'`.
    pub jy: Vec<f64>,
    /// `d omega / d q'`.
    pub jth: Vec<f64>,
}

impl BodyKinematics {
    fn ground(n: usize) -> Self {
        BodyKinematics {
            r: [0.0; 2],
            theta: 0.0,
            sin_theta: 0.0,
            cos_theta: 1.0,
            v: [0.0; 2],
            omega: 0.0,
            a_bias: [0.0; 2],
            alpha_bias: 0.0,
            jx: vec![0.0; n],
            jy: vec![0.0; n],
            jth: vec![0.0; n],
        }
    }
}

/// The kinematic state of all bodies; a reusable workspace (no allocation after creation).
#[derive(Debug, Clone)]
pub struct Kinematics {
    /// One entry per body, in model order.
    pub bodies: Vec<BodyKinematics>,
    ground: BodyKinematics,
    /// Per body, the coordinates its Jacobians may depend on (its own joint's and its
    /// ancestors'), ascending: the only entries of `jx`, `jy`, `jth` that can be non-zero.
    support: Vec<Vec<usize>>,
}

/// `k x a` for the out-of-plane unit vector `k`.
#[inline]
pub(crate) fn perp(a: [f64; 2]) -> [f64; 2] {
    [-a[1], a[0]]
}

/// `R(theta) a` with `sin(theta)`, `cos(theta)` given.
#[inline]
pub(crate) fn rotate_sc(s: f64, c: f64, a: [f64; 2]) -> [f64; 2] {
    [c * a[0] - s * a[1], s * a[0] + c * a[1]]
}

impl Kinematics {
    /// A workspace for `model`.
    pub fn new(model: &Model) -> Self {
        let n = model.dof();
        let mut support: Vec<Vec<usize>> = vec![Vec::new(); model.bodies.len()];
        for &c in &model.order {
            let joint = &model.joints[c];
            let mut own: Vec<usize> = match joint.parent {
                Frame::Ground => Vec::new(),
                Frame::Body(p) => support[p].clone(),
            };
            let sources = joint.translations.iter().map(|(_, s)| s);
            for src in sources.chain(joint.rotation.iter()) {
                if let Source::Coordinate { index, .. } = *src {
                    own.push(index);
                }
            }
            own.sort_unstable();
            own.dedup();
            support[c] = own;
        }
        Kinematics {
            bodies: vec![BodyKinematics::ground(n); model.bodies.len()],
            ground: BodyKinematics::ground(n),
            support,
        }
    }

    /// The coordinates body `body`'s Jacobians may depend on (its joint's and its ancestors'),
    /// ascending; every other Jacobian entry of the body is zero.
    pub fn support(&self, body: usize) -> &[usize] {
        &self.support[body]
    }

    /// Kinematics of `frame` (the ground has all zeros).
    pub fn frame(&self, frame: Frame) -> &BodyKinematics {
        match frame {
            Frame::Ground => &self.ground,
            Frame::Body(i) => &self.bodies[i],
        }
    }

    /// Recomputes everything at `(t, q, v)`.
    ///
    /// A child's Jacobians are its parent's carried across the joint
    /// (`J_c = J_p + (k x (w1 - w2)) J_th,p`), plus the joint's own coordinates, added at their
    /// entries only: `R(th_p) axis ratio` for a translation and `ratio (1, -k x w2)` for the
    /// rotation.
    pub fn update(&mut self, model: &Model, t: f64, q: &[f64], v: &[f64]) {
        let n = model.dof();
        for &c in &model.order {
            let joint = &model.joints[c];
            // Joint translation u (parent frame) and rotation psi, with rates and biases.
            let (mut u, mut du, mut ddu) = ([0.0; 2], [0.0; 2], [0.0; 2]);
            for (axis, src) in &joint.translations {
                let (s, ds, dds) = src.eval(t, q, v);
                for k in 0..2 {
                    u[k] += axis[k] * s;
                    du[k] += axis[k] * ds;
                    ddu[k] += axis[k] * dds;
                }
            }
            let (psi, dpsi, ddpsi) = match &joint.rotation {
                Some(src) => src.eval(t, q, v),
                None => (0.0, 0.0, 0.0),
            };
            let (parent, child) = match joint.parent {
                Frame::Ground => (&self.ground, &mut self.bodies[c]),
                Frame::Body(p) => {
                    // Tree order guarantees p != c; split the borrow.
                    let (a, b) = if p < c {
                        let (lo, hi) = self.bodies.split_at_mut(c);
                        (&lo[p], &mut hi[0])
                    } else {
                        let (lo, hi) = self.bodies.split_at_mut(p);
                        (&hi[0], &mut lo[c])
                    };
                    (a, b)
                }
            };
            let th_c = parent.theta + joint.angle_offset + psi;
            let w_p = parent.omega;
            let w_c = w_p + dpsi;
            let al_c = parent.alpha_bias + ddpsi;
            let ap_u = [joint.parent_point[0] + u[0], joint.parent_point[1] + u[1]];
            let (sp, cp) = (parent.sin_theta, parent.cos_theta);
            // A joint that turns nothing keeps its parent's angle, and its sine and cosine.
            let (sc, cc) = if joint.rotation.is_none() && joint.angle_offset == 0.0 {
                (sp, cp)
            } else {
                th_c.sin_cos()
            };
            let w1 = rotate_sc(sp, cp, ap_u);
            let w2 = rotate_sc(sc, cc, joint.child_point);
            let rdu = rotate_sc(sp, cp, du);
            let rddu = rotate_sc(sp, cp, ddu);
            let (pw1, pw2, prdu) = (perp(w1), perp(w2), perp(rdu));
            child.theta = th_c;
            child.sin_theta = sc;
            child.cos_theta = cc;
            child.omega = w_c;
            child.alpha_bias = al_c;
            for k in 0..2 {
                child.r[k] = parent.r[k] + w1[k] - w2[k];
                child.v[k] = parent.v[k] + w_p * pw1[k] + rdu[k] - w_c * pw2[k];
                child.a_bias[k] = parent.a_bias[k] + parent.alpha_bias * pw1[k] - w_p * w_p * w1[k]
                    + 2.0 * w_p * prdu[k]
                    + rddu[k]
                    - al_c * pw2[k]
                    + w_c * w_c * w2[k];
            }
            let arm = [pw1[0] - pw2[0], pw1[1] - pw2[1]];
            let (pjx, pjy, pjth) = (&parent.jx[..n], &parent.jy[..n], &parent.jth[..n]);
            let (cjx, cjy, cjth) = (&mut child.jx[..n], &mut child.jy[..n], &mut child.jth[..n]);
            for i in 0..n {
                let jth_p = pjth[i];
                cjth[i] = jth_p;
                cjx[i] = pjx[i] + arm[0] * jth_p;
                cjy[i] = pjy[i] + arm[1] * jth_p;
            }
            for (axis, src) in &joint.translations {
                if let Source::Coordinate { index, ratio } = *src {
                    let r = rotate_sc(sp, cp, *axis);
                    cjx[index] += r[0] * ratio;
                    cjy[index] += r[1] * ratio;
                }
            }
            if let Some(Source::Coordinate { index, ratio }) = joint.rotation {
                cjth[index] += ratio;
                cjx[index] -= pw2[0] * ratio;
                cjy[index] -= pw2[1] * ratio;
            }
        }
    }

    /// World position of the point `local` (body frame) of `frame`.
    pub fn point_position(&self, frame: Frame, local: [f64; 2]) -> [f64; 2] {
        let b = self.frame(frame);
        let s = rotate_sc(b.sin_theta, b.cos_theta, local);
        [b.r[0] + s[0], b.r[1] + s[1]]
    }

    /// World velocity of the point `local` of `frame`.
    pub fn point_velocity(&self, frame: Frame, local: [f64; 2]) -> [f64; 2] {
        let b = self.frame(frame);
        let s = perp(rotate_sc(b.sin_theta, b.cos_theta, local));
        [b.v[0] + b.omega * s[0], b.v[1] + b.omega * s[1]]
    }

    /// Bias acceleration (`q'' = 0`) of the point `local` of `frame`.
    pub fn point_bias_acceleration(&self, frame: Frame, local: [f64; 2]) -> [f64; 2] {
        let b = self.frame(frame);
        let s = rotate_sc(b.sin_theta, b.cos_theta, local);
        let ps = perp(s);
        [
            b.a_bias[0] + b.alpha_bias * ps[0] - b.omega * b.omega * s[0],
            b.a_bias[1] + b.alpha_bias * ps[1] - b.omega * b.omega * s[1],
        ]
    }

    /// Adds `scale * d . J_P` (the virtual power of a unit force `d` at the point) to `out`.
    pub fn add_point_jacobian(
        &self,
        frame: Frame,
        local: [f64; 2],
        d: [f64; 2],
        scale: f64,
        out: &mut [f64],
    ) {
        if let Frame::Ground = frame {
            return;
        }
        let b = self.frame(frame);
        let ps = perp(rotate_sc(b.sin_theta, b.cos_theta, local));
        let moment = ps[0] * d[0] + ps[1] * d[1];
        let n = out.len();
        let (jx, jy, jth) = (&b.jx[..n], &b.jy[..n], &b.jth[..n]);
        let (dx, dy, dm) = (scale * d[0], scale * d[1], scale * moment);
        for i in 0..n {
            out[i] += dx * jx[i] + dy * jy[i] + dm * jth[i];
        }
    }

    /// Adds the generalized force of a world force `f` (N) acting at point `local` of `frame`.
    pub fn add_point_force(&self, frame: Frame, local: [f64; 2], f: [f64; 2], out: &mut [f64]) {
        self.add_point_jacobian(frame, local, f, 1.0, out);
    }

    /// Adds the generalized force of a torque `tau` (N m) acting on `frame`.
    pub fn add_torque(&self, frame: Frame, tau: f64, out: &mut [f64]) {
        if let Frame::Ground = frame {
            return;
        }
        let b = self.frame(frame);
        for (o, j) in out.iter_mut().zip(&b.jth) {
            *o += tau * j;
        }
    }
}
