#!/bin/bash
# The paper's experiment as a Slurm job array: one shard per array task, all into one
# PostgreSQL store, then the merge once every shard is done. Not run by the test suite.
#
#   export BINPICK_STORE=postgresql://binpick@db.cluster/experiments
#   jid=$(sbatch --parsable --array=0-7 benchmarks/cluster/experiment.slurm)
#   sbatch --dependency=afterok:$jid benchmarks/cluster/experiment.slurm merge 8
#
# Array tasks must be numbered from 0 (shards are 0..N-1). Every task runs the same
# options, so every shard computes the same run id; the merge gets them too, with
# --merge --shards N. A task that fails or is requeued (--requeue) runs its shard again
# from the start: its records have uids derived from their place in the run, so the
# store keeps each once. Every shard waits for the others' step 2 before step 3, so all
# N tasks must be able to run at once (no "%" throttle below N on --array). Run from a
# checkout (robots/, objects/, the same on every node) with binpick on PATH.
#SBATCH --job-name=binpick-experiment
#SBATCH --cpus-per-task=2
#SBATCH --mem=4G
#SBATCH --time=12:00:00
#SBATCH --requeue
#SBATCH --output=binpick-experiment-%A_%a.out
set -euo pipefail
: "${BINPICK_STORE:?set BINPICK_STORE to the store, e.g. postgresql://binpick@db.cluster/experiments}"

# The experiment: the same on every task and in the merge.
experiment=(binpick experiment --cell robots/platform2.cell.yaml --seed 1
            --baseline-attempts 500000 --ab-attempts 500000 --paired 0
            --threads "${SLURM_CPUS_PER_TASK:-2}" --log "$BINPICK_STORE")

if [[ "${1:-}" == merge ]]; then
  shards=${2:?usage: experiment.slurm merge SHARDS}
  exec "${experiment[@]}" --merge --shards "$shards" --json
fi
if [[ "${SLURM_ARRAY_TASK_MIN:-0}" != 0 ]]; then
  echo "number the array from 0: --array=0-$((SLURM_ARRAY_TASK_COUNT - 1))" >&2
  exit 2
fi
# A shard waits for the others' step 2 before it learns: as long as the array may queue.
exec "${experiment[@]}" --shard "${SLURM_ARRAY_TASK_ID:?run as a job array}/${SLURM_ARRAY_TASK_COUNT}" \
  --shard-wait 43200 --quiet --json
