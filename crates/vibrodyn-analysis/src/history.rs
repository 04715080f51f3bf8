//! The time history of a run, written as CSV rows while the run goes (nothing is held in memory,
//! an interrupted run keeps every row written): time; every coordinate and velocity (machine,
//! then feeds); every force element's own quantities (spring and damper forces, motor torque and
//! slip, ...); the foundation force; each feed's centre of mass and load on its host; the power
//! of the motors and the mechanical energy. Units are in the header (`frame.x_m`,
//! `frame.x_m_s`, `coil_left.spring_force_N`).

use crate::copy::MeasuringCopy;
use std::io::Write;
use vibrodyn_build::CompiledMachine;
use vibrodyn_integrate::SecondOrderSystem;
use vibrodyn_mbs::CoordinateKind;

/// Writes a run's samples (see the module notes).
pub struct HistoryWriter<'m, W: Write> {
    copy: MeasuringCopy<'m>,
    every: usize,
    step: usize,
    rows: usize,
    out: W,
    failure: Option<String>,
}

impl<W: Write> std::fmt::Debug for HistoryWriter<'_, W> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("HistoryWriter")
            .field("every", &self.every)
            .field("rows", &self.rows)
            .finish()
    }
}

/// The unit suffixes of a coordinate and its velocity.
fn units(kind: Option<CoordinateKind>) -> (&'static str, &'static str) {
    match kind {
        Some(CoordinateKind::Rotation) => ("rad", "rad_s"),
        _ => ("m", "m_s"),
    }
}

impl<'m, W: Write> HistoryWriter<'m, W> {
    /// A writer of every `every`-th accepted step of a run of `machine` into `out` (the header
    /// is written at once).
    pub fn new(machine: &'m CompiledMachine, every: usize, mut out: W) -> std::io::Result<Self> {
        let mut copy = MeasuringCopy::new(machine.system());
        let header = Self::header(copy.machine());
        writeln!(out, "{}", header.join(","))?;
        Ok(Self {
            copy,
            every: every.max(1),
            step: 0,
            rows: 0,
            out,
            failure: None,
        })
    }

    fn header(m: &mut vibrodyn_mbs::FedMachine<'_>) -> Vec<String> {
        let n = m.dof();
        let mut h = vec!["t_s".to_string()];
        let names: Vec<(String, (&str, &str))> = (0..n)
            .map(|i| {
                (
                    m.coordinate_name(i).unwrap_or_else(|| format!("q{i}")),
                    units(m.coordinate_kind(i)),
                )
            })
            .collect();
        h.extend(names.iter().map(|(c, (u, _))| format!("{c}_{u}")));
        h.extend(names.iter().map(|(c, (_, u))| format!("{c}_{u}")));
        let (q, v) = (vec![0.0; n], vec![0.0; n]);
        for (element, quantity, _) in m.element_outputs(0.0, &q, &v) {
            h.push(format!("{element}.{quantity}"));
        }
        h.extend(["foundation_force_x_N", "foundation_force_y_N"].map(String::from));
        let feeds: Vec<String> = m.feeds().map(|(f, _)| f.name().to_string()).collect();
        for name in feeds {
            for q in ["com_x_m", "com_y_m", "load_x_N", "load_y_N"] {
                h.push(format!("{name}.{q}"));
            }
        }
        h.extend(["power_motors_W", "energy_J"].map(String::from));
        h
    }

    /// Observes the accepted state `(t, q, v)`: every `every`-th is written. A write error or a
    /// value that is not finite stops the writing (see [`Self::finish`]).
    pub fn observe(&mut self, t: f64, q: &[f64], v: &[f64]) {
        let sample = self.step.is_multiple_of(self.every);
        self.step += 1;
        if sample && self.failure.is_none() {
            let m = self.copy.machine();
            let mut row = vec![t];
            row.extend_from_slice(q);
            row.extend_from_slice(v);
            row.extend(m.element_outputs(t, q, v).into_iter().map(|(_, _, x)| x));
            row.extend(m.ground_force(t, q, v));
            for s in m.feed_loads(t, q, v) {
                let c = s.centre_of_mass_m.unwrap_or([f64::NAN; 2]);
                row.extend([c[0], c[1], s.load.force_n[0], s.load.force_n[1]]);
            }
            let p = m.power(t, q, v);
            row.extend([p.motors_w, p.energy_j]);
            if let Some(bad) = row.iter().position(|x| !x.is_finite()) {
                // A feed without positions has no centre of mass: that column stays empty.
                let allowed = row[bad].is_nan() && q.iter().chain(v).all(|x| x.is_finite());
                if !allowed {
                    self.failure = Some(format!("a value at t = {t} s is not finite"));
                }
            }
            if self.failure.is_none() {
                let text: Vec<String> = row
                    .iter()
                    .map(|x| {
                        if x.is_nan() {
                            String::new()
                        } else {
                            x.to_string()
                        }
                    })
                    .collect();
                if let Err(e) = writeln!(self.out, "{}", text.join(",")) {
                    self.failure = Some(e.to_string());
                }
                self.rows += 1;
            }
        }
        self.copy.commit(t, q, v);
    }

    /// Takes the run's feed history over before the run commits the step ending at `t` (see
    /// [`crate::MeasuringCopy::follow`]); the next [`Self::observe`] then measures without
    /// committing a history of its own.
    pub fn follow(&mut self, t: f64, leader: &vibrodyn_mbs::FedMachine<'_>) {
        self.copy.follow(t, leader);
    }

    /// Rows written so far.
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// Flushes the rows; `Err` if a row could not be written (or was not finite).
    pub fn finish(mut self) -> Result<(W, usize), String> {
        if let Some(f) = self.failure.take() {
            return Err(f);
        }
        self.out.flush().map_err(|e| e.to_string())?;
        Ok((self.out, self.rows))
    }
}

impl<W: Write> crate::StepWatcher for HistoryWriter<'_, W> {
    fn follow(&mut self, t: f64, leader: &vibrodyn_mbs::FedMachine<'_>) {
        HistoryWriter::follow(self, t, leader);
    }

    fn observe(&mut self, t: f64, q: &[f64], v: &[f64]) {
        HistoryWriter::observe(self, t, q, v);
    }
}
