#!/usr/bin/env bash
# Renders a scene on a Slurm cluster as a job array of N tiles plus a merge job that depends on
# them (docs/farm.md). Prints the two job ids on stdout ("ARRAY MERGE"); the parts and the
# jobs' logs go to OUTPUT.parts/.
#
#   scripts/slurm/submit.sh [-n TILES] [-b ILLUM] [--srgb] SCENE OUTPUT [-- RENDER_OPTIONS...]
#
#   -n TILES   tiles (array tasks), default 16
#   -b ILLUM   the illum binary, as the compute nodes see it (default: `illum` on PATH)
#   --srgb     write a PNG OUTPUT with the sRGB transfer function
#   RENDER_OPTIONS go to every `illum render` (e.g. --size 512x512 --spp 256 --seed 1).
#
# SCENE, OUTPUT and ILLUM must be on a file system the nodes share. sbatch's own settings
# (partition, time limit, account) come from its environment: SBATCH_PARTITION,
# SBATCH_TIMELIMIT, SBATCH_ACCOUNT, ...
set -euo pipefail

usage() { echo "usage: $0 [-n TILES] [-b ILLUM] [--srgb] SCENE OUTPUT [-- RENDER_OPTIONS...]" >&2; exit 2; }

tiles=16
illum=illum
merge_args=()
while [ $# -gt 0 ]; do
    case $1 in
    -n) tiles=${2:?-n needs a number}; shift 2 ;;
    -b) illum=${2:?-b needs a path}; shift 2 ;;
    --srgb) merge_args+=(--srgb); shift ;;
    -h | --help) usage ;;
    -*) echo "submit.sh: unknown option $1" >&2; usage ;;
    *) break ;;
    esac
done
[ $# -ge 2 ] || usage
scene=$1
output=$2
shift 2
if [ $# -gt 0 ]; then
    [ "$1" = -- ] || usage
    shift
fi
case $tiles in
'' | *[!0-9]* | 0) echo "submit.sh: -n $tiles: the number of tiles must be a positive integer" >&2; exit 2 ;;
esac
[ -f "$scene" ] || { echo "submit.sh: $scene: no such scene file" >&2; exit 2; }
here=$(cd "$(dirname "$0")" && pwd)
illum=$(command -v "$illum" || true)
[ -n "$illum" ] || { echo "submit.sh: the illum binary is not found; pass it with -b" >&2; exit 2; }
abs() { echo "$(cd "$(dirname "$1")" && pwd)/$(basename "$1")"; }
scene=$(abs "$scene")
output=$(abs "$output")
parts=$output.parts
mkdir -p "$parts"
rm -f "$parts"/tile-*.illumpart
printf '%s\n' "$@" > "$parts/render-args"
[ $# -gt 0 ] || : > "$parts/render-args"
printf '%s\n' "${merge_args[@]}" > "$parts/merge-args"
[ ${#merge_args[@]} -gt 0 ] || : > "$parts/merge-args"

# Check the scene and options once here, on one pixel, so that a typo fails now, not in N tasks.
"$illum" -q render "$scene" --shading path --region 0,0,1,1 "$@" -o "$parts/check.illumpart"
rm -f "$parts/check.illumpart"

export ILLUM=$illum ILLUM_SCENE=$scene ILLUM_PARTS=$parts ILLUM_TILES=$tiles ILLUM_OUTPUT=$output
array=$(sbatch --parsable --array="0-$((tiles - 1))" --output="$parts/tile-%a.log" "$here/tile.sbatch")
array=${array%%;*}
merge=$(sbatch --parsable --dependency="afterok:$array" --output="$parts/merge.log" "$here/merge.sbatch")
merge=${merge%%;*}
echo "submit.sh: tiles: job array $array (0-$((tiles - 1))); merge: job $merge -> $output" >&2
echo "$array $merge"
