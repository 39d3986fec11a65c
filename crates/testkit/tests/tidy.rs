//! Checks that the documents say what the code does: ARCHITECTURE.md's list of the files where
//! `unsafe` may appear, its table of the crates' dependencies and its section per crate, and the
//! rule that every Rust file opens with a `//!` line saying what it is for.
//!
//! ARCHITECTURE.md is read, not copied: a helper who adds an `unsafe` module or a dependency
//! updates that document, and this test holds the two together.

use std::collections::{BTreeMap, BTreeSet};
use std::fs;
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..").canonicalize().expect("the repository root")
}

fn architecture() -> String {
    fs::read_to_string(root().join("ARCHITECTURE.md")).expect("ARCHITECTURE.md")
}

/// The lines of the section of `doc` headed `heading` (a whole heading line, `## ...`), up to
/// the next heading of the same or a higher level.
fn section<'a>(doc: &'a str, heading: &str) -> Vec<&'a str> {
    let level = heading.chars().take_while(|&c| c == '#').count();
    let mut lines = doc.lines().skip_while(|l| l.trim_end() != heading);
    assert!(lines.next().is_some(), "ARCHITECTURE.md has no section `{heading}`");
    lines
        .take_while(|l| {
            let hashes = l.chars().take_while(|&c| c == '#').count();
            !(hashes > 0 && hashes <= level && l[hashes..].starts_with(' '))
        })
        .collect()
}

/// The names in backticks of `text`, in order.
fn quoted(text: &str) -> Vec<&str> {
    text.split('`').skip(1).step_by(2).collect()
}

/// Every `.rs` file of the repository's Rust code (crates/ and fuzz/), build outputs aside.
fn rust_files() -> Vec<PathBuf> {
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
        let mut entries: Vec<_> =
            fs::read_dir(dir).expect("a readable folder").map(|e| e.expect("an entry").path()).collect();
        entries.sort();
        for p in entries {
            let name = p.file_name().and_then(|n| n.to_str()).unwrap_or("");
            if p.is_dir() {
                if !(name == "target" || name.starts_with('.') || name == "node_modules" || name == "corpus") {
                    walk(&p, out);
                }
            } else if name.ends_with(".rs") {
                out.push(p);
            }
        }
    }
    let mut files = Vec::new();
    for top in ["crates", "fuzz"] {
        walk(&root().join(top), &mut files);
    }
    files
}

fn relative(p: &Path) -> String {
    p.strip_prefix(root()).expect("inside the repository").to_string_lossy().replace('\\', "/")
}

/// The identifiers and keywords of Rust source `src`, with comments, strings and character
/// literals left out (a plain lexer: enough to tell the keyword `unsafe` from the word in a
/// comment or a message).
fn words(src: &str) -> Vec<&str> {
    let b = src.as_bytes();
    let (mut i, mut out) = (0, Vec::new());
    while i < b.len() {
        let c = b[i];
        if b[i..].starts_with(b"//") {
            while i < b.len() && b[i] != b'\n' {
                i += 1;
            }
        } else if b[i..].starts_with(b"/*") {
            let mut depth = 0;
            while i < b.len() {
                if b[i..].starts_with(b"/*") {
                    depth += 1;
                    i += 2;
                } else if b[i..].starts_with(b"*/") {
                    depth -= 1;
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    i += 1;
                }
            }
        } else if c == b'"' || (c == b'r' || c == b'b') && raw_string_start(&b[i..]).is_some() {
            i = skip_string(b, i);
        } else if c == b'\'' {
            // A character literal ('x', '\n', '\'', '\u{..}') or a lifetime ('a).
            i = if b.get(i + 1) == Some(&b'\\') {
                b[i + 3..].iter().position(|&x| x == b'\'').map_or(b.len(), |k| i + 3 + k + 1)
            } else {
                let after = i + 1 + src[i + 1..].chars().next().map_or(1, char::len_utf8);
                if b.get(after) == Some(&b'\'') { after + 1 } else { i + 1 }
            };
        } else if c.is_ascii_alphabetic() || c == b'_' {
            let start = i;
            while i < b.len() && (b[i].is_ascii_alphanumeric() || b[i] == b'_') {
                i += 1;
            }
            out.push(&src[start..i]);
        } else {
            i += 1;
        }
    }
    out
}

/// For a string literal starting at `s` (`"`, `b"`, `r"`, `r#"`, `br#"`): the number of `#`s
/// of a raw string, or `None` when `s` starts no raw string.
fn raw_string_start(s: &[u8]) -> Option<usize> {
    let s = s.strip_prefix(b"b").unwrap_or(s);
    let s = s.strip_prefix(b"r")?;
    let hashes = s.iter().take_while(|&&c| c == b'#').count();
    (s.get(hashes) == Some(&b'"')).then_some(hashes)
}

/// The index just past the string literal starting at `i`.
fn skip_string(b: &[u8], mut i: usize) -> usize {
    if let Some(hashes) = raw_string_start(&b[i..]) {
        let open = i + b[i..].iter().position(|&c| c == b'"').expect("a quote") + 1;
        let mut close = vec![b'"'];
        close.extend(std::iter::repeat_n(b'#', hashes));
        return b[open..]
            .windows(close.len())
            .position(|w| w == close.as_slice())
            .map_or(b.len(), |k| open + k + close.len());
    }
    i += b[i..].iter().position(|&c| c == b'"').expect("a quote") + 1;
    while i < b.len() {
        match b[i] {
            b'\\' => i += 2,
            b'"' => return i + 1,
            _ => i += 1,
        }
    }
    i
}

