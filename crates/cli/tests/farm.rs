//! The render farm on one machine: `illum render --tile / --region / --spp-range` parts merged
//! by `illum merge` give the bytes of a single run; bad parts and options are named; progressive
//! passes write a preview and a checkpoint that an interrupt leaves complete; `--stats` counts
//! add up.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::thread::sleep;
use std::time::{Duration, Instant};

use illum_pathtrace::Part;

/// Cornell's box (the lamp is a true area light), rendered small.
const CORNELL: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenes/15_cornell_box.toml");

/// Runs `illum -q` with `args`.
fn illum(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_illum")).arg("-q").args(args).output().expect("the illum binary runs")
}

/// Runs `illum -q args` and asserts that it succeeds.
fn ok(args: &[&str]) -> Output {
    let o = illum(args);
    assert!(o.status.success(), "illum {args:?}: {}", String::from_utf8_lossy(&o.stderr));
    o
}

/// Asserts exit status 2 with an error message containing every one of `needles`.
fn fails(args: &[&str], needles: &[&str]) {
    let o = illum(args);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "illum {args:?}: {err}");
    assert!(err.starts_with("error: "), "{err}");
    for n in needles {
        assert!(err.contains(n), "`{n}` not in: {err}");
    }
}

/// A fresh directory for one test.
fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("farm-{name}"));
    let _ = fs::remove_dir_all(&dir);
    fs::create_dir_all(&dir).expect("the target's temporary directory is writable");
    dir
}

fn s(p: &Path) -> &str {
    p.to_str().expect("scratch paths are UTF-8")
}

/// `illum render CORNELL --shading path --size 32x32 --seed 3` and `more`.
fn cornell(out: &Path, more: &[&str]) -> Output {
    let mut args = vec!["render", CORNELL, "--shading", "path", "--size", "32x32", "--seed", "3", "-o", s(out)];
    args.extend_from_slice(more);
    ok(&args)
}

#[test]
fn tiles_regions_and_sample_ranges_merge_into_the_single_runs_bytes() {
    let dir = scratch("merge");
    let p = |name: &str| dir.join(name);
    cornell(&p("single.exr"), &["--spp", "6"]);
    cornell(&p("single.png"), &["--spp", "6", "--srgb"]);
    // Four tiles; tile 1 in two sample ranges, tile 2 as two regions.
    cornell(&p("t0.illumpart"), &["--spp", "6", "--tile", "0/4"]);
    cornell(&p("t1a.illumpart"), &["--spp-range", "0..2", "--tile", "1/4"]);
    cornell(&p("t1b.illumpart"), &["--spp-range", "2..6", "--tile", "1/4", "--threads", "1"]);
    cornell(&p("t2l.illumpart"), &["--spp", "6", "--region", "0,16,10,24"]);
    cornell(&p("t2r.illumpart"), &["--spp", "6", "--region", "10,16,32,24"]);
    cornell(&p("t3.illumpart"), &["--spp", "6", "--tile", "3/4"]);
    let parts = ["t3", "t1b", "t0", "t2r", "t1a", "t2l"].map(|n| p(&format!("{n}.illumpart")));
    let mut args = vec!["merge"];
    args.extend(parts.iter().map(|x| s(x)));
    ok(&[&args[..], &["-o", s(&p("merged.exr"))]].concat());
    ok(&[&args[..], &["-o", s(&p("merged.png")), "--srgb"]].concat());
    assert_eq!(fs::read(p("merged.exr")).unwrap(), fs::read(p("single.exr")).unwrap());
    assert_eq!(fs::read(p("merged.png")).unwrap(), fs::read(p("single.png")).unwrap());

    // A merge into a part merges again, with more samples: 0..6 and 6..9 make the 9-sample run.
    ok(&[&args[..], &["-o", s(&p("whole.illumpart"))]].concat());
    cornell(&p("more.illumpart"), &["--spp-range", "6..9"]);
    cornell(&p("single9.exr"), &["--spp", "9"]);
    ok(&["merge", s(&p("more.illumpart")), s(&p("whole.illumpart")), "-o", s(&p("merged9.exr"))]);
    assert_eq!(fs::read(p("merged9.exr")).unwrap(), fs::read(p("single9.exr")).unwrap());
    // The parts are what their headers say.
    let t1b = Part::decode(&fs::read(p("t1b.illumpart")).unwrap()[..]).expect("a valid part");
    assert_eq!((t1b.header.region.y0, t1b.header.region.y1, t1b.header.samples.clone()), (8, 16, 2..6));
    assert_eq!(t1b.header.tile, Some((1, 4)));
}

