//! `Library`: a safe handle on one LAMMPS instance of the C library interface.
//!
//! Every call into LAMMPS holds one process-wide lock, so beds living in different threads
//! (the test harness runs tests in parallel) never enter LAMMPS (and MPI) at the same time.
//! Without the `lammps` feature the same type exists but [`Library::open`] fails with
//! [`LammpsError::NotBuilt`].

use crate::error::LammpsError;

/// Whether the linked LAMMPS was built with C++ exceptions (`lammps_config_has_exceptions`).
/// Without them (the Debian 29 Sep 2021 build) an error inside LAMMPS ends the whole process,
/// which is why the bed validates every input in Rust first. `None` without the `lammps`
/// feature.
pub fn lammps_has_exceptions() -> Option<bool> {
    imp::has_exceptions()
}

/// Finalise MPI (`lammps_mpi_finalize`): call once at the very end of a program that ran
/// LAMMPS, in particular under `mpirun` (Open MPI complains about processes exiting without
/// `MPI_Finalize`). `lammps_open_no_mpi` initialises MPI on first use and MPI cannot be
/// initialised twice, so afterwards no bed can be created in this process. Fails if a bed is
/// still alive. Does nothing without the `lammps` feature.
pub fn finalize_mpi() -> Result<(), LammpsError> {
    imp::finalize_mpi()
}

/// Register (once per process) [`finalize_mpi`] to run when the process exits normally: for
/// programs that make beds deep inside and cannot call it themselves at their end (a machine
/// simulation under `mpirun`). At exit it finalises MPI if every bed has been dropped by then,
/// and does nothing otherwise. Does nothing without the `lammps` feature.
pub fn finalize_mpi_at_exit() {
    imp::finalize_mpi_at_exit()
}

pub(crate) use imp::Library;

#[cfg(feature = "lammps")]
mod imp {
    use std::ffi::{CStr, CString};
    use std::os::raw::{c_char, c_int, c_void};
    use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
    use std::sync::{Mutex, MutexGuard};

    use crate::error::LammpsError;
    use crate::ffi;

    /// The process-wide LAMMPS lock.
    static LOCK: Mutex<()> = Mutex::new(());
    /// Live instances (finalising MPI under them would crash their destructors).
    static LIVE: AtomicUsize = AtomicUsize::new(0);
    /// Set once MPI has been finalised.
    static FINALIZED: AtomicBool = AtomicBool::new(false);

