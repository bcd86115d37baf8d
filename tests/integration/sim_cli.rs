//! `hydra-exp sim`: one scripted battle, recorded. The trajectory must agree with the same
//! battle run without recording (the calibration tests' path), be byte-identical for the
//! same key, and the map must be well-formed SVG with one route per aircraft. Bad route
//! files exit 2 with file:line; novelty files act at both fidelities.

use std::path::{Path, PathBuf};

use hydra_exp::cli;
use hydra_exp::config::DomainFolder;
use hydra_exp::domains::military::sim::high::route::run_scripted_high;
use hydra_exp::domains::military::sim::high::HighSim;
use hydra_exp::domains::military::sim::medium::route::{run_scripted, ScriptedPlan};
use hydra_exp::domains::military::sim::medium::MediumSim;
use hydra_exp::domains::military::sim::trace::Recorder;
use hydra_exp::domains::military::sim::truth::{BattleOutcome, Fate, GroundTruth, NoveltyInstance};
use hydra_exp::domains::military::sim::{AgentView, Simulator};
use hydra_exp::rng::BattleKey;
use hydra_exp::world::Scenario;
use serde_json::Value;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("hydra-exp-sim-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    let _ = std::fs::create_dir_all(&d);
    d
}

fn hydra(args: &[&str]) -> (i32, String, String) {
    let mut argv = vec!["hydra-exp".to_string()];
    argv.extend(args.iter().map(|s| s.to_string()));
    let (mut out, mut err) = (Vec::new(), Vec::new());
    let code = cli::run(&argv, &mut out, &mut err);
    (
        code,
        String::from_utf8_lossy(&out).into_owned(),
        String::from_utf8_lossy(&err).into_owned(),
    )
}

/// Runs `sim` into `out` and returns the trajectory's parsed lines and the SVG text.
fn sim(out: &Path, extra: &[&str]) -> (Vec<Value>, String, String) {
    let o = out.display().to_string();
    let mut args = vec![
        "sim",
        "domains/military",
        "--route",
        "domains/military/routes/nominal.yaml",
        "--out",
        &o,
    ];
    args.extend_from_slice(extra);
    let (code, stdout, stderr) = hydra(&args);
    assert_eq!(code, 0, "sim {extra:?}: {stderr}");
    let text = std::fs::read_to_string(out.join("trajectory.jsonl")).unwrap_or_default();
    let rows = text
        .lines()
        .map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("bad JSON line {l}: {e}")))
        .collect();
    let svg = std::fs::read_to_string(out.join("map.svg")).unwrap_or_default();
    (rows, svg, stdout)
}

fn domain() -> DomainFolder {
    match hydra_exp::config::load_domain(&root().join("domains/military"), None) {
        Ok(d) => d,
        Err(d) => panic!("{}", hydra_exp::config::diag::render_all(&d)),
    }
}

/// The battle flown without a recorder, as the calibration tests fly it.
fn plain_outcome(
    d: &DomainFolder,
    key: BattleKey,
    high: bool,
    novelty: Option<&NoveltyInstance>,
) -> BattleOutcome {
    let s = &d.scenario;
    let moves = &s.reference_routes["P2"];
    if high {
        let mut sim = HighSim::new(d.high.clone());
        let survey = sim.reset(key, s, novelty);
        let plan = ScriptedPlan::strike(&survey, moves, "TGT", "A1", 1).expect("plan");
        run_scripted_high(
            &mut AgentView::new(&mut sim),
            &survey,
            &plan,
            s.cell_km * 1000.0,
            &mut |_| {},
        );
        sim.outcome()
    } else {
        let mut sim = MediumSim::new(d.medium.clone());
        let survey = sim.reset(key, s, novelty);
        let plan = ScriptedPlan::strike(&survey, moves, "TGT", "A1", 1).expect("plan");
        let retry = d.medium.fire.retry_ticks;
        run_scripted(
            &mut AgentView::new(&mut sim),
            &survey,
            &plan,
            retry,
            &mut |_| {},
        );
        sim.outcome()
    }
}

