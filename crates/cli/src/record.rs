//! `--record FILE.mcap`, `prospect tree` and `prospect query`: opening a
//! recording so that an error or Ctrl-C (SIGINT, SIGTERM, SIGHUP) still
//! closes it into a valid MCAP file, and printing what a recording holds.

use std::io::IsTerminal;
use std::path::Path;
use std::sync::{Arc, Mutex, Once, PoisonError};

use anyhow::{Result, bail};
use prospect_plan_core::{Status, TaskNode, TaskTree};
use prospect_record::{Recording, RecordingContents, read_recording};

use crate::args::{ColorArg, QueryArgs, TreeArgs};
use crate::output::{Table, print_json};

/// The recording being written, for the signal handler.
static ACTIVE: Mutex<Option<Arc<Recording>>> = Mutex::new(None);
static HANDLER: Once = Once::new();

/// A recording that is closed when dropped (on success and on errors) and
/// by the signal handler on Ctrl-C.
pub(crate) struct Open {
    recording: Arc<Recording>,
}

impl Open {
    /// Creates the file and arms the signal handler.
    pub(crate) fn create(path: &Path) -> Result<Open> {
        let recording = Recording::create(path)?;
        HANDLER.call_once(|| {
            let _ = ctrlc::set_handler(|| {
                let active = ACTIVE.lock().unwrap_or_else(PoisonError::into_inner).take();
                if let Some(r) = active {
                    let _ = r.close();
                    eprintln!(
                        "interrupted: {} closed with what was recorded so far",
                        r.path().display()
                    );
                }
                std::process::exit(130);
            });
        });
        *ACTIVE.lock().unwrap_or_else(PoisonError::into_inner) = Some(recording.clone());
        let args: Vec<String> = std::env::args().collect();
        recording.metadata(
            "prospect",
            [
                ("command".to_owned(), args.join(" ")),
                ("version".to_owned(), env!("CARGO_PKG_VERSION").to_owned()),
            ]
            .into_iter()
            .collect(),
        )?;
        Ok(Open { recording })
    }

    /// The recording.
    pub(crate) fn recording(&self) -> &Arc<Recording> {
        &self.recording
    }

    /// Closes the file; errors closing it are errors of the command.
    pub(crate) fn close(self) -> Result<()> {
        ACTIVE.lock().unwrap_or_else(PoisonError::into_inner).take();
        self.recording.close()?;
        Ok(())
    }
}

impl Drop for Open {
    fn drop(&mut self) {
        ACTIVE.lock().unwrap_or_else(PoisonError::into_inner).take();
        let _ = self.recording.close();
    }
}

fn load(path: &Path) -> Result<RecordingContents> {
    let contents = read_recording(path)?;
    if contents.trees.is_empty() {
        return Err(prospect_record::RecordError::NoTaskTree {
            path: path.to_owned(),
        }
        .into());
    }
    if let Some(why) = &contents.truncated {
        eprintln!(
            "warning: {} was cut short ({why}); showing what it holds up to there",
            path.display()
        );
    }
    Ok(contents)
}

fn selected<'a>(
    c: &'a RecordingContents,
    filter: Option<&str>,
) -> Result<Vec<(&'a str, &'a TaskTree)>> {
    let v: Vec<_> = c
        .ordered_trees()
        .into_iter()
        .filter(|(name, _)| filter.is_none_or(|f| name.contains(f)))
        .collect();
    if v.is_empty() {
        bail!(
            "{}: no stream matches --stream {:?} (streams: {})",
            c.path.display(),
            filter.unwrap_or(""),
            c.trees.keys().cloned().collect::<Vec<_>>().join(", ")
        );
    }
    Ok(v)
}

/// `prospect tree`.
pub(crate) fn tree(a: TreeArgs) -> Result<()> {
    let contents = load(&a.file)?;
    let color = match a.color {
        ColorArg::Always => true,
        ColorArg::Never => false,
        ColorArg::Auto => std::io::stdout().is_terminal() && std::env::var_os("NO_COLOR").is_none(),
    };
    let mut out = String::new();
    for (name, tree) in selected(&contents, a.stream.as_deref())? {
        out.push_str(&format!("== {name} ({} tasks) ==\n", tree.len()));
        if let Some(root) = tree.root() {
            write_node(&mut out, tree, root, 0, color);
        }
        out.push('\n');
    }
    print!("{out}");
    Ok(())
}

fn paint(status: Status, color: bool) -> String {
    let code = match status {
        Status::Succeeded => "32",
        Status::Failed => "31",
        Status::Evaporated => "90",
        Status::Running | Status::Suspended => "33",
        Status::Created => "37",
    };
    if color {
        format!("\x1b[{code}m{status}\x1b[0m")
    } else {
        status.to_string()
    }
}

fn write_node(out: &mut String, tree: &TaskTree, node: &TaskNode, depth: usize, color: bool) {
    let label = if node.path.as_str().is_empty() {
        node.name.clone()
    } else {
        node.path
            .as_str()
            .rsplit('/')
            .next()
            .unwrap_or(&node.name)
            .to_owned()
    };
    let time = node
        .ended
        .or(node.started)
        .map(|t| format!(" @{:.1}s", t.sim.as_secs_f64()))
        .unwrap_or_default();
    out.push_str(&format!(
        "{}{label} {}{time}",
        "  ".repeat(depth),
        paint(node.status, color)
    ));
    if let Some(f) = node.raised_failure() {
        let text = format!("{}: {}", f.class.name(), f.message);
        if color {
            out.push_str(&format!("  \x1b[1;31m{text}\x1b[0m"));
        } else {
            out.push_str(&format!("  {text}"));
        }
        for (a, b) in &f.details.colliding_links {
            out.push_str(&format!(" [{a} x {b}]"));
        }
    }
    out.push('\n');
    for c in &node.children {
        if let Some(child) = tree.get(*c) {
            write_node(out, tree, child, depth + 1, color);
        }
    }
}

/// `prospect query`.
pub(crate) fn query(a: QueryArgs) -> Result<()> {
    // Bad queries are bad input: say so before reading anything.
    prospect_introspect::parse_query(&a.query)?;
    let contents = load(&a.file)?;
    let trees = selected(&contents, a.stream.as_deref())?;
    if a.json {
        let mut v = serde_json::Map::new();
        for (name, tree) in trees {
            v.insert(
                name.to_owned(),
                serde_json::to_value(prospect_introspect::query(tree, &a.query)?)?,
            );
        }
        return print_json(&serde_json::Value::Object(v));
    }
    let mut total = 0;
    for (name, tree) in trees {
        let answers = prospect_introspect::query(tree, &a.query)?;
        total += answers.rows.len();
        println!("== {name}: {} answers ==", answers.rows.len());
        if answers.rows.is_empty() {
            continue;
        }
        let mut t = Table::new(answers.variables.clone());
        for row in &answers.rows {
            t.row(row.iter().map(ToString::to_string).collect::<Vec<_>>());
        }
        print!("{}", t.render());
    }
    println!("{total} answers in all");
    Ok(())
}
