//! Drift checks of README.md and ARCHITECTURE.md (issue 22 item 7): every source path and module they
//! name exists, every `hevco <command>` is a subcommand of the binary, and every `[section] key` is a
//! key the configuration parser accepts.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use assert_cmd::Command;

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn docs() -> Vec<(&'static str, String)> {
    ["README.md", "ARCHITECTURE.md"]
        .into_iter()
        .map(|name| (name, std::fs::read_to_string(repo().join(name)).unwrap()))
        .collect()
}

/// The text between backticks, each with the document it stands in.
fn code_spans(docs: &[(&'static str, String)]) -> Vec<(&'static str, String)> {
    let mut spans = Vec::new();
    for (name, text) in docs {
        let mut parts = text.split('`');
        parts.next();
        while let (Some(code), Some(_)) = (parts.next(), parts.next()) {
            spans.push((*name, code.to_string()));
        }
    }
    spans
}

/// Every file below `dir` (no `target`, no hidden folders).
fn files_below(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        let name = path.file_name().unwrap().to_string_lossy().to_string();
        if path.is_dir() {
            if !name.starts_with('.') && name != "target" {
                files_below(&path, out);
            }
        } else {
            out.push(path);
        }
    }
}

/// True when `path` (as a doc writes it) names a file or folder of the repository: from its root, or
/// the tail of a path inside it (`cycle/checks.rs`, `src/study/trace.rs`, a module's bare file name).
fn exists(path: &str, files: &[String]) -> bool {
    let path = path.trim_end_matches('/');
    repo().join(path).exists()
        || files
            .iter()
            .any(|f| f.ends_with(&format!("/{path}")) || f.contains(&format!("/{path}/")))
}

#[test]
fn every_source_path_and_module_named_in_the_docs_exists() {
    let mut all = Vec::new();
    files_below(&repo().join("crates"), &mut all);
    files_below(&repo().join("configs"), &mut all);
    let files: Vec<String> = all
        .iter()
        .map(|p| p.to_string_lossy().replace('\\', "/"))
        .collect();
    let mut missing = BTreeSet::new();
    let mut checked = 0;
    for (doc, span) in code_spans(&docs()) {
        for word in span.split_whitespace() {
            let word = word.trim_matches(|c: char| ",;:()".contains(c));
            let word = word.split(':').next().unwrap_or(word);
            let is_source = word.ends_with(".rs")
                || ["crates/", "configs/", "examples/", ".ci/"]
                    .iter()
                    .any(|p| word.starts_with(p));
            if !is_source || word.contains('*') || word.contains('<') {
                continue;
            }
            checked += 1;
            if !exists(word, &files) {
                missing.insert(format!("{doc}: `{word}`"));
            }
        }
    }
    assert!(checked > 50, "only {checked} paths found: is the parser broken?");
    assert!(
        missing.is_empty(),
        "paths named in the docs that do not exist:\n{missing:#?}"
    );
}

#[test]
fn every_hevco_command_named_in_the_docs_is_a_subcommand() {
    let help = Command::cargo_bin("hevco")
        .unwrap()
        .arg("--help")
        .output()
        .unwrap();
    let help = String::from_utf8(help.stdout).unwrap();
    let commands: BTreeSet<&str> = help
        .lines()
        .skip_while(|l| !l.starts_with("Commands:"))
        .skip(1)
        .take_while(|l| l.starts_with("  "))
        .filter_map(|l| l.split_whitespace().next())
        .collect();
    assert!(
        commands.contains("optimize") && commands.contains("cycles"),
        "{help}"
    );
    let mut unknown = BTreeSet::new();
    let mut checked = 0;
    for (doc, text) in docs() {
        for marker in ["hevco ", "cargo run --release -- "] {
            for (i, _) in text.match_indices(marker) {
                // Code only: right after a backtick, or first on a line of a fenced code block.
                let line_start = text[..i].rfind('\n').map_or(0, |n| n + 1);
                let fenced = text[..line_start]
                    .lines()
                    .filter(|l| l.starts_with("```"))
                    .count()
                    % 2
                    == 1;
                let code = text[..i].ends_with('`') || (fenced && text[line_start..i].trim().is_empty());
                if !code {
                    continue;
                }
                let word: String = text[i + marker.len()..]
                    .chars()
                    .take_while(|c| c.is_ascii_lowercase())
                    .collect();
                let next = text[i + marker.len() + word.len()..].chars().next();
                // A command is followed by a space, a backtick or the end of a line.
                if word.is_empty() || !matches!(next, Some(' ' | '`' | '\n' | ')' | ',' | ';' | ':' | '.')) {
                    continue;
                }
                checked += 1;
                if !commands.contains(word.as_str()) {
                    unknown.insert(format!("{doc}: `{marker}{word}`"));
                }
            }
        }
    }
    assert!(checked > 20, "only {checked} commands found");
    assert!(
        unknown.is_empty(),
        "commands named in the docs that `hevco --help` does not list:\n{unknown:#?}"
    );
}

#[test]
fn every_config_key_named_in_the_docs_is_accepted_by_the_parser() {
    let mut unknown = BTreeSet::new();
    let mut checked = 0;
    for (doc, span) in code_spans(&docs()) {
        let Some(rest) = span.strip_prefix('[') else {
            continue;
        };
        let Some((section, after)) = rest.split_once(']') else {
            continue;
        };
        if section.starts_with('[')
            || !section
                .chars()
                .all(|c| c.is_ascii_lowercase() || c == '_' || c == '.')
        {
            continue;
        }
        let after = after.trim_start();
        let key: String = after
            .chars()
            .take_while(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || *c == '_')
            .collect();
        if key.is_empty() {
            continue;
        }
        // The value the doc gives (`key = "motor"`), else probes of each type: a key the parser knows
        // fails on a wrong type with a type error, never with "unknown".
        let given = after[key.len()..]
            .trim_start()
            .strip_prefix('=')
            .map(|v| v.trim().to_string());
        let probes: Vec<String> = given
            .into_iter()
            .chain(["0".into(), "\"x\"".into(), "true".into(), "[0.0, 1.0]".into()])
            .collect();
        checked += 1;
        let accepted = probes.iter().any(|value| {
            match hevco::config::Config::from_toml_str(&format!("[{section}]\n{key} = {value}\n"), "doc.toml")
            {
                Ok(_) => true,
                Err(e) => {
                    let e = e.to_string();
                    !e.contains("unknown") && !e.contains("did you mean")
                }
            }
        });
        if !accepted {
            unknown.insert(format!("{doc}: `[{section}] {key}`"));
        }
    }
    assert!(checked > 20, "only {checked} keys found");
    assert!(
        unknown.is_empty(),
        "config keys named in the docs that the parser refuses:\n{unknown:#?}"
    );
}