/// The same battle through a [`Recorder`].
fn recorded_outcome(
    d: &DomainFolder,
    key: BattleKey,
    high: bool,
    novelty: Option<&NoveltyInstance>,
) -> BattleOutcome {
    let s = &d.scenario;
    let moves = &s.reference_routes["P2"];
    if high {
        let mut rec = Recorder::new(HighSim::new(d.high.clone()), 10);
        let survey = rec.reset(key, s, novelty);
        let plan = ScriptedPlan::strike(&survey, moves, "TGT", "A1", 1).expect("plan");
        run_scripted_high(
            &mut AgentView::new(&mut rec),
            &survey,
            &plan,
            s.cell_km * 1000.0,
            &mut |_| {},
        );
        rec.outcome()
    } else {
        let mut rec = Recorder::new(MediumSim::new(d.medium.clone()), 1);
        let survey = rec.reset(key, s, novelty);
        let plan = ScriptedPlan::strike(&survey, moves, "TGT", "A1", 1).expect("plan");
        let retry = d.medium.fire.retry_ticks;
        run_scripted(
            &mut AgentView::new(&mut rec),
            &survey,
            &plan,
            retry,
            &mut |_| {},
        );
        rec.outcome()
    }
}

fn sam_range(scenario: &Scenario, seed: u64, trial: u32) -> NoveltyInstance {
    let p = root().join("novelties/sam_range.yaml");
    let exp = root().join("experiments/smoke.yaml");
    let e = match hydra_exp::config::load_experiment(&exp, &[]) {
        Ok(e) => e,
        Err(d) => panic!("{}", hydra_exp::config::diag::render_all(&d)),
    };
    let n = e
        .novelties
        .iter()
        .filter_map(|n| n.novelty.clone())
        .find(|n| n.name == "sam_range")
        .unwrap_or_else(|| panic!("smoke.yaml has no sam_range ({})", p.display()));
    let mut inst = hydra_exp::domains::military::novelty::instantiate(&n, scenario, seed, trial)
        .expect("place");
    inst.t_n = 0;
    inst
}

fn rows_of<'a>(rows: &'a [Value], kind: &str) -> Vec<&'a Value> {
    rows.iter().filter(|r| r["type"] == kind).collect()
}

fn cell(v: &Value) -> (i64, i64) {
    (v[0].as_i64().unwrap_or(-1), v[1].as_i64().unwrap_or(-1))
}

/// Recording only reads the simulator: 40 MF and 8 HF keys, with and without the agent
/// novelty, end exactly as without a recorder.
#[test]
fn recording_does_not_change_a_battle() {
    let d = domain();
    for high in [false, true] {
        let n = if high { 8 } else { 40 };
        for trial in 0..n {
            let key = BattleKey {
                seed: 20240601,
                trial,
                battle: 0,
                column: hydra_exp::rng::column_of(hydra_exp::rng::CONTROL_COLUMN),
            };
            let inst = sam_range(&d.scenario, key.seed, trial);
            for nov in [None, Some(&inst)] {
                assert_eq!(
                    plain_outcome(&d, key, high, nov),
                    recorded_outcome(&d, key, high, nov),
                    "high {high}, trial {trial}, novelty {}",
                    nov.is_some()
                );
            }
        }
    }
}

