//! The main job's timing page (`job.md`): the wall time of every study and of the whole job,
//! measured by the run that wrote the report (written only when every study ran).

use std::path::Path;

use crate::report::Table;

/// Write `job.md` from `marks` (study, seconds into the job at its start) and the total.
pub fn write(out: &Path, marks: &[(String, f64)], total_s: f64) -> Result<(), String> {
    let threads = rayon::current_num_threads();
    let mut t = Table::new(&["study", "wall time [s]"]);
    for (k, (name, start)) in marks.iter().enumerate() {
        let end = marks.get(k + 1).map_or(total_s, |m| m.1);
        t.row(vec![name.clone(), format!("{:.0}", end - start)]);
    }
    t.row(vec!["**whole job**".into(), format!("**{total_s:.0}**")]);
    let md = format!(
        "# The main job\n\n`cargo run --release -p vibrodyn-validation` ran every study in \
         {total_s:.0} s ({:.1} min) on {threads} thread(s), measured by the run that wrote this \
         report:\n\n{}",
        total_s / 60.0,
        t.markdown()
    );
    std::fs::write(out.join("job.md"), md).map_err(|e| e.to_string())
}
