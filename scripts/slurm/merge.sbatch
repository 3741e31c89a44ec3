#!/bin/bash
# Joins the N members of an array job (array-job.sbatch) into OUT/merged, in replica order: bit-identical to
# the same set run as one MPI job or with --replicas on one machine. Refuses a missing or duplicated member by
# name. Add --reference DIR (a no-intruder run of the same bed) for the Δ fields.
#SBATCH --job-name=vibrobed-merge
#SBATCH --ntasks=1
#SBATCH --mem=4G
#SBATCH --time=1:00:00
#SBATCH --output=%x-%j.out
set -euo pipefail
out=$1; of=$2; shift 2
members=()
for k in $(seq 0 $((of - 1))); do members+=("$out/member$k"); done
vibrobed merge "$out/merged" "${members[@]}" "$@"
