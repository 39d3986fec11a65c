//! `illum lab`: serves the shading lab's static files over HTTP, from memory (the page built
//! into the binary, `lab_site`) or from a folder (`--root`).
//!
//! A small HTTP/1.1 server on std alone: the lab is a handful of static files, served one
//! request per connection by a thread each. (tiny_http would do as well; this needs no more than
//! the checks below, which a server crate would need around it anyway.) It binds to 127.0.0.1
//! unless told otherwise, answers GET and HEAD only, reads at most [`MAX_REQUEST_HEAD`] bytes of
//! request head within [`REQUEST_DEADLINE`] for the whole head (a client trickling a byte at a
//! time is cut off with 408, and frees its slot), accepts no body, and serves only its own
//! files: the path is percent-decoded, any `..`, backslash, NUL or hidden (`.name`) segment is
//! refused, and a file of a folder must be a regular file still under the canonical root (no
//! escape through symlinks). It answers only requests whose Host is `localhost` or an IP
//! address it listens on (403 otherwise), so that a web page cannot reach it through a name
//! that it rebinds to 127.0.0.1 (DNS rebinding). The accept loop never waits on a client: over
//! [`MAX_CONNECTIONS`], the 503 is written by a thread of its own, and beyond twice that the
//! connection is closed at once.

use std::io::{BufRead, BufReader, Read, Write};
use std::net::{IpAddr, SocketAddr, TcpListener, TcpStream};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

use anyhow::{Context, Result, bail};

/// The most bytes of a request line and headers together.
pub const MAX_REQUEST_HEAD: usize = 8 * 1024;
/// The most connections served at once; more get 503.
pub const MAX_CONNECTIONS: usize = 64;
/// The time a client has to send its whole request head.
pub const REQUEST_DEADLINE: Duration = Duration::from_secs(10);
/// The largest file served (the lab's wasm is about 1.5 MB).
pub const MAX_FILE_BYTES: u64 = 256 << 20;

/// Where the served files come from.
#[derive(Debug)]
pub enum Root {
    /// A folder of built lab files (`--root`).
    Dir(PathBuf),
    /// Files by path, in memory (the page built into the binary).
    Memory(&'static [(&'static str, &'static [u8])]),
}

/// A file to answer with.
#[derive(Debug)]
enum Body {
    File(PathBuf),
    Bytes(&'static [u8]),
}

/// Binds `bind:port` and serves `root` until the process ends; `ready` gets the bound address.
pub fn serve(root: Root, bind: IpAddr, port: u16, ready: impl FnOnce(SocketAddr)) -> Result<()> {
    let root = match root {
        Root::Dir(dir) => {
            if !dir.join("index.html").is_file() || !dir.join("illum_lab.wasm").is_file() {
                bail!(
                    "{}: no built lab here (index.html and illum_lab.wasm are missing); `illum lab` without \
                     --root serves the lab built into illum, and `illum lab --save DIR` writes it to a folder",
                    dir.display()
                );
            }
            Root::Dir(dir.canonicalize().with_context(|| format!("cannot resolve {}", dir.display()))?)
        }
        files @ Root::Memory(_) => files,
    };
    let root = Arc::new(root);
    let listener = TcpListener::bind((bind, port)).with_context(|| format!("cannot listen on {bind}:{port}"))?;
    let bound = listener.local_addr()?;
    ready(bound);
    let active = Arc::new(AtomicUsize::new(0));
    let refusing = Arc::new(AtomicUsize::new(0));
    for stream in listener.incoming() {
        let Ok(mut stream) = stream else { continue };
        if active.fetch_add(1, Ordering::SeqCst) >= MAX_CONNECTIONS {
            active.fetch_sub(1, Ordering::SeqCst);
            // The refusal's write and drain run apart, so that the loop goes on accepting; past
            // as many refusals at once as connections, the connection is simply closed.
            if refusing.fetch_add(1, Ordering::SeqCst) < MAX_CONNECTIONS {
                let refusing = Arc::clone(&refusing);
                std::thread::spawn(move || {
                    let _ = stream.set_write_timeout(Some(Duration::from_secs(2)));
                    let _ = respond_error(&mut stream, 503, "too many connections");
                    refusing.fetch_sub(1, Ordering::SeqCst);
                });
            } else {
                refusing.fetch_sub(1, Ordering::SeqCst);
            }
            continue;
        }
        let (root, active) = (Arc::clone(&root), Arc::clone(&active));
        std::thread::spawn(move || {
            let _ = handle(stream, &root, bound);
            active.fetch_sub(1, Ordering::SeqCst);
        });
    }
    Ok(())
}

/// A request line and the headers that matter here.
#[derive(Debug, PartialEq, Eq)]
struct Request {
    method: String,
    target: String,
    body: bool,
    /// The Host header (required in HTTP/1.1).
    host: Option<String>,
}

/// A connection read against one deadline for everything read through it, where a socket's own
/// timeout applies to each read alone.
struct Deadline<'a> {
    stream: &'a TcpStream,
    until: Instant,
}

impl Read for Deadline<'_> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        let left = self.until.saturating_duration_since(Instant::now());
        if left.is_zero() {
            return Err(std::io::ErrorKind::TimedOut.into());
        }
        self.stream.set_read_timeout(Some(left))?;
        let mut stream = self.stream;
        stream.read(buf)
    }
}

