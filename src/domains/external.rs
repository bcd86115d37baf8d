//! The external simulator protocol: a user's own environment as a child process speaking
//! JSON lines over stdin/stdout (docs/domains.md, "External simulators").
//!
//! One request line, one reply line:
//!
//! ```text
//! → {"op":"reset","seed":7,"novelty":{"length":2.0}}    ← {"obs":[0.01,-0.02,0.03,0.04],"done":false}
//! → {"op":"step","action":[1]}                           ← {"obs":[...],"done":true}
//!                                                        ← {"error":"why"}  (either request)
//! ```
//!
//! Owns: starting the process, the per-message timeout (a reader thread and a channel's
//! `recv_timeout`), the last lines of its stderr, and typed errors for every way it can
//! fail ([`ExternalError`]): it exited (status and stderr tail), it did not answer in time
//! (it is killed), it answered something that is not a reply (the line and what was
//! expected), or it reported an error itself.
//!
//! Invariants: numbers in replies are read with Rust's correctly rounded `str::parse`, not
//! serde_json's default float parser (without its `float_roundtrip` feature, 19 of every
//! 200 shortest round-trip doubles drawn uniformly from [−0.1, 0.1) came back one ulp off
//! with serde_json 1.0.157), so a simulator printing
//! shortest round-trip floats (Python's `json`, serde_json, ryu) is read bit for bit;
//! requests are written by serde_json (shortest round-trip). After the first failure the
//! process is killed and every later call returns [`ExternalError::Dead`]; dropping the
//! handle kills and reaps the process. Nothing here panics on what the process prints.

use serde::Deserialize;
use std::collections::{BTreeMap, VecDeque};
use std::io::{BufRead, BufReader, Read, Write};
use std::process::{Child, ChildStdin, Command, Stdio};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{self, Receiver, RecvTimeoutError};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// The longest reply line read (bytes); a longer one is garbage.
pub const MAX_LINE_BYTES: usize = 1 << 20;
/// Lines of stderr kept for an error message.
pub const STDERR_TAIL_LINES: usize = 20;
/// How long an exited process is given to report its status and finish its stderr.
const EXIT_GRACE: Duration = Duration::from_millis(500);

/// What the reply lines must look like (for [`ExternalError::Garbage`]).
pub const EXPECTED_REPLY: &str = r#"one JSON object per line: {"obs": [finite numbers], "done": true|false} or {"error": "message"}"#;

/// How an external simulator failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ExternalError {
    /// The command could not be started.
    #[error("cannot start simulator `{command}`: {message}")]
    Spawn {
        /// The command line.
        command: String,
        /// The operating system's reason.
        message: String,
    },
    /// The process closed its output or exited.
    #[error("simulator `{command}` exited during {during} ({status}){}", stderr_block(.stderr))]
    Exited {
        /// The command line.
        command: String,
        /// The request it was answering.
        during: String,
        /// Its exit status, as the OS reports it.
        status: String,
        /// The last lines of its stderr.
        stderr: String,
    },
    /// No reply within the timeout; the process was killed.
    #[error("simulator `{command}` did not answer {during} within {} ms (killed){}", .timeout.as_millis(), stderr_block(.stderr))]
    Timeout {
        /// The command line.
        command: String,
        /// The request.
        during: String,
        /// The timeout.
        timeout: Duration,
        /// The last lines of its stderr.
        stderr: String,
    },
    /// A reply that is not one.
    #[error("simulator `{command}` answered {during} with `{line}`: expected {expected}")]
    Garbage {
        /// The command line.
        command: String,
        /// The request.
        during: String,
        /// The line (up to 200 characters).
        line: String,
        /// What was expected, and what was wrong.
        expected: String,
    },
    /// The simulator answered `{"error": ...}`.
    #[error("simulator `{command}` reported an error during {during}: {message}")]
    Remote {
        /// The command line.
        command: String,
        /// The request.
        during: String,
        /// Its message.
        message: String,
    },
    /// A call after an earlier failure.
    #[error("simulator `{command}` failed earlier and was stopped")]
    Dead {
        /// The command line.
        command: String,
    },
}

fn stderr_block(s: &str) -> String {
    if s.is_empty() {
        String::new()
    } else {
        format!("; its stderr ended with:\n{s}")
    }
}

/// One reply.
#[derive(Debug, Clone, PartialEq)]
pub struct Reply {
    /// The observation.
    pub obs: Vec<f64>,
    /// The episode ended.
    pub done: bool,
}

