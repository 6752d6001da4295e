//! The view's web server, on axum: one page (`index.html`, served from the binary: no CDN, no
//! internet), `/frame` and `/report` as JSON for scripts, and `/ws`, a WebSocket streaming frames
//! to the page and carrying its controls (pause, step, seek, speed) and its reports back.
//! Malformed requests, slow clients and oversize headers are the HTTP library's to refuse.

use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex};

use axum::extract::ws::{Message, WebSocket, WebSocketUpgrade};
use axum::extract::State;
use axum::http::{header, StatusCode};
use axum::response::{IntoResponse, Response};
use axum::routing::get;
use axum::Router;
use dynpush::summary::StreamFigures;
use futures_util::{SinkExt, StreamExt};
use serde_json::Value;
use tokio::net::TcpListener;
use tokio::sync::{mpsc, watch};

use super::lock;

const PAGE: &str = include_str!("../view/index.html");

/// What the page said it shows (its last report), for `/report` and the tests.
#[derive(Debug, Default)]
pub struct PageReports {
    pub last: Value,
    pub count: u64,
    pub clients: u64,
}

/// Binds `addr`, or any free port on the same host if that one is busy.
pub async fn bind(addr: &str) -> anyhow::Result<TcpListener> {
    match TcpListener::bind(addr).await {
        Ok(l) => Ok(l),
        Err(e) if e.kind() == std::io::ErrorKind::AddrInUse => {
            let host = addr.rsplit_once(':').map_or("127.0.0.1", |(h, _)| h);
            tracing::warn!("{addr} is busy; the view takes any free port");
            Ok(TcpListener::bind((host, 0)).await?)
        }
        Err(e) => Err(anyhow::anyhow!("binding the view to {addr}: {e}")),
    }
}

/// Builds the frame for a page that shows robot `selected` in detail (`None`: every robot).
pub type FrameFn = Box<dyn Fn(Option<&str>) -> String + Send + Sync>;

pub struct Web {
    /// Ticks at the stream's rate: at each, every page gets its frame.
    pub ticks: watch::Receiver<u64>,
    pub frame: FrameFn,
    /// Controls from the pages (replay: pause, step, seek, speed).
    pub controls: mpsc::UnboundedSender<Value>,
    pub reports: Arc<Mutex<PageReports>>,
    /// Frames and bytes handed to the pages since `started` (all pages together).
    pub sent_frames: AtomicU64,
    pub sent_bytes: AtomicU64,
    pub started: std::time::Instant,
}

impl Web {
    /// The stream's own figures: frames and bytes a second since the start.
    pub fn stream(&self) -> StreamFigures {
        let s = self.started.elapsed().as_secs_f64().max(1e-3);
        let ticks = *self.ticks.borrow();
        let (f, b) = (
            self.sent_frames.load(Ordering::Relaxed),
            self.sent_bytes.load(Ordering::Relaxed),
        );
        StreamFigures {
            frames_per_s: ticks as f64 / s,
            frames_sent: f,
            bytes_per_frame: if f > 0 { b as f64 / f as f64 } else { 0.0 },
            bytes_per_s: b as f64 / s,
            elapsed_s: s,
        }
    }
}

/// Serves the view until the listener fails.
pub async fn serve(listener: TcpListener, web: Arc<Web>) {
    let app = Router::new()
        .route("/", get(page))
        .route("/index.html", get(page))
        .route("/frame", get(frame))
        .route("/report", get(report))
        .route("/ws", get(ws))
        .fallback(|| async { (StatusCode::NOT_FOUND, "not here\n") })
        .with_state(web);
    if let Err(e) = axum::serve(listener, app).await {
        tracing::warn!("the view's server stopped: {e}");
    }
}

/// A body nobody should cache: every request is the view now.
fn fresh(kind: &'static str, body: String) -> Response {
    (
        [
            (header::CONTENT_TYPE, kind),
            (header::CACHE_CONTROL, "no-store"),
        ],
        body,
    )
        .into_response()
}

async fn page() -> Response {
    fresh("text/html; charset=utf-8", PAGE.to_owned())
}

async fn frame(State(web): State<Arc<Web>>) -> Response {
    fresh("application/json", (web.frame)(None))
}

async fn report(State(web): State<Arc<Web>>) -> Response {
    let body = {
        let r = lock(&web.reports);
        serde_json::json!({
            "count": r.count, "clients": r.clients, "last": r.last, "stream": web.stream(),
        })
    };
    fresh("application/json", body.to_string())
}

async fn ws(State(web): State<Arc<Web>>, upgrade: WebSocketUpgrade) -> Response {
    upgrade.on_upgrade(move |socket| async move {
        if let Err(e) = page_socket(socket, web).await {
            tracing::debug!("view socket: {e}");
        }
    })
}

/// One page: a frame at every tick, its reports, selection and controls back.
async fn page_socket(socket: WebSocket, web: Arc<Web>) -> Result<(), axum::Error> {
    lock(&web.reports).clients += 1;
    let (mut tx, mut rx) = socket.split();
    let mut ticks = web.ticks.clone();
    // The robot this page shows in detail (it says which; until then, none).
    let mut selected: Option<String> = None;
    loop {
        tokio::select! {
            changed = ticks.changed() => {
                if changed.is_err() {
                    return Ok(());
                }
                ticks.borrow_and_update();
                let text = (web.frame)(Some(selected.as_deref().unwrap_or("-")));
                web.sent_frames.fetch_add(1, Ordering::Relaxed);
                web.sent_bytes.fetch_add(text.len() as u64, Ordering::Relaxed);
                tx.send(Message::Text(text.into())).await?;
            }
            msg = rx.next() => {
                let Some(msg) = msg else { return Ok(()) };
                match msg? {
                    Message::Text(t) => on_page_text(&web, &mut selected, t.as_str()),
                    Message::Close(_) => return Ok(()),
                    _ => {}
                }
            }
        }
    }
}

/// What a page sent: a report of what it drew, the robot to show, or a control. Bad input
/// from a page is dropped, never fatal.
fn on_page_text(web: &Web, selected: &mut Option<String>, text: &str) {
    let Ok(v) = serde_json::from_str::<Value>(text) else {
        return;
    };
    if let Some(report) = v.get("report") {
        let mut r = lock(&web.reports);
        r.last = report.clone();
        r.count += 1;
    } else if let Some(sel) = v.get("select") {
        *selected = sel.as_str().filter(|s| s.len() <= 4).map(str::to_owned);
    } else {
        let _ = web.controls.send(v);
    }
}
