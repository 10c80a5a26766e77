#!/bin/bash
# Run one experiment's runs as a SLURM job array: task I of N runs the runs k with k mod N = I.
#   sbatch --array=0-7 experiments/slurm_sweep.sbatch experiments/packet_loss.toml
# then, once all tasks are done:
#   swarmbench merge results/packet_loss/shard-*-of-8 --out results/packet_loss
#SBATCH --job-name=swarmbench
#SBATCH --cpus-per-task=2
#SBATCH --time=01:00:00
#SBATCH --output=swarmbench-%A_%a.log
set -euo pipefail
EXPERIMENT="${1:?usage: sbatch --array=0-(N-1) slurm_sweep.sbatch EXPERIMENT.toml}"
N="${SLURM_ARRAY_TASK_COUNT:?run as a job array}"
I="${SLURM_ARRAY_TASK_ID}"
./target/release/swarmbench run "$EXPERIMENT" --out results --shard "$I/$N"
