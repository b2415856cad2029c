//! The robot's side of the protocol: serves one [`Backend`] to one
//! executor connection at a time. The backend (the robot's world) outlives
//! connections, so an executor that reconnects finds the robot as it left
//! it.
//!
//! A robot has one body, so one executor drives it at a time; the others
//! are told it is busy and disconnected rather than left waiting. A session
//! runs on its own thread so the listener can keep answering, a client
//! quiet for longer than the idle timeout is disconnected, and no line may
//! be longer than [`MAX_LINE_BYTES`].

use std::io::{BufRead, BufReader, BufWriter, Read, Write};
use std::net::{Shutdown, TcpListener, TcpStream};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Mutex;
use std::time::Duration;

use super::protocol::{Message, PROTOCOL};
use crate::exec::{ActionFeedback, Backend, FeedbackStatus};

/// The longest line accepted (1 MiB): a dispatch is a few hundred bytes,
/// so a longer line is a client gone wrong, and buffering it is memory
/// for nothing.
pub const MAX_LINE_BYTES: usize = 1 << 20;

/// At most this much of a bad line is quoted back in an error reply.
const QUOTE_BYTES: usize = 80;

/// How the server behaves.
#[derive(Debug, Clone, Default)]
pub struct ServeOptions {
    /// The name sent in `hello`.
    pub robot_name: String,
    /// Stop after this many sessions (for tests); `None` serves forever.
    /// Connections turned away as busy do not count.
    pub max_connections: Option<usize>,
}

/// Serves `backend` on `listener`. `reset` rebuilds the world when an
/// executor asks. A backend error while an action runs closes the
/// connection without a final feedback: to the executor that is a robot
/// lost mid-action. A client may stay idle forever (see [`serve_with`]).
pub fn serve<B: Backend + Send>(
    listener: &TcpListener,
    backend: &mut B,
    reset: &mut (dyn FnMut(&mut B) + Send),
    options: &ServeOptions,
) -> std::io::Result<()> {
    serve_with(listener, backend, reset, options, None)
}

/// [`serve`], disconnecting a client that sends nothing for `idle_timeout`
/// (`None`: never), so a client that went quiet frees the robot.
pub fn serve_with<B: Backend + Send>(
    listener: &TcpListener,
    backend: &mut B,
    reset: &mut (dyn FnMut(&mut B) + Send),
    options: &ServeOptions,
    idle_timeout: Option<Duration>,
) -> std::io::Result<()> {
    let robot = Mutex::new((backend, reset));
    let busy = AtomicBool::new(false);
    std::thread::scope(|scope| {
        let mut n_sessions = 0;
        for stream in listener.incoming() {
            // A connection that failed before it was accepted is the
            // client's loss, not the server's.
            let Ok(stream) = stream else { continue };
            if busy.swap(true, Ordering::AcqRel) {
                turn_away(stream);
                continue;
            }
            n_sessions += 1;
            let (robot, busy) = (&robot, &busy);
            scope.spawn(move || {
                {
                    // A session that panicked left the robot as it was.
                    let mut guard = robot.lock().unwrap_or_else(|it| it.into_inner());
                    let (backend, reset) = &mut *guard;
                    // A broken connection ends that session only.
                    let _ = session(&stream, &mut **backend, &mut **reset, options, idle_timeout);
                }
                // Free before the socket closes, so an executor that
                // reconnects as soon as it sees the close is not turned away.
                busy.store(false, Ordering::Release);
                close_gracefully(&stream);
            });
            if options.max_connections.is_some_and(|max| n_sessions >= max) {
                break;
            }
        }
    });
    Ok(())
}

/// Tells a second client the robot is taken, and closes.
fn turn_away(stream: TcpStream) {
    let _ = stream.set_write_timeout(Some(Duration::from_secs(1)));
    let message = Message::Error {
        message: "busy: another executor is connected to this robot; try again later".into(),
    };
    let mut writer = &stream;
    let _ = writer.write_all(message.to_line().as_bytes());
    close_gracefully(&stream);
}

/// Shuts the sending side and reads what the client still sends for a
/// moment, so the reply already sent is not lost to a reset (closing with
/// unread input makes TCP reset the connection).
fn close_gracefully(stream: &TcpStream) {
    let _ = stream.shutdown(Shutdown::Write);
    let _ = stream.set_read_timeout(Some(Duration::from_millis(200)));
    let mut sink = [0u8; 8192];
    let mut reader = stream;
    let mut n_drained = 0usize;
    while n_drained < 16 * MAX_LINE_BYTES {
        match reader.read(&mut sink) {
            Ok(0) | Err(_) => break,
            Ok(n) => n_drained += n,
        }
    }
}

/// One line read from a client.
enum Line {
    Text(String),
    End,
    TooLong,
    NotUtf8,
    Idle,
}

