//! HDDL export (the hierarchical planning language of the IPC 2020 track): the
//! learned tasks as an HDDL domain (tasks, methods with ordered subtasks, the eight
//! primitives as actions over on/holding/free/hung predicates) and a task network with
//! the scene's state as a problem.
//!
//! Two profiles. [`HddlProfile::Ipc`], the default, is what the IPC 2020 HTN track's
//! planners accept (Aries through unified-planning among them): typing, negative and
//! method preconditions, equality, ordered subtasks, no universal or disjunctive
//! condition. It grounds on the scene's objects what the learned model states over all
//! of them, and it pins down the choices the learned model's own expansion
//! ([`super::expand`]) makes, so that a planner's plan is that expansion:
//! - "every stud of the hub is free", which Hang and Unhang need, is a guard task
//!   `studs-free` before every hang and unhang, with one method per hub that lists its studs;
//! - a repetition goes over the parts in catalogue order (`next-part` facts);
//! - a movable object a repetition chooses afresh and first picks up from a table is the
//!   first object of its kind on that table in catalogue order (guard tasks `least-nut`,
//!   `least-tire`, one method per object).
//!
//! [`HddlProfile::Full`] states the hub condition as the universal precondition it is and
//! leaves the choices free (any order of the parts, any free nut).

use super::catalog::ObjectCatalog;
use super::htn::{Arg, Body, Htn, HtnError, TaskDef, TaskNode, TaskRef};
use super::state::{GoalConfig, Location, SceneState};
use slhap_sim::scene::ObjectKind;
use slhap_sim::task::{Primitive, PrimitiveCall};
use std::collections::{BTreeMap, BTreeSet, HashMap};
use std::fmt::Write;

/// Which HDDL the export writes.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum HddlProfile {
    /// What the IPC 2020 HTN track's planners accept, grounded and with the expansion's
    /// choices pinned down (see the module's documentation).
    #[default]
    Ipc,
    /// The learned model as it is: universal and disjunctive preconditions, free choices.
    Full,
}

impl HddlProfile {
    /// The profile's name on the command line: `ipc` or `full`.
    pub fn as_str(self) -> &'static str {
        match self {
            HddlProfile::Ipc => "ipc",
            HddlProfile::Full => "full",
        }
    }

    /// The profile named `s` (`ipc` or `full`).
    pub fn parse(s: &str) -> Option<Self> {
        [HddlProfile::Ipc, HddlProfile::Full].into_iter().find(|p| p.as_str() == s)
    }
}

/// Choices for the export.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct HddlOptions {
    /// The domain's name (the problem is named after it; empty: `slhap`).
    pub name: String,
    /// Which HDDL to write.
    pub profile: HddlProfile,
}

/// An HDDL domain and problem, as text.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct HddlExport {
    /// The domain file's text.
    pub domain: String,
    /// The problem file's text.
    pub problem: String,
    /// The scene's object of every HDDL object name.
    pub objects: BTreeMap<String, String>,
}

/// Why an HTN cannot be exported, or a plan not read back.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum HddlError {
    /// The HTN does not validate.
    #[error(transparent)]
    Htn(#[from] HtnError),
    /// A repetition over a kind of whole none of which has parts of the kind needed.
    #[error("task \"{task}\" repeats over the {part_kind}s of a {whole_kind}, but no {whole_kind} of the scene has any")]
    NoParts {
        /// The task.
        task: String,
        /// The whole's kind.
        whole_kind: ObjectKind,
        /// The part kind.
        part_kind: ObjectKind,
    },
    /// A plan step that is none of the eight primitives' actions.
    #[error("plan step {step}: `{action}` is not an action of the domain (expected one of the eight primitives)")]
    UnknownAction {
        /// The step (from 1).
        step: usize,
        /// The action's name.
        action: String,
    },
    /// A plan step with another number of arguments than its action's two.
    #[error("plan step {step}: `{action}` takes 2 arguments, {found} given")]
    Arity {
        /// The step (from 1).
        step: usize,
        /// The action's name.
        action: String,
        /// The number given.
        found: usize,
    },
    /// A plan step naming an object the export did not write.
    #[error("plan step {step}: `{object}` is not an object of the problem")]
    UnknownObject {
        /// The step (from 1).
        step: usize,
        /// The object's HDDL name.
        object: String,
    },
}

impl HddlExport {
    /// The primitive calls of a plan of this domain and problem, given as its steps' HDDL
    /// action names and arguments, with the scene's object names.
    pub fn calls(&self, plan: &[(String, Vec<String>)]) -> Result<Vec<PrimitiveCall>, HddlError> {
        let mut calls = Vec::with_capacity(plan.len());
        for (i, (action, args)) in plan.iter().enumerate() {
            let step = i + 1;
            let primitive = Primitive::ALL
                .into_iter()
                .find(|p| action_name(*p) == action.to_ascii_lowercase())
                .ok_or_else(|| HddlError::UnknownAction { step, action: action.clone() })?;
            let [target, reference] = args.as_slice() else {
                return Err(HddlError::Arity { step, action: action.clone(), found: args.len() });
            };
            let object = |o: &String| {
                self.objects.get(&o.to_ascii_lowercase()).cloned().ok_or_else(|| HddlError::UnknownObject { step, object: o.clone() })
            };
            calls.push(PrimitiveCall { primitive, target: object(target)?, reference: object(reference)? });
        }
        Ok(calls)
    }
}

/// Lower-case letters, digits and dashes, starting with a letter (HDDL names).
fn ident(s: &str, prefix: &str) -> String {
    let mut out = String::new();
    for c in s.chars() {
        if c.is_ascii_alphanumeric() {
            out.push(c.to_ascii_lowercase());
        } else if !out.ends_with('-') {
            out.push('-');
        }
    }
    let out = out.trim_matches('-').to_string();
    match out.chars().next() {
        Some(c) if c.is_ascii_alphabetic() => out,
        _ => format!("{prefix}-{out}").trim_end_matches('-').to_string(),
    }
}

