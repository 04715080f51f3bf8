//! The rows of a sweep CSV: the columns, one point's line, and reading a file back with every
//! field checked (a resumed file holds only what a sweep writes).

use super::definition::{in_shard, Definition, PointSpec};
use crate::cli::Shard;
use crate::error::CliError;
use std::collections::BTreeMap;
use std::fs;
use std::path::Path;
use vibrodyn_analysis::{ColumnKind, SteadyState, Warning, STEADY_STATE_COLUMNS};

/// The columns of a point's settings, first in every row (SI units in the names); the varied
/// paths follow them, named by their paths.
pub(crate) const SETTINGS: [&str; 5] = [
    "point",
    "synchronous_speed_rad_s",
    "feed_mass_kg",
    "throw_target",
    "eccentricity_m",
];

/// The columns of the results, after the settings: the measures of a steady state
/// ([`vibrodyn_analysis::STEADY_STATE_COLUMNS`]), then the warnings and the error.
pub(crate) fn results() -> impl Iterator<Item = &'static str> {
    STEADY_STATE_COLUMNS
        .iter()
        .map(|c| c.name)
        .chain(["warnings", "error"])
}

/// The complete rows of a sweep CSV, by point.
pub(crate) struct Rows {
    /// Each row's text (without the line end), by point.
    pub rows: BTreeMap<usize, String>,
    /// Length of the file up to the end of its last complete line, bytes.
    pub valid_len: u64,
    /// True if a partial last line was found (and is to be dropped).
    pub partial: bool,
}

/// Reads and checks the rows of `path` against `definition` and `shard`: the header, the field
/// count, the point ids (in range, in the shard, no duplicates) and each row's synchronous speed.
/// A partial last line is reported in `partial`, not returned.
pub(crate) fn read_rows(
    path: &Path,
    definition: &Definition,
    shard: Option<Shard>,
) -> Result<Rows, String> {
    let bytes = fs::read(path).map_err(|e| e.to_string())?;
    let text = String::from_utf8(bytes).map_err(|_| "the file is not UTF-8 text".to_string())?;
    let complete = match text.rfind('\n') {
        Some(i) => &text[..=i],
        None => "",
    };
    let partial = complete.len() < text.len();
    // Comment lines (the provenance) come before the header.
    let mut lines = complete.lines().skip_while(|l| l.starts_with('#'));
    let header = definition.header();
    match lines.next() {
        Some(h) if h == header => {}
        Some(h) => {
            return Err(format!(
                "its header is not this sweep's:\n  found:    {h}\n  expected: {header}"
            ))
        }
        None => return Err("it has no header line".into()),
    }
    let comments = complete.lines().take_while(|l| l.starts_with('#')).count();
    let mut rows = BTreeMap::new();
    for (n, line) in lines.enumerate() {
        let line_no = n + 2 + comments;
        let mut reader = csv::ReaderBuilder::new()
            .has_headers(false)
            .from_reader(line.as_bytes());
        let record = match reader.records().next() {
            Some(Ok(r)) => r,
            _ => return Err(format!("line {line_no} is not a CSV record")),
        };
        if record.len() != definition.columns.len() {
            return Err(format!(
                "line {line_no} has {} fields, expected {}",
                record.len(),
                definition.columns.len()
            ));
        }
        let point: usize = record[0]
            .parse()
            .map_err(|_| format!("line {line_no}: point `{}` is not a number", &record[0]))?;
        if point >= definition.points {
            return Err(format!(
                "line {line_no}: point {point} is outside the sweep (0..{})",
                definition.points
            ));
        }
        if !in_shard(point, shard) {
            return Err(format!(
                "line {line_no}: point {point} does not belong to this file's shard"
            ));
        }
        let spec = definition.point(point);
        if record[1] != *fmt(spec.synchronous_speed_rad_s) {
            return Err(format!(
                "line {line_no}: point {point} has synchronous speed {} instead of {}",
                &record[1],
                fmt(spec.synchronous_speed_rad_s)
            ));
        }
        check_fields(&record, definition)
            .map_err(|e| format!("line {line_no}: point {point}: {e}"))?;
        if rows.insert(point, line.to_string()).is_some() {
            return Err(format!("line {line_no}: point {point} appears twice"));
        }
    }
    Ok(Rows {
        rows,
        valid_len: complete.len() as u64,
        partial,
    })
}

