//! The argument parser of `vibrodyn-bench` (to be completed).
