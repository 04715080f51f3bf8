//! Checkpoints: the full bed state in a line-oriented text file whose numbers round-trip
//! bit-exactly (Rust's shortest round-trip `{:e}` formatting and correctly rounded parsing).
//!
//! ```text
//! vibrodyn-dem checkpoint 2
//! time_origin_s <t0>
//! steps <count>
//! time_step_s <dt>
//! particles <n>
//! <radius_m> <mass_kg> <inertia_kg_m2> <x_m> <y_m> <theta_rad> <vx_m_s> <vy_m_s> <omega_rad_s>   (n lines)
//! polygons <0|n>
//! <vertex count> <x0_m> <y0_m> <x1_m> <y1_m> ...      (n lines if n: body-frame vertices)
//! accelerations <0|1>
//! <ax> <ay> <alpha>                                   (n lines if 1)
//! pair_history <m>
//! <i> <j> <h0> <h1>                                   (m lines, i < j ascending)
//! wall_history <k>
//! <particle> <wall> <h0> <h1>                         (k lines)
//! ```
//!
//! Version 1 files (no `polygons` line, round particles) are read too.

use std::fmt::Write as _;
use std::path::Path;

use crate::error::DemError;
use crate::law::History;
use crate::particles::Particles;
use crate::polygon::Polygon;

const MAGIC: &str = "vibrodyn-dem checkpoint 2";
/// The format before polygons (no `polygons` line).
const MAGIC_V1: &str = "vibrodyn-dem checkpoint 1";

/// A saved bed state (see the module documentation for the file format).
#[derive(Debug, Clone, PartialEq)]
pub struct Checkpoint {
    /// Clock origin of the built-in integrator \[s\].
    pub time_origin_s: f64,
    /// Steps taken since the origin.
    pub steps: u64,
    /// Time step the history was advanced with \[s\].
    pub time_step_s: f64,
    /// Particle properties.
    pub particles: Particles,
    /// Packed positions.
    pub q: Vec<f64>,
    /// Packed velocities.
    pub v: Vec<f64>,
    /// Packed accelerations of the last step, if valid.
    pub a: Option<Vec<f64>>,
    /// Non-zero committed pair histories `((i, j), h)`, ascending.
    pub pair_history: Vec<([u32; 2], History)>,
    /// Non-zero committed wall histories `((particle, wall), h)`.
    pub wall_history: Vec<([u32; 2], History)>,
}

impl Checkpoint {
    /// The file text.
    pub fn to_text(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(s, "{MAGIC}");
        let _ = writeln!(s, "time_origin_s {:e}", self.time_origin_s);
        let _ = writeln!(s, "steps {}", self.steps);
        let _ = writeln!(s, "time_step_s {:e}", self.time_step_s);
        let n = self.particles.len();
        let _ = writeln!(s, "particles {n}");
        let p = &self.particles;
        for k in 0..n {
            let _ = writeln!(
                s,
                "{:e} {:e} {:e} {:e} {:e} {:e} {:e} {:e} {:e}",
                p.radius_m[k],
                p.mass_kg[k],
                p.inertia_kg_m2[k],
                self.q[3 * k],
                self.q[3 * k + 1],
                self.q[3 * k + 2],
                self.v[3 * k],
                self.v[3 * k + 1],
                self.v[3 * k + 2]
            );
        }
        match &p.polygons {
            Some(polys) => {
                let _ = writeln!(s, "polygons {n}");
                for poly in polys {
                    let _ = write!(s, "{}", poly.vertices_m().len());
                    for v in poly.vertices_m() {
                        let _ = write!(s, " {:e} {:e}", v[0], v[1]);
                    }
                    let _ = writeln!(s);
                }
            }
            None => {
                let _ = writeln!(s, "polygons 0");
            }
        }
        match &self.a {
            Some(a) => {
                let _ = writeln!(s, "accelerations 1");
                for c in a.chunks_exact(3) {
                    let _ = writeln!(s, "{:e} {:e} {:e}", c[0], c[1], c[2]);
                }
            }
            None => {
                let _ = writeln!(s, "accelerations 0");
            }
        }
        for (name, list) in [
            ("pair_history", &self.pair_history),
            ("wall_history", &self.wall_history),
        ] {
            let _ = writeln!(s, "{name} {}", list.len());
            for (ij, h) in list {
                let _ = writeln!(s, "{} {} {:e} {:e}", ij[0], ij[1], h[0], h[1]);
            }
        }
        s
    }

    /// Write to `path`.
    pub fn save(&self, path: &Path) -> Result<(), DemError> {
        std::fs::write(path, self.to_text()).map_err(|source| DemError::Io {
            path: path.display().to_string(),
            source,
        })
    }

