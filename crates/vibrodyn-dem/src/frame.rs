//! The moving wall frame given by the caller every step, and the load the bed puts on it.

/// Pose and velocity of the rigid frame the walls are attached to (the trough body, or a
/// prescribed floor motion), in world coordinates. Walls are defined in this frame's local
/// coordinates; a wall point `p_local` sits at `origin + R(angle) p_local` and moves with
/// `velocity + angular_velocity × (p − origin)`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WallFrame {
    /// Frame origin in world coordinates \[m\].
    pub origin_m: [f64; 2],
    /// Frame rotation (counter-clockwise) \[rad\].
    pub angle_rad: f64,
    /// Velocity of the frame origin \[m/s\].
    pub velocity_m_s: [f64; 2],
    /// Angular velocity of the frame \[rad/s\].
    pub angular_velocity_rad_s: f64,
}

impl WallFrame {
    /// A frame at rest at the world origin.
    pub fn fixed() -> Self {
        Self::default()
    }

    /// The vertically vibrated floor of the peer workload: `y = A (1 − cos ω t)`,
    /// `v = A ω sin ω t`.
    pub fn vertical_vibration(amplitude_m: f64, omega_rad_s: f64, time_s: f64) -> Self {
        let arg = omega_rad_s * time_s;
        Self {
            origin_m: [0.0, amplitude_m * (1.0 - arg.cos())],
            angle_rad: 0.0,
            velocity_m_s: [0.0, amplitude_m * omega_rad_s * arg.sin()],
            angular_velocity_rad_s: 0.0,
        }
    }

    /// Rotate a local vector into world axes.
    #[inline]
    pub fn rotate(&self, local: [f64; 2]) -> [f64; 2] {
        let (s, c) = self.angle_rad.sin_cos();
        [c * local[0] - s * local[1], s * local[0] + c * local[1]]
    }

    /// World position of a local point \[m\].
    #[inline]
    pub fn to_world(&self, local_m: [f64; 2]) -> [f64; 2] {
        let r = self.rotate(local_m);
        [self.origin_m[0] + r[0], self.origin_m[1] + r[1]]
    }

    /// World velocity \[m/s\] of the frame-fixed material point at world position `p_m`.
    #[inline]
    pub fn velocity_at(&self, p_m: [f64; 2]) -> [f64; 2] {
        let w = self.angular_velocity_rad_s;
        [
            self.velocity_m_s[0] - w * (p_m[1] - self.origin_m[1]),
            self.velocity_m_s[1] + w * (p_m[0] - self.origin_m[0]),
        ]
    }

    /// True when every field is finite.
    pub fn is_finite(&self) -> bool {
        self.origin_m.iter().all(|x| x.is_finite())
            && self.velocity_m_s.iter().all(|x| x.is_finite())
            && self.angle_rad.is_finite()
            && self.angular_velocity_rad_s.is_finite()
    }
}

/// Resultant load the bed exerts on the walls (world axes): the sum of the contact forces on
/// the walls and their moment about the wall frame origin. Equal and opposite to what the walls
/// do to the particles, so a multibody model applies it to the trough body.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WallLoad {
    /// Force on the walls \[N\] (world axes).
    pub force_n: [f64; 2],
    /// Moment on the walls about the wall frame origin \[N·m\] (counter-clockwise positive).
    pub torque_n_m: f64,
}