/// What the reader thread passes on.
enum Line {
    Text(String),
    TooLong,
    Eof,
    Failed(String),
}

/// A running external simulator.
#[derive(Debug)]
pub struct ExternalSim {
    command: String,
    child: Child,
    stdin: Option<ChildStdin>,
    lines: Receiver<Line>,
    stderr: Arc<Mutex<VecDeque<String>>>,
    stderr_done: Arc<AtomicBool>,
    timeout: Duration,
    steps: u64,
    dead: bool,
}

impl std::fmt::Debug for Line {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("Line")
    }
}

impl ExternalSim {
    /// Start `command` (program and arguments) with `timeout` per reply.
    pub fn start(command: &[String], timeout: Duration) -> Result<ExternalSim, ExternalError> {
        let shown = command.join(" ");
        let spawn_err = |message: String| ExternalError::Spawn {
            command: shown.clone(),
            message,
        };
        let Some((program, args)) = command.split_first() else {
            return Err(spawn_err("the command is empty".into()));
        };
        let mut child = Command::new(program)
            .args(args)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .map_err(|e| spawn_err(e.to_string()))?;
        let (Some(stdin), Some(stdout), Some(stderr)) =
            (child.stdin.take(), child.stdout.take(), child.stderr.take())
        else {
            let _ = child.kill();
            let _ = child.wait();
            return Err(spawn_err("no pipes to the process".into()));
        };
        let (tx, lines) = mpsc::channel();
        std::thread::spawn(move || read_lines(stdout, tx));
        let tail = Arc::new(Mutex::new(VecDeque::new()));
        let done = Arc::new(AtomicBool::new(false));
        {
            let (tail, done) = (tail.clone(), done.clone());
            std::thread::spawn(move || {
                for line in BufReader::new(stderr).lines() {
                    let Ok(line) = line else { break };
                    if let Ok(mut t) = tail.lock() {
                        if t.len() == STDERR_TAIL_LINES {
                            t.pop_front();
                        }
                        t.push_back(line);
                    }
                }
                done.store(true, Ordering::Release);
            });
        }
        Ok(ExternalSim {
            command: shown,
            child,
            stdin: Some(stdin),
            lines,
            stderr: tail,
            stderr_done: done,
            timeout,
            steps: 0,
            dead: false,
        })
    }

    /// Change the timeout of the replies to come (e.g. a generous one for start-up and the
    /// first reset, a tight one per step).
    pub fn set_timeout(&mut self, timeout: Duration) {
        self.timeout = timeout;
    }

    /// The command line.
    pub fn command(&self) -> &str {
        &self.command
    }

    /// Start an episode with `seed`; `novelty` maps constant names to their values.
    pub fn reset(
        &mut self,
        seed: u64,
        novelty: &BTreeMap<String, f64>,
    ) -> Result<Reply, ExternalError> {
        self.steps = 0;
        let msg = serde_json::json!({"op": "reset", "seed": seed, "novelty": novelty});
        self.exchange(&msg, format!("reset (seed {seed})"))
    }

    /// Send the commands of one step.
    pub fn step(&mut self, action: &[f64]) -> Result<Reply, ExternalError> {
        self.steps += 1;
        let msg = serde_json::json!({"op": "step", "action": action});
        self.exchange(&msg, format!("step {}", self.steps))
    }

    fn exchange(
        &mut self,
        msg: &serde_json::Value,
        during: String,
    ) -> Result<Reply, ExternalError> {
        if self.dead {
            return Err(ExternalError::Dead {
                command: self.command.clone(),
            });
        }
        let r = self.exchange_live(msg, &during);
        if r.is_err() {
            self.stop();
        }
        r
    }

