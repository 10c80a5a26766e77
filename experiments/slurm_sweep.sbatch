#!/bin/bash
# One experiment as a SLURM job array: array task I of N runs the runs k with k mod N = I
# (`swarmbench run EXPERIMENT --shard I/N`), then one dependent job merges the N shard folders
# into one results folder with the same tables as an unsharded run. From the repository root:
#
#   jid=$(sbatch --parsable --array=0-7 experiments/slurm_sweep.sbatch experiments/packet_loss.toml)
#   sbatch --dependency=afterok:$jid --kill-on-invalid-dep=yes experiments/slurm_sweep.sbatch --merge $jid
#
# Task I writes slurm-shards/<jid>/<experiment name>/shard-I-of-N/ (one folder per array job,
# so shards of different submissions never mix); the merge job writes results/<experiment name>/
# (summary.csv, summary.parquet, summary.md, steps.parquet, manifest.json; no figures: rerun
# unsharded for those). `swarmbench merge` refuses an incomplete or mixed set of shards.
# The array must be 0-(N-1) with step 1 (a `%K` limit on concurrent tasks is fine).
#
# Environment (sbatch exports the submitting shell's): SWARMBENCH the binary (default
# ./target/release/swarmbench, else `swarmbench` on PATH); SWARMBENCH_SHARDS the shard folder
# root (default slurm-shards); SWARMBENCH_OUT where merged results go (default results).
# Relative paths are relative to the directory sbatch was run from (the job's working directory).
#SBATCH --job-name=swarmbench
#SBATCH --cpus-per-task=2
#SBATCH --time=01:00:00
#SBATCH --output=swarmbench-%A_%a.log
set -euo pipefail

die() { echo "slurm_sweep.sbatch: $*" >&2; exit 2; }

if [ -n "${SWARMBENCH:-}" ]; then
  bin="$SWARMBENCH"
elif [ -x ./target/release/swarmbench ]; then
  bin=./target/release/swarmbench
else
  bin=swarmbench
fi
command -v "$bin" >/dev/null || die "swarmbench binary \`$bin\` not found (set SWARMBENCH, or build with \`cargo build --release\`)"
shards_root="${SWARMBENCH_SHARDS:-slurm-shards}"
out="${SWARMBENCH_OUT:-results}"

if [ "${1:-}" = "--merge" ]; then
  jid="${2:?usage: sbatch --dependency=afterok:JOBID slurm_sweep.sbatch --merge JOBID}"
  work="$shards_root/$jid"
  [ -d "$work" ] || die "no shard folder $work (did array job $jid run from this directory?)"
  experiments=( "$work"/*/ )
  [ "${#experiments[@]}" -eq 1 ] && [ -d "${experiments[0]}" ] || die "$work should hold exactly one experiment folder, found: ${experiments[*]}"
  name="$(basename "${experiments[0]}")"
  # The shard count and completeness come from the shards' manifests: merge checks them.
  exec "$bin" merge "$work/$name"/shard-*-of-* --out "$out/$name"
fi

experiment="${1:?usage: sbatch --array=0-(N-1) slurm_sweep.sbatch EXPERIMENT.toml}"
[ -n "${SLURM_ARRAY_TASK_ID:-}" ] || die "run as a job array (sbatch --array=0-(N-1) ...), or with --merge JOBID"
# SLURM numbers tasks by the --array range; shards are 0..N-1 of N = the range's length.
min="$SLURM_ARRAY_TASK_MIN" max="$SLURM_ARRAY_TASK_MAX" n="$SLURM_ARRAY_TASK_COUNT"
[ "${SLURM_ARRAY_TASK_STEP:-1}" = 1 ] && [ $(( max - min + 1 )) -eq "$n" ] ||
  die "--array must be a contiguous range such as 0-$(( n - 1 )) (got min $min, max $max, $n tasks, step ${SLURM_ARRAY_TASK_STEP:-1})"
i=$(( SLURM_ARRAY_TASK_ID - min ))
# Runs of a shard may go in parallel (an experiment's `parallel`): on the CPUs given to this task.
export RAYON_NUM_THREADS="${SLURM_CPUS_PER_TASK:-1}"
echo "task $SLURM_ARRAY_TASK_ID of array job $SLURM_ARRAY_JOB_ID on $(hostname): shard $i/$n of $experiment"
exec "$bin" run "$experiment" --out "$shards_root/$SLURM_ARRAY_JOB_ID" --shard "$i/$n"
