#!/bin/bash
# One task of a high-spp still split into sample shards: task I of the array renders the I-th
# of N equal ranges of the samples per pixel (`render --shard-from-env`, N the array's size) and
# writes it as a partial render, still-NNNN.partial.exr, in the shared directory OUT.
# A checkpoint of the task's samples is written over that file every CHECKPOINT, so a task that
# is killed, pre-empted or requeued (`--requeue`) continues from its last checkpoint when it
# runs again. Submitted by submit-still.sh, which adds the merge job; by hand:
#
#   sbatch --array=0-15 deploy/slurm/still.sbatch SCENE OUT [RENDER OPTIONS...]
#
# SCENE is the scene file, OUT a directory every node sees; RENDER OPTIONS go to `render`
# (such as --spp 4096 --width 3840 --height 2160 --backend gpu). From the environment:
# RAYTRACER (the binary, default `raytracer` on the PATH), CHECKPOINT (default 60s).
#SBATCH --job-name=raytracer-still
#SBATCH --requeue
#SBATCH --open-mode=append
#SBATCH --cpus-per-task=1
set -euo pipefail
if (($# < 2)); then
  echo "usage: sbatch --array=0-N still.sbatch SCENE OUT [RENDER OPTIONS...]" >&2
  exit 2
fi
scene=$1 out=$2
shift 2
mkdir -p "$out"
exec "${RAYTRACER:-raytracer}" render "$scene" --shard-from-env \
  --checkpoint-every "${CHECKPOINT:-60s}" "$@" -o "$out/still-{shard}.partial.exr"
