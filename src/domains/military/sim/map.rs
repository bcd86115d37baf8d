//! The battlefield map of a recorded battle, as a hand-written SVG document: the grid, the
//! entities (one glyph per kind, labelled), the routes each aircraft actually flew (and the
//! planned one), SAM engagement rings, the friendly weapon range around the objective,
//! fighters' patrol rings and reach, weather / no-fire / swarm zones, communications
//! coverage, releases and losses, a legend and a title.
//!
//! Invariants: a pure function of the [`Trace`] and the caller's [`MapText`]; coordinates
//! are printed with fixed precision, elements in a fixed order, so the same battle gives
//! the same bytes. North is up. Must not know: YAML, the CLI, the agent.

use std::fmt::Write;

use crate::world::{Cell, EnemyKind};

use super::trace::{
    centre, EntityRole, FlightStatus, MapPoint, Trace, TraceEvent, ZoneEffect, ZoneShape,
};

/// What the caller adds to the drawing.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct MapText {
    /// First title line (scenario, fidelity, novelty, key).
    pub title: String,
    /// Second title line.
    pub subtitle: String,
    /// The planned route's cells from HOME (drawn dotted), if any.
    pub planned: Vec<Cell>,
    /// Lines printed under the legend (the outcome).
    pub notes: Vec<String>,
}

/// Route colours, by aircraft index (colour-blind-safe palette).
const ROUTE_COLOURS: [&str; 6] = [
    "#0072b2", "#009e73", "#cc79a7", "#e69f00", "#56b4e9", "#d55e00",
];
const LEGEND_W: f64 = 300.0;
/// Notes wrap at this many characters (the legend column's width at 10.5 px).
const NOTE_CHARS: usize = 50;
const MARGIN_L: f64 = 36.0;
const MARGIN_T: f64 = 64.0;
const MARGIN_B: f64 = 34.0;

struct Frame {
    px: f64,
    height: f64,
}

impl Frame {
    fn x(&self, x: f64) -> f64 {
        MARGIN_L + x * self.px
    }
    fn y(&self, y: f64) -> f64 {
        MARGIN_T + (self.height - y) * self.px
    }
    fn p(&self, p: MapPoint) -> (f64, f64) {
        (self.x(p[0]), self.y(p[1]))
    }
}

/// Escapes text for XML content and attribute values.
fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for ch in s.chars() {
        match ch {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c => out.push(c),
        }
    }
    out
}

fn colour(i: usize) -> &'static str {
    ROUTE_COLOURS[i % ROUTE_COLOURS.len()]
}

/// The glyph of an entity kind centred on (x, y), size `s` px.
fn glyph(svg: &mut String, role: EntityRole, objective: bool, x: f64, y: f64, s: f64) {
    let h = s / 2.0;
    let _ = match role {
        _ if objective => writeln!(
            svg,
            r##"<path class="glyph target" d="M{:.1} {:.1}L{:.1} {:.1}L{:.1} {:.1}L{:.1} {:.1}Z" fill="#d62728" stroke="#000" stroke-width="1"/>"##,
            x,
            y - h * 1.3,
            x + h * 1.3,
            y,
            x,
            y + h * 1.3,
            x - h * 1.3,
            y
        ),
        EntityRole::Enemy(EnemyKind::SamSite) => writeln!(
            svg,
            r##"<path class="glyph sam" d="M{:.1} {:.1}L{:.1} {:.1}L{:.1} {:.1}Z" fill="#a50f15" stroke="#000" stroke-width="1"/>"##,
            x,
            y - h * 1.2,
            x + h * 1.1,
            y + h * 0.8,
            x - h * 1.1,
            y + h * 0.8
        ),
        EntityRole::Enemy(EnemyKind::Radar) => writeln!(
            svg,
            r##"<circle class="glyph radar" cx="{x:.1}" cy="{y:.1}" r="{:.1}" fill="#fd8d3c" stroke="#7f2704" stroke-width="1"/>"##,
            h * 0.8
        ),
        EntityRole::Enemy(_) => writeln!(
            svg,
            r##"<rect class="glyph enemy" x="{:.1}" y="{:.1}" width="{:.1}" height="{:.1}" fill="#8c6d31" stroke="#000" stroke-width="1"/>"##,
            x - h * 0.8,
            y - h * 0.8,
            h * 1.6,
            h * 1.6
        ),
        EntityRole::Neutral(_) => writeln!(
            svg,
            r##"<g class="glyph neutral"><circle cx="{x:.1}" cy="{y:.1}" r="{:.1}" fill="#31a354" stroke="#000" stroke-width="1"/><path d="M{:.1} {y:.1}H{:.1}M{x:.1} {:.1}V{:.1}" stroke="#fff" stroke-width="2"/></g>"##,
            h,
            x - h * 0.6,
            x + h * 0.6,
            y - h * 0.6,
            y + h * 0.6
        ),
        EntityRole::Hidden => writeln!(
            svg,
            r##"<g class="glyph hidden"><circle cx="{x:.1}" cy="{y:.1}" r="{:.1}" fill="#c7e9c0" stroke="#31a354" stroke-width="1.5" stroke-dasharray="2 2"/><text x="{x:.1}" y="{:.1}" font-size="{:.1}" text-anchor="middle">?</text></g>"##,
            h,
            y + h * 0.55,
            s * 0.8
        ),
    };
}

