//! Work run off the interpreter's thread with the GIL released, while the
//! calling thread polls for Python's signals: Ctrl-C sets the work's cancel
//! flag (the planner's `Config::cancel`, which its engines and grounder
//! poll) and raises `KeyboardInterrupt` at once.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc;
use std::sync::Arc;
use std::time::Duration;

use pyo3::prelude::*;

/// How often the waiting thread takes the GIL back to run signal handlers:
/// short enough that Ctrl-C feels immediate, long enough to cost nothing.
const SIGNAL_POLL: Duration = Duration::from_millis(50);

/// What became of the work.
pub enum Finished<T> {
    Done(T),
    /// The work panicked; the message, for an internal error.
    Panicked(String),
}

/// Runs `work` on its own thread and waits for it without holding the GIL.
/// A signal handler that raises (Ctrl-C's `KeyboardInterrupt`) cancels the
/// work and returns its error; the thread is not waited for, it stops at
/// its next poll of `cancel` and its result is dropped.
pub fn run<T: Send + 'static>(
    py: Python<'_>,
    cancel: &Arc<AtomicBool>,
    work: impl FnOnce() -> T + Send + 'static,
) -> PyResult<Finished<T>> {
    let (sender, mut receiver) = mpsc::channel();
    std::thread::Builder::new()
        .name("pddl-refine".to_owned())
        .spawn(move || {
            let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(work));
            let _ = sender.send(result);
        })
        .map_err(|err| {
            pyo3::exceptions::PyRuntimeError::new_err(format!("cannot start a thread: {err}"))
        })?;
    loop {
        // The receiver is not `Sync`, so it travels into the released
        // section and back instead of being borrowed.
        let (back, received) = py.detach(move || {
            let received = receiver.recv_timeout(SIGNAL_POLL);
            (receiver, received)
        });
        receiver = back;
        match received {
            Ok(Ok(value)) => return Ok(Finished::Done(value)),
            Ok(Err(panic)) => return Ok(Finished::Panicked(panic_message(&panic))),
            Err(mpsc::RecvTimeoutError::Disconnected) => {
                return Ok(Finished::Panicked("the worker thread vanished".to_owned()))
            }
            Err(mpsc::RecvTimeoutError::Timeout) => {}
        }
        if let Err(raised) = py.check_signals() {
            cancel.store(true, Ordering::Relaxed);
            return Err(raised);
        }
    }
}

fn panic_message(panic: &Box<dyn std::any::Any + Send>) -> String {
    if let Some(text) = panic.downcast_ref::<&str>() {
        (*text).to_owned()
    } else if let Some(text) = panic.downcast_ref::<String>() {
        text.clone()
    } else {
        "a panic without a message".to_owned()
    }
}
