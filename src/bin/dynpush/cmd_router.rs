//! `dynpush router`: a zenoh router for a deployment with access control (the configs from
//! `dynpush acl`). Every other process is its client; it checks who they are (user and
//! password) and drops what each may not send. At the end it prints what it refused, as its
//! own transport statistics count it (`zenoh_rx_network_message_dropped_payload`, reason
//! `access-control`). A link refused for bad credentials never becomes a transport, so zenoh
//! does not count it there.

use std::process::ExitCode;
use std::time::Duration;

use anyhow::Context;
use clap::Args;
use dynpush::summary::RouterSummary;

use crate::shell::{args, until_stopped, zerr, ZenohArgs};

#[derive(Args, Debug)]
pub struct RouterArgs {
    #[command(flatten)]
    zenoh: ZenohArgs,
    /// Stop after this many seconds (default: on SIGINT/SIGTERM).
    #[arg(long, value_parser = args::duration_s)]
    duration: Option<f64>,
}

pub fn run(a: RouterArgs) -> anyhow::Result<ExitCode> {
    let rt = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .enable_all()
        .build()
        .context("starting the tokio runtime")?;
    rt.block_on(router(a))
}

async fn router(a: RouterArgs) -> anyhow::Result<ExitCode> {
    if a.zenoh.zenoh.is_none() {
        return Err(crate::UsageError(
            "dynpush router needs --zenoh ROUTER.json5 (written by `dynpush acl DIR`)".into(),
        )
        .into());
    }
    let session = a.zenoh.open().await?;
    let zid = session.zid();
    println!("dynpush router: ready, zid {zid}");
    until_stopped(a.duration).await;
    let summary = tally(&session, &zid.to_string()).await.unwrap_or_else(|e| {
        tracing::warn!("reading the router's statistics: {e:#}");
        RouterSummary::default()
    });
    session.close().await.map_err(zerr)?;
    println!("{}", serde_json::to_string(&summary)?);
    Ok(ExitCode::SUCCESS)
}

/// The router's own metrics, asked of its admin space.
async fn tally(session: &zenoh::Session, zid: &str) -> anyhow::Result<RouterSummary> {
    let sel = format!(
        "@/{zid}/router/metrics?compression=false;descriptors=false;disconnected=true;\
         per_link=false;per_key=false"
    );
    let replies = session
        .get(sel)
        .timeout(Duration::from_secs(2))
        .await
        .map_err(zerr)?;
    let reply = replies
        .recv_async()
        .await
        .map_err(|e| anyhow::anyhow!("no metrics reply: {e}"))?;
    let sample = reply
        .result()
        .map_err(|e| anyhow::anyhow!("metrics: {e:?}"))?;
    let text = String::from_utf8_lossy(&sample.payload().to_bytes()).into_owned();
    tracing::debug!(key = %sample.key_expr(), encoding = %sample.encoding(), len = text.len(), "router metrics:\n{text}");
    Ok(parse_metrics(&text))
}

/// Sums of the OpenMetrics text's access-control drops and received messages.
fn parse_metrics(text: &str) -> RouterSummary {
    let mut s = RouterSummary::default();
    for line in text.lines() {
        let Some((name_labels, value)) = line.rsplit_once(' ') else {
            continue;
        };
        let Ok(value) = value.trim().parse::<f64>() else {
            continue;
        };
        let (name, labels) = name_labels
            .split_once('{')
            .map_or((name_labels, ""), |(n, l)| (n, l));
        let label = |k: &str| {
            labels
                .split(',')
                .find_map(|kv| kv.strip_prefix(&format!("{k}=\"")))
                .map(|v| v.trim_end_matches(['"', '}']).to_string())
        };
        if name == "zenoh_rx_network_message_dropped_payload_bytes_count"
            && label("reason").as_deref() == Some("access-control")
        {
            *s.denied
                .entry(label("message").unwrap_or_else(|| "?".into()))
                .or_default() += value as u64;
        }
        if name == "zenoh_rx_network_message_total" {
            s.received += value as u64;
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn access_control_drops_are_summed_by_message() {
        let text = "zenoh_rx_network_message_dropped_payload_bytes_count{local_id=\"1\",priority=\"data\",message=\"put\",protocol=\"tcp\",reason=\"access-control\"} 3\n\
                    zenoh_rx_network_message_dropped_payload_bytes_count{local_id=\"1\",priority=\"data_high\",message=\"put\",protocol=\"tcp\",reason=\"access-control\"} 2\n\
                    zenoh_rx_network_message_dropped_payload_bytes_count{local_id=\"1\",message=\"declare\",reason=\"access-control\"} 1\n\
                    zenoh_rx_network_message_dropped_payload_bytes_count{local_id=\"1\",message=\"put\",reason=\"downsampling\"} 9\n\
                    zenoh_rx_network_message_total{local_id=\"1\",message=\"put\"} 40\n\
                    zenoh_rx_network_message_total{local_id=\"1\",message=\"declare\"} 2\n\
                    # EOF\n";
        let s = parse_metrics(text);
        assert_eq!(s.denied.get("put"), Some(&5));
        assert_eq!(s.denied.get("declare"), Some(&1));
        assert_eq!(s.denied.len(), 2);
        assert_eq!(s.received, 42);
    }
}
