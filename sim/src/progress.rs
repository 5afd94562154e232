//! Progress of long work, reported to a callback that the caller renders (a progress bar at
//! the command line, nothing in tests); the libraries print nothing themselves.

/// How far a long piece of work has come.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Progress {
    /// What is being done, e.g. `executing episodes`.
    pub stage: String,
    /// Units done so far.
    pub done: usize,
    /// Units in all.
    pub total: usize,
}

impl Progress {
    /// `done` of `total` units of `stage`.
    pub fn new(stage: &str, done: usize, total: usize) -> Progress {
        Progress { stage: stage.to_string(), done, total }
    }
}

/// Where long work reports its progress (called from worker threads).
pub type ProgressFn<'a> = &'a (dyn Fn(&Progress) + Sync);

/// A progress report nobody watches.
pub fn quiet(_: &Progress) {}

/// Counts finished units of one stage across threads and reports each to a [`ProgressFn`].
pub struct Counter<'a> {
    stage: &'a str,
    total: usize,
    done: std::sync::atomic::AtomicUsize,
    report: ProgressFn<'a>,
}

impl<'a> Counter<'a> {
    /// A counter of `total` units of `stage`; reports 0 done at once.
    pub fn new(stage: &'a str, total: usize, report: ProgressFn<'a>) -> Counter<'a> {
        report(&Progress::new(stage, 0, total));
        Counter { stage, total, done: std::sync::atomic::AtomicUsize::new(0), report }
    }

    /// One more unit done.
    pub fn inc(&self) {
        let done = self.done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
        (self.report)(&Progress::new(self.stage, done, self.total));
    }
}
