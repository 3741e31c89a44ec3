#!/bin/bash
# An array job: member K of a set of N replicas per array task, each a normal resumable run folder; join them
# with merge.sbatch (below) once all have finished. Rerunning a task resumes its member.
#   jid=$(sbatch --parsable --array=0-63 scripts/slurm/array-job.sbatch assets/scenes/paper-two.toml /scratch/$USER/paper-two 64 3000)
#   sbatch --dependency=afterok:$jid scripts/slurm/merge.sbatch /scratch/$USER/paper-two 64
#SBATCH --job-name=vibrobed-member
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
#SBATCH --mem=1G
#SBATCH --time=24:00:00
#SBATCH --output=%x-%A_%a.out
#SBATCH --signal=TERM@300
set -euo pipefail
scene=$1; out=$2; of=$3; seconds=${4:-}
k=$SLURM_ARRAY_TASK_ID
member="$out/member$k"
args=(run "$scene" --out "$member" --replica "$k" --of "$of" --quiet)
[ -n "$seconds" ] && args+=(--seconds "$seconds")
[ -f "$member/checkpoint/state.ckpt" ] && args+=(--resume)
vibrobed "${args[@]}"
