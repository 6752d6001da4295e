#![no_main]
//! A user's `--zenoh` config file and `--listen`/`--connect` endpoints, through the very module
//! the binary's shells use (included from its source, since it lives in the binary).

#[path = "../../src/bin/dynpush/shell/zenoh_config.rs"]
#[allow(dead_code)]
mod zenoh_config;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    // The first line, when it looks like one, is taken as a --listen endpoint too.
    let first = text.lines().next().unwrap_or("").to_string();
    let ov = zenoh_config::EndpointOverrides {
        listen: if first.contains('/') { vec![first] } else { Vec::new() },
        connect: Vec::new(),
    };
    let _ = zenoh_config::from_text(&text, "fuzz", &ov);
});
