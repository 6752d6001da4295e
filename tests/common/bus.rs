//! Processes and a zenoh probe for the networked tests (net.rs, team_net.rs): children that
//! are always stopped, the sim server, and status queries on the bus.
#![allow(dead_code)]

use std::io::{BufRead, BufReader};
use std::process::{Child, Command, Stdio};
use std::sync::mpsc;
use std::time::{Duration, Instant};

use serde_json::Value;

use super::common::{bin, scenario};

/// A child process that is always stopped: SIGTERM, then SIGKILL, then reaped.
pub struct Kid {
    pub child: Child,
}

impl Kid {
    pub fn pid(&self) -> u32 {
        self.child.id()
    }
}

pub fn send_signal(pid: u32, sig: &str) {
    let _ = Command::new("kill").args([sig, &pid.to_string()]).status();
}

impl Drop for Kid {
    fn drop(&mut self) {
        if matches!(self.child.try_wait(), Ok(None)) {
            send_signal(self.pid(), "-TERM");
            let until = Instant::now() + Duration::from_secs(5);
            while Instant::now() < until && matches!(self.child.try_wait(), Ok(None)) {
                std::thread::sleep(Duration::from_millis(10));
            }
            let _ = self.child.kill();
        }
        let _ = self.child.wait();
    }
}

/// The sim server on 127.0.0.1, returned once it says it is ready.
pub fn start_sim(port: u16, scn: &str) -> Kid {
    start_sim_on("127.0.0.1", port, scn)
}

/// The sim server listening on `addr:port`, returned once it says it is ready.
pub fn start_sim_on(addr: &str, port: u16, scn: &str) -> Kid {
    let mut child = bin()
        .args(["sim", "--forever", "--scenario"])
        .arg(scenario(scn))
        .args(["--listen", &format!("tcp/{addr}:{port}")])
        .stdout(Stdio::piped())
        .spawn()
        .expect("start sim");
    let out = child.stdout.take().unwrap();
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        for line in BufReader::new(out).lines().map_while(Result::ok) {
            if line.contains("ready") {
                let _ = tx.send(());
            }
        }
    });
    let kid = Kid { child };
    rx.recv_timeout(Duration::from_secs(30))
        .expect("the sim server came up");
    kid
}

pub struct Probe {
    rt: tokio::runtime::Runtime,
    session: zenoh::Session,
}

impl Probe {
    pub fn connect(port: u16) -> Probe {
        Probe::connect_to("127.0.0.1", port)
    }

    /// A probe in this namespace, listening on `addr` and connected to the sim at `addr:port`.
    pub fn connect_to(addr: &str, port: u16) -> Probe {
        let rt = tokio::runtime::Builder::new_multi_thread()
            .worker_threads(2)
            .enable_all()
            .build()
            .unwrap();
        // The daemons' own built-in config, with this probe's endpoints.
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/deploy/zenoh/loopback.json5");
        let mut cfg = zenoh::Config::from_file(path).unwrap();
        cfg.insert_json5("listen/endpoints", &format!(r#"["tcp/{addr}:0"]"#))
            .unwrap();
        cfg.insert_json5("connect/endpoints", &format!(r#"["tcp/{addr}:{port}"]"#))
            .unwrap();
        let session = rt
            .block_on(async { zenoh::open(cfg).await })
            .expect("open zenoh");
        Probe { rt, session }
    }

    /// The JSON a `status` queryable answers, or `None` when nobody answered.
    pub fn status(&self, key: &str) -> Option<Value> {
        self.rt.block_on(async {
            let replies = self
                .session
                .get(key)
                .timeout(Duration::from_millis(500))
                .await
                .ok()?;
            while let Ok(reply) = replies.recv_async().await {
                if let Ok(sample) = reply.result() {
                    let bytes = sample.payload().to_bytes();
                    return serde_json::from_slice(&bytes).ok();
                }
            }
            None
        })
    }

    /// Polls `key` until `pred` holds, for at most `within`.
    pub fn wait_for(&self, key: &str, within: Duration, pred: impl Fn(&Value) -> bool) -> Value {
        let until = Instant::now() + within;
        let mut last = Value::Null;
        while Instant::now() < until {
            if let Some(v) = self.status(key) {
                if pred(&v) {
                    return v;
                }
                last = v;
            }
            std::thread::sleep(Duration::from_millis(10));
        }
        panic!("{key}: condition not met within {within:?}; last status {last}");
    }

    /// A reliable publisher on `key` (it blocks rather than drops), returned once a subscriber
    /// matches it: what is published from then on reaches it.
    pub fn publisher_when_matched(&self, key: &str) -> zenoh::pubsub::Publisher<'static> {
        self.rt.block_on(async {
            let p = self
                .session
                .declare_publisher(key.to_string())
                .congestion_control(zenoh::qos::CongestionControl::Block)
                .await
                .expect("declare publisher");
            let listener = p.matching_listener().await.expect("matching listener");
            if !p
                .matching_status()
                .await
                .expect("matching status")
                .matching()
            {
                loop {
                    let s = tokio::time::timeout(Duration::from_secs(20), listener.recv_async())
                        .await
                        .expect("a subscriber on the key within 20 s")
                        .expect("matching listener");
                    if s.matching() {
                        break;
                    }
                }
            }
            p
        })
    }

    pub fn publish(&self, publisher: &zenoh::pubsub::Publisher<'static>, bytes: Vec<u8>) {
        self.rt
            .block_on(async { publisher.put(bytes).await })
            .expect("zenoh put");
    }

    pub fn put(&self, key: &str, bytes: Vec<u8>) {
        self.rt
            .block_on(async { self.session.put(key, bytes).await })
            .expect("zenoh put");
    }
}