#[test]
fn the_lexer_finds_keywords_but_not_words_in_comments_or_strings() {
    let src = "// unsafe here\nfn f<'a>(x: &'a str) -> char { let s = \"unsafe {\"; let r = r#\"unsafe\"#; let c = '\"'; \
               /* unsafe /* nested */ unsafe */ unsafe { g() } }";
    let w = words(src);
    assert_eq!(w.iter().filter(|&&w| w == "unsafe").count(), 1, "{w:?}");
    assert!(w.contains(&"g") && w.contains(&"char"));
}

#[test]
fn unsafe_code_appears_only_where_architecture_md_allows_it() {
    let doc = architecture();
    let allowed: Vec<String> = section(&doc, "## Where `unsafe` may appear")
        .iter()
        .filter_map(|l| l.strip_prefix("- `"))
        .map(|l| l.split('`').next().expect("a path").to_owned())
        .collect();
    assert!(!allowed.is_empty(), "the section lists no paths");
    let is_allowed =
        |file: &str| allowed.iter().any(|a| if a.ends_with('/') { file.starts_with(a.as_str()) } else { file == a });
    let mut with_unsafe = BTreeSet::new();
    for file in rust_files() {
        let src = fs::read_to_string(&file).expect("UTF-8 source");
        if words(&src).contains(&"unsafe") {
            with_unsafe.insert(relative(&file));
        }
    }
    let stray: Vec<_> = with_unsafe.iter().filter(|f| !is_allowed(f)).collect();
    assert!(stray.is_empty(), "`unsafe` outside the files ARCHITECTURE.md allows it in: {stray:?}");
    for a in &allowed {
        let used = with_unsafe.iter().any(|f| if a.ends_with('/') { f.starts_with(a.as_str()) } else { f == a });
        assert!(used, "ARCHITECTURE.md allows `unsafe` in {a}, which has none: take it off the list");
    }
}

#[test]
fn every_rust_file_opens_with_a_line_saying_what_it_is_for() {
    let files = rust_files();
    assert!(files.len() > 100, "{} files", files.len());
    let bare: Vec<_> = files
        .iter()
        .filter(|f| !fs::read_to_string(f).expect("UTF-8 source").starts_with("//!"))
        .map(|f| relative(f))
        .collect();
    assert!(bare.is_empty(), "files that do not open with `//!`: {bare:?}");
}

/// The workspace's crates as ARCHITECTURE.md names them (the folder under crates/) with the
/// illum crates each depends on (`[dependencies]`), from the Cargo.toml files.
fn cargo_dependencies() -> BTreeMap<String, BTreeSet<String>> {
    let root = root();
    let workspace: toml::Table =
        fs::read_to_string(root.join("Cargo.toml")).expect("Cargo.toml").parse().expect("TOML");
    let members = workspace["workspace"]["members"].as_array().expect("members");
    let mut folder_of = BTreeMap::new();
    let mut deps = BTreeMap::new();
    for m in members {
        let dir = m.as_str().expect("a path");
        let manifest: toml::Table = fs::read_to_string(root.join(dir).join("Cargo.toml"))
            .expect("a member's Cargo.toml")
            .parse()
            .expect("TOML");
        let folder = dir.strip_prefix("crates/").expect("members live in crates/").to_owned();
        folder_of.insert(manifest["package"]["name"].as_str().expect("a name").to_owned(), folder.clone());
        let names: BTreeSet<String> = manifest
            .get("dependencies")
            .and_then(|d| d.as_table())
            .map(|t| t.keys().cloned().collect())
            .unwrap_or_default();
        deps.insert(folder, names);
    }
    deps.into_iter()
        .map(|(crate_, names)| (crate_, names.iter().filter_map(|n| folder_of.get(n).cloned()).collect()))
        .collect()
}

#[test]
fn the_dependency_table_of_architecture_md_is_the_cargo_files() {
    let doc = architecture();
    let mut documented = BTreeMap::new();
    for line in section(&doc, "## Dependencies") {
        let cells: Vec<&str> = line.split('|').map(str::trim).collect();
        // | `crate` | `dep`, `dep` | ... : rows whose first cell names a crate.
        if cells.len() < 4 || !cells[1].starts_with('`') {
            continue;
        }
        let name = quoted(cells[1])[0].to_owned();
        let on: BTreeSet<String> = quoted(cells[2]).into_iter().map(str::to_owned).collect();
        assert!(documented.insert(name.clone(), on).is_none(), "{name} is listed twice");
    }
    let actual = cargo_dependencies();
    for (name, on) in &actual {
        match documented.get(name) {
            None => panic!("ARCHITECTURE.md's dependency table has no row for {name}"),
            Some(d) => assert_eq!(d, on, "{name}: ARCHITECTURE.md says {d:?}, Cargo.toml says {on:?}"),
        }
    }
    let extra: Vec<_> = documented.keys().filter(|k| !actual.contains_key(*k)).collect();
    assert!(extra.is_empty(), "ARCHITECTURE.md lists crates that are not workspace members: {extra:?}");
}

#[test]
fn architecture_md_has_a_section_for_every_crate() {
    let doc = architecture();
    for name in cargo_dependencies().keys() {
        let heading = format!("### `crates/{name}`");
        assert!(doc.lines().any(|l| l.starts_with(&heading)), "ARCHITECTURE.md has no `{heading}` section");
    }
}
