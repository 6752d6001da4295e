//! Zenoh configuration for every shell. The default is `deploy/zenoh/loopback.json5`, compiled
//! in: explicit 127.0.0.1 endpoints, multicast scouting off. A file given with `--zenoh` replaces
//! it; `--listen` / `--connect` replace its endpoints.

use std::path::Path;

use thiserror::Error;

// Relative to this file, not to a manifest: the fuzz crate compiles this module too.
pub const LOOPBACK_CONFIG: &str = include_str!("../../../../deploy/zenoh/loopback.json5");

#[derive(Debug, Clone, Default)]
pub struct EndpointOverrides {
    pub listen: Vec<String>,
    pub connect: Vec<String>,
}

#[derive(Debug, Error)]
pub enum ConfigError {
    #[error("zenoh config {path}: {msg}")]
    File { path: String, msg: String },
    #[error("zenoh endpoint list {what} = {value}: {msg}")]
    Endpoint {
        what: &'static str,
        value: String,
        msg: String,
    },
}

pub fn zenoh_config(
    file: Option<&Path>,
    ov: &EndpointOverrides,
) -> Result<zenoh::Config, ConfigError> {
    match file {
        Some(p) => {
            let path = p.display().to_string();
            let text = std::fs::read_to_string(p).map_err(|e| ConfigError::File {
                path: path.clone(),
                msg: e.to_string(),
            })?;
            // zenoh tells JSON5 from YAML by the file's extension; so do we.
            let yaml = matches!(p.extension().and_then(|e| e.to_str()), Some("yaml" | "yml"));
            if yaml {
                let cfg = zenoh::Config::from_file(p).map_err(|e| ConfigError::File {
                    path,
                    msg: e.to_string(),
                })?;
                with_endpoints(cfg, ov)
            } else {
                from_text(&text, &path, ov)
            }
        }
        None => from_text(LOOPBACK_CONFIG, "built-in loopback", ov),
    }
}

/// A JSON5 config's text with the endpoint overrides applied; `source` names it in errors.
/// Everything a user's config file goes through (the fuzz target `zenoh_config` feeds it).
pub fn from_text(
    text: &str,
    source: &str,
    ov: &EndpointOverrides,
) -> Result<zenoh::Config, ConfigError> {
    let cfg = zenoh::Config::from_json5(text).map_err(|e| ConfigError::File {
        path: source.to_string(),
        msg: e.to_string(),
    })?;
    with_endpoints(cfg, ov)
}

fn with_endpoints(
    mut cfg: zenoh::Config,
    ov: &EndpointOverrides,
) -> Result<zenoh::Config, ConfigError> {
    for (what, list) in [
        ("listen/endpoints", &ov.listen),
        ("connect/endpoints", &ov.connect),
    ] {
        if list.is_empty() {
            continue;
        }
        let value = serde_json::to_string(list).unwrap_or_default();
        cfg.insert_json5(what, &value)
            .map_err(|e| ConfigError::Endpoint {
                what,
                value: value.clone(),
                msg: e.to_string(),
            })?;
    }
    Ok(cfg)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_built_in_config_parses_and_keeps_multicast_off() {
        let cfg = zenoh_config(None, &EndpointOverrides::default()).unwrap();
        let j = format!("{cfg}");
        assert!(j.contains("127.0.0.1"), "{j}");
        assert!(
            !LOOPBACK_CONFIG.contains("224."),
            "no multicast in the loopback config"
        );
    }

    #[test]
    fn the_team_network_config_parses() {
        let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("deploy/zenoh/team-network.json5");
        zenoh_config(Some(&p), &EndpointOverrides::default()).unwrap();
    }

    /// The fuzzer's corpus for this decoder, replayed: whatever it found must still be an
    /// `Ok` or an `Err`, never a panic.
    #[test]
    fn the_fuzz_corpus_replays_without_a_panic() {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz/corpus/zenoh_config");
        let mut n = 0;
        for entry in std::fs::read_dir(&dir).unwrap() {
            let bytes = std::fs::read(entry.unwrap().path()).unwrap();
            let text = String::from_utf8_lossy(&bytes);
            let _ = from_text(&text, "corpus", &EndpointOverrides::default());
            n += 1;
        }
        assert!(n >= 3, "the corpus in {} is missing", dir.display());
    }

    #[test]
    fn bad_endpoints_and_files_are_clear_errors() {
        let e = zenoh_config(
            Some(Path::new("/nonexistent.json5")),
            &EndpointOverrides::default(),
        )
        .unwrap_err();
        assert!(e.to_string().contains("/nonexistent.json5"), "{e}");
        let e = zenoh_config(
            None,
            &EndpointOverrides {
                listen: vec!["not an endpoint".into()],
                connect: vec![],
            },
        )
        .unwrap_err();
        assert!(e.to_string().contains("listen"), "{e}");
    }
}
