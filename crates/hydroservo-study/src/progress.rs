//! How a long study reports its progress: the command line draws a bar,
//! Python and tests draw nothing.

/// A counter of finished tasks with a message, shared by worker threads.
pub trait Progress: Sync {
    /// `total` tasks are to come; `what` names them.
    fn start(&self, _total: u64, _what: &str) {}
    /// One more task is done.
    fn advance(&self) {}
    /// What the study is doing now.
    fn message(&self, _message: &str) {}
    /// The study is done: the counter goes away.
    fn finish(&self) {}
    /// A legal but suspicious input, said before the work starts.
    fn warn(&self, _warning: &str) {}
}

/// Reports nothing.
#[derive(Debug, Clone, Copy, Default)]
pub struct Silent;

impl Progress for Silent {}
