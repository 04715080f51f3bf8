//! Power flows and stored elastic energy of the contacts at a state: normal force times overlap rate (energy going into
//! the contacts) and friction dissipation, summed sequentially in pair then particle order.

use crate::config::BedConfig;
use crate::forces::ForceEngine;
use crate::frame::WallFrame;
use crate::law::{AreaLaw, ContactKinematics, ContactModel, ContactOutput, Prepared};
use crate::neighbor::min_image;
use crate::particles::Particles;
use crate::polygon::Polygon;
use crate::polygon_contact;

/// Power of all contacts \[W\] (positive: taken from the motion of the particles and walls).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ContactPower {
    /// `Σ F_n δ'` over normal contacts (elastic part returns, damping dissipates).
    pub normal_w: f64,
    /// `Σ −F_t · u` over contacts, `u` the slip velocity at the contact point: friction and
    /// tangential damping (the tangential spring's elastic part is included, it returns).
    pub friction_w: f64,
}

/// Adds the power of one contact with kinematics `k` and force `o` (on particle `i`).
fn add(p: &mut ContactPower, k: &ContactKinematics, o: &ContactOutput) {
    let [nx, ny] = k.normal;
    let [vx, vy] = k.relative_velocity_m_s;
    let vn = vx * nx + vy * ny;
    let fn_ = (o.force_n[0] - o.tangential_n[0]) * nx + (o.force_n[1] - o.tangential_n[1]) * ny;
    p.normal_w -= fn_ * vn;
    let w = k.spin_velocity_m_s;
    let slip = [vx - vn * nx + ny * w, vy - vn * ny - nx * w];
    p.friction_w -= o.tangential_n[0] * slip[0] + o.tangential_n[1] * slip[1];
}

impl ForceEngine {
    /// Contact power at `(q, v)` with the walls at `frame`, the tangential springs taken as the
    /// trial values an evaluation with history step `dt_hist_s` would use. Inputs must be
    /// valid (checked by a preceding [`ForceEngine::evaluate`] on the same state).
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn power(
        &mut self,
        config: &BedConfig,
        particles: &Particles,
        frame: &WallFrame,
        q: &[f64],
        v: &[f64],
        dt_hist_s: f64,
    ) -> ContactPower {
        self.update_neighbors(q, particles);
        if let (ContactModel::Area(pair), ContactModel::Area(wall), Some(polys)) =
            (&config.pair_law, &config.wall_law, &particles.polygons)
        {
            self.rotated.update(polys, q);
            return self.polygon_power(
                config,
                particles,
                polys,
                [pair, wall],
                frame,
                q,
                v,
                dt_hist_s,
            );
        }
        let (r, m) = (&particles.radius_m, &particles.mass_kg);
        let period = config.periodic_x_m;
        let pair_law = config.pair_law.prepared();
        let mut p = ContactPower::default();
        for (pair, committed) in self.neighbors.pairs.iter().zip(&self.pair_committed) {
            let (i, j) = (pair[0] as usize, pair[1] as usize);
            let dx = min_image(q[3 * i] - q[3 * j], period);
            let dy = q[3 * i + 1] - q[3 * j + 1];
            let rsq = dx * dx + dy * dy;
            let radsum = r[i] + r[j];
            if rsq >= radsum * radsum || rsq == 0.0 {
                continue;
            }
            let dist = rsq.sqrt();
            let k = ContactKinematics {
                normal: [dx / dist, dy / dist],
                overlap_m: radsum - dist,
                r_eff_m: r[i] * r[j] / radsum,
                m_eff_kg: m[i] * m[j] / (m[i] + m[j]),
                relative_velocity_m_s: [v[3 * i] - v[3 * j], v[3 * i + 1] - v[3 * j + 1]],
                spin_velocity_m_s: r[i] * v[3 * i + 2] + r[j] * v[3 * j + 2],
            };
            let mut h = *committed;
            let o = pair_law.evaluate(&k, &mut h, dt_hist_s);
            add(&mut p, &k, &o);
        }
        let wall_law = config.wall_law.prepared();
        let stride = self.wall_stride;
        for (w, wall) in config.walls.iter().enumerate() {
            let ww = wall.to_world(frame);
            for kp in 0..particles.len() {
                let c = [q[3 * kp], q[3 * kp + 1]];
                let Some(wc) = ww.contact(c, r[kp]) else {
                    continue;
                };
                let nrm = wc.normal;
                let at = [c[0] - r[kp] * nrm[0], c[1] - r[kp] * nrm[1]];
                let vw = frame.velocity_at(at);
                let k = ContactKinematics {
                    normal: nrm,
                    overlap_m: wc.overlap_m,
                    r_eff_m: r[kp],
                    m_eff_kg: m[kp],
                    relative_velocity_m_s: [v[3 * kp] - vw[0], v[3 * kp + 1] - vw[1]],
                    spin_velocity_m_s: r[kp] * v[3 * kp + 2],
                };
                let mut h = self.wall_committed[kp * stride + w];
                let o = wall_law.evaluate(&k, &mut h, dt_hist_s);
                add(&mut p, &k, &o);
            }
        }
        p
    }