#[test]
fn nominal_trajectory_rows_parse_and_end_where_the_battle_ended() {
    let d = domain();
    for (high, seed) in [(false, 3u64), (true, 3)] {
        let dir = scratch(&format!("nominal-{high}"));
        let seed_s = seed.to_string();
        let fid = if high { "high" } else { "medium" };
        let (rows, _, stdout) = sim(&dir, &["--seed", &seed_s, "--fidelity", fid]);
        assert!(stdout.contains("outcome: target TGT destroyed"), "{stdout}");
        assert_eq!(
            rows.first().map(|r| &r["type"]),
            Some(&Value::from("header"))
        );
        assert_eq!(
            rows.last().map(|r| &r["type"]),
            Some(&Value::from("outcome"))
        );
        assert_eq!(rows[0]["schema"], "hydra-exp.trajectory/1");
        assert_eq!(rows[0]["fidelity"], fid);
        let key = BattleKey {
            seed,
            trial: 0,
            battle: 0,
            column: hydra_exp::rng::column_of(hydra_exp::rng::CONTROL_COLUMN),
        };
        let truth = plain_outcome(&d, key, high, None);
        let states = rows_of(&rows, "state");
        // Every state row has the fixed columns.
        for r in &states {
            for k in [
                "step", "time", "aircraft", "status", "cell", "x", "y", "fuel", "missiles",
            ] {
                assert!(!r[k].is_null(), "{k} missing in {r}");
            }
            assert_eq!(r["x_m"].is_null(), !high, "{r}");
        }
        for a in &truth.aircraft {
            let mine: Vec<&&Value> = states.iter().filter(|r| r["aircraft"] == *a.id).collect();
            let last = mine
                .last()
                .unwrap_or_else(|| panic!("no rows for {}", a.id));
            assert_eq!(
                cell(&last["cell"]),
                (a.final_cell.x, a.final_cell.y),
                "{}",
                a.id
            );
            assert_eq!(last["missiles"].as_u64(), Some(u64::from(a.missiles)));
            let status = match a.fate {
                Fate::Landed => "landed",
                Fate::Destroyed { .. } => "destroyed",
                Fate::Diverted { .. } => "diverted",
            };
            assert_eq!(last["status"], status, "{}", a.id);
            assert_eq!(last["step"].as_u64(), Some(u64::from(truth.ticks)));
            // Steps increase.
            let steps: Vec<u64> = mine.iter().filter_map(|r| r["step"].as_u64()).collect();
            assert!(steps.windows(2).all(|w| w[0] < w[1]), "{}", a.id);
            if !high {
                // MF: one row per tick.
                assert_eq!(steps.len() as u32, truth.ticks + 1, "{}", a.id);
            }
        }
        let out = &rows[rows.len() - 1];
        assert_eq!(out["target_destroyed"], truth.target_destroyed);
        assert_eq!(out["losses"].as_u64(), Some(truth.losses() as u64));
        let events = rows_of(&rows, "event");
        let releases = events.iter().filter(|e| e["event"] == "release").count();
        assert_eq!(releases, 1, "one release at TGT");
        assert!(events
            .iter()
            .any(|e| e["event"] == "destroyed" && e["entity"] == "TGT"));
        assert_eq!(
            events.iter().filter(|e| e["event"] == "landed").count(),
            truth
                .aircraft
                .iter()
                .filter(|a| a.fate == Fate::Landed)
                .count()
        );
        let _ = std::fs::remove_dir_all(&dir);
    }
}

#[test]
fn same_seed_gives_the_same_bytes() {
    for fid in ["medium", "high"] {
        let mut outs = Vec::new();
        for (k, seed) in ["11", "11", "12"].iter().enumerate() {
            let dir = scratch(&format!("bytes-{fid}-{k}"));
            sim(
                &dir,
                &[
                    "--fidelity",
                    fid,
                    "--seed",
                    seed,
                    "--novelty",
                    "novelties/sam_range.yaml",
                ],
            );
            let t = std::fs::read(dir.join("trajectory.jsonl")).unwrap_or_default();
            let m = std::fs::read(dir.join("map.svg")).unwrap_or_default();
            assert!(!t.is_empty() && !m.is_empty());
            outs.push((t, m));
            let _ = std::fs::remove_dir_all(&dir);
        }
        assert!(outs[0] == outs[1], "{fid}: same seed, different bytes");
        // A different seed changes the battle (HF always; MF through the title at least).
        assert!(outs[0].1 != outs[2].1, "{fid}: seed not in the map");
        if fid == "high" {
            assert!(outs[0].0 != outs[2].0, "HF trajectory ignores the seed");
        }
    }
}

