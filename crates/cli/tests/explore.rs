//! `jaggies explore` as a user starts it: the URL on standard output, the loopback address by
//! default, a warning for any other, and the API's messages the same as the command line's.

use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::process::{Child, Command, Stdio};

/// A running `jaggies explore`, killed when dropped.
struct Server {
    child: Child,
    url: String,
}

impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn explore(args: &[&str]) -> (Server, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_jaggies"))
        .arg("explore")
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut first = String::new();
    BufReader::new(child.stdout.take().unwrap()).read_line(&mut first).unwrap();
    let url =
        first.trim().strip_prefix("jaggies explorer: ").unwrap_or_else(|| panic!("no URL in '{first}'")).to_string();
    // Whatever was said on standard error before the URL (the warnings).
    let mut stderr = child.stderr.take().unwrap();
    let warning = std::thread::spawn(move || {
        let mut text = String::new();
        let _ = BufReader::new(&mut stderr).read_line(&mut text);
        text
    });
    let server = Server { child, url };
    let warning = if args.contains(&"--host") { warning.join().unwrap() } else { String::new() };
    (server, warning)
}

fn post(url: &str, path: &str, body: &str) -> (u16, serde_json::Value) {
    let address = url.trim_start_matches("http://").trim_end_matches('/');
    let mut stream = TcpStream::connect(address).unwrap();
    write!(
        stream,
        "POST {path} HTTP/1.1\r\nHost: {address}\r\nContent-Type: application/json\r\nContent-Length: {}\r\nConnection: close\r\n\r\n{body}",
        body.len()
    )
    .unwrap();
    let mut answer = String::new();
    stream.read_to_string(&mut answer).unwrap();
    let status = answer.split_whitespace().nth(1).unwrap().parse().unwrap();
    let body = answer.split("\r\n\r\n").nth(1).unwrap();
    (status, serde_json::from_str(body).unwrap())
}

#[test]
fn the_server_listens_on_loopback_and_prints_its_url() {
    let (server, _) = explore(&["--port", "0"]);
    assert!(server.url.starts_with("http://127.0.0.1:"), "{}", server.url);
    let (status, answer) = post(&server.url, "/api/discrepancy", r#"{"points": [[0.25, 0.25], [0.75, 0.75]]}"#);
    assert_eq!(status, 200);
    // The value the command line prints for the same set.
    let cli = Command::new(env!("CARGO_BIN_EXE_jaggies"))
        .args(["discrepancy", "--json"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .and_then(|mut c| {
            c.stdin.take().unwrap().write_all(b"0.25 0.25\n0.75 0.75\n")?;
            c.wait_with_output()
        })
        .unwrap();
    let expected: serde_json::Value = serde_json::from_slice(&cli.stdout).unwrap();
    assert_eq!(answer["halfplane"]["exact"], expected["exact"]);
    assert_eq!(answer["halfplane"]["witness"], expected["witness"]);
}

#[test]
fn another_host_gets_a_warning() {
    let (_server, warning) = explore(&["--port", "0", "--host", "0.0.0.0"]);
    assert!(warning.contains("warning: serving on 0.0.0.0, not the loopback address"), "{warning}");
}

#[test]
fn a_busy_port_is_refused_with_exit_code_2() {
    let (server, _) = explore(&["--port", "0"]);
    let port = server.url.rsplit(':').next().unwrap().trim_end_matches('/').to_string();
    let second = Command::new(env!("CARGO_BIN_EXE_jaggies")).args(["explore", "--port", &port]).output().unwrap();
    assert_eq!(second.status.code(), Some(2));
    let message = String::from_utf8(second.stderr).unwrap();
    assert!(
        message.contains(&format!("cannot listen on 127.0.0.1:{port}")) && message.contains("0 picks a free one"),
        "{message}"
    );
}

/// An import with a bad line gets the message `jaggies discrepancy` gives for the same file.
#[test]
fn an_import_error_is_the_command_lines_message() {
    let (server, _) = explore(&["--port", "0"]);
    let dir = std::env::temp_dir().join(format!("jaggies-explore-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for (name, text) in [
        ("outside.txt", "0.5 0.5\n1.5 0.2\n"),
        ("three.txt", "# a comment\n0.1 0.2 0.3\n"),
        ("word.txt", "x,y\n0.5,zero\n"),
        ("empty.txt", "# nothing here\n"),
    ] {
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        let cli = Command::new(env!("CARGO_BIN_EXE_jaggies")).arg("discrepancy").arg(&path).output().unwrap();
        assert_eq!(cli.status.code(), Some(2));
        let cli_message = String::from_utf8(cli.stderr).unwrap();
        let cli_message =
            cli_message.trim().strip_prefix("jaggies: ").unwrap().replacen(&path.display().to_string(), name, 1);
        let body = serde_json::json!({ "text": text, "name": name }).to_string();
        let (status, answer) = post(&server.url, "/api/parse", &body);
        assert_eq!(status, 400);
        assert_eq!(answer["error"], cli_message, "{name}");
    }
}
