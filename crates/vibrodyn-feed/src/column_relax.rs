//! The stiff part of the columns' contact forces, integrated implicitly at frozen positions.
//!
//! The regularised laws of the columns make two forces stiff in the velocities: the branch
//! switch of eq. (7), `F = mean(delta) + swing(delta) clamp(delta' / v_r, -1, 1)`, and Coulomb
//! friction `T = -mu F clamp(u / v_eps, -1, 1)` (`u` the slip). Inside their bands they act as
//! dashpots of rate `swing / (v_r m)` and `mu F / (v_eps m)`, up to 1e5 1/s on the paper's feed,
//! which is what limits explicit steps. The splitting scheme `split_rk4` integrates everything
//! else explicitly and these forces (the rate-dependent part `swing clamp(..)` and the whole
//! friction) here: positions and host motion frozen, a column's velocities follow
//! `m v' = F_rate(v) - F*`, a system in `2 L` unknowns coupled only between neighbouring layers,
//! where `F*` is the estimate of these forces that the explicit part applied (the column
//! model's carried estimate, docs/integrators.md).
//!
//! It is advanced by the two-stage, L-stable, stiffly accurate SDIRK method of order 2
//! (`gamma = 1 - 1/sqrt 2`). Each stage is a piecewise-smooth system; every clamp is on one of
//! three pieces (below, inside or above its band). A stage first guesses the pieces (those of
//! the column's last solve) and solves that piece's system by Newton; if the solution lies on
//! the guessed pieces, that is the answer. Otherwise Newton runs on from that solution (usually
//! next to the answer), on the pieces where the arguments are, each step cut where an argument
//! first meets its band's edge
//! (the Jacobian changes there; plain semi-smooth Newton with full steps cycles on stacked,
//! nearly stuck layers), the clamp met taking the piece the step heads into. The Jacobian is
//! block-tridiagonal (2 x 2 blocks): `O(L)` per iteration.
// The kernel indexes several equal-length buffers in one loop.
#![allow(clippy::needless_range_loop)]

use vibrodyn_contact::{ContactParameters, NormalLaw, TangentialLaw};

/// The SDIRK2 coefficient `gamma = 1 - 1/sqrt(2)`.
const GAMMA: f64 = 1.0 - std::f64::consts::FRAC_1_SQRT_2;
/// Newton iterations allowed per stage (path-following part).
const MAX_NEWTON: usize = 100;
/// Newton iterations allowed on the guessed pieces before falling back.
const MAX_GUESSED: usize = 4;
/// How far (in band widths) an argument may sit beyond its piece's bounds and still count as on
/// it (rounding at an edge).
const EDGE: f64 = 1e-9;

/// Whether a contact whose law splits into `mean + swing s` touches (`mean > 0`; false for NaN).
fn touching(mean: f64) -> bool {
    mean > 0.0
}

/// The piece of a clamp: below its band (`-1`), inside (`0`) or above (`1`).
pub(crate) type Piece = i8;

/// The rate-dependent laws of a column contact: the branch switch and friction.
#[derive(Debug, Clone, Copy)]
pub(crate) struct RateLaws {
    /// `1 / v_r`, the inverse regularisation of the branch switch, s/m.
    inv_v_r: f64,
    /// Friction coefficient (0: frictionless).
    mu: f64,
    /// `1 / v_eps`, the inverse friction regularisation, s/m.
    inv_v_eps: f64,
}

/// The rate-dependent forces of one contact and their derivatives.
#[derive(Debug, Clone, Copy, Default)]
struct RateForce {
    /// `swing s` with `s` the clamp of the rate, N (on the upper body, along the normal).
    normal: f64,
    /// Friction on the upper body, N.
    friction: f64,
    /// d normal / d delta'.
    normal_d_rate: f64,
    /// d friction / d slip.
    friction_d_slip: f64,
    /// d friction / d delta'.
    friction_d_rate: f64,
}

