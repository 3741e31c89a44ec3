#!/bin/bash
# One MPI job: R replicas of a scene spread over the job's ranks (threads inside a rank), merged by rank 0 at
# every checkpoint (partial fields) and at the end. Resubmit the same script to continue after a time limit:
# it resumes when the folder already holds the set.
#   sbatch --ntasks=64 scripts/slurm/mpi-job.sbatch assets/scenes/paper-two.toml /scratch/$USER/paper-two 64 3000
#SBATCH --job-name=vibrobed
#SBATCH --ntasks=64
#SBATCH --cpus-per-task=1
#SBATCH --mem-per-cpu=1G
#SBATCH --time=24:00:00
#SBATCH --output=%x-%j.out
#SBATCH --signal=TERM@300
# SIGTERM 5 minutes before the limit: every replica writes its checkpoint and rank 0 the partial merge.
set -euo pipefail
scene=$1; out=$2; replicas=${3:-$SLURM_NTASKS}; seconds=${4:-}
args=(run "$scene" --out "$out" --replicas "$replicas" --quiet)
[ -n "$seconds" ] && args+=(--seconds "$seconds")
[ -d "$out/replicas" ] && args+=(--resume)
# srun starts the ranks through PMI/PMIx; vibrobed joins the job when it sees them. With OpenMPI's mpirun
# instead: mpirun -np "$SLURM_NTASKS" vibrobed "${args[@]}".
srun vibrobed "${args[@]}"
