//! The team's key for sealed frames (`proto::seal`): read from `--team-key-file`, or the secret
//! itself in `DYNPUSH_TEAM_KEY` — never from the command line, where `ps` would show it. A team
//! without one runs unauthenticated, as before keys existed, and says so when it starts.

use std::io::Write;
use std::os::unix::fs::{OpenOptionsExt, PermissionsExt};
use std::path::Path;

use anyhow::Context;
use dynpush::proto::TeamKey;

/// The environment variable holding the team's secret.
pub const KEY_ENV: &str = "DYNPUSH_TEAM_KEY";

/// The team's key from `file`, else from `DYNPUSH_TEAM_KEY`, else none; `who` names the
/// process in the line it prints (which key, or that there is none).
pub fn load(file: Option<&Path>, who: &str) -> anyhow::Result<Option<TeamKey>> {
    let key = match file {
        Some(path) => {
            let secret = std::fs::read(path)
                .with_context(|| format!("reading the team key file {}", path.display()))?;
            let mode = std::fs::metadata(path)?.permissions().mode();
            if mode & 0o077 != 0 {
                tracing::warn!(
                    "team key file {} is readable by others (mode {:o}): chmod 600 it",
                    path.display(),
                    mode & 0o777
                );
            }
            Some(
                TeamKey::from_secret(&secret)
                    .map_err(|e| crate::UsageError(format!("{}: {e}", path.display())))?,
            )
        }
        // Set but empty (`DYNPUSH_TEAM_KEY=`, or a compose file's unset variable): no key.
        None => match std::env::var_os(KEY_ENV)
            .filter(|s| !s.as_encoded_bytes().trim_ascii().is_empty())
        {
            Some(s) => Some(
                TeamKey::from_secret(s.as_encoded_bytes())
                    .map_err(|e| crate::UsageError(format!("{KEY_ENV}: {e}")))?,
            ),
            None => None,
        },
    };
    match &key {
        Some(k) => eprintln!(
            "{who}: team key {} (shares and referee frames sealed)",
            k.id_hex()
        ),
        None => eprintln!(
            "{who}: no team key (--team-key-file or {KEY_ENV}): shares and referee frames are \
             not authenticated"
        ),
    }
    Ok(key)
}

/// A fresh random secret: 32 bytes from the OS, as 64 hex digits.
pub fn new_secret() -> String {
    use rand::RngCore;
    let mut b = [0u8; 32];
    rand::rngs::OsRng.fill_bytes(&mut b);
    b.iter().map(|x| format!("{x:02x}")).collect()
}

/// `dynpush keygen FILE`: a new secret in `FILE`, readable by its owner only; an existing file
/// is never overwritten.
#[derive(clap::Args, Debug)]
pub struct KeygenArgs {
    /// Where the secret goes (created with mode 600).
    file: std::path::PathBuf,
}

pub fn keygen(a: KeygenArgs) -> anyhow::Result<std::process::ExitCode> {
    let mut f = std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .mode(0o600)
        .open(&a.file)
        .map_err(|e| crate::UsageError(format!("{}: {e}", a.file.display())))?;
    let secret = new_secret();
    writeln!(f, "{secret}")?;
    let key = TeamKey::from_secret(secret.as_bytes())?;
    println!("{}: team key {}", a.file.display(), key.id_hex());
    Ok(std::process::ExitCode::SUCCESS)
}