#[test]
fn issue_28_exr_files_over_many_blocks_are_the_same_bytes_on_every_run_and_merge() {
    // 150 × 100 is more than one 64 × 64 tile of the exr crate's default, whose parallel writer
    // put tiles in the file in the order its threads finished: 30 identical renders gave 7
    // distinct files. Scan lines in increasing order give one.
    let dir = scratch("exr-bytes");
    let p = |name: &str| dir.join(name);
    let render = |out: &Path, more: &[&str]| {
        let mut args = vec!["render", CORNELL, "--shading", "path", "--size", "150x100", "--spp", "1", "-o", s(out)];
        args.extend_from_slice(more);
        ok(&args);
        fs::read(out).unwrap()
    };
    let single = render(&p("single.exr"), &[]);
    for run in 0..4 {
        let threads = ["1", "2"][run % 2];
        assert!(render(&p("again.exr"), &["--threads", threads]) == single, "run {run} gave other bytes");
    }
    for i in 0..3 {
        render(&p(&format!("t{i}.illumpart")), &["--tile", &format!("{i}/3")]);
    }
    for order in [["t2", "t0", "t1"], ["t0", "t1", "t2"]] {
        let parts = order.map(|n| p(&format!("{n}.illumpart")));
        let mut args = vec!["merge"];
        args.extend(parts.iter().map(|x| s(x)));
        ok(&[&args[..], &["-o", s(&p("merged.exr"))]].concat());
        assert!(fs::read(p("merged.exr")).unwrap() == single, "the merge of {order:?} is the single run's bytes");
    }
}

#[test]
fn bad_parts_are_named_and_write_nothing() {
    let dir = scratch("bad-parts");
    let p = |name: &str| dir.join(name);
    cornell(&p("t0.illumpart"), &["--spp", "2", "--tile", "0/2"]);
    cornell(&p("t1.illumpart"), &["--spp", "2", "--tile", "1/2"]);
    ok(&[
        "render",
        CORNELL,
        "--shading",
        "path",
        "--size",
        "32x32",
        "--seed",
        "4",
        "--spp",
        "2",
        "--tile",
        "1/2",
        "-o",
        s(&p("seed.illumpart")),
    ]);
    cornell(&p("depth.illumpart"), &["--spp", "2", "--tile", "1/2", "--depth", "3"]);
    ok(&[
        "render",
        CORNELL,
        "--shading",
        "path",
        "--size",
        "32x16",
        "--seed",
        "3",
        "--spp",
        "2",
        "--tile",
        "1/2",
        "-o",
        s(&p("size.illumpart")),
    ]);
    cornell(&p("over.illumpart"), &["--spp-range", "1..3", "--region", "4,10,8,20"]);
    fs::write(p("notes.illumpart"), "a shopping list\n").unwrap();
    let good = fs::read(p("t1.illumpart")).unwrap();
    fs::write(p("short.illumpart"), &good[..good.len() - 10]).unwrap();
    let out = p("out.png");
    let merge = |parts: &[&str], needles: &[&str]| {
        let mut args = vec!["merge"];
        let paths: Vec<PathBuf> = parts.iter().map(|n| p(&format!("{n}.illumpart"))).collect();
        args.extend(paths.iter().map(|x| s(x)));
        args.extend(["-o", s(&out)]);
        fails(&args, needles);
        assert!(!out.exists(), "{parts:?}: no output after a failed merge");
    };
    merge(&["t0", "seed"], &["seed.illumpart: seed 4, not 3 as in", "t0.illumpart"]);
    merge(&["t0", "depth"], &["depth.illumpart: depth 3, not 64"]);
    merge(&["t0", "size"], &["size.illumpart: size 32x16, not 32x32"]);
    merge(
        &["t0", "t1", "over"],
        &["over.illumpart overlaps ", "/t0.illumpart: both hold samples 1..2 of pixels 4,10,8,16"],
    );
    merge(&["t0", "t1", "t0"], &["t0.illumpart overlaps ", "/t0.illumpart: both hold samples 0..2"]);
    merge(&["t1"], &["parts are missing: pixel (0, 0) lacks samples 0..2 of 0..2; tiles of 2 not complete: 0"]);
    merge(&["t0", "notes"], &["notes.illumpart: not a valid part file", "no `illum-part 1` first line"]);
    merge(&["t0", "short"], &["short.illumpart: not a valid part file", "the data ends after"]);
    merge(&["t0", "absent"], &["cannot read", "absent.illumpart"]);
    fails(&["merge", s(&p("t0.illumpart")), "-o", s(&p("out.jpg"))], &["out.jpg", ".png or .exr"]);
    // An extra sample range that leaves a hole: samples 2..3 of one band only.
    cornell(&p("extra.illumpart"), &["--spp-range", "2..3", "--tile", "0/2"]);
    merge(&["t0", "t1", "extra"], &["pixel (0, 16) lacks samples 2..3 of 0..3; tiles of 2 not complete: 1"]);
}

