//! `stride assets [-o DIR]`: writes the project's default character (`DIR/character.glb`,
//! by default `public/models/character.glb` under the current directory), generated
//! deterministically by the core's gait synthesiser.

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::PathBuf;

use stride_core::motion::synth::clip_library::{character_glb, default_clips};
use stride_core::motion::synth::clip_metrics::ClipMetrics;
use stride_core::motion::synth::humanoid::humanoid_skeleton;

use super::args::{Args, CliError, CliResult};

const DEFAULT_DIR: &str = "public/models";
const FILE_NAME: &str = "character.glb";
const USAGE: &str = "usage: stride assets [-o DIR]   (default DIR: public/models)";

pub fn run(args: &[String]) -> CliResult {
    if args.iter().any(|a| a == "--help" || a == "-h") {
        crate::out!("{USAGE}");
        return Ok(());
    }
    let args = Args::parse(args, &["-o", "--out"], &[])?;
    if !args.positional.is_empty() {
        return Err(CliError::Usage(format!(
            "unexpected argument '{}'\n{USAGE}",
            args.positional[0]
        )));
    }
    let dir = PathBuf::from(args.value("-o").or(args.value("--out")).unwrap_or(DEFAULT_DIR));
    let clips = default_clips();
    let bytes = character_glb(&clips)?;
    std::fs::create_dir_all(&dir)
        .map_err(|e| CliError::Failed(format!("cannot create {}: {e}", dir.display())))?;
    let path = dir.join(FILE_NAME);
    std::fs::write(&path, &bytes)
        .map_err(|e| CliError::Failed(format!("cannot write {}: {e}", path.display())))?;
    let skeleton = humanoid_skeleton();
    let names: Vec<&str> = skeleton.joints.iter().map(|j| j.name.as_str()).collect();
    let mut report = String::new();
    let _ = writeln!(report, "wrote {} ({} bytes)", path.display(), bytes.len());
    let _ = writeln!(report, "joints ({}): {}", names.len(), names.join(", "));
    let _ = writeln!(report, "clips ({}):", clips.len());
    let _ = writeln!(
        report,
        "  {:<26} {:>6} {:>6} {:>13} {:>14} {:>9}",
        "name", "s", "loop", "speed m/s", "turn deg/s", "skate mm"
    );
    for (clip, info) in &clips {
        // Measured from the written poses: root path speed, heading rate, worst foot drift.
        let m = ClipMetrics::measure(&skeleton, clip);
        let _ = writeln!(
            report,
            "  {:<26} {:>6.2} {:>6} {:>6.2} ({:>4.1}) {:>7.1} ({:>4.0}) {:>9.2}",
            clip.name,
            clip.duration(),
            if info.looping { "yes" } else { "no" },
            m.speed,
            info.speed,
            m.turn_rate,
            info.turn_rate,
            m.max_skate * 1000.0
        );
    }
    // One write, and a closed pipe (`stride assets | head`) is not an error worth a panic.
    let mut out = std::io::stdout().lock();
    match out.write_all(report.as_bytes()).and_then(|()| out.flush()) {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => {
            Err(CliError::Failed(format!("cannot write the report: {e}")))
        }
        _ => Ok(()),
    }
}
