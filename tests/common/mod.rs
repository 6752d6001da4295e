//! Helpers shared by the integration tests: the binary, the scenario files, and running a
//! networked test inside a private network namespace.
#![allow(dead_code)]

use std::path::PathBuf;
use std::process::Command;

pub fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_dynpush"))
}

pub fn scenario(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("deploy/scenarios")
        .join(name)
}

static SERIAL: std::sync::Mutex<()> = std::sync::Mutex::new(());

const NETNS_ENV: &str = "DYNPUSH_TEST_IN_NETNS";

/// Networked tests run inside a private network namespace (only `lo`, nothing leaves the
/// machine): the test re-executes itself under `unshare -n` and returns `false` in the outer
/// process, `true` inside, where it brings `lo` up first. As root this is a plain network
/// namespace; otherwise a user namespace maps us to root in it.
pub fn in_private_netns(test: &str) -> bool {
    if std::env::var_os(NETNS_ENV).is_some() {
        let up = Command::new("ip")
            .args(["link", "set", "lo", "up"])
            .status()
            .expect("run ip");
        assert!(
            up.success(),
            "ip link set lo up failed inside the namespace"
        );
        return true;
    }
    // One networked test at a time: each runs real-time processes that share the two cores.
    let _serial = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let exe = std::env::current_exe().expect("test binary");
    let root = unsafe_geteuid() == 0;
    let mut c = Command::new("unshare");
    if !root {
        c.arg("--map-root-user");
    }
    c.arg("--net")
        .arg("--")
        .arg(exe)
        .args(["--exact", test, "--nocapture", "--test-threads", "1"])
        .env(NETNS_ENV, "1");
    let out = c.output().expect("run unshare (util-linux)");
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        out.status.success(),
        "{test} inside a private network namespace failed:\n{stdout}\n{stderr}"
    );
    // Shown with --nocapture: what the test measured inside.
    print!("{stdout}");
    assert!(
        stdout.contains("1 passed"),
        "{test} did not run inside the namespace:\n{stdout}\n{stderr}"
    );
    false
}

fn unsafe_geteuid() -> u32 {
    // `id -u` keeps the tests free of unsafe code.
    Command::new("id")
        .arg("-u")
        .output()
        .ok()
        .and_then(|o| String::from_utf8(o.stdout).ok())
        .and_then(|s| s.trim().parse().ok())
        .unwrap_or(1)
}

/// True while a process with this pid exists (zombies included: they are not reaped yet).
pub fn pid_alive(pid: u32) -> bool {
    std::path::Path::new(&format!("/proc/{pid}")).exists()
}

/// A TCP port on 127.0.0.1 that was free a moment ago.
pub fn free_port() -> u16 {
    std::net::TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port()
}
