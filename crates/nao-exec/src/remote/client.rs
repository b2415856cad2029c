//! The executor's side of the protocol.

use std::io::{BufRead, BufReader, BufWriter, Write};
use std::net::TcpStream;
use std::time::Duration;

use super::protocol::{Message, PROTOCOL};
use crate::exec::{ActionDispatch, ActionFeedback, Backend, BackendError, FeedbackStatus};

/// How reconnecting waits: `initial`, doubling up to `max`, at most
/// `attempts` tries per dispatch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Backoff {
    /// First wait.
    pub initial: Duration,
    /// Longest wait.
    pub max: Duration,
    /// Tries before a dispatch gives up with [`BackendError::Unavailable`].
    pub attempts: u32,
}

impl Default for Backoff {
    fn default() -> Backoff {
        Backoff {
            initial: Duration::from_millis(50),
            max: Duration::from_secs(2),
            attempts: 20,
        }
    }
}

struct Connection {
    reader: BufReader<TcpStream>,
    writer: BufWriter<TcpStream>,
}

/// A robot at a TCP address (see the module documentation).
pub struct RemoteBackend {
    address: String,
    backoff: Backoff,
    action_timeout: Option<Duration>,
    connection: Option<Connection>,
    robot_name: Option<String>,
    n_connects: usize,
}

impl RemoteBackend {
    /// A robot at `address` (`host:port`); connects on the first dispatch.
    pub fn new(address: impl Into<String>) -> RemoteBackend {
        RemoteBackend {
            address: address.into(),
            backoff: Backoff::default(),
            action_timeout: None,
            connection: None,
            robot_name: None,
            n_connects: 0,
        }
    }

    /// Uses `backoff` when (re)connecting.
    pub fn with_backoff(mut self, backoff: Backoff) -> RemoteBackend {
        self.backoff = backoff;
        self
    }

    /// An action that reports no end within `timeout` is failed-unknown.
    pub fn with_action_timeout(mut self, timeout: Duration) -> RemoteBackend {
        self.action_timeout = Some(timeout);
        self
    }

    /// The name the robot gave in its `hello`.
    pub fn robot_name(&self) -> Option<&str> {
        self.robot_name.as_deref()
    }

    /// How many connections were made so far (reconnects included).
    pub fn n_connects(&self) -> usize {
        self.n_connects
    }

    /// Asks the robot to reset its world.
    pub fn reset(&mut self) -> Result<(), BackendError> {
        // One connection for the request and its answer: checking it for
        // staleness in between would take a quick `ready` for an
        // unasked-for message and drop the connection it arrived on.
        let connection = self.connected()?;
        let reply = send(connection, &Message::Reset).and_then(|()| receive(connection));
        match reply {
            Ok(Message::Ready) => Ok(()),
            Ok(other) => Err(BackendError::Protocol(format!(
                "expected ready, got {other:?}"
            ))),
            Err(error) => Err(self.lost(error)),
        }
    }

    fn lost(&mut self, error: String) -> BackendError {
        self.connection = None;
        BackendError::Unavailable(error)
    }

    /// The open connection, connecting with backoff when there is none.
    fn connected(&mut self) -> Result<&mut Connection, BackendError> {
        if self.connection.as_ref().is_some_and(is_stale) {
            self.connection = None;
        }
        if self.connection.is_none() {
            let mut wait = self.backoff.initial;
            let mut last_error = String::new();
            for attempt in 0..self.backoff.attempts.max(1) {
                if attempt > 0 {
                    std::thread::sleep(wait);
                    wait = (wait * 2).min(self.backoff.max);
                }
                match self.open() {
                    Ok(connection) => {
                        self.connection = Some(connection);
                        self.n_connects += 1;
                        break;
                    }
                    Err(error) => last_error = error,
                }
            }
            if self.connection.is_none() {
                return Err(BackendError::Unavailable(format!(
                    "{}: {last_error} (gave up after {} attempts)",
                    self.address, self.backoff.attempts
                )));
            }
        }
        self.connection
            .as_mut()
            .ok_or_else(|| BackendError::Unavailable(self.address.clone()))
    }

