//! The CSV of a study (`sweep`, `route`): one row per point, written and flushed as points
//! finish, resumable. A study is anything that implements [`CsvStudy`]: its rows, their key
//! columns, a fingerprint and an execution; [`run_to_csv`] does the rest for both commands.
//!
//! * Sweep header: the input columns (parameter names with units) in the order given, then
//!   [`super::RESULT_COLUMNS`], [`super::OPERATING_POINT_COLUMNS`], with `from_curve`
//!   [`super::CURVING_COLUMNS`], and `error` (the route's: [`crate::route`]).
//! * Resume: an existing file is read; its header must be this study's, and the fingerprint
//!   next to it (`FILE.sweep.json` / `FILE.route.json`: parameters and values or the route's
//!   rows, configuration, vehicle) must match, else the study stops with an error — rows of
//!   two studies are never mixed; rows without a fingerprint are never resumed. Its complete rows
//!   are kept (a partial last line, from a kill in mid-write, is dropped), the missing points
//!   are computed and appended, and at the end the file is rewritten in sweep order: an
//!   interrupted and resumed sweep gives the same bytes as an uninterrupted one.
//! * One writer per file: the run holds an exclusive lock on `FILE.lock` ([`lock_path`]) from
//!   start to end, and a second `sweep` or `route` on the same file stops at once with an
//!   error instead of mixing or replacing rows; temporary files have names unique to the
//!   process.
//! * Numbers are written in Rust's shortest round-trip form (same value, same text). The values
//!   themselves are reproducible for the same thread count: the parallel linear algebra (faer)
//!   splits its sums by the number of threads, so another `jobs` changes the last digits. The
//!   fingerprint file records the thread count, and a resume with another one warns.

use std::collections::HashMap;
use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::Instant;

use serde::Serialize;

use super::{fmt_value, ExecutionStats, PointOutcome, Sweep};
use crate::error::{Error, Result};

/// A study whose rows [`run_to_csv`] writes: rows identified by their leading key columns,
/// computed in any order, written in row order at the end.
pub trait CsvStudy: Sync {
    /// `sweep` or `route`: the progress lines' prefix and the fingerprint file's suffix.
    fn kind(&self) -> &'static str;
    /// What a row is, plural (`points`, `curves`), for the progress lines.
    fn unit(&self) -> &'static str;
    /// Number of rows.
    fn rows(&self) -> usize;
    /// The CSV header.
    fn header(&self) -> Vec<String>;
    /// How many leading columns identify a row.
    fn key_columns(&self) -> usize;
    /// The key fields of row `index` (as written in the CSV).
    fn key_fields(&self, index: usize) -> Vec<String>;
    /// Everything that defines the rows, as JSON: two runs with the same fingerprint write the
    /// same rows.
    fn fingerprint(&self) -> String;
    /// Row `index` in words, for the summary.
    fn describe_row(&self, index: usize) -> String;
    /// Checks the study before anything is written.
    fn validate(&self) -> Result<()>;
    /// Resolves and analyses the rows not `done` in the current rayon pool: `planned` hears the
    /// number of models to build before the first analysis, `on_row` each row's index and
    /// full CSV fields as it finishes, from any thread.
    fn execute(
        &self,
        done: &[bool],
        planned: &mut dyn FnMut(usize),
        on_row: &(dyn Fn(usize, Vec<String>) + Sync),
    ) -> Result<ExecutionStats>;
}

impl CsvStudy for Sweep {
    fn kind(&self) -> &'static str {
        "sweep"
    }
    fn unit(&self) -> &'static str {
        "points"
    }
    fn rows(&self) -> usize {
        self.len()
    }
    fn header(&self) -> Vec<String> {
        Sweep::header(self)
    }
    fn key_columns(&self) -> usize {
        self.params.len()
    }
    fn key_fields(&self, index: usize) -> Vec<String> {
        self.point_values(index)
            .into_iter()
            .map(fmt_value)
            .collect()
    }
    fn fingerprint(&self) -> String {
        Sweep::fingerprint(self)
    }
    fn describe_row(&self, index: usize) -> String {
        self.describe(&self.point_values(index))
    }
    fn validate(&self) -> Result<()> {
        Sweep::validate(self)
    }
    fn execute(
        &self,
        done: &[bool],
        planned: &mut dyn FnMut(usize),
        on_row: &(dyn Fn(usize, Vec<String>) + Sync),
    ) -> Result<ExecutionStats> {
        let plan = self.plan()?;
        planned(plan.builds_needed(done));
        let row = |outcome: &PointOutcome, _: Option<&crate::stability::StabilityReport>| {
            let mut fields: Vec<String> = outcome.values.iter().copied().map(fmt_value).collect();
            fields.extend(outcome.fields(self.from_curve));
            on_row(outcome.index, fields);
        };
        Ok(plan.execute(done, &row))
    }
}

