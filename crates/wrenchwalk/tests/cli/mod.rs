//! Running the `wrenchwalk` program as a user would, for the command-line tests.

#![allow(dead_code)]

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};

/// Runs `wrenchwalk ARGS` (with `stdin` piped in, if given): exit code, stdout, stderr.
pub(crate) fn wrenchwalk(args: &[&str], stdin: Option<&str>) -> (i32, String, String) {
    let mut child = spawn(args, Stdio::piped(), Stdio::piped());
    let input = child.stdin.take().unwrap();
    if let Some(text) = stdin {
        let mut input = input;
        input.write_all(text.as_bytes()).unwrap();
    }
    let out = child.wait_with_output().unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8(out.stdout).unwrap(),
        String::from_utf8(out.stderr).unwrap(),
    )
}

/// Starts `wrenchwalk ARGS` with the given stdin and stdout, stderr piped.
pub(crate) fn spawn(args: &[&str], stdin: Stdio, stdout: impl Into<Stdio>) -> Child {
    Command::new(env!("CARGO_BIN_EXE_wrenchwalk"))
        .args(args)
        .stdin(stdin)
        .stdout(stdout)
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}

/// An empty scratch directory path for this test process (not created).
pub(crate) fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("wrenchwalk-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// Runs `wrenchwalk ARGS` with nothing on stdin.
pub(crate) fn run(args: &[&str]) -> (i32, String, String) {
    wrenchwalk(args, None)
}

/// Runs `wrenchwalk ARGS --out OUT` (the commands that write a folder) with nothing on stdin.
pub(crate) fn run_out(args: &[&str], out: &Path) -> (i32, String, String) {
    let out = out.to_str().unwrap();
    run(&[args, &["--out", out]].concat())
}

/// The built-in flat scenario with its footstep plan replaced by what `plan` makes of the flat
/// plan's text, written into `dir` (created) as `scenario.toml` and `plan.toml`, the terrain
/// and robot referenced in the fixtures by absolute paths; the scenario's path.
pub(crate) fn flat_with_plan(dir: &Path, plan: impl FnOnce(&str) -> String) -> PathBuf {
    std::fs::create_dir_all(dir).unwrap();
    let fixtures = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../fixtures")
        .canonicalize()
        .unwrap();
    let scenario = std::fs::read_to_string(fixtures.join("scenarios/flat.toml"))
        .unwrap()
        .replace("../terrains/", &format!("{}/terrains/", fixtures.display()))
        .replace("../robots/", &format!("{}/robots/", fixtures.display()))
        .replace("../footsteps/flat.toml", "plan.toml");
    let flat = std::fs::read_to_string(fixtures.join("footsteps/flat.toml")).unwrap();
    std::fs::write(dir.join("plan.toml"), plan(&flat)).unwrap();
    let path = dir.join("scenario.toml");
    std::fs::write(&path, scenario).unwrap();
    path
}