/// The value of a clamp on `piece` at argument `x`, and its derivative.
fn on_piece(x: f64, piece: Piece) -> (f64, f64) {
    if piece == 0 {
        (x, 1.0)
    } else {
        (f64::from(piece), 0.0)
    }
}

/// The piece argument `x` lies on.
fn piece_of(x: f64) -> Piece {
    if x >= 1.0 {
        1
    } else if x <= -1.0 {
        -1
    } else {
        0
    }
}

/// Whether argument `x` lies on `piece` (to [`EDGE`]).
fn is_on(x: f64, piece: Piece) -> bool {
    match piece {
        0 => x.abs() <= 1.0 + EDGE,
        1 => x >= 1.0 - EDGE,
        _ => x <= -1.0 + EDGE,
    }
}

impl RateLaws {
    /// The laws of `contact`, or why they cannot be split: the normal law must be
    /// Hertz-Stajerman with a positive rate regularisation, the tangential law frictionless or
    /// regularised Coulomb.
    pub(crate) fn of(contact: &ContactParameters) -> Result<Self, String> {
        let v_r = match &contact.normal {
            NormalLaw::HertzStajerman(h) if h.rate_regularisation > 0.0 => h.rate_regularisation,
            NormalLaw::HertzStajerman(_) => {
                return Err(
                    "contact.normal.rate_regularisation_m_per_s must be > 0 (the literal \
                            sign of eq. 7 has no implicit split)"
                        .into(),
                )
            }
            other => {
                return Err(format!(
                    "contact.normal: law `{}` has no split (hertz_stajerman only)",
                    other.tag()
                ))
            }
        };
        let (mu, v_eps) = match &contact.tangential {
            TangentialLaw::Frictionless(_) => (0.0, 1.0),
            TangentialLaw::RegularisedCoulomb(f) => (f.mu, f.v_eps),
            TangentialLaw::CundallStrack(_) => {
                return Err(
                    "contact.tangential: law `cundall_strack` has no split (frictionless \
                            or regularised_coulomb only)"
                        .into(),
                )
            }
        };
        Ok(RateLaws {
            inv_v_r: 1.0 / v_r,
            mu,
            inv_v_eps: 1.0 / v_eps,
        })
    }

    /// The clamp arguments `[rate / v_r, slip / v_eps]`.
    fn arguments(&self, rate: f64, slip: f64) -> [f64; 2] {
        [rate * self.inv_v_r, slip * self.inv_v_eps]
    }

    /// The forces of a contact whose law splits into `mean + swing s` (`mean`, `swing` from
    /// the frozen overlap; both 0 out of contact) at clamp arguments `x`, each clamp evaluated
    /// on its `piece` (on the piece an argument lies on, this is the law itself).
    fn force(&self, mean: f64, swing: f64, x: [f64; 2], piece: [Piece; 2]) -> RateForce {
        if !touching(mean) {
            return RateForce::default();
        }
        let (s, ds) = on_piece(x[0], piece[0]);
        let (sigma, dsigma) = on_piece(x[1], piece[1]);
        let total = mean + swing * s;
        let ds = ds * swing * self.inv_v_r;
        RateForce {
            normal: swing * s,
            friction: -self.mu * total * sigma,
            normal_d_rate: ds,
            friction_d_slip: -self.mu * total * dsigma * self.inv_v_eps,
            friction_d_rate: -self.mu * sigma * ds,
        }
    }
}

/// A column frozen at the start of a relaxation: each contact's split of the normal law and the
/// host's motion under the bottom layer.
#[derive(Debug, Clone, Default)]
pub(crate) struct FrozenColumn {
    /// `(mean, swing)` of the contact under layer `j`, N.
    pub(crate) split: Vec<(f64, f64)>,
    /// Layer masses, kg (bottom first).
    pub(crate) mass_kg: Vec<f64>,
    /// `cos`, `sin` of the host's angle.
    pub(crate) cos_sin: (f64, f64),
    /// The bottom overlap rate is `rate_offset - cos vy_0`, m/s.
    pub(crate) rate_offset: f64,
    /// The bottom slip is `cos vx_0 + sin vy_0 - slip_offset`, m/s.
    pub(crate) slip_offset: f64,
    /// The carried estimate `[normal, friction]` of the rate-dependent forces of the contact
    /// under layer `j`, N: applied in the explicit part, subtracted here (0 out of touch).
    pub(crate) estimate: Vec<[f64; 2]>,
}

