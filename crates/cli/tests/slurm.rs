//! A real render farm on this machine: starts a one-node Slurm cluster (Debian's slurm-wlm and
//! munge, by scripts/slurm/local-cluster.sh), submits Cornell's box with docs/farm.md's
//! template (scripts/slurm/submit.sh) as a job array of 16 tiles plus a merge job that depends
//! on it, and checks that the merged image has the bytes of a single run.
//!
//! Slurm is a requirement of the test suite (scripts/test.sh installs it): without it this test
//! fails, saying what to install; it does not skip.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::thread::sleep;
use std::time::{Duration, Instant};

const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");

/// The scene and options the farm renders: small, so that the 16 tasks take seconds.
const SCENE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenes/15_cornell_box.toml");
const RENDER: [&str; 6] = ["--size", "64x64", "--spp", "4", "--seed", "11"];

/// The one-node cluster; stopped (daemons ended by their pid files) when dropped, also when
/// the test fails.
struct Cluster {
    dir: PathBuf,
    conf: String,
}

impl Cluster {
    fn start(dir: &Path) -> Cluster {
        let o = run(Command::new(script("local-cluster.sh")).arg("start").arg(dir));
        assert!(
            o.status.success(),
            "cannot start a one-node Slurm cluster (install Debian's slurm-wlm and munge: \
             scripts/install-slurm.sh):\n{}",
            String::from_utf8_lossy(&o.stderr)
        );
        let out = String::from_utf8_lossy(&o.stdout);
        let conf = out
            .lines()
            .find_map(|l| l.strip_prefix("export SLURM_CONF="))
            .unwrap_or_else(|| panic!("local-cluster.sh printed no SLURM_CONF: {out}"))
            .to_owned();
        Cluster { dir: dir.to_owned(), conf }
    }

    /// A Slurm command against this cluster.
    fn command(&self, program: &str) -> Command {
        let mut c = Command::new(program);
        c.env("SLURM_CONF", &self.conf);
        c
    }

    /// The state of job `id` (`scontrol show job`), e.g. `COMPLETED`.
    fn job_state(&self, id: &str) -> String {
        let o = run(self.command("scontrol").args(["show", "job", id]));
        let text = String::from_utf8_lossy(&o.stdout);
        text.split_whitespace().find_map(|w| w.strip_prefix("JobState=")).unwrap_or("UNKNOWN").to_owned()
    }

    /// The last lines of the daemons' logs, for a failure message.
    fn logs(&self) -> String {
        let mut s = String::new();
        for name in ["slurmctld.log", "slurmd.log", "munged.log"] {
            let text = fs::read_to_string(self.dir.join("log").join(name)).unwrap_or_default();
            let lines: Vec<&str> = text.lines().collect();
            s += &format!("--- {name}\n{}\n", lines[lines.len().saturating_sub(15)..].join("\n"));
        }
        s
    }
}

impl Drop for Cluster {
    fn drop(&mut self) {
        let _ = Command::new(script("local-cluster.sh")).arg("stop").arg(&self.dir).output();
    }
}

fn script(name: &str) -> PathBuf {
    Path::new(ROOT).join("scripts/slurm").join(name)
}

fn run(c: &mut Command) -> Output {
    c.output().unwrap_or_else(|e| panic!("cannot run {c:?}: {e}"))
}

#[test]
fn a_slurm_job_array_of_16_tiles_and_a_merge_gives_the_single_run() {
    for program in ["munged", "slurmctld", "slurmd", "sbatch", "scontrol", "sinfo"] {
        let found = Command::new("sh").arg("-c").arg(format!("command -v {program}")).output();
        assert!(
            found.is_ok_and(|o| o.status.success()),
            "`{program}` is not installed: this test needs Slurm (Debian's slurm-wlm and munge; \
             scripts/install-slurm.sh installs them, and scripts/test.sh runs it as root)"
        );
    }
    // A short path: munge's socket lives in it, and a Unix socket's path is limited to 107 bytes.
    let dir = std::env::temp_dir().join(format!("illum-slurm-{}", std::process::id()));
    let _ = fs::remove_dir_all(&dir);
    fs::create_dir_all(&dir).unwrap();
    let cluster = Cluster::start(&dir.join("cluster"));
    let illum = env!("CARGO_BIN_EXE_illum");
    let output = dir.join("farm.exr");

    let o = run(cluster
        .command(script("submit.sh").to_str().unwrap())
        .args(["-n", "16", "-b", illum, SCENE])
        .arg(&output)
        .arg("--")
        .args(RENDER));
    assert!(o.status.success(), "submit.sh failed: {}", String::from_utf8_lossy(&o.stderr));
    let ids = String::from_utf8_lossy(&o.stdout).into_owned();
    let (array, merge) = ids.trim().split_once(' ').unwrap_or_else(|| panic!("submit.sh printed `{ids}`"));

    let start = Instant::now();
    let limit = Duration::from_secs(240);
    let state = loop {
        let state = cluster.job_state(merge);
        if ["COMPLETED", "FAILED", "CANCELLED", "TIMEOUT", "NODE_FAIL", "OUT_OF_MEMORY"].contains(&state.as_str()) {
            break state;
        }
        assert!(
            start.elapsed() < limit,
            "the merge job {merge} is {state} after {limit:?}; tiles: {}\n{}",
            cluster.job_state(array),
            cluster.logs()
        );
        sleep(Duration::from_millis(250));
    };
    let parts = output.with_extension("exr.parts");
    let merge_log = fs::read_to_string(parts.join("merge.log")).unwrap_or_default();
    assert_eq!(state, "COMPLETED", "merge job {merge}: {merge_log}\n{}", cluster.logs());
    assert!(merge_log.contains("merged 16 parts into 64x64, 4 samples per pixel"), "{merge_log}");
    for i in 0..16 {
        assert!(parts.join(format!("tile-{i}.illumpart")).is_file(), "tile {i} was rendered by its task");
    }

    let single = dir.join("single.exr");
    let o =
        run(Command::new(illum).args(["-q", "render", SCENE, "--shading", "path"]).args(RENDER).arg("-o").arg(&single));
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(fs::read(&output).unwrap() == fs::read(&single).unwrap(), "the farm's image differs from the single run's");
    drop(cluster);
    let _ = fs::remove_dir_all(&dir);
}