/// What a field of a row may hold.
#[derive(Debug, Clone, Copy, PartialEq)]
enum FieldKind {
    /// A finite number.
    Number,
    /// A whole number >= 0.
    Count,
    /// `true` or `false`.
    Flag,
    /// Any text (the error message).
    Text,
    /// Warning kinds, space-separated.
    Kinds,
}

/// The columns of a sweep: the settings, the varied paths, the results.
pub(crate) fn columns(varied: &[String]) -> Vec<String> {
    SETTINGS
        .iter()
        .map(|c| c.to_string())
        .chain(varied.iter().cloned())
        .chain(results().map(str::to_string))
        .collect()
}

/// The kind of column `name`.
fn kind(name: &str) -> FieldKind {
    match name {
        "point" => FieldKind::Count,
        "error" => FieldKind::Text,
        "warnings" => FieldKind::Kinds,
        _ => match STEADY_STATE_COLUMNS.iter().find(|c| c.name == name) {
            Some(c) if c.kind == ColumnKind::Count => FieldKind::Count,
            Some(c) if c.kind == ColumnKind::Flag => FieldKind::Flag,
            _ => FieldKind::Number,
        },
    }
}

/// The kinds of warning a row may list (`vibrodyn_analysis::Warning`).
const WARNING_KINDS: [&str; 6] = [
    "not_converged",
    "rotor_stalled",
    "power_balance",
    "throw_missed",
    "coarse_sampling",
    "step_beyond_limit",
];

/// Columns a row of a computed point always fills (the others may be empty: a value the model
/// does not have, such as the slip of a machine without motors).
const REQUIRED: [&str; 7] = [
    "omega_rad_s",
    "foundation_force_N",
    "throw",
    "power_motors_W",
    "windows",
    "converged",
    "simulated_s",
];

/// Checks every field of a row as a sweep writes it: numbers finite, counts whole, `converged`
/// `true` or `false`; a row with an error holds no results, a row without one holds them all.
fn check_fields(record: &csv::StringRecord, definition: &Definition) -> Result<(), String> {
    let columns = &definition.columns;
    let failed = !record.get(columns.len() - 1).unwrap_or("").is_empty();
    let settings = SETTINGS.len() + definition.varied.len();
    for (index, (name, value)) in columns.iter().zip(record.iter()).enumerate() {
        let name = name.as_str();
        let ok = match (kind(name), value) {
            (FieldKind::Text, _) => true,
            (FieldKind::Kinds, v) => v
                .split(' ')
                .all(|k| WARNING_KINDS.contains(&k) || k.is_empty()),
            (_, "") => failed || !REQUIRED.contains(&name),
            (FieldKind::Number, v) => v.parse::<f64>().is_ok_and(f64::is_finite),
            (FieldKind::Count, v) => v.parse::<u64>().is_ok(),
            (FieldKind::Flag, v) => v == "true" || v == "false",
        };
        if !ok {
            let rule = match (kind(name), value) {
                (_, "") => "is empty in a row without an error".to_string(),
                (FieldKind::Number, v) => format!("`{v}` is not a finite number"),
                (FieldKind::Count, v) => format!("`{v}` is not a whole number >= 0"),
                (FieldKind::Kinds, v) => format!(
                    "`{v}` is not a list of warning kinds ({})",
                    WARNING_KINDS.join(", ")
                ),
                (_, v) => format!("`{v}` is not `true` or `false`"),
            };
            return Err(format!("column `{name}`: {rule}"));
        }
        // The point's own settings (and its varied values) are kept in a failed row.
        let result = index >= settings && name != "error";
        if failed && result && !value.is_empty() {
            return Err(format!(
                "column `{name}` holds a result in a row with an error"
            ));
        }
    }
    Ok(())
}

/// Writes `rows` under the header, sorted by point, through a temporary file and a rename.
pub(crate) fn write_sorted(
    path: &Path,
    definition: &Definition,
    rows: &BTreeMap<usize, String>,
    provenance: &vibrodyn_build::Provenance,
) -> Result<(), CliError> {
    let mut text = format!("{}\n{}", csv_comment(provenance), definition.header());
    text.push('\n');
    for row in rows.values() {
        text.push_str(row);
        text.push('\n');
    }
    crate::files::write_atomically(path, text.as_bytes())
}

/// The provenance of a sweep's files: version, commit and model, and instead of the command line
/// (which differs between threads, shards, merges and resumes of the same sweep) a pointer to
/// the definition in the sidecar, which holds every value the command gave; so those files stay
/// identical byte for byte.
pub(crate) fn sweep_provenance(model_hash: &str) -> vibrodyn_build::Provenance {
    vibrodyn_build::Provenance::new(
        model_hash,
        "vibrodyn sweep (its definition, in the .sweep.json sidecar, holds every setting)",
    )
}

