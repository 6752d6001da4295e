//! Part files gathered back into whole runs: checked to be of one run (or of one sweep's cells),
//! of this build, every index exactly once. What is wrong is named: the differing field, the
//! duplicated indices and where, the missing ones.

use std::collections::BTreeMap;

use super::part::{Part, Record};
use super::run_spec::RunSpec;
use super::shard::ranges;

#[derive(Debug, thiserror::Error, PartialEq)]
pub enum MergeError {
    #[error("no part files given")]
    Empty,
    #[error("{a} and {b} are parts of different runs: {why}")]
    Mixed { a: String, b: String, why: String },
    #[error("{path} was written by {got}; this is {want}: merge it with that build")]
    Version {
        path: String,
        got: String,
        want: String,
    },
    #[error("{run}: indices {indices} appear more than once ({paths})")]
    Duplicate {
        run: String,
        indices: String,
        paths: String,
    },
    #[error("{run}: {count} of {total} missing: {indices}")]
    Missing {
        run: String,
        count: usize,
        total: u64,
        indices: String,
    },
}

/// One run, whole: its spec and every record, in index order.
#[derive(Debug, Clone)]
pub struct WholeRun {
    pub spec: RunSpec,
    pub records: Vec<Record>,
}

/// What parts make up: one run, or the cells of one sweep (in cell order).
#[derive(Debug, Clone)]
pub enum Gathered {
    /// Boxed: a run's spec is large beside a sweep's list.
    Run(Box<WholeRun>),
    Sweep {
        sweep: String,
        cells: Vec<WholeRun>,
    },
}

fn run_name(spec: &RunSpec) -> String {
    match &spec.cell {
        Some(c) => format!("cell {} of {}", c.index, c.sweep),
        None => spec.source.clone(),
    }
}

/// The records of one run's parts, each index exactly once.
fn whole(spec: RunSpec, parts: Vec<Part>) -> Result<WholeRun, MergeError> {
    let total = spec.total();
    let mut by_index: BTreeMap<u64, (Record, String)> = BTreeMap::new();
    let mut dup: BTreeMap<u64, Vec<String>> = BTreeMap::new();
    for p in parts {
        let path = p.path.display().to_string();
        for r in p.records {
            let i = r.index();
            if let Some((_, first)) = by_index.get(&i) {
                dup.entry(i)
                    .or_insert_with(|| vec![first.clone()])
                    .push(path.clone());
            } else {
                by_index.insert(i, (r, path.clone()));
            }
        }
    }
    if !dup.is_empty() {
        let mut paths: Vec<String> = dup.values().flatten().cloned().collect();
        paths.sort();
        paths.dedup();
        return Err(MergeError::Duplicate {
            run: run_name(&spec),
            indices: ranges(&dup.keys().copied().collect::<Vec<_>>()),
            paths: paths.join(", "),
        });
    }
    let missing: Vec<u64> = (0..total).filter(|i| !by_index.contains_key(i)).collect();
    if !missing.is_empty() {
        return Err(MergeError::Missing {
            run: run_name(&spec),
            count: missing.len(),
            total,
            indices: ranges(&missing),
        });
    }
    // Indices past the run's end would be another run's: refused as a difference of size.
    if let Some((&i, (_, path))) = by_index.iter().next_back().filter(|(i, _)| **i >= total) {
        return Err(MergeError::Mixed {
            a: path.clone(),
            b: run_name(&spec),
            why: format!("index {i} beyond the run's {total}"),
        });
    }
    Ok(WholeRun {
        spec,
        records: by_index.into_values().map(|(r, _)| r).collect(),
    })
}

/// Gathers `parts` into one run or one sweep's cells; `version`, when given, is the build the
/// parts must come from.
pub fn gather(parts: Vec<Part>, version: Option<&str>) -> Result<Gathered, MergeError> {
    let first = parts.first().ok_or(MergeError::Empty)?;
    let first_path = first.path.display().to_string();
    let first_spec = first.header.spec.clone();
    for p in &parts {
        if let Some(want) = version.filter(|v| *v != p.header.spec.version) {
            return Err(MergeError::Version {
                path: p.path.display().to_string(),
                got: p.header.spec.version.clone(),
                want: want.to_string(),
            });
        }
    }
    let sweep = first_spec.cell.as_ref().map(|c| c.sweep.clone());
    let mut runs: BTreeMap<String, (RunSpec, Vec<Part>)> = BTreeMap::new();
    for p in parts {
        let spec = &p.header.spec;
        let same_sweep = spec.cell.as_ref().map(|c| &c.sweep) == sweep.as_ref();
        if !same_sweep || (sweep.is_none() && p.header.spec_hash != first_spec.hash()) {
            return Err(MergeError::Mixed {
                a: first_path,
                b: p.path.display().to_string(),
                why: first_spec
                    .difference(spec)
                    .unwrap_or_else(|| "another sweep".into()),
            });
        }
        runs.entry(p.header.spec_hash.clone())
            .or_insert_with(|| (spec.clone(), Vec::new()))
            .1
            .push(p);
    }
    let mut wholes = runs
        .into_values()
        .map(|(spec, parts)| whole(spec, parts))
        .collect::<Result<Vec<_>, _>>()?;
    match sweep {
        None => Ok(Gathered::Run(Box::new(wholes.remove(0)))),
        Some(sweep) => {
            wholes.sort_by_key(|w| w.spec.cell.as_ref().map_or(0, |c| c.index));
            let cells = first_spec.cell.as_ref().map_or(0, |c| c.cells);
            let have: Vec<u64> = wholes
                .iter()
                .filter_map(|w| w.spec.cell.as_ref().map(|c| c.index))
                .collect();
            let missing: Vec<u64> = (0..cells).filter(|c| !have.contains(c)).collect();
            if !missing.is_empty() {
                return Err(MergeError::Missing {
                    run: format!("{sweep}'s cells"),
                    count: missing.len(),
                    total: cells,
                    indices: ranges(&missing),
                });
            }
            Ok(Gathered::Sweep {
                sweep,
                cells: wholes,
            })
        }
    }
}