/// Reads the request head, refusing one over [`MAX_REQUEST_HEAD`] bytes (431) or one that a
/// read fails on (408 for a deadline, 400 otherwise).
fn read_head(stream: &mut impl Read) -> Result<Request, (u16, &'static str)> {
    let mut reader = BufReader::new(stream.take(MAX_REQUEST_HEAD as u64 + 1));
    let mut total = 0;
    let mut lines = Vec::new();
    loop {
        let mut line = String::new();
        let n = reader.read_line(&mut line).map_err(|e| match e.kind() {
            std::io::ErrorKind::TimedOut | std::io::ErrorKind::WouldBlock => {
                (408, "the request head did not arrive in time")
            }
            _ => (400, "unreadable request"),
        })?;
        total += n;
        if total > MAX_REQUEST_HEAD {
            return Err((431, "request head over 8 KiB"));
        }
        if n == 0 {
            return Err((400, "incomplete request"));
        }
        let line = line.trim_end_matches(['\r', '\n']).to_owned();
        if line.is_empty() {
            break;
        }
        lines.push(line);
    }
    let first = lines.first().ok_or((400, "empty request"))?;
    let mut parts = first.split(' ');
    let (Some(method), Some(target), Some(version)) = (parts.next(), parts.next(), parts.next()) else {
        return Err((400, "malformed request line"));
    };
    if !version.starts_with("HTTP/1.") || parts.next().is_some() {
        return Err((400, "malformed request line"));
    }
    let body = lines.iter().skip(1).any(|h| {
        let (name, value) = h.split_once(':').unwrap_or((h, ""));
        let name = name.trim().to_ascii_lowercase();
        (name == "content-length" && value.trim() != "0") || name == "transfer-encoding"
    });
    let mut hosts = lines.iter().skip(1).filter_map(|h| {
        let (name, value) = h.split_once(':')?;
        name.trim().eq_ignore_ascii_case("host").then(|| value.trim().to_owned())
    });
    let host = hosts.next();
    if hosts.next().is_some() {
        return Err((400, "more than one Host header"));
    }
    if host.is_none() && version != "HTTP/1.0" {
        return Err((400, "an HTTP/1.1 request needs a Host header"));
    }
    Ok(Request { method: method.to_owned(), target: target.to_owned(), body, host })
}

/// Whether the lab answers a request for `host` (a Host header: a name or address and an
/// optional port) on the listening address `bound`: `localhost` or a loopback address, the
/// address it listens on, or any address when it listens on all of them; the port, if given,
/// must be the one it listens on. A name other than localhost is what DNS rebinding sends.
fn host_allowed(host: &str, bound: SocketAddr) -> bool {
    let (name, port) = if let Some(rest) = host.strip_prefix('[') {
        let Some((inside, after)) = rest.split_once(']') else { return false };
        match after {
            "" => (inside, None),
            _ => match after.strip_prefix(':') {
                Some(p) => (inside, Some(p)),
                None => return false,
            },
        }
    } else {
        match host.split_once(':') {
            Some((n, p)) => (n, Some(p)),
            None => (host, None),
        }
    };
    if let Some(port) = port
        && port.parse::<u16>().ok() != Some(bound.port())
    {
        return false;
    }
    if name.eq_ignore_ascii_case("localhost") {
        return true;
    }
    // Brackets are for IPv6 alone; a bare name with a colon was split above and fails here.
    let is_v6 = host.starts_with('[');
    match name.parse::<IpAddr>() {
        Ok(ip) if ip.is_ipv6() == is_v6 => ip.is_loopback() || ip == bound.ip() || bound.ip().is_unspecified(),
        _ => false,
    }
}

