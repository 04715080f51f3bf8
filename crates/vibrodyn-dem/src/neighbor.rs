//! Neighbour search: a linked-cell grid (counting sort) builds a Verlet pair list with a skin,
//! in a deterministic order (ascending `(i, j)`, `i < j`); and the scan of a state that decides
//! when to rebuild it.

use rayon::prelude::*;

use crate::error::DemError;

/// Particles per parallel work item of the list build.
const BUILD_CHUNK: usize = 256;
/// Particles per parallel work item of the state scan.
const SCAN_CHUNK: usize = 4096;

/// Minimum-image `dx` for an optional period along x: `dx − p round(dx/p)`, skipping the
/// (library-call) rounding when `|dx| < p/2`, where it is the identity, bit for bit.
#[inline]
pub(crate) fn min_image(dx: f64, period_m: Option<f64>) -> f64 {
    match period_m {
        Some(p) if dx.abs() >= 0.5 * p => dx - p * (dx / p).round(),
        _ => dx,
    }
}

/// `x.rem_euclid(p)` without the library call when `x` is within one period of `[0, p)`: there
/// `x % p` is `x`, `x − p` (exact) or `x` followed by `+ p`, which is what `rem_euclid` computes,
/// so the result is the same bits.
#[inline]
pub(crate) fn wrap(x: f64, p: f64) -> f64 {
    if (0.0..p).contains(&x) {
        x
    } else if x >= p && x < 2.0 * p {
        x - p
    } else if x < 0.0 && x > -p {
        x + p
    } else {
        x.rem_euclid(p)
    }
}

/// What a scan of the state found: the first particle with a non-finite position and
/// velocity (`usize::MAX`: none), whether the list must be rebuilt, and the rows scanned.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Scan {
    bad_q: usize,
    bad_v: usize,
    moved: bool,
    rows: usize,
}

impl Default for Scan {
    fn default() -> Self {
        Self {
            bad_q: usize::MAX,
            bad_v: usize::MAX,
            moved: false,
            rows: 0,
        }
    }
}

impl Scan {
    /// Both scans together.
    pub(crate) fn merge(a: Self, b: Self) -> Self {
        Self {
            bad_q: a.bad_q.min(b.bad_q),
            bad_v: a.bad_v.min(b.bad_v),
            moved: a.moved | b.moved,
            rows: a.rows + b.rows,
        }
    }

    /// The first non-finite position, then velocity, as an error; else whether to rebuild a
    /// list built for `list_rows` particles.
    pub(crate) fn verdict(self, list_rows: usize) -> Result<bool, DemError> {
        if self.bad_q != usize::MAX {
            return Err(DemError::NonFinite {
                index: self.bad_q,
                what: "position",
            });
        }
        if self.bad_v != usize::MAX {
            return Err(DemError::NonFinite {
                index: self.bad_v,
                what: "velocity",
            });
        }
        Ok(self.moved || self.rows != list_rows)
    }
}

/// Verlet pair list: every pair closer than `r_i + r_j + skin` at build time. It is rebuilt when
/// some particle has moved more than half the skin since (skin 0: every evaluation), so it
/// always contains every touching pair.
#[derive(Debug, Clone)]
pub struct NeighborList {
    skin_m: f64,
    period_m: Option<f64>,
    /// Pairs `(i, j)`, `i < j`, sorted ascending.
    pub(crate) pairs: Vec<[u32; 2]>,
    build_xy: Vec<[f64; 2]>,
    valid: bool,
    builds: u64,
}

impl NeighborList {
    /// Empty list with the given skin \[m\] and optional x period \[m\].
    pub fn new(skin_m: f64, period_m: Option<f64>) -> Self {
        Self {
            skin_m,
            period_m,
            pairs: Vec::new(),
            build_xy: Vec::new(),
            valid: false,
            builds: 0,
        }
    }

    /// Number of particles of the last build.
    pub(crate) fn rows(&self) -> usize {
        self.build_xy.len()
    }

    /// Number of builds so far.
    pub fn builds(&self) -> u64 {
        self.builds
    }

