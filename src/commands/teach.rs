//! `slhap teach`: the teaching dialogue in a terminal. The person narrates
//! primitives, answers the robot's questions, asks it to do what it has
//! learned, and saves the HTN. Line editing and history come from rustyline;
//! anything the dialogue does not understand gets a message and it goes on.

use anyhow::Context;
use clap::Args;
use rustyline::DefaultEditor;
use rustyline::error::ReadlineError;
use slhap_learning::hierarchy::{Dialogue, ObjectCatalog, Reply};
use std::path::PathBuf;

/// Arguments of `slhap teach`.
#[derive(Args)]
pub struct TeachArgs {
    /// Scene file or `builtin:<name>` (default: the built-in tire mockup).
    #[arg(long)]
    scene: Option<String>,
    /// The robot makes no suggestions (the study's No-Suggestions condition).
    #[arg(long)]
    no_suggestions: bool,
    /// Where "save" writes the HTN (JSON).
    #[arg(long, default_value = "taught.htn.json")]
    out: PathBuf,
}

/// Runs `slhap teach`.
pub fn run(a: TeachArgs) -> anyhow::Result<()> {
    let scene = crate::scene_arg::load_scene(a.scene.as_deref())?;
    let catalog = ObjectCatalog::from_scene(&scene);
    let state = slhap_learning::hierarchy::scene_state(&scene, &catalog).with_context(|| format!("scene `{}`", scene.name))?;
    let mut dialogue = Dialogue::new(catalog, state, !a.no_suggestions);
    let mut editor = DefaultEditor::new().context("cannot open the terminal for line editing")?;
    println!("Teaching the robot in scene `{}` ({}).", scene.name, if a.no_suggestions { "no suggestions" } else { "with suggestions" });
    for line in Dialogue::help() {
        println!("{line}");
    }
    loop {
        let line = match editor.readline(&dialogue.prompt()) {
            Ok(line) => line,
            Err(ReadlineError::Interrupted) => {
                println!("(type \"quit\" to leave, \"save\" to keep what I learned)");
                continue;
            }
            Err(ReadlineError::Eof) => break,
            Err(e) => return Err(e).context("cannot read from the terminal"),
        };
        if !line.trim().is_empty() {
            // History is a convenience: a full history is no reason to stop.
            let _ = editor.add_history_entry(line.as_str());
        }
        let reply = dialogue.handle(&line);
        for l in reply.lines() {
            println!("{l}");
        }
        match reply {
            Reply::Save { json, .. } => match crate::output::write_file("--out", &a.out, json) {
                Ok(()) => println!("Saved to {}.", a.out.display()),
                Err(e) => println!("I could not save: {e:#}"),
            },
            Reply::Quit => break,
            Reply::Say(_) | Reply::NotUnderstood(_) => {}
        }
    }
    Ok(())
}
