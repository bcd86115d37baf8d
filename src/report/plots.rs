//! SVG plots for report.md: per battle relative to the novelty onset t_N, the share of
//! campaigns in which the target was destroyed, every aircraft survived and (in panels
//! where any was) a protected entity was destroyed; one panel per novelty, one colour and
//! marker shape per agent, with 95 % Wilson bands.
//!
//! Invariants: the SVG text is a pure function of its input (fixed number formats, panels
//! in the caller's order), so plots are byte-identical whenever the results are. The x
//! axis covers every battle of every campaign (from −max t_N to the last battle after the
//! latest onset); a point averages the campaigns that have a battle at that offset, one
//! battle each, so its Wilson band counts independent campaigns; agents are drawn side by
//! side (a small horizontal offset) so coinciding curves stay distinguishable.

use std::fmt::Write as _;

use crate::metrics::Rate;

/// One campaign's per-battle outcomes, in battle order.
pub struct Series<'a> {
    /// The onset battle (`None`: no novelty, the campaign is not plotted).
    pub t_n: Option<u32>,
    /// [target destroyed, all aircraft survived, protected entity destroyed] per battle.
    pub outcomes: &'a [[bool; 3]],
}

/// One panel: a novelty, its campaigns per agent (agents in legend order).
pub struct Panel<'a> {
    /// Panel title.
    pub title: String,
    /// (agent, campaigns).
    pub agents: Vec<(String, Vec<Series<'a>>)>,
}

const PANEL_W: f64 = 330.0;
const PANEL_H: f64 = 220.0;
const MARGIN_L: f64 = 52.0;
const MARGIN_B: f64 = 32.0;
const MARGIN_T: f64 = 28.0;
const COLS: usize = 3;
const LEGEND_H: f64 = 62.0;

/// Agent colours, in legend order (cycled).
const COLOURS: [&str; 4] = ["#7f7f7f", "#1f77b4", "#d62728", "#2ca02c"];