    /// Number of pairs in the list.
    pub fn len(&self) -> usize {
        self.pairs.len()
    }

    /// True when the list holds no pair.
    pub fn is_empty(&self) -> bool {
        self.pairs.is_empty()
    }

    /// Forget the list (the next check rebuilds).
    pub fn invalidate(&mut self) {
        self.valid = false;
    }

    /// Whether the list must be rebuilt for positions `q` (packed x, y, θ).
    pub fn needs_rebuild(&self, q: &[f64]) -> bool {
        if !self.valid || self.skin_m == 0.0 || self.build_xy.len() * 3 != q.len() {
            return true;
        }
        let lim2 = 0.25 * self.skin_m * self.skin_m;
        self.build_xy.iter().zip(q.chunks_exact(3)).any(|(b, p)| {
            let dx = min_image(p[0] - b[0], self.period_m);
            let dy = p[1] - b[1];
            dx * dx + dy * dy > lim2
        })
    }

    /// One pass over the state: the first particle whose position, then whose velocity, is not
    /// finite (as an error), else whether the list must be rebuilt (as [`Self::needs_rebuild`]).
    pub(crate) fn scan(&self, q: &[f64], v: &[f64]) -> Result<bool, DemError> {
        let chunks = q.len().div_ceil(3 * SCAN_CHUNK);
        (0..chunks)
            .into_par_iter()
            .with_min_len(1)
            .map(|c| {
                let (k0, k1) = (c * SCAN_CHUNK, ((c + 1) * SCAN_CHUNK).min(q.len() / 3));
                self.scan_rows(k0, &q[3 * k0..3 * k1], &v[3 * k0..3 * k1])
            })
            .reduce(Scan::default, Scan::merge)
            .verdict(self.rows())
    }

    /// [`Self::scan`] of the particles from `k0` on, whose packed rows are `q`, `v` (the whole
    /// state has as many particles as the last build, else the list is stale anyway).
    #[inline]
    pub(crate) fn scan_rows(&self, k0: usize, q: &[f64], v: &[f64]) -> Scan {
        let n_rows = q.len() / 3;
        // Branch-free first: any value with all exponent bits set (inf, NaN).
        let bad = |s: &[f64]| s.iter().fold(false, |acc, x| acc | !x.is_finite());
        let first_bad = |s: &[f64]| {
            s.iter()
                .position(|x| !x.is_finite())
                .map_or(usize::MAX, |i| k0 + i / 3)
        };
        let stale = !self.valid || self.skin_m == 0.0 || self.build_xy.len() < k0 + n_rows;
        let lim2 = 0.25 * self.skin_m * self.skin_m;
        let period = self.period_m;
        let moved = stale
            || q.chunks_exact(3)
                .zip(&self.build_xy[k0..k0 + n_rows])
                .fold(false, |acc, (p, b)| {
                    let dx = min_image(p[0] - b[0], period);
                    let dy = p[1] - b[1];
                    acc | (dx * dx + dy * dy > lim2)
                });
        Scan {
            bad_q: if bad(q) { first_bad(q) } else { usize::MAX },
            bad_v: if bad(v) { first_bad(v) } else { usize::MAX },
            moved,
            rows: n_rows,
        }
    }

