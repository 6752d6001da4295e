//! A shard's part file: JSON lines, the first a header naming the whole run (its spec, the
//! spec's hash, the shard), then one line per trial or game as it ended. Appended and flushed a
//! line at a time, so a process killed mid-run loses only what was in flight; a damaged last
//! line (the write a kill cut short) is dropped on reading, and its trial or game runs again.

use std::fs::{File, OpenOptions};
use std::io::{Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::game::GameReport;
use super::run_spec::RunSpec;
use super::shard::Shard;
use super::trial::TrialResult;

/// The part file's own format; a part of another format is refused.
pub const PART_FORMAT: u32 = 1;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PartHeader {
    pub dynpush_part: u32,
    pub spec: RunSpec,
    pub spec_hash: String,
    pub shard: Shard,
}

/// One trial's or one game's result.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Record {
    Trial(TrialResult),
    Game { index: u64, report: GameReport },
}

impl Record {
    pub fn index(&self) -> u64 {
        match self {
            Record::Trial(t) => t.index,
            Record::Game { index, .. } => *index,
        }
    }
}

#[derive(Debug, thiserror::Error)]
pub enum PartError {
    #[error("{path}: {err}")]
    Io { path: String, err: std::io::Error },
    #[error("{path}: not a dynpush part file (line 1: {why})")]
    NotAPart { path: String, why: String },
    #[error("{path}: part format {got}, this build reads {PART_FORMAT}")]
    Format { path: String, got: u32 },
    #[error("{path}: its header's hash does not match its spec (edited?)")]
    BadHash { path: String },
    #[error("{path}: line {line}: {why}")]
    BadLine {
        path: String,
        line: usize,
        why: String,
    },
    #[error("{path} is a part of another run ({why}); remove it or use another --out")]
    OtherRun { path: String, why: String },
}

/// A part file as read back.
#[derive(Debug, Clone)]
pub struct Part {
    pub path: PathBuf,
    pub header: PartHeader,
    pub records: Vec<Record>,
    /// Bytes up to the end of the last whole, readable line.
    good_len: u64,
    /// A damaged last line was dropped.
    pub dropped_tail: bool,
}

fn io_err(path: &Path) -> impl Fn(std::io::Error) -> PartError + '_ {
    move |err| PartError::Io {
        path: path.display().to_string(),
        err,
    }
}

impl Part {
    pub fn read(path: &Path) -> Result<Part, PartError> {
        let name = path.display().to_string();
        let bytes = std::fs::read(path).map_err(io_err(path))?;
        let mut lines: Vec<&[u8]> = bytes.split(|b| *b == b'\n').collect();
        // A file ending in a newline splits into a last empty piece; one that does not ends in
        // a line its writer never finished.
        let unfinished = lines.pop().filter(|l| !l.is_empty());
        let Some(first) = lines.first() else {
            return Err(PartError::NotAPart {
                path: name,
                why: "empty".into(),
            });
        };
        let header: PartHeader =
            serde_json::from_slice(first).map_err(|e| PartError::NotAPart {
                path: name.clone(),
                why: e.to_string(),
            })?;
        if header.dynpush_part != PART_FORMAT {
            return Err(PartError::Format {
                path: name,
                got: header.dynpush_part,
            });
        }
        if header.spec.hash() != header.spec_hash {
            return Err(PartError::BadHash { path: name });
        }
        let mut records = Vec::with_capacity(lines.len());
        let mut good_len = first.len() as u64 + 1;
        let mut dropped_tail = unfinished.is_some();
        let last = lines.len() - 1;
        for (k, line) in lines.iter().enumerate().skip(1) {
            match serde_json::from_slice::<Record>(line) {
                Ok(r) => {
                    records.push(r);
                    good_len += line.len() as u64 + 1;
                }
                // The last line may be one a kill cut short and a later write finished
                // badly; anything before it is a damaged file.
                Err(_) if k == last && unfinished.is_none() => dropped_tail = true,
                Err(e) => {
                    return Err(PartError::BadLine {
                        path: name,
                        line: k + 1,
                        why: e.to_string(),
                    })
                }
            }
        }
        Ok(Part {
            path: path.to_path_buf(),
            header,
            records,
            good_len,
            dropped_tail,
        })
    }
}

/// Appends a shard's records to its part file.
pub struct PartWriter {
    file: File,
    path: PathBuf,
}

impl PartWriter {
    /// The part for `shard` of `spec` in `dir`: a new file with its header, or the one already
    /// there continued (its damaged last line cut off). Returns the records it already holds.
    pub fn open(
        dir: &Path,
        spec: &RunSpec,
        shard: Shard,
    ) -> Result<(PartWriter, Vec<Record>), PartError> {
        std::fs::create_dir_all(dir).map_err(io_err(dir))?;
        let path = dir.join(shard.file_name());
        // A file with no whole line is a header a kill cut short: the part never started.
        let started = std::fs::read(&path).is_ok_and(|b| b.contains(&b'\n'));
        if started {
            let part = Part::read(&path)?;
            if part.header.spec_hash != spec.hash() || part.header.shard != shard {
                let why = spec
                    .difference(&part.header.spec)
                    .unwrap_or_else(|| format!("shard {} vs {shard}", part.header.shard));
                return Err(PartError::OtherRun {
                    path: path.display().to_string(),
                    why,
                });
            }
            let mut file = OpenOptions::new()
                .read(true)
                .write(true)
                .open(&path)
                .map_err(io_err(&path))?;
            file.set_len(part.good_len).map_err(io_err(&path))?;
            file.seek(SeekFrom::End(0)).map_err(io_err(&path))?;
            return Ok((PartWriter { file, path }, part.records));
        }
        let header = PartHeader {
            dynpush_part: PART_FORMAT,
            spec: spec.clone(),
            spec_hash: spec.hash(),
            shard,
        };
        let mut file = File::create(&path).map_err(io_err(&path))?;
        let mut line = serde_json::to_vec(&header).expect("a header is plain data");
        line.push(b'\n');
        file.write_all(&line).map_err(io_err(&path))?;
        file.flush().map_err(io_err(&path))?;
        Ok((PartWriter { file, path }, Vec::new()))
    }

    pub fn path(&self) -> &Path {
        &self.path
    }

    /// One record, as one line, written through to the file.
    pub fn append(&mut self, r: &Record) -> Result<(), PartError> {
        let mut line = serde_json::to_vec(r).expect("a record is plain data");
        line.push(b'\n');
        self.file.write_all(&line).map_err(io_err(&self.path))?;
        self.file.flush().map_err(io_err(&self.path))
    }
}
