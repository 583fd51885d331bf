//! The clip files a command is given: one or several `.glb`, `.gltf` or `.bvh` files of one
//! skeleton, or folders of them (every such file directly in the folder, in name order).

use std::path::{Path, PathBuf};

use stride_core::io::import::SourceFile;

use super::args::{CliError, CliResult};

/// What a source file's name may end with (any case).
const EXTENSIONS: [&str; 3] = [".glb", ".gltf", ".bvh"];

/// Files read into memory, each with the path it was given as and its folder.
#[derive(Debug)]
pub struct Sources {
    files: Vec<(String, Vec<u8>, PathBuf)>,
}

impl Sources {
    /// Reads every file of `paths`, a folder standing for its clip files in name order.
    pub fn read(paths: &[&str]) -> CliResult<Sources> {
        let mut files = Vec::new();
        for path in expand(paths)? {
            let bytes =
                std::fs::read(&path).map_err(|e| CliError::Failed(format!("cannot read {path}: {e}")))?;
            let dir = Path::new(&path)
                .parent()
                .map(Path::to_path_buf)
                .unwrap_or_default();
            files.push((path, bytes, dir));
        }
        Ok(Sources { files })
    }

    /// The files as the core takes them.
    pub fn as_files(&self) -> Vec<SourceFile<'_>> {
        self.files
            .iter()
            .map(|(name, bytes, dir)| SourceFile {
                name,
                bytes,
                base_dir: Some(dir.as_path()),
            })
            .collect()
    }
}

/// `paths` with each folder replaced by its clip files (not its subfolders'), sorted by name so
/// that a set builds the same database on every machine.
pub fn expand(paths: &[&str]) -> CliResult<Vec<String>> {
    let mut out = Vec::new();
    for &path in paths {
        let p = Path::new(path);
        if !p.is_dir() {
            out.push(path.to_string());
            continue;
        }
        let entries = std::fs::read_dir(p)
            .map_err(|e| CliError::Failed(format!("cannot read the folder {path}: {e}")))?;
        let mut found: Vec<String> = Vec::new();
        for entry in entries {
            let entry = entry.map_err(|e| CliError::Failed(format!("cannot read the folder {path}: {e}")))?;
            let name = entry.file_name().to_string_lossy().into_owned();
            let lower = name.to_ascii_lowercase();
            if entry.path().is_file() && EXTENSIONS.iter().any(|x| lower.ends_with(x)) {
                found.push(entry.path().to_string_lossy().into_owned());
            }
        }
        if found.is_empty() {
            return Err(CliError::Failed(format!(
                "{path}: the folder holds no .glb, .gltf or .bvh file"
            )));
        }
        found.sort();
        out.extend(found);
    }
    Ok(out)
}
