#!/bin/bash
# The merge job: adds every partial render (*.partial.exr) in the shared directory OUT into
# OUT/IMAGE (`{frame}` in IMAGE writes one image per frame, as for an animation). `raytracer
# merge` refuses parts of other renders, overlapping parts and an incomplete cover, so a merge
# job that fails names the part that is wrong. Submitted after the array with
# `--dependency=afterok:ARRAY` (see submit):
#
#   sbatch --dependency=afterok:ARRAY deploy/slurm/merge.sbatch OUT IMAGE [MERGE OPTIONS...]
#
# MERGE OPTIONS go to `merge` (such as --allow-partial); RAYTRACER names the binary.
#SBATCH --job-name=raytracer-merge
#SBATCH --cpus-per-task=1
set -euo pipefail
if (($# < 2)); then
  echo "usage: sbatch merge.sbatch OUT IMAGE [MERGE OPTIONS...]" >&2
  exit 2
fi
out=$1 image=$2
shift 2
shopt -s nullglob
parts=("$out"/*.partial.exr)
if ((${#parts[@]} == 0)); then
  echo "merge.sbatch: no partial renders (*.partial.exr) in $out" >&2
  exit 1
fi
exec "${RAYTRACER:-raytracer}" merge "${parts[@]}" "$@" -o "$out/$image"