    fn exchange_live(
        &mut self,
        msg: &serde_json::Value,
        during: &str,
    ) -> Result<Reply, ExternalError> {
        let written = match self.stdin.as_mut() {
            Some(w) => writeln!(w, "{msg}").and_then(|()| w.flush()).is_ok(),
            None => false,
        };
        if !written {
            return Err(self.exited(during));
        }
        match self.lines.recv_timeout(self.timeout) {
            Ok(Line::Text(line)) => parse_reply(&line).map_err(|why| match why {
                ReplyError::Remote(message) => ExternalError::Remote {
                    command: self.command.clone(),
                    during: during.to_string(),
                    message,
                },
                ReplyError::Shape(expected) => ExternalError::Garbage {
                    command: self.command.clone(),
                    during: during.to_string(),
                    line: line.chars().take(200).collect(),
                    expected,
                },
            }),
            Ok(Line::TooLong) => Err(ExternalError::Garbage {
                command: self.command.clone(),
                during: during.to_string(),
                line: "…".into(),
                expected: format!("a line of at most {MAX_LINE_BYTES} bytes"),
            }),
            Ok(Line::Failed(e)) => Err(ExternalError::Garbage {
                command: self.command.clone(),
                during: during.to_string(),
                line: String::new(),
                expected: format!("UTF-8 text ({e})"),
            }),
            Ok(Line::Eof) | Err(RecvTimeoutError::Disconnected) => Err(self.exited(during)),
            Err(RecvTimeoutError::Timeout) => {
                let _ = self.child.kill();
                let _ = self.child.wait();
                Err(ExternalError::Timeout {
                    command: self.command.clone(),
                    during: during.to_string(),
                    timeout: self.timeout,
                    stderr: self.stderr_tail(),
                })
            }
        }
    }

    /// The error of a process that closed its output: its status (waited for up to
    /// [`EXIT_GRACE`]) and its stderr tail.
    fn exited(&mut self, during: &str) -> ExternalError {
        let start = Instant::now();
        let status = loop {
            match self.child.try_wait() {
                Ok(Some(st)) => break st.to_string(),
                Ok(None) if start.elapsed() < EXIT_GRACE => {
                    std::thread::sleep(Duration::from_millis(2));
                }
                Ok(None) => break "closed its output but is still running; killed".into(),
                Err(e) => break format!("status unknown: {e}"),
            }
        };
        while !self.stderr_done.load(Ordering::Acquire) && start.elapsed() < EXIT_GRACE {
            std::thread::sleep(Duration::from_millis(2));
        }
        ExternalError::Exited {
            command: self.command.clone(),
            during: during.to_string(),
            status,
            stderr: self.stderr_tail(),
        }
    }

    fn stderr_tail(&self) -> String {
        self.stderr
            .lock()
            .map(|t| t.iter().cloned().collect::<Vec<_>>().join("\n"))
            .unwrap_or_default()
    }

