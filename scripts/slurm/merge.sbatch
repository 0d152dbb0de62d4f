#!/usr/bin/env bash
# scripts/slurm/merge.sbatch — checks every run of a campaign is present exactly once and writes
# OUT_DIR/aggregate.{csv,md,html}. Submit with --dependency=afterok:<array job id> so it starts
# only when every array task succeeded (docs/campaigns.md).
#SBATCH --job-name=rdv-merge
#SBATCH --cpus-per-task=1
#SBATCH --time=00:30:00
#SBATCH --output=rdv-merge-%j.out
set -euo pipefail
out=${1:?usage: sbatch --dependency=afterok:JOBID merge.sbatch OUT_DIR}
exec "${RDV_SIM:-rdv-sim}" merge "$out" --quiet
