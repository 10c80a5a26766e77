//! The documentation's commands and snippets work as written.
//!
//! Every `swarmbench …` command line in a fenced code block of README.md or docs/*.md is parsed
//! with the CLI's own parser (`harness::cli::Cli`), so a renamed option or subcommand fails
//! here. The Python snippets of docs/python.md and README.md run on results the built binary
//! writes into a temporary folder, following docs/python.md's own `run` lines.

use clap::Parser;
use harness::cli::Cli;
use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// README.md and every docs/*.md, sorted.
fn doc_files() -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(root().join("docs"))
        .expect("docs/ exists")
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "md"))
        .collect();
    files.sort();
    files.insert(0, root().join("README.md"));
    files
}

/// A fenced code block: its info string (`sh`, `python`, …), the line number of its first
/// content line (1-based) and its lines.
struct Block {
    info: String,
    first_line: usize,
    lines: Vec<String>,
}

fn fenced_blocks(text: &str) -> Vec<Block> {
    let mut blocks = Vec::new();
    let mut open: Option<(String, String, Block)> = None; // (indent, fence, block)
    for (i, line) in text.lines().enumerate() {
        let trimmed = line.trim_start();
        let indent = &line[..line.len() - trimmed.len()];
        match &mut open {
            None => {
                let fence: String = trimmed.chars().take_while(|&c| c == '`' || c == '~').collect();
                if fence.len() >= 3 && fence.chars().all(|c| c == fence.chars().next().unwrap()) {
                    let info = trimmed[fence.len()..].trim().to_string();
                    open = Some((indent.to_string(), fence, Block { info, first_line: i + 2, lines: Vec::new() }));
                }
            }
            Some((ind, fence, block)) => {
                if trimmed.starts_with(fence.as_str()) && trimmed.trim_end().chars().all(|c| c == fence.chars().next().unwrap()) {
                    blocks.push(open.take().unwrap().2);
                } else {
                    block.lines.push(line.strip_prefix(ind.as_str()).unwrap_or(line).to_string());
                }
            }
        }
    }
    assert!(open.is_none(), "an unclosed code fence");
    blocks
}

/// Cuts a shell comment: `#` at the start of a word, outside quotes.
fn strip_comment(line: &str) -> &str {
    let (mut single, mut double, mut prev_space) = (false, false, true);
    for (i, c) in line.char_indices() {
        match c {
            '\'' if !double => single = !single,
            '"' if !single => double = !double,
            '#' if !single && !double && prev_space => return &line[..i],
            _ => {}
        }
        prev_space = c.is_whitespace();
    }
    line
}

/// Splits a command line into words as a shell would for these simple lines: whitespace
/// separates, quotes group and are removed.
fn words(line: &str) -> Vec<String> {
    let (mut out, mut cur, mut quote, mut any) = (Vec::new(), String::new(), None, false);
    for c in line.chars() {
        match (quote, c) {
            (None, '\'' | '"') => {
                quote = Some(c);
                any = true;
            }
            (Some(q), _) if c == q => quote = None,
            (None, c) if c.is_whitespace() => {
                if any {
                    out.push(std::mem::take(&mut cur));
                    any = false;
                }
            }
            _ => {
                cur.push(c);
                any = true;
            }
        }
    }
    if any {
        out.push(cur);
    }
    out
}

/// The `swarmbench` command lines of a block, as argument lists without the program name:
/// continuation lines joined, comments cut, `[optional]` brackets and `…` dropped (their
/// contents kept), `a|b` alternatives reduced to the first.
fn command_lines(block: &Block) -> Vec<(usize, String, Vec<String>)> {
    let mut out = Vec::new();
    let mut lines = block.lines.iter().enumerate();
    while let Some((k, first)) = lines.next() {
        let mut line = strip_comment(first).trim_end().to_string();
        while line.ends_with('\\') {
            line.pop();
            match lines.next() {
                Some((_, next)) => line += &format!(" {}", strip_comment(next).trim()),
                None => break,
            }
        }
        let line = line.trim().trim_start_matches("$ ").to_string();
        let mut w = words(&line.replace(['[', ']'], " ").replace('…', " "));
        let program = w.first().map(String::as_str).unwrap_or("");
        if !["swarmbench", "target/release/swarmbench", "./target/release/swarmbench"].contains(&program) {
            continue;
        }
        w.remove(0);
        let args = w
            .into_iter()
            .filter(|a| a != "...")
            .map(|a| if a.starts_with('-') { a } else { a.split('|').next().unwrap().to_string() })
            .collect();
        out.push((block.first_line + k, line, args));
    }
    out
}

/// Parses one argument list with the CLI's parser; help and version requests count as parsed.
fn parse(args: &[String]) -> Result<(), String> {
    match Cli::try_parse_from(std::iter::once("swarmbench".to_string()).chain(args.iter().cloned())) {
        Ok(_) => Ok(()),
        Err(e) if matches!(e.kind(), clap::error::ErrorKind::DisplayHelp | clap::error::ErrorKind::DisplayVersion) => Ok(()),
        Err(e) => Err(e.to_string().lines().next().unwrap_or_default().to_string()),
    }
}