#[test]
fn farm_options_are_checked_before_rendering() {
    let dir = scratch("options");
    let part = dir.join("x.illumpart");
    let part = s(&part);
    let png = dir.join("x.png");
    let png = s(&png);
    let path = ["render", CORNELL, "--size", "32x32", "--shading", "path"];
    fails(&[&path[..], &["--tile", "4/4", "-o", part]].concat(), &["tile `4/4`", "less than N"]);
    fails(&[&path[..], &["--tile", "1/40", "-o", part]].concat(), &["--tile 1/40", "only 32 rows"]);
    fails(&[&path[..], &["--region", "0,0,33,8", "-o", part]].concat(), &["--region 0,0,33,8 is not inside the 32x32"]);
    fails(&[&path[..], &["--region", "0,0,8", "-o", part]].concat(), &["`0,0,8`", "four numbers"]);
    fails(&[&path[..], &["--spp-range", "5..5", "-o", part]].concat(), &["sample range `5..5` is empty"]);
    fails(&[&path[..], &["--spp-range", "0..4", "--spp", "4", "-o", part]].concat(), &["cannot be used with"]);
    fails(&[&path[..], &["--tile", "0/2", "--region", "0,0,1,1", "-o", part]].concat(), &["cannot be used with"]);
    fails(&[&path[..], &["--tile", "0/2", "-o", png]].concat(), &["--tile renders a part", "x.png"]);
    fails(&[&path[..], &["--checkpoint", png, "-o", png]].concat(), &["--checkpoint", "FILE.illumpart"]);
    fails(&[&path[..], &["--preview", part, "-o", png]].concat(), &["--preview", "x.illumpart", ".png or .exr"]);
    let raytrace = ["render", CORNELL, "--size", "32x32", "--shading", "raytrace"];
    fails(
        &[&raytrace[..], &["--tile", "0/2", "-o", png]].concat(),
        &["--tile applies to --shading path, not raytrace"],
    );
    fails(&["render", CORNELL, "--stats", "-o", png], &["--stats applies to --shading raytrace or path"]);
    fails(&["render", CORNELL, "--shading", "phong", "--checkpoint", part, "-o", png], &["--checkpoint applies"]);
    assert_eq!(fs::read_dir(&dir).unwrap().count(), 0, "nothing is written");
    let help = String::from_utf8(ok(&["--help"]).stdout).unwrap();
    assert!(help.contains("merge"), "{help}");
    let help = String::from_utf8(ok(&["render", "--help"]).stdout).unwrap();
    for flag in ["--tile", "--region", "--spp-range", "--checkpoint", "--preview", "--pass-spp", "--stats"] {
        assert!(help.contains(flag), "`{flag}` not in: {help}");
    }
}