/// A table of unique HDDL names.
#[derive(Default)]
struct Names {
    used: BTreeSet<String>,
    map: HashMap<String, String>,
}

impl Names {
    fn reserve(&mut self, name: &str) {
        self.used.insert(name.to_string());
    }

    fn get(&mut self, key: &str, prefix: &str) -> String {
        if let Some(n) = self.map.get(key) {
            return n.clone();
        }
        let base = ident(key.split_once('\u{1f}').map_or(key, |(_, k)| k), prefix);
        let mut name = base.clone();
        let mut i = 2;
        while self.used.contains(&name) {
            name = format!("{base}-{prefix}");
            if i > 2 {
                name = format!("{base}-{prefix}{i}");
            }
            i += 1;
        }
        self.used.insert(name.clone());
        self.map.insert(key.to_string(), name.clone());
        name
    }
}

/// The HDDL action name of a primitive.
pub fn action_name(p: Primitive) -> &'static str {
    match p {
        Primitive::PickUpNut => "pick-up-nut",
        Primitive::PutDownNut => "put-down-nut",
        Primitive::Screw => "screw",
        Primitive::Unscrew => "unscrew",
        Primitive::PickUpTire => "pick-up-tire",
        Primitive::PutDownTire => "put-down-tire",
        Primitive::Hang => "hang",
        Primitive::Unhang => "unhang",
    }
}

/// The primitives as actions; `{CLEAR}` becomes the nuts-block-the-tire condition.
const ACTIONS: &str = r#"  (:action pick-up-nut
    :parameters (?n - nut ?t - table)
    :precondition (and (hand-empty) (at-table ?n ?t))
    :effect (and (not (hand-empty)) (not (at-table ?n ?t)) (holding ?n)))
  (:action put-down-nut
    :parameters (?n - nut ?t - table)
    :precondition (and (holding ?n))
    :effect (and (not (holding ?n)) (hand-empty) (at-table ?n ?t)))
  (:action screw
    :parameters (?n - nut ?s - stud)
    :precondition (and (holding ?n) (free ?s))
    :effect (and (not (holding ?n)) (hand-empty) (on ?n ?s) (not (free ?s))))
  (:action unscrew
    :parameters (?n - nut ?s - stud)
    :precondition (and (hand-empty) (on ?n ?s))
    :effect (and (not (hand-empty)) (not (on ?n ?s)) (free ?s) (holding ?n)))
  (:action pick-up-tire
    :parameters (?w - tire ?t - table)
    :precondition (and (hand-empty) (at-table ?w ?t))
    :effect (and (not (hand-empty)) (not (at-table ?w ?t)) (holding ?w)))
  (:action put-down-tire
    :parameters (?w - tire ?t - table)
    :precondition (and (holding ?w))
    :effect (and (not (holding ?w)) (hand-empty) (at-table ?w ?t)))
  (:action hang
    :parameters (?w - tire ?h - hub)
    :precondition (and (holding ?w) (hub-free ?h){CLEAR})
    :effect (and (not (holding ?w)) (hand-empty) (hung ?w ?h) (not (hub-free ?h))))
  (:action unhang
    :parameters (?w - tire ?h - hub)
    :precondition (and (hand-empty) (hung ?w ?h){CLEAR})
    :effect (and (not (hand-empty)) (not (hung ?w ?h)) (hub-free ?h) (holding ?w)))
"#;

/// Hanging or unhanging needs every stud of the hub free (a nut holds the tire on).
const CLEAR: &str = "\n                       (forall (?s - stud) (imply (part-of ?s ?h) (free ?s)))";

/// The guard task before every hang and unhang in the IPC profile.
const STUDS_FREE: &str = "studs-free";

/// What the IPC profile's domain says about itself and how it departs from the learned model.
const IPC_PREAMBLE: &str = "\
; Profile ipc: what the IPC 2020 HTN track's planners accept (typing, negative and method
; preconditions, equality, ordered subtasks; no universal or disjunctive condition).
; Departures from the learned model, none of which changes its plans:
; - Hang and Unhang need every stud of the hub free. Instead of a universal precondition of
;   the actions, the task studs-free precedes every hang and unhang; its one method per hub
;   lists that hub's studs.
; - The scene's objects are the domain's constants, so that those methods can name them.
; - A repetition goes over the parts in catalogue order (next-part), as the learned model's
;   expansion does.
; - A movable object that a repetition chooses afresh and first picks up from a table is the
;   first of its kind on that table in catalogue order (least-nut, least-tire), as the
;   expansion chooses it. Other fresh choices are fixed by the state (the nut on a stud, the
;   object held).
";

struct Exporter<'a> {
    htn: &'a Htn,
    catalog: &'a ObjectCatalog,
    profile: HddlProfile,
    /// One namespace for tasks and objects: HDDL readers (unified-planning) refuse an
    /// object named like a type, a predicate, an action or a task.
    names: Names,
    constants: BTreeSet<String>,
    /// The guard tasks used (IPC profile): `studs-free`, `least-<kind>`.
    guards: BTreeSet<String>,
    /// Fresh choices the IPC profile could not pin down, as comments for the domain.
    unpinned: BTreeSet<String>,
}

/// Names HDDL readers already use: the types, predicates, actions and guard tasks of the domain.
const RESERVED: [&str; 23] = [
    "object",
    "car",
    "movable",
    "nut",
    "tire",
    "item",
    "table",
    "hub",
    "stud",
    "platform",
    "floor",
    "obstacle",
    "at-table",
    "on",
    "holding",
    "hand-empty",
    "free",
    "hung",
    "hub-free",
    "next-part",
    STUDS_FREE,
    "least-nut",
    "least-tire",
];

