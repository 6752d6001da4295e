//! `dynpush view`: the live view of a running match, a web page on 127.0.0.1 fed by a bus tap
//! (every key, the teams' groups, the statuses polled).

use std::process::ExitCode;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex};

use anyhow::Context;
use clap::Args;
use dynpush::record::catalogue::Kind;
use dynpush::view::ViewModel;
use serde_json::{json, Value};
use tokio::sync::{mpsc, watch};

use crate::shell::tap::{self, TapArgs};
use crate::shell::web::{self, PageReports, Web};
use crate::shell::{args, lock, shutdown_signal};

/// What the view draws: ground truth, the referee, each robot's share (when the team shares on
/// zenoh) and plan; statuses are polled.
const VIEW_KEYS: &[&str] = &[
    "dynpush/sim/world",
    "dynpush/team/*/referee",
    "dynpush/team/*/*/share",
    "dynpush/team/*/*/plan",
];

/// Frames a second to the pages.
pub const VIEW_HZ: f64 = 25.0;

#[derive(Args, Debug)]
pub struct ViewArgs {
    /// Where the page is served (a busy port falls back to any free one).
    #[arg(long, default_value = "127.0.0.1:8600")]
    listen: String,
    /// Stop after this many seconds (default: until SIGINT/SIGTERM).
    #[arg(long, value_parser = args::duration_s)]
    duration: Option<f64>,
    #[command(flatten)]
    tap: TapArgs,
}

pub fn run(a: ViewArgs) -> anyhow::Result<ExitCode> {
    let rt = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .enable_all()
        .build()
        .context("starting the tokio runtime")?;
    rt.block_on(view(a))
}

/// The web side of a view (live or replay): the listener, the frame channel and the page's
/// controls. Prints the URL as its ready line.
pub struct Served {
    pub frames: watch::Sender<String>,
    pub controls: mpsc::UnboundedReceiver<Value>,
    pub url: String,
    web: Arc<Web>,
}

impl Served {
    pub async fn start(listen: &str, who: &str) -> anyhow::Result<Served> {
        let listener = web::bind(listen).await?;
        let url = format!("http://{}/", listener.local_addr()?);
        let (frames, frames_rx) = watch::channel(String::new());
        let (ctl_tx, controls) = mpsc::unbounded_channel();
        let web = Arc::new(Web {
            frames: frames_rx,
            controls: ctl_tx,
            reports: Arc::new(Mutex::new(PageReports::default())),
            sent_frames: AtomicU64::new(0),
            sent_bytes: AtomicU64::new(0),
            started: std::time::Instant::now(),
        });
        tokio::spawn(web::serve(listener, web.clone()));
        println!("dynpush {who}: ready at {url}");
        Ok(Served {
            frames,
            controls,
            url,
            web,
        })
    }

    pub fn send(&mut self, frame: Value) {
        let text = frame.to_string();
        self.web.sent_frames.fetch_add(1, Ordering::Relaxed);
        self.web
            .sent_bytes
            .fetch_add(text.len() as u64, Ordering::Relaxed);
        self.frames.send_replace(text);
    }

    pub fn summary(&self) -> Value {
        let r = lock(&self.web.reports);
        json!({
            "url": self.url,
            "stream": self.web.stream(),
            "clients": r.clients,
            "page_reports": r.count,
            "last_page_report": r.last,
        })
    }
}

async fn view(a: ViewArgs) -> anyhow::Result<ExitCode> {
    let (tap, mut rx) = tap::open(&a.tap, VIEW_KEYS).await?;
    let mut served = Served::start(&a.listen, "view").await?;
    let mut model = ViewModel::default();
    let mut rejected = 0u64;
    let mut tick = tokio::time::interval(std::time::Duration::from_secs_f64(1.0 / VIEW_HZ));
    let stop_after = async {
        match a.duration {
            Some(s) => tokio::time::sleep(std::time::Duration::from_secs_f64(s)).await,
            None => std::future::pending().await,
        }
    };
    tokio::pin!(stop_after);
    let signal = shutdown_signal();
    tokio::pin!(signal);
    loop {
        tokio::select! {
            m = rx.recv() => {
                let Some(m) = m else { break };
                match Kind::of_key(&m.key).map(|k| k.to_json(&m.bytes)) {
                    Some(Ok(j)) => model.apply(&m.key, m.log_ns, &j),
                    _ => rejected += 1,
                }
            }
            _ = tick.tick() => {
                let mut f = model.frame();
                f["view"] = json!({"mode": "live", "hz": VIEW_HZ});
                served.send(f);
            }
            // The live view has nothing to pause; its controls are for the replay.
            Some(_) = served.controls.recv() => {}
            _ = &mut stop_after => break,
            _ = &mut signal => break,
        }
    }
    drop(tap);
    let mut s = served.summary();
    s["messages"] = model.messages.into();
    s["rejected"] = rejected.into();
    println!("{s}");
    Ok(ExitCode::SUCCESS)
}