/// What a CSV sweep did.
#[derive(Debug, Clone, Serialize)]
pub struct CsvSummary {
    /// The CSV file.
    pub out: PathBuf,
    /// The fingerprint file beside it.
    pub fingerprint_file: PathBuf,
    /// Points in the sweep.
    pub points: usize,
    /// Points found finished in the existing file.
    pub resumed: usize,
    /// Points computed now.
    pub computed: usize,
    /// Points without a result (the `error` column says why), in the whole file.
    pub failed: usize,
    /// Models prepared now.
    pub model_builds: usize,
    /// Points with at least one unstable mode, in the whole file.
    pub unstable_points: usize,
    /// Least damping ratio over the file, and the point where it occurs.
    pub least_damping_ratio: Option<f64>,
    /// `name=value, …` of that point.
    pub least_damping_at: Option<String>,
    /// Threads.
    pub jobs: usize,
    /// Wall-clock seconds of this run.
    pub seconds: f64,
    /// The CSV columns.
    pub columns: Vec<String>,
    /// Every row's fields, in row order (not in the JSON summary).
    #[serde(skip)]
    pub rows: Vec<Vec<String>>,
}

/// One CSV line (with its newline) of `fields`.
pub fn csv_line<S: AsRef<str>>(fields: &[S]) -> String {
    let mut writer = csv::WriterBuilder::new()
        .terminator(csv::Terminator::Any(b'\n'))
        .from_writer(Vec::new());
    writer
        .write_record(fields.iter().map(|f| f.as_ref()))
        .expect("writing to memory");
    String::from_utf8(writer.into_inner().expect("writing to memory")).expect("UTF-8 fields")
}

fn parse_line(line: &str) -> Option<Vec<String>> {
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .from_reader(line.as_bytes());
    let record = reader.records().next()?.ok()?;
    Some(record.iter().map(str::to_string).collect())
}

/// The fingerprint file of `out` for a study of `kind`: `out` with `.sweep.json` (or
/// `.route.json`) appended.
pub fn fingerprint_path(out: &Path, kind: &str) -> PathBuf {
    let mut name = out.as_os_str().to_os_string();
    name.push(format!(".{kind}.json"));
    PathBuf::from(name)
}

/// The lock file of `out`: `out` with `.lock` appended. It is never removed (removing a lock
/// file races with a process that has just opened it); it holds no data.
pub fn lock_path(out: &Path) -> PathBuf {
    let mut name = out.as_os_str().to_os_string();
    name.push(".lock");
    PathBuf::from(name)
}

/// Takes the exclusive lock of `out` for as long as the returned file lives (an advisory
/// `flock` on [`lock_path`], released by the kernel when the process ends, however it ends).
/// The lock is on a file of its own because the CSV itself is replaced by a rename.
fn lock_output(out: &Path, kind: &str) -> Result<std::fs::File> {
    let path = lock_path(out);
    let file = std::fs::OpenOptions::new()
        .create(true)
        .truncate(false)
        .write(true)
        .open(&path)
        .map_err(Error::io("create the lock file", &path))?;
    match file.try_lock() {
        Ok(()) => Ok(file),
        Err(std::fs::TryLockError::WouldBlock) => Err(Error::InvalidInput(format!(
            "{} is being written by another {kind} (it holds {}): wait for it to finish, or use another --out",
            out.display(),
            path.display()
        ))),
        Err(std::fs::TryLockError::Error(e)) => Err(Error::io("lock", path)(e)),
    }
}

/// Writes `text` to `path` through a temporary file unique to this process and call, renamed
/// into place.
fn write_atomically(path: &Path, text: &str) -> Result<()> {
    static COUNTER: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
    let count = COUNTER.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let mut tmp = path.as_os_str().to_os_string();
    tmp.push(format!(".{}.{count}.tmp", std::process::id()));
    let tmp = PathBuf::from(tmp);
    std::fs::write(&tmp, text).map_err(Error::io("write", &tmp))?;
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        Error::io("write", path)(e)
    })
}

