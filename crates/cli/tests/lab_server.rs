//! `illum lab` as a process: it serves its root on loopback, refuses what is not its own files,
//! caps requests, and says how to build the lab when the root is empty.

use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::path::PathBuf;
use std::process::{Child, Command, Stdio};

struct Server {
    child: Child,
    port: u16,
}

impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn root(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("illum-lab-server-{name}-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("pkg")).unwrap();
    std::fs::write(dir.join("index.html"), "<!doctype html><title>lab</title>").unwrap();
    std::fs::write(dir.join("pkg/illum_lab_bg.wasm"), b"\0asm\x01\0\0\0").unwrap();
    dir
}

fn start(root: &PathBuf) -> Server {
    let mut child = Command::new(env!("CARGO_BIN_EXE_illum"))
        .args(["lab", "--port", "0", "--root"])
        .arg(root)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut line = String::new();
    BufReader::new(child.stdout.take().unwrap()).read_line(&mut line).unwrap();
    let port = line
        .split("http://127.0.0.1:")
        .nth(1)
        .and_then(|rest| rest.split('/').next())
        .and_then(|p| p.parse().ok())
        .unwrap_or_else(|| panic!("no loopback address in {line:?}"));
    Server { child, port }
}

/// Sends `request` as it is and returns the status line and the whole answer.
fn raw(server: &Server, request: &[u8]) -> (String, String) {
    let mut s = TcpStream::connect(("127.0.0.1", server.port)).unwrap();
    s.write_all(request).unwrap();
    s.shutdown(std::net::Shutdown::Write).unwrap();
    let mut answer = Vec::new();
    s.read_to_end(&mut answer).unwrap();
    let answer = String::from_utf8_lossy(&answer).into_owned();
    (answer.lines().next().unwrap_or("").to_owned(), answer)
}

#[test]
fn serves_its_files_with_their_types_and_refuses_the_rest() {
    let dir = root("serve");
    std::fs::write(dir.parent().unwrap().join(format!("outside-{}.txt", std::process::id())), "secret").unwrap();
    let server = start(&dir);
    let (status, answer) = raw(&server, b"GET / HTTP/1.1\r\nHost: x\r\n\r\n");
    assert_eq!(status, "HTTP/1.1 200 OK");
    assert!(answer.contains("Content-Type: text/html") && answer.ends_with("<title>lab</title>"), "{answer}");
    let (status, answer) = raw(&server, b"HEAD /pkg/illum_lab_bg.wasm HTTP/1.1\r\n\r\n");
    assert_eq!(status, "HTTP/1.1 200 OK");
    assert!(answer.contains("Content-Type: application/wasm") && answer.ends_with("\r\n\r\n"), "{answer}");
    let outside = format!("/../outside-{}.txt", std::process::id());
    let encoded = format!("/%2e%2e/outside-{}.txt", std::process::id());
    for path in [outside.as_str(), encoded.as_str(), "/pkg/..%2f..%2fx", "/.git/config"] {
        let (status, answer) = raw(&server, format!("GET {path} HTTP/1.1\r\n\r\n").as_bytes());
        assert_eq!(status, "HTTP/1.1 403 Forbidden", "{path}");
        assert!(!answer.contains("secret"));
    }
    assert_eq!(raw(&server, b"GET /missing HTTP/1.1\r\n\r\n").0, "HTTP/1.1 404 Not Found");
    assert_eq!(raw(&server, b"DELETE / HTTP/1.1\r\n\r\n").0, "HTTP/1.1 405 Method Not Allowed");
    assert_eq!(raw(&server, b"GET / HTTP/1.1\r\nContent-Length: 4\r\n\r\nbody").0, "HTTP/1.1 413 Content Too Large");
    let huge = format!("GET / HTTP/1.1\r\nX: {}\r\n\r\n", "a".repeat(10_000));
    assert_eq!(raw(&server, huge.as_bytes()).0, "HTTP/1.1 431 Request Header Fields Too Large");
    assert_eq!(raw(&server, b"garbage\r\n\r\n").0, "HTTP/1.1 400 Bad Request");
    drop(server);
    let _ = std::fs::remove_dir_all(&dir);
    let _ = std::fs::remove_file(dir.parent().unwrap().join(format!("outside-{}.txt", std::process::id())));
}

#[test]
fn an_unbuilt_root_is_an_error_that_says_how_to_build_it() {
    let dir = std::env::temp_dir().join(format!("illum-lab-server-empty-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out =
        Command::new(env!("CARGO_BIN_EXE_illum")).args(["lab", "--port", "0", "--root"]).arg(&dir).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("no built lab here") && err.contains("scripts/build-lab.sh"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}