/// The provenance line of a sweep CSV.
pub(crate) fn csv_comment(p: &vibrodyn_build::Provenance) -> String {
    p.csv_comment()
}

/// A number exactly (shortest round-trip form), in plain notation for ordinary magnitudes.
fn fmt(v: f64) -> String {
    let a = v.abs();
    if v == 0.0 || !v.is_finite() || (1e-4..1e15).contains(&a) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

fn fmt_opt(v: Option<f64>) -> String {
    v.map(fmt).unwrap_or_default()
}

/// The kinds of `warnings` (`not_converged rotor_stalled ...`), space-separated.
fn warning_kinds(warnings: &[Warning]) -> String {
    warnings
        .iter()
        .map(|w| {
            serde_json::to_value(w)
                .ok()
                .and_then(|v| v.get("kind").and_then(|k| k.as_str()).map(str::to_string))
                .unwrap_or_default()
        })
        .collect::<Vec<_>>()
        .join(" ")
}

/// The CSV line (with its line end) of one point.
pub(crate) fn row(
    id: usize,
    spec: &PointSpec,
    feed_mass_kg: Option<f64>,
    eccentricity_m: Option<f64>,
    outcome: &Result<SteadyState, String>,
) -> Vec<u8> {
    let mut fields = vec![
        id.to_string(),
        fmt(spec.synchronous_speed_rad_s),
        fmt_opt(feed_mass_kg),
        fmt_opt(spec.throw),
        fmt_opt(eccentricity_m),
    ];
    fields.extend(spec.varied.iter().map(|&v| fmt(v)));
    match outcome {
        Ok(s) => {
            fields.extend(STEADY_STATE_COLUMNS.iter().map(|c| {
                let v = (c.value)(s);
                match (c.kind, v) {
                    (_, None) => String::new(),
                    (ColumnKind::Number, Some(v)) => fmt(v),
                    (ColumnKind::Count, Some(v)) => format!("{}", v as u64),
                    (ColumnKind::Flag, Some(v)) => (v != 0.0).to_string(),
                }
            }));
            fields.push(warning_kinds(&s.warnings));
            fields.push(String::new());
        }
        Err(message) => {
            fields.extend(std::iter::repeat_n(String::new(), results().count() - 1));
            fields.push(message.replace(['\n', '\r'], " "));
        }
    }
    let mut w = csv::Writer::from_writer(Vec::new());
    // Writing to memory cannot fail; an empty line would be refused on resume.
    let _ = w.write_record(&fields);
    w.into_inner().unwrap_or_default()
}

/// Field `index` of a CSV row.
pub(crate) fn field(row: &str, index: usize) -> String {
    csv::ReaderBuilder::new()
        .has_headers(false)
        .from_reader(row.as_bytes())
        .records()
        .next()
        .and_then(|r| r.ok())
        .and_then(|r| r.get(index).map(str::to_string))
        .unwrap_or_default()
}

/// Counts of a sweep's rows.
#[derive(Debug, Clone, Default, PartialEq)]
pub(crate) struct Tally {
    /// Points that failed (an error).
    pub failed: usize,
    /// Points that did not converge.
    pub unconverged: usize,
    /// Points with at least one warning.
    pub warned: usize,
    /// The warning kinds that occur.
    pub kinds: Vec<String>,
}

impl Tally {
    /// `F failed, U not converged, W with warnings`.
    pub(crate) fn summary(&self) -> String {
        format!(
            "{} failed, {} not converged, {} with warnings",
            self.failed, self.unconverged, self.warned
        )
    }
}

/// The counts of `rows`.
pub(crate) fn tally(rows: &BTreeMap<usize, String>, definition: &Definition) -> Tally {
    let col = |name: &str| {
        definition
            .columns
            .iter()
            .position(|c| c == name)
            .unwrap_or(0)
    };
    let (error, converged, warnings) = (col("error"), col("converged"), col("warnings"));
    let mut t = Tally::default();
    for r in rows.values() {
        t.failed += usize::from(!field(r, error).is_empty());
        t.unconverged += usize::from(field(r, converged) == "false");
        let kinds = field(r, warnings);
        t.warned += usize::from(!kinds.is_empty());
        for k in kinds.split(' ').filter(|k| !k.is_empty()) {
            if !t.kinds.iter().any(|x| x == k) {
                t.kinds.push(k.to_string());
            }
        }
    }
    t
}