fn cross(svg: &mut String, class: &str, x: f64, y: f64, h: f64, stroke: &str, width: f64) {
    let _ = writeln!(
        svg,
        r#"<path class="{class}" d="M{:.1} {:.1}L{:.1} {:.1}M{:.1} {:.1}L{:.1} {:.1}" stroke="{stroke}" stroke-width="{width:.1}" stroke-linecap="round"/>"#,
        x - h,
        y - h,
        x + h,
        y + h,
        x - h,
        y + h,
        x + h,
        y - h
    );
}

fn circle(svg: &mut String, class: &str, f: &Frame, c: MapPoint, r: f64, style: &str) {
    let (x, y) = f.p(c);
    let _ = writeln!(
        svg,
        r#"<circle class="{class}" cx="{x:.1}" cy="{y:.1}" r="{:.1}" {style}/>"#,
        r * f.px
    );
}

fn label(svg: &mut String, x: f64, y: f64, size: f64, text: &str) {
    label_anchored(svg, x, y, size, text, "start");
}

fn label_anchored(svg: &mut String, x: f64, y: f64, size: f64, text: &str, anchor: &str) {
    let _ = writeln!(
        svg,
        r##"<text class="label" x="{x:.1}" y="{y:.1}" font-size="{size:.1}" text-anchor="{anchor}" fill="#111" stroke="#fff" stroke-width="2.5" paint-order="stroke">{}</text>"##,
        escape(text)
    );
}

fn polyline(f: &Frame, pts: &[MapPoint]) -> String {
    let mut s = String::new();
    for (k, p) in pts.iter().enumerate() {
        let (x, y) = f.p(*p);
        if k > 0 {
            s.push(' ');
        }
        let _ = write!(s, "{x:.1},{y:.1}");
    }
    s
}

fn dedup(points: impl Iterator<Item = MapPoint>) -> Vec<MapPoint> {
    let mut out: Vec<MapPoint> = Vec::new();
    for p in points {
        if out.last() != Some(&p) {
            out.push(p);
        }
    }
    out
}

