//! Self-synchronisation of two counter-rotating unbalanced rotors on a soft-mounted body.
//!
//! ```text
//! cargo run --release -p vibrodyn-mbs --example self_synchronisation -- out.csv
//! ```
//!
//! A 200 kg body (30 kg m^2) on springs (7 rad/s in x and y, 5 % damping) carries two rotors of
//! 10 kg with 0.1 m eccentricity at (+-0.5 m, 0), each driven by its own induction motor (Kloss's
//! characteristic, 1000 rpm synchronous, breakdown at 15.9 Hz and 300 N m); rotor 1 turns
//! counter-clockwise, rotor 2 clockwise. They start at speed with the phase sum (the sum of the two
//! unbalance angles in the body frame) at 1.5 rad; it settles at pi, where the resultant force is
//! vertical (see `tests/synchronisation.rs` for the derivation and the checks).
//!
//! Writes a CSV with one row per millisecond:
//! `time_s,phase_sum_rad,rotor_1_speed_rad_s,rotor_2_speed_rad_s,body_x_m,body_y_m`, where the
//! phase sum is the (unwrapped) sum of the unbalance angles relative to the body and each rotor's
//! speed is positive in its own sense of rotation.

use std::f64::consts::PI;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::ops::ControlFlow;
use std::process::ExitCode;
use vibrodyn_integrate::{integrate, Scheme, State};
use vibrodyn_mbs::{Dynamics, MachineSystem, Model};

#[path = "../tests/common/sync_machine.rs"]
mod sync_machine;
use sync_machine::*;

const T_END: f64 = 25.0;
const STEP_S: f64 = 1e-4;
const OUTPUT_EVERY: usize = 10;

fn machine() -> Result<Model, String> {
    sync_machine::machine(Mount::Springs { w_0: W_0 }, T_UT)
        .map_err(|e| format!("invalid model: {e}"))
}

fn index(model: &Model, name: &str) -> Result<usize, String> {
    model
        .coordinate_index(name)
        .ok_or_else(|| format!("the model has no coordinate `{name}`"))
}

fn run(path: &str) -> Result<(), String> {
    let model = machine()?;
    let [ix, iy, ith, i1, i2] = [
        "body.x",
        "body.y",
        "body.theta",
        "rotor_1.phi",
        "rotor_2.phi",
    ]
    .map(|c| index(&model, c));
    let (ix, iy, ith, i1, i2) = (ix?, iy?, ith?, i1?, i2?);
    // Both rotors at the speed the motor holds against the bearing drag.
    let w0 = operating_speed(T_UT);
    let n = model.dof();
    let mut q = vec![0.0; n];
    let mut v = vec![0.0; n];
    q[i2] = -SIGMA_0;
    v[i1] = w0;
    v[i2] = w0;
    // Zero total momentum and angular momentum (as in steady operation): M_bb v_b = -M_br v_r.
    let body = [ix, iy, ith];
    let mm = Dynamics::new(&model).mass_matrix(&model, 0.0, &q, &v);
    let mbb = nalgebra::DMatrix::from_fn(3, 3, |r, c| mm[(body[r], body[c])]);
    let rhs = nalgebra::DVector::from_fn(3, |r, _| {
        -(mm[(body[r], i1)] * v[i1] + mm[(body[r], i2)] * v[i2])
    });
    let vb = mbb.lu().solve(&rhs).ok_or("singular body mass matrix")?;
    for (k, &i) in body.iter().enumerate() {
        v[i] = vb[k];
    }

    let file = File::create(path).map_err(|e| format!("cannot create {path}: {e}"))?;
    let mut out = BufWriter::new(file);
    let write_err = |e: std::io::Error| format!("cannot write {path}: {e}");
    writeln!(
        out,
        "time_s,phase_sum_rad,rotor_1_speed_rad_s,rotor_2_speed_rad_s,body_x_m,body_y_m"
    )
    .map_err(write_err)?;
    let scheme: Scheme = format!("rk4:step_s={STEP_S}")
        .parse()
        .map_err(|e| format!("bad scheme: {e}"))?;
    let mut system = MachineSystem::new(&model);
    let mut state = State::new(q, v);
    let mut io_error = None;
    let mut count = 0usize;
    let mut last_sigma = f64::NAN;
    integrate(
        &mut system,
        &scheme,
        0.0,
        T_END,
        &mut state,
        &mut |t: f64, q: &[f64], v: &[f64]| {
            last_sigma = q[i1] - q[i2];
            // (a countdown rather than `%`: clippy wants `is_multiple_of`, newer than the MSRV)
            let emit = count == 0;
            count = if count + 1 == OUTPUT_EVERY {
                0
            } else {
                count + 1
            };
            if emit {
                if let Err(e) = writeln!(
                    out,
                    "{t:.4},{last_sigma:.9},{:.6},{:.6},{:.9},{:.9}",
                    v[i1], v[i2], q[ix], q[iy]
                ) {
                    io_error = Some(e);
                    return ControlFlow::Break(());
                }
            }
            ControlFlow::Continue(())
        },
    )
    .map_err(|e| format!("integration failed: {e}"))?;
    if let Some(e) = io_error {
        return Err(write_err(e));
    }
    if let Some(e) = system.last_error {
        return Err(format!("simulation failed: {e}"));
    }
    out.flush().map_err(write_err)?;
    eprintln!(
        "wrote {path}: phase sum {last_sigma:.6} rad after {T_END} s (pi = {PI:.6}); initial {SIGMA_0} rad"
    );
    Ok(())
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let path = match args.as_slice() {
        [p] if !p.starts_with('-') => p.clone(),
        _ => {
            eprintln!(
                "usage: self_synchronisation <out.csv>\n\
                 simulates two self-synchronising counter-rotating exciters and writes \
                 time_s,phase_sum_rad,rotor_1_speed_rad_s,rotor_2_speed_rad_s,body_x_m,body_y_m"
            );
            return ExitCode::from(2);
        }
    };
    match run(&path) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
