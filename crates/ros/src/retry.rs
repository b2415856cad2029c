//! Exponential backoff between attempts to reach the master or the
//! knowledge base: quick retries for a blip, a slow steady pace for a
//! peer that stays down, never a busy loop.

use std::time::Duration;

/// The delays before successive attempts: `first`, doubled each time up to
/// `max`.
#[derive(Debug, Clone)]
pub struct Backoff {
    first: Duration,
    max: Duration,
    next: Duration,
    attempts: u32,
}

impl Backoff {
    /// Delays from `first` doubling up to `max`.
    pub fn new(first: Duration, max: Duration) -> Backoff {
        Backoff {
            first,
            max,
            next: first,
            attempts: 0,
        }
    }

    /// The delay before the next attempt.
    pub(crate) fn next_delay(&mut self) -> Duration {
        let res = self.next;
        self.next = (self.next * 2).min(self.max);
        self.attempts += 1;
        res
    }

    /// How many delays were handed out since the last reset.
    pub fn attempts(&self) -> u32 {
        self.attempts
    }

    /// Back to the first delay, after a success.
    pub fn reset(&mut self) {
        self.next = self.first;
        self.attempts = 0;
    }
}