    /// Elastic energy \[J\] stored in all contacts at `q` (walls at `frame`) on the loading
    /// branch of the normal laws (tangential springs left out).
    pub(crate) fn elastic_energy(
        &mut self,
        config: &BedConfig,
        particles: &Particles,
        frame: &WallFrame,
        q: &[f64],
    ) -> f64 {
        self.update_neighbors(q, particles);
        if let (ContactModel::Area(pair), ContactModel::Area(wall), Some(polys)) =
            (&config.pair_law, &config.wall_law, &particles.polygons)
        {
            self.rotated.update(polys, q);
            return self.polygon_elastic_energy(config, polys, [pair, wall], frame, q);
        }
        let r = &particles.radius_m;
        let mut e = 0.0;
        for pair in &self.neighbors.pairs {
            let (i, j) = (pair[0] as usize, pair[1] as usize);
            let dx = min_image(q[3 * i] - q[3 * j], config.periodic_x_m);
            let dy = q[3 * i + 1] - q[3 * j + 1];
            let delta = r[i] + r[j] - (dx * dx + dy * dy).sqrt();
            e += config
                .pair_law
                .elastic_energy_j(delta, r[i] * r[j] / (r[i] + r[j]));
        }
        for wall in &config.walls {
            let ww = wall.to_world(frame);
            for k in 0..particles.len() {
                if let Some(c) = ww.contact([q[3 * k], q[3 * k + 1]], r[k]) {
                    e += config.wall_law.elastic_energy_j(c.overlap_m, r[k]);
                }
            }
        }
        e
    }

    /// [`ForceEngine::power`] of polygons: per contact, the power the contact forces take from
    /// both partners, `−(F·v_i + τ_i ω_i + F_j·v_j + τ_j ω_j)`, split into friction
    /// (`−F_t u_t`) and the rest (elastic and normal dashpot).
    #[allow(clippy::too_many_arguments)]
    fn polygon_power(
        &self,
        config: &BedConfig,
        particles: &Particles,
        polys: &[Polygon],
        laws: [&AreaLaw; 2],
        frame: &WallFrame,
        q: &[f64],
        v: &[f64],
        dt_hist_s: f64,
    ) -> ContactPower {
        let mut p = ContactPower::default();
        let mut add_contact = |total_w: f64, friction_w: f64| {
            p.friction_w += friction_w;
            p.normal_w += total_w - friction_w;
        };
        let zeta = [self.pair_law, self.wall_law].map(|l| match l {
            Prepared::Area(_, z) => z,
            _ => 0.0,
        });
        let m = &particles.mass_kg;
        for (pair, committed) in self.neighbors.pairs.iter().zip(&self.pair_committed) {
            let (i, j) = (pair[0] as usize, pair[1] as usize);
            let mut h = *committed;
            let m_eff = m[i] * m[j] / (m[i] + m[j]);
            let Some(c) = polygon_contact::pair_contact(
                laws[0],
                zeta[0],
                &self.rotated,
                polys,
                q,
                v,
                i,
                j,
                m_eff,
                &mut h,
                dt_hist_s,
                config.periodic_x_m,
            ) else {
                continue;
            };
            let f = c;
            let total = -(f.force_n[0] * (v[3 * i] - v[3 * j])
                + f.force_n[1] * (v[3 * i + 1] - v[3 * j + 1])
                + f.torque_i_n_m * v[3 * i + 2]
                + f.torque_j_n_m * v[3 * j + 2]);
            add_contact(total, -f.tangential_n * f.slip_m_s);
        }
        let stride = self.wall_stride;
        for (w, wall) in config.walls.iter().enumerate() {
            let ww = wall.to_world(frame);
            for k in 0..particles.len() {
                let mut h = self.wall_committed[k * stride + w];
                let Some(c) = polygon_contact::wall_contact(
                    laws[1],
                    zeta[1],
                    self.rotated.of(k),
                    particles.radius_m[k],
                    q,
                    v,
                    k,
                    m[k],
                    &ww,
                    frame,
                    &mut h,
                    dt_hist_s,
                ) else {
                    continue;
                };
                let f = c;
                let centre = [q[3 * k], q[3 * k + 1]];
                let moment = polygon_contact::wall_moment_about_origin(
                    centre,
                    frame.origin_m,
                    f.force_n,
                    f.torque_i_n_m,
                );
                // The wall takes −F at its origin and the moment above.
                let total = -(f.force_n[0] * (v[3 * k] - frame.velocity_m_s[0])
                    + f.force_n[1] * (v[3 * k + 1] - frame.velocity_m_s[1])
                    + f.torque_i_n_m * v[3 * k + 2]
                    + moment * frame.angular_velocity_rad_s);
                add_contact(total, -f.tangential_n * f.slip_m_s);
            }
        }
        p
    }

    /// [`ForceEngine::elastic_energy`] of polygons: `½ k_a A²` per contact.
    fn polygon_elastic_energy(
        &self,
        config: &BedConfig,
        polys: &[Polygon],
        laws: [&AreaLaw; 2],
        frame: &WallFrame,
        q: &[f64],
    ) -> f64 {
        let mut e = 0.0;
        for pair in &self.neighbors.pairs {
            let (i, j) = (pair[0] as usize, pair[1] as usize);
            if let Some((o, _)) =
                polygon_contact::pair_overlap(&self.rotated, polys, q, i, j, config.periodic_x_m)
            {
                e += laws[0].elastic_energy_j(o.area_m2);
            }
        }
        for wall in &config.walls {
            let ww = wall.to_world(frame);
            for (k, poly) in polys.iter().enumerate() {
                let c = [q[3 * k], q[3 * k + 1]];
                let r = poly.circumradius_m();
                if let Some(o) = polygon_contact::wall_overlap(self.rotated.of(k), r, c, &ww) {
                    e += laws[1].elastic_energy_j(o.area_m2);
                }
            }
        }
        e
    }
}
