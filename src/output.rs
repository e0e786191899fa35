//! Writing results to files, in the format the file's extension names: `.csv`, `.json`, `.npy`,
//! `.npz` (NumPy's own formats) and `.parquet` (Apache Parquet, with the `parquet` feature).
//!
//! A trajectory ([`write_trajectory`]):
//! - `.csv`: a header `t,<states>,<outputs>`, one row per sample, every number as Rust prints it
//!   shortest (it reads back exactly);
//! - `.json`: [`Trajectory::to_json`]'s document (status, message, names, `t`, `x`, outputs,
//!   work counters, timings);
//! - `.npy`: the states alone, in SciPy's `solve_ivp` layout `y`: `n_states × n_t`, float64;
//! - `.npz`: `t` (`n_t`), `y` (`n_states × n_t`), one array per output (named after it),
//!   `state_names` and `status` (`"ok"` or the failure message) as Unicode arrays, so
//!   `np.load(path, allow_pickle=False)` reads every entry;
//! - `.parquet`: one float64 column per quantity, `t` first, then the states and the outputs;
//!   the status and failure message in the file's key-value metadata (`sinew.status`,
//!   `sinew.message`).
//!
//! A table of named columns ([`write_table`], for sweeps): `.csv`, `.json` (an object of arrays),
//! `.npz` (one array per column) or `.parquet`. Any other extension is
//! [`OutputError::Unsupported`], which names the supported ones; check it with [`Format::of`]
//! before the work whose results will be written.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use crate::trajectory::Trajectory;

/// A file format, named by the file's extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// `.csv`: comma-separated, a header row of names.
    Csv,
    /// `.json`.
    Json,
    /// `.npy`: one NumPy array.
    Npy,
    /// `.npz`: a zip archive of NumPy arrays.
    Npz,
    /// `.parquet`: Apache Parquet (with the `parquet` feature).
    Parquet,
}

/// Everything that can go wrong writing a result file.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// The extension names no format this writer supports.
    #[error("cannot write `{}`: unsupported extension; supported: {supported}", path.display())]
    Unsupported {
        /// The file.
        path: PathBuf,
        /// The supported extensions, for this kind of result.
        supported: &'static str,
    },
    /// Two columns of the file would have the same name.
    #[error("cannot write `{}`: two columns are named `{name}`", path.display())]
    DuplicateColumn {
        /// The file.
        path: PathBuf,
        /// The repeated name.
        name: String,
    },
    /// The operating system refused the file.
    #[error("cannot write `{}`: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// The archive or Parquet writer failed.
    #[error("cannot write `{}`: {message}", path.display())]
    Encode {
        /// The file.
        path: PathBuf,
        /// What the encoder said.
        message: String,
    },
}

/// The extensions [`write_trajectory`] supports.
#[cfg(feature = "parquet")]
pub const TRAJECTORY_FORMATS: &str = ".csv, .json, .npy, .npz, .parquet";
/// The extensions [`write_trajectory`] supports.
#[cfg(not(feature = "parquet"))]
pub const TRAJECTORY_FORMATS: &str =
    ".csv, .json, .npy, .npz (.parquet needs the `parquet` feature)";
/// The extensions [`write_table`] supports.
#[cfg(feature = "parquet")]
pub const TABLE_FORMATS: &str = ".csv, .json, .npz, .parquet";
/// The extensions [`write_table`] supports.
#[cfg(not(feature = "parquet"))]
pub const TABLE_FORMATS: &str = ".csv, .json, .npz (.parquet needs the `parquet` feature)";

impl Format {
    /// The format of `path`'s extension (any letter case) among those of a trajectory.
    pub fn of(path: &Path) -> Result<Format, OutputError> {
        Self::among(path, TRAJECTORY_FORMATS, true)
    }

    /// The format of `path`'s extension among those of a table ([`write_table`]).
    pub fn of_table(path: &Path) -> Result<Format, OutputError> {
        Self::among(path, TABLE_FORMATS, false)
    }

