//! `hydra-exp validate`: check files, print every diagnostic, exit 2 on any error.

use super::exit;
use std::io::Write;
use std::path::PathBuf;

use crate::config::{self, diag};

pub(super) fn validate(
    files: &[PathBuf],
    set: &[String],
    sweep: &[String],
    out: &mut dyn Write,
    err: &mut dyn Write,
) -> i32 {
    let mut all = Vec::new();
    for f in files {
        match config::validate_path(f, set, sweep) {
            Ok(kind) => {
                let _ = writeln!(
                    out,
                    "ok: {} ({})",
                    config::load::normalize(f).display(),
                    kind.name()
                );
            }
            Err(mut d) => all.append(&mut d),
        }
    }
    if all.is_empty() {
        exit::OK
    } else {
        let _ = write!(err, "{}", diag::render_all(&all));
        exit::BAD_INPUT
    }
}