/// A small XML well-formedness check: tags nest and close, attributes are quoted, one root.
fn check_xml(text: &str) -> Result<usize, String> {
    let mut stack: Vec<String> = Vec::new();
    let mut roots = 0;
    let mut elements = 0;
    let mut rest = text;
    while let Some(i) = rest.find('<') {
        let between = &rest[..i];
        if between.contains('>') {
            return Err(format!("stray `>` in text {between:?}"));
        }
        if between.contains('&') {
            for part in between.split('&').skip(1) {
                if !["amp;", "lt;", "gt;", "quot;", "apos;"]
                    .iter()
                    .any(|e| part.starts_with(e))
                {
                    return Err(format!("bad entity in {between:?}"));
                }
            }
        }
        rest = &rest[i..];
        let Some(j) = rest.find('>') else {
            return Err("unclosed tag".into());
        };
        let tag = &rest[1..j];
        rest = &rest[j + 1..];
        if tag.starts_with('?') {
            if !tag.ends_with('?') {
                return Err(format!("bad declaration <{tag}>"));
            }
            continue;
        }
        if let Some(name) = tag.strip_prefix('/') {
            match stack.pop() {
                Some(open) if open == name.trim() => continue,
                other => return Err(format!("</{name}> closes {other:?}")),
            }
        }
        let self_closing = tag.ends_with('/');
        let body = tag.trim_end_matches('/');
        let name: String = body.chars().take_while(|c| !c.is_whitespace()).collect();
        if name.is_empty()
            || !name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == ':')
        {
            return Err(format!("bad tag name in <{tag}>"));
        }
        // Attributes: name="value" pairs, values without `<` or unescaped quotes.
        let mut attrs = body[name.len()..].trim();
        while !attrs.is_empty() {
            let Some(eq) = attrs.find("=\"") else {
                return Err(format!("unquoted attribute in <{tag}>"));
            };
            let key = attrs[..eq].trim();
            if key.is_empty() || key.contains(char::is_whitespace) {
                return Err(format!("bad attribute name `{key}` in <{name}>"));
            }
            let after = &attrs[eq + 2..];
            let Some(end) = after.find('"') else {
                return Err(format!("unterminated attribute in <{name}>"));
            };
            if after[..end].contains('<') {
                return Err(format!("`<` in an attribute of <{name}>"));
            }
            attrs = after[end + 1..].trim_start();
        }
        elements += 1;
        if stack.is_empty() {
            roots += 1;
        }
        if !self_closing {
            stack.push(name);
        }
    }
    if !rest.trim().is_empty() {
        return Err(format!("text after the root: {rest:?}"));
    }
    match (stack.is_empty(), roots) {
        (true, 1) => Ok(elements),
        (false, _) => Err(format!("unclosed elements {stack:?}")),
        (_, n) => Err(format!("{n} root elements")),
    }
}

#[test]
fn the_xml_checker_can_fail() {
    assert!(check_xml("<svg><g></svg>").is_err());
    assert!(check_xml("<svg a=1/>").is_err());
    assert!(check_xml("<svg/><svg/>").is_err());
    assert!(check_xml("<svg>a & b</svg>").is_err());
    assert_eq!(
        check_xml("<?xml version=\"1.0\"?><svg><g a=\"1\"/></svg>"),
        Ok(2)
    );
}

#[test]
fn the_map_is_well_formed_with_one_route_per_aircraft() {
    for (fid, extra) in [
        ("medium", vec![]),
        (
            "high",
            vec!["--novelty", "novelties/sam_range.yaml", "--seed", "3"],
        ),
        (
            "medium",
            vec!["--novelty", "novelties/weather_zone.yaml", "--seed", "5"],
        ),
    ] {
        let dir = scratch(&format!("map-{fid}-{}", extra.len()));
        let mut args = vec!["--fidelity", fid];
        args.extend(extra.iter().copied());
        let (rows, svg, _) = sim(&dir, &args);
        let n = check_xml(&svg).unwrap_or_else(|e| panic!("{fid} {extra:?}: {e}"));
        assert!(n > 50, "{n} elements");
        assert!(svg.contains("<svg xmlns=\"http://www.w3.org/2000/svg\""));
        for id in ["A1", "A2"] {
            let tag = format!("<polyline class=\"route\" data-aircraft=\"{id}\"");
            assert_eq!(svg.matches(&tag).count(), 1, "{fid}: route of {id}");
        }
        assert_eq!(svg.matches("<polyline class=\"route\"").count(), 2);
        // Title names scenario, fidelity and novelty; the legend and the SAM ring are there.
        assert!(svg.contains(&format!("reference · {fid} fidelity")));
        assert!(svg.contains("seed "));
        assert!(svg.contains("class=\"legend\""));
        assert!(svg.contains("class=\"ring sam\""));
        assert!(svg.contains("class=\"ring weapon\""));
        assert!(svg.contains("class=\"patrol\""));
        for id in ["TGT", "SAM", "N1", "HOME"] {
            assert!(svg.contains(&format!(">{id}</text>")), "label {id}");
        }
        // One loss marker per aircraft lost.
        let losses = rows.last().and_then(|r| r["losses"].as_u64()).unwrap_or(99);
        assert_eq!(svg.matches("class=\"loss\"").count() as u64, losses);
        if extra.contains(&"novelties/weather_zone.yaml") {
            assert!(svg.contains("class=\"zone weather\""));
        }
        let _ = std::fs::remove_dir_all(&dir);
    }
}

