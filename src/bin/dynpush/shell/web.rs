//! The view's web server: one page (`index.html`, served from the binary: no CDN, no internet),
//! `/frame` and `/report` as JSON for scripts, and `/ws`, a WebSocket streaming frames to the
//! page and carrying its controls (pause, step, seek, speed) and its reports back.

use std::net::SocketAddr;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex};

use dynpush::summary::StreamFigures;
use futures_util::{SinkExt, StreamExt};
use serde_json::Value;
use tokio::io::{AsyncReadExt, AsyncWriteExt};
use tokio::net::{TcpListener, TcpStream};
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

pub async fn serve(listener: TcpListener, web: Arc<Web>) {
    while let Ok((stream, peer)) = listener.accept().await {
        let web = web.clone();
        tokio::spawn(async move {
            if let Err(e) = connection(stream, peer, web).await {
                tracing::debug!(%peer, "view connection: {e}");
            }
        });
    }
}

/// The request's head, read without taking it off the socket (a WebSocket handshake reads it
/// again itself).
async fn peek_head(stream: &TcpStream) -> anyhow::Result<String> {
    let mut buf = vec![0u8; 8192];
    for _ in 0..200 {
        let n = stream.peek(&mut buf).await?;
        if n == 0 {
            anyhow::bail!("closed");
        }
        let head = String::from_utf8_lossy(&buf[..n]).into_owned();
        if head.contains("\r\n\r\n") || n == buf.len() {
            return Ok(head);
        }
        tokio::time::sleep(std::time::Duration::from_millis(5)).await;
    }
    anyhow::bail!("no complete request head")
}

async fn connection(mut stream: TcpStream, _peer: SocketAddr, web: Arc<Web>) -> anyhow::Result<()> {
    let head = peek_head(&stream).await?;
    let path = head
        .lines()
        .next()
        .and_then(|l| l.split_whitespace().nth(1))
        .unwrap_or("/");
    // The query (`?select=A3`) is the page's business.
    let path = path.split('?').next().unwrap_or("/").to_owned();
    let upgrade = head.lines().any(|l| {
        l.to_ascii_lowercase().starts_with("upgrade:")
            && l.to_ascii_lowercase().contains("websocket")
    });
    if upgrade && path == "/ws" {
        return socket(stream, web).await;
    }
    // Take the head off the socket; a GET has no body.
    let mut sink = vec![0u8; head.find("\r\n\r\n").map_or(head.len(), |i| i + 4)];
    stream.read_exact(&mut sink).await?;
    let (status, kind, body) = match path.as_str() {
        "/" | "/index.html" => ("200 OK", "text/html; charset=utf-8", PAGE.to_owned()),
        "/frame" => ("200 OK", "application/json", (web.frame)(None)),
        "/report" => {
            let r = lock(&web.reports);
            let v = serde_json::json!({
                "count": r.count, "clients": r.clients, "last": r.last, "stream": web.stream(),
            });
            ("200 OK", "application/json", v.to_string())
        }
        _ => ("404 Not Found", "text/plain", "not here\n".to_owned()),
    };
    let reply = format!(
        "HTTP/1.1 {status}\r\nContent-Type: {kind}\r\nContent-Length: {}\r\nCache-Control: no-store\r\nConnection: close\r\n\r\n{body}",
        body.len()
    );
    stream.write_all(reply.as_bytes()).await?;
    Ok(())
}

async fn socket(stream: TcpStream, web: Arc<Web>) -> anyhow::Result<()> {
    use tokio_tungstenite::tungstenite::Message;
    let ws = tokio_tungstenite::accept_async(stream).await?;
    lock(&web.reports).clients += 1;
    let (mut tx, mut rx) = ws.split();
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
                tx.send(Message::text(text)).await?;
            }
            msg = rx.next() => {
                let Some(msg) = msg else { return Ok(()) };
                match msg? {
                    Message::Text(t) => {
                        // Bad input from a page is dropped, never fatal.
                        let Ok(v) = serde_json::from_str::<Value>(&t) else { continue };
                        if let Some(report) = v.get("report") {
                            let mut r = lock(&web.reports);
                            r.last = report.clone();
                            r.count += 1;
                        } else if let Some(sel) = v.get("select") {
                            selected = sel.as_str().filter(|s| s.len() <= 4).map(str::to_owned);
                        } else {
                            let _ = web.controls.send(v);
                        }
                    }
                    Message::Close(_) => return Ok(()),
                    _ => {}
                }
            }
        }
    }
}