/// The measures, their legend names and dash patterns.
const MEASURES: [(&str, &str); 3] = [
    ("target destroyed", ""),
    ("all aircraft survived", r#" stroke-dasharray="5 3""#),
    (
        "protected entity destroyed",
        r#" stroke-dasharray="1.5 2.5""#,
    ),
];

/// The offsets from t_N that some plotted campaign of `panel` has.
fn offsets(panel: &Panel) -> Option<(i64, i64)> {
    let mut lo = i64::MAX;
    let mut hi = i64::MIN;
    for (_, camps) in &panel.agents {
        for c in camps {
            let Some(t) = c.t_n else { continue };
            let n = c.outcomes.len() as i64;
            if n == 0 {
                continue;
            }
            lo = lo.min(-i64::from(t));
            hi = hi.max(n - 1 - i64::from(t));
        }
    }
    (lo <= hi).then_some((lo, hi))
}

/// Per offset in `lo..=hi`: the campaigns with measure `m` true, of those with a battle
/// there.
fn counts(camps: &[Series], lo: i64, hi: i64, m: usize) -> Vec<Rate> {
    (lo..=hi)
        .map(|off| {
            let mut r = Rate::new(0, 0);
            for c in camps {
                let Some(t) = c.t_n else { continue };
                let i = i64::from(t) + off;
                if let Some(o) = usize::try_from(i).ok().and_then(|i| c.outcomes.get(i)) {
                    r.add(Rate::new(u64::from(o[m]), 1));
                }
            }
            r
        })
        .collect()
}

/// The campaigns per point over a panel set: (fewest, most) at any plotted offset.
fn n_range(panels: &[Panel]) -> Option<(u64, u64)> {
    let mut range: Option<(u64, u64)> = None;
    for p in panels {
        let Some((lo, hi)) = offsets(p) else { continue };
        for (_, camps) in &p.agents {
            for r in counts(camps, lo, hi, 0) {
                if r.n == 0 {
                    continue;
                }
                range = Some(range.map_or((r.n, r.n), |(a, b)| (a.min(r.n), b.max(r.n))));
            }
        }
    }
    range
}

/// The plot (a legend, then the panels in rows of three) and its caption for report.md.
pub fn around_onset(title: &str, panels: &[Panel]) -> (String, String) {
    let rows = panels.len().div_ceil(COLS).max(1);
    let width = PANEL_W * COLS as f64;
    let height = LEGEND_H + PANEL_H * rows as f64;
    let mut s = svg_open(width, height, title);
    // Legend: agents by colour and marker, measures by dash.
    let agents: Vec<&str> = panels
        .first()
        .map(|p| p.agents.iter().map(|(a, _)| a.as_str()).collect())
        .unwrap_or_default();
    let mut x = 10.0;
    for (i, a) in agents.iter().enumerate() {
        let c = COLOURS[i % COLOURS.len()];
        let _ = write!(
            s,
            r#"<line x1="{x:.0}" y1="32" x2="{:.0}" y2="32" stroke="{c}" stroke-width="2"/>"#,
            x + 20.0
        );
        marker(&mut s, i, x + 10.0, 32.0, c);
        let _ = writeln!(s, r#"<text x="{:.0}" y="36">{}</text>"#, x + 24.0, esc(a));
        x += 34.0 + 7.0 * a.len() as f64;
    }
    let _ = writeln!(
        s,
        r##"<rect x="{x:.0}" y="27" width="20" height="10" fill="#1f77b4" fill-opacity="0.15"/><text x="{:.0}" y="36">95 % Wilson band (campaigns)</text>"##,
        x + 24.0
    );
    let mut x = 10.0;
    for (name, dash) in MEASURES {
        let _ = writeln!(
            s,
            r#"<line x1="{x:.0}" y1="50" x2="{:.0}" y2="50" stroke="black" stroke-width="1.5"{dash}/><text x="{:.0}" y="54">{name} %</text>"#,
            x + 20.0,
            x + 24.0
        );
        x += 60.0 + 6.5 * name.len() as f64;
    }
    for (i, p) in panels.iter().enumerate() {
        let ox = PANEL_W * (i % COLS) as f64;
        let oy = LEGEND_H + PANEL_H * (i / COLS) as f64;
        panel(&mut s, p, ox, oy);
    }
    s.push_str("</svg>\n");
    let caption = match n_range(panels) {
        Some((a, b)) if a == b => format!("Each point: the percentage of the {a} campaigns of an agent that have a battle at that offset from t_N (battle − t_N; 0 is the first battle with the novelty); bands are 95 % Wilson intervals over those campaigns. Our simulators and agents, not the paper's data."),
        Some((a, b)) => format!("Each point: the percentage of an agent's campaigns that have a battle at that offset from t_N (battle − t_N; 0 is the first battle with the novelty): n = {a} to {b} campaigns per point, fewest at the ends, where only the earliest or latest onsets reach; bands are 95 % Wilson intervals over those campaigns. Our simulators and agents, not the paper's data."),
        None => "No campaign with a novelty onset to align on.".to_string(),
    };
    (s, caption)
}

/// Agent `i`'s marker at (x, y): circle, square, triangle, diamond.
fn marker(s: &mut String, i: usize, x: f64, y: f64, c: &str) {
    let _ = match i % 4 {
        0 => write!(s, r#"<circle cx="{x:.1}" cy="{y:.1}" r="2.6" fill="{c}"/>"#),
        1 => write!(
            s,
            r#"<rect x="{:.1}" y="{:.1}" width="5" height="5" fill="{c}"/>"#,
            x - 2.5,
            y - 2.5
        ),
        2 => write!(
            s,
            r#"<path d="M{x:.1},{:.1} l3,5.2 h-6 z" fill="{c}"/>"#,
            y - 3.0
        ),
        _ => write!(
            s,
            r#"<path d="M{x:.1},{:.1} l3,3 l-3,3 l-3,-3 z" fill="{c}"/>"#,
            y - 3.0
        ),
    };
}

fn panel(s: &mut String, p: &Panel, ox: f64, oy: f64) {
    let (x0, y0) = (ox + MARGIN_L, oy + MARGIN_T);
    let (w, h) = (PANEL_W - MARGIN_L - 12.0, PANEL_H - MARGIN_T - MARGIN_B);
    let _ = writeln!(
        s,
        r#"<g><text x="{:.1}" y="{:.1}" font-weight="bold">{}</text>"#,
        x0,
        oy + 18.0,
        esc(&p.title)
    );
    let _ = writeln!(
        s,
        r##"<rect x="{x0:.1}" y="{y0:.1}" width="{w:.1}" height="{h:.1}" fill="none" stroke="#444"/>"##
    );
    for pct in [0, 25, 50, 75, 100] {
        let y = y0 + h * (1.0 - f64::from(pct) / 100.0);
        let _ = writeln!(
            s,
            r##"<line x1="{x0:.1}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="#e4e4e4"/><text x="{:.1}" y="{:.1}" text-anchor="end">{pct}</text>"##,
            x0 + w,
            x0 - 4.0,
            y + 4.0
        );
    }
    let _ = writeln!(
        s,
        r#"<text transform="translate({:.1},{:.1}) rotate(-90)" text-anchor="middle">% of campaigns</text>"#,
        ox + 14.0,
        y0 + h / 2.0
    );
    let Some((lo, hi)) = offsets(p) else {
        let _ = writeln!(
            s,
            r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">no novelty onset to align on</text></g>"#,
            x0 + w / 2.0,
            y0 + h / 2.0
        );
        return;
    };
    let span = (hi - lo).max(1) as f64;
    let step = w / span;
    let xat = |off: i64| x0 + w * (off - lo) as f64 / span;
    let yat = |v: f64| y0 + h * (1.0 - v / 100.0);
    for off in lo..=hi {
        if off % 4 == 0 || off == lo || off == hi {
            let _ = writeln!(
                s,
                r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">{off}</text>"#,
                xat(off),
                y0 + h + 13.0
            );
        }
    }
    let _ = writeln!(
        s,
        r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">battle − t_N</text>"#,
        x0 + w / 2.0,
        y0 + h + 27.0
    );
    if (lo..=hi).contains(&0) {
        let x = xat(0);
        let _ = writeln!(
            s,
            r##"<line x1="{x:.1}" y1="{y0:.1}" x2="{x:.1}" y2="{:.1}" stroke="#999" stroke-dasharray="2 2"/><text x="{:.1}" y="{:.1}" fill="#666">t_N</text>"##,
            y0 + h,
            x + 3.0,
            y0 + 11.0
        );
    }
    // The protected-entity curve only where some campaign of the panel destroyed one.
    let any_protected = p.agents.iter().any(|(_, camps)| {
        camps
            .iter()
            .any(|c| c.t_n.is_some() && c.outcomes.iter().any(|o| o[2]))
    });
    let agents = p.agents.len().max(1) as f64;
    for (i, (_, camps)) in p.agents.iter().enumerate() {
        let c = COLOURS[i % COLOURS.len()];
        // Side by side: agent i sits (i − (agents − 1)/2) · 18 % of a step off the battle.
        let shift = (i as f64 - (agents - 1.0) / 2.0) * 0.18 * step;
        for (m, (_, dash)) in MEASURES.iter().enumerate() {
            if m == 2 && !any_protected {
                continue;
            }
            let rates = counts(camps, lo, hi, m);
            let pts: Vec<(f64, f64, f64, f64)> = (lo..=hi)
                .zip(&rates)
                .filter_map(|(off, r)| {
                    let (lo_b, hi_b) = r.wilson95()?;
                    Some((xat(off) + shift, r.percent()?, lo_b, hi_b))
                })
                .collect();
            if pts.is_empty() {
                continue;
            }
            let band: Vec<String> = pts
                .iter()
                .map(|(x, _, _, hb)| format!("{x:.1},{:.1}", yat(*hb)))
                .chain(
                    pts.iter()
                        .rev()
                        .map(|(x, _, lb, _)| format!("{x:.1},{:.1}", yat(*lb))),
                )
                .collect();
            let _ = writeln!(
                s,
                r#"<polygon points="{}" fill="{c}" fill-opacity="0.12" stroke="none"/>"#,
                band.join(" ")
            );
            let line: Vec<String> = pts
                .iter()
                .map(|(x, v, _, _)| format!("{x:.1},{:.1}", yat(*v)))
                .collect();
            let _ = writeln!(
                s,
                r#"<polyline points="{}" fill="none" stroke="{c}" stroke-width="1.6"{dash}/>"#,
                line.join(" ")
            );
            for (x, v, _, _) in &pts {
                marker(s, i, *x, yat(*v), c);
            }
            s.push('\n');
        }
    }
    s.push_str("</g>\n");
}

/// The opening of an SVG of `width` × `height` on white, with `title` at the top left.
pub(super) fn svg_open(width: f64, height: f64, title: &str) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width:.0}" height="{height:.0}" viewBox="0 0 {width:.0} {height:.0}" font-family="sans-serif" font-size="11">"#
    );
    let _ = writeln!(
        s,
        r#"<rect width="{width:.0}" height="{height:.0}" fill="white"/>"#
    );
    let _ = writeln!(
        s,
        r#"<text x="10" y="16" font-size="13" font-weight="bold">{}</text>"#,
        esc(title)
    );
    s
}

