#!/bin/bash
# One task of an animation (a scene with `frames` and an `orbit` or `keyframes`): the array's
# tasks deal out the (frame, shard) pairs in turn, SHARDS_PER_FRAME sample shards of every
# frame (`render --shard-from-env --split frames`), each written as a partial render,
# frame-FFFF-SSSS.partial.exr, in the shared directory OUT. With an array of
# frames × SHARDS_PER_FRAME tasks, each task renders one pair; with fewer, some render several.
# Checkpoints every CHECKPOINT let a killed or requeued task continue. Submitted by
# submit-animation.sh, which adds the merge job (one image per frame).
#
#   sbatch --array=0-N deploy/slurm/animation.sbatch SCENE OUT [RENDER OPTIONS...]
#
# Arguments and environment as in still.sbatch, and SHARDS_PER_FRAME (default 1).
#SBATCH --job-name=raytracer-animation
#SBATCH --requeue
#SBATCH --open-mode=append
#SBATCH --cpus-per-task=1
set -euo pipefail
if (($# < 2)); then
  echo "usage: sbatch --array=0-N animation.sbatch SCENE OUT [RENDER OPTIONS...]" >&2
  exit 2
fi
scene=$1 out=$2
shift 2
mkdir -p "$out"
exec "${RAYTRACER:-raytracer}" render "$scene" --shard-from-env --split frames \
  --shards-per-frame "${SHARDS_PER_FRAME:-1}" --partial \
  --checkpoint-every "${CHECKPOINT:-60s}" "$@" -o "$out/frame-{frame}-{shard}.partial.exr"
