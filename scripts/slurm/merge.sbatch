#!/usr/bin/env bash
#SBATCH --job-name=illum-merge
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
# The merge job of illum's render farm (docs/farm.md), run once every tile task has succeeded
# (--dependency=afterok on the array): `illum merge` reassembles the $ILLUM_TILES parts in
# $ILLUM_PARTS into $ILLUM_OUTPUT, the image a single run gives, bit for bit; it names any part
# that is missing, damaged or of another render.
set -euo pipefail
: "${ILLUM:?}" "${ILLUM_PARTS:?}" "${ILLUM_TILES:?}" "${ILLUM_OUTPUT:?}"
parts=()
for ((i = 0; i < ILLUM_TILES; i++)); do
    parts+=("$ILLUM_PARTS/tile-$i.illumpart")
done
mapfile -t extra < "$ILLUM_PARTS/merge-args"
exec "$ILLUM" merge "${parts[@]}" "${extra[@]}" -o "$ILLUM_OUTPUT"