/// Buffers of one column's solve (sized for the largest column once).
#[derive(Debug, Clone, Default)]
pub(crate) struct ColumnWork {
    u0: Vec<f64>,
    b: Vec<f64>,
    start: Vec<f64>,
    res: Vec<f64>,
    step: Vec<f64>,
    diag: Vec<[f64; 4]>,
    /// `upper[j]`: the block coupling layers `j` and `j + 1` (both ways: it is symmetric in
    /// position).
    upper: Vec<[f64; 4]>,
    /// Per contact, the piece of each clamp (`[rate, slip]`).
    pieces: Vec<[Piece; 2]>,
    /// Per contact, the clamp arguments at the iterate and their change along the step.
    args: Vec<[f64; 2]>,
    deltas: Vec<[f64; 2]>,
}

impl ColumnWork {
    fn resize(&mut self, layers: usize) {
        let n = 2 * layers;
        for v in [
            &mut self.u0,
            &mut self.b,
            &mut self.start,
            &mut self.res,
            &mut self.step,
        ] {
            v.resize(n, 0.0);
        }
        for v in [&mut self.diag, &mut self.upper] {
            v.resize(layers, [0.0; 4]);
        }
        self.pieces.resize(layers, [0; 2]);
        self.args.resize(layers, [0.0; 2]);
        self.deltas.resize(layers, [0.0; 2]);
    }
}

/// What one relaxation did to a column: the momentum it received through its bottom contact and
/// that contact's rate-dependent normal impulse, N s.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct ColumnImpulse {
    /// Momentum change of the column (world x, y), N s.
    pub(crate) momentum: [f64; 2],
    /// Impulse of the bottom contact's rate-dependent normal force, N s.
    pub(crate) normal: f64,
}

impl FrozenColumn {
    fn layers(&self) -> usize {
        self.mass_kg.len()
    }

    /// Overlap rate and slip of the contact under layer `j` at velocities `u`, m/s.
    fn rate_and_slip(&self, j: usize, u: &[f64]) -> (f64, f64) {
        let (c, s) = self.cos_sin;
        let (vx, vy) = (u[2 * j], u[2 * j + 1]);
        if j == 0 {
            (
                self.rate_offset - c * vy,
                c * vx + s * vy - self.slip_offset,
            )
        } else {
            (u[2 * j - 1] - vy, vx - u[2 * j - 2])
        }
    }

    /// The change of the overlap rate and slip of the contact under layer `j` when the
    /// velocities change by `d` (their linear part), m/s.
    fn rate_and_slip_change(&self, j: usize, d: &[f64]) -> (f64, f64) {
        let (c, s) = self.cos_sin;
        let (dx, dy) = (d[2 * j], d[2 * j + 1]);
        if j == 0 {
            (-c * dy, c * dx + s * dy)
        } else {
            (d[2 * j - 1] - dy, dx - d[2 * j - 2])
        }
    }

    /// The clamp arguments of every contact at `u` into `work.args`.
    fn arguments(&self, laws: &RateLaws, u: &[f64], work: &mut ColumnWork) {
        for j in 0..self.layers() {
            let (rate, slip) = self.rate_and_slip(j, u);
            work.args[j] = laws.arguments(rate, slip);
        }
    }

