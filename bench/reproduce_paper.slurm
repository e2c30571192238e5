#!/bin/bash
# `make reproduce-all SCALE=paper` through Slurm: the training runs under
# mpirun on every task of the allocation (one rank per task, THREADS threads
# per rank); the analysis stages run on the first node with the same threads.
# Results are bit-identical whatever the ranks and threads (README.md,
# "Training"). Submit from the repository root, after `make deps` (or with the
# cluster's modules for the same libraries) and a first `make`:
#
#   sbatch bench/reproduce_paper.slurm
#   sbatch --ntasks=128 --cpus-per-task=2 bench/reproduce_paper.slurm
#
# Interrupted (time limit, preemption)? Submit it again: finished runs are
# skipped, interrupted ones resume from their last checkpoint, finished
# stages are not rerun (results/paper/.pipeline/). The time limit below is a
# placeholder: the paper scale has not been run to the end on any machine yet.
#SBATCH --job-name=hrlq-paper
#SBATCH --ntasks=64
#SBATCH --cpus-per-task=1
#SBATCH --time=24:00:00
#SBATCH --output=results/slurm-%j.out
#SBATCH --requeue
set -euo pipefail
cd "${SLURM_SUBMIT_DIR:-.}"
mkdir -p results
# mpirun (Open MPI) reads the allocation from Slurm: no host file needed. At
# the time limit Slurm sends SIGTERM to every process of the job, which hrl
# handles (temporaries removed; the checkpoints on disk stay good).
exec make reproduce-all SCALE=paper \
  MPI_RANKS="${SLURM_NTASKS:-64}" THREADS="${SLURM_CPUS_PER_TASK:-1}" JOBS="${SLURM_CPUS_PER_TASK:-1}" \
  MPIRUN="${MPIRUN:-mpirun}" MPIRUN_FLAGS="${MPIRUN_FLAGS:-}"
