#!/usr/bin/env bash
# The paper's study over a Slurm cluster: one shard per array task, then the merge.
#
#   mkdir -p runs                                                     # the log files' folder
#   sbatch --array=1-20 examples/slurm/study_array.sbatch            # 60 runs: 3 per task
#   sbatch --dependency=afterok:<array job id> examples/slurm/study_merge.sbatch
#
# Every task writes its own study folder, runs/study-shards/shard<i>/, on the shared file system.
# 120 s before a task's time limit Slurm sends SIGTERM to `dempack study` (B: the batch shell, which
# exec has made dempack itself; without B: only srun job steps get it, and there are none): the
# running scenarios write their checkpoints and stop. Submit the array again and each task
# continues where it stopped (the stopped task counts as failed: submit the merge step again
# after the new array). To submit only some tasks again, give the array's full size, which
# the shard numbers depend on:  sbatch --array=3,7 --export=ALL,SHARDS=20 ...
# Extra arguments go to `dempack study` (a study file, --replicates 3, --reduced, ...). The merge
# step needs none: it reads the study from the shard folders.
#SBATCH --job-name=dempack-study
#SBATCH --cpus-per-task=4
#SBATCH --time=24:00:00
#SBATCH --signal=B:TERM@120
#SBATCH --output=runs/slurm-%A_%a.out
set -euo pipefail
: "${SLURM_ARRAY_TASK_ID:?submit with sbatch --array=1-N}"
: "${SLURM_ARRAY_TASK_COUNT:?submit with sbatch --array=1-N}"
DEMPACK=${DEMPACK:-build/release/bin/dempack}
i=$SLURM_ARRAY_TASK_ID
# The number of shards: the array's size, unless SHARDS says it (a partial resubmission's
# SLURM_ARRAY_TASK_COUNT counts only the tasks submitted again).
n=${SHARDS:-$SLURM_ARRAY_TASK_COUNT}
# OpenMP threads = the task's cores; results do not depend on the count.
exec "$DEMPACK" study "$@" --shard "$i/$n" --threads "${SLURM_CPUS_PER_TASK:-1}" --no-plots \
  --out "runs/study-shards/shard$i"