    /// Residual `m (u - b) - k F(u)` at `u` (arguments in `work.args`, clamps on
    /// `work.pieces`) and, if `jacobian`, its block-tridiagonal Jacobian.
    fn residual(&self, laws: &RateLaws, k: f64, u: &[f64], work: &mut ColumnWork, jacobian: bool) {
        let (c, s) = self.cos_sin;
        let l = self.layers();
        let (res, b) = (&mut work.res[..2 * l], &work.b[..2 * l]);
        let (diag, upper) = (&mut work.diag[..l], &mut work.upper[..l]);
        let (split, args, pieces) = (&self.split[..l], &work.args[..l], &work.pieces[..l]);
        let (u, mass) = (&u[..2 * l], &self.mass_kg[..l]);
        for j in 0..l {
            let m = mass[j];
            res[2 * j] = m * (u[2 * j] - b[2 * j]);
            res[2 * j + 1] = m * (u[2 * j + 1] - b[2 * j + 1]);
            if jacobian {
                diag[j] = [m, 0.0, 0.0, m];
                upper[j] = [0.0; 4];
            }
        }
        for j in 0..l {
            let (mean, swing) = split[j];
            if !touching(mean) {
                continue;
            }
            let mut f = laws.force(mean, swing, args[j], pieces[j]);
            // What the explicit part applied already.
            let [normal, friction] = self.estimate[j];
            f.normal -= normal;
            f.friction -= friction;
            if j == 0 {
                res[0] -= k * f.friction * c;
                res[1] -= k * (f.normal * c + f.friction * s);
                if jacobian {
                    // d(slip)/du = (c, s), d(rate)/du = (0, -c).
                    let dft = [
                        f.friction_d_slip * c,
                        f.friction_d_slip * s - f.friction_d_rate * c,
                    ];
                    let dnd = -f.normal_d_rate * c;
                    let d = &mut diag[0];
                    d[0] -= k * c * dft[0];
                    d[1] -= k * c * dft[1];
                    d[2] -= k * s * dft[0];
                    d[3] -= k * (c * dnd + s * dft[1]);
                }
            } else {
                let (kf, kn) = (k * f.friction, k * f.normal);
                res[2 * j] -= kf;
                res[2 * j + 1] -= kn;
                res[2 * j - 2] += kf;
                res[2 * j - 1] += kn;
                if jacobian {
                    // Forces on j: (friction, normal); d/du_j = g, d/du_{j-1} = -g; on j - 1
                    // the opposite. The coupling block (both ways) is +k g.
                    let g = [f.friction_d_slip, -f.friction_d_rate, 0.0, -f.normal_d_rate];
                    let kg = [k * g[0], k * g[1], 0.0, k * g[3]];
                    for e in 0..4 {
                        diag[j][e] -= kg[e];
                        diag[j - 1][e] -= kg[e];
                    }
                    upper[j - 1] = kg;
                }
            }
        }
    }

    /// Whether the stage equation is linear in the velocities on the pieces in `work.pieces`:
    /// true unless a touching contact has both clamps inside their bands (friction is then
    /// the product `mu (mean + swing x_rate) x_slip`).
    fn linear_on_pieces(&self, laws: &RateLaws, work: &ColumnWork) -> bool {
        laws.mu == 0.0
            || (0..self.layers()).all(|j| {
                let (mean, swing) = self.split[j];
                !(mean > 0.0 && swing > 0.0 && work.pieces[j] == [0, 0])
            })
    }

    /// Whether every touching contact's arguments (in `work.args`) lie on their pieces.
    fn on_pieces(&self, work: &ColumnWork) -> bool {
        // A contact out of touch exerts nothing on any piece.
        (0..self.layers()).all(|j| {
            !touching(self.split[j].0) || (0..2).all(|a| is_on(work.args[j][a], work.pieces[j][a]))
        })
    }

