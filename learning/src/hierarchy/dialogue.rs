//! The interactive teaching dialogue as a pure state machine: one typed line in, one
//! reply out. A person narrates primitives, answers questions (yes / no / a name),
//! asks for a learned task ("add three nuts to right hub"), groups and repeats by
//! command, shows the tree and saves; anything not understood gets a message and the
//! dialogue goes on.

use super::catalog::ObjectCatalog;
use super::htn::{Htn, TaskRef};
use super::learner::{Answer, Learner, Question, Turn};
use super::state::SceneState;
use slhap_sim::task::parse_narration;

/// The dialogue's reply to one line.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Reply {
    /// What the robot says (narration of what it does, confirmations, its next question).
    Say(Vec<String>),
    /// The line was not understood or cannot be done; the message says why.
    NotUnderstood(String),
    /// The person asked to save: the HTN as JSON, for the caller to write.
    Save {
        /// The HTN's JSON.
        json: String,
        /// What the robot says.
        lines: Vec<String>,
    },
    /// The person asked to stop.
    Quit,
}

impl Reply {
    /// The lines to show.
    pub fn lines(&self) -> Vec<String> {
        match self {
            Reply::Say(l) | Reply::Save { lines: l, .. } => l.clone(),
            Reply::NotUnderstood(m) => vec![m.clone()],
            Reply::Quit => vec!["Goodbye.".to_string()],
        }
    }
}

/// Lower-case words without sentence punctuation or quotes.
fn words(text: &str) -> Vec<String> {
    text.split(|c: char| c.is_whitespace() || matches!(c, '.' | ',' | '!' | '?' | ';' | ':' | '"' | '\''))
        .filter(|w| !w.is_empty())
        .map(|w| w.to_lowercase())
        .collect()
}

const FILLER: [&str; 13] = ["to", "on", "onto", "from", "at", "with", "for", "of", "the", "and", "a", "using", "in"];
const POLITE: [&str; 8] = ["please", "now", "do", "execute", "run", "perform", "can", "you"];

fn number(word: &str) -> Option<usize> {
    const NAMES: [&str; 11] = ["zero", "one", "two", "three", "four", "five", "six", "seven", "eight", "nine", "ten"];
    word.parse().ok().or_else(|| NAMES.iter().position(|n| *n == word))
}

/// The teaching dialogue around a learner.
#[derive(Debug, Clone)]
pub struct Dialogue {
    learner: Learner,
}

impl Dialogue {
    /// A dialogue for a scene in a state, with or without the robot's suggestions.
    pub fn new(catalog: ObjectCatalog, state: SceneState, suggestions: bool) -> Self {
        Dialogue { learner: Learner::new(catalog, state, suggestions) }
    }

    /// The learner behind the dialogue.
    pub fn learner(&self) -> &Learner {
        &self.learner
    }