/// The file of `root` that `target` names, or the status to answer.
fn resolve(root: &Root, target: &str) -> Result<(String, Body), (u16, &'static str)> {
    let path = target.split(['?', '#']).next().unwrap_or("");
    if !path.starts_with('/') {
        return Err((400, "the path must start with /"));
    }
    let decoded = percent_decode(path).ok_or((400, "bad percent-encoding"))?;
    let mut segments = Vec::new();
    for segment in decoded.split('/').filter(|s| !s.is_empty()) {
        if segment.starts_with('.') || segment.contains(['\\', '\0', ':']) {
            return Err((403, "forbidden path"));
        }
        segments.push(segment);
    }
    if decoded.ends_with('/') || segments.is_empty() {
        segments.push("index.html");
    }
    let name = segments.join("/");
    match root {
        Root::Memory(files) => {
            let bytes = files.iter().find(|(n, _)| *n == name).ok_or((404, "not found"))?.1;
            Ok((name, Body::Bytes(bytes)))
        }
        Root::Dir(dir) => {
            let canonical = dir.join(&name).canonicalize().map_err(|_| (404, "not found"))?;
            if !canonical.starts_with(dir) {
                return Err((403, "forbidden path"));
            }
            if !canonical.is_file() {
                return Err((404, "not found"));
            }
            Ok((name, Body::File(canonical)))
        }
    }
}

fn percent_decode(s: &str) -> Option<String> {
    let bytes = s.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = std::str::from_utf8(bytes.get(i + 1..i + 3)?).ok()?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    String::from_utf8(out).ok()
}

fn content_type(path: &Path) -> &'static str {
    match path.extension().and_then(|e| e.to_str()) {
        Some("html") => "text/html; charset=utf-8",
        Some("js") => "text/javascript; charset=utf-8",
        Some("css") => "text/css; charset=utf-8",
        Some("wasm") => "application/wasm",
        Some("png") => "image/png",
        Some("toml" | "obj" | "mtl" | "txt" | "md") => "text/plain; charset=utf-8",
        _ => "application/octet-stream",
    }
}

fn handle(mut stream: TcpStream, root: &Root, bound: SocketAddr) -> std::io::Result<()> {
    stream.set_write_timeout(Some(Duration::from_secs(30)))?;
    let request = match read_head(&mut Deadline { stream: &stream, until: Instant::now() + REQUEST_DEADLINE }) {
        Ok(r) => r,
        Err((status, why)) => return respond_error(&mut stream, status, why),
    };
    if let Some(host) = &request.host
        && !host_allowed(host, bound)
    {
        return respond_error(&mut stream, 403, "the lab answers only to localhost and its own addresses (Host)");
    }
    if request.method != "GET" && request.method != "HEAD" {
        return respond_error(&mut stream, 405, "only GET and HEAD");
    }
    if request.body {
        return respond_error(&mut stream, 413, "no request body is accepted");
    }
    let (name, body) = match resolve(root, &request.target) {
        Ok(f) => f,
        Err((status, why)) => return respond_error(&mut stream, status, why),
    };
    let len = match &body {
        Body::File(file) => std::fs::metadata(file)?.len(),
        Body::Bytes(bytes) => bytes.len() as u64,
    };
    if len > MAX_FILE_BYTES {
        return respond_error(&mut stream, 500, "file too large to serve");
    }
    let head = format!(
        "HTTP/1.1 200 OK\r\nContent-Type: {}\r\nContent-Length: {len}\r\nCache-Control: no-store\r\n\
         X-Content-Type-Options: nosniff\r\nConnection: close\r\n\r\n",
        content_type(Path::new(&name))
    );
    stream.write_all(head.as_bytes())?;
    if request.method == "GET" {
        match body {
            Body::File(file) => {
                std::io::copy(&mut std::fs::File::open(&file)?.take(len), &mut stream)?;
            }
            Body::Bytes(bytes) => stream.write_all(bytes)?,
        }
    }
    stream.flush()
}