    fn among(path: &Path, supported: &'static str, npy: bool) -> Result<Format, OutputError> {
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        let f = match ext.as_deref() {
            Some("csv") => Some(Format::Csv),
            Some("json") => Some(Format::Json),
            Some("npy") if npy => Some(Format::Npy),
            Some("npz") => Some(Format::Npz),
            #[cfg(feature = "parquet")]
            Some("parquet") => Some(Format::Parquet),
            _ => None,
        };
        f.ok_or_else(|| OutputError::Unsupported {
            path: path.to_owned(),
            supported,
        })
    }
}

fn io(path: &Path) -> impl Fn(std::io::Error) -> OutputError + '_ {
    move |source| OutputError::Io {
        path: path.to_owned(),
        source,
    }
}

fn create(path: &Path) -> Result<BufWriter<File>, OutputError> {
    File::create(path).map(BufWriter::new).map_err(io(path))
}

fn unique<'a>(path: &Path, names: impl IntoIterator<Item = &'a str>) -> Result<(), OutputError> {
    let mut seen = std::collections::HashSet::new();
    for n in names {
        if !seen.insert(n) {
            return Err(OutputError::DuplicateColumn {
                path: path.to_owned(),
                name: n.to_owned(),
            });
        }
    }
    Ok(())
}

/// Writes `traj` to `path` in the format of its extension (see the module docs).
pub fn write_trajectory(path: &Path, traj: &Trajectory) -> Result<(), OutputError> {
    let format = Format::of(path)?;
    let n_t = traj.t.len();
    let n = traj.state_names.len();
    match format {
        Format::Csv => {
            unique(path, columns(traj).map(|(k, _)| k))?;
            let mut w = create(path)?;
            traj.write_csv(&mut w).map_err(io(path))?;
            w.flush().map_err(io(path))
        }
        Format::Json => {
            let mut w = create(path)?;
            serde_json::to_writer(&mut w, &traj.to_json()).map_err(|e| io(path)(e.into()))?;
            writeln!(w).map_err(io(path))?;
            w.flush().map_err(io(path))
        }
        Format::Npy => {
            let mut w = create(path)?;
            write_npy_f64(&mut w, &[n, n_t], &states_by_row(traj)).map_err(io(path))?;
            w.flush().map_err(io(path))
        }
        Format::Npz => {
            let reserved = ["t", "y", "state_names", "status"];
            unique(
                path,
                reserved
                    .into_iter()
                    .chain(traj.outputs.iter().map(|(k, _)| k.as_str())),
            )?;
            let status = traj.failure.as_deref().unwrap_or("ok");
            let mut entries: Vec<(String, Vec<u8>)> = vec![
                ("t".into(), npy_f64(&[n_t], &traj.t)),
                ("y".into(), npy_f64(&[n, n_t], &states_by_row(traj))),
                ("state_names".into(), npy_str(Some(&traj.state_names), &[])),
                ("status".into(), npy_str(None, &[status])),
            ];
            entries.extend(
                traj.outputs
                    .iter()
                    .map(|(k, v)| (k.clone(), npy_f64(&[v.len()], v))),
            );
            write_npz(path, &entries)
        }
        Format::Parquet => {
            let names: Vec<&str> = columns(traj).map(|(k, _)| k).collect();
            unique(path, names.iter().copied())?;
            let cols: Vec<Vec<f64>> = columns(traj).map(|(_, c)| c).collect();
            let status = traj.failure.as_deref().map_or("ok", |_| "failed");
            let mut meta = vec![("sinew.status", status)];
            if let Some(m) = &traj.failure {
                meta.push(("sinew.message", m));
            }
            write_parquet(path, &names, &cols, &meta)
        }
    }
}