    fn open(&mut self) -> Result<Connection, String> {
        let stream = TcpStream::connect(&self.address).map_err(|it| it.to_string())?;
        stream.set_nodelay(true).map_err(|it| it.to_string())?;
        stream
            .set_read_timeout(self.action_timeout)
            .map_err(|it| it.to_string())?;
        let reader = BufReader::new(stream.try_clone().map_err(|it| it.to_string())?);
        let mut connection = Connection {
            reader,
            writer: BufWriter::new(stream),
        };
        let hello = Message::Hello {
            protocol: PROTOCOL.to_owned(),
            robot: None,
        };
        send(&mut connection, &hello)?;
        match receive(&mut connection)? {
            Message::Hello { protocol, robot } if protocol == PROTOCOL => {
                self.robot_name = robot;
                Ok(connection)
            }
            Message::Hello { protocol, .. } => Err(format!(
                "the robot speaks `{protocol}`, expected `{PROTOCOL}`"
            )),
            other => Err(format!("expected hello, got {other:?}")),
        }
    }
}

impl Backend for RemoteBackend {
    fn dispatch(&mut self, dispatch: &ActionDispatch) -> Result<ActionFeedback, BackendError> {
        let message = Message::Dispatch {
            dispatch: dispatch.clone(),
        };
        // A connection that broke while idle shows up on the write (or as
        // an immediate end of stream): reconnect once, the action has not
        // started.
        let mut sent = false;
        for _ in 0..2 {
            let connection = self.connected()?;
            if send(connection, &message).is_ok() {
                sent = true;
                break;
            }
            self.connection = None;
        }
        if !sent {
            return Err(BackendError::Unavailable(format!(
                "{}: the connection breaks on every write",
                self.address
            )));
        }
        let unknown = ActionFeedback::new(dispatch.action_id, FeedbackStatus::FailedUnknown);
        loop {
            let Some(connection) = self.connection.as_mut() else {
                return Ok(unknown);
            };
            match receive(connection) {
                Ok(Message::Feedback { feedback }) if feedback.action_id == dispatch.action_id => {
                    if feedback.status.is_final() {
                        return Ok(feedback);
                    }
                }
                // Feedback for an older action (answered after we gave up
                // on it) is stale.
                Ok(Message::Feedback { .. }) => {}
                Ok(Message::Error { message }) => {
                    return Err(BackendError::Protocol(format!("the robot says: {message}")))
                }
                Ok(other) => {
                    return Err(BackendError::Protocol(format!(
                        "expected feedback, got {other:?}"
                    )))
                }
                // Lost after the dispatch went out: the action may have run.
                // The next dispatch reconnects.
                Err(_) => {
                    self.connection = None;
                    return Ok(unknown);
                }
            }
        }
    }
}

/// Whether the robot spoke or hung up while nothing was asked of it: it
/// closes a connection that stayed idle too long (saying so first), and a
/// request sent on such a connection would read that instead of its answer.
fn is_stale(connection: &Connection) -> bool {
    if !connection.reader.buffer().is_empty() {
        return true;
    }
    let stream = connection.reader.get_ref();
    if stream.set_nonblocking(true).is_err() {
        return false;
    }
    let mut byte = [0u8; 1];
    let res = match stream.peek(&mut byte) {
        // Something unasked for, or the end of the stream.
        Ok(_) => true,
        Err(err) => err.kind() != std::io::ErrorKind::WouldBlock,
    };
    // A socket left non-blocking would fail the next read at once.
    if stream.set_nonblocking(false).is_err() {
        return true;
    }
    res
}

fn send(connection: &mut Connection, message: &Message) -> Result<(), String> {
    connection
        .writer
        .write_all(message.to_line().as_bytes())
        .and_then(|()| connection.writer.flush())
        .map_err(|it| it.to_string())
}

fn receive(connection: &mut Connection) -> Result<Message, String> {
    let mut line = String::new();
    match connection.reader.read_line(&mut line) {
        Ok(0) => Err("the robot closed the connection".to_owned()),
        Ok(_) => Message::from_line(&line),
        Err(error) => Err(error.to_string()),
    }
}
