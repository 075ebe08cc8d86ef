//! Embeds the repository's atlas (`atlas/<measure>/nNNN.txt` and `atlas/pools/<measure>/nNNN.json`)
//! in this crate, so that `jaggies best`, `render --pattern atlas` and the Python package's
//! `jaggies.best` answer without the source tree. Rebuilt whenever a file of the atlas changes.

use std::path::{Path, PathBuf};

/// Every `.txt` and `.json` file under `dir`, as (path relative to `root`, absolute path).
fn walk(root: &Path, dir: &Path, files: &mut Vec<(String, PathBuf)>) {
    let Ok(entries) = std::fs::read_dir(dir) else { return };
    for entry in entries.flatten() {
        let path = entry.path();
        if path.is_dir() {
            walk(root, &path, files);
        } else if path.extension().is_some_and(|e| e == "txt" || e == "json") {
            let name = path.strip_prefix(root).unwrap().to_string_lossy().replace('\\', "/");
            files.push((name, path.canonicalize().unwrap()));
        }
    }
}

fn main() {
    let manifest = std::env::var("CARGO_MANIFEST_DIR").unwrap();
    let root = Path::new(&manifest).join("../../atlas");
    println!("cargo:rerun-if-changed={}", root.display());
    // Built outside the repository (a copied crate, a source package), there is no atlas to
    // embed: say so here, rather than build a package whose every lookup fails.
    assert!(
        root.join("halfplane").is_dir(),
        "jaggies-atlas-data embeds the repository's atlas/, and {} has no halfplane/ folder: build from a clone",
        root.display()
    );
    let mut files = Vec::new();
    walk(&root, &root, &mut files);
    files.sort();
    let mut code = String::from(
        "/// The atlas's files: (name inside the atlas, text).\npub static EMBEDDED: &[(&str, &str)] = &[\n",
    );
    for (name, path) in &files {
        code.push_str(&format!("    ({name:?}, include_str!({:?})),\n", path.display().to_string()));
    }
    code.push_str("];\n");
    let out = Path::new(&std::env::var("OUT_DIR").unwrap()).join("atlas_files.rs");
    std::fs::write(out, code).unwrap();
}
