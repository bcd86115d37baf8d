//! Fuzz target: arbitrary bytes as one configuration file, loaded and checked the way
//! `hydra-exp validate` does, with every diagnostic rendered. The first byte picks the file
//! (mod 7): an experiment, a novelty file an experiment names, or one file of a copy of
//! domains/military (domain.yaml, scenario.yaml, mmo.yaml, fidelity/high.yaml), or a route
//! file checked against the reference scenario. The rest is the file's text. Any panic,
//! overflow or hang is a bug; a diagnostic is the expected answer to bad input.
#![no_main]

#[path = "../../../src/config/mod.rs"]
#[allow(dead_code, unused_imports)]
mod config;
#[path = "../../../src/diagnostic.rs"]
#[allow(dead_code, unused_imports)]
mod diagnostic;
// `config` reads domain folders by their plug-in and checks their PDDL+ file with the
// plug-in's planning step, so the plug-ins, the PDDL+ library and the planner come along.
#[path = "../../../src/domains/mod.rs"]
#[allow(dead_code, unused_imports)]
mod domains;
#[path = "../../../src/pddl/mod.rs"]
#[allow(dead_code, unused_imports)]
mod pddl;
#[path = "../../../src/planner/mod.rs"]
#[allow(dead_code, unused_imports)]
mod planner;
#[path = "../../../src/rng.rs"]
#[allow(dead_code, unused_imports)]
mod rng;
#[path = "../../../src/world/mod.rs"]
#[allow(dead_code, unused_imports)]
mod world;

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use libfuzzer_sys::fuzz_target;

/// A scratch copy of the experiment tree (domains/military, novelties, experiments/paper.yaml)
/// in a temporary directory, made once per process.
fn tree() -> &'static PathBuf {
    static TREE: OnceLock<PathBuf> = OnceLock::new();
    TREE.get_or_init(|| {
        let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
        let dst = std::env::temp_dir().join(format!("hydra-exp-fuzz-config-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dst);
        for dir in ["domains/military", "domains/military/fidelity", "novelties", "experiments"] {
            std::fs::create_dir_all(dst.join(dir)).expect("scratch dir");
            for e in std::fs::read_dir(src.join(dir)).expect("source dir").flatten() {
                let p = e.path();
                if p.is_file() {
                    std::fs::copy(&p, dst.join(dir).join(e.file_name())).expect("copy");
                }
            }
        }
        dst
    })
}

/// Writes `text` over `rel` in the scratch tree, runs `f`, and puts the original back.
fn with_file(rel: &str, text: &[u8], f: impl FnOnce(&Path)) {
    let root = tree();
    let path = root.join(rel);
    let original = std::fs::read(&path).ok();
    std::fs::write(&path, text).expect("write");
    f(root);
    match original {
        Some(o) => std::fs::write(&path, o).expect("restore"),
        None => {
            let _ = std::fs::remove_file(&path);
        }
    }
}

fn show<T>(r: Result<T, Vec<config::ConfigError>>) {
    if let Err(d) = r {
        let _ = config::diag::render_all(&d);
    }
}

fuzz_target!(|data: &[u8]| {
    let Some((&which, text)) = data.split_first() else {
        return;
    };
    match which % 7 {
        0 => with_file("experiments/fuzz.yaml", text, |root| {
            show(config::load_experiment(&root.join("experiments/fuzz.yaml"), &[]));
        }),
        1 => with_file("novelties/fuzz.yaml", text, |root| {
            let exp = root.join("experiments/fuzz-novelty.yaml");
            std::fs::write(
                &exp,
                "extends: paper.yaml\nnovelties: [../novelties/fuzz.yaml]\n",
            )
            .expect("experiment");
            show(config::load_experiment(&exp, &[]));
        }),
        2 => with_file("domains/military/domain.yaml", text, |root| {
            show(config::load_domain(&root.join("domains/military"), None));
        }),
        3 => with_file("domains/military/scenario.yaml", text, |root| {
            show(config::load_domain(&root.join("domains/military"), None));
        }),
        4 => with_file("domains/military/mmo.yaml", text, |root| {
            show(config::load_domain(&root.join("domains/military"), None));
        }),
        5 => with_file("domains/military/fidelity/high.yaml", text, |root| {
            show(config::load_domain(&root.join("domains/military"), None));
        }),
        _ => with_file("domains/military/routes-fuzz.yaml", text, |root| {
            let scenario =
                config::load_scenario(&root.join("domains/military/scenario.yaml"), None).ok();
            show(config::load_route(
                &root.join("domains/military/routes-fuzz.yaml"),
                scenario.as_ref(),
            ));
        }),
    }
});