    /// Rebuild from positions `q` (packed, finite) and radii.
    pub fn build(&mut self, q: &[f64], radius_m: &[f64]) {
        let n = radius_m.len();
        let r_max = radius_m.iter().fold(0.0f64, |a, &b| a.max(b));
        let cell = 2.0 * r_max + self.skin_m;
        let xs = |i: usize| match self.period_m {
            Some(p) => wrap(q[3 * i], p),
            None => q[3 * i],
        };
        let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
        for i in 0..n {
            let x = xs(i);
            x0 = x0.min(x);
            x1 = x1.max(x);
            y0 = y0.min(q[3 * i + 1]);
            y1 = y1.max(q[3 * i + 1]);
        }
        let (ncx, cell_w) = match self.period_m {
            Some(p) => {
                x0 = 0.0;
                let nc = ((p / cell).floor() as usize).max(1);
                (nc, p / nc as f64)
            }
            None => (((x1 - x0) / cell).floor() as usize + 1, cell),
        };
        let mut ncy = ((y1 - y0) / cell).floor() as usize + 1;
        let mut cell_h = cell;
        // A particle flung far away must not blow up the grid: cap the cell count.
        let max_cells = 4 * n + 64;
        if ncx.saturating_mul(ncy) > max_cells {
            ncy = (max_cells / ncx).max(1);
            cell_h = ((y1 - y0) / ncy as f64).max(cell) * (1.0 + 1e-12);
        }
        let ncx_f = ncx;
        let cell_of = |i: usize| -> (usize, usize) {
            let cx = (((xs(i) - x0) / cell_w).floor() as usize).min(ncx_f - 1);
            let cy = (((q[3 * i + 1] - y0) / cell_h).floor() as usize).min(ncy - 1);
            (cx, cy)
        };
        // Counting sort into cells; particles of a cell stay in ascending index order.
        let ncell = ncx * ncy;
        let mut start = vec![0u32; ncell + 1];
        let mut cell_idx = Vec::with_capacity(n);
        for i in 0..n {
            let (cx, cy) = cell_of(i);
            let c = cy * ncx + cx;
            cell_idx.push((cx, cy));
            start[c + 1] += 1;
        }
        for c in 0..ncell {
            start[c + 1] += start[c];
        }
        let mut fill = start.clone();
        let mut sorted = vec![0u32; n];
        for (i, &(cx, cy)) in cell_idx.iter().enumerate() {
            let c = cy * ncx + cx;
            sorted[fill[c] as usize] = i as u32;
            fill[c] += 1;
        }
        // Neighbour x columns, deduplicated when the periodic grid is narrower than 3 cells.
        let period = self.period_m;
        let skin = self.skin_m;
        let columns = |cx: usize| -> ([usize; 3], usize) {
            match period {
                Some(_) if ncx >= 3 => ([(cx + ncx - 1) % ncx, cx, (cx + 1) % ncx], 3),
                Some(_) => ([0, 1, 0], ncx),
                None => {
                    let lo = cx.saturating_sub(1);
                    let hi = (cx + 1).min(ncx - 1);
                    let mut c = [0; 3];
                    let mut k = 0;
                    for x in lo..=hi {
                        c[k] = x;
                        k += 1;
                    }
                    (c, k)
                }
            }
        };
        let nchunks = n.div_ceil(BUILD_CHUNK);
        let chunks: Vec<Vec<[u32; 2]>> = (0..nchunks)
            .into_par_iter()
            .map(|ch| {
                let mut out = Vec::new();
                let mut js: Vec<u32> = Vec::new();
                for i in ch * BUILD_CHUNK..((ch + 1) * BUILD_CHUNK).min(n) {
                    js.clear();
                    let (cx, cy) = cell_idx[i];
                    let (cols, ncol) = columns(cx);
                    let (xi, yi, ri) = (q[3 * i], q[3 * i + 1], radius_m[i]);
                    for cyy in cy.saturating_sub(1)..=(cy + 1).min(ncy - 1) {
                        for &cxx in &cols[..ncol] {
                            let c = cyy * ncx + cxx;
                            for &j in &sorted[start[c] as usize..start[c + 1] as usize] {
                                let ju = j as usize;
                                if ju <= i {
                                    continue;
                                }
                                let dx = min_image(xi - q[3 * ju], period);
                                let dy = yi - q[3 * ju + 1];
                                let cut = ri + radius_m[ju] + skin;
                                if dx * dx + dy * dy < cut * cut {
                                    js.push(j);
                                }
                            }
                        }
                    }
                    js.sort_unstable();
                    out.extend(js.iter().map(|&j| [i as u32, j]));
                }
                out
            })
            .collect();
        self.pairs.clear();
        for c in chunks {
            self.pairs.extend_from_slice(&c);
        }
        self.build_xy.clear();
        self.build_xy
            .extend(q.chunks_exact(3).map(|p| [p[0], p[1]]));
        self.valid = true;
        self.builds += 1;
    }
}