#[test]
fn progressive_passes_write_a_preview_and_a_checkpoint_of_the_same_samples() {
    let dir = scratch("progressive");
    let p = |name: &str| dir.join(name);
    cornell(&p("single.illumpart"), &["--spp", "7"]);
    cornell(&p("single.exr"), &["--spp", "7"]);
    let (ck, pv) = (p("ck.illumpart"), p("preview.exr"));
    cornell(&p("out.exr"), &["--spp", "7", "--pass-spp", "2", "--checkpoint", s(&ck), "--preview", s(&pv)]);
    // Passes of 1, 1, 2, 2, 1 samples add up to the one-pass bits.
    assert_eq!(fs::read(p("out.exr")).unwrap(), fs::read(p("single.exr")).unwrap());
    assert_eq!(fs::read(&pv).unwrap(), fs::read(p("single.exr")).unwrap());
    assert_eq!(fs::read(&ck).unwrap(), fs::read(p("single.illumpart")).unwrap());
    // A tile's preview is the whole picture: the tile's pixels, the background elsewhere.
    let tile_preview = p("tile.png");
    cornell(&p("tile.illumpart"), &["--spp", "2", "--tile", "1/2", "--preview", s(&tile_preview)]);
    cornell(&p("whole.png"), &["--spp", "2"]);
    let tile = illum_imageio::load_png(&tile_preview, illum_imageio::Transfer::Identity).unwrap();
    let whole = illum_imageio::load_png(&p("whole.png"), illum_imageio::Transfer::Identity).unwrap();
    assert_eq!((tile.width, tile.height), (32, 32));
    for y in 0..32 {
        for x in 0..32 {
            let expect = if y >= 16 { whole.get(x, y) } else { illum_core::Color::BLACK };
            assert_eq!(tile.get(x, y), expect, "({x}, {y})");
        }
    }
}

/// Waits at most `limit` for `path` to exist.
fn wait_for(path: &Path, child: &mut std::process::Child, limit: Duration) {
    let start = Instant::now();
    while !path.exists() {
        assert!(child.try_wait().unwrap().is_none(), "illum ended before writing {}", path.display());
        if start.elapsed() > limit {
            let _ = child.kill();
            panic!("no {} within {limit:?}", path.display());
        }
        sleep(Duration::from_millis(10));
    }
}

#[test]
fn an_interrupted_render_keeps_its_last_checkpoint_which_resumes_exactly() {
    let dir = scratch("interrupt");
    let p = |name: &str| dir.join(name);
    let (ck, pv, out) = (p("ck.illumpart"), p("preview.png"), p("out.png"));
    fs::write(&out, b"precious").unwrap();
    // Far more samples than the test waits for, in passes of at most 2.
    let mut child = Command::new(env!("CARGO_BIN_EXE_illum"))
        .args(["-q", "render", CORNELL, "--shading", "path", "--size", "32x32", "--seed", "3", "--spp", "1000000"])
        .args(["--pass-spp", "2", "--threads", "1", "--checkpoint", s(&ck), "--preview", s(&pv), "-o", s(&out)])
        .stderr(Stdio::piped())
        .spawn()
        .expect("the illum binary starts");
    wait_for(&ck, &mut child, Duration::from_secs(60));
    sleep(Duration::from_millis(100));
    let status = Command::new("kill").arg("-INT").arg(child.id().to_string()).status().unwrap();
    assert!(status.success());
    let status = child.wait().unwrap();
    let err = std::io::read_to_string(child.stderr.take().unwrap()).unwrap();
    assert_eq!(status.code(), Some(130), "{err}");
    assert!(err.contains("interrupted") && err.contains("ck.illumpart holds samples 0.."), "{err}");
    assert_eq!(fs::read(&out).unwrap(), b"precious");
    let part = Part::decode(&fs::read(&ck).unwrap()[..]).expect("the checkpoint is complete");
    let k = part.header.samples.end;
    assert!(part.header.samples.start == 0 && k >= 1, "{:?}", part.header.samples);
    assert!(err.contains(&format!("holds samples 0..{k}")), "the message names the last checkpoint: {err}");
    let names: Vec<String> =
        fs::read_dir(&dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into()).collect();
    assert_eq!(names.len(), 3, "no temporary file is left: {names:?}");
    // The checkpoint is exactly samples 0..k: the same bytes as a fresh part of them, and with
    // the samples k..k+2 rendered later it merges into the (k+2)-sample run.
    let n = k + 2;
    cornell(&p("fresh.illumpart"), &["--spp-range", &format!("0..{k}")]);
    assert_eq!(fs::read(&ck).unwrap(), fs::read(p("fresh.illumpart")).unwrap());
    cornell(&p("rest.illumpart"), &["--spp-range", &format!("{k}..{n}")]);
    cornell(&p("single.png"), &["--spp", &n.to_string()]);
    ok(&["merge", s(&ck), s(&p("rest.illumpart")), "-o", s(&p("resumed.png"))]);
    assert_eq!(fs::read(p("resumed.png")).unwrap(), fs::read(p("single.png")).unwrap());
    assert_eq!(&fs::read(&pv).unwrap()[1..4], b"PNG", "the preview is a complete PNG");
}