/// A subtask as HDDL text: the task's name and its arguments' terms.
fn call_text(task: &str, args: &[String]) -> String {
    if args.is_empty() { format!("({task})") } else { format!("({task} {})", args.join(" ")) }
}

/// Ordered subtasks as `(tK (…))` lines.
fn numbered(lines: &[String], indent: &str) -> String {
    lines.iter().enumerate().map(|(j, l)| format!("{indent}(t{} {l})", j + 1)).collect::<Vec<_>>().join("\n")
}

impl Exporter<'_> {
    fn object(&mut self, name: &str) -> String {
        self.names.get(&format!("o\u{1f}{name}"), "o")
    }

    fn task_name(&mut self, t: &TaskRef) -> String {
        match t {
            TaskRef::Primitive(p) => action_name(*p).to_string(),
            TaskRef::Compound(n) => self.names.get(&format!("t\u{1f}{n}"), "task"),
        }
    }

    fn vars(def: &TaskDef) -> Vec<String> {
        let mut names = Names::default();
        def.params.iter().enumerate().map(|(i, p)| format!("?{}", names.get(&format!("{}#{i}", p.name), "p"))).collect()
    }

    fn typed(vars: &[String], kinds: &[ObjectKind]) -> String {
        vars.iter().zip(kinds).map(|(v, k)| format!("{v} - {}", k.as_str())).collect::<Vec<_>>().join(" ")
    }

    fn arg_text(&mut self, a: &Arg, vars: &[String], part: &str, fresh: &str) -> String {
        match a {
            Arg::Param(k) => vars[*k].clone(),
            Arg::Object(o) => {
                self.constants.insert(o.clone());
                self.object(o)
            }
            Arg::Part => part.to_string(),
            Arg::Fresh => fresh.to_string(),
        }
    }

    /// Appends the subtask `task` on `args` to `lines`, after its guard in the IPC profile
    /// (`studs-free` before a hang or unhang).
    fn push_subtask(&mut self, task: &TaskRef, args: &[String], lines: &mut Vec<String>) {
        if self.profile == HddlProfile::Ipc
            && let TaskRef::Primitive(Primitive::Hang | Primitive::Unhang) = task
            && let Some(hub) = args.get(1)
        {
            self.guards.insert(STUDS_FREE.to_string());
            lines.push(call_text(STUDS_FREE, std::slice::from_ref(hub)));
        }
        let name = self.task_name(task);
        lines.push(call_text(&name, args));
    }

    /// The first primitive of `task`'s expansion that uses its parameter `param`, with the
    /// terms of that primitive's two arguments, given the `terms` of `task`'s arguments
    /// (`None`: not known at the method). The primitives before it go to `before`. `None` if a
    /// repetition comes first or nothing uses the parameter.
    fn first_use(
        &mut self,
        task: &TaskRef,
        param: usize,
        terms: &[Option<String>],
        before: &mut Vec<Primitive>,
    ) -> Option<(Primitive, usize, Vec<Option<String>>)> {
        let htn = self.htn;
        let def = match task {
            TaskRef::Primitive(p) => return (param < 2).then(|| (*p, param, terms.to_vec())),
            TaskRef::Compound(n) => htn.task(n)?,
        };
        let Body::Sequence(subs) = &def.body else { return None };
        for s in subs {
            let child: Vec<Option<String>> = s
                .args
                .iter()
                .map(|a| match a {
                    Arg::Param(k) => terms.get(*k).cloned().flatten(),
                    Arg::Object(o) => Some(self.object(o)),
                    Arg::Part | Arg::Fresh => None,
                })
                .collect();
            if let Some(k) = s.args.iter().position(|a| *a == Arg::Param(param)) {
                return self.first_use(&s.task, k, &child, before);
            }
            self.primitives_of(&s.task, before);
        }
        None
    }

    /// Every primitive `task` can expand to, appended to `out`.
    fn primitives_of(&self, task: &TaskRef, out: &mut Vec<Primitive>) {
        match task {
            TaskRef::Primitive(p) => out.push(*p),
            TaskRef::Compound(n) => match self.htn.task(n).map(|d| &d.body) {
                Some(Body::Sequence(subs)) => subs.iter().for_each(|s| self.primitives_of(&s.task, out)),
                Some(Body::Repeat { step, .. }) => self.primitives_of(&step.task, out),
                None => {}
            },
        }
    }

    /// The guard pinning down the fresh argument `j` (term `fresh`) of a repetition's step
    /// (terms `terms`) to the expansion's choice, in the IPC profile; `None` where the state
    /// fixes the choice. A choice that cannot be pinned is noted in `unpinned`.
    fn fresh_guard(&mut self, task_name: &str, step: &TaskRef, j: usize, terms: &[String]) -> Option<String> {
        let known: Vec<Option<String>> = terms.iter().cloned().map(Some).collect();
        let mut before = Vec::new();
        let (primitive, role, args) = self.first_use(step, j, &known, &mut before)?;
        let kind = match primitive {
            Primitive::PickUpNut if role == 0 => ObjectKind::Nut,
            Primitive::PickUpTire if role == 0 => ObjectKind::Tire,
            // Unscrew and Unhang take the one object on the place, the others the object held.
            _ => return None,
        };
        let (pick, put) = if kind == ObjectKind::Nut {
            (Primitive::PickUpNut, Primitive::PutDownNut)
        } else {
            (Primitive::PickUpTire, Primitive::PutDownTire)
        };
        match args.get(1).cloned().flatten() {
            Some(table) if !before.contains(&pick) && !before.contains(&put) => {
                let guard = format!("least-{}", kind.as_str());
                self.guards.insert(guard.clone());
                Some(call_text(&guard, &[terms[j].clone(), table]))
            }
            _ => {
                self.unpinned.insert(format!(
                    "; - {task_name}: the {} chosen afresh for its step may be any on the table (the step moves {}s before picking it up)",
                    kind.as_str(),
                    kind.as_str()
                ));
                None
            }
        }
    }

    fn methods(&mut self, def: &TaskDef, out: &mut String) -> Result<(), HddlError> {
        let vars = Self::vars(def);
        let kinds: Vec<ObjectKind> = def.params.iter().map(|p| p.kind).collect();
        let task = self.task_name(&TaskRef::Compound(def.name.clone()));
        let head = format!("({task} {})", vars.join(" "));
        let ipc = self.profile == HddlProfile::Ipc;
        match &def.body {
            Body::Sequence(subs) => {
                let mut lines = Vec::new();
                for s in subs {
                    // Validation keeps Part and Fresh inside repetitions.
                    let args: Vec<String> = s.args.iter().map(|a| self.arg_text(a, &vars, "", "")).collect();
                    self.push_subtask(&s.task, &args, &mut lines);
                }
                let _ = write!(
                    out,
                    "  (:method m-{task}\n    :parameters ({})\n    :task {head}\n    :ordered-subtasks (and\n{}))\n",
                    Self::typed(&vars, &kinds),
                    numbered(&lines, "      ")
                );
            }
            Body::Repeat { whole, part_kind, step } => {
                let whole_kind = def.params[*whole].kind;
                let step_kinds: Vec<ObjectKind> =
                    self.htn.params(&step.task).map(|ps| ps.iter().map(|p| p.kind).collect()).unwrap_or_default();
                let counts: BTreeSet<usize> = self
                    .catalog
                    .names_of_kind(whole_kind)
                    .iter()
                    .map(|w| self.catalog.parts_of_kind(w, *part_kind).len())
                    .filter(|&n| n > 0)
                    .collect();
                if counts.is_empty() {
                    return Err(HddlError::NoParts { task: def.name.clone(), whole_kind, part_kind: *part_kind });
                }
                for n in counts {
                    // One method per number of parts; the parts are distinct parts of
                    // the whole, so each part is done exactly once.
                    let parts: Vec<String> = (1..=n).map(|i| format!("?part-{i}")).collect();
                    let mut params = Self::typed(&vars, &kinds);
                    for p in &parts {
                        let _ = write!(params, " {p} - {}", part_kind.as_str());
                    }
                    let mut pre: Vec<String> = parts.iter().map(|p| format!("(part-of {p} {})", vars[*whole])).collect();
                    for a in 0..n {
                        for b in a + 1..n {
                            pre.push(format!("(not (= {} {}))", parts[a], parts[b]));
                        }
                    }
                    if ipc {
                        pre.extend(parts.windows(2).map(|w| format!("(next-part {} {})", w[0], w[1])));
                    }
                    let mut lines = Vec::new();
                    for (i, part) in parts.iter().enumerate() {
                        let mut args = Vec::with_capacity(step.args.len());
                        for (j, a) in step.args.iter().enumerate() {
                            let fresh = format!("?fresh-{}-{}", i + 1, j + 1);
                            if *a == Arg::Fresh {
                                let k = step_kinds.get(j).map(|k| k.as_str()).unwrap_or("object");
                                let _ = write!(params, " {fresh} - {k}");
                            }
                            args.push(self.arg_text(a, &vars, part, &fresh));
                        }
                        if ipc {
                            for (j, a) in step.args.iter().enumerate() {
                                if *a == Arg::Fresh
                                    && let Some(g) = self.fresh_guard(&def.name, &step.task, j, &args)
                                {
                                    lines.push(g);
                                }
                            }
                        }
                        self.push_subtask(&step.task, &args, &mut lines);
                    }
                    let _ = write!(
                        out,
                        "  (:method m-{task}-{n}\n    :parameters ({params})\n    :task {head}\n    :precondition (and {})\n    :ordered-subtasks (and\n{}))\n",
                        pre.join(" "),
                        numbered(&lines, "      ")
                    );
                }
            }
        }
        Ok(())
    }

    /// The guard tasks used and their methods (IPC profile), as domain text.
    fn guard_text(&mut self) -> (String, String) {
        let (mut tasks, mut methods) = (String::new(), String::new());
        for g in self.guards.clone() {
            if g == STUDS_FREE {
                let _ = writeln!(tasks, "  (:task {STUDS_FREE} :parameters (?h - hub))");
                for h in self.catalog.names_of_kind(ObjectKind::Hub) {
                    let hub = self.object(h);
                    let mut pre = vec![format!("(= ?h {hub})")];
                    for s in self.catalog.parts_of_kind(h, ObjectKind::Stud) {
                        pre.push(format!("(free {})", self.object(s)));
                    }
                    let _ = writeln!(
                        methods,
                        "  (:method g-{STUDS_FREE}-{hub}\n    :parameters (?h - hub)\n    :task ({STUDS_FREE} ?h)\n    :precondition (and {})\n    :ordered-subtasks (and))",
                        pre.join(" ")
                    );
                }
                continue;
            }
            let kind = if g == "least-nut" { ObjectKind::Nut } else { ObjectKind::Tire };
            let _ = writeln!(tasks, "  (:task {g} :parameters (?x - {} ?t - table))", kind.as_str());
            let objects: Vec<String> = self.catalog.names_of_kind(kind).iter().map(|o| o.to_string()).collect();
            for (k, o) in objects.iter().enumerate() {
                let name = self.object(o);
                let mut pre = vec![format!("(= ?x {name})"), "(at-table ?x ?t)".to_string()];
                for earlier in &objects[..k] {
                    pre.push(format!("(not (at-table {} ?t))", self.object(earlier)));
                }
                let _ = writeln!(
                    methods,
                    "  (:method g-{g}-{name}\n    :parameters (?x - {} ?t - table)\n    :task ({g} ?x ?t)\n    :precondition (and {})\n    :ordered-subtasks (and))",
                    kind.as_str(),
                    pre.join(" ")
                );
            }
        }
        (tasks, methods)
    }
}

