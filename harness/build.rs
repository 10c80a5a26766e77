//! Embeds the versions of the main dependencies (from the workspace's Cargo.lock) for
//! manifest.json.
use std::fmt::Write;

const WANTED: &[&str] = &[
    "nalgebra",
    "polars",
    "plotters",
    "clarabel",
    "pathfinding",
    "rayon",
    "clap",
    "serde",
    "toml",
    "indicatif",
    "ipopt",
    "optimization_engine",
];

fn main() {
    let lock = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../Cargo.lock");
    println!("cargo:rerun-if-changed={}", lock.display());
    let text = std::fs::read_to_string(&lock).unwrap_or_default();
    let mut out = String::from("/// (crate, version) of the main dependencies.\npub const CRATE_VERSIONS: &[(&str, &str)] = &[\n");
    let mut name = None;
    for line in text.lines() {
        if let Some(n) = line.strip_prefix("name = ") {
            name = Some(n.trim_matches('"').to_string());
        } else if let (Some(v), Some(n)) = (line.strip_prefix("version = "), name.take())
            && WANTED.contains(&n.as_str())
        {
            writeln!(out, "    ({n:?}, {:?}),", v.trim_matches('"')).unwrap();
        }
    }
    out.push_str("];\n");
    let dest = std::path::Path::new(&std::env::var("OUT_DIR").unwrap()).join("crate_versions.rs");
    std::fs::write(dest, out).unwrap();
}
