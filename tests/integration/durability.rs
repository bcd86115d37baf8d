//! Results survive what happens to a long run (issue #7): a SIGKILL at a random point and a
//! resume give byte-identical files; a full disk gives a clear error, keeps every record
//! already written and earlier results intact, and a resume after freeing space completes
//! the same files; an unwritable `--out` or one holding another experiment's results is a
//! clear error with exit code 2 that changes nothing.
//!
//! These tests drive the real binary (`CARGO_BIN_EXE_hydra-exp`), since a kill must hit a
//! separate process.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use rand::{Rng, SeedableRng};

const BIN: &str = env!("CARGO_BIN_EXE_hydra-exp");

/// The deterministic result files (timings.* hold wall-clock measurements).
const DETERMINISTIC: [&str; 5] = [
    "battles.parquet",
    "trials.parquet",
    "repairs.parquet",
    "report.md",
    "run.json",
];

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!(
        "hydra-exp-durability-{}-{name}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn run_args(out: &Path, trials: u32, resume: bool) -> Vec<String> {
    let mut v = vec![
        "run".to_string(),
        "experiments/smoke.yaml".into(),
        "--quiet".into(),
        "--jobs".into(),
        "2".into(),
        "--set".into(),
        format!("trials={trials}"),
        "--out".into(),
        out.display().to_string(),
    ];
    if resume {
        v.push("--resume".into());
    }
    v
}

/// Runs the binary to completion: (exit code, stdout, stderr).
fn hydra(args: &[String]) -> (i32, String, String) {
    let o = Command::new(BIN)
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("spawn hydra-exp");
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

fn records(out: &Path) -> usize {
    std::fs::read_dir(out.join("runs")).map_or(0, |d| {
        d.filter_map(|e| e.ok())
            .filter(|e| e.path().extension().is_some_and(|x| x == "json"))
            .count()
    })
}

/// Every file under `dir` with its bytes, by relative path.
fn snapshot(dir: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    let mut m = BTreeMap::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).expect("read dir").flatten() {
            let p = e.path();
            if p.is_dir() {
                stack.push(p);
            } else {
                let rel = p.strip_prefix(dir).expect("under dir").to_path_buf();
                m.insert(rel, std::fs::read(&p).expect("read"));
            }
        }
    }
    m
}

fn assert_same_results(a: &Path, b: &Path, what: &str) {
    for f in DETERMINISTIC {
        assert!(
            std::fs::read(a.join(f)).expect("reference file") == std::fs::read(b.join(f)).expect(f),
            "{f} differs: {what}"
        );
    }
}

/// Kills the run with SIGKILL at seeded random points (after a random number of finished
/// records, or after a random delay that may fall into start-up or the final assembly),
/// resumes each time, and checks the final files equal an uninterrupted run's.
#[test]
fn a_run_killed_at_random_points_and_resumed_gives_identical_files() {
    let trials = 12; // 48 runs
    let reference = tmp("kill-reference");
    let t0 = Instant::now();
    let (code, out, err) = hydra(&run_args(&reference, trials, false));
    assert_eq!(code, 0, "{out}\n{err}");
    let full = t0.elapsed();
    let total = records(&reference);
    assert_eq!(total, 48);

    let dir = tmp("kill");
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(20261213);
    let mut kills = 0;
    for round in 0..12 {
        let mut child = Command::new(BIN)
            .args(run_args(&dir, trials, true))
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .expect("spawn");
        let started = Instant::now();
        // Even rounds: after k more records; odd rounds: after a random delay.
        let have = records(&dir);
        let want = have + rng.random_range(1..=4usize);
        // A delay within the time the remaining runs take, so it can land anywhere,
        // start-up and the final assembly included.
        let left = (total - have) as f64 / total as f64;
        let delay = full.mul_f64(rng.random_range(0.0..1.0) * left);
        let mut finished = false;
        loop {
            if child.try_wait().expect("try_wait").is_some() {
                finished = true;
                break;
            }
            let due = if round % 2 == 0 {
                records(&dir) >= want
            } else {
                started.elapsed() >= delay
            };
            if due {
                child.kill().expect("SIGKILL");
                kills += 1;
                break;
            }
            std::thread::sleep(Duration::from_millis(1));
        }
        let _ = child.wait();
        if finished {
            break;
        }
        // Whatever was written is whole: every record parses.
        for e in std::fs::read_dir(dir.join("runs"))
            .into_iter()
            .flatten()
            .flatten()
        {
            let p = e.path();
            if p.extension().is_some_and(|x| x == "json") {
                let bytes = std::fs::read(&p).expect("record");
                assert!(
                    serde_json::from_slice::<serde_json::Value>(&bytes).is_ok(),
                    "{} is torn",
                    p.display()
                );
            }
        }
    }
    assert!(
        kills >= 3,
        "only {kills} kills landed: the run is too quick"
    );
    let (code, out, err) = hydra(&run_args(&dir, trials, true));
    assert_eq!(code, 0, "{out}\n{err}");
    assert!(out.contains("skipped"), "{out}");
    assert_same_results(&reference, &dir, "killed and resumed vs uninterrupted");
    let _ = std::fs::remove_dir_all(&reference);
    let _ = std::fs::remove_dir_all(&dir);
}