    fn lock() -> MutexGuard<'static, ()> {
        // A panic while holding the lock cannot leave LAMMPS half-called in a way the lock
        // protects against, so a poisoned lock is simply taken over.
        LOCK.lock().unwrap_or_else(|p| p.into_inner())
    }

    pub(super) fn has_exceptions() -> Option<bool> {
        let _g = lock();
        // SAFETY: a configuration query without arguments.
        Some(unsafe { ffi::lammps_config_has_exceptions() } != 0)
    }

    extern "C" {
        /// The C library's `atexit`.
        fn atexit(callback: extern "C" fn()) -> c_int;
    }

    extern "C" fn finalize_at_exit() {
        // Beds still alive at exit: leave MPI alone (their destructors would crash after it).
        let _ = finalize_mpi();
    }

    pub(super) fn finalize_mpi_at_exit() {
        static REGISTERED: std::sync::Once = std::sync::Once::new();
        REGISTERED.call_once(|| {
            // SAFETY: registers a plain function without captured state; a failure (no room in
            // the table) only means MPI is not finalised at exit.
            let _ = unsafe { atexit(finalize_at_exit) };
        });
    }

    pub(super) fn finalize_mpi() -> Result<(), LammpsError> {
        let _g = lock();
        if LIVE.load(Ordering::SeqCst) > 0 {
            return Err(LammpsError::invalid(
                "finalize_mpi",
                "every LammpsBed must be dropped before MPI is finalised",
            ));
        }
        if !FINALIZED.swap(true, Ordering::SeqCst) {
            // SAFETY: no instance is alive; LAMMPS checks MPI_Initialized/MPI_Finalized itself.
            unsafe { ffi::lammps_mpi_finalize() };
        }
        Ok(())
    }

    /// One LAMMPS instance (`lammps_open_no_mpi` on `MPI_COMM_WORLD`).
    #[derive(Debug)]
    pub struct Library {
        handle: *mut c_void,
    }

    // SAFETY: the instance is only touched through `&self`/`&mut self` methods that hold the
    // process-wide lock; LAMMPS keeps no thread-local state for an instance.
    unsafe impl Send for Library {}

    fn cstring(what: &str, s: &str) -> Result<CString, LammpsError> {
        CString::new(s).map_err(|_| LammpsError::invalid(what, "must not contain a NUL byte"))
    }

    impl Library {
        /// Open an instance with the given command-line arguments (after the program name).
        pub fn open(args: &[&str]) -> Result<Self, LammpsError> {
            let _g = lock();
            if FINALIZED.load(Ordering::SeqCst) {
                return Err(LammpsError::MpiFinalized);
            }
            let owned: Vec<CString> = std::iter::once("vibrodyn-lammps")
                .chain(args.iter().copied())
                .map(|a| cstring("lammps argument", a))
                .collect::<Result<_, _>>()?;
            let mut argv: Vec<*mut c_char> =
                owned.iter().map(|a| a.as_ptr() as *mut c_char).collect();
            argv.push(std::ptr::null_mut());
            let argc = owned.len() as c_int;
            // SAFETY: argv is a NULL-terminated array of valid C strings that outlive the call
            // (LAMMPS copies what it keeps); ptr may be NULL.
            let handle =
                unsafe { ffi::lammps_open_no_mpi(argc, argv.as_mut_ptr(), std::ptr::null_mut()) };
            if handle.is_null() {
                return Err(LammpsError::Missing {
                    what: "lammps_open_no_mpi (no instance)".into(),
                });
            }
            LIVE.fetch_add(1, Ordering::SeqCst);
            let lib = Self { handle };
            lib.check("lammps_open_no_mpi")?;
            Ok(lib)
        }

        /// Turn a pending LAMMPS error into a Rust error.
        fn check(&self, command: &str) -> Result<(), LammpsError> {
            // SAFETY: valid handle.
            if unsafe { ffi::lammps_has_error(self.handle) } == 0 {
                return Ok(());
            }
            let mut buf = vec![0 as c_char; 2048];
            // SAFETY: the buffer holds buf.len() bytes; LAMMPS NUL-terminates within it.
            unsafe {
                ffi::lammps_get_last_error_message(
                    self.handle,
                    buf.as_mut_ptr(),
                    buf.len() as c_int,
                )
            };
            // SAFETY: NUL-terminated by LAMMPS (buffer zero-initialised as a fallback).
            let message = unsafe { CStr::from_ptr(buf.as_ptr()) }
                .to_string_lossy()
                .trim()
                .to_string();
            Err(LammpsError::Lammps {
                command: command.to_string(),
                message,
            })
        }

        /// Run one command.
        pub fn command(&self, cmd: &str) -> Result<(), LammpsError> {
            let c = cstring("lammps command", cmd)?;
            let _g = lock();
            // SAFETY: valid handle and C string; the returned pointer is owned by LAMMPS.
            unsafe { ffi::lammps_command(self.handle, c.as_ptr()) };
            self.check(cmd)
        }

        /// Run several commands separated by newlines.
        pub fn commands(&self, text: &str) -> Result<(), LammpsError> {
            let c = cstring("lammps commands", text)?;
            let _g = lock();
            // SAFETY: valid handle and C string.
            unsafe { ffi::lammps_commands_string(self.handle, c.as_ptr()) };
            self.check(text)
        }

        /// `lammps_extract_setting`.
        pub fn setting(&self, keyword: &str) -> Result<i32, LammpsError> {
            let c = cstring("setting keyword", keyword)?;
            let _g = lock();
            // SAFETY: valid handle and C string.
            let v = unsafe { ffi::lammps_extract_setting(self.handle, c.as_ptr()) };
            self.check(keyword)?;
            Ok(v)
        }

        /// The current step (`ntimestep`, a 64-bit integer in SMALLBIG builds).
        pub fn ntimestep(&self) -> Result<i64, LammpsError> {
            let _g = lock();
            // SAFETY: valid handle and C string.
            let p = unsafe { ffi::lammps_extract_global(self.handle, c"ntimestep".as_ptr()) };
            self.check("extract_global ntimestep")?;
            if p.is_null() {
                return Err(LammpsError::Missing {
                    what: "global ntimestep".into(),
                });
            }
            // SAFETY: LAMMPS documents `ntimestep` as a pointer to a bigint (int64_t).
            Ok(unsafe { *(p as *const i64) })
        }

        /// `lammps_get_natoms`.
        pub fn natoms(&self) -> Result<f64, LammpsError> {
            let _g = lock();
            // SAFETY: valid handle.
            let n = unsafe { ffi::lammps_get_natoms(self.handle) };
            self.check("get_natoms")?;
            Ok(n)
        }

        /// `lammps_version`.
        pub fn version(&self) -> i32 {
            let _g = lock();
            // SAFETY: valid handle.
            unsafe { ffi::lammps_version(self.handle) }
        }

        /// Global scalar of a compute.
        pub fn compute_scalar(&self, id: &str) -> Result<f64, LammpsError> {
            let c = cstring("compute id", id)?;
            let _g = lock();
            // SAFETY: valid handle and C string; the pointer is to the compute's own scalar.
            let p = unsafe {
                ffi::lammps_extract_compute(
                    self.handle,
                    c.as_ptr(),
                    ffi::LMP_STYLE_GLOBAL,
                    ffi::LMP_TYPE_SCALAR,
                )
            };
            self.check(id)?;
            if p.is_null() {
                return Err(LammpsError::Missing {
                    what: format!("compute {id} (global scalar)"),
                });
            }
            // SAFETY: non-null pointer to a double owned by the compute.
            Ok(unsafe { *(p as *const f64) })
        }

        /// The first `len` entries of a compute's global vector.
        pub fn compute_vector(&self, id: &str, len: usize) -> Result<Vec<f64>, LammpsError> {
            let c = cstring("compute id", id)?;
            let _g = lock();
            // SAFETY: valid handle and C string; the pointer is to the compute's own vector.
            let p = unsafe {
                ffi::lammps_extract_compute(
                    self.handle,
                    c.as_ptr(),
                    ffi::LMP_STYLE_GLOBAL,
                    ffi::LMP_TYPE_VECTOR,
                )
            };
            self.check(id)?;
            if p.is_null() {
                return Err(LammpsError::Missing {
                    what: format!("compute {id} (global vector)"),
                });
            }
            // SAFETY: the caller asks for no more entries than the compute's vector length
            // (fixed by the input the bed writes).
            Ok(unsafe { std::slice::from_raw_parts(p as *const f64, len) }.to_vec())
        }

        /// Value of an equal-style variable.
        pub fn equal_variable(&self, name: &str) -> Result<f64, LammpsError> {
            let c = cstring("variable name", name)?;
            let _g = lock();
            // SAFETY: valid handle and C string; for an equal-style variable LAMMPS returns a
            // malloc'ed double that we free with lammps_free.
            let p =
                unsafe { ffi::lammps_extract_variable(self.handle, c.as_ptr(), std::ptr::null()) };
            self.check(name)?;
            if p.is_null() {
                return Err(LammpsError::Missing {
                    what: format!("variable {name}"),
                });
            }
            // SAFETY: non-null malloc'ed double, read once and freed by LAMMPS' allocator.
            let v = unsafe { *(p as *const f64) };
            unsafe { ffi::lammps_free(p) };
            Ok(v)
        }

        /// Entry `index` (0-based) of a fix's global vector.
        pub fn fix_vector(&self, id: &str, index: usize) -> Result<f64, LammpsError> {
            let c = cstring("fix id", id)?;
            let _g = lock();
            // SAFETY: valid handle and C string; for global data LAMMPS returns a malloc'ed
            // double that we free with lammps_free.
            let p = unsafe {
                ffi::lammps_extract_fix(
                    self.handle,
                    c.as_ptr(),
                    ffi::LMP_STYLE_GLOBAL,
                    ffi::LMP_TYPE_VECTOR,
                    index as c_int,
                    0,
                )
            };
            self.check(id)?;
            if p.is_null() {
                return Err(LammpsError::Missing {
                    what: format!("fix {id} (global vector entry {index})"),
                });
            }
            // SAFETY: non-null malloc'ed double, read once and freed by LAMMPS' allocator.
            let v = unsafe { *(p as *const f64) };
            unsafe { ffi::lammps_free(p) };
            Ok(v)
        }
    }

    impl Drop for Library {
        fn drop(&mut self) {
            let _g = lock();
            // SAFETY: valid handle, closed exactly once.
            unsafe { ffi::lammps_close(self.handle) };
            LIVE.fetch_sub(1, Ordering::SeqCst);
        }
    }
}

