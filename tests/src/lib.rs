//! Cross-crate checks live in `tests/tests/`; this library holds what they share.

use std::path::{Path, PathBuf};

/// The workspace root.
pub fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("tests/ is in the workspace")
        .to_owned()
}

/// Reads a file of the workspace by its path relative to the root.
pub fn read(rel: &str) -> Vec<u8> {
    let p = workspace_root().join(rel);
    std::fs::read(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_root_holds_the_workspace_manifest() {
        let text = String::from_utf8(super::read("Cargo.toml")).unwrap();
        assert!(text.contains("[workspace]"));
    }
}