#[test]
fn the_sam_ring_shows_the_novelty_range() {
    // SAM range 2 cells, + delta_range (rounded) under the agent novelty; 32 px per cell.
    for fid in ["medium", "high"] {
        let dir = scratch(&format!("ring-{fid}"));
        let (rows, svg, stdout) = sim(
            &dir,
            &[
                "--fidelity",
                fid,
                "--novelty",
                "novelties/sam_range.yaml",
                "--strength",
                "2.0",
            ],
        );
        assert_eq!(rows[0]["novelty"], "sam_range");
        assert_eq!(rows[0]["novelty_active"], true);
        assert_eq!(rows[0]["novelty_applied"].as_f64(), Some(2.0));
        assert!(stdout.contains("delta_range = 2"), "{stdout}");
        let ring = svg
            .lines()
            .find(|l| l.contains("class=\"ring sam\""))
            .unwrap_or_default()
            .to_string();
        assert!(
            ring.contains("r=\"128.0\""),
            "{fid}: range 4 cells = 128 px: {ring}"
        );
        let _ = std::fs::remove_dir_all(&dir);
    }
}

#[test]
fn a_novelty_file_acts_at_both_fidelities() {
    let d = domain();
    for (fid, high) in [("medium", false), ("high", true)] {
        let dir = scratch(&format!("novelty-{fid}"));
        let (rows, _, _) = sim(
            &dir,
            &[
                "--fidelity",
                fid,
                "--novelty",
                "novelties/sam_range.yaml",
                "--seed",
                "3",
            ],
        );
        let key = BattleKey {
            seed: 3,
            trial: 0,
            battle: 0,
            // `sim --novelty` replays a campaign of that novelty: its column.
            column: hydra_exp::rng::column_of("sam_range"),
        };
        let inst = sam_range(&d.scenario, 3, 0);
        let truth = plain_outcome(&d, key, high, Some(&inst));
        assert!(truth.novelty_active);
        let out = &rows[rows.len() - 1];
        assert_eq!(out["novelty_active"], true);
        assert_eq!(out["losses"].as_u64(), Some(truth.losses() as u64), "{fid}");
        assert_eq!(
            out["sam_salvos"].as_u64(),
            Some(u64::from(truth.sam_salvos))
        );
        // Range 3 reaches P2 (2.24 cells from the SAM): the SAM fires.
        assert!(truth.sam_salvos >= 1, "{fid}");
        let launches = rows_of(&rows, "event")
            .iter()
            .filter(|e| e["event"] == "launch" && e["by"] == "SAM")
            .count();
        assert!(launches >= 1, "{fid}: no launch event");
        let _ = std::fs::remove_dir_all(&dir);
    }
}

fn bad_route(name: &str, text: &str) -> (PathBuf, i32, String) {
    let dir = scratch("bad-routes");
    let p = dir.join(format!("{name}.yaml"));
    std::fs::write(&p, text).expect("write route");
    let out = dir.join("out");
    let (code, _, err) = hydra(&[
        "sim",
        "domains/military",
        "--route",
        &p.display().to_string(),
        "--out",
        &out.display().to_string(),
    ]);
    assert!(
        !out.join("trajectory.jsonl").exists(),
        "{name}: wrote output"
    );
    (p, code, err)
}

