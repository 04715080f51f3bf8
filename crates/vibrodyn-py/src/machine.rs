//! `vibrodyn.Machine`: a description as written (its `extends`, variant and settings applied),
//! resolved on demand, and every analysis of the command line on it.

use crate::history::run_history;
use crate::interrupt::{self, Progress};
use crate::python_spring::{LawFailure, PythonSpringBuilder};
use crate::steady::{check_positive, steady_args};
use crate::sweep::{Axes, PointRow};
use crate::{errors, results, values};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use rayon::prelude::*;
use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::atomic::Ordering;
use std::sync::{Arc, Mutex};
use vibrodyn_analysis::{CancelFlag, Settings};
use vibrodyn_build::{CompiledMachine, Registry};
use vibrodyn_description::{DescriptionSource, MachineDescription};

/// A machine description and its Python laws.
#[pyclass(module = "vibrodyn._vibrodyn", name = "Machine")]
pub struct Machine {
    source: DescriptionSource,
    machine: MachineDescription,
    laws: HashMap<String, Arc<Py<PyAny>>>,
    failure: LawFailure,
}

impl Machine {
    fn new(
        mut source: DescriptionSource,
        set: Option<&Bound<'_, PyDict>>,
        laws: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        if let Some(set) = set {
            for (k, v) in set.iter() {
                let path: String = k.extract()?;
                source
                    .set(&path, values::to_toml(&v)?)
                    .map_err(errors::description)?;
            }
        }
        let mut table = HashMap::new();
        if let Some(laws) = laws {
            for (k, v) in laws.iter() {
                if !v.is_callable() {
                    return Err(errors::argument("laws", format!("`{k}` is not callable")));
                }
                table.insert(k.extract::<String>()?, Arc::new(v.unbind()));
            }
        }
        let machine = source.resolve().map_err(errors::description)?;
        Ok(Self {
            source,
            machine,
            laws: table,
            failure: Arc::new(Mutex::new(None)),
        })
    }

    /// The built-in feeds and elements, and `python_spring` with this machine's laws.
    fn registry(&self) -> Registry {
        let mut r = Registry::builtin();
        r.add_element(Box::new(PythonSpringBuilder {
            laws: self.laws.clone(),
            failure: self.failure.clone(),
        }));
        r
    }

    /// `scheme`, or the scheme advised for this machine's feeds (the command line's default:
    /// `vibrodyn_build::advise_scheme_up_to`, the machine's own step resolving `top_speed_rad_s`,
    /// the highest supply speed of the call).
    fn scheme_or_advised(&self, scheme: Option<&str>, top_speed_rad_s: Option<f64>) -> String {
        scheme.map_or_else(
            || {
                vibrodyn_build::advise_scheme_up_to(
                    &self.machine,
                    &self.registry(),
                    top_speed_rad_s,
                )
                .scheme
            },
            str::to_string,
        )
    }

    /// The error a Python law raised in the last run, if one did (it is then cleared).
    fn law_failure(&self) -> Option<PyErr> {
        self.failure
            .lock()
            .ok()
            .and_then(|mut f| f.take())
            .map(errors::simulation)
    }

    fn compile(&self, settings: &Settings) -> PyResult<CompiledMachine> {
        settings
            .compile_with(&self.machine, self.source.origin(), &self.registry())
            .map_err(errors::build)
    }

    fn meta<'py>(&self, py: Python<'py>, call: &str) -> PyResult<Bound<'py, PyAny>> {
        results::provenance(py, &self.source.fingerprint(), call)
    }

    /// `(data, metadata)` for the Python wrapper.
    fn pair<'py>(
        &self,
        py: Python<'py>,
        data: Bound<'py, PyAny>,
        call: &str,
    ) -> PyResult<Bound<'py, PyTuple>> {
        PyTuple::new(py, [data, self.meta(py, call)?])
    }
}