    /// Read from `path`.
    pub fn load(path: &Path) -> Result<Self, DemError> {
        let name = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|source| DemError::Io {
            path: name.clone(),
            source,
        })?;
        Self::from_text(&text, &name)
    }

    /// Parse the file text (`name` is used in error messages).
    pub fn from_text(text: &str, name: &str) -> Result<Self, DemError> {
        let mut r = Reader {
            lines: text.lines().enumerate(),
            name,
            line: 0,
        };
        let magic = r.next_line()?.trim();
        if magic != MAGIC && magic != MAGIC_V1 {
            return Err(r.err(format!("expected `{MAGIC}` (or `{MAGIC_V1}`)")));
        }
        let time_origin_s = r.keyed("time_origin_s")?;
        let steps = r.keyed_count("steps")? as u64;
        let time_step_s = r.keyed("time_step_s")?;
        let n = r.keyed_count("particles")?;
        let (mut rad, mut mass, mut inertia) = (vec![], vec![], vec![]);
        let (mut q, mut v) = (Vec::with_capacity(3 * n), Vec::with_capacity(3 * n));
        for _ in 0..n {
            let f = r.floats(9)?;
            rad.push(f[0]);
            mass.push(f[1]);
            inertia.push(f[2]);
            q.extend_from_slice(&f[3..6]);
            v.extend_from_slice(&f[6..9]);
        }
        let mut particles = Particles::from_parts(rad, mass, inertia)?;
        if magic == MAGIC {
            let k = r.keyed_count("polygons")?;
            if k != 0 && k != n {
                return Err(r.err(format!("`polygons` must be 0 or {n}, got {k}")));
            }
            if k == n {
                let mut polys = Vec::with_capacity(n);
                for _ in 0..n {
                    let line = r.next_line()?;
                    let t: Vec<&str> = line.split_whitespace().collect();
                    let nv: usize = t
                        .first()
                        .and_then(|x| x.parse().ok())
                        .ok_or_else(|| r.err("expected a vertex count".into()))?;
                    if t.len() != 1 + 2 * nv {
                        return Err(r.err(format!(
                            "{nv} vertices need {} numbers, got {}",
                            2 * nv,
                            t.len() - 1
                        )));
                    }
                    let mut verts = Vec::with_capacity(nv);
                    for c in t[1..].chunks_exact(2) {
                        verts.push([r.float(c[0])?, r.float(c[1])?]);
                    }
                    polys.push(
                        Polygon::from_body_vertices(verts).map_err(|e| r.err(e.to_string()))?,
                    );
                }
                particles.polygons = Some(polys);
            }
        }
        let has_a = r.keyed_count("accelerations")?;
        let a = match has_a {
            0 => None,
            1 => {
                let mut a = Vec::with_capacity(3 * n);
                for _ in 0..n {
                    a.extend(r.floats(3)?);
                }
                Some(a)
            }
            _ => return Err(r.err("accelerations flag must be 0 or 1".into())),
        };
        let mut lists = Vec::new();
        for key in ["pair_history", "wall_history"] {
            let m = r.keyed_count(key)?;
            let mut list = Vec::with_capacity(m);
            for _ in 0..m {
                let line = r.next_line()?;
                let t: Vec<&str> = line.split_whitespace().collect();
                if t.len() != 4 {
                    return Err(r.err(format!("expected 4 fields, got {}", t.len())));
                }
                let i: u32 = t[0]
                    .parse()
                    .map_err(|_| r.err(format!("bad index `{}`", t[0])))?;
                let j: u32 = t[1]
                    .parse()
                    .map_err(|_| r.err(format!("bad index `{}`", t[1])))?;
                let h0 = r.float(t[2])?;
                let h1 = r.float(t[3])?;
                list.push(([i, j], [h0, h1]));
            }
            lists.push(list);
        }
        let wall_history = lists.pop().unwrap_or_default();
        let pair_history = lists.pop().unwrap_or_default();
        Ok(Self {
            time_origin_s,
            steps,
            time_step_s,
            particles,
            q,
            v,
            a,
            pair_history,
            wall_history,
        })
    }
}

struct Reader<'a, I: Iterator<Item = (usize, &'a str)>> {
    lines: I,
    name: &'a str,
    line: usize,
}

impl<'a, I: Iterator<Item = (usize, &'a str)>> Reader<'a, I> {
    fn err(&self, message: String) -> DemError {
        DemError::Parse {
            path: self.name.to_string(),
            line: self.line,
            message,
        }
    }

    fn next_line(&mut self) -> Result<&'a str, DemError> {
        match self.lines.next() {
            Some((k, l)) => {
                self.line = k + 1;
                Ok(l)
            }
            None => Err(self.err("unexpected end of file".into())),
        }
    }

    fn float(&self, t: &str) -> Result<f64, DemError> {
        match t.parse::<f64>() {
            Ok(x) if x.is_finite() => Ok(x),
            _ => Err(self.err(format!("not a finite number: `{t}`"))),
        }
    }

    fn floats(&mut self, count: usize) -> Result<Vec<f64>, DemError> {
        let line = self.next_line()?;
        let t: Vec<&str> = line.split_whitespace().collect();
        if t.len() != count {
            return Err(self.err(format!("expected {count} numbers, got {}", t.len())));
        }
        t.iter().map(|x| self.float(x)).collect()
    }

    fn keyed_raw(&mut self, key: &str) -> Result<&'a str, DemError> {
        let line = self.next_line()?;
        match line.split_once(' ') {
            Some((k, rest)) if k == key => Ok(rest.trim()),
            _ => Err(self.err(format!("expected `{key} <value>`"))),
        }
    }

    fn keyed(&mut self, key: &str) -> Result<f64, DemError> {
        let raw = self.keyed_raw(key)?;
        self.float(raw)
    }

    fn keyed_count(&mut self, key: &str) -> Result<usize, DemError> {
        let raw = self.keyed_raw(key)?;
        raw.parse()
            .map_err(|_| self.err(format!("`{key}` needs a non-negative integer, got `{raw}`")))
    }
}
