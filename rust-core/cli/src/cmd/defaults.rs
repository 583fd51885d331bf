//! The default character, motion database and policy, built into the binary so that `stride sim`
//! works from any directory; `--db`, `--source` and `--policy` replace them.

use std::sync::Arc;

use stride_core::motion::database::MotionDb;
use stride_core::policy::lookup::PolicyLookup;
use stride_core::sim::character::Character;

use super::args::{Args, CliError, CliResult};
use super::sources::Sources;

pub const CHARACTER_GLB: &[u8] = include_bytes!("../../../../public/models/character.glb");
const DEFAULT_DB_JSON: &str = include_str!("../../../../public/motion/default-db.json");
const DEFAULT_POLICY_JSON: &str = include_str!("../../../../public/policies/default-policy.json");

/// The flags every command that simulates understands.
pub const CHARACTER_FLAGS: [&str; 3] = ["--db", "--source", "--policy"];

/// Loads the character from `--db DB.json --source FILE --policy POLICY.json`, each defaulting
/// to the built-in one; `--source` may be given several times, or name a folder, for a database
/// built from a set of files.
pub fn load_character(args: &Args) -> CliResult<Arc<Character>> {
    let db_json = match args.value("--db") {
        Some(path) => super::args::read_text(path)?,
        None => DEFAULT_DB_JSON.to_string(),
    };
    let sources = args.values("--source");
    let db = match (args.value("--db"), sources.is_empty()) {
        (Some(_), true) => return Err(CliError::Usage(
            "--db needs --source (the glTF/BVH file or files the database was built from, or their folder)"
                .into(),
        )),
        (None, true) => MotionDb::load(&db_json, CHARACTER_GLB),
        (_, false) => {
            let read = Sources::read(&sources)?;
            MotionDb::load_set(&db_json, &read.as_files())
        }
    }
    .map_err(|e| CliError::Failed(format!("motion database: {e}")))?;
    let policy_json = match args.value("--policy") {
        Some(path) => super::args::read_text(path)?,
        None if args.value("--db").is_some() => {
            return Err(CliError::Usage(
                "--db needs --policy (a policy trained on that database)".into(),
            ))
        }
        None => DEFAULT_POLICY_JSON.to_string(),
    };
    let policy =
        PolicyLookup::from_json(&policy_json, &db).map_err(|e| CliError::Failed(format!("policy: {e}")))?;
    Ok(Arc::new(Character::new(db, policy)?))
}