/// Writes the columns `names[i]` → `columns[i]` (of equal lengths) to `path`: `.csv` (a header
/// row, then one row per entry), `.json` (an object of arrays, in order), `.npz` (one array per
/// column) or `.parquet` (one float64 column each).
pub fn write_table(path: &Path, names: &[String], columns: &[Vec<f64>]) -> Result<(), OutputError> {
    let format = Format::of_table(path)?;
    unique(path, names.iter().map(String::as_str))?;
    let rows = columns.first().map_or(0, Vec::len);
    match format {
        Format::Csv => {
            let mut w = create(path)?;
            writeln!(w, "{}", names.join(",")).map_err(io(path))?;
            for r in 0..rows {
                let row: Vec<String> = columns
                    .iter()
                    .map(|c| c.get(r).map_or(String::new(), |v| format!("{v:?}")))
                    .collect();
                writeln!(w, "{}", row.join(",")).map_err(io(path))?;
            }
            w.flush().map_err(io(path))
        }
        Format::Json => {
            let map: serde_json::Map<String, serde_json::Value> = names
                .iter()
                .zip(columns)
                .map(|(k, c)| (k.clone(), serde_json::json!(c)))
                .collect();
            let mut w = create(path)?;
            serde_json::to_writer(&mut w, &map).map_err(|e| io(path)(e.into()))?;
            writeln!(w).map_err(io(path))?;
            w.flush().map_err(io(path))
        }
        Format::Npz => {
            let entries: Vec<(String, Vec<u8>)> = names
                .iter()
                .zip(columns)
                .map(|(k, c)| (k.clone(), npy_f64(&[c.len()], c)))
                .collect();
            write_npz(path, &entries)
        }
        Format::Parquet => {
            let names: Vec<&str> = names.iter().map(String::as_str).collect();
            write_parquet(path, &names, columns, &[])
        }
        Format::Npy => unreachable!("Format::of_table has no .npy"),
    }
}

/// `t`, the states and the outputs of `traj`, as named columns.
fn columns(traj: &Trajectory) -> impl Iterator<Item = (&str, Vec<f64>)> {
    let t = std::iter::once(("t", traj.t.clone()));
    let states = traj
        .state_names
        .iter()
        .enumerate()
        .map(|(i, k)| (k.as_str(), traj.x.iter().map(|row| row[i]).collect()));
    let outputs = traj.outputs.iter().map(|(k, v)| (k.as_str(), v.clone()));
    t.chain(states).chain(outputs)
}

/// The states as `n_states` rows of `n_t` values (SciPy's `y`), flattened row by row.
fn states_by_row(traj: &Trajectory) -> Vec<f64> {
    let n = traj.state_names.len();
    (0..n)
        .flat_map(|i| traj.x.iter().map(move |row| row[i]))
        .collect()
}

/// The header of a version-1.0 `.npy` file: magic, version, header length, the dictionary padded
/// with spaces to a multiple of 64 bytes and ended by a newline.
fn npy_header(descr: &str, shape: &[usize]) -> Vec<u8> {
    let shape = match shape {
        [n] => format!("({n},)"),
        s => format!(
            "({})",
            s.iter()
                .map(usize::to_string)
                .collect::<Vec<_>>()
                .join(", ")
        ),
    };
    let mut dict = format!("{{'descr': '{descr}', 'fortran_order': False, 'shape': {shape}, }}");
    let unpadded = 10 + dict.len() + 1;
    dict.push_str(&" ".repeat(unpadded.next_multiple_of(64) - unpadded));
    dict.push('\n');
    let mut h = b"\x93NUMPY\x01\x00".to_vec();
    h.extend_from_slice(&(dict.len() as u16).to_le_bytes());
    h.extend_from_slice(dict.as_bytes());
    h
}

/// A float64 `.npy` file of `shape` (C order) holding `data`.
fn npy_f64(shape: &[usize], data: &[f64]) -> Vec<u8> {
    let mut b = npy_header("<f8", shape);
    b.reserve(data.len() * 8);
    for x in data {
        b.extend_from_slice(&x.to_le_bytes());
    }
    b
}

fn write_npy_f64(w: &mut impl Write, shape: &[usize], data: &[f64]) -> std::io::Result<()> {
    w.write_all(&npy_f64(shape, data))
}

/// A Unicode (`<U`, UTF-32) `.npy` file: a vector of `list`'s strings, or a 0-d array of
/// `scalar[0]` when `list` is `None`.
fn npy_str(list: Option<&[String]>, scalar: &[&str]) -> Vec<u8> {
    let items: Vec<&str> = match list {
        Some(l) => l.iter().map(String::as_str).collect(),
        None => scalar.to_vec(),
    };
    let width = items
        .iter()
        .map(|s| s.chars().count())
        .max()
        .unwrap_or(0)
        .max(1);
    let shape: &[usize] = match list {
        Some(l) => &[l.len()],
        None => &[],
    };
    let mut b = npy_header(&format!("<U{width}"), shape);
    for s in items {
        let mut k = 0;
        for c in s.chars() {
            b.extend_from_slice(&(c as u32).to_le_bytes());
            k += 1;
        }
        b.extend(std::iter::repeat_n(0u8, 4 * (width - k)));
    }
    b
}

