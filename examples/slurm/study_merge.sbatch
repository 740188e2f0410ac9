#!/usr/bin/env bash
# The merge step of study_array.sbatch: one report (tables, CSVs, figures) from every shard folder.
#   sbatch --dependency=afterok:<array job id> examples/slurm/study_merge.sbatch
#SBATCH --job-name=dempack-study-merge
#SBATCH --cpus-per-task=1
#SBATCH --time=00:30:00
#SBATCH --output=runs/slurm-merge-%j.out
set -euo pipefail
DEMPACK=${DEMPACK:-build/release/bin/dempack}
exec "$DEMPACK" study --merge runs/study-shards/shard* --out runs/study-shards/merged
