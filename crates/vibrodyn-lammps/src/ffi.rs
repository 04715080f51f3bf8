//! Raw declarations of the few functions of LAMMPS' C library interface
//! (`/usr/include/lammps/library.h`, LAMMPS 29 Sep 2021, built `-DLAMMPS_SMALLBIG`) that the
//! bed uses. Written by hand from the header; no bindgen.

use std::os::raw::{c_char, c_double, c_int, c_void};

/// `LMP_STYLE_GLOBAL`: global data of a compute or fix.
pub const LMP_STYLE_GLOBAL: c_int = 0;
/// `LMP_TYPE_SCALAR`: a scalar.
pub const LMP_TYPE_SCALAR: c_int = 0;
/// `LMP_TYPE_VECTOR`: a vector.
pub const LMP_TYPE_VECTOR: c_int = 1;

#[link(name = "lammps")]
extern "C" {
    /// `void *lammps_open_no_mpi(int argc, char **argv, void **ptr);`
    pub fn lammps_open_no_mpi(
        argc: c_int,
        argv: *mut *mut c_char,
        ptr: *mut *mut c_void,
    ) -> *mut c_void;
    /// `void lammps_close(void *handle);`
    pub fn lammps_close(handle: *mut c_void);
    /// `void lammps_mpi_finalize();`
    pub fn lammps_mpi_finalize();
    /// `char *lammps_command(void *handle, const char *cmd);`
    pub fn lammps_command(handle: *mut c_void, cmd: *const c_char) -> *mut c_char;
    /// `void lammps_commands_string(void *handle, const char *str);`
    pub fn lammps_commands_string(handle: *mut c_void, str: *const c_char);
    /// `double lammps_get_natoms(void *handle);`
    pub fn lammps_get_natoms(handle: *mut c_void) -> c_double;
    /// `int lammps_extract_setting(void *handle, const char *keyword);`
    pub fn lammps_extract_setting(handle: *mut c_void, keyword: *const c_char) -> c_int;
    /// `void *lammps_extract_global(void *handle, const char *name);`
    pub fn lammps_extract_global(handle: *mut c_void, name: *const c_char) -> *mut c_void;
    /// `void *lammps_extract_compute(void *handle, const char *, int, int);`
    pub fn lammps_extract_compute(
        handle: *mut c_void,
        id: *const c_char,
        style: c_int,
        kind: c_int,
    ) -> *mut c_void;
    /// `void *lammps_extract_fix(void *handle, const char *, int, int, int, int);`
    pub fn lammps_extract_fix(
        handle: *mut c_void,
        id: *const c_char,
        style: c_int,
        kind: c_int,
        nrow: c_int,
        ncol: c_int,
    ) -> *mut c_void;
    /// `void *lammps_extract_variable(void *handle, const char *, const char *);`
    pub fn lammps_extract_variable(
        handle: *mut c_void,
        name: *const c_char,
        group: *const c_char,
    ) -> *mut c_void;
    /// `void lammps_free(void *ptr);`
    pub fn lammps_free(ptr: *mut c_void);
    /// `int lammps_has_error(void *handle);`
    pub fn lammps_has_error(handle: *mut c_void) -> c_int;
    /// `int lammps_get_last_error_message(void *handle, char *buffer, int buf_size);`
    pub fn lammps_get_last_error_message(
        handle: *mut c_void,
        buffer: *mut c_char,
        buf_size: c_int,
    ) -> c_int;
    /// `int lammps_config_has_exceptions();`
    pub fn lammps_config_has_exceptions() -> c_int;
    /// `int lammps_version(void *handle);`
    pub fn lammps_version(handle: *mut c_void) -> c_int;
}
