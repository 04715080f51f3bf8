//! `vibrodyn-bench`: prints benchmark ratios against a baseline run in the same process.
fn main() {
    eprintln!("vibrodyn-bench: not yet implemented");
    std::process::exit(2);
}
