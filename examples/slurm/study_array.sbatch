#!/usr/bin/env bash
# The paper's study over a Slurm cluster: one shard per array task, then the merge.
#
#   sbatch --array=1-20 examples/slurm/study_array.sbatch            # 60 runs: 3 per task
#   sbatch --dependency=afterok:<array job id> examples/slurm/study_merge.sbatch
#
# Every task writes its own study folder, runs/study-paper-shard<i>/, on the shared file system.
# A task that hits its time limit is killed after Slurm's SIGTERM (the running scenario writes a
# checkpoint): submit the same array again and each task continues where it stopped.
# Extra arguments go to `dempack study` (a study file, --replicates 3, --reduced, ...); give the
# merge step the same ones.
#SBATCH --job-name=dempack-study
#SBATCH --cpus-per-task=4
#SBATCH --time=24:00:00
#SBATCH --signal=TERM@120
#SBATCH --output=runs/slurm-%A_%a.out
set -euo pipefail
: "${SLURM_ARRAY_TASK_ID:?submit with sbatch --array=1-N}"
: "${SLURM_ARRAY_TASK_COUNT:?submit with sbatch --array=1-N}"
DEMPACK=${DEMPACK:-build/release/bin/dempack}
i=$SLURM_ARRAY_TASK_ID
n=$SLURM_ARRAY_TASK_COUNT
# OpenMP threads = the task's cores; results do not depend on the count.
exec "$DEMPACK" study "$@" --shard "$i/$n" --threads "${SLURM_CPUS_PER_TASK:-1}" --no-plots \
  --out "runs/study-shards/shard$i"
