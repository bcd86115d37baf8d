//! SVG plots for report.md: per-battle target destroyed and aircraft survived around the
//! novelty onset t_N, one panel per novelty, one line per agent.
//!
//! Invariants: the SVG text is a pure function of its input (fixed number formats, panels
//! in the caller's order), so plots are byte-identical whenever the results are. The x axis
//! is the battle relative to t_N over the offsets every campaign of the panel has, so each
//! point averages the same campaigns.

use std::fmt::Write as _;

/// One campaign's per-battle outcomes, in battle order.
pub struct Series<'a> {
    /// The onset battle (`None`: no novelty, the campaign is not plotted).
    pub t_n: Option<u32>,
    /// (target destroyed, all aircraft survived) per battle.
    pub outcomes: &'a [(bool, bool)],
}

/// One panel: a novelty, its campaigns per agent (agents in legend order).
pub struct Panel<'a> {
    /// Panel title.
    pub title: String,
    /// (agent, campaigns).
    pub agents: Vec<(String, Vec<Series<'a>>)>,
}

const PANEL_W: f64 = 300.0;
const PANEL_H: f64 = 200.0;
const MARGIN_L: f64 = 40.0;
const MARGIN_B: f64 = 30.0;
const MARGIN_T: f64 = 28.0;
const COLS: usize = 3;
const LEGEND_H: f64 = 44.0;

/// Agent colours, in legend order (cycled).
const COLOURS: [&str; 4] = ["#7f7f7f", "#1f77b4", "#d62728", "#2ca02c"];

/// The offsets from t_N that every plotted campaign of `panel` has.
fn common_offsets(panel: &Panel) -> Option<(i64, i64)> {
    let mut lo = i64::MIN;
    let mut hi = i64::MAX;
    let mut any = false;
    for (_, camps) in &panel.agents {
        for c in camps {
            let Some(t) = c.t_n else { continue };
            let n = c.outcomes.len() as i64;
            if n == 0 {
                continue;
            }
            any = true;
            lo = lo.max(-i64::from(t));
            hi = hi.min(n - 1 - i64::from(t));
        }
    }
    (any && lo <= hi).then_some((lo, hi))
}

/// Mean of `pick` over the campaigns at each offset in `lo..=hi`, in percent.
fn curve(camps: &[Series], lo: i64, hi: i64, pick: impl Fn(&(bool, bool)) -> bool) -> Vec<f64> {
    (lo..=hi)
        .map(|off| {
            let mut k = 0u32;
            let mut n = 0u32;
            for c in camps {
                let Some(t) = c.t_n else { continue };
                let i = i64::from(t) + off;
                if let Some(o) = usize::try_from(i).ok().and_then(|i| c.outcomes.get(i)) {
                    n += 1;
                    k += u32::from(pick(o));
                }
            }
            if n == 0 {
                0.0
            } else {
                100.0 * f64::from(k) / f64::from(n)
            }
        })
        .collect()
}

/// The plot: a legend, then the panels in rows of three.
pub fn around_onset(title: &str, panels: &[Panel]) -> String {
    let rows = panels.len().div_ceil(COLS).max(1);
    let width = PANEL_W * COLS as f64;
    let height = LEGEND_H + PANEL_H * rows as f64;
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
    // Legend: agents by colour, metrics by dash.
    let agents: Vec<&str> = panels
        .first()
        .map(|p| p.agents.iter().map(|(a, _)| a.as_str()).collect())
        .unwrap_or_default();
    let mut x = 10.0;
    for (i, a) in agents.iter().enumerate() {
        let c = COLOURS[i % COLOURS.len()];
        let _ = writeln!(
            s,
            r#"<line x1="{x:.0}" y1="32" x2="{:.0}" y2="32" stroke="{c}" stroke-width="2"/><text x="{:.0}" y="36">{}</text>"#,
            x + 20.0,
            x + 24.0,
            esc(a)
        );
        x += 34.0 + 7.0 * a.len() as f64;
    }
    let _ = writeln!(
        s,
        r#"<line x1="{x:.0}" y1="32" x2="{:.0}" y2="32" stroke="black" stroke-width="1.5"/><text x="{:.0}" y="36">target destroyed %</text>"#,
        x + 20.0,
        x + 24.0
    );
    x += 140.0;
    let _ = writeln!(
        s,
        r#"<line x1="{x:.0}" y1="32" x2="{:.0}" y2="32" stroke="black" stroke-width="1.5" stroke-dasharray="4 3"/><text x="{:.0}" y="36">all aircraft survived %</text>"#,
        x + 20.0,
        x + 24.0
    );
    for (i, p) in panels.iter().enumerate() {
        let ox = PANEL_W * (i % COLS) as f64;
        let oy = LEGEND_H + PANEL_H * (i / COLS) as f64;
        panel(&mut s, p, ox, oy);
    }
    s.push_str("</svg>\n");
    s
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
    for pct in [0, 50, 100] {
        let y = y0 + h * (1.0 - f64::from(pct) / 100.0);
        let _ = writeln!(
            s,
            r##"<line x1="{x0:.1}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="#ddd"/><text x="{:.1}" y="{:.1}" text-anchor="end">{pct}</text>"##,
            x0 + w,
            x0 - 4.0,
            y + 4.0
        );
    }
    let Some((lo, hi)) = common_offsets(p) else {
        let _ = writeln!(
            s,
            r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">no novelty onset to align on</text></g>"#,
            x0 + w / 2.0,
            y0 + h / 2.0
        );
        return;
    };
    let span = (hi - lo).max(1) as f64;
    let xat = |off: i64| x0 + w * (off - lo) as f64 / span;
    let yat = |v: f64| y0 + h * (1.0 - v / 100.0);
    for off in lo..=hi {
        if off % 2 == 0 || off == lo || off == hi {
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
        y0 + h + 26.0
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
    for (i, (_, camps)) in p.agents.iter().enumerate() {
        let c = COLOURS[i % COLOURS.len()];
        for (dash, pick) in [
            ("", (|o: &(bool, bool)| o.0) as fn(&(bool, bool)) -> bool),
            (r#" stroke-dasharray="4 3""#, |o: &(bool, bool)| o.1),
        ] {
            let ys = curve(camps, lo, hi, pick);
            let pts: Vec<String> = (lo..=hi)
                .zip(&ys)
                .map(|(off, v)| format!("{:.1},{:.1}", xat(off), yat(*v)))
                .collect();
            let _ = writeln!(
                s,
                r#"<polyline points="{}" fill="none" stroke="{c}" stroke-width="1.8"{dash}/>"#,
                pts.join(" ")
            );
        }
    }
    s.push_str("</g>\n");
}

fn esc(t: &str) -> String {
    t.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn offsets_are_those_every_campaign_has() {
        let a = [(true, true); 20];
        let b = [(false, true); 20];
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
        assert_eq!(common_offsets(&p), Some((-3, 7)));
        let (lo, hi) = (-3, 7);
        let target = curve(&p.agents[0].1, lo, hi, |o| o.0);
        assert_eq!(target.len(), 11);
        assert!(target.iter().all(|v| (*v - 50.0).abs() < 1e-9));
        let svg = around_onset("t", &[p]);
        assert!(svg.starts_with("<svg") && svg.ends_with("</svg>\n"));
        assert_eq!(svg.matches("<polyline").count(), 2);
    }

    #[test]
    fn a_panel_without_onsets_says_so() {
        let a = [(true, true); 5];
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
        let svg = around_onset("t", &[p]);
        assert!(svg.contains("no novelty onset"));
        assert_eq!(svg.matches("<polyline").count(), 0);
    }
}
