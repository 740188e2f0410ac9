#!/usr/bin/env bash
# The merge step of study_array.sbatch: one report (tables, CSVs, figures) from every shard folder.
#   sbatch --dependency=afterok:<array job id> examples/slurm/study_merge.sbatch
# (runs/, the log's folder, exists once the array has been submitted as study_array.sbatch says)
#SBATCH --job-name=dempack-study-merge
#SBATCH --cpus-per-task=1
#SBATCH --time=00:30:00
#SBATCH --output=runs/slurm-merge-%j.out
set -euo pipefail
DEMPACK=${DEMPACK:-build/release/bin/dempack}
exec "$DEMPACK" study --merge runs/study-shards/shard* --out runs/study-shards/merged