/// A zip archive of `NAME.npy` entries, stored uncompressed (what `np.savez` writes).
fn write_npz(path: &Path, entries: &[(String, Vec<u8>)]) -> Result<(), OutputError> {
    let enc = |e: &dyn std::fmt::Display| OutputError::Encode {
        path: path.to_owned(),
        message: e.to_string(),
    };
    let mut z = zip::ZipWriter::new(File::create(path).map_err(io(path))?);
    let opts = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Stored)
        .large_file(entries.iter().map(|(_, b)| b.len()).sum::<usize>() > u32::MAX as usize / 2);
    for (name, bytes) in entries {
        z.start_file(format!("{name}.npy"), opts)
            .map_err(|e| enc(&e))?;
        z.write_all(bytes).map_err(io(path))?;
    }
    z.finish().map_err(|e| enc(&e))?;
    Ok(())
}

#[cfg(feature = "parquet")]
fn write_parquet(
    path: &Path,
    names: &[&str],
    columns: &[Vec<f64>],
    metadata: &[(&str, &str)],
) -> Result<(), OutputError> {
    use std::sync::Arc;

    use arrow_array::{ArrayRef, Float64Array, RecordBatch};
    use arrow_schema::{DataType, Field, Schema};
    use parquet::arrow::ArrowWriter;
    use parquet::file::metadata::KeyValue;
    use parquet::file::properties::WriterProperties;

    let enc = |e: &dyn std::fmt::Display| OutputError::Encode {
        path: path.to_owned(),
        message: e.to_string(),
    };
    let schema = Arc::new(Schema::new(
        names
            .iter()
            .map(|n| Field::new(*n, DataType::Float64, false))
            .collect::<Vec<_>>(),
    ));
    let arrays: Vec<ArrayRef> = columns
        .iter()
        .map(|c| Arc::new(Float64Array::from(c.clone())) as ArrayRef)
        .collect();
    let batch = RecordBatch::try_new(schema.clone(), arrays).map_err(|e| enc(&e))?;
    let props = WriterProperties::builder()
        .set_key_value_metadata(Some(
            metadata
                .iter()
                .map(|(k, v)| KeyValue::new((*k).to_owned(), (*v).to_owned()))
                .collect(),
        ))
        .build();
    let file = File::create(path).map_err(io(path))?;
    let mut w = ArrowWriter::try_new(file, schema, Some(props)).map_err(|e| enc(&e))?;
    w.write(&batch).map_err(|e| enc(&e))?;
    w.close().map_err(|e| enc(&e))?;
    Ok(())
}

#[cfg(not(feature = "parquet"))]
fn write_parquet(
    _: &Path,
    _: &[&str],
    _: &[Vec<f64>],
    _: &[(&str, &str)],
) -> Result<(), OutputError> {
    unreachable!("Format::of has no .parquet without the feature")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn npy_header_is_padded_to_64_bytes() {
        for shape in [&[3usize][..], &[2, 5], &[]] {
            let h = npy_header("<f8", shape);
            assert_eq!(h.len() % 64, 0);
            assert_eq!(*h.last().unwrap(), b'\n');
            let len = u16::from_le_bytes([h[8], h[9]]) as usize;
            assert_eq!(len + 10, h.len());
        }
    }

    #[test]
    fn unsupported_extensions_name_the_supported_ones() {
        let e = Format::of(Path::new("out.xlsx")).unwrap_err();
        assert!(e.to_string().contains(TRAJECTORY_FORMATS), "{e}");
        assert_eq!(Format::of(Path::new("a.NPZ")).unwrap(), Format::Npz);
        assert!(Format::of_table(Path::new("a.npy")).is_err());
    }
}