    /// What the dialogue understands, for the start and for "help".
    pub fn help() -> Vec<String> {
        [
            "Narrate what you do, e.g. \"pick up nut 1 from table\", \"screw nut 1 on left hub stud 1\", \"hang tire on left hub\".",
            "Answer my questions with yes or no, or with a name when I ask for one (\"cancel\" skips naming).",
            "Ask me to do a learned task: \"add three nuts to right hub\".",
            "Commands: \"group the last 2 tasks as NAME\", \"repeat the last task as NAME\", \"show tree\", \"show tasks\", \"save\", \"help\", \"quit\".",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect()
    }

    /// The prompt to show before the next line.
    pub fn prompt(&self) -> String {
        match self.learner.question() {
            Some(q) if q.wants_name() => "name> ".to_string(),
            Some(_) => "yes/no> ".to_string(),
            None => "> ".to_string(),
        }
    }

    fn turn_lines(&self, turn: &Turn, mut lines: Vec<String>) -> Vec<String> {
        for e in &turn.events {
            lines.push(format!("{}{}", "  ".repeat(e.depth), capitalise(&e.text())));
        }
        if let Some(q) = &turn.question {
            lines.push(q.text());
        }
        lines
    }

    /// Handles one typed line.
    pub fn handle(&mut self, line: &str) -> Reply {
        let w = words(line);
        let text = w.join(" ");
        let pending = self.learner.question().cloned();
        let again = |msg: String, q: &Option<Question>| match q {
            Some(q) => format!("{msg} ({})", q.text()),
            None => msg,
        };
        match text.as_str() {
            "" => {
                return Reply::NotUnderstood(again("Please type something; \"help\" lists what I understand.".into(), &pending));
            }
            "help" => return Reply::Say(Self::help()),
            "quit" | "exit" | "bye" => return Reply::Quit,
            "save" => {
                return Reply::Save {
                    json: self.learner.htn().to_json(),
                    lines: vec![format!("Saving the task tree ({} tasks learned).", self.learner.htn().tasks.len())],
                };
            }
            "show tree" | "show the tree" | "tree" | "show" => {
                let outline = self.learner.htn().outline();
                return Reply::Say(if outline.is_empty() { vec!["I have not learned anything yet.".into()] } else { outline });
            }
            "show tasks" | "tasks" => {
                let tasks: Vec<String> = self
                    .learner
                    .htn()
                    .tasks
                    .iter()
                    .map(|t| {
                        let ps: Vec<String> = t.params.iter().map(|p| format!("{}: {}", p.name, p.kind)).collect();
                        format!("{} ({})", t.name, ps.join(", "))
                    })
                    .collect();
                return Reply::Say(if tasks.is_empty() { vec!["I know no tasks yet.".into()] } else { tasks });
            }
            _ => {}
        }
        if let Some(q) = &pending {
            if q.wants_name() {
                if text == "cancel" {
                    self.learner.cancel();
                    return Reply::Say(vec!["All right, no new task.".into()]);
                }
                let mut name: Vec<&str> = w.iter().map(|s| s.as_str()).collect();
                if name.len() > 2 && matches!(name[..2], ["call", "it"] | ["name", "it"]) {
                    name.drain(..2);
                }
                return match self.learner.answer(Answer::Name(name.join(" "))) {
                    Ok(turn) => Reply::Say(self.turn_lines(&turn, vec![format!("OK, \"{}\".", name.join(" "))])),
                    Err(e) => Reply::NotUnderstood(again(e.to_string(), &pending)),
                };
            }
            let answer = match text.as_str() {
                "yes" | "y" | "yeah" | "yep" | "ok" | "okay" | "sure" => Some(Answer::Yes),
                "no" | "n" | "nope" | "no thanks" => Some(Answer::No),
                _ => None,
            };
            if let Some(a) = answer {
                return match self.learner.answer(a) {
                    Ok(turn) => Reply::Say(self.turn_lines(&turn, Vec::new())),
                    Err(e) => Reply::NotUnderstood(again(e.to_string(), &pending)),
                };
            }
        }
        if w[0] == "group" {
            return self.group_command(&w, &pending);
        }
        if w[0] == "repeat" {
            return self.repeat_command(&w, &pending);
        }
        let objects = self.learner.catalog().narration_objects();
        let narration = parse_narration(&text, &objects);
        if let Ok(call) = &narration {
            return match self.learner.narrate(call) {
                Ok(turn) => {
                    let mut first = Vec::new();
                    if pending.as_ref().is_some_and(|q| !q.wants_name()) {
                        first.push("(I take that as a no.)".to_string());
                    }
                    first.push(format!("Noted: {call}."));
                    Reply::Say(self.turn_lines(&turn, first))
                }
                Err(e) => Reply::NotUnderstood(again(format!("{e}."), &pending)),
            };
        }
        match self.task_command(&w) {
            Some(Ok(turn)) => Reply::Say(self.turn_lines(&turn, Vec::new())),
            Some(Err(msg)) => Reply::NotUnderstood(again(msg, &pending)),
            None => {
                let e = narration.err().map(|e| e.to_string()).unwrap_or_default();
                Reply::NotUnderstood(again(format!("I did not understand \"{}\": {e}.", line.trim()), &pending))
            }
        }
    }

    fn group_command(&mut self, w: &[String], pending: &Option<Question>) -> Reply {
        let usage = "Say for example \"group the last 2 tasks as add nut\".";
        let count = w.iter().find_map(|x| number(x));
        let name_at = w.iter().position(|x| matches!(x.as_str(), "as" | "called" | "named"));
        let (Some(count), Some(at)) = (count, name_at) else {
            return Reply::NotUnderstood(usage.into());
        };
        let name = w[at + 1..].join(" ");
        if name.is_empty() {
            return Reply::NotUnderstood(usage.into());
        }
        match self.learner.group_last(count, &name) {
            Ok(turn) => Reply::Say(self.turn_lines(&turn, vec![format!("Grouped the last {count} tasks as \"{name}\".")])),
            Err(e) => Reply::NotUnderstood(format!("{e}.{}", pending.as_ref().map(|q| format!(" ({})", q.text())).unwrap_or_default())),
        }
    }

    fn repeat_command(&mut self, w: &[String], pending: &Option<Question>) -> Reply {
        let Some(at) = w.iter().position(|x| matches!(x.as_str(), "as" | "called" | "named")) else {
            return Reply::NotUnderstood("Say for example \"repeat the last task as add three nuts\".".into());
        };
        let name = w[at + 1..].join(" ");
        match self.learner.repeat_last(&name) {
            Ok(turn) => Reply::Say(self.turn_lines(&turn, vec![format!("Repeating it on the other parts as \"{name}\".")])),
            Err(e) => Reply::NotUnderstood(format!("{e}.{}", pending.as_ref().map(|q| format!(" ({})", q.text())).unwrap_or_default())),
        }
    }

    /// A learned task named at the start of the line (longest name first), followed by
    /// object names. None if no learned task name starts the line.
    fn task_command(&mut self, w: &[String]) -> Option<Result<Turn, String>> {
        let (task, objects) = match task_call(self.learner.htn(), self.learner.catalog(), w)? {
            Ok(c) => c,
            Err(msg) => return Some(Err(msg)),
        };
        Some(self.learner.execute_with(&TaskRef::Compound(task), &objects).map_err(|e| format!("I cannot do that: {e}.")))
    }
}

/// A command to do a learned task, such as "please add three nuts to the right hub": the task
/// (the longest learned name the words start with, after polite words) and the objects named
/// after it, in order. `None` if it names no learned task; an error names an unknown object.
pub fn parse_task_command(htn: &Htn, catalog: &ObjectCatalog, line: &str) -> Option<Result<(String, Vec<String>), String>> {
    task_call(htn, catalog, &words(line))
}

fn task_call(htn: &Htn, catalog: &ObjectCatalog, w: &[String]) -> Option<Result<(String, Vec<String>), String>> {
    let mut start = 0;
    while start < w.len() && POLITE.contains(&w[start].as_str()) {
        start += 1;
    }
    let rest = &w[start..];
    let mut names: Vec<(Vec<String>, String)> = htn.tasks.iter().map(|t| (words(&t.name), t.name.clone())).collect();
    names.sort_by_key(|(ws, _)| std::cmp::Reverse(ws.len()));
    let (len, task) = names.into_iter().find(|(ws, _)| !ws.is_empty() && rest.starts_with(ws)).map(|(ws, n)| (ws.len(), n))?;
    let mut known: Vec<(Vec<String>, String)> = catalog.objects().iter().map(|o| (words(&o.name), o.name.clone())).collect();
    known.sort_by_key(|(ws, _)| std::cmp::Reverse(ws.len()));
    let mut objects = Vec::new();
    let mut i = start + len;
    while i < w.len() {
        if let Some((ws, n)) = known.iter().find(|(ws, _)| !ws.is_empty() && w[i..].starts_with(ws)) {
            objects.push(n.clone());
            i += ws.len();
        } else if FILLER.contains(&w[i].as_str()) || number(&w[i]).is_some() {
            i += 1;
        } else {
            let unknown: Vec<&str> = w[i..].iter().take_while(|x| !FILLER.contains(&x.as_str())).map(|s| s.as_str()).collect();
            return Some(Err(format!("There is no object called \"{}\" in the scene.", unknown.join(" "))));
        }
    }
    Some(Ok((task, objects)))
}

fn capitalise(s: &str) -> String {
    let mut c = s.chars();
    match c.next() {
        Some(f) => f.to_uppercase().chain(c).collect(),
        None => String::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hierarchy::htn::Htn;
    use crate::hierarchy::state::Location;

    fn dialogue() -> Dialogue {
        let c = ObjectCatalog::mockup();
        let on_table: Vec<(String, Location)> =
            ["tire", "nut 1", "nut 2", "nut 3"].iter().map(|n| (n.to_string(), Location::On("table".into()))).collect();
        let s = SceneState::new(&c, &on_table).unwrap();
        Dialogue::new(c, s, true)
    }

    fn say(d: &mut Dialogue, line: &str) -> Vec<String> {
        match d.handle(line) {
            Reply::Say(l) => l,
            other => panic!("{line:?} -> {other:?}"),
        }
    }

    #[test]
    fn a_short_teaching_dialogue_saves_an_htn_that_loads_back() {
        let mut d = dialogue();
        assert_eq!(d.prompt(), "> ");
        say(&mut d, "Pick up nut 1 from the table.");
        let l = say(&mut d, "now I screw nut 1 onto left hub stud 1");
        assert_eq!(l.last().unwrap(), "Shall I group 'pick up nut' and 'screw' into a new task?");
        assert_eq!(d.prompt(), "yes/no> ");
        let l = say(&mut d, "yes");
        assert_eq!(l, vec!["What shall I call the task made of 'pick up nut' and 'screw'?"]);
        assert_eq!(d.prompt(), "name> ");
        let l = say(&mut d, "call it add nut");
        assert!(l.last().unwrap().starts_with("Shall I repeat 'add nut' on the other studs of left hub"), "{l:?}");
        let l = say(&mut d, "yes");
        assert!(l.iter().any(|x| x == "Starting task add nut (nut 2, table, left hub stud 2)"), "{l:?}");
        say(&mut d, "add three nuts");
        // Take them off again by hand, then let the robot put them on the right hub.
        for s in 1..=3 {
            say(&mut d, &format!("unscrew nut {s} from left hub stud {s}"));
            let l = say(&mut d, &format!("put down nut {s} on table"));
            if s == 1 {
                assert!(l.last().unwrap().starts_with("Shall I group 'unscrew'"), "{l:?}");
                say(&mut d, "no");
            }
        }
        let l = say(&mut d, "Please add three nuts to the right hub.");
        let starts: Vec<&String> = l.iter().filter(|x| x.trim_start().starts_with("Starting task pick up nut")).collect();
        assert_eq!(starts.len(), 3, "{l:?}");
        assert!(l[0].starts_with("Starting task add three nuts (right hub, table)"), "{l:?}");
        let tree = say(&mut d, "show tree");
        assert!(tree.iter().any(|x| x.starts_with("add three nuts (right hub")), "{tree:?}");
        let json = match d.handle("save") {
            Reply::Save { json, .. } => json,
            other => panic!("{other:?}"),
        };
        let back = Htn::from_json(&json, d.learner().catalog()).unwrap();
        assert_eq!(&back, d.learner().htn());
        assert_eq!(d.handle("quit"), Reply::Quit);
    }

    #[test]
    fn malformed_input_gets_a_message_and_the_dialogue_goes_on() {
        let mut d = dialogue();
        let bad = [
            ("", "type something"),
            ("juggle nut 1 over table", "did not understand"),
            ("screw nut 1", "reference"),
            ("pick up nut 9 from table", "nut 9"),
            ("hang tire on left hub stud 1", "stud"),
            ("screw nut 1 on left hub stud 1", "in the hand"),
            ("group the last 5 tasks as x", "there are 0"),
            ("group them", "group the last 2 tasks as"),
            ("repeat", "repeat the last task as"),
        ];
        for (line, needle) in bad {
            match d.handle(line) {
                Reply::NotUnderstood(m) => assert!(m.contains(needle), "{line:?}: {m}"),
                other => panic!("{line:?} -> {other:?}"),
            }
        }
        // Still working: narrate, group, and a bad task invocation.
        say(&mut d, "pick up nut 1 from table");
        say(&mut d, "screw nut 1 on left hub stud 1");
        say(&mut d, "yes");
        say(&mut d, "add nut");
        say(&mut d, "no");
        match d.handle("add nut to middle hub") {
            Reply::NotUnderstood(m) => assert!(m.contains("middle hub"), "{m}"),
            other => panic!("{other:?}"),
        }
        match d.handle("add nut to left hub stud 1") {
            Reply::NotUnderstood(m) => {
                assert!(m.contains("left hub stud 1 is occupied by nut 1"), "{m}")
            }
            other => panic!("{other:?}"),
        }
        let l = say(&mut d, "add nut to left hub stud 2");
        assert!(l.iter().any(|x| x.contains("Starting task screw (nut 2, left hub stud 2)")), "{l:?}");
        // A yes/no question answered with nonsense keeps the question.
        say(&mut d, "unscrew nut 2 from left hub stud 2");
        let l = say(&mut d, "put down nut 2 on table");
        assert!(l.last().unwrap().starts_with("Shall I group"));
        match d.handle("blah") {
            Reply::NotUnderstood(m) => assert!(m.contains("Shall I group"), "{m}"),
            other => panic!("{other:?}"),
        }
        assert_eq!(d.prompt(), "yes/no> ");
    }
}
