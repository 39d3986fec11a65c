//! `illum lab` as a process: it serves the lab built into it, or a folder, on loopback, refuses
//! what is not its own files, caps requests, and says how to get the lab when it has none.

use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::path::{Path, PathBuf};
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
    std::fs::create_dir_all(dir.join("scenes")).unwrap();
    std::fs::write(dir.join("index.html"), "<!doctype html><title>lab</title>").unwrap();
    std::fs::write(dir.join("illum_lab.wasm"), b"\0asm\x01\0\0\0").unwrap();
    dir
}

fn start(root: &Path) -> Server {
    start_with(&["--root".as_ref(), root.as_os_str()])
}

/// `illum lab --port 0 ARGS`, once it has printed its address.
fn start_with(args: &[&std::ffi::OsStr]) -> Server {
    let mut child = Command::new(env!("CARGO_BIN_EXE_illum"))
        .args(["lab", "--port", "0"])
        .args(args)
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
    let (status, answer) = raw(&server, b"GET / HTTP/1.1\r\nHost: localhost\r\n\r\n");
    assert_eq!(status, "HTTP/1.1 200 OK");
    assert!(answer.contains("Content-Type: text/html") && answer.ends_with("<title>lab</title>"), "{answer}");
    let (status, answer) = raw(&server, b"HEAD /illum_lab.wasm HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n");
    assert_eq!(status, "HTTP/1.1 200 OK");
    assert!(answer.contains("Content-Type: application/wasm") && answer.ends_with("\r\n\r\n"), "{answer}");
    let outside = format!("/../outside-{}.txt", std::process::id());
    let encoded = format!("/%2e%2e/outside-{}.txt", std::process::id());
    for path in [outside.as_str(), encoded.as_str(), "/scenes/..%2f..%2fx", "/.git/config"] {
        let (status, answer) = raw(&server, format!("GET {path} HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n").as_bytes());
        assert_eq!(status, "HTTP/1.1 403 Forbidden", "{path}");
        assert!(!answer.contains("secret"));
    }
    assert_eq!(raw(&server, b"GET /missing HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n").0, "HTTP/1.1 404 Not Found");
    assert_eq!(raw(&server, b"DELETE / HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n").0, "HTTP/1.1 405 Method Not Allowed");
    assert_eq!(
        raw(&server, b"GET / HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Length: 4\r\n\r\nbody").0,
        "HTTP/1.1 413 Content Too Large"
    );
    let huge = format!("GET / HTTP/1.1\r\nHost: 127.0.0.1\r\nX: {}\r\n\r\n", "a".repeat(10_000));
    assert_eq!(raw(&server, huge.as_bytes()).0, "HTTP/1.1 431 Request Header Fields Too Large");
    assert_eq!(raw(&server, b"garbage\r\n\r\n").0, "HTTP/1.1 400 Bad Request");
    // DNS rebinding: a page of evil.example whose name now points at 127.0.0.1 sends its own
    // name as Host. HTTP/1.1 without a Host is malformed.
    let (status, answer) = raw(&server, b"GET / HTTP/1.1\r\nHost: evil.example\r\n\r\n");
    assert_eq!(status, "HTTP/1.1 403 Forbidden");
    assert!(!answer.contains("<title>"), "{answer}");
    let wrong_port = format!("GET / HTTP/1.1\r\nHost: 127.0.0.1:{}\r\n\r\n", server.port.wrapping_add(1));
    assert_eq!(raw(&server, wrong_port.as_bytes()).0, "HTTP/1.1 403 Forbidden");
    let right_port = format!("GET / HTTP/1.1\r\nHost: localhost:{}\r\n\r\n", server.port);
    assert_eq!(raw(&server, right_port.as_bytes()).0, "HTTP/1.1 200 OK");
    assert_eq!(raw(&server, b"GET / HTTP/1.1\r\n\r\n").0, "HTTP/1.1 400 Bad Request");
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
    assert!(err.contains("no built lab here") && err.contains("illum lab --save DIR"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// The body of a 200 answer to `GET path`.
fn get(server: &Server, path: &str) -> Vec<u8> {
    let mut s = TcpStream::connect(("127.0.0.1", server.port)).unwrap();
    s.write_all(format!("GET {path} HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n").as_bytes()).unwrap();
    let mut answer = Vec::new();
    s.read_to_end(&mut answer).unwrap();
    let end = answer.windows(4).position(|w| w == b"\r\n\r\n").expect("a whole head") + 4;
    let head = String::from_utf8_lossy(&answer[..end]);
    assert!(head.starts_with("HTTP/1.1 200 OK\r\n"), "{path}: {head}");
    answer[end..].to_vec()
}

#[test]
fn the_lab_built_in_is_served_from_memory_and_saved_as_the_same_files() {
    // With the wasm32 target installed when illum was built (scripts/test.sh installs it), the
    // page is in the binary; without it, `illum lab` refuses and says how to get it. The browser
    // suite (scripts/test-lab.sh) fails in the second case, so CI always checks the first.
    let dir = std::env::temp_dir().join(format!("illum-lab-saved-{}", std::process::id()));
    let out = Command::new(env!("CARGO_BIN_EXE_illum")).args(["lab", "--save"]).arg(&dir).output().unwrap();
    if !out.status.success() {
        assert_eq!(out.status.code(), Some(2));
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.contains("built without the lab") && err.contains("rustup target add wasm32-unknown-unknown"),
            "{err}"
        );
        let out = Command::new(env!("CARGO_BIN_EXE_illum")).args(["lab", "--port", "0"]).output().unwrap();
        assert_eq!(out.status.code(), Some(2), "no lab: `illum lab` must not serve nothing");
        assert!(String::from_utf8_lossy(&out.stderr).contains("built without the lab"));
        return;
    }
    let server = start_with(&[]);
    let web = concat!(env!("CARGO_MANIFEST_DIR"), "/../lab/web");
    for (path, file) in [("/", "index.html"), ("/lab.js", "lab.js"), ("/illum_lab.js", "illum_lab.js")] {
        assert_eq!(get(&server, path), std::fs::read(format!("{web}/{file}")).unwrap(), "{path}");
    }
    let scene = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenes/15_cornell_box.obj");
    assert_eq!(get(&server, "/scenes/15_cornell_box.obj"), std::fs::read(scene).unwrap());
    let wasm = get(&server, "/illum_lab.wasm");
    assert_eq!(&wasm[..4], b"\0asm");
    for name in ["index.html", "illum_lab.wasm", "worker.js", "scenes/16_checker.mtl", "assets/bunny/bunny.obj"] {
        let saved = std::fs::read(dir.join(name)).unwrap_or_else(|e| panic!("{name} was not saved: {e}"));
        assert_eq!(saved, get(&server, &format!("/{name}")), "{name}");
    }
    drop(server);
    // A folder that --save wrote is a root --root serves.
    let server = start(&dir);
    assert_eq!(get(&server, "/illum_lab.wasm"), wasm);
    drop(server);
    let _ = std::fs::remove_dir_all(&dir);
}

/// Slow clients (issue 28): 64 connections that send nothing fill every slot, and 5 more that
/// trickle wait for their refusal. The accept loop still answers the next client with 503 at
/// once, and when the 64 reach the deadline for their whole request head (10 s, not 10 s per
/// read) they get 408 and others are served again.
#[test]
fn slow_clients_are_cut_off_at_the_deadline_and_do_not_stop_the_accept_loop() {
    let dir = root("slow");
    let server = start(&dir);
    let connect = || TcpStream::connect(("127.0.0.1", server.port)).unwrap();
    let idle: Vec<TcpStream> = (0..64).map(|_| connect()).collect();
    // Let the server take all 64 before the rest arrive.
    std::thread::sleep(std::time::Duration::from_millis(500));
    let mut trickling: Vec<TcpStream> = (0..5).map(|_| connect()).collect();
    for s in &mut trickling {
        s.write_all(b"G").unwrap();
    }
    let start = std::time::Instant::now();
    let (status, _) = raw(&server, b"GET / HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n");
    assert_eq!(status, "HTTP/1.1 503 Service Unavailable");
    // Well before any slot frees itself (each refusal drains its client for up to 2 s, on a
    // thread of its own, no longer on the accept loop's).
    assert!(start.elapsed() < std::time::Duration::from_secs(5), "the 503 took {:?}", start.elapsed());
    // The idle ones are cut off at their deadline with 408.
    let mut first = idle.into_iter().next().unwrap();
    first.set_read_timeout(Some(std::time::Duration::from_secs(30))).unwrap();
    let mut answer = String::new();
    first.read_to_string(&mut answer).unwrap();
    assert!(answer.starts_with("HTTP/1.1 408 Request Timeout"), "{answer}");
    // Then the lab answers again (the other 63 end at about the same moment).
    let mut status = String::new();
    for _ in 0..50 {
        status = raw(&server, b"GET / HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n").0;
        if status == "HTTP/1.1 200 OK" {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(100));
    }
    assert_eq!(status, "HTTP/1.1 200 OK");
    drop(trickling);
    drop(server);
    let _ = std::fs::remove_dir_all(&dir);
}