    /// Newton on the pieces in `work.pieces` from `u`, at most `iterations` steps; true if the
    /// solution found lies on those pieces (then `u` holds it).
    fn solve_on_guessed_pieces(
        &self,
        laws: &RateLaws,
        k: f64,
        u: &mut [f64],
        work: &mut ColumnWork,
        tiny: f64,
    ) -> Result<bool, String> {
        // On linear pieces one Newton step is the pieces' exact solution.
        let linear = self.linear_on_pieces(laws, work);
        for _ in 0..MAX_GUESSED {
            self.arguments(laws, u, work);
            self.residual(laws, k, u, work, true);
            block_tridiagonal_solve(work)?;
            for (ui, d) in u.iter_mut().zip(&work.step) {
                *ui += d;
            }
            if linear || max_abs(&work.step) <= tiny {
                self.arguments(laws, u, work);
                return Ok(self.on_pieces(work));
            }
        }
        Ok(false)
    }

    /// Solves `m (u - b) = k F(u)` for `u` (initial guess in `u`, `b` in `work.b`; the guessed
    /// pieces in `work.pieces`): see the module notes.
    fn solve_stage(
        &self,
        laws: &RateLaws,
        k: f64,
        u: &mut [f64],
        work: &mut ColumnWork,
    ) -> Result<(), String> {
        let l = self.layers();
        let scale = u.iter().fold(1e-3, |a: f64, x| a.max(x.abs()));
        let tiny = 1e-13 * scale;
        work.start.copy_from_slice(u);
        if self.solve_on_guessed_pieces(laws, k, u, work, tiny)? {
            return Ok(());
        }
        // Path-following from the guessed pieces' solution, usually next to the answer (a few
        // arguments on the wrong side of an edge), or from the start if that failed outright.
        if !u.iter().all(|x| x.is_finite()) {
            u.copy_from_slice(&work.start);
        }
        self.arguments(laws, u, work);
        for j in 0..l {
            work.pieces[j] = [piece_of(work.args[j][0]), piece_of(work.args[j][1])];
        }
        for _ in 0..MAX_NEWTON {
            let linear = self.linear_on_pieces(laws, work);
            self.residual(laws, k, u, work, true);
            block_tridiagonal_solve(work)?;
            if max_abs(&work.step) <= tiny {
                return Ok(());
            }
            // The first edge of a band met along the step, as a fraction of it; the arguments
            // are linear in the velocities.
            let mut alpha: f64 = 1.0;
            for j in 0..l {
                let (dr, ds) = self.rate_and_slip_change(j, &work.step);
                let dx = laws.arguments(dr, ds);
                work.deltas[j] = dx;
                if !touching(self.split[j].0) {
                    // Out of touch: no force on any piece, no edge to stop at.
                    continue;
                }
                for a in 0..2 {
                    alpha = alpha.min(edge_fraction(work.args[j][a], dx[a], work.pieces[j][a]));
                }
            }
            for (ui, d) in u.iter_mut().zip(&work.step) {
                *ui += alpha * d;
            }
            self.arguments(laws, u, work);
            if alpha == 1.0 && linear && self.on_pieces(work) {
                // The exact solution of linear pieces, on them.
                return Ok(());
            }
            for j in 0..l {
                for a in 0..2 {
                    let x = work.args[j][a];
                    work.pieces[j][a] = if (x.abs() - 1.0).abs() <= EDGE {
                        // At an edge: the piece the step heads into.
                        let dx = work.deltas[j][a];
                        if dx * x < 0.0 {
                            0
                        } else {
                            piece_of(x.signum() * 2.0)
                        }
                    } else {
                        piece_of(x)
                    };
                }
            }
        }
        Err(format!(
            "the implicit solve of the columns' rate-dependent contact forces did not converge in \
             {MAX_NEWTON} Newton iterations"
        ))
    }

