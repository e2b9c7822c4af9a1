//! The Python walkthrough of `docs/python.md`: `examples/python/walkthrough.py` run cell by
//! cell, its code, printed output and matplotlib figures written into the page.
//!
//! The script is a plain `.py` file in the percent format (`# %%` starts a code cell,
//! `# %% [markdown]` a prose cell of `# ` comment lines), so users run it as it stands and
//! notebook editors open it as a notebook. Python is not a Rust dependency: the interpreter is
//! `WRENCHWALK_PYTHON`, one with the `wrenchwalk` package and matplotlib installed (CI's virtual
//! environment). Without it this section is left as committed, and `docs` says so.

use std::fmt::Write as _;
use std::path::Path;
use std::process::Command;

use crate::generated::GeneratedFile;

/// This generator, as the generated files name it.
const SOURCE: &str = "xtask/src/walkthrough.rs";

/// The script, relative to the workspace root.
pub(crate) const SCRIPT: &str = "examples/python/walkthrough.py";

/// The environment variable naming the Python interpreter.
pub(crate) const PYTHON: &str = "WRENCHWALK_PYTHON";

/// Runs the code cells given as a JSON list of strings (`argv[1]`) in one namespace, each with
/// its standard output captured, and writes the outputs as a JSON list (`argv[2]`).
const DRIVER: &str = r#"
import contextlib, io, json, sys
cells = json.load(open(sys.argv[1], encoding="utf-8"))
namespace = {"__name__": "__main__"}
outputs = []
for number, code in enumerate(cells):
    captured = io.StringIO()
    with contextlib.redirect_stdout(captured):
        exec(compile(code, f"walkthrough.py, code cell {number + 1}", "exec"), namespace)
    outputs.append(captured.getvalue())
json.dump(outputs, open(sys.argv[2], "w", encoding="utf-8"))
"#;

/// One cell of the script.
#[derive(Debug, Clone, PartialEq)]
enum Cell {
    /// Prose, with the comment markers removed.
    Markdown(String),
    /// Python code, trimmed of blank lines at either end.
    Code(String),
}

/// The cells of a percent-format script; whatever precedes the first `# %%` (the module's
/// docstring) belongs to no cell.
fn cells(script: &str) -> Result<Vec<Cell>, String> {
    let mut cells = Vec::new();
    let mut current: Option<(bool, Vec<&str>)> = None;
    let mut finish = |cell: Option<(bool, Vec<&str>)>| -> Result<(), String> {
        let Some((markdown, lines)) = cell else {
            return Ok(());
        };
        if markdown {
            let prose = lines
                .iter()
                .map(|l| match l.strip_prefix('#') {
                    Some(rest) => Ok(rest.strip_prefix(' ').unwrap_or(rest)),
                    None if l.trim().is_empty() => Ok(""),
                    None => Err(format!(
                        "{SCRIPT}: a markdown cell holds a line that is not a comment: {l:?}"
                    )),
                })
                .collect::<Result<Vec<_>, _>>()?;
            cells.push(Cell::Markdown(prose.join("\n").trim().to_string()));
        } else {
            cells.push(Cell::Code(lines.join("\n").trim_matches('\n').to_string()));
        }
        Ok(())
    };
    for line in script.lines() {
        if let Some(marker) = line.strip_prefix("# %%") {
            finish(current.take())?;
            current = Some((marker.trim() == "[markdown]", Vec::new()));
        } else if let Some((_, lines)) = current.as_mut() {
            lines.push(line);
        }
    }
    finish(current.take())?;
    if cells.is_empty() {
        return Err(format!("{SCRIPT}: no `# %%` cells"));
    }
    Ok(cells)
}

/// The page's section: prose as it is, each code cell in a `python` block followed by what it
/// printed in a `text` block.
fn section(cells: &[Cell], outputs: &[String]) -> String {
    let mut body = String::new();
    let mut output = outputs.iter();
    for cell in cells {
        match cell {
            Cell::Markdown(prose) => {
                let _ = writeln!(body, "{prose}\n");
            }
            Cell::Code(code) => {
                let _ = writeln!(body, "```python\n{code}\n```\n");
                let printed = output.next().map(|s| s.trim_end()).unwrap_or("");
                if !printed.is_empty() {
                    let _ = writeln!(body, "```text\n{printed}\n```\n");
                }
            }
        }
    }
    body.trim_end().to_string()
}

/// A matplotlib SVG marked as generated: the notice goes ahead of the root element, after the
/// XML declaration and doctype that must come first.
fn marked_svg(path: &str, svg: &str) -> Result<GeneratedFile, String> {
    let root = svg
        .find("<svg")
        .ok_or_else(|| format!("{path}: no <svg> element"))?;
    let notice = GeneratedFile::svg(path, "", "docs", SOURCE);
    let notice = String::from_utf8(notice.contents).map_err(|e| e.to_string())?;
    Ok(GeneratedFile::text(
        path,
        format!("{}{notice}{}", &svg[..root], &svg[root..]),
    ))
}

