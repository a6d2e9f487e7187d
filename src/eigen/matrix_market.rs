//! Matrix Market export and import of the symmetric system matrices (K, M of
//! [`SystemMatrices`](crate::fe::SystemMatrices), free equations), for comparisons with other
//! eigensolvers (`examples/python/eigsh_ref.py` reads them with `scipy.io.mmread`).
//!
//! Format written (NIST Matrix Market exchange format, coordinate storage):
//!
//! ```text
//! %%MatrixMarket matrix coordinate real symmetric
//! % optional comment lines
//! <rows> <columns> <entries>
//! <i> <j> <value>            one line per stored entry of the lower triangle (i ≥ j)
//! ```
//!
//! Indices are 1-based; entries are written column by column, rows ascending within a
//! column; values in `{:.16e}` (17 significant digits, enough to round-trip every `f64`
//! exactly). Only the lower triangle of a symmetric matrix is stored: the reader mirrors each
//! off-diagonal entry. Explicitly stored zeros of the pattern (M has them where only K has
//! a contribution) are written too, so a round trip keeps the sparsity pattern.
//!
//! [`read_symmetric`] also reads `general` coordinate files (all entries given) and sums
//! repeated entries; `pattern`, `complex`, `integer` and `array` files are refused with an
//! error.

use std::fmt;
use std::fs::File;
use std::io::{BufRead, BufReader, BufWriter, Write};
use std::path::{Path, PathBuf};

use faer::sparse::{SparseColMat, Triplet};

/// Why reading or writing a Matrix Market file failed.
#[derive(Debug)]
pub enum MatrixMarketError {
    /// Opening, reading or writing the file failed.
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The file is not a supported Matrix Market matrix.
    Format {
        /// The file.
        path: PathBuf,
        /// 1-based line number (0: the file as a whole).
        line: usize,
        /// What is wrong.
        detail: String,
    },
    /// The matrix to write is not square.
    NotSquare {
        /// Rows.
        rows: usize,
        /// Columns.
        columns: usize,
    },
}

impl fmt::Display for MatrixMarketError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            MatrixMarketError::Io { path, source } => write!(f, "{}: {source}", path.display()),
            MatrixMarketError::Format { path, line, detail } => {
                write!(f, "{}, line {line}: {detail}", path.display())
            }
            MatrixMarketError::NotSquare { rows, columns } => write!(
                f,
                "a symmetric Matrix Market file needs a square matrix, got {rows} × {columns}"
            ),
        }
    }
}

impl std::error::Error for MatrixMarketError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            MatrixMarketError::Io { source, .. } => Some(source),
            _ => None,
        }
    }
}

/// Writes the lower triangle of the symmetric `matrix` (stored in full or as its lower
/// triangle; entries above the diagonal are ignored) to `path` as
/// `%%MatrixMarket matrix coordinate real symmetric`, with `comment` (may be empty, may span
/// lines) as `%` lines after the header.
pub fn write_symmetric(
    path: &Path,
    matrix: &SparseColMat<usize, f64>,
    comment: &str,
) -> Result<(), MatrixMarketError> {
    let (rows, columns) = (matrix.nrows(), matrix.ncols());
    if rows != columns {
        return Err(MatrixMarketError::NotSquare { rows, columns });
    }
    let io = |source| MatrixMarketError::Io {
        path: path.to_path_buf(),
        source,
    };
    let (col_ptr, row_idx, values) = (
        matrix.symbolic().col_ptr(),
        matrix.symbolic().row_idx(),
        matrix.val(),
    );
    let entries = (0..columns)
        .map(|j| {
            (col_ptr[j]..col_ptr[j + 1])
                .filter(|&p| row_idx[p] >= j)
                .count()
        })
        .sum::<usize>();
    let mut out = BufWriter::with_capacity(1 << 20, File::create(path).map_err(io)?);
    writeln!(out, "%%MatrixMarket matrix coordinate real symmetric").map_err(io)?;
    for line in comment.lines() {
        writeln!(out, "% {line}").map_err(io)?;
    }
    writeln!(out, "{rows} {columns} {entries}").map_err(io)?;
    for j in 0..columns {
        let mut column: Vec<(usize, f64)> = (col_ptr[j]..col_ptr[j + 1])
            .filter(|&p| row_idx[p] >= j)
            .map(|p| (row_idx[p], values[p]))
            .collect();
        column.sort_by_key(|&(i, _)| i);
        for (i, v) in column {
            writeln!(out, "{} {} {v:.16e}", i + 1, j + 1).map_err(io)?;
        }
    }
    out.flush().map_err(io)
}