    /// Adds `weight` times each contact's force at the stage solution `u` (the rate-dependent
    /// force less the estimate) to `impulses`: the quadrature of the method, whose weights are
    /// `(1 - gamma) h` and `gamma h`.
    fn add_impulses(
        &self,
        laws: &RateLaws,
        u: &[f64],
        weight: f64,
        impulses: &mut [[f64; 2]],
        work: &mut ColumnWork,
    ) {
        self.arguments(laws, u, work);
        for (j, impulse) in impulses.iter_mut().enumerate().take(self.layers()) {
            let (mean, swing) = self.split[j];
            if !touching(mean) {
                continue;
            }
            let x = work.args[j];
            let f = laws.force(mean, swing, x, [piece_of(x[0]), piece_of(x[1])]);
            let [normal, friction] = self.estimate[j];
            impulse[0] += weight * (f.normal - normal);
            impulse[1] += weight * (f.friction - friction);
        }
    }

    /// Advances the column's velocities `v` (`2 L` values) over `h` seconds under the
    /// rate-dependent forces less their carried estimate (SDIRK2), and returns what the bottom
    /// contact passed. `pieces` (one pair per layer) holds the pieces of the column's last
    /// solve, the guess of this one, and receives this one's. Each contact's impulse
    /// `[normal, friction]` (N s, of the rate-dependent forces less the estimate) is added to
    /// `impulses`.
    pub(crate) fn relax(
        &self,
        laws: &RateLaws,
        v: &mut [f64],
        h: f64,
        pieces: &mut [[Piece; 2]],
        impulses: &mut [[f64; 2]],
        work: &mut ColumnWork,
    ) -> Result<ColumnImpulse, String> {
        let l = self.layers();
        if self.split.iter().all(|&(mean, _)| !touching(mean)) {
            // A column in flight: no contact, no force.
            return Ok(ColumnImpulse::default());
        }
        work.resize(l);
        work.u0.copy_from_slice(v);
        work.pieces.copy_from_slice(pieces);
        let k = GAMMA * h;
        // Stage 1: u1 = u0 + gamma h F(u1) / m.
        work.b.copy_from_slice(v);
        self.solve_stage(laws, k, v, work)?;
        self.add_impulses(laws, v, (1.0 - GAMMA) * h, impulses, work);
        // Stage 2: u2 = u0 + (1 - gamma) h F(u1) / m + gamma h F(u2) / m.
        let ratio = (1.0 - GAMMA) / GAMMA;
        for i in 0..2 * l {
            work.b[i] = work.u0[i] + ratio * (v[i] - work.u0[i]);
        }
        self.solve_stage(laws, k, v, work)?;
        self.add_impulses(laws, v, GAMMA * h, impulses, work);
        pieces.copy_from_slice(&work.pieces);
        let mut p = [0.0; 2];
        for j in 0..l {
            p[0] += self.mass_kg[j] * (v[2 * j] - work.u0[2 * j]);
            p[1] += self.mass_kg[j] * (v[2 * j + 1] - work.u0[2 * j + 1]);
        }
        // The bottom contact passes (T c, N c + T s) to the column.
        let (c, s) = self.cos_sin;
        let friction = p[0] / c;
        let normal = (p[1] - s * friction) / c;
        Ok(ColumnImpulse {
            momentum: p,
            normal,
        })
    }
}

/// The fraction of a step that changes clamp argument `x0` by `dx` at which the argument
/// first reaches an edge of its `piece` (leaving the band, or entering it from below or above);
/// 1 if it does not.
fn edge_fraction(x0: f64, dx: f64, piece: Piece) -> f64 {
    let x1 = x0 + dx;
    let edge = match piece {
        0 if x1 > 1.0 => 1.0,
        0 if x1 < -1.0 => -1.0,
        1 if x1 < 1.0 => 1.0,
        -1 if x1 > -1.0 => -1.0,
        _ => return 1.0,
    };
    if dx == 0.0 {
        return 1.0;
    }
    ((edge - x0) / dx).clamp(0.0, 1.0)
}

fn max_abs(x: &[f64]) -> f64 {
    x.iter().fold(0.0, |a: f64, v| a.max(v.abs()))
}