fn respond_error(stream: &mut TcpStream, status: u16, why: &str) -> std::io::Result<()> {
    let reason = match status {
        400 => "Bad Request",
        403 => "Forbidden",
        404 => "Not Found",
        405 => "Method Not Allowed",
        408 => "Request Timeout",
        413 => "Content Too Large",
        431 => "Request Header Fields Too Large",
        503 => "Service Unavailable",
        _ => "Internal Server Error",
    };
    let body = format!("{status} {reason}: {why}\n");
    let allow = if status == 405 { "Allow: GET, HEAD\r\n" } else { "" };
    let head = format!(
        "HTTP/1.1 {status} {reason}\r\nContent-Type: text/plain; charset=utf-8\r\nContent-Length: {}\r\n{allow}Connection: close\r\n\r\n",
        body.len()
    );
    stream.write_all(head.as_bytes())?;
    stream.write_all(body.as_bytes())?;
    stream.flush()?;
    // Closing with unread bytes (an over-long head, a refused body) would reset the connection
    // before the client reads the answer: end the writing side, then drain a bounded amount.
    stream.shutdown(std::net::Shutdown::Write)?;
    stream.set_read_timeout(Some(Duration::from_secs(2)))?;
    let _ = std::io::copy(&mut stream.take(1 << 20), &mut std::io::sink());
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn root() -> PathBuf {
        let dir = std::env::temp_dir().join(format!("illum-lab-serve-{}", std::process::id()));
        std::fs::create_dir_all(dir.join("pkg")).unwrap();
        std::fs::write(dir.join("index.html"), "<html>").unwrap();
        std::fs::write(dir.join("pkg/a.wasm"), "\0asm").unwrap();
        std::fs::write(dir.join(".secret"), "no").unwrap();
        dir.canonicalize().unwrap()
    }

    fn file(r: Result<(String, Body), (u16, &'static str)>) -> PathBuf {
        match r.unwrap().1 {
            Body::File(f) => f,
            Body::Bytes(_) => panic!("a folder's root answers with files"),
        }
    }

    #[test]
    fn paths_resolve_below_the_root_only() {
        let dir = root();
        let root = Root::Dir(dir.clone());
        assert_eq!(file(resolve(&root, "/")), dir.join("index.html"));
        assert_eq!(file(resolve(&root, "/pkg/a.wasm?v=1")), dir.join("pkg/a.wasm"));
        assert_eq!(file(resolve(&root, "/pkg/%61.wasm")), dir.join("pkg/a.wasm"));
        for bad in ["/../etc/passwd", "/pkg/../../x", "/%2e%2e/x", "/%2E%2E%2Fx", "/.secret", "/pkg\\..\\x", "/a%00b"] {
            assert_eq!(resolve(&root, bad).unwrap_err().0, 403, "{bad}");
        }
        assert_eq!(resolve(&root, "/missing.js").unwrap_err().0, 404);
        assert_eq!(resolve(&root, "/pkg").unwrap_err().0, 404, "a folder is not a file");
        assert_eq!(resolve(&root, "http://x/").unwrap_err().0, 400);
        assert_eq!(resolve(&root, "/%zz").unwrap_err().0, 400);
    }

    #[test]
    fn paths_in_memory_resolve_to_their_files_only() {
        let root = Root::Memory(&[("index.html", b"<html>"), ("scenes/a.toml", b"[camera]")]);
        let bytes = |target| match resolve(&root, target) {
            Ok((name, Body::Bytes(b))) => (name, b),
            _ => panic!("{target} is not in memory"),
        };
        assert_eq!(bytes("/"), ("index.html".to_owned(), &b"<html>"[..]));
        assert_eq!(bytes("/scenes/%61.toml?x"), ("scenes/a.toml".to_owned(), &b"[camera]"[..]));
        for bad in ["/../index.html", "/scenes/../index.html", "/%2e%2e/index.html", "/.secret"] {
            assert_eq!(resolve(&root, bad).unwrap_err().0, 403, "{bad}");
        }
        for missing in ["/scenes", "/scenes/", "/b.toml", "//scenes//a.toml/x"] {
            assert_eq!(resolve(&root, missing).unwrap_err().0, 404, "{missing}");
        }
    }

    #[test]
    fn request_heads_are_capped_and_bodies_noticed() {
        let ok = read_head(&mut "GET /x HTTP/1.1\r\nHost: a\r\n\r\n".as_bytes()).unwrap();
        assert_eq!(ok, Request { method: "GET".into(), target: "/x".into(), body: false, host: Some("a".into()) });
        let post = read_head(&mut "POST / HTTP/1.1\r\nHost: a\r\nContent-Length: 5\r\n\r\nhello".as_bytes()).unwrap();
        assert!(post.body);
        let huge = format!("GET / HTTP/1.1\r\nX: {}\r\n\r\n", "a".repeat(MAX_REQUEST_HEAD));
        assert_eq!(read_head(&mut huge.as_bytes()).unwrap_err().0, 431);
        assert_eq!(read_head(&mut "GET /\r\n\r\n".as_bytes()).unwrap_err().0, 400);
        assert_eq!(read_head(&mut "GET / HTTP/1.1\r\n".as_bytes()).unwrap_err().0, 400);
        // HTTP/1.1 needs a Host, exactly one; HTTP/1.0 may go without.
        assert_eq!(read_head(&mut "GET / HTTP/1.1\r\n\r\n".as_bytes()).unwrap_err().0, 400);
        assert_eq!(read_head(&mut "GET / HTTP/1.1\r\nHost: a\r\nhost: b\r\n\r\n".as_bytes()).unwrap_err().0, 400);
        assert_eq!(read_head(&mut "GET / HTTP/1.0\r\n\r\n".as_bytes()).unwrap().host, None);
    }

    #[test]
    fn only_localhost_and_the_servers_own_addresses_are_answered() {
        let loopback: SocketAddr = "127.0.0.1:8080".parse().unwrap();
        for ok in ["localhost", "LOCALHOST:8080", "127.0.0.1", "127.0.0.1:8080", "127.1.2.3", "[::1]", "[::1]:8080"] {
            assert!(host_allowed(ok, loopback), "{ok}");
        }
        // Rebinding names, other addresses, other ports, malformed forms.
        for bad in [
            "evil.example",
            "evil.example:8080",
            "localhost.evil.example",
            "127.0.0.1.nip.io",
            "192.168.1.5",
            "127.0.0.1:8081",
            "localhost:80",
            "[::1]:80",
            "::1",
            "[127.0.0.1]",
            "[::1",
            "127.0.0.1:",
            "",
        ] {
            assert!(!host_allowed(bad, loopback), "{bad}");
        }
        let lan: SocketAddr = "192.168.1.5:80".parse().unwrap();
        assert!(host_allowed("192.168.1.5", lan) && host_allowed("localhost", lan));
        assert!(!host_allowed("192.168.1.6", lan) && !host_allowed("evil.example", lan));
        let all: SocketAddr = "0.0.0.0:80".parse().unwrap();
        assert!(host_allowed("10.0.0.7", all) && host_allowed("[fe80::1]", all));
        assert!(!host_allowed("evil.example", all));
    }

    /// A client that sends a byte now and then is cut off at the deadline for the whole head,
    /// where a timeout per read would wait for it forever.
    #[test]
    fn a_trickling_client_is_cut_off_at_the_deadline_for_the_whole_head() {
        let listener = TcpListener::bind("127.0.0.1:0").unwrap();
        let addr = listener.local_addr().unwrap();
        let client = std::thread::spawn(move || {
            let mut s = TcpStream::connect(addr).unwrap();
            for b in b"GET / HTTP/1.1\r\nHost: localhost\r\n" {
                if s.write_all(&[*b]).is_err() {
                    break;
                }
                std::thread::sleep(Duration::from_millis(50));
            }
        });
        let (server, _) = listener.accept().unwrap();
        let start = Instant::now();
        let limit = Duration::from_millis(400);
        let got = read_head(&mut Deadline { stream: &server, until: start + limit });
        assert_eq!(got.unwrap_err().0, 408);
        // Each byte came within 50 ms; the head as a whole, 36 bytes, did not come within 400.
        assert!(start.elapsed() >= limit, "{:?}", start.elapsed());
        drop(server);
        client.join().unwrap();
    }
}
