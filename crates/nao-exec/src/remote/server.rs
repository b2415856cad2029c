//! The robot's side of the protocol: serves one [`Backend`] to one
//! executor connection at a time. The backend (the robot's world) outlives
//! connections, so an executor that reconnects finds the robot as it left
//! it.

use std::io::{BufRead, BufReader, BufWriter, Write};
use std::net::{TcpListener, TcpStream};

use super::protocol::{Message, PROTOCOL};
use crate::exec::{ActionFeedback, Backend, FeedbackStatus};

/// How the server behaves.
#[derive(Debug, Clone, Default)]
pub struct ServeOptions {
    /// The name sent in `hello`.
    pub robot_name: String,
    /// Stop after this many connections (for tests); `None` serves forever.
    pub max_connections: Option<usize>,
}

/// Serves `backend` on `listener`. `reset` rebuilds the world when an
/// executor asks. A backend error while an action runs closes the
/// connection without a final feedback: to the executor that is a robot
/// lost mid-action.
pub fn serve<B: Backend>(
    listener: &TcpListener,
    backend: &mut B,
    reset: &mut dyn FnMut(&mut B),
    options: &ServeOptions,
) -> std::io::Result<()> {
    for (connection_idx, stream) in listener.incoming().enumerate() {
        let stream = stream?;
        // A broken connection ends that session only.
        let _ = session(stream, backend, reset, options);
        if options
            .max_connections
            .is_some_and(|max| connection_idx + 1 >= max)
        {
            break;
        }
    }
    Ok(())
}

fn session<B: Backend>(
    stream: TcpStream,
    backend: &mut B,
    reset: &mut dyn FnMut(&mut B),
    options: &ServeOptions,
) -> std::io::Result<()> {
    stream.set_nodelay(true)?;
    let mut reader = BufReader::new(stream.try_clone()?);
    let mut writer = BufWriter::new(stream);
    let send = |writer: &mut BufWriter<TcpStream>, message: &Message| {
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
    let mut line = String::new();
    loop {
        line.clear();
        if reader.read_line(&mut line)? == 0 {
            return Ok(());
        }
        let reply = match Message::from_line(&line) {
            Ok(Message::Hello { protocol, .. }) if protocol == PROTOCOL => continue,
            Ok(Message::Hello { protocol, .. }) => Message::Error {
                message: format!("unsupported protocol `{protocol}`, expected `{PROTOCOL}`"),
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
                message: format!("unexpected message {other:?}"),
            },
            Err(error) => Message::Error {
                message: format!("invalid message: {error}"),
            },
        };
        send(&mut writer, &reply)?;
    }
}