/// Complete rows of an existing `out`, by point index.
fn existing_rows<S: CsvStudy>(
    sweep: &S,
    out: &Path,
    header_line: &str,
    threads: &mut Option<usize>,
) -> Result<Vec<Option<String>>> {
    let n = sweep.rows();
    let kind = sweep.kind();
    let mut rows = vec![None; n];
    let text = match std::fs::read(out) {
        Ok(bytes) => String::from_utf8(bytes).map_err(|_| {
            Error::InvalidInput(format!(
                "{} exists and is not a {kind} CSV (not UTF-8): use another --out or delete it",
                out.display()
            ))
        })?,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(rows),
        Err(e) => return Err(Error::io("read", out)(e)),
    };
    if text.is_empty() {
        return Ok(rows);
    }
    // Only newline-terminated lines are complete.
    let complete = match text.rfind('\n') {
        Some(end) => &text[..=end],
        None => "",
    };
    let mut lines = complete.split_inclusive('\n');
    match lines.next() {
        Some(first) if first == header_line => {}
        None if header_line.starts_with(&text) => return Ok(rows),
        _ => {
            let found = text.lines().next().unwrap_or("");
            return Err(Error::InvalidInput(format!(
                "{} exists with another header ('{}…'): it holds a different {kind}; use another --out or delete it",
                out.display(),
                found.chars().take(60).collect::<String>()
            )));
        }
    }
    let fingerprint = fingerprint_path(out, kind);
    let has_rows = complete.len() > header_line.len();
    if has_rows {
        let saved = std::fs::read_to_string(&fingerprint).map_err(|_| {
            Error::InvalidInput(format!(
                "{} holds rows but its fingerprint {} is missing: nothing says which {kind} wrote them, so they are not resumed; delete the CSV or use another --out",
                out.display(),
                fingerprint.display()
            ))
        })?;
        {
            let mut saved: serde_json::Value =
                serde_json::from_str(&saved).unwrap_or(serde_json::Value::Null);
            *threads = saved
                .as_object_mut()
                .and_then(|o| o.remove("threads"))
                .and_then(|t| t.as_u64())
                .map(|t| t as usize);
            let expected: serde_json::Value =
                serde_json::from_str(&sweep.fingerprint()).expect("fingerprints are JSON");
            if saved != expected {
                return Err(Error::InvalidInput(format!(
                    "{} was written by a different {kind} (rows, parameter values, configuration or vehicle differ from {}): use another --out or delete both files",
                    out.display(),
                    fingerprint.display()
                )));
            }
        }
    }
    let inputs = sweep.key_columns();
    let columns = sweep.header().len();
    let key = |fields: &[String]| fields[..inputs].join("\u{1f}");
    let index_of: HashMap<String, usize> = (0..n).map(|i| (key(&sweep.key_fields(i)), i)).collect();
    for line in lines {
        let Some(fields) = parse_line(line) else {
            continue;
        };
        if fields.len() != columns {
            continue;
        }
        match index_of.get(&key(&fields)) {
            Some(&i) => {
                if rows[i].is_none() {
                    rows[i] = Some(line.to_string());
                }
            }
            None => {
                return Err(Error::InvalidInput(format!(
                    "{} holds a row ({}) that is not a point of this {kind}: use another --out or delete it",
                    out.display(),
                    fields[..inputs].join(",")
                )))
            }
        }
    }
    Ok(rows)
}

fn duration(seconds: f64) -> String {
    if seconds < 90.0 {
        format!("{seconds:.0} s")
    } else if seconds < 90.0 * 60.0 {
        format!("{:.0} min", seconds / 60.0)
    } else {
        format!("{:.1} h", seconds / 3600.0)
    }
}

struct Writer {
    file: std::fs::File,
    rows: Vec<Option<String>>,
    computed: usize,
    error: Option<Error>,
    last_report: Instant,
}