/// Reads a real coordinate Matrix Market file (`symmetric`: lower triangle, mirrored; or
/// `general`) into a column-compressed matrix with both triangles stored.
pub fn read_symmetric(path: &Path) -> Result<SparseColMat<usize, f64>, MatrixMarketError> {
    let io = |source| MatrixMarketError::Io {
        path: path.to_path_buf(),
        source,
    };
    let format = |line: usize, detail: String| MatrixMarketError::Format {
        path: path.to_path_buf(),
        line,
        detail,
    };
    let reader = BufReader::with_capacity(1 << 20, File::open(path).map_err(io)?);
    let mut lines = reader.lines().enumerate();
    let header = match lines.next() {
        Some((_, line)) => line.map_err(io)?,
        None => return Err(format(0, "empty file".into())),
    };
    let words: Vec<String> = header
        .split_whitespace()
        .map(|w| w.to_ascii_lowercase())
        .collect();
    if words.len() != 5 || words[0] != "%%matrixmarket" || words[1] != "matrix" {
        return Err(format(
            1,
            format!("not a Matrix Market matrix header: {header:?}"),
        ));
    }
    if words[2] != "coordinate" || words[3] != "real" {
        return Err(format(
            1,
            format!(
                "only `coordinate real` matrices are supported, got `{} {}`",
                words[2], words[3]
            ),
        ));
    }
    let symmetric = match words[4].as_str() {
        "symmetric" => true,
        "general" => false,
        other => {
            return Err(format(
                1,
                format!("only `symmetric` or `general` storage is supported, got `{other}`"),
            ))
        }
    };
    let mut size: Option<(usize, usize, usize)> = None;
    let mut triplets: Vec<Triplet<usize, usize, f64>> = Vec::new();
    let mut read = 0usize;
    for (index, line) in lines {
        let number = index + 1;
        let line = line.map_err(io)?;
        let text = line.trim();
        if text.is_empty() || text.starts_with('%') {
            continue;
        }
        let fields: Vec<&str> = text.split_whitespace().collect();
        let parse_index = |s: &str| {
            s.parse::<usize>()
                .map_err(|e| format(number, format!("bad integer {s:?}: {e}")))
        };
        match size {
            None => {
                if fields.len() != 3 {
                    return Err(format(
                        number,
                        format!("expected `rows columns entries`, got {text:?}"),
                    ));
                }
                let (r, c, e) = (
                    parse_index(fields[0])?,
                    parse_index(fields[1])?,
                    parse_index(fields[2])?,
                );
                if symmetric && r != c {
                    return Err(format(
                        number,
                        format!("a symmetric matrix must be square, got {r} × {c}"),
                    ));
                }
                triplets.reserve(if symmetric { 2 * e } else { e });
                size = Some((r, c, e));
            }
            Some((rows, columns, entries)) => {
                if fields.len() != 3 {
                    return Err(format(
                        number,
                        format!("expected `row column value`, got {text:?}"),
                    ));
                }
                let (i, j) = (parse_index(fields[0])?, parse_index(fields[1])?);
                let value: f64 = fields[2]
                    .parse()
                    .map_err(|e| format(number, format!("bad value {:?}: {e}", fields[2])))?;
                if i == 0 || j == 0 || i > rows || j > columns {
                    return Err(format(
                        number,
                        format!("entry ({i}, {j}) outside the {rows} × {columns} matrix"),
                    ));
                }
                if symmetric && i < j {
                    return Err(format(
                        number,
                        format!("entry ({i}, {j}) above the diagonal of a symmetric file"),
                    ));
                }
                read += 1;
                if read > entries {
                    return Err(format(
                        number,
                        format!("more entries than the {entries} announced"),
                    ));
                }
                triplets.push(Triplet::new(i - 1, j - 1, value));
                if symmetric && i != j {
                    triplets.push(Triplet::new(j - 1, i - 1, value));
                }
            }
        }
    }
    let Some((rows, columns, entries)) = size else {
        return Err(format(0, "no size line".into()));
    };
    if read != entries {
        return Err(format(
            0,
            format!("{read} entries found, {entries} announced"),
        ));
    }
    SparseColMat::try_new_from_triplets(rows, columns, &triplets)
        .map_err(|e| format(0, format!("could not build the sparse matrix: {e:?}")))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn temp_path(name: &str) -> PathBuf {
        std::env::temp_dir().join(format!("corrugation-mm-{}-{name}.mtx", std::process::id()))
    }

    /// A symmetric 5 × 5 matrix with an explicit zero, awkward values and both triangles
    /// stored.
    fn sample() -> SparseColMat<usize, f64> {
        let lower = [
            (0, 0, 4.0),
            (1, 0, -1.0 / 3.0),
            (1, 1, 1e-300),
            (2, 2, std::f64::consts::PI * 1e12),
            (3, 1, 0.0),
            (4, 0, -2.5e-7),
            (4, 4, 7.0),
            (3, 3, 1.0 + f64::EPSILON),
        ];
        let mut t = Vec::new();
        for &(i, j, v) in &lower {
            t.push(Triplet::new(i, j, v));
            if i != j {
                t.push(Triplet::new(j, i, v));
            }
        }
        SparseColMat::try_new_from_triplets(5, 5, &t).unwrap()
    }

    #[test]
    fn round_trip_is_exact_and_keeps_the_pattern() {
        let a = sample();
        let path = temp_path("round-trip");
        write_symmetric(&path, &a, "test matrix\nsecond comment line").unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(text.starts_with("%%MatrixMarket matrix coordinate real symmetric\n% test matrix\n% second comment line\n5 5 8\n"), "{text}");
        let b = read_symmetric(&path).unwrap();
        let _ = std::fs::remove_file(&path);
        assert_eq!(a.symbolic().col_ptr(), b.symbolic().col_ptr());
        assert_eq!(a.symbolic().row_idx(), b.symbolic().row_idx());
        for (x, y) in a.val().iter().zip(b.val()) {
            assert_eq!(x.to_bits(), y.to_bits(), "{x} vs {y}");
        }
    }

    #[test]
    fn errors_instead_of_panics() {
        let missing = std::env::temp_dir().join("corrugation-mm-no-such-dir/x.mtx");
        assert!(matches!(
            write_symmetric(&missing, &sample(), ""),
            Err(MatrixMarketError::Io { .. })
        ));
        assert!(matches!(
            read_symmetric(&missing),
            Err(MatrixMarketError::Io { .. })
        ));
        let cases = [
            ("not-mm", "hello\n1 1 1\n1 1 1\n"),
            (
                "pattern",
                "%%MatrixMarket matrix coordinate pattern symmetric\n1 1 1\n1 1\n",
            ),
            (
                "upper",
                "%%MatrixMarket matrix coordinate real symmetric\n2 2 1\n1 2 1.0\n",
            ),
            (
                "short",
                "%%MatrixMarket matrix coordinate real symmetric\n2 2 2\n1 1 1.0\n",
            ),
            (
                "outside",
                "%%MatrixMarket matrix coordinate real symmetric\n2 2 1\n3 1 1.0\n",
            ),
            (
                "value",
                "%%MatrixMarket matrix coordinate real symmetric\n2 2 1\n1 1 x\n",
            ),
        ];
        for (name, text) in cases {
            let path = temp_path(name);
            std::fs::write(&path, text).unwrap();
            let result = read_symmetric(&path);
            let _ = std::fs::remove_file(&path);
            assert!(
                matches!(result, Err(MatrixMarketError::Format { .. })),
                "{name}: {result:?}"
            );
        }
        let rect =
            SparseColMat::<usize, f64>::try_new_from_triplets(2, 3, &[Triplet::new(0, 0, 1.0)])
                .unwrap();
        assert!(matches!(
            write_symmetric(&temp_path("rect"), &rect, ""),
            Err(MatrixMarketError::NotSquare { .. })
        ));
    }

    #[test]
    fn general_files_are_read() {
        let path = temp_path("general");
        std::fs::write(
            &path,
            "%%MatrixMarket matrix coordinate real general\n% c\n2 2 3\n1 1 2.0\n2 1 -1.0\n1 2 -1.0\n",
        )
        .unwrap();
        let a = read_symmetric(&path).unwrap();
        let _ = std::fs::remove_file(&path);
        assert_eq!(a.compute_nnz(), 3);
    }
}
