#!/bin/sh
# Ray casting: illum-accel against Embree 3 on the same mesh and the same rays, side by side.
#
#   scripts/bench-accel.sh [ROUNDS] [-- extra arguments for both programs]
#
# Runs the benchmarks alternately ROUNDS times (default 3): illum, illum with transparent huge
# pages (GLIBC_TUNABLES=glibc.malloc.hugetlb=1: glibc's malloc asks for them with madvise, as
# Embree's allocator does by itself), Embree; each with 1 and 2 threads. Prints markdown tables
# of the medians and of the best round, with the ratios illum / Embree. Every program already
# reports the median of its own repeats. Raw lines go to target/bench-accel/results.txt.
# Needs libembree-dev (apt) and a C compiler.
# Example: scripts/bench-accel.sh 3 -- --level 9 --repeat 3
set -eu
cd "$(dirname "$0")/.."
rounds=${1:-3}
[ $# -gt 0 ] && shift
[ "${1:-}" = "--" ] && shift
args=${*:---level 9 --repeat 3}
out=target/bench-accel
mkdir -p "$out"
results=$out/results.txt
: > "$results"

bench/embree/build.sh
cargo bench -p illum-accel --bench rays --no-run >/dev/null 2>&1 || cargo bench -p illum-accel --bench rays --no-run
illum_bin=$(cargo bench -p illum-accel --bench rays --no-run --message-format=json 2>/dev/null |
    sed -n 's/.*"executable":"\([^"]*\)".*/\1/p' | tail -n 1)
[ -x "$illum_bin" ] || { echo "cannot find the rays bench executable" >&2; exit 1; }

echo "machine: $(nproc) cores, $(sed -n 's/^model name\s*: //p' /proc/cpuinfo | head -n 1); load before: $(cut -d' ' -f1-3 /proc/loadavg)" | tee -a "$results"
i=1
while [ "$i" -le "$rounds" ]; do
    # shellcheck disable=SC2086
    "$illum_bin" $args --threads 1,2 | sed "s/^/round=$i /" | tee -a "$results"
    # shellcheck disable=SC2086
    GLIBC_TUNABLES=glibc.malloc.hugetlb=1 "$illum_bin" $args --threads 1,2 |
        sed "s/^illum/illum_thp/; s/^/round=$i /" | tee -a "$results"
    # shellcheck disable=SC2086
    bench/embree/embree_bench $args --threads 1,2 | sed "s/^/round=$i /" | tee -a "$results"
    i=$((i + 1))
done
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)" | tee -a "$results"

# Medians and best rounds of each metric, per program and thread count; then the tables.
awk '
function sort(list, a,    n, i, j, t) {
    n = split(list, a, " ")
    for (i = 2; i <= n; i++) { t = a[i]; for (j = i - 1; j >= 1 && a[j] + 0 > t + 0; j--) a[j + 1] = a[j]; a[j + 1] = t }
    return n
}
function median(list,    a, n) { n = sort(list, a); return n % 2 ? a[(n + 1) / 2] : (a[n / 2] + a[n / 2 + 1]) / 2 }
# Best: the smallest build time, the largest rate.
function best(list, metric,    a, n) { n = sort(list, a); return metric ~ /^build/ ? a[1] : a[n] }
function row(label, metric, stat, prog,    line, t, a, b) {
    line = "| " label
    for (t = 1; t <= 2; t++) {
        a = stat == "median" ? median(vals[prog, t, metric]) : best(vals[prog, t, metric], metric)
        b = stat == "median" ? median(vals["embree", t, metric]) : best(vals["embree", t, metric], metric)
        line = line sprintf(" | %.3f | %.3f | %.2f", a, b, b > 0 && a > 0 ? (metric ~ /^build/ ? b / a : a / b) : 0)
    }
    print line " |"
}
/^round=/ {
    prog = $2
    for (f = 3; f <= NF; f++) { split($f, kv, "="); v[kv[1]] = kv[2] }
    threads = v["threads"]
    hash[prog] = v["mesh_hash"]
    tris = v["triangles"]
    if (prog == "embree") version = v["version"]; else branching = v["branching"]
    n = split("build_s build_cpu_s primary_mrays random_mrays shadow_mrays primary_cpu_mrays random_cpu_mrays shadow_cpu_mrays", m, " ")
    for (k = 1; k <= n; k++) vals[prog, threads, m[k]] = vals[prog, threads, m[k]] " " v[m[k]]
    hits[prog] = sprintf("primary %s/%s, random %s/%s, shadow %s", v["primary_hits"], v["primary_rays"], v["random_hits"], v["random_rays"], v["shadow_hits"])
}
END {
    printf "\n%s triangles; illum %s nodes; Embree %s; mesh hash illum %s, Embree %s (%s)\n", tris, branching, version, hash["illum"], hash["embree"], hash["illum"] == hash["embree"] ? "identical meshes" : "MESHES DIFFER"
    printf "hits: illum %s; Embree %s\n", hits["illum"], hits["embree"]
    split("build_s build_cpu_s primary_mrays random_mrays shadow_mrays primary_cpu_mrays random_cpu_mrays shadow_cpu_mrays", m, " ")
    split("BVH build (s)|BVH build, CPU time of all threads (s)|primary rays (M/s)|random rays (M/s)|shadow rays (M/s)|primary rays per CPU-second (M)|random rays per CPU-second (M)|shadow rays per CPU-second (M)", label, "|")
    for (s = 1; s <= 2; s++) {
        stat = s == 1 ? "median" : "best"
        for (p = 1; p <= 2; p++) {
            prog = p == 1 ? "illum" : "illum_thp"
            printf "\n%s of rounds, %s%s (ratio illum/Embree; for build time Embree/illum):\n\n", stat == "median" ? "Median" : "Best", prog == "illum" ? "illum as built" : "illum with huge pages", ""
            print "| measure | illum 1 thread | Embree 1 thread | ratio | illum 2 threads | Embree 2 threads | ratio |"
            print "|---|---:|---:|---:|---:|---:|---:|"
            for (k = 1; k <= 8; k++) row(label[k], m[k], stat, prog)
        }
    }
}' "$results"