/// Reads a description file (following `extends`); `set` maps paths to values applied in order,
/// `laws` names the Python functions its `python_spring` elements use.
#[pyfunction]
#[pyo3(signature = (path, set=None, laws=None))]
pub fn load(
    path: PathBuf,
    set: Option<Bound<'_, PyDict>>,
    laws: Option<Bound<'_, PyDict>>,
) -> PyResult<Machine> {
    let source = DescriptionSource::from_path(&path).map_err(errors::description)?;
    Machine::new(source, set.as_ref(), laws.as_ref())
}

/// Reads a description from TOML text (it cannot `extends`); `origin` labels its errors.
#[pyfunction]
#[pyo3(signature = (text, origin="<string>", set=None, laws=None))]
pub fn loads(
    text: &str,
    origin: &str,
    set: Option<Bound<'_, PyDict>>,
    laws: Option<Bound<'_, PyDict>>,
) -> PyResult<Machine> {
    let source = DescriptionSource::from_toml_str(text, origin).map_err(errors::description)?;
    Machine::new(source, set.as_ref(), laws.as_ref())
}

#[pymethods]
impl Machine {
    /// The machine's name.
    #[getter]
    fn name(&self) -> String {
        self.machine.machine.name.clone()
    }

    /// Where the description came from.
    #[getter]
    fn origin(&self) -> String {
        self.source.origin().to_string()
    }

    /// The evaluated `[parameters]`.
    #[getter]
    fn parameters(&self) -> HashMap<String, f64> {
        self.machine.parameters.clone().into_iter().collect()
    }

    /// FNV-1a 64 of the description as written (after `extends`, its variant and settings).
    #[getter]
    fn fingerprint(&self) -> String {
        self.source.fingerprint()
    }

    /// Sets `path` (`KIND.NAME.KEY`, `machine.KEY`, `parameters.NAME`) to `value`; the values
    /// written from a parameter follow it.
    fn set(&mut self, path: &str, value: Bound<'_, PyAny>) -> PyResult<()> {
        let mut source = self.source.clone();
        source
            .set(path, values::to_toml(&value)?)
            .map_err(errors::description)?;
        self.machine = source.resolve().map_err(errors::description)?;
        self.source = source;
        Ok(())
    }

