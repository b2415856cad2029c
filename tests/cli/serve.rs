//! `nao serve` over real TCP on loopback: long lines, bad input, idle
//! clients and a second client while one is connected.

use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::process::{Child, Command, Stdio};
use std::time::Duration;

/// A server on a free port, killed when dropped.
struct Server {
    child: Child,
    address: String,
}

impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn start(extra: &[&str]) -> Server {
    let mut child = Command::new(env!("CARGO_BIN_EXE_pddl-refine"))
        .args(["nao", "serve", "--port", "0"])
        .args(extra)
        .stderr(Stdio::piped())
        .stdout(Stdio::null())
        .spawn()
        .expect("the binary runs");
    let mut first = String::new();
    BufReader::new(child.stderr.take().unwrap())
        .read_line(&mut first)
        .unwrap();
    // "serving the simulated NAO on 127.0.0.1:PORT (protocol ...)"
    let address = first
        .split_whitespace()
        .find(|it| it.starts_with("127.0.0.1:"))
        .unwrap_or_else(|| panic!("no address in {first:?}"))
        .to_owned();
    Server { child, address }
}

/// A client whose reads give up after a generous while, so a server
/// that never answers fails the test instead of hanging it.
fn connect(server: &Server) -> BufReader<TcpStream> {
    let stream = TcpStream::connect(&server.address).unwrap();
    stream
        .set_read_timeout(Some(Duration::from_secs(30)))
        .unwrap();
    BufReader::new(stream)
}

fn line(client: &mut BufReader<TcpStream>) -> String {
    let mut res = String::new();
    client.read_line(&mut res).unwrap();
    res
}

fn send(client: &mut BufReader<TcpStream>, bytes: &[u8]) {
    client.get_mut().write_all(bytes).unwrap();
}

/// Reads to the end: the server closed the connection (a timeout panics).
fn assert_closed(client: &mut BufReader<TcpStream>) {
    let mut rest = Vec::new();
    client.read_to_end(&mut rest).unwrap();
    assert!(rest.is_empty(), "{}", String::from_utf8_lossy(&rest));
}

#[test]
fn a_line_over_one_mebibyte_is_refused_and_the_connection_closed() {
    let server = start(&[]);
    let mut client = connect(&server);
    assert!(line(&mut client).contains("\"type\":\"hello\""));
    let writer = client.get_ref().try_clone().unwrap();
    // Written from another thread: the server stops reading at the cap, so
    // a blocking write of the whole line here could wait forever.
    let flood = std::thread::spawn(move || {
        let mut writer = writer;
        let chunk = vec![b'x'; 64 * 1024];
        for _ in 0..(8 * 16) {
            if writer.write_all(&chunk).is_err() {
                break;
            }
        }
    });
    let reply = line(&mut client);
    assert!(reply.len() < 200, "{} bytes", reply.len());
    assert!(
        reply.contains("line longer than 1048576 bytes (1 MiB); closing the connection"),
        "{reply}"
    );
    flood.join().unwrap();
    // The connection is closed; the next client is served.
    let mut next = connect(&server);
    assert!(line(&mut next).contains("\"type\":\"hello\""));
}

#[test]
fn a_bad_line_is_quoted_only_in_part() {
    let server = start(&[]);
    let mut client = connect(&server);
    line(&mut client);
    let long_name = "y".repeat(500_000);
    send(
        &mut client,
        format!("{{\"type\":\"{long_name}\"}}\n").as_bytes(),
    );
    let reply = line(&mut client);
    assert!(
        reply.len() < 400,
        "{} bytes: {}",
        reply.len(),
        &reply[..400]
    );
    assert!(
        reply.contains("invalid message: unknown variant `yyyy"),
        "{reply}"
    );
    assert!(reply.contains("bytes in all)"), "{reply}");
    send(
        &mut client,
        format!("{{\"type\":\"hello\",\"protocol\":\"{long_name}\"}}\n").as_bytes(),
    );
    let reply = line(&mut client);
    assert!(reply.len() < 400, "{} bytes", reply.len());
    assert!(reply.contains("unsupported protocol `yyy"), "{reply}");
    // Not UTF-8: an error, and the session goes on.
    send(&mut client, b"\xff\xfe\n");
    assert!(line(&mut client).contains("not UTF-8"));
    send(&mut client, b"{\"type\":\"reset\"}\n");
    assert!(line(&mut client).contains("\"type\":\"ready\""));
}

#[test]
fn an_idle_client_neither_blocks_the_others_nor_stays_forever() {
    let server = start(&["--idle-timeout", "2"]);
    let mut idle = connect(&server);
    assert!(line(&mut idle).contains("\"type\":\"hello\""));
    // A second client gets an answer at once: the robot is busy.
    let mut second = connect(&server);
    let reply = line(&mut second);
    assert!(
        reply.contains("busy: another executor is connected"),
        "{reply}"
    );
    assert_closed(&mut second);
    // The idle one is told why and disconnected...
    let reply = line(&mut idle);
    assert!(
        reply.contains("no message for 2 s; closing the connection"),
        "{reply}"
    );
    assert_closed(&mut idle);
    // ...which frees the robot.
    let mut third = connect(&server);
    assert!(line(&mut third).contains("\"type\":\"hello\""));
}

#[test]
fn bad_idle_timeouts_are_usage_errors() {
    let run = crate::run(&["nao", "serve", "--port", "0", "--idle-timeout", "nan"]);
    assert_eq!(run.code, 2, "{}", run.stderr);
    assert_eq!(
        run.stderr,
        "error: --idle-timeout must be a number of seconds, 0 or more, found NaN\n"
    );
    for value in ["-1", "soon"] {
        let run = crate::run(&["nao", "serve", "--port", "0", "--idle-timeout", value]);
        assert_eq!(run.code, 2, "{value}: {}", run.stderr);
    }
}

#[test]
fn an_executor_that_was_idle_too_long_reconnects_without_losing_a_request() {
    let server = start(&["--idle-timeout", "1"]);
    let mut remote = nao_exec::remote::RemoteBackend::new(server.address.clone());
    remote.reset().unwrap();
    // Past the idle timeout the server has said so and closed; the next
    // request must not read that farewell as its answer.
    // Four times the timeout, so that a loaded machine has said farewell
    // before the request (one sent just as the server gives up still reads
    // the farewell: a known race, see the issue note).
    std::thread::sleep(Duration::from_millis(4000));
    remote.reset().unwrap();
    assert_eq!(remote.n_connects(), 2);
}
