//! An SVG like the report's Figure 4.1: the field, the first trial's mu-field as a heat map,
//! ball and robot paths, obstacles, and the impact points as crosses.

use std::fmt::Write;

use super::trial::TrialRecord;
use crate::field::{Field, GoalSide};
use crate::geom::Vec2;

const PX_PER_M: f64 = 40.0;
const MARGIN_M: f64 = 1.5;

pub fn write_svg(field: &Field, records: &[&TrialRecord], title: &str) -> String {
    let (hx, hy) = (
        field.half_width() + MARGIN_M,
        field.half_length() + MARGIN_M,
    );
    let (w, h) = (2.0 * hx * PX_PER_M, 2.0 * hy * PX_PER_M + 30.0);
    // Field +y is up on the page.
    let px = |p: Vec2| ((p.x + hx) * PX_PER_M, (hy - p.y) * PX_PER_M + 30.0);
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w:.0}" height="{h:.0}" viewBox="0 0 {w:.0} {h:.0}">"#
    );
    let _ = writeln!(s, r##"<rect width="100%" height="100%" fill="#2e7d32"/>"##);
    let _ = writeln!(
        s,
        r#"<text x="10" y="20" font-family="sans-serif" font-size="16" fill="white">{}</text>"#,
        xml_escape(title)
    );
    if let Some(grid) = records.first().and_then(|r| r.mu.as_ref()) {
        let (lo, hi) = grid
            .values
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                (a.min(v), b.max(v))
            });
        let span = (hi - lo).max(1e-9);
        let cell = grid.step_m * PX_PER_M;
        for j in 0..grid.ny {
            for i in 0..grid.nx {
                let v = (grid.values[j * grid.nx + i] - lo) / span;
                let (x, y) = px(grid.pos(i, j));
                // Blue (low) to yellow (high), semi-transparent over the grass.
                let (r, g, b) = (
                    (255.0 * v) as u8,
                    (255.0 * v) as u8,
                    (255.0 * (1.0 - v)) as u8,
                );
                let _ = writeln!(
                    s,
                    r#"<rect x="{:.1}" y="{:.1}" width="{cell:.1}" height="{cell:.1}" fill="rgb({r},{g},{b})" fill-opacity="0.45"/>"#,
                    x - cell / 2.0,
                    y - cell / 2.0
                );
            }
        }
    }
    let (tl, br) = (
        px(Vec2::new(-field.half_width(), field.half_length())),
        px(Vec2::new(field.half_width(), -field.half_length())),
    );
    let _ = writeln!(
        s,
        r#"<rect x="{:.1}" y="{:.1}" width="{:.1}" height="{:.1}" fill="none" stroke="white" stroke-width="2"/>"#,
        tl.0,
        tl.1,
        br.0 - tl.0,
        br.1 - tl.1
    );
    let (l, r) = (
        px(Vec2::new(-field.half_width(), 0.0)),
        px(Vec2::new(field.half_width(), 0.0)),
    );
    let _ = writeln!(
        s,
        r#"<line x1="{:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="white" stroke-width="2"/>"#,
        l.0, l.1, r.0, r.1
    );
    for side in [GoalSide::PlusY, GoalSide::MinusY] {
        let (min, max) = field.goal_box(side);
        let (a, b) = (px(Vec2::new(min.x, max.y)), px(Vec2::new(max.x, min.y)));
        let _ = writeln!(
            s,
            r#"<rect x="{:.1}" y="{:.1}" width="{:.1}" height="{:.1}" fill="white" fill-opacity="0.3" stroke="white"/>"#,
            a.0,
            a.1,
            b.0 - a.0,
            b.1 - a.1
        );
    }
    let polyline = |pts: &[Vec2], colour: &str, width: f64, s: &mut String| {
        if pts.len() < 2 {
            return;
        }
        let d: Vec<String> = pts
            .iter()
            .map(|p| px(*p))
            .map(|(x, y)| format!("{x:.1},{y:.1}"))
            .collect();
        let _ = writeln!(
            s,
            r#"<polyline points="{}" fill="none" stroke="{colour}" stroke-width="{width}" stroke-opacity="0.8"/>"#,
            d.join(" ")
        );
    };
    let colours = ["#1565c0", "#ef6c00", "#6a1b9a", "#00838f"];
    for rec in records {
        for (k, (_, path)) in rec.robots.iter().enumerate() {
            polyline(path, colours[k % colours.len()], 1.5, &mut s);
        }
        polyline(&rec.ball, "#ffffff", 1.0, &mut s);
        for &(c, radius) in &rec.obstacles {
            let (x, y) = px(c);
            let _ = writeln!(
                s,
                r##"<circle cx="{x:.1}" cy="{y:.1}" r="{:.1}" fill="#b71c1c" fill-opacity="0.5"/>"##,
                radius * PX_PER_M
            );
        }
        for &i in &rec.impacts {
            let (x, y) = px(i);
            let _ = writeln!(
                s,
                r##"<path d="M{:.1},{:.1} l8,8 m-8,0 l8,-8" stroke="#ffeb3b" stroke-width="2"/>"##,
                x - 4.0,
                y - 4.0
            );
        }
        if let Some(i) = rec.intercept {
            let (x, y) = px(i);
            let _ = writeln!(
                s,
                r##"<circle cx="{x:.1}" cy="{y:.1}" r="3" fill="#00e676"/>"##
            );
        }
    }
    s.push_str("</svg>\n");
    s
}

fn xml_escape(t: &str) -> String {
    t.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}