/// Exports the HTN as an HDDL domain and a problem whose initial state is `initial`, whose
/// task network is `network` (the tasks with their arguments, in order: the HTN's roots for
/// the demonstrated plan) and whose goal, if given, is the goal configuration.
pub fn to_hddl(
    htn: &Htn,
    catalog: &ObjectCatalog,
    initial: &SceneState,
    network: &[TaskNode],
    goal: Option<&GoalConfig>,
    options: &HddlOptions,
) -> Result<HddlExport, HddlError> {
    htn.validate(catalog)?;
    let ipc = options.profile == HddlProfile::Ipc;
    let domain_name = ident(if options.name.is_empty() { "slhap" } else { &options.name }, "d");
    let mut ex = Exporter {
        htn,
        catalog,
        profile: options.profile,
        names: Names::default(),
        constants: BTreeSet::new(),
        guards: BTreeSet::new(),
        unpinned: BTreeSet::new(),
    };
    for p in Primitive::ALL {
        ex.names.reserve(action_name(p));
    }
    for r in RESERVED {
        ex.names.reserve(r);
    }
    // Task names next, then objects in catalogue order, so names are stable.
    for def in &htn.tasks {
        ex.task_name(&TaskRef::Compound(def.name.clone()));
    }
    for o in catalog.objects() {
        ex.object(&o.name);
        if ipc {
            ex.constants.insert(o.name.clone());
        }
    }
    let mut methods = String::new();
    let mut tasks = String::new();
    for def in &htn.tasks {
        let vars = Exporter::vars(def);
        let kinds: Vec<ObjectKind> = def.params.iter().map(|p| p.kind).collect();
        let t = ex.task_name(&TaskRef::Compound(def.name.clone()));
        let _ = writeln!(tasks, "  (:task {t} :parameters ({}))", Exporter::typed(&vars, &kinds));
        ex.methods(def, &mut methods)?;
    }
    // The problem's task network, before the domain's guards are written: it may use them.
    let mut roots = Vec::new();
    for r in network {
        let args: Vec<String> = r.args.iter().map(|a| ex.object(a)).collect();
        ex.push_subtask(&r.task, &args, &mut roots);
    }
    let (guard_tasks, guard_methods) = ex.guard_text();
    let mut domain = String::new();
    let _ = writeln!(domain, "; HDDL domain exported by slhap from a learned HTN");
    if ipc {
        domain.push_str(IPC_PREAMBLE);
        if !ex.unpinned.is_empty() {
            let _ = writeln!(domain, "; Not pinned down, so a planner may choose otherwise than the expansion:");
        }
        for u in &ex.unpinned {
            let _ = writeln!(domain, "{u}");
        }
    } else {
        domain.push_str("; Profile full: the learned model as it is (universal and disjunctive preconditions).\n");
    }
    let _ = writeln!(domain, "(define (domain {domain_name})");
    domain.push_str("  (:requirements :hierarchy :typing :negative-preconditions :equality");
    domain.push_str(if ipc { " :method-preconditions" } else { " :universal-preconditions :disjunctive-preconditions" });
    domain.push_str(")\n");
    // Every kind of the scene model is a type: the movable ones under `movable`.
    let movable = [ObjectKind::Nut, ObjectKind::Tire, ObjectKind::Item];
    let fixed: Vec<String> = ObjectKind::ALL.iter().filter(|k| !movable.contains(k)).map(|k| k.to_string()).collect();
    let movable: Vec<String> = movable.iter().map(|k| k.to_string()).collect();
    let _ = writeln!(domain, "  (:types {} - movable\n          movable {} - object)", movable.join(" "), fixed.join(" "));
    if !ex.constants.is_empty() {
        domain.push_str("  (:constants");
        // In catalogue order when all objects are constants, else by name.
        let order: Vec<String> =
            if ipc { catalog.objects().iter().map(|o| o.name.clone()).collect() } else { ex.constants.iter().cloned().collect() };
        for c in order {
            let n = ex.object(&c);
            let k = catalog.kind_of(&c).map(|k| k.as_str()).unwrap_or("object");
            let _ = write!(domain, "\n    {n} - {k}");
        }
        domain.push_str(")\n");
    }
    domain.push_str(
        "  (:predicates (at-table ?x - movable ?t - table) (on ?n - nut ?s - stud) (holding ?x - movable)\n               (hand-empty) (free ?s - stud) (hung ?w - tire ?h - hub) (hub-free ?h - hub)\n               (part-of ?p - object ?w - object)",
    );
    domain.push_str(if ipc { " (next-part ?a - object ?b - object))\n" } else { ")\n" });
    domain.push_str(&tasks);
    domain.push_str(&guard_tasks);
    domain.push_str(&methods);
    domain.push_str(&guard_methods);
    domain.push_str(&ACTIONS.replace("{CLEAR}", if ipc { "" } else { CLEAR }));
    domain.push_str(")\n");

    let obj = |n: &str, ex: &mut Exporter<'_>| ex.object(n);
    let mut problem = String::new();
    let _ = writeln!(problem, "; HDDL problem exported by slhap: a task network of the learned tasks in the scene's state");
    let _ = writeln!(problem, "(define (problem {domain_name}-problem) (:domain {domain_name})");
    let constants = ex.constants.clone();
    let objects: Vec<_> = catalog.objects().iter().filter(|o| !constants.contains(&o.name)).collect();
    if !objects.is_empty() {
        problem.push_str("  (:objects\n");
        for o in objects {
            let n = obj(&o.name, &mut ex);
            let _ = writeln!(problem, "    {n} - {}", o.kind.as_str());
        }
        problem.push_str("  )\n");
    }
    let _ = writeln!(problem, "  (:htn :parameters () :ordered-subtasks (and\n{}\n  ))", numbered(&roots, "      "));
    problem.push_str("  (:init\n");
    if initial.holding().is_none() {
        problem.push_str("    (hand-empty)\n");
    }
    for o in catalog.objects() {
        for p in &o.parts {
            let (a, b) = (obj(p, &mut ex), obj(&o.name, &mut ex));
            let _ = writeln!(problem, "    (part-of {a} {b})");
        }
        if ipc {
            for kind in ObjectKind::ALL {
                let parts = catalog.parts_of_kind(&o.name, kind);
                for w in parts.windows(2) {
                    let (a, b) = (obj(w[0], &mut ex), obj(w[1], &mut ex));
                    let _ = writeln!(problem, "    (next-part {a} {b})");
                }
            }
        }
    }
    for s in catalog.names_of_kind(ObjectKind::Stud) {
        if initial.stud_free(s) {
            let n = obj(s, &mut ex);
            let _ = writeln!(problem, "    (free {n})");
        }
    }
    for h in catalog.names_of_kind(ObjectKind::Hub) {
        if initial.occupant(h).is_none() {
            let n = obj(h, &mut ex);
            let _ = writeln!(problem, "    (hub-free {n})");
        }
    }
    let fact = |n: &str, l: &Location, ex: &mut Exporter<'_>| -> String {
        let x = obj(n, ex);
        match l {
            Location::On(p) if catalog.kind_of(p) == Some(ObjectKind::Stud) => {
                format!("(on {x} {})", obj(p, ex))
            }
            Location::On(p) => format!("(at-table {x} {})", obj(p, ex)),
            Location::Hung(h) => format!("(hung {x} {})", obj(h, ex)),
            Location::Held => format!("(holding {x})"),
        }
    };
    for (n, l) in initial.placements() {
        let f = fact(&n, &l, &mut ex);
        let _ = writeln!(problem, "    {f}");
    }
    problem.push_str("  )\n");
    if let Some(g) = goal {
        problem.push_str("  (:goal (and\n");
        for (n, l) in &g.placements {
            let f = fact(n, l, &mut ex);
            let _ = writeln!(problem, "    {f}");
        }
        problem.push_str("  ))\n");
    }
    problem.push_str(")\n");
    let objects = catalog.objects().iter().map(|o| (ex.object(&o.name), o.name.clone())).collect();
    Ok(HddlExport { domain, problem, objects })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hierarchy::learner::{Answer, Learner};

    /// A mockup session: "add nut" grouped and repeated as "add three nuts".
    fn session() -> (Learner, SceneState) {
        let c = ObjectCatalog::mockup();
        let on_table: Vec<(String, Location)> =
            ["tire", "nut 1", "nut 2", "nut 3"].iter().map(|n| (n.to_string(), Location::On("table".into()))).collect();
        let s = SceneState::new(&c, &on_table).unwrap();
        let mut l = Learner::new(c, s.clone(), true);
        let call = |p, t: &str, r: &str| PrimitiveCall { primitive: p, target: t.into(), reference: r.into() };
        l.narrate(&call(Primitive::PickUpNut, "nut 1", "table")).unwrap();
        l.narrate(&call(Primitive::Screw, "nut 1", "left hub stud 1")).unwrap();
        for a in ["yes", "add nut", "yes", "add three nuts"] {
            let a = if a == "yes" { Answer::Yes } else { Answer::Name(a.into()) };
            l.answer(a).unwrap();
        }
        (l, s)
    }

    /// An S-expression of HDDL text: an atom or a list.
    #[derive(Debug, Clone, PartialEq)]
    enum Sexp {
        Atom(String),
        List(Vec<Sexp>),
    }

    impl Sexp {
        fn atom(&self) -> Option<&str> {
            if let Sexp::Atom(a) = self { Some(a) } else { None }
        }
        fn list(&self) -> &[Sexp] {
            if let Sexp::List(l) = self { l } else { &[] }
        }
        /// Every list in the tree, this one first.
        fn lists(&self) -> Vec<&[Sexp]> {
            let mut out = vec![self.list()];
            for c in self.list() {
                out.extend(c.lists());
            }
            out
        }
        /// The list's value after `key` (`:parameters`, `:task`, …).
        fn field(&self, key: &str) -> Option<&Sexp> {
            let l = self.list();
            l.iter().position(|x| x.atom() == Some(key)).and_then(|i| l.get(i + 1))
        }
    }

    /// Parses HDDL text (comments dropped) into its top-level S-expression.
    fn parse(text: &str) -> Sexp {
        let mut stack: Vec<Vec<Sexp>> = vec![Vec::new()];
        for line in text.lines() {
            let line = line.split(';').next().unwrap_or("");
            for tok in line.replace('(', " ( ").replace(')', " ) ").split_whitespace() {
                match tok {
                    "(" => stack.push(Vec::new()),
                    ")" => {
                        let l = stack.pop().expect("balanced");
                        stack.last_mut().expect("balanced").push(Sexp::List(l));
                    }
                    a => stack.last_mut().expect("open").push(Sexp::Atom(a.to_string())),
                }
            }
        }
        assert_eq!(stack.len(), 1, "unbalanced parentheses");
        let mut top = stack.pop().unwrap();
        assert_eq!(top.len(), 1, "one define per file");
        top.remove(0)
    }

    /// The names a parameter list declares (`?a ?b - nut ?c - stud`), in order.
    fn declared(params: &Sexp) -> Vec<String> {
        params.list().iter().filter_map(|x| x.atom()).filter(|a| a.starts_with('?')).map(String::from).collect()
    }

    /// Checks that `domain` and `problem` are in the IPC profile: only its requirements, no
    /// universal, existential, disjunctive or conditional construct, every subtask a declared
    /// task or action with its arity, every predicate declared with its arity, every variable
    /// a method or action uses declared in its parameters, every constant or object declared.
    fn assert_ipc_profile(domain: &str, problem: &str) {
        let (d, p) = (parse(domain), parse(problem));
        let sections = |s: &Sexp, key: &str| -> Vec<Sexp> {
            s.list().iter().filter(|x| x.list().first().and_then(Sexp::atom) == Some(key)).cloned().collect()
        };
        let required = sections(&d, ":requirements");
        let requirements: Vec<&str> = required[0].list()[1..].iter().filter_map(Sexp::atom).collect();
        let allowed = [":hierarchy", ":typing", ":negative-preconditions", ":equality", ":method-preconditions"];
        assert!(requirements.iter().all(|r| allowed.contains(r)), "{requirements:?}");
        for text in [&d, &p] {
            for l in text.lists() {
                let head = l.first().and_then(Sexp::atom).unwrap_or("");
                assert!(!["forall", "exists", "or", "imply", "when"].contains(&head), "{head} in the profile");
            }
        }
        let mut arity: HashMap<String, usize> = HashMap::new();
        let mut predicates: HashMap<String, usize> = HashMap::new();
        for pr in sections(&d, ":predicates")[0].list()[1..].iter() {
            predicates.insert(pr.list()[0].atom().unwrap().to_string(), declared(pr).len());
        }
        for t in sections(&d, ":task") {
            arity.insert(t.list()[1].atom().unwrap().to_string(), declared(t.field(":parameters").unwrap()).len());
        }
        for a in sections(&d, ":action") {
            arity.insert(a.list()[1].atom().unwrap().to_string(), declared(a.field(":parameters").unwrap()).len());
        }
        let mut constants: BTreeSet<String> = BTreeSet::new();
        for c in sections(&d, ":constants").iter().chain(&sections(&p, ":objects")) {
            let names = c.list()[1..].iter().filter_map(Sexp::atom);
            let mut after_dash = false;
            for n in names {
                if n == "-" {
                    after_dash = true;
                } else if after_dash {
                    after_dash = false;
                } else {
                    constants.insert(n.to_string());
                }
            }
        }
        // A literal's terms: declared variables or constants.
        let check_terms = |l: &[Sexp], vars: &[String], at: &str| {
            for t in l[1..].iter().filter_map(Sexp::atom) {
                let ok = if t.starts_with('?') { vars.iter().any(|v| v == t) } else { constants.contains(t) };
                assert!(ok, "{at}: `{t}` is neither a declared variable nor a constant");
            }
        };
        let check_condition = |c: &Sexp, vars: &[String], at: &str| {
            for l in c.lists() {
                match l.first().and_then(Sexp::atom) {
                    Some("and") | Some("not") | None => {}
                    Some("=") => check_terms(l, vars, at),
                    Some(name) => {
                        assert_eq!(predicates.get(name), Some(&(l.len() - 1)), "{at}: predicate ({name} …) undeclared or of another arity");
                        check_terms(l, vars, at);
                    }
                }
            }
        };
        let check_subtasks = |subs: &Sexp, vars: &[String], at: &str| {
            assert_eq!(subs.list().first().and_then(Sexp::atom), Some("and"), "{at}: ordered subtasks are a conjunction");
            for (i, st) in subs.list()[1..].iter().enumerate() {
                assert_eq!(st.list()[0].atom(), Some(format!("t{}", i + 1).as_str()), "{at}: subtask ids in order");
                let call = st.list()[1].list();
                let name = call[0].atom().unwrap();
                assert_eq!(arity.get(name), Some(&(call.len() - 1)), "{at}: subtask ({name} …) undeclared or of another arity");
                check_terms(call, vars, at);
            }
        };
        for m in sections(&d, ":method") {
            let at = m.list()[1].atom().unwrap().to_string();
            let vars = declared(m.field(":parameters").unwrap());
            let task = m.field(":task").unwrap().list();
            assert_eq!(arity.get(task[0].atom().unwrap()), Some(&(task.len() - 1)), "{at}: its task");
            check_terms(task, &vars, &at);
            if let Some(pre) = m.field(":precondition") {
                check_condition(pre, &vars, &at);
            }
            assert!(m.field(":subtasks").is_none() && m.field(":tasks").is_none(), "{at}: only ordered subtasks");
            check_subtasks(m.field(":ordered-subtasks").expect("ordered subtasks"), &vars, &at);
        }
        for a in sections(&d, ":action") {
            let at = a.list()[1].atom().unwrap().to_string();
            let vars = declared(a.field(":parameters").unwrap());
            check_condition(a.field(":precondition").unwrap(), &vars, &at);
            check_condition(a.field(":effect").unwrap(), &vars, &at);
        }
        let htn = sections(&p, ":htn").pop().expect("an initial task network");
        assert_eq!(htn.field(":parameters"), Some(&Sexp::List(Vec::new())));
        check_subtasks(htn.field(":ordered-subtasks").unwrap(), &[], "the task network");
        for s in [":init", ":goal"] {
            for section in sections(&p, s) {
                for fact in &section.list()[1..] {
                    check_condition(fact, &[], s);
                }
            }
        }
    }

    #[test]
    fn the_ipc_profile_keeps_to_its_grammar_and_grounds_the_hub_condition() {
        let (l, initial) = session();
        let goal = GoalConfig { placements: vec![("nut 3".into(), Location::On("left hub stud 3".into()))] };
        let h = to_hddl(l.htn(), l.catalog(), &initial, &l.htn().roots, Some(&goal), &HddlOptions::default()).unwrap();
        assert_ipc_profile(&h.domain, &h.problem);
        assert!(h.domain.contains("(:task add-nut :parameters (?nut-0 - nut ?table-1 - table ?stud-2 - stud))"));
        assert!(h.domain.contains("(:task add-three-nuts :parameters (?hub-0 - hub ?table-1 - table))"));
        // The repetition goes over the studs in catalogue order and takes the first nut on the
        // table each time; a guard method per nut of the scene.
        assert!(h.domain.contains("(next-part ?part-1 ?part-2) (next-part ?part-2 ?part-3)"));
        assert!(h.domain.contains("(t5 (least-nut ?fresh-3-1 ?table-1))\n      (t6 (add-nut ?fresh-3-1 ?table-1 ?part-3))"));
        assert_eq!(h.domain.matches("(:method g-least-nut-").count(), l.catalog().names_of_kind(ObjectKind::Nut).len());
        assert!(h.domain.contains("(not (at-table nut-1 ?t)) (not (at-table nut-2 ?t))"));
        assert!(h.problem.contains("(next-part left-hub-stud-1 left-hub-stud-2)"));
        // No hang in this HTN: no hub guard; the objects are the domain's constants.
        assert!(!h.domain.contains("(:task studs-free"));
        assert!(h.domain.contains("\n    left-hub-stud-2 - stud") && !h.problem.contains("(:objects"));
        assert!(h.problem.contains("(t1 (add-three-nuts left-hub table-o))"));
        assert!(h.problem.contains("(:goal (and\n    (on nut-3 left-hub-stud-3)"));
        // The export's names read back to the scene's.
        let back = h.calls(&[("PICK-UP-NUT".into(), vec!["nut-2".into(), "table-o".into()])]).unwrap();
        assert_eq!(back[0], PrimitiveCall { primitive: Primitive::PickUpNut, target: "nut 2".into(), reference: "table".into() });
        assert!(matches!(h.calls(&[("least-nut".into(), vec![])]), Err(HddlError::UnknownAction { step: 1, .. })));
        assert!(matches!(h.calls(&[("screw".into(), vec!["nut-2".into()])]), Err(HddlError::Arity { found: 1, .. })));
        assert!(matches!(h.calls(&[("screw".into(), vec!["nut-9".into(), "table-o".into()])]), Err(HddlError::UnknownObject { .. })));
    }

    #[test]
    fn hang_and_unhang_are_guarded_by_the_hubs_studs_in_the_ipc_profile_only() {
        let (_, s) = session();
        let c = ObjectCatalog::mockup();
        let mut l = Learner::new(c.clone(), s.clone(), false);
        let call = |p, t: &str, r: &str| PrimitiveCall { primitive: p, target: t.into(), reference: r.into() };
        l.narrate(&call(Primitive::PickUpTire, "tire", "table")).unwrap();
        l.narrate(&call(Primitive::Hang, "tire", "left hub")).unwrap();
        l.group_last(2, "put on tire").unwrap();
        let network = [
            TaskNode { task: TaskRef::Primitive(Primitive::PickUpTire), args: vec!["tire".into(), "table".into()], children: vec![] },
            TaskNode { task: TaskRef::Primitive(Primitive::Hang), args: vec!["tire".into(), "right hub".into()], children: vec![] },
        ];
        let h = to_hddl(l.htn(), &c, &s, &network, None, &HddlOptions::default()).unwrap();
        assert_ipc_profile(&h.domain, &h.problem);
        assert!(h.domain.contains("      (t2 (studs-free ?hub-2))\n      (t3 (hang ?tire-0 ?hub-2))"), "{}", h.domain);
        assert!(
            h.domain.contains(":precondition (and (= ?h left-hub) (free left-hub-stud-1) (free left-hub-stud-2) (free left-hub-stud-3))")
        );
        assert_eq!(h.domain.matches("(:method g-studs-free-").count(), c.names_of_kind(ObjectKind::Hub).len());
        assert!(h.problem.contains("(t2 (studs-free right-hub))\n      (t3 (hang tire-o right-hub))"));
        let full = to_hddl(l.htn(), &c, &s, &network, None, &HddlOptions { profile: HddlProfile::Full, ..HddlOptions::default() }).unwrap();
        assert!(
            full.domain.contains(":universal-preconditions")
                && full.domain.contains("(forall (?s - stud) (imply (part-of ?s ?h) (free ?s)))")
        );
        assert!(!full.domain.contains("(:task studs-free") && !full.domain.contains("next-part"));
        assert!(full.problem.contains("(:objects") && full.problem.contains("(t2 (hang tire-o right-hub))"));
    }

    #[test]
    fn identifiers_are_hddl_names() {
        assert_eq!(ident("left hub stud 2", "o"), "left-hub-stud-2");
        assert_eq!(ident("Add 3 Nuts!", "task"), "add-3-nuts");
        assert_eq!(ident("3 nuts", "task"), "task-3-nuts");
        let mut n = Names::default();
        n.reserve("hang");
        assert_eq!(n.get("hang", "task"), "hang-task");
        assert_eq!(n.get("Hang", "task"), "hang-task3");
        assert_eq!(n.get("hang", "task"), "hang-task");
        assert_eq!(HddlProfile::parse("full"), Some(HddlProfile::Full));
        assert_eq!(HddlProfile::parse("IPC"), None);
    }
}