#[test]
fn every_documented_command_line_parses() {
    let mut checked = 0;
    let mut failures = Vec::new();
    let mut files_with_commands = 0;
    for file in doc_files() {
        let text = std::fs::read_to_string(&file).unwrap_or_else(|e| panic!("{}: {e}", file.display()));
        let name = file.strip_prefix(root()).unwrap().display().to_string();
        let mut here = 0;
        for block in fenced_blocks(&text) {
            for (line_no, line, args) in command_lines(&block) {
                here += 1;
                if let Err(e) = parse(&args) {
                    failures.push(format!("{name}:{line_no}: `{line}`: {e}"));
                }
            }
        }
        checked += here;
        files_with_commands += usize::from(here > 0);
    }
    assert!(failures.is_empty(), "{} of {checked} documented command lines do not parse:\n{}", failures.len(), failures.join("\n"));
    // Not vacuous: the README's quick start and the command reference are among them.
    assert!(checked >= 20 && files_with_commands >= 3, "only {checked} command lines in {files_with_commands} files");
}

#[test]
fn the_extractor_finds_commands_and_the_parser_rejects_bad_ones() {
    let md = "text\n\n```sh\nmake build\ntarget/release/swarmbench run experiments/paper_3uav.toml [--out results]  # a comment\n\
              swarmbench gen --uavs 4 --formation grid|line \\\n    --seed 2\nswarmbench run x.toml --no-such-option\n\
              swarmbench frobnicate\nswarmbench gen --uavs 0\n```\n\n    swarmbench not-in-a-fence\n";
    let blocks = fenced_blocks(md);
    assert_eq!(blocks.len(), 1);
    let cmds = command_lines(&blocks[0]);
    let args: Vec<Vec<&str>> = cmds.iter().map(|(_, _, a)| a.iter().map(String::as_str).collect()).collect();
    assert_eq!(args[0], ["run", "experiments/paper_3uav.toml", "--out", "results"]);
    assert_eq!(args[1], ["gen", "--uavs", "4", "--formation", "grid", "--seed", "2"]);
    assert_eq!(cmds[0].0, 5, "line numbers are the file's");
    assert_eq!(args.len(), 5);
    assert!(parse(&cmds[0].2).is_ok() && parse(&cmds[1].2).is_ok());
    for (_, line, a) in &cmds[2..] {
        assert!(parse(a).is_err(), "`{line}` parsed");
    }
}

/// The error of a probe, or None if `python3` can import what the snippets need.
fn python_missing() -> Option<String> {
    match Command::new("python3").args(["-c", "import polars, pandas, pyarrow"]).output() {
        Err(e) => Some(format!("no python3 on PATH ({e})")),
        Ok(o) if !o.status.success() => Some(format!(
            "python3 cannot import polars, pandas and pyarrow ({}); `pip install polars pandas pyarrow` to run it",
            String::from_utf8_lossy(&o.stderr).lines().last().unwrap_or("").trim()
        )),
        Ok(_) => None,
    }
}

/// The scratch folder the documented commands and snippets write to and read from.
const DOC_OUT: &str = "/tmp/sb";

fn blocks_of(file: &Path, info: &str) -> Vec<Block> {
    fenced_blocks(&std::fs::read_to_string(file).unwrap()).into_iter().filter(|b| b.info == info).collect()
}

#[test]
fn the_python_snippets_run_on_real_results() {
    if let Some(why) = python_missing() {
        println!("skipped: {why}");
        return;
    }
    let python_md = root().join("docs/python.md");
    let out = tempfile::tempdir().unwrap();
    let out_s = out.path().to_str().unwrap();
    // The runs python.md tells the reader to make first, into the temporary folder.
    let runs: Vec<Vec<String>> = blocks_of(&python_md, "sh")
        .iter()
        .flat_map(command_lines)
        .map(|(_, _, a)| a)
        .filter(|a| a.first().is_some_and(|c| c == "run"))
        .collect();
    assert!(!runs.is_empty(), "docs/python.md names no `swarmbench run` to make its data");
    for args in runs {
        let args: Vec<String> = args.iter().map(|a| a.replace(DOC_OUT, out_s)).collect();
        assert!(args.iter().any(|a| a == out_s), "a python.md run does not write to {DOC_OUT}: {args:?}");
        let st = Command::new(env!("CARGO_BIN_EXE_swarmbench")).args(&args).current_dir(root()).output().unwrap();
        assert!(st.status.success(), "swarmbench {args:?}: {}", String::from_utf8_lossy(&st.stderr));
    }
    let mut snippets = 0;
    for file in [python_md, root().join("README.md")] {
        for block in blocks_of(&file, "python") {
            let code = block.lines.join("\n").replace(DOC_OUT, out_s);
            let st = Command::new("python3").args(["-c", &code]).current_dir(out.path()).output().unwrap();
            assert!(
                st.status.success(),
                "{}:{}: the python snippet failed:\n{}",
                file.display(),
                block.first_line,
                String::from_utf8_lossy(&st.stderr)
            );
            println!("{}:{}:\n{}", file.display(), block.first_line, String::from_utf8_lossy(&st.stdout));
            snippets += 1;
        }
    }
    assert!(snippets >= 2, "{snippets} python snippets found");
}