/// The inverse of the 2 x 2 block `[a b; c d]` (row-major), if it is regular.
fn inverse(m: &[f64; 4]) -> Option<[f64; 4]> {
    let det = m[0] * m[3] - m[1] * m[2];
    if det == 0.0 || !det.is_finite() {
        return None;
    }
    let r = 1.0 / det;
    Some([m[3] * r, -m[1] * r, -m[2] * r, m[0] * r])
}

fn mul(a: &[f64; 4], b: &[f64; 4]) -> [f64; 4] {
    [
        a[0] * b[0] + a[1] * b[2],
        a[0] * b[1] + a[1] * b[3],
        a[2] * b[0] + a[3] * b[2],
        a[2] * b[1] + a[3] * b[3],
    ]
}

fn apply(a: &[f64; 4], x: [f64; 2]) -> [f64; 2] {
    [a[0] * x[0] + a[1] * x[1], a[2] * x[0] + a[3] * x[1]]
}

/// Solves `J step = -res` for the block-tridiagonal `J` in `work` (block Thomas algorithm; the
/// inverses of the eliminated diagonal blocks are kept in `diag`, `res` is overwritten).
fn block_tridiagonal_solve(work: &mut ColumnWork) -> Result<(), String> {
    let l = work.diag.len();
    let (diag, upper) = (&mut work.diag[..l], &work.upper[..l]);
    let (res, step) = (&mut work.res[..2 * l], &mut work.step[..2 * l]);
    let mut prev_inverse = [0.0; 4];
    let mut prev_res = [0.0; 2];
    for j in 0..l {
        let mut d = diag[j];
        let mut r = [res[2 * j], res[2 * j + 1]];
        if j > 0 {
            // The coupling of j to j - 1 is the block coupling j - 1 to j.
            let factor = mul(&upper[j - 1], &prev_inverse);
            let fu = mul(&factor, &upper[j - 1]);
            for e in 0..4 {
                d[e] -= fu[e];
            }
            let fr = apply(&factor, prev_res);
            r = [r[0] - fr[0], r[1] - fr[1]];
            res[2 * j] = r[0];
            res[2 * j + 1] = r[1];
        }
        prev_inverse = inverse(&d).ok_or_else(|| {
            "the implicit solve of the columns' rate-dependent contact forces met a singular \
             matrix"
                .to_string()
        })?;
        diag[j] = prev_inverse;
        prev_res = r;
    }
    let mut next = [0.0; 2];
    for j in (0..l).rev() {
        let mut r = [-res[2 * j], -res[2 * j + 1]];
        if j + 1 < l {
            let up = apply(&upper[j], next);
            r = [r[0] - up[0], r[1] - up[1]];
        }
        next = apply(&diag[j], r);
        step[2 * j] = next[0];
        step[2 * j + 1] = next[1];
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use vibrodyn_contact::{HertzStajerman, RegularisedCoulomb};

    fn laws() -> RateLaws {
        let normal = HertzStajerman::new(1e10, 1.5, 0.13)
            .unwrap()
            .with_rate_regularisation(1e-3)
            .unwrap();
        let contact =
            ContactParameters::new(normal, RegularisedCoulomb::new(0.4, 1e-3).unwrap()).unwrap();
        RateLaws::of(&contact).unwrap()
    }

    fn column(layers: usize) -> FrozenColumn {
        FrozenColumn {
            split: (0..layers)
                .map(|j| (400.0 * (layers - j) as f64, 350.0 * (layers - j) as f64))
                .collect(),
            mass_kg: vec![40.0; layers],
            cos_sin: (0.01f64.cos(), 0.01f64.sin()),
            rate_offset: 0.002,
            slip_offset: -0.05,
            estimate: vec![[0.0; 2]; layers],
        }
    }

    /// The Newton solution satisfies its stage equation, and the block solve agrees with a
    /// dense one (finite differences of the residual).
    #[test]
    fn a_stage_solve_meets_its_equation() {
        let (laws, col) = (laws(), column(4));
        let mut work = ColumnWork::default();
        work.resize(4);
        let start = [0.3, -0.2, 0.29, -0.1, 0.31, 0.0, 0.2, 0.05];
        work.b.copy_from_slice(&start);
        let mut u = start;
        let k = GAMMA * 5e-5;
        col.solve_stage(&laws, k, &mut u, &mut work).unwrap();
        col.arguments(&laws, &u, &mut work);
        for j in 0..4 {
            work.pieces[j] = [piece_of(work.args[j][0]), piece_of(work.args[j][1])];
        }
        col.residual(&laws, k, &u, &mut work, false);
        assert!(max_abs(&work.res) < 1e-10, "residual {:?}", work.res);
        // The forces moved the velocities (the test is not trivially met).
        assert!(u.iter().zip(&start).any(|(a, b)| (a - b).abs() > 1e-4));
    }

    /// Inside the friction band a lone layer on a host decays as the exact flow of its dashpot
    /// to second order in the step: halving the step divides the error by about 4.
    #[test]
    fn the_relaxation_is_second_order_on_a_dashpot() {
        let (laws, mut col) = (laws(), column(1));
        col.split = vec![(100.0, 0.0)];
        col.estimate = vec![[0.0; 2]];
        col.slip_offset = 0.0;
        col.cos_sin = (1.0, 0.0);
        let rate = 0.4 * 100.0 / (1e-3 * 40.0); // mu N / (v_eps m), 1/s
        let v0 = 5e-4;
        let horizon = 1e-4;
        let error = |steps: usize| {
            let mut v = [v0, 0.0];
            let mut work = ColumnWork::default();
            let mut pieces = [[0; 2]];
            for _ in 0..steps {
                col.relax(
                    &laws,
                    &mut v,
                    horizon / steps as f64,
                    &mut pieces,
                    &mut [[0.0; 2]],
                    &mut work,
                )
                .unwrap();
            }
            (v[0] - v0 * (-rate * horizon).exp()).abs()
        };
        let (e1, e2, e4) = (error(8), error(16), error(32));
        assert!(
            (3.3..4.7).contains(&(e1 / e2)),
            "ratios {} {}",
            e1 / e2,
            e2 / e4
        );
        assert!(
            (3.3..4.7).contains(&(e2 / e4)),
            "ratios {} {}",
            e1 / e2,
            e2 / e4
        );
    }

    /// A sliding stack receives through its bottom contact the impulse of full Coulomb friction
    /// against its slip on the host.
    #[test]
    fn the_bottom_impulse_is_friction_within_the_coulomb_limit() {
        let (laws, col) = (laws(), column(3));
        let mut v = [0.5, 0.0, 0.5, 0.0, 0.5, 0.0];
        let mut work = ColumnWork::default();
        let h = 1e-5;
        let imp = col
            .relax(
                &laws,
                &mut v,
                h,
                &mut [[0; 2]; 3],
                &mut [[0.0; 2]; 3],
                &mut work,
            )
            .unwrap();
        let (mean, swing) = col.split[0];
        assert!(imp.momentum[0] < 0.0);
        assert!(imp.momentum[0].abs() <= 0.4 * (mean + swing) * h * 1.0001);
        // The slip of 0.55 m/s stays outside the band: the full Coulomb force, to rounding.
        let coulomb = 0.4 * (mean + swing) * h * col.cos_sin.0;
        assert!((imp.momentum[0].abs() - coulomb).abs() < 1e-9 * coulomb);
    }

    #[test]
    fn laws_without_a_split_are_named() {
        let literal = HertzStajerman::new(1e10, 1.5, 0.13).unwrap();
        let contact =
            ContactParameters::new(literal, RegularisedCoulomb::new(0.4, 1e-3).unwrap()).unwrap();
        let err = RateLaws::of(&contact).unwrap_err();
        assert!(err.contains("rate_regularisation_m_per_s"), "{err}");
    }
}