    /// The value at `path` as written (an expression as its text); None if there is none.
    fn get<'py>(&self, py: Python<'py>, path: &str) -> PyResult<Option<Bound<'py, PyAny>>> {
        self.source
            .get(path)
            .map(|v| values::to_python(py, &v))
            .transpose()
    }

    /// The description as written, as TOML text.
    fn to_toml(&self) -> PyResult<String> {
        toml::to_string(self.source.tree()).map_err(|e| errors::simulation(e.to_string()))
    }

    /// A copy (settings made on it do not change this machine).
    fn copy(&self) -> Self {
        Self {
            source: self.source.clone(),
            machine: self.machine.clone(),
            laws: self.laws.clone(),
            failure: Arc::new(Mutex::new(None)),
        }
    }

    /// The linear frequency response at `omega` (rad/s): `(columns, metadata)`.
    fn harmonic<'py>(&self, py: Python<'py>, omega: Vec<f64>) -> PyResult<Bound<'py, PyTuple>> {
        if omega.is_empty() || omega.iter().any(|w| !(w.is_finite() && *w >= 0.0)) {
            return Err(errors::argument(
                "omega",
                "must hold finite, non-negative frequencies",
            ));
        }
        let origin = self.source.origin().to_string();
        let machine = &self.machine;
        let cols = py.detach(|| -> Result<_, String> {
            let model =
                vibrodyn_build::linear_model(machine, &origin).map_err(|e| e.to_string())?;
            let responses = vibrodyn_harmonic::HarmonicSolver::new(&model)
                .sweep(&omega)
                .map_err(|e| e.to_string())?;
            Ok(vibrodyn_harmonic::response_columns(&model, &responses))
        });
        let cols = cols.map_err(errors::simulation)?;
        let data = results::columns(py, cols)?.into_any();
        self.pair(py, data, "Machine.harmonic")
    }

    /// Natural frequencies, damping ratios and mode shapes: `(columns, metadata)`.
    fn modes<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        let linear = vibrodyn_build::linear_model(&self.machine, self.source.origin())
            .map_err(errors::build)?;
        let modes = linear.modes().ok_or_else(|| {
            errors::simulation("the linearized mass matrix is not positive definite")
        })?;
        let two_pi = 2.0 * std::f64::consts::PI;
        let mut cols: Vec<(String, Vec<f64>)> = vec![
            ("mode".into(), (1..=modes.len()).map(|k| k as f64).collect()),
            (
                "frequency_rad_s".into(),
                modes.iter().map(|m| m.frequency_rad_s).collect(),
            ),
            (
                "frequency_hz".into(),
                modes.iter().map(|m| m.frequency_rad_s / two_pi).collect(),
            ),
            (
                "damping_ratio".into(),
                modes
                    .iter()
                    .map(|m| m.damping_ratio.unwrap_or(f64::NAN))
                    .collect(),
            ),
        ];
        for (i, (name, unit)) in linear
            .coordinate_names
            .iter()
            .zip(&linear.coordinate_units)
            .enumerate()
        {
            cols.push((
                format!("{name}_shape_{unit}"),
                modes.iter().map(|m| m.shape[i]).collect(),
            ));
        }
        let data = results::columns(py, cols)?.into_any();
        self.pair(py, data, "Machine.modes")
    }

    /// One steady state in the time domain, as `vibrodyn run`: `(result, metadata)`. `K` is the
    /// throw to achieve (`K_linear=True`: the linear rule's eccentricity, as `--K-linear`);
    /// `plain_settling=True` settles without the slow-mode damper (`--plain-settling`).
    /// `scheme=None` runs the scheme advised for the machine's feeds, as the command line does.
    #[pyo3(signature = (*, synchronous_speed=None, feed_mass=None, K=None, eccentricity=None,
        scheme=None, max_time=40.0, min_time=2.0, tolerance=2e-3,
        window_periods=20, sample_every=4, max_wall_time=None, progress=None, K_linear=false,
        plain_settling=false))]
    #[allow(clippy::too_many_arguments, non_snake_case)]
    fn steady_state<'py>(
        &self,
        py: Python<'py>,
        synchronous_speed: Option<f64>,
        feed_mass: Option<f64>,
        K: Option<f64>,
        eccentricity: Option<f64>,
        scheme: Option<&str>,
        max_time: f64,
        min_time: f64,
        tolerance: f64,
        window_periods: usize,
        sample_every: usize,
        max_wall_time: Option<f64>,
        progress: Option<Bound<'py, PyAny>>,
        K_linear: bool,
        plain_settling: bool,
    ) -> PyResult<Bound<'py, PyTuple>> {
        let scheme = self.scheme_or_advised(scheme, synchronous_speed);
        let mut s = steady_args(
            synchronous_speed,
            feed_mass,
            K,
            eccentricity,
            &scheme,
            max_time,
            min_time,
            tolerance,
            window_periods,
            sample_every,
            max_wall_time,
        )?;
        s.settings.throw_linear = K_linear;
        s.options.damp_slow_modes = !plain_settling;
        let mut compiled = self.compile(&s.settings)?;
        let cancel = CancelFlag::new();
        s.options.cancel = Some(cancel.clone());
        let p = Progress::default();
        p.total.store((max_time * 1e3) as u64, Ordering::Relaxed);
        let options = &s.options;
        let settings = s.settings;
        let counter = p.done.clone();
        let result = interrupt::run(py, &cancel, &p, progress.as_ref(), move || {
            // Time within the current run (a throw correction starts runs again).
            settings.run_observed(&mut compiled, options, &mut |t, _, _| {
                counter.store((t * 1e3) as u64, Ordering::Relaxed)
            })
        })?;
        if let Some(e) = self.law_failure() {
            return Err(e);
        }
        let r = result.map_err(errors::steady)?;
        let data = results::serialised(py, &r)?;
        self.pair(py, data, "Machine.steady_state")
    }

    /// A plain time run from the linear start (or rest) for `t_end` s, its history every
    /// `history_every` steps: `(columns, metadata)` with the columns of `vibrodyn run --history`;
    /// without `scheme`, the scheme advised for the machine's feeds.
    #[pyo3(signature = (t_end, *, history_every=10, scheme=None,
        synchronous_speed=None, feed_mass=None, K=None, eccentricity=None, progress=None))]
    #[allow(clippy::too_many_arguments, non_snake_case)]
    fn run<'py>(
        &self,
        py: Python<'py>,
        t_end: f64,
        history_every: usize,
        scheme: Option<&str>,
        synchronous_speed: Option<f64>,
        feed_mass: Option<f64>,
        K: Option<f64>,
        eccentricity: Option<f64>,
        progress: Option<Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyTuple>> {
        check_positive("t_end", t_end)?;
        let scheme = self.scheme_or_advised(scheme, synchronous_speed);
        let scheme_value: vibrodyn_integrate::Scheme = scheme
            .parse()
            .map_err(|e| errors::argument("scheme", format!("`{scheme}`: {e}")))?;
        vibrodyn_analysis::check_step_budget(
            &scheme_value,
            t_end,
            vibrodyn_analysis::DEFAULT_MAX_STEPS,
        )
        .map_err(|e| errors::argument("scheme", e))?;
        let settings = Settings {
            synchronous_speed_rad_s: synchronous_speed,
            feed_mass_kg: feed_mass,
            eccentricity_m: eccentricity,
            throw: K,
            // A plain run of fixed length: K is aimed at by the linear rule only.
            throw_linear: true,
            throw_tolerance: None,
        };
        let compiled = self.compile(&settings)?;
        let cancel = CancelFlag::new();
        let p = Progress::default();
        p.total.store((t_end * 1e3) as u64, Ordering::Relaxed);
        let counter = p.done.clone();
        let every = history_every.max(1);
        let stop = cancel.clone();
        let outcome = interrupt::run(py, &cancel, &p, progress.as_ref(), move || {
            run_history(&compiled, &scheme_value, t_end, every, &stop, &counter)
        })?;
        if let Some(e) = self.law_failure() {
            return Err(e);
        }
        let cols = outcome.map_err(errors::simulation)?;
        let data = results::columns(py, cols)?.into_any();
        self.pair(py, data, "Machine.run")
    }

    /// Steady states over a grid, as `vibrodyn sweep` (the same columns and numbers): `omega`
    /// the supply speeds, `K`, `feed_mass`, `eccentricity` lists, `vary` a dict of path to
    /// values; `(columns, metadata)`.
    #[pyo3(signature = (*, omega, K=None, feed_mass=None, eccentricity=None, vary=None,
        scheme=None, max_time=40.0, min_time=2.0, tolerance=2e-3,
        window_periods=20, sample_every=4, threads=None, progress=None))]
    #[allow(clippy::too_many_arguments, non_snake_case)]
    fn sweep<'py>(
        &self,
        py: Python<'py>,
        omega: Vec<f64>,
        K: Option<Vec<f64>>,
        feed_mass: Option<Vec<f64>>,
        eccentricity: Option<Vec<f64>>,
        vary: Option<Bound<'py, PyDict>>,
        scheme: Option<&str>,
        max_time: f64,
        min_time: f64,
        tolerance: f64,
        window_periods: usize,
        sample_every: usize,
        threads: Option<usize>,
        progress: Option<Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyTuple>> {
        let scheme = self.scheme_or_advised(scheme, omega.iter().copied().reduce(f64::max));
        let mut s = steady_args(
            None,
            None,
            None,
            None,
            &scheme,
            max_time,
            min_time,
            tolerance,
            window_periods,
            sample_every,
            None,
        )?;
        if K.is_some() && eccentricity.is_some() {
            return Err(errors::argument(
                "eccentricity",
                "cannot be combined with K, which sets the eccentricity",
            ));
        }
        for (name, list) in [
            ("omega", Some(&omega)),
            ("K", K.as_ref()),
            ("feed_mass", feed_mass.as_ref()),
            ("eccentricity", eccentricity.as_ref()),
        ] {
            if let Some(l) = list {
                if l.is_empty() || l.iter().any(|x| !(x.is_finite() && *x > 0.0)) {
                    return Err(errors::argument(name, "must hold positive, finite values"));
                }
            }
        }
        let mut varied: Vec<(String, Vec<f64>)> = Vec::new();
        if let Some(v) = vary {
            for (k, x) in v.iter() {
                varied.push((k.extract()?, x.extract()?));
            }
        }
        // Every varied value is checked before the sweep starts.
        for (path, list) in &varied {
            for &x in list {
                let mut source = self.source.clone();
                source
                    .set_number(path, x)
                    .map_err(|e| errors::argument("vary", e))?;
            }
        }
        let axes = Axes {
            omega,
            eccentricity,
            throw: K,
            feed_mass,
            varied,
        };
        let cancel = CancelFlag::new();
        s.options.cancel = Some(cancel.clone());
        let points = axes.count();
        let p = Progress::default();
        p.total.store(points as u64, Ordering::Relaxed);
        let registry = self.registry();
        let (source, resolved, options, axes_ref) =
            (&self.source, &self.machine, &s.options, &axes);
        let (done, registry) = (p.done.clone(), &registry);
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads.unwrap_or(0))
            .build()
            .map_err(|e| errors::argument("threads", e))?;
        let stop = cancel.clone();
        let rows: Vec<PointRow> = interrupt::run(py, &cancel, &p, progress.as_ref(), move || {
            pool.install(|| {
                (0..points)
                    .into_par_iter()
                    .with_max_len(1)
                    .map(|id| {
                        let row = if stop.is_cancelled() {
                            axes_ref.failed(id, "interrupted".into())
                        } else {
                            axes_ref.compute(id, source, resolved, registry, options)
                        };
                        done.fetch_add(1, Ordering::Relaxed);
                        row
                    })
                    .collect()
            })
        })?;
        if let Some(e) = self.law_failure() {
            return Err(e);
        }
        let data = axes.columns(py, &rows)?.into_any();
        self.pair(py, data, "Machine.sweep")
    }

    /// The supply speed of the smallest foundation force, as `vibrodyn tune`: `(result,
    /// metadata)`.
    #[pyo3(signature = (*, bracket=(95.0, 115.0), K=None, feed_mass=None, eccentricity=None,
        omega_tolerance=0.05, scheme=None, max_time=40.0, min_time=2.0,
        tolerance=2e-3, progress=None))]
    #[allow(clippy::too_many_arguments, non_snake_case)]
    fn tune<'py>(
        &self,
        py: Python<'py>,
        bracket: (f64, f64),
        K: Option<f64>,
        feed_mass: Option<f64>,
        eccentricity: Option<f64>,
        omega_tolerance: f64,
        scheme: Option<&str>,
        max_time: f64,
        min_time: f64,
        tolerance: f64,
        progress: Option<Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyTuple>> {
        let scheme = self.scheme_or_advised(scheme, Some(bracket.0.max(bracket.1)));
        let mut s = steady_args(
            None,
            feed_mass,
            K,
            eccentricity,
            &scheme,
            max_time,
            min_time,
            tolerance,
            20,
            4,
            None,
        )?;
        check_positive("omega_tolerance", omega_tolerance)?;
        if !(bracket.0 > 0.0 && bracket.1 > bracket.0 && bracket.1.is_finite()) {
            return Err(errors::argument("bracket", "needs 0 < low < high"));
        }
        if !self.laws.is_empty() {
            return Err(errors::argument(
                "laws",
                "tune runs the built-in elements only; sweep the speeds instead",
            ));
        }
        let cancel = CancelFlag::new();
        s.options.cancel = Some(cancel.clone());
        let p = Progress::default();
        let (machine, origin, options, base) =
            (&self.machine, self.source.origin(), &s.options, &s.settings);
        let result = interrupt::run(py, &cancel, &p, progress.as_ref(), move || {
            vibrodyn_analysis::tune(machine, origin, base, options, bracket, omega_tolerance)
        })?;
        let r = result.map_err(|e| errors::simulation(e.to_string()))?;
        let data = results::serialised(py, &r)?;
        self.pair(py, data, "Machine.tune")
    }

    fn __repr__(&self) -> String {
        format!(
            "vibrodyn.Machine({:?} from {:?})",
            self.name(),
            self.origin()
        )
    }
}