#[test]
fn bad_route_files_exit_2_with_file_and_line() {
    let cases = [
        (
            "unknown_key",
            "moves: \"NE*14\"\ntarget: TGT\nshoter: A1\n",
            3,
            "unknown key `shoter`",
        ),
        (
            "bad_move",
            "target: TGT\nmoves: \"NE*13 Q\"\n",
            2,
            "bad move `Q` is not a direction",
        ),
        (
            "bad_count",
            "moves: \"NE*x\"\ntarget: TGT\n",
            1,
            "bad move `NE*x`: `x` is not a count",
        ),
        (
            "unknown_target",
            "moves: \"NE*14\"\ntarget: TGX\n",
            2,
            "no entity `TGX`",
        ),
        (
            "unknown_shooter",
            "moves: \"NE*14\"\ntarget: TGT\nshooter: A3\n",
            3,
            "no aircraft `A3`",
        ),
        (
            "off_grid",
            "moves: \"SW*3\"\ntarget: TGT\n",
            1,
            "leaves the 20×20 grid",
        ),
        (
            "relay_off_grid",
            "moves: \"NE*14\"\ntarget: TGT\nrelay: [30, 2]\n",
            3,
            "off the grid",
        ),
        (
            "missing_target",
            "moves: \"NE*14\"\n",
            0,
            "missing key `target`",
        ),
    ];
    for (name, text, line, msg) in cases {
        let (p, code, err) = bad_route(name, text);
        assert_eq!(code, 2, "{name}: {err}");
        assert!(err.contains(msg), "{name}: {err}");
        let at = if line > 0 {
            format!("{}:{line}", p.display())
        } else {
            p.display().to_string()
        };
        assert!(err.contains(&at), "{name}: want {at} in\n{err}");
        // `validate` knows route files too (by their keys outside a routes/ folder; the
        // scenario checks need domains/<name>/routes/).
        if ["unknown_key", "bad_move", "bad_count"].contains(&name) {
            let (code, _, verr) = hydra(&["validate", &p.display().to_string()]);
            assert_eq!(code, 2, "validate {name}: {verr}");
            assert!(verr.contains(&at), "validate {name}: {verr}");
        }
    }
    // A bad novelty file and a bad strength are bad input too.
    let (code, _, err) = hydra(&[
        "sim",
        "domains/military",
        "--route",
        "domains/military/routes/nominal.yaml",
        "--novelty",
        "novelties/sam_range.yaml",
        "--strength",
        "9",
        "--out",
        &scratch("bad-strength").display().to_string(),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--strength 9 is outside"), "{err}");
    let _ = std::fs::remove_dir_all(scratch("bad-routes"));
}

#[test]
fn shipped_routes_fly_and_help_has_an_example() {
    let (code, out, _) = hydra(&["sim", "--help"]);
    assert_eq!(code, 0);
    assert!(out.contains("Example"), "{out}");
    for (route, fire) in [
        ("nominal", "(15, 15)"),
        ("p3", "(14, 15)"),
        ("relay", "(15, 15)"),
    ] {
        let dir = scratch(&format!("route-{route}"));
        let r = format!("domains/military/routes/{route}.yaml");
        let o = dir.display().to_string();
        let (code, stdout, err) = hydra(&[
            "sim",
            "domains/military/scenario.yaml",
            "--route",
            &r,
            "--out",
            &o,
        ]);
        assert_eq!(code, 0, "{route}: {err}");
        assert!(stdout.contains("target TGT destroyed"), "{route}: {stdout}");
        let text = std::fs::read_to_string(dir.join("trajectory.jsonl")).unwrap_or_default();
        let release = text
            .lines()
            .position(|l| l.contains("\"event\":\"release\""))
            .unwrap_or(0);
        // The release happens at the route's fire cell: the shooter's state row just before.
        let shooter_row = text
            .lines()
            .take(release)
            .filter(|l| l.contains("\"type\":\"state\"") && l.contains("\"aircraft\":\"A1\""))
            .last()
            .unwrap_or_default();
        let v: Value = serde_json::from_str(shooter_row).unwrap_or_default();
        assert_eq!(
            format!("({}, {})", cell(&v["cell"]).0, cell(&v["cell"]).1),
            fire,
            "{route}"
        );
        let _ = std::fs::remove_dir_all(&dir);
    }
}
