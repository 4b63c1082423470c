//! Embeds the shipped robots (`robots/<name>/<name>.urdf` with their mesh
//! files) and cells (`robots/cells/*.toml`) into the library, so that they
//! resolve from any directory once coplan is installed.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

fn files_under(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    let mut entries: Vec<_> = entries.filter_map(Result::ok).map(|e| e.path()).collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            files_under(&p, out);
        } else {
            out.push(p);
        }
    }
}

fn main() {
    let manifest =
        PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").expect("cargo sets CARGO_MANIFEST_DIR"));
    let robots = manifest.join("../../robots");
    println!("cargo:rerun-if-changed={}", robots.display());
    let mut files = Vec::new();
    files_under(&robots, &mut files);
    let mut src = String::from(
        "/// (path relative to `robots/`, contents) of every embedded file.\npub(crate) static EMBEDDED: &[(&str, &str)] = &[\n",
    );
    for f in files {
        let ext = f.extension().and_then(|e| e.to_str()).unwrap_or("");
        if !matches!(ext, "toml" | "urdf" | "obj") {
            continue;
        }
        println!("cargo:rerun-if-changed={}", f.display());
        let rel = f
            .strip_prefix(&robots)
            .expect("under robots/")
            .to_string_lossy()
            .replace('\\', "/");
        let abs = f.canonicalize().unwrap_or(f.clone());
        writeln!(
            src,
            "    ({rel:?}, include_str!({:?})),",
            abs.to_string_lossy()
        )
        .expect("write to string");
    }
    src.push_str("];\n");
    let out =
        PathBuf::from(std::env::var("OUT_DIR").expect("cargo sets OUT_DIR")).join("embedded.rs");
    std::fs::write(out, src).expect("write embedded.rs");
}