fn read_line(reader: &mut impl BufRead, buffer: &mut Vec<u8>) -> std::io::Result<Line> {
    buffer.clear();
    let limit = u64::try_from(MAX_LINE_BYTES).unwrap_or(u64::MAX) + 1;
    match reader.take(limit).read_until(b'\n', buffer) {
        Ok(0) => return Ok(Line::End),
        Ok(_) => {}
        Err(err)
            if matches!(
                err.kind(),
                std::io::ErrorKind::WouldBlock | std::io::ErrorKind::TimedOut
            ) =>
        {
            return Ok(Line::Idle)
        }
        Err(err) => return Err(err),
    }
    let newline = usize::from(buffer.last() == Some(&b'\n'));
    if buffer.len() - newline > MAX_LINE_BYTES {
        return Ok(Line::TooLong);
    }
    match String::from_utf8(std::mem::take(buffer)) {
        Ok(text) => Ok(Line::Text(text)),
        Err(_) => Ok(Line::NotUtf8),
    }
}

fn session<B: Backend>(
    stream: &TcpStream,
    backend: &mut B,
    reset: &mut dyn FnMut(&mut B),
    options: &ServeOptions,
    idle_timeout: Option<Duration>,
) -> std::io::Result<()> {
    stream.set_nodelay(true)?;
    stream.set_read_timeout(idle_timeout)?;
    let mut reader = BufReader::new(stream);
    let mut writer = BufWriter::new(stream);
    let send = |writer: &mut BufWriter<&TcpStream>, message: &Message| {
        writer.write_all(message.to_line().as_bytes())?;
        writer.flush()
    };
    send(
        &mut writer,
        &Message::Hello {
            protocol: PROTOCOL.to_owned(),
            robot: Some(options.robot_name.clone()),
        },
    )?;
    let mut buffer = Vec::new();
    loop {
        let line = match read_line(&mut reader, &mut buffer)? {
            Line::Text(line) => line,
            Line::End => return Ok(()),
            Line::TooLong => {
                let message = format!(
                    "line longer than {MAX_LINE_BYTES} bytes (1 MiB); closing the connection"
                );
                send(&mut writer, &Message::Error { message })?;
                return Ok(());
            }
            Line::Idle => {
                let seconds = idle_timeout.map_or(0.0, |it| it.as_secs_f64());
                let message = format!("no message for {seconds} s; closing the connection");
                send(&mut writer, &Message::Error { message })?;
                return Ok(());
            }
            Line::NotUtf8 => {
                let message = "invalid message: the line is not UTF-8".to_owned();
                send(&mut writer, &Message::Error { message })?;
                continue;
            }
        };
        let reply = match Message::from_line(&line) {
            Ok(Message::Hello { protocol, .. }) if protocol == PROTOCOL => continue,
            Ok(Message::Hello { protocol, .. }) => Message::Error {
                message: format!(
                    "unsupported protocol `{}`, expected `{PROTOCOL}`",
                    shorten(&protocol, QUOTE_BYTES)
                ),
            },
            Ok(Message::Dispatch { dispatch }) => {
                let enabled = ActionFeedback::new(dispatch.action_id, FeedbackStatus::Enabled);
                send(&mut writer, &Message::Feedback { feedback: enabled })?;
                match backend.dispatch(&dispatch) {
                    Ok(feedback) => Message::Feedback { feedback },
                    // The robot is gone mid-action.
                    Err(_) => return Ok(()),
                }
            }
            Ok(Message::Reset) => {
                reset(backend);
                Message::Ready
            }
            Ok(other) => Message::Error {
                message: format!(
                    "unexpected message `{}` (an executor sends hello, dispatch or reset)",
                    kind(&other)
                ),
            },
            // The parser's message may quote the input (an unknown `type`,
            // say), and the input may be a megabyte.
            Err(error) => Message::Error {
                message: format!("invalid message: {}", shorten(&error, 2 * QUOTE_BYTES)),
            },
        };
        send(&mut writer, &reply)?;
    }
}

fn kind(message: &Message) -> &'static str {
    match message {
        Message::Hello { .. } => "hello",
        Message::Dispatch { .. } => "dispatch",
        Message::Feedback { .. } => "feedback",
        Message::Reset => "reset",
        Message::Ready => "ready",
        Message::Error { .. } => "error",
    }
}

/// `text`, or its first `max_bytes` (on a character boundary) with how
/// long it was.
fn shorten(text: &str, max_bytes: usize) -> String {
    if text.len() <= max_bytes {
        return text.to_owned();
    }
    let mut end = max_bytes;
    while !text.is_char_boundary(end) {
        end -= 1;
    }
    format!("{}... ({} bytes in all)", &text[..end], text.len())
}