/// The walkthrough's section of `docs/python.md` and its figures, or `None` when
/// `WRENCHWALK_PYTHON` is not set.
pub(crate) fn docs(root: &Path) -> Result<Option<Vec<GeneratedFile>>, String> {
    let Some(python) = std::env::var_os(PYTHON) else {
        return Ok(None);
    };
    let script =
        std::fs::read_to_string(root.join(SCRIPT)).map_err(|e| format!("{SCRIPT}: {e}"))?;
    let cells = cells(&script)?;
    let code: Vec<&String> = cells
        .iter()
        .filter_map(|c| match c {
            Cell::Code(code) => Some(code),
            Cell::Markdown(_) => None,
        })
        .collect();
    let scratch = std::env::temp_dir().join(format!("xtask-walkthrough-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&scratch);
    let figures = scratch.join("figures");
    std::fs::create_dir_all(&figures).map_err(|e| format!("{}: {e}", figures.display()))?;
    let result = run(root, &python, &scratch, &figures, &code).and_then(|outputs| {
        let body = section(&cells, &outputs);
        let mut files = vec![crate::generated::splice(
            root,
            "docs/python.md",
            "walkthrough",
            SOURCE,
            &body,
        )?];
        files.extend(figure_files(&figures, &body)?);
        Ok(files)
    });
    let _ = std::fs::remove_dir_all(&scratch);
    result.map(Some)
}

/// Runs the code cells with `python` from the workspace root; their printed outputs.
fn run(
    root: &Path,
    python: &std::ffi::OsStr,
    scratch: &Path,
    figures: &Path,
    code: &[&String],
) -> Result<Vec<String>, String> {
    let cells_json = scratch.join("cells.json");
    let outputs_json = scratch.join("outputs.json");
    let json = serde_json::to_string(code).map_err(|e| e.to_string())?;
    std::fs::write(&cells_json, json).map_err(|e| format!("{}: {e}", cells_json.display()))?;
    let status = Command::new(python)
        .current_dir(root)
        .env("WRENCHWALK_FIGURES", figures)
        .env("MPLBACKEND", "svg")
        .arg("-c")
        .arg(DRIVER)
        .arg(&cells_json)
        .arg(&outputs_json)
        .status()
        .map_err(|e| format!("{PYTHON}={}: {e}", python.to_string_lossy()))?;
    if !status.success() {
        return Err(format!(
            "{SCRIPT} failed under {PYTHON}={} ({status}; its traceback is above)",
            python.to_string_lossy()
        ));
    }
    let outputs = std::fs::read_to_string(&outputs_json)
        .map_err(|e| format!("{}: {e}", outputs_json.display()))?;
    let outputs: Vec<String> = serde_json::from_str(&outputs).map_err(|e| e.to_string())?;
    if outputs.len() != code.len() {
        return Err(format!(
            "{SCRIPT}: {} outputs for {} code cells",
            outputs.len(),
            code.len()
        ));
    }
    Ok(outputs)
}

/// The figures the script wrote, as `docs/figures/<name>`; each must be shown by the page, so
/// that none is committed unseen.
fn figure_files(figures: &Path, body: &str) -> Result<Vec<GeneratedFile>, String> {
    let mut names: Vec<String> = std::fs::read_dir(figures)
        .map_err(|e| format!("{}: {e}", figures.display()))?
        .filter_map(|entry| entry.ok())
        .map(|entry| entry.file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
        .iter()
        .map(|name| {
            let path = format!("docs/figures/{name}");
            if !name.ends_with(".svg") {
                return Err(format!("{SCRIPT} wrote {name}: figures must be SVG"));
            }
            if !body.contains(&format!("(figures/{name})")) {
                return Err(format!("{SCRIPT} wrote {name}, which the page never shows"));
            }
            let svg = std::fs::read_to_string(figures.join(name))
                .map_err(|e| format!("{}: {e}", figures.join(name).display()))?;
            marked_svg(&path, &svg)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percent_cells_split_into_prose_and_code_and_the_preamble_is_dropped() {
        let script = "\"\"\"doc\"\"\"\n\n# %% [markdown]\n# ## Title\n#\n# Some *prose*.\n\n\
                      # %%\nimport x\n\nprint(x)\n\n# %%\ny = 1\n";
        assert_eq!(
            cells(script).unwrap(),
            vec![
                Cell::Markdown("## Title\n\nSome *prose*.".into()),
                Cell::Code("import x\n\nprint(x)".into()),
                Cell::Code("y = 1".into()),
            ]
        );
        let bad = "# %% [markdown]\n# fine\nnot a comment\n";
        assert!(cells(bad).unwrap_err().contains("not a comment"));
        assert!(cells("print(1)\n").is_err());
    }

    #[test]
    fn outputs_follow_their_code_and_silent_cells_show_none() {
        let cells = vec![
            Cell::Markdown("Prose.".into()),
            Cell::Code("print(1)".into()),
            Cell::Code("x = 2".into()),
        ];
        let body = section(&cells, &["1\n".into(), String::new()]);
        assert_eq!(
            body,
            "Prose.\n\n```python\nprint(1)\n```\n\n```text\n1\n```\n\n```python\nx = 2\n```"
        );
    }

    #[test]
    fn the_notice_goes_after_the_xml_prolog() {
        let svg = "<?xml version=\"1.0\"?>\n<!DOCTYPE svg>\n<svg></svg>\n";
        let file = marked_svg("docs/figures/a.svg", svg).unwrap();
        let text = String::from_utf8(file.contents).unwrap();
        assert!(text.starts_with("<?xml version=\"1.0\"?>\n<!DOCTYPE svg>\n<!-- Generated by"));
        assert!(text.ends_with("-->\n<svg></svg>\n"));
        assert!(marked_svg("a.svg", "<html/>").is_err());
    }

    #[test]
    fn the_committed_script_parses_and_every_figure_it_saves_is_shown() {
        let script = std::fs::read_to_string(crate::generated::workspace_root().join(SCRIPT))
            .expect("the walkthrough script");
        let cells = cells(&script).unwrap();
        let prose: String = cells
            .iter()
            .filter_map(|c| match c {
                Cell::Markdown(p) => Some(p.as_str()),
                Cell::Code(_) => None,
            })
            .collect();
        for line in script.lines().filter(|l| l.contains("save(fig, \"")) {
            let name = line.split('"').nth(1).unwrap();
            assert!(prose.contains(&format!("(figures/{name})")), "{name}");
        }
    }
}
