#!/bin/sh
# Ray casting: illum-accel against Embree 3 on the same mesh and the same rays, side by side.
#
#   scripts/bench-accel.sh [ROUNDS] [-- extra arguments for both programs]
#
# Runs the two benchmarks alternately (illum, Embree, illum, Embree, ...) ROUNDS times (default
# 3), each with 1 and 2 threads, and prints a markdown table of the medians over the rounds
# with the ratio illum / Embree. Every program already reports the median of its own repeats.
# Raw lines go to target/bench-accel/results.txt. Needs libembree-dev (apt) and a C compiler.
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
    bench/embree/embree_bench $args --threads 1,2 | sed "s/^/round=$i /" | tee -a "$results"
    i=$((i + 1))
done
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)" | tee -a "$results"

# Medians over rounds of each metric, per program and thread count; then the table.
awk '
function median(list,    n, a, i, j, t) {
    n = split(list, a, " ")
    for (i = 2; i <= n; i++) { t = a[i]; for (j = i - 1; j >= 1 && a[j] + 0 > t + 0; j--) a[j + 1] = a[j]; a[j + 1] = t }
    return n % 2 ? a[(n + 1) / 2] : (a[n / 2] + a[n / 2 + 1]) / 2
}
/^round=/ {
    prog = $2; threads = ""
    for (f = 3; f <= NF; f++) { split($f, kv, "="); v[kv[1]] = kv[2] }
    threads = v["threads"]
    if (prog == "illum") hash_illum = v["mesh_hash"]; else hash_embree = v["mesh_hash"]
    tris = v["triangles"]
    n = split("build_s primary_mrays random_mrays shadow_mrays primary_cpu_mrays random_cpu_mrays shadow_cpu_mrays", m, " ")
    for (k = 1; k <= n; k++) vals[prog, threads, m[k]] = vals[prog, threads, m[k]] " " v[m[k]]
    hits[prog, "primary"] = v["primary_hits"] "/" v["primary_rays"]
    hits[prog, "random"] = v["random_hits"] "/" v["random_rays"]
    hits[prog, "shadow"] = v["shadow_hits"]
}
END {
    printf "\n%s triangles; mesh hash illum %s, Embree %s (%s)\n", tris, hash_illum, hash_embree, hash_illum == hash_embree ? "identical meshes" : "MESHES DIFFER"
    printf "hits: primary illum %s, Embree %s; random illum %s, Embree %s; shadow illum %s, Embree %s\n\n", hits["illum", "primary"], hits["embree", "primary"], hits["illum", "random"], hits["embree", "random"], hits["illum", "shadow"], hits["embree", "shadow"]
    print "| measure (median of rounds) | illum 1 thread | Embree 1 thread | illum/Embree | illum 2 threads | Embree 2 threads | illum/Embree |"
    print "|---|---:|---:|---:|---:|---:|---:|"
    split("build_s primary_mrays random_mrays shadow_mrays primary_cpu_mrays random_cpu_mrays shadow_cpu_mrays", m, " ")
    split("BVH build (s)|primary rays (M/s)|random rays (M/s)|shadow rays (M/s)|primary rays per CPU-second of each thread (M/s)|random rays per CPU-second of each thread (M/s)|shadow rays per CPU-second of each thread (M/s)", label, "|")
    for (k = 1; k <= 7; k++) {
        line = "| " label[k]
        for (t = 1; t <= 2; t++) {
            a = median(vals["illum", t, m[k]]); b = median(vals["embree", t, m[k]])
            line = line sprintf(" | %.3f | %.3f | %.2f", a, b, b > 0 ? a / b : 0)
        }
        print line " |"
    }
}' "$results"
