//! `dynpush view`: the live view of a running match, a web page on 127.0.0.1 fed by a bus tap
//! (every key, the teams' groups, the statuses polled).

use std::process::ExitCode;
use std::sync::atomic::AtomicU64;
use std::sync::{Arc, Mutex};

use anyhow::Context;
use clap::Args;
use dynpush::record::catalogue::Kind;
use dynpush::summary::ViewSummary;
use dynpush::view::ViewModel;
use serde_json::{json, Value};
use tokio::sync::{mpsc, watch};

use crate::shell::tap::{self, TapArgs};
use crate::shell::web::{self, FrameFn, PageReports, Web};
use crate::shell::{args, lock, until_stopped};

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
    ticks: watch::Sender<u64>,
    pub controls: mpsc::UnboundedReceiver<Value>,
    pub url: String,
    web: Arc<Web>,
}

impl Served {
    pub async fn start(listen: &str, who: &str, frame: FrameFn) -> anyhow::Result<Served> {
        let listener = web::bind(listen).await?;
        let url = format!("http://{}/", listener.local_addr()?);
        let (ticks, ticks_rx) = watch::channel(0u64);
        let (ctl_tx, controls) = mpsc::unbounded_channel();
        let web = Arc::new(Web {
            ticks: ticks_rx,
            frame,
            controls: ctl_tx,
            reports: Arc::new(Mutex::new(PageReports::default())),
            sent_frames: AtomicU64::new(0),
            sent_bytes: AtomicU64::new(0),
            started: std::time::Instant::now(),
        });
        tokio::spawn(web::serve(listener, web.clone()));
        println!("dynpush {who}: ready at {url}");
        Ok(Served {
            ticks,
            controls,
            url,
            web,
        })
    }

    /// Every page gets its frame now (built per page, only while pages are open).
    pub fn tick(&mut self) {
        self.ticks.send_modify(|t| *t += 1);
    }

    /// The view's figures so far (its caller adds the messages it took).
    pub fn summary(&self) -> ViewSummary {
        let r = lock(&self.web.reports);
        ViewSummary {
            url: self.url.clone(),
            stream: self.web.stream(),
            clients: r.clients,
            page_reports: r.count,
            last_page_report: r.last.clone(),
            messages: 0,
            rejected: 0,
        }
    }
}

async fn view(a: ViewArgs) -> anyhow::Result<ExitCode> {
    let (tap, mut rx) = tap::open(&a.tap, VIEW_KEYS).await?;
    let model = Arc::new(Mutex::new(ViewModel::default()));
    let frame: FrameFn = {
        let model = model.clone();
        Box::new(move |selected| {
            let mut f = lock(&model).frame(selected);
            f["view"] = json!({"mode": "live", "hz": VIEW_HZ});
            f.to_string()
        })
    };
    let mut served = Served::start(&a.listen, "view", frame).await?;
    let mut rejected = 0u64;
    let mut tick = tokio::time::interval(std::time::Duration::from_secs_f64(1.0 / VIEW_HZ));
    let stopped = until_stopped(a.duration);
    tokio::pin!(stopped);
    loop {
        tokio::select! {
            m = rx.recv() => {
                let Some(m) = m else { break };
                match Kind::of_key(&m.key).map(|k| k.to_json(&m.bytes)) {
                    Some(Ok(j)) => lock(&model).apply(&m.key, m.log_ns, &j),
                    _ => rejected += 1,
                }
            }
            _ = tick.tick() => served.tick(),
            // The live view has nothing to pause; its controls are for the replay.
            Some(_) = served.controls.recv() => {}
            _ = &mut stopped => break,
        }
    }
    drop(tap);
    let mut s = served.summary();
    s.messages = lock(&model).messages;
    s.rejected = rejected;
    println!("{}", serde_json::to_string(&s)?);
    Ok(ExitCode::SUCCESS)
}