/// The value after `name: ` in a `--stats` report.
fn stat(report: &str, name: &str) -> String {
    let line =
        report.lines().find(|l| l.starts_with(&format!("{name}: "))).unwrap_or_else(|| panic!("no {name}: {report}"));
    line[name.len() + 2..].to_owned()
}

/// The `n`-th number (0-based) in `text`.
fn number(text: &str, n: usize) -> f64 {
    text.split(|c: char| !(c.is_ascii_digit() || c == '.' || c == 'e' || c == '-'))
        .filter(|t| t.chars().next().is_some_and(|c| c.is_ascii_digit()))
        .nth(n)
        .unwrap_or_else(|| panic!("no number {n} in {text}"))
        .parse()
        .unwrap()
}

/// A closed diffuse box seen from inside, with two point lights inside it: every ray hits.
const CLOSED_BOX: &str = "[camera]\neye = [0, 0, 0.5]\ntarget = [0, 0, -1]\nfov = 90\nnear = 0.01\n\n\
    [lighting]\ntwo_sided = true\n\n\
    [[light]]\ntype = \"point\"\nposition = [0.3, 0.2, 0.1]\n\n\
    [[light]]\ntype = \"point\"\nposition = [-0.5, -0.4, 0.2]\n\n\
    [[object]]\nshape = \"cube\"\nscale = 4\n\n[render]\nwidth = 16\nheight = 12\n";