/// `t` escaped for SVG text and attributes.
pub(super) fn esc(t: &str) -> String {
    t.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn offsets_cover_every_battle_of_every_campaign() {
        let a = [[true, true, false]; 20];
        let b = [[false, true, false]; 20];
        let p = Panel {
            title: "x".into(),
            agents: vec![(
                "hydra".into(),
                vec![
                    Series {
                        t_n: Some(3),
                        outcomes: &a,
                    },
                    Series {
                        t_n: Some(12),
                        outcomes: &b,
                    },
                    Series {
                        t_n: None,
                        outcomes: &b,
                    },
                ],
            )],
        };
        assert_eq!(offsets(&p), Some((-12, 16)));
        let target = counts(&p.agents[0].1, -12, 16, 0);
        assert_eq!(target.len(), 29);
        // Offset −12: only the campaign with t_N = 12 (target not destroyed); 0: both.
        assert_eq!(target[0], Rate::new(0, 1));
        assert_eq!(target[12], Rate::new(1, 2));
        assert_eq!(target[28], Rate::new(1, 1));
        let (svg, caption) = around_onset("t", &[p]);
        assert!(svg.starts_with("<svg") && svg.ends_with("</svg>\n"));
        // Target and survival curves, each with its band; no protected entity was hit.
        assert_eq!(svg.matches("<polyline").count(), 2);
        assert_eq!(svg.matches("<polygon").count(), 2);
        assert!(svg.contains("% of campaigns"));
        assert!(
            caption.contains("n = 1 to 2 campaigns per point"),
            "{caption}"
        );
    }

    #[test]
    fn agents_are_offset_and_protected_entities_drawn_where_hit() {
        let series = |o: &'static [[bool; 3]]| {
            vec![Series {
                t_n: Some(2),
                outcomes: o,
            }]
        };
        static A: [[bool; 3]; 6] = [[true, true, true]; 6];
        let p = Panel {
            title: "object".into(),
            agents: vec![
                ("baseline".into(), series(&A)),
                ("hydra".into(), series(&A)),
            ],
        };
        let (svg, _) = around_onset("t", &[p]);
        assert_eq!(svg.matches("<polyline").count(), 6, "3 measures × 2 agents");
        // Markers differ by agent: circles for the first, squares for the second.
        assert!(svg.contains("<circle") && svg.contains(r#"width="5" height="5""#));
        let first: Vec<&str> = svg
            .lines()
            .filter(|l| l.starts_with("<polyline"))
            .take(4)
            .collect();
        assert_ne!(
            first[0], first[3],
            "the two agents' identical curves are drawn apart"
        );
    }

    #[test]
    fn a_panel_without_onsets_says_so() {
        let a = [[true, true, false]; 5];
        let p = Panel {
            title: "none".into(),
            agents: vec![(
                "baseline".into(),
                vec![Series {
                    t_n: None,
                    outcomes: &a,
                }],
            )],
        };
        let (svg, caption) = around_onset("t", &[p]);
        assert!(svg.contains("no novelty onset"));
        assert_eq!(svg.matches("<polyline").count(), 0);
        assert!(caption.starts_with("No campaign"));
    }
}
