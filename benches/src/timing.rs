//! The repeat-and-take-the-median timer of `vibrodyn-bench` (to be completed).