/// A small tmpfs, unmounted on drop.
struct SmallDisk(PathBuf);

impl SmallDisk {
    fn mount(name: &str, size: &str) -> Option<SmallDisk> {
        let d = tmp(name);
        std::fs::create_dir_all(&d).expect("mount point");
        let ok = Command::new("mount")
            .args(["-t", "tmpfs", "-o", &format!("size={size}"), "tmpfs"])
            .arg(&d)
            .status()
            .is_ok_and(|s| s.success());
        ok.then_some(SmallDisk(d))
    }

    fn resize(&self, size: &str) {
        let ok = Command::new("mount")
            .args(["-o", &format!("remount,size={size}")])
            .arg(&self.0)
            .status()
            .is_ok_and(|s| s.success());
        assert!(ok, "remount {}", self.0.display());
    }
}

impl Drop for SmallDisk {
    fn drop(&mut self) {
        let _ = Command::new("umount").arg("-l").arg(&self.0).status();
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn is_root() -> bool {
    std::fs::read_to_string("/proc/self/status").is_ok_and(|s| {
        s.lines()
            .find(|l| l.starts_with("Uid:"))
            .and_then(|l| l.split_whitespace().nth(1).map(|u| u == "0"))
            .unwrap_or(false)
    })
}

/// Disk full: a 640 KiB tmpfs holds one finished smoke result set; a bigger run on it fails
/// with a clear error naming the file and "No space left on device", exit code 1. The
/// earlier results are byte-identical, every record written before the error parses, and
/// once there is room `--resume` completes files identical to an uninterrupted run.
#[test]
fn a_full_disk_is_a_clear_error_that_loses_nothing() {
    if !is_root() {
        // Mounting a tmpfs needs root; CI runs as root, so this runs there.
        eprintln!(
            "a_full_disk_is_a_clear_error_that_loses_nothing: needs root to mount a tmpfs; not run"
        );
        return;
    }
    let disk = SmallDisk::mount("full-disk", "640k").expect("root can mount a tmpfs");
    let earlier = disk.0.join("earlier");
    let (code, out, err) = hydra(&run_args(&earlier, 2, false));
    assert_eq!(code, 0, "the smoke results fit: {out}\n{err}");
    let before = snapshot(&earlier);

    let big = disk.0.join("big");
    let (code, out, err) = hydra(&run_args(&big, 20, false));
    assert_eq!(code, 1, "disk full is a run failure: {out}\n{err}");
    assert!(err.contains("No space left on device"), "{err}");
    assert!(
        err.contains(&big.display().to_string()),
        "names the file: {err}"
    );
    assert!(err.contains("--resume"), "says how to go on: {err}");
    assert!(!err.contains("panicked"), "{err}");
    assert_eq!(before, snapshot(&earlier), "earlier results changed");
    let kept = records(&big);
    assert!(kept > 0, "records written before the disk filled are kept");
    for (p, bytes) in snapshot(&big.join("runs")) {
        if p.extension().is_some_and(|x| x == "json") {
            assert!(
                serde_json::from_slice::<serde_json::Value>(&bytes).is_ok(),
                "{} is torn",
                p.display()
            );
        }
    }

    disk.resize("32m");
    let (code, out, err) = hydra(&run_args(&big, 20, true));
    assert_eq!(code, 0, "{out}\n{err}");
    assert!(out.contains(&format!("{kept} skipped")), "{out}");
    let reference = tmp("full-disk-reference");
    let (code, out, err) = hydra(&run_args(&reference, 20, false));
    assert_eq!(code, 0, "{out}\n{err}");
    assert_same_results(&reference, &big, "resumed after disk full vs uninterrupted");
    let _ = std::fs::remove_dir_all(&reference);
}

/// An unwritable `--out` and one holding another experiment's results: exit 2, a message
/// that says what is wrong, and the other results untouched.
#[test]
fn bad_out_dirs_are_refused_with_exit_2_and_change_nothing() {
    let (code, _, err) = hydra(&run_args(Path::new("/proc/hydra-exp-no"), 2, false));
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("output directory /proc/hydra-exp-no"), "{err}");

    let other = tmp("other-experiment");
    let (code, out, err) = hydra(&[
        "run".to_string(),
        "experiments/smoke.yaml".into(),
        "--quiet".into(),
        "--set".into(),
        "name=another".into(),
        "--out".into(),
        other.display().to_string(),
    ]);
    assert_eq!(code, 0, "{out}\n{err}");
    let before = snapshot(&other);
    for resume in [false, true] {
        let (code, _, err) = hydra(&run_args(&other, 2, resume));
        assert_eq!(code, 2, "{err}");
        assert!(
            err.contains("holds results of experiment `another`, not `smoke`"),
            "{err}"
        );
    }
    assert_eq!(
        before,
        snapshot(&other),
        "the other experiment's results changed"
    );
    let _ = std::fs::remove_dir_all(&other);
}
