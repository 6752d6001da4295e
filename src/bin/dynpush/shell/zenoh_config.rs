//! Zenoh configuration for every shell. The default is `deploy/zenoh/loopback.json5`, compiled
//! in: explicit 127.0.0.1 endpoints, multicast scouting off. A file given with `--zenoh` replaces
//! it; `--listen` / `--connect` replace its endpoints.

use std::path::Path;

use thiserror::Error;

pub const LOOPBACK_CONFIG: &str = include_str!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/deploy/zenoh/loopback.json5"
));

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
    let mut cfg = match file {
        Some(p) => zenoh::Config::from_file(p).map_err(|e| ConfigError::File {
            path: p.display().to_string(),
            msg: e.to_string(),
        })?,
        None => zenoh::Config::from_json5(LOOPBACK_CONFIG).map_err(|e| ConfigError::File {
            path: "built-in loopback".into(),
            msg: e.to_string(),
        })?,
    };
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