#[test]
fn stats_count_every_ray_and_the_bvhs_memory() {
    let dir = scratch("stats");
    let scene = dir.join("closed.toml");
    fs::write(&scene, CLOSED_BOX).unwrap();
    let out = dir.join("out.png");
    let run = |more: &[&str]| {
        let o = ok(&[&["render", s(&scene), "-o", s(&out), "--stats"][..], more].concat());
        String::from_utf8(o.stdout).unwrap()
    };
    let pixels = 16 * 12;
    // In the closed box, a path of d ≤ 2 bounces (before Russian roulette starts at 3) casts
    // per sample one primary ray, d secondary rays and one shadow ray per light at each of its
    // first d hits: rays per pixel = spp × (1 + d + 2d).
    for (depth, spp) in [(0u32, 3u32), (1, 3), (2, 2)] {
        let r = run(&["--shading", "path", "--depth", &depth.to_string(), "--spp", &spp.to_string()]);
        let rays = stat(&r, "rays");
        let (d, n) = (f64::from(depth), f64::from(spp));
        assert_eq!(number(&rays, 1), f64::from(pixels * spp), "primary: {r}");
        assert_eq!(number(&rays, 2), pixels as f64 * n * d, "secondary: {r}");
        assert_eq!(number(&rays, 3), pixels as f64 * n * 2.0 * d, "shadow: {r}");
        assert_eq!(number(&rays, 0), number(&rays, 1) + number(&rays, 2) + number(&rays, 3), "{r}");
        assert_eq!(number(&stat(&r, "rays per pixel"), 0), n * (1.0 + 3.0 * d), "{r}");
        assert_eq!(number(&stat(&r, "rays per sample"), 0), 1.0 + 3.0 * d, "{r}");
        // rays/s is the count over the tracing time, both as printed.
        let rate = stat(&r, "rays/s");
        let expect = number(&rays, 0) / number(&rate, 1);
        assert!((number(&rate, 0) / expect - 1.0).abs() < 0.01 || number(&rate, 1) < 1e-3, "{r}");
    }
    // Whitted at depth 0 with 2×2 samples: a primary ray and one shadow ray per light each.
    let r = run(&["--shading", "raytrace", "--depth", "0", "--spp", "4"]);
    assert_eq!(number(&stat(&r, "rays"), 0), f64::from(pixels * 4 * 3), "{r}");
    assert_eq!(number(&stat(&r, "rays per pixel"), 0), 12.0, "{r}");
    // The cube: 12 triangles in packets of at most four, 160 bytes each; the total is the sum
    // of its parts and bytes per primitive × triangles.
    let bvh = stat(&r, "bvh");
    assert_eq!((number(&bvh, 0), number(&bvh, 2)), (12.0, 0.0), "{r}");
    let packets = number(&bvh, 5);
    assert!((3.0..=12.0).contains(&packets), "{r}");
    let mem = stat(&r, "bvh memory");
    let total = number(&mem, 0);
    assert!(total > 0.0);
    assert_eq!(total, number(&mem, 1) + number(&mem, 2) + number(&mem, 3), "{r}");
    assert_eq!(number(&mem, 2), 160.0 * packets, "{r}");
    assert!((number(&stat(&r, "bvh bytes per primitive"), 0) * 12.0 - total).abs() < 0.01, "{r}");
    assert!(number(&stat(&r, "bvh build"), 0) >= 0.0);
    // The Cornell box's 46 triangles (as `illum info` counts them) are all in the tree.
    let o = ok(&["render", CORNELL, "--shading", "path", "--size", "8x8", "--spp", "1", "--stats", "-o", s(&out)]);
    let r = String::from_utf8(o.stdout).unwrap();
    let info = String::from_utf8(ok(&["info", CORNELL]).stdout).unwrap();
    assert!(info.contains("triangles: 46"), "{info}");
    assert_eq!(number(&stat(&r, "bvh"), 0), 46.0, "{r}");
    assert_eq!(number(&stat(&r, "rays"), 1), 64.0, "one primary ray per pixel and sample: {r}");
}

#[test]
fn illum_stats_is_render_stats_with_the_image_optional() {
    let dir = scratch("stats-command");
    let scene = dir.join("closed.toml");
    fs::write(&scene, CLOSED_BOX).unwrap();
    // Whitted by default, the same counts as `render --stats`, and nothing written.
    let o = ok(&["stats", s(&scene), "--depth", "0", "--spp", "4"]);
    let r = String::from_utf8(o.stdout).unwrap();
    assert_eq!(number(&stat(&r, "rays"), 0), f64::from(16 * 12 * 4 * 3), "{r}");
    assert_eq!(number(&stat(&r, "bvh"), 0), 12.0, "{r}");
    assert_eq!(fs::read_dir(&dir).unwrap().count(), 1, "only the scene file is there");
    // Path tracing, a tile of it, and with -o the image too.
    let r =
        String::from_utf8(ok(&["stats", s(&scene), "--shading", "path", "--spp", "2", "--depth", "0"]).stdout).unwrap();
    assert_eq!(number(&stat(&r, "rays"), 1), f64::from(16 * 12 * 2), "{r}");
    let r = String::from_utf8(ok(&["stats", s(&scene), "--shading", "path", "--spp", "1", "--tile", "0/2"]).stdout)
        .unwrap();
    assert_eq!(number(&stat(&r, "rays"), 1), f64::from(16 * 6), "{r}");
    let out = dir.join("seen.png");
    ok(&["stats", s(&scene), "-o", s(&out)]);
    assert!(out.is_file());
    fails(
        &["stats", s(&scene), "--shading", "gouraud"],
        &["illum stats traces rays: --shading raytrace or path, not gouraud"],
    );
    fails(&["render", s(&scene), "--shading", "raytrace"], &["--output <FILE>"]);
}
