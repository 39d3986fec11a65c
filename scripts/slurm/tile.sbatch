#!/usr/bin/env bash
#SBATCH --job-name=illum-tile
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
# One task of illum's render-farm job array (docs/farm.md): array task i path traces tile i
# of $ILLUM_TILES of $ILLUM_SCENE into $ILLUM_PARTS/tile-i.illumpart, with the render options
# that submit.sh saved in $ILLUM_PARTS/render-args (one a line). The part is written
# atomically, so a task that fails or is cancelled leaves no half-written part.
set -euo pipefail
: "${ILLUM:?}" "${ILLUM_SCENE:?}" "${ILLUM_PARTS:?}" "${ILLUM_TILES:?}"
i=${SLURM_ARRAY_TASK_ID:?not an array task: submit with sbatch --array=0-$((ILLUM_TILES - 1))}
mapfile -t extra < "$ILLUM_PARTS/render-args"
exec "$ILLUM" -q render "$ILLUM_SCENE" --shading path --tile "$i/$ILLUM_TILES" \
    --threads "${SLURM_CPUS_PER_TASK:-1}" "${extra[@]}" -o "$ILLUM_PARTS/tile-$i.illumpart"
