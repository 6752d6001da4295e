//! The RefBox emulator's logs in the official RefBox's format (`dynpush refbox --msl-log DIR`):
//! `DIR/YYYYMMDD_HHMMSS.msl`, the event log, a line per command sent, and per team that sends
//! worldstates `DIR/YYYYMMDD_HHMMSS.A.msl` / `.B.msl`, the JSON array of its frames. Lines come
//! from `dynpush::msl_log`; this writes and flushes them. A process killed mid-game leaves the
//! worldstate arrays open, which the reader takes as `truncated` and keeps.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use std::time::{SystemTime, UNIX_EPOCH};

use dynpush::msl_log::{worldstate_frame, EventLogWriter};
use dynpush::proto::refbox::Command;
use dynpush::proto::Team;

pub struct MslLogs {
    /// `DIR/YYYYMMDD_HHMMSS`, the stem every file is named from.
    stem: PathBuf,
    events: BufWriter<File>,
    writer: EventLogWriter,
    /// Per team (A, B): its worldstate log and how many frames it holds.
    teams: [Option<(BufWriter<File>, u64)>; 2],
    started_ms: u64,
}

pub fn epoch_ms() -> u64 {
    SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map_or(0, |d| d.as_millis() as u64)
}

/// `YYYYMMDD_HHMMSS` (UTC) of a time in ms since the epoch.
fn stamp(ms: u64) -> String {
    let secs = ms / 1000;
    let (days, rem) = (secs / 86_400, secs % 86_400);
    // Civil date from days since 1970-01-01 (Howard Hinnant's algorithm).
    let z = days as i64 + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1_460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!(
        "{y:04}{m:02}{d:02}_{:02}{:02}{:02}",
        rem / 3600,
        rem % 3600 / 60,
        rem % 60
    )
}

impl MslLogs {
    pub fn create(dir: &Path) -> std::io::Result<MslLogs> {
        std::fs::create_dir_all(dir)?;
        // An emulator restarted within the same second writes the next second's files, not
        // over the first life's.
        let mut started_ms = epoch_ms();
        let mut tries = 0;
        let (stem, file) = loop {
            let stem = dir.join(stamp(started_ms));
            match File::options()
                .write(true)
                .create_new(true)
                .open(stem.with_extension("msl"))
            {
                Ok(f) => break (stem, f),
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists && tries < 60 => {
                    started_ms += 1000;
                    tries += 1;
                }
                Err(e) => return Err(e),
            }
        };
        let events = BufWriter::new(file);
        Ok(MslLogs {
            stem,
            events,
            writer: EventLogWriter::default(),
            teams: [None, None],
            started_ms,
        })
    }

    pub fn note(&mut self, text: &str) {
        let _ = writeln!(self.events, "{text}");
        let _ = self.events.flush();
    }

    pub fn command(&mut self, command: Command, team: Option<Team>, phase: &str) {
        let line = self.writer.line(epoch_ms(), command, team, phase);
        let _ = self.events.write_all(line.as_bytes());
        let _ = self.events.flush();
    }

    pub fn worldstate(&mut self, side: Team, team_name: &str, ws: &serde_json::Value) {
        let k = side.index();
        if self.teams[k].is_none() {
            let path = self.stem.with_extension(format!("{}.msl", side.as_str()));
            match File::create(&path) {
                Ok(f) => self.teams[k] = Some((BufWriter::new(f), 0)),
                Err(e) => {
                    tracing::warn!("worldstate log {}: {e}", path.display());
                    return;
                }
            }
        }
        let now = epoch_ms();
        let frame = worldstate_frame(team_name, now, now.saturating_sub(self.started_ms), ws);
        if let Some((w, n)) = &mut self.teams[k] {
            let sep = if *n == 0 { "[\n" } else { ",\n" };
            let _ = write!(w, "{sep}{frame}");
            let _ = w.flush();
            *n += 1;
        }
    }

    /// Closes the worldstate arrays (the game is over or the emulator stops).
    pub fn close(&mut self) {
        for (w, _) in self.teams.iter_mut().flatten() {
            let _ = w.write_all(b"\n]\n");
            let _ = w.flush();
        }
        self.teams = [None, None];
        let _ = self.events.flush();
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn stamps_are_the_civil_date_and_time() {
        assert_eq!(super::stamp(1_467_553_814_000), "20160703_135014");
        assert_eq!(super::stamp(0), "19700101_000000");
        assert_eq!(super::stamp(951_782_400_000), "20000229_000000");
    }
}
