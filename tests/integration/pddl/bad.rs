//! Bad-input corpus: every file in `tests/data/pddl/bad/` (and a few inputs generated here:
//! 100k-deep nesting, 50 MB) yields errors with file:line:column and a caret excerpt, and
//! never a panic or stack overflow. The rendered errors are `insta` snapshots.
//! Problem files are checked against `bad/base-domain.pddl`. The checks are strict about
//! requirements and dialect constructs (`CheckOptions::strict_requirements`,
//! `strict_dialect`), which are warnings by default (`dialects` tests those).

use super::repo_root;
use hydra_exp::pddl::check::{check_domain, check_problem, has_errors, CheckOptions};
use hydra_exp::pddl::error::render_all;
use hydra_exp::pddl::parse::load_file;
use hydra_exp::pddl::{parse_file, Diagnostic, PddlFile};

const STRICT: CheckOptions = CheckOptions {
    strict_requirements: true,
    strict_domain_name: false,
    strict_dialect: true,
};

/// All diagnostics for one input (reader/parser error, or check diagnostics).
fn diagnose(bytes: &[u8], name: &str) -> Vec<Diagnostic> {
    match parse_file(bytes, name) {
        Err(e) => vec![e],
        Ok(PddlFile::Domain(d)) => check_domain(&d, STRICT),
        Ok(PddlFile::Problem(p)) => {
            let base = repo_root().join("tests/data/pddl/bad/base-domain.pddl");
            let Ok(PddlFile::Domain(d)) = load_file(&base) else {
                panic!("base domain does not parse");
            };
            check_problem(&d, &p, STRICT)
        }
    }
}

fn render(bytes: &[u8], name: &str) -> String {
    let diags = diagnose(bytes, name);
    assert!(has_errors(&diags), "{name}: no error reported");
    render_all(&diags, &String::from_utf8_lossy(bytes))
}

#[test]
fn base_domain_is_valid() {
    let base = repo_root().join("tests/data/pddl/bad/base-domain.pddl");
    let bytes = std::fs::read(&base).unwrap_or_default();
    assert!(!has_errors(&diagnose(&bytes, "base-domain.pddl")));
}

#[test]
fn corpus_files_give_located_errors() {
    let dir = repo_root().join("tests/data/pddl/bad");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .map(|rd| rd.flatten().map(|e| e.path()).collect())
        .unwrap_or_default();
    files.retain(|p: &std::path::PathBuf| {
        p.extension().is_some_and(|x| x == "pddl")
            && p.file_name().is_some_and(|n| n != "base-domain.pddl")
    });
    files.sort();
    assert!(files.len() >= 20, "only {} bad cases", files.len());
    for path in files {
        let stem = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        let name = format!("tests/data/pddl/bad/{stem}.pddl");
        let bytes = std::fs::read(&path).unwrap_or_default();
        let out = render(&bytes, &name);
        // file:line:column on the first line, and a caret excerpt unless the file is empty.
        assert!(out.starts_with(&format!("{name}:")), "{out}");
        if !bytes.iter().all(|b| b.is_ascii_whitespace()) && !stem.contains("comment-only") {
            assert!(out.contains('^'), "{name}: no caret\n{out}");
        }
        insta::assert_snapshot!(stem, out);
    }
}

/// Multi-byte text before the offending token (`prêt`, and `holding` after it): the header's
/// column and the caret both count characters, so the carets sit exactly under the token.
#[test]
fn carets_count_characters_after_non_ascii_text() {
    let name = "tests/data/pddl/bad/31-non-ascii-before-error.pddl";
    let bytes = std::fs::read(repo_root().join(name)).unwrap_or_default();
    let diags = diagnose(&bytes, name);
    let text = String::from_utf8_lossy(&bytes);
    let tokens: Vec<_> = diags.iter().map(|d| (d.span.line, d.span.col)).collect();
    assert_eq!(tokens, [(7, 36), (7, 46)], "{diags:?}");
    for (d, token) in diags.iter().zip(["prêt", "holding"]) {
        let out = d.render(&text);
        let lines: Vec<&str> = out.lines().collect();
        assert!(
            lines[0].starts_with(&format!("{name}:7:{}: error", d.span.col)),
            "{out}"
        );
        let source = lines[2].trim_start_matches("7 | ");
        let carets = lines[3].trim_start_matches("  | ");
        let col = carets.chars().take_while(|&c| c == ' ').count();
        assert_eq!(col + 1, d.span.col as usize, "{out}");
        let under: String = source
            .chars()
            .skip(col)
            .take(carets.trim_start().len())
            .collect();
        assert_eq!(under, token, "{out}");
    }
}

#[test]
fn deep_nesting_100k_is_an_error_not_a_crash() {
    let n = 100_000;
    let text = format!(
        "(define (domain d) (:predicates (p)) (:action a :parameters () :precondition {}(p){} :effect (p)))",
        "(and ".repeat(n),
        ")".repeat(n)
    );
    let out = render(text.as_bytes(), "generated/deep-formula.pddl");
    assert!(out.contains("nesting too deep"), "{out}");
    insta::assert_snapshot!("generated-deep-formula-100k", out);

    let raw = format!("{}{}", "(".repeat(n), ")".repeat(n));
    let out = render(raw.as_bytes(), "generated/deep-parens.pddl");
    insta::assert_snapshot!("generated-deep-parens-100k", out);

    let unclosed = "(".repeat(n);
    let out = render(unclosed.as_bytes(), "generated/deep-unclosed.pddl");
    assert!(out.contains("unclosed"), "{out}");
}

#[test]
fn ten_thousand_nested_expressions_are_too_deep() {
    let n = 10_000;
    let text = format!(
        "(define (domain d) (:functions (x)) (:action a :parameters () :precondition (> {}(x){} 0) :effect (and)))",
        "(- ".repeat(n),
        ")".repeat(n)
    );
    let out = render(text.as_bytes(), "generated/deep-expr.pddl");
    assert!(out.contains("nesting too deep"), "{out}");
}

#[test]
fn fifty_megabyte_file_is_too_large() {
    let dir = std::env::temp_dir().join(format!("hydra-pddl-big-{}", std::process::id()));
    let _ = std::fs::create_dir_all(&dir);
    let path = dir.join("big.pddl");
    let mut text = String::with_capacity(50 * 1024 * 1024 + 64);
    text.push_str("(define (domain big)\n");
    while text.len() < 50 * 1024 * 1024 {
        text.push_str("; padding padding padding padding padding padding padding padding\n");
    }
    text.push_str(")\n");
    let written = std::fs::write(&path, &text).is_ok();
    assert!(written, "could not write {}", path.display());
    let err = load_file(&path).err();
    let _ = std::fs::remove_dir_all(&dir);
    let msg = err.map(|e| e.message).unwrap_or_default();
    assert!(msg.contains("file too large"), "{msg}");
    // The in-memory path refuses it too.
    let err = parse_file(text.as_bytes(), "big.pddl").err();
    assert!(err.is_some_and(|e| e.message.contains("file too large")));
}