    fn stop(&mut self) {
        self.dead = true;
        self.stdin = None;
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

impl Drop for ExternalSim {
    fn drop(&mut self) {
        self.stop();
    }
}

fn read_lines(stdout: impl Read, tx: mpsc::Sender<Line>) {
    let mut r = BufReader::new(stdout);
    loop {
        let mut buf = Vec::new();
        let limit = MAX_LINE_BYTES as u64 + 1;
        let line = match (&mut r).take(limit).read_until(b'\n', &mut buf) {
            Ok(0) => Line::Eof,
            Ok(_) if buf.last() != Some(&b'\n') && buf.len() > MAX_LINE_BYTES => Line::TooLong,
            Ok(_) => match String::from_utf8(buf) {
                Ok(s) => Line::Text(s.trim_end_matches(['\n', '\r']).to_string()),
                Err(e) => Line::Failed(e.to_string()),
            },
            Err(e) => Line::Failed(e.to_string()),
        };
        let last = !matches!(line, Line::Text(_));
        if tx.send(line).is_err() || last {
            return;
        }
    }
}

/// Why a line is not a good reply.
enum ReplyError {
    /// `{"error": ...}`.
    Remote(String),
    /// Not a reply; what was expected.
    Shape(String),
}

/// The wire form, numbers turned into `#`-marked strings by [`quote_numbers`].
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Wire {
    #[serde(default)]
    obs: Option<Vec<String>>,
    #[serde(default)]
    done: Option<bool>,
    #[serde(default)]
    error: Option<String>,
}

fn parse_reply(line: &str) -> Result<Reply, ReplyError> {
    let shape = |why: String| ReplyError::Shape(format!("{EXPECTED_REPLY} ({why})"));
    let wire: Wire = serde_json::from_str(&quote_numbers(line))
        .map_err(|e| shape(e.to_string().replace('#', "")))?;
    if let Some(message) = wire.error {
        return Err(ReplyError::Remote(message));
    }
    let (Some(obs), Some(done)) = (wire.obs, wire.done) else {
        return Err(shape("`obs` and `done` are both required".into()));
    };
    let mut values = Vec::with_capacity(obs.len());
    for (i, o) in obs.iter().enumerate() {
        let v = o
            .strip_prefix('#')
            .and_then(|t| t.parse::<f64>().ok())
            .filter(|v| v.is_finite());
        match v {
            Some(v) => values.push(v),
            None => return Err(shape(format!("obs[{i}] = {o:?} is not a finite number"))),
        }
    }
    Ok(Reply { obs: values, done })
}

/// The line with every number outside a string replaced by the string `"#<number>"`, so
/// that the number's text reaches `str::parse` (correctly rounded) instead of
/// serde_json's float parser. Strings (and their escapes) are copied unchanged.
fn quote_numbers(line: &str) -> String {
    let mut out = String::with_capacity(line.len() + 16);
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        if c == '"' {
            out.push(c);
            while let Some(d) = chars.next() {
                out.push(d);
                if d == '\\' {
                    if let Some(e) = chars.next() {
                        out.push(e);
                    }
                } else if d == '"' {
                    break;
                }
            }
        } else if c == '-' || c.is_ascii_digit() {
            out.push_str("\"#");
            out.push(c);
            while let Some(&d) = chars.peek() {
                if d.is_ascii_digit() || matches!(d, '.' | 'e' | 'E' | '+' | '-') {
                    out.push(d);
                    chars.next();
                } else {
                    break;
                }
            }
            out.push('"');
        } else {
            out.push(c);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ok(line: &str) -> Reply {
        match parse_reply(line) {
            Ok(r) => r,
            Err(ReplyError::Remote(m)) => panic!("remote {m}"),
            Err(ReplyError::Shape(m)) => panic!("shape {m}"),
        }
    }

    fn shape(line: &str) -> String {
        match parse_reply(line) {
            Err(ReplyError::Shape(m)) => m,
            _ => panic!("{line} should be garbage"),
        }
    }

    #[test]
    fn replies_parse_and_numbers_are_exact() {
        // 17 significant digits above 2⁵³: the case a two-rounding parser gets wrong.
        let tricky = "0.012345678901234567";
        let r = ok(&format!(
            r#"{{"obs": [{tricky}, -1e-7, 3, -0.0], "done": false}}"#
        ));
        assert_eq!(r.obs[0].to_bits(), tricky.parse::<f64>().unwrap().to_bits());
        assert_eq!(r.obs[1], -1e-7);
        assert_eq!(r.obs[2], 3.0);
        assert!(r.obs[3] == 0.0 && r.obs[3].is_sign_negative());
        assert!(!r.done);
        // Every double round-trips through serde_json's printing and this reading.
        let mut g = crate::domains::cartpole::numeric::SplitMix64::new(
            1,
            crate::domains::cartpole::numeric::Stream::Sensor,
        );
        for _ in 0..2000 {
            let v = f64::from_bits(g.next_u64() >> 2);
            let v = if v.is_finite() { v } else { 1.5 };
            let line = serde_json::json!({"obs": [v, -v], "done": true}).to_string();
            let r = ok(&line);
            assert_eq!(
                (r.obs[0].to_bits(), r.obs[1].to_bits()),
                (v.to_bits(), (-v).to_bits())
            );
        }
    }

    #[test]
    fn strings_keep_their_digits_and_errors_are_remote() {
        match parse_reply(r#"{"error": "bad seed -3 \" 12"}"#) {
            Err(ReplyError::Remote(m)) => assert_eq!(m, r#"bad seed -3 " 12"#),
            _ => panic!("expected a remote error"),
        }
    }

    #[test]
    fn garbage_says_what_was_expected() {
        assert!(shape("this is not JSON").contains(r#"{"obs""#));
        assert!(shape(r#"{"obs": [1, 2]}"#).contains("both required"));
        assert!(shape(r#"{"obs": ["1"], "done": false}"#).contains("obs[0]"));
        assert!(shape(r#"{"obs": [1e999], "done": false}"#).contains("finite"));
        assert!(shape(r#"{"obs": [1], "done": false, "extra": 1}"#).contains("extra"));
        shape(r#"{"obs": [1], "done": 1}"#);
    }

    #[test]
    fn an_empty_or_missing_command_is_a_spawn_error() {
        let e = ExternalSim::start(&[], Duration::from_millis(100)).unwrap_err();
        assert!(matches!(e, ExternalError::Spawn { .. }), "{e}");
        let e = ExternalSim::start(
            &["/nonexistent/hydra-sim".to_string()],
            Duration::from_millis(100),
        )
        .unwrap_err();
        assert!(e.to_string().contains("cannot start"), "{e}");
    }
}