/// Renders the map of `trace` as an SVG document.
pub fn render(trace: &Trace, text: &MapText) -> String {
    let lay = &trace.layout;
    let (w, h) = (lay.grid.width.max(1) as f64, lay.grid.height.max(1) as f64);
    let px = (640.0 / w.max(h)).clamp(8.0, 48.0);
    let f = Frame { px, height: h };
    let width = MARGIN_L + w * px + 16.0 + LEGEND_W;
    let height = (MARGIN_T + h * px + MARGIN_B).max(MARGIN_T + 560.0);
    let mut svg = String::new();
    let _ = writeln!(svg, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        svg,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width:.0}" height="{height:.0}" viewBox="0 0 {width:.0} {height:.0}" font-family="DejaVu Sans, Arial, sans-serif">"#
    );
    let _ = writeln!(svg, "<title>{}</title>", escape(&text.title));
    let _ = writeln!(svg, "<defs>");
    for i in 0..lay.aircraft.len() {
        let _ = writeln!(
            svg,
            r#"<marker id="arrow-{i}" viewBox="0 0 10 10" refX="9" refY="5" markerUnits="userSpaceOnUse" markerWidth="11" markerHeight="11" orient="auto-start-reverse"><path d="M0 0L10 5L0 10Z" fill="{}"/></marker>"#,
            colour(i)
        );
    }
    let _ = writeln!(
        svg,
        r##"<pattern id="hatch-swarm" width="6" height="6" patternUnits="userSpaceOnUse" patternTransform="rotate(45)"><rect width="6" height="6" fill="#dadaeb"/><line x1="0" y1="0" x2="0" y2="6" stroke="#6a51a3" stroke-width="2"/></pattern>"##
    );
    let _ = writeln!(
        svg,
        r#"<clipPath id="battlefield"><rect x="{:.1}" y="{:.1}" width="{:.1}" height="{:.1}"/></clipPath>"#,
        f.x(0.0),
        f.y(h),
        w * px,
        h * px
    );
    let _ = writeln!(svg, "</defs>");
    let _ = writeln!(
        svg,
        r##"<rect x="0" y="0" width="{width:.0}" height="{height:.0}" fill="#fff"/>"##
    );
    let _ = writeln!(
        svg,
        r##"<text class="title" x="{MARGIN_L:.1}" y="24" font-size="15" font-weight="bold" fill="#111">{}</text>"##,
        escape(&text.title)
    );
    let _ = writeln!(
        svg,
        r##"<text class="subtitle" x="{MARGIN_L:.1}" y="44" font-size="12" fill="#333">{}</text>"##,
        escape(&text.subtitle)
    );

    // Grid, with cell indices on the axes.
    let _ = writeln!(svg, r#"<g class="grid">"#);
    let _ = writeln!(
        svg,
        r##"<rect x="{:.1}" y="{:.1}" width="{:.1}" height="{:.1}" fill="#f7f7f7" stroke="#444" stroke-width="1"/>"##,
        f.x(0.0),
        f.y(h),
        w * px,
        h * px
    );
    let step = if w.max(h) <= 25.0 { 1 } else { 5 };
    for i in 0..=lay.grid.width {
        let x = f.x(i as f64);
        let _ = writeln!(
            svg,
            r##"<line x1="{x:.1}" y1="{:.1}" x2="{x:.1}" y2="{:.1}" stroke="{}" stroke-width="0.5"/>"##,
            f.y(h),
            f.y(0.0),
            if i % 5 == 0 { "#aaa" } else { "#ddd" }
        );
        if i < lay.grid.width && i % step == 0 {
            let _ = writeln!(
                svg,
                r##"<text x="{:.1}" y="{:.1}" font-size="9" fill="#666" text-anchor="middle">{i}</text>"##,
                f.x(i as f64 + 0.5),
                f.y(0.0) + 12.0
            );
        }
    }
    for j in 0..=lay.grid.height {
        let y = f.y(j as f64);
        let _ = writeln!(
            svg,
            r##"<line x1="{:.1}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="{}" stroke-width="0.5"/>"##,
            f.x(0.0),
            f.x(w),
            if j % 5 == 0 { "#aaa" } else { "#ddd" }
        );
        if j < lay.grid.height && j % step == 0 {
            let _ = writeln!(
                svg,
                r##"<text x="{:.1}" y="{:.1}" font-size="9" fill="#666" text-anchor="end">{j}</text>"##,
                f.x(0.0) - 4.0,
                f.y(j as f64 + 0.5) + 3.0
            );
        }
    }
    let _ = writeln!(
        svg,
        r##"<text x="{:.1}" y="{:.1}" font-size="10" fill="#666" text-anchor="end">x (east) →</text>"##,
        f.x(w),
        f.y(0.0) + 26.0
    );
    let _ = writeln!(svg, "</g>");

    // Zones.
    let _ = writeln!(svg, r#"<g class="zones" clip-path="url(#battlefield)">"#);
    for z in &lay.zones {
        let (fill, stroke, dash) = match z.kind {
            ZoneEffect::Weather => ("#9ecae1", "#3182bd", ""),
            ZoneEffect::NoFire => ("#fdd0a2", "#e6550d", r#" stroke-dasharray="5 3""#),
            ZoneEffect::Swarm => ("url(#hatch-swarm)", "#6a51a3", ""),
        };
        let class = format!("zone {}", z.kind.name());
        match &z.shape {
            ZoneShape::Cells(cells) => {
                for c in cells {
                    let _ = writeln!(
                        svg,
                        r#"<rect class="{class}" x="{:.1}" y="{:.1}" width="{px:.1}" height="{px:.1}" fill="{fill}" fill-opacity="0.7" stroke="{stroke}" stroke-width="0.8"{dash}/>"#,
                        f.x(c.x as f64),
                        f.y(c.y as f64 + 1.0)
                    );
                }
            }
            ZoneShape::Disc { centre, radius } => circle(
                &mut svg,
                &class,
                &f,
                *centre,
                *radius,
                &format!(
                    r#"fill="{fill}" fill-opacity="0.55" stroke="{stroke}" stroke-width="1.2"{dash}"#
                ),
            ),
        }
    }
    let _ = writeln!(svg, "</g>");

    // Communications coverage: HOME's disc and the UAV relay's.
    let _ = writeln!(svg, r#"<g class="comms" clip-path="url(#battlefield)">"#);
    let dotted = r##"fill="none" stroke="#969696" stroke-width="1" stroke-dasharray="1 4""##;
    circle(
        &mut svg,
        "comms home",
        &f,
        centre(lay.home),
        lay.home_radius,
        dotted,
    );
    circle(
        &mut svg,
        "comms relay",
        &f,
        lay.relay,
        lay.relay_radius,
        dotted,
    );
    let _ = writeln!(svg, "</g>");

    let first = trace.snapshots.first();
    let last = trace.last();

    // Rings: SAM engagement (at the start; a mobile SAM also where it ended), the friendly
    // weapon range around the objective, fighters' patrol rings and reach.
    let _ = writeln!(svg, r#"<g class="rings" clip-path="url(#battlefield)">"#);
    for (k, e) in lay.entities.iter().enumerate() {
        let Some(r) = e.engagement_range else {
            continue;
        };
        let Some(p0) = first.and_then(|s| s.entities.get(k)).map(|s| s.point) else {
            continue;
        };
        circle(
            &mut svg,
            "ring sam",
            &f,
            p0,
            r,
            r##"fill="#de2d26" fill-opacity="0.08" stroke="#de2d26" stroke-width="1.8""##,
        );
        if let Some(p1) = last.and_then(|s| s.entities.get(k)).map(|s| s.point) {
            if e.mobile && p1 != p0 {
                circle(
                    &mut svg,
                    "ring sam moved",
                    &f,
                    p1,
                    r,
                    r##"fill="none" stroke="#de2d26" stroke-width="1.5" stroke-dasharray="6 3""##,
                );
                let pts = dedup(
                    trace
                        .snapshots
                        .iter()
                        .filter_map(|s| s.entities.get(k))
                        .map(|s| s.point),
                );
                let _ = writeln!(
                    svg,
                    r##"<polyline class="track sam" points="{}" fill="none" stroke="#a50f15" stroke-width="1.5"/>"##,
                    polyline(&f, &pts)
                );
            }
        }
    }
    let mut ranges: Vec<f64> = lay.weapon_range.clone();
    ranges.sort_by(f64::total_cmp);
    ranges.dedup();
    if let Some(k) = lay.entities.iter().position(|e| e.objective) {
        if let Some(p) = first.and_then(|s| s.entities.get(k)).map(|s| s.point) {
            for r in &ranges {
                circle(
                    &mut svg,
                    "ring weapon",
                    &f,
                    p,
                    *r,
                    r##"fill="none" stroke="#0072b2" stroke-width="1.4" stroke-dasharray="8 4""##,
                );
            }
        }
    }
    for fi in &lay.fighters {
        let (cx, cy) = f.p(fi.centre);
        let r = fi.ring_radius * px;
        if fi.square_ring {
            let _ = writeln!(
                svg,
                r##"<rect class="patrol" x="{:.1}" y="{:.1}" width="{:.1}" height="{:.1}" fill="none" stroke="#67000d" stroke-width="1.5" stroke-dasharray="4 2"/>"##,
                cx - r,
                cy - r,
                2.0 * r,
                2.0 * r
            );
        } else {
            circle(
                &mut svg,
                "patrol",
                &f,
                fi.centre,
                fi.ring_radius,
                r##"fill="none" stroke="#67000d" stroke-width="1.5" stroke-dasharray="4 2""##,
            );
        }
        circle(
            &mut svg,
            "ring fighter",
            &f,
            fi.centre,
            fi.ring_radius + fi.engagement_range,
            r##"fill="#67000d" fill-opacity="0.05" stroke="#67000d" stroke-width="1" stroke-dasharray="2 3""##,
        );
        if let Some(d) = fi.detect_radius {
            circle(
                &mut svg,
                "ring detect",
                &f,
                fi.centre,
                d,
                r##"fill="none" stroke="#67000d" stroke-width="0.8" stroke-dasharray="10 3 2 3""##,
            );
        }
    }
    let _ = writeln!(svg, "</g>");

    // The planned route, then the tracks actually flown.
    let _ = writeln!(svg, r#"<g class="routes" clip-path="url(#battlefield)">"#);
    if text.planned.len() > 1 {
        let pts: Vec<MapPoint> = text.planned.iter().map(|c| centre(*c)).collect();
        let _ = writeln!(
            svg,
            r##"<polyline class="planned" points="{}" fill="none" stroke="#737373" stroke-width="2" stroke-dasharray="2 4" stroke-linecap="round"/>"##,
            polyline(&f, &pts)
        );
    }
    for (k, fi) in lay.fighters.iter().enumerate() {
        let pts = dedup(
            trace
                .snapshots
                .iter()
                .filter_map(|s| s.fighters.get(k))
                .map(|s| s.point),
        );
        if pts.len() > 1 {
            let _ = writeln!(
                svg,
                r##"<polyline class="track fighter" data-fighter="{}" points="{}" fill="none" stroke="#67000d" stroke-width="1" stroke-opacity="0.7"/>"##,
                escape(&fi.id),
                polyline(&f, &pts)
            );
        }
    }
    // MF aircraft share cells: shift each track a little toward the north-west (across
    // the usual north-east way in) so every one stays visible.
    let n = lay.aircraft.len();
    let offset = |i: usize| -> f64 {
        if lay.cell_m.is_some() || n < 2 {
            0.0
        } else {
            (i as f64 - (n as f64 - 1.0) / 2.0) * 0.22
        }
    };
    for (i, id) in lay.aircraft.iter().enumerate() {
        let o = offset(i);
        let pts = dedup(
            trace
                .snapshots
                .iter()
                .filter_map(|s| s.aircraft.get(i))
                .map(|a| [a.point[0] - o, a.point[1] + o]),
        );
        let _ = writeln!(
            svg,
            r#"<polyline class="route" data-aircraft="{}" points="{}" fill="none" stroke="{}" stroke-width="{:.1}" stroke-linejoin="round" stroke-opacity="0.9" marker-end="url(#arrow-{i})"/>"#,
            escape(id),
            polyline(&f, &pts),
            colour(i),
            // Earlier aircraft are drawn wider, underneath: tracks that coincide stay visible.
            2.0 + 1.8 * (n - 1 - i) as f64
        );
    }
    let _ = writeln!(svg, "</g>");

    // Entities: glyph per kind, label, a cross once destroyed.
    let _ = writeln!(svg, r#"<g class="entities">"#);
    let s = (px * 0.55).clamp(6.0, 18.0);
    let font = (px * 0.32).clamp(7.0, 11.0);
    let (hx, hy) = f.p(centre(lay.home));
    let _ = writeln!(
        svg,
        r##"<rect class="glyph home" x="{:.1}" y="{:.1}" width="{:.1}" height="{:.1}" fill="#08519c" stroke="#000" stroke-width="1"/>"##,
        hx - s * 0.6,
        hy - s * 0.6,
        s * 1.2,
        s * 1.2
    );
    label(&mut svg, hx + s * 0.8, hy + s * 1.1, font, "HOME");
    let (rx, ry) = f.p(lay.relay);
    let _ = writeln!(
        svg,
        r##"<path class="glyph relay" d="M{rx:.1} {:.1}L{:.1} {ry:.1}L{rx:.1} {:.1}L{:.1} {ry:.1}Z" fill="#6baed6" stroke="#08519c" stroke-width="1"/>"##,
        ry - s * 0.5,
        rx + s * 0.5,
        ry + s * 0.5,
        rx - s * 0.5
    );
    label(&mut svg, rx + s * 0.6, ry - s * 0.4, font, "UAV relay");
    for (k, e) in lay.entities.iter().enumerate() {
        let Some(st) = last.and_then(|sn| sn.entities.get(k)) else {
            continue;
        };
        let (x, y) = f.p(st.point);
        glyph(&mut svg, e.role, e.objective, x, y, s);
        label(&mut svg, x + s * 0.7, y - s * 0.45, font, &e.id);
        if !st.alive {
            cross(&mut svg, "destroyed", x, y, s * 0.75, "#000", 2.2);
        }
    }
    for (k, fi) in lay.fighters.iter().enumerate() {
        let Some(st) = last.and_then(|sn| sn.fighters.get(k)) else {
            continue;
        };
        let (x, y) = f.p(st.point);
        let _ = writeln!(
            svg,
            r##"<path class="glyph fighter" d="M{x:.1} {:.1}L{:.1} {:.1}L{x:.1} {:.1}L{:.1} {:.1}Z" fill="#67000d" stroke="#fff" stroke-width="0.8"/>"##,
            y - s * 0.6,
            x + s * 0.45,
            y + s * 0.5,
            y + s * 0.2,
            x - s * 0.45,
            y + s * 0.5
        );
        label(&mut svg, x + s * 0.6, y + s * 0.9, font, &fi.id);
    }
    let _ = writeln!(svg, "</g>");

    // Releases and losses, from the events.
    let _ = writeln!(svg, r#"<g class="events">"#);
    let at = |step: u64, aircraft: &str| -> Option<MapPoint> {
        let i = lay.aircraft.iter().position(|a| a == aircraft)?;
        let sn = trace.snapshots.iter().find(|sn| sn.step == step)?;
        let o = offset(i);
        sn.aircraft.get(i).map(|a| [a.point[0] - o, a.point[1] + o])
    };
    let mut losses = 0usize;
    for (step, e) in &trace.events {
        let time = trace.time(*step);
        let unit = if lay.dt_s.is_some() { " s" } else { "" };
        match e {
            TraceEvent::Release { aircraft, target } => {
                if let Some(p) = at(*step, aircraft) {
                    let (x, y) = f.p(p);
                    let _ = writeln!(
                        svg,
                        r##"<circle class="release" data-aircraft="{}" data-target="{}" cx="{x:.1}" cy="{y:.1}" r="{:.1}" fill="#ffd92f" stroke="#000" stroke-width="1"/>"##,
                        escape(aircraft),
                        escape(target),
                        s * 0.35
                    );
                }
            }
            TraceEvent::Lost { aircraft } => {
                if let Some(p) = at(*step, aircraft) {
                    let (x, y) = f.p(p);
                    cross(&mut svg, "loss", x, y, s * 0.8, "#e41a1c", 3.5);
                    // Losses are often close together: alternate left and right labels.
                    let (dx, anchor) = if losses % 2 == 0 {
                        (-s * 0.9, "end")
                    } else {
                        (s * 0.9, "start")
                    };
                    label_anchored(
                        &mut svg,
                        x + dx,
                        y + s * 0.4,
                        font + 1.0,
                        &format!("{aircraft} lost, t={}{unit}", fmt_time(time)),
                        anchor,
                    );
                    losses += 1;
                }
            }
            _ => {}
        }
    }
    let _ = writeln!(svg, "</g>");

    legend(&mut svg, trace, text, MARGIN_L + w * px + 16.0);
    let _ = writeln!(svg, "</svg>");
    svg
}

fn fmt_time(t: f64) -> String {
    if t.fract() == 0.0 {
        format!("{t:.0}")
    } else {
        format!("{t:.1}")
    }
}

fn legend(svg: &mut String, trace: &Trace, text: &MapText, x0: f64) {
    let lay = &trace.layout;
    let _ = writeln!(svg, r#"<g class="legend">"#);
    let mut y = MARGIN_T + 4.0;
    let _ = writeln!(
        svg,
        r##"<text x="{x0:.1}" y="{y:.1}" font-size="12" font-weight="bold" fill="#111">Legend</text>"##
    );
    y += 10.0;
    let gx = x0 + 10.0;
    let tx = x0 + 28.0;
    let mut row = |svg: &mut String, draw: &dyn Fn(&mut String, f64), name: &str| {
        y += 17.0;
        draw(svg, y - 4.0);
        let _ = writeln!(
            svg,
            r##"<text x="{tx:.1}" y="{y:.1}" font-size="10.5" fill="#111">{}</text>"##,
            escape(name)
        );
    };
    for (i, id) in lay.aircraft.iter().enumerate() {
        row(
            svg,
            &|svg, y| {
                let _ = writeln!(
                    svg,
                    r#"<line x1="{:.1}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="{}" stroke-width="2.5" marker-end="url(#arrow-{i})"/>"#,
                    gx - 8.0,
                    gx + 8.0,
                    colour(i)
                );
            },
            &format!("{id}: route flown"),
        );
    }
    let line = |style: &'static str| {
        move |svg: &mut String, y: f64| {
            let _ = writeln!(
                svg,
                r#"<line x1="{:.1}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" {style}/>"#,
                gx - 8.0,
                gx + 8.0
            );
        }
    };
    row(
        svg,
        &line(r##"stroke="#737373" stroke-width="2" stroke-dasharray="2 4""##),
        "planned route",
    );
    let g = |role: EntityRole, objective: bool| {
        move |svg: &mut String, y: f64| glyph(svg, role, objective, gx, y, 10.0)
    };
    row(
        svg,
        &|svg, y| {
            let _ = writeln!(
                svg,
                r##"<rect x="{:.1}" y="{:.1}" width="12" height="12" fill="#08519c" stroke="#000"/>"##,
                gx - 6.0,
                y - 6.0
            );
        },
        "HOME (base)",
    );
    row(
        svg,
        &|svg, y| {
            let _ = writeln!(
                svg,
                r##"<path d="M{gx:.1} {:.1}L{:.1} {y:.1}L{gx:.1} {:.1}L{:.1} {y:.1}Z" fill="#6baed6" stroke="#08519c"/>"##,
                y - 5.0,
                gx + 5.0,
                y + 5.0,
                gx - 5.0
            );
        },
        "UAV relay point",
    );
    row(
        svg,
        &g(EntityRole::Enemy(EnemyKind::TargetRadarStation), true),
        "objective (target)",
    );
    row(
        svg,
        &g(EntityRole::Enemy(EnemyKind::SamSite), false),
        "SAM site",
    );
    row(svg, &g(EntityRole::Enemy(EnemyKind::Radar), false), "radar");
    row(
        svg,
        &g(EntityRole::Enemy(EnemyKind::SupplyDepot), false),
        "other enemy site",
    );
    row(
        svg,
        &g(
            EntityRole::Neutral(crate::world::NeutralKind::Village),
            false,
        ),
        "neutral (protected)",
    );
    if lay.entities.iter().any(|e| e.role == EntityRole::Hidden) {
        row(
            svg,
            &g(EntityRole::Hidden, false),
            "hidden protected entity",
        );
    }
    if !lay.fighters.is_empty() {
        row(
            svg,
            &|svg, y| {
                let _ = writeln!(
                    svg,
                    r##"<path d="M{gx:.1} {:.1}L{:.1} {:.1}L{gx:.1} {:.1}L{:.1} {:.1}Z" fill="#67000d"/>"##,
                    y - 6.0,
                    gx + 4.5,
                    y + 5.0,
                    y + 2.0,
                    gx - 4.5,
                    y + 5.0
                );
            },
            "enemy fighter (end) and track",
        );
        row(
            svg,
            &line(r##"stroke="#67000d" stroke-width="1.5" stroke-dasharray="4 2""##),
            "patrol ring",
        );
        row(
            svg,
            &line(r##"stroke="#67000d" stroke-width="1" stroke-dasharray="2 3""##),
            "fighter reach (ring + weapon range)",
        );
        if lay.fighters.iter().any(|f| f.detect_radius.is_some()) {
            row(
                svg,
                &line(r##"stroke="#67000d" stroke-width="0.8" stroke-dasharray="10 3 2 3""##),
                "fighter pursuit radius",
            );
        }
    }
    row(
        svg,
        &line(r##"stroke="#de2d26" stroke-width="1.8""##),
        "SAM engagement range",
    );
    if lay.entities.iter().any(|e| e.mobile) {
        row(
            svg,
            &line(r##"stroke="#de2d26" stroke-width="1.5" stroke-dasharray="6 3""##),
            "mobile SAM: range where it ended",
        );
    }
    row(
        svg,
        &line(r##"stroke="#0072b2" stroke-width="1.4" stroke-dasharray="8 4""##),
        "own weapon range around objective",
    );
    row(
        svg,
        &line(r##"stroke="#969696" stroke-width="1" stroke-dasharray="1 4""##),
        "comms coverage (HOME, relay)",
    );
    let zone_row = |kind: ZoneEffect| {
        move |svg: &mut String, y: f64| {
            let (fill, stroke) = match kind {
                ZoneEffect::Weather => ("#9ecae1", "#3182bd"),
                ZoneEffect::NoFire => ("#fdd0a2", "#e6550d"),
                ZoneEffect::Swarm => ("url(#hatch-swarm)", "#6a51a3"),
            };
            let _ = writeln!(
                svg,
                r#"<rect x="{:.1}" y="{:.1}" width="14" height="10" fill="{fill}" stroke="{stroke}"/>"#,
                gx - 7.0,
                y - 5.0
            );
        }
    };
    for (kind, name) in [
        (ZoneEffect::Weather, "weather zone"),
        (ZoneEffect::NoFire, "no-fire zone"),
        (ZoneEffect::Swarm, "drone swarm"),
    ] {
        if lay.zones.iter().any(|z| z.kind == kind) {
            row(svg, &zone_row(kind), name);
        }
    }
    row(
        svg,
        &|svg, y| {
            let _ = writeln!(
                svg,
                r##"<circle cx="{gx:.1}" cy="{y:.1}" r="4" fill="#ffd92f" stroke="#000"/>"##
            );
        },
        "weapon release",
    );
    row(
        svg,
        &|svg, y| cross(svg, "legend-loss", gx, y, 6.0, "#e41a1c", 3.0),
        "aircraft lost",
    );
    row(
        svg,
        &|svg, y| cross(svg, "legend-destroyed", gx, y, 6.0, "#000", 2.0),
        "entity destroyed",
    );
    let any_flying = trace.last().is_some_and(|s| {
        s.aircraft
            .iter()
            .any(|a| a.status == FlightStatus::Airborne)
    });
    if any_flying {
        row(svg, &|_, _| {}, "(battle stopped with aircraft airborne)");
    }
    y += 14.0;
    for note in text.notes.iter().flat_map(|n| wrap(n, NOTE_CHARS)) {
        y += 15.0;
        let _ = writeln!(
            svg,
            r##"<text class="note" x="{x0:.1}" y="{y:.1}" font-size="10.5" fill="#111">{}</text>"##,
            escape(&note)
        );
    }
    let _ = writeln!(svg, "</g>");
}

/// Splits `text` into lines of at most `width` characters at spaces; continuation lines
/// are indented.
fn wrap(text: &str, width: usize) -> Vec<String> {
    let mut lines = Vec::new();
    let mut cur = String::new();
    let mut fresh = true;
    for word in text.split(' ') {
        if !fresh && cur.chars().count() + 1 + word.chars().count() > width {
            lines.push(std::mem::take(&mut cur));
            cur.push_str("    ");
            fresh = true;
        }
        if !fresh {
            cur.push(' ');
        }
        cur.push_str(word);
        fresh = false;
    }
    lines.push(cur);
    lines
}

#[cfg(test)]
mod tests {
    use super::{escape, wrap};

    #[test]
    fn notes_wrap_at_spaces() {
        assert_eq!(wrap("a bb ccc", 4), vec!["a bb", "    ccc"]);
        assert_eq!(wrap("short", 50), vec!["short"]);
    }

    #[test]
    fn escapes_markup() {
        assert_eq!(
            escape(r#"a<b & "c">'"#),
            "a&lt;b &amp; &quot;c&quot;&gt;&apos;"
        );
    }
}