/// Runs the study `sweep` into the CSV `out` with `jobs` threads, resuming from what `out`
/// holds; `progress` prints a progress line on stderr.
pub fn run_to_csv<S: CsvStudy>(
    sweep: &S,
    out: &Path,
    jobs: usize,
    progress: bool,
) -> Result<CsvSummary> {
    let started = Instant::now();
    sweep.validate()?;
    if jobs == 0 {
        return Err(Error::InvalidInput("--jobs must be at least 1".into()));
    }
    let _lock = lock_output(out, sweep.kind())?;
    let header = sweep.header();
    let header_line = csv_line(&header);
    let mut threads_before = None;
    let rows = existing_rows(sweep, out, &header_line, &mut threads_before)?;
    let done: Vec<bool> = rows.iter().map(Option::is_some).collect();
    let resumed = done.iter().filter(|&&d| d).count();
    let n = sweep.rows();
    let (kind, unit) = (sweep.kind(), sweep.unit());
    // Start from a clean file: the header and the complete rows found.
    let mut text = header_line.clone();
    for row in rows.iter().flatten() {
        text.push_str(row);
    }
    write_atomically(out, &text)?;
    let fingerprint = fingerprint_path(out, kind);
    let mut stamp: serde_json::Value =
        serde_json::from_str(&sweep.fingerprint()).expect("fingerprints are JSON");
    stamp["threads"] = jobs.into();
    std::fs::write(
        &fingerprint,
        serde_json::to_string_pretty(&stamp).expect("JSON") + "\n",
    )
    .map_err(Error::io("write", &fingerprint))?;
    let file = std::fs::OpenOptions::new()
        .append(true)
        .open(out)
        .map_err(Error::io("open", out))?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .build()
        .map_err(|e| Error::ResourceLimit(format!("cannot start {jobs} threads: {e}")))?;
    let terminal = std::io::stderr().is_terminal();
    let todo = n - resumed;
    let writer = Mutex::new(Writer {
        file,
        rows,
        computed: 0,
        error: None,
        last_report: Instant::now(),
    });
    let stats = pool.install(|| -> Result<ExecutionStats> {
        if let (Some(before), true) = (threads_before, resumed > 0 && todo > 0) {
            if before != jobs && progress {
                eprintln!("{kind}: warning: resuming with {jobs} thread(s) a file started with {before}: the parallel linear algebra splits its sums by the thread count, so the new rows may differ from an uninterrupted run in the last digits (use --jobs {before} for identical bytes)");
            }
        }
        let mut planned = |builds: usize| {
            if progress && todo > 0 {
                eprintln!(
                    "{kind}: {n} {unit} ({resumed} already in {}), {builds} model(s) to build, {jobs} thread(s)",
                    out.display(),
                );
            }
        };
        let computing = Instant::now();
        let on_row = |index: usize, fields: Vec<String>| {
            let line = csv_line(&fields);
            let mut w = writer.lock().expect("sweep writer");
            if w.error.is_none() {
                if let Err(e) = w
                    .file
                    .write_all(line.as_bytes())
                    .and_then(|_| w.file.flush())
                {
                    w.error = Some(Error::io("write", out)(e));
                }
            }
            w.rows[index] = Some(line);
            w.computed += 1;
            let count = w.computed;
            if progress && (terminal || count == todo || w.last_report.elapsed().as_secs_f64() > 10.0)
            {
                w.last_report = Instant::now();
                let per_point = computing.elapsed().as_secs_f64() / count as f64;
                let line = format!(
                    "{kind}: {}/{n} {unit}, {per_point:.2} s/{}, ETA {}",
                    resumed + count,
                    unit.trim_end_matches('s'),
                    duration(per_point * (todo - count) as f64)
                );
                if terminal {
                    eprint!("\r{line}   ");
                    if count == todo {
                        eprintln!();
                    }
                } else {
                    eprintln!("{line}");
                }
                let _ = std::io::stderr().flush();
            }
        };
        sweep.execute(&done, &mut planned, &on_row)
    })?;
    let w = writer.into_inner().expect("sweep writer");
    if let Some(e) = w.error {
        return Err(e);
    }
    let mut text = header_line;
    let column = |name: &str| header.iter().position(|h| h == name).expect("column");
    let (c_unstable, c_min, c_error) = (
        column("n_unstable"),
        column("min_damping_ratio"),
        column(super::ERROR_COLUMN),
    );
    let (mut failed, mut unstable, mut least): (usize, usize, Option<(f64, usize)>) = (0, 0, None);
    let mut all_fields = Vec::with_capacity(n);
    for (i, row) in w.rows.iter().enumerate() {
        let row = row.as_ref().ok_or_else(|| {
            Error::Internal(format!(
                "internal error: point {i} of the {kind} has no row"
            ))
        })?;
        text.push_str(row);
        let fields = parse_line(row).unwrap_or_default();
        if fields.get(c_error).is_some_and(|e| !e.is_empty()) {
            failed += 1;
        }
        if fields
            .get(c_unstable)
            .and_then(|v| v.parse::<usize>().ok())
            .is_some_and(|k| k > 0)
        {
            unstable += 1;
        }
        if let Some(xi) = fields.get(c_min).and_then(|v| v.parse::<f64>().ok()) {
            if least.is_none_or(|(l, _)| xi < l) {
                least = Some((xi, i));
            }
        }
        all_fields.push(fields);
    }
    write_atomically(out, &text)?;
    Ok(CsvSummary {
        out: out.to_path_buf(),
        fingerprint_file: fingerprint,
        points: n,
        resumed,
        computed: stats.computed,
        failed,
        model_builds: stats.model_builds,
        unstable_points: unstable,
        least_damping_ratio: least.map(|l| l.0),
        least_damping_at: least.map(|(_, i)| sweep.describe_row(i)),
        jobs,
        seconds: started.elapsed().as_secs_f64(),
        columns: header,
        rows: all_fields,
    })
}