#[cfg(not(feature = "lammps"))]
mod imp {
    use crate::error::LammpsError;

    pub(super) fn has_exceptions() -> Option<bool> {
        None
    }

    pub(super) fn finalize_mpi() -> Result<(), LammpsError> {
        Ok(())
    }

    pub(super) fn finalize_mpi_at_exit() {}

    /// Stand-in for the LAMMPS instance when the crate is built without the `lammps`
    /// feature: it can never be opened, so its other methods are never reached.
    #[derive(Debug)]
    pub struct Library {
        _never: std::convert::Infallible,
    }

    impl Library {
        pub fn open(_args: &[&str]) -> Result<Self, LammpsError> {
            Err(LammpsError::NotBuilt)
        }
        pub fn command(&self, _cmd: &str) -> Result<(), LammpsError> {
            match self._never {}
        }
        pub fn commands(&self, _text: &str) -> Result<(), LammpsError> {
            match self._never {}
        }
        pub fn setting(&self, _keyword: &str) -> Result<i32, LammpsError> {
            match self._never {}
        }
        pub fn ntimestep(&self) -> Result<i64, LammpsError> {
            match self._never {}
        }
        pub fn natoms(&self) -> Result<f64, LammpsError> {
            match self._never {}
        }
        pub fn version(&self) -> i32 {
            match self._never {}
        }
        pub fn compute_scalar(&self, _id: &str) -> Result<f64, LammpsError> {
            match self._never {}
        }
        pub fn compute_vector(&self, _id: &str, _len: usize) -> Result<Vec<f64>, LammpsError> {
            match self._never {}
        }
        pub fn fix_vector(&self, _id: &str, _index: usize) -> Result<f64, LammpsError> {
            match self._never {}
        }
        pub fn equal_variable(&self, _name: &str) -> Result<f64, LammpsError> {
            match self._never {}
        }
    }
}
