#!/usr/bin/env bash
# scripts/slurm/campaign.sbatch — one shard of an rdv-sim campaign per Slurm array task.
#   jid=$(sbatch --parsable --array=1-16 scripts/slurm/campaign.sbatch OUT_DIR --scenarios 1,2,3,4 --runs 30)
#   sbatch --dependency=afterok:$jid scripts/slurm/merge.sbatch OUT_DIR
# The shard (i/N) comes from SLURM_ARRAY_TASK_ID/COUNT/MIN, the worker count from
# SLURM_CPUS_PER_TASK; OUT_DIR must be on a file system every node sees. --resume makes a
# requeued task skip the runs it already wrote. RDV_SIM names the binary (default: rdv-sim on
# PATH; sbatch passes the submitting shell's environment). Options on the sbatch command line
# override the #SBATCH lines below. See docs/campaigns.md.
#SBATCH --job-name=rdv-campaign
#SBATCH --array=1-16
#SBATCH --cpus-per-task=4
#SBATCH --time=04:00:00
#SBATCH --output=rdv-campaign-%A_%a.out
set -euo pipefail
out=${1:?usage: sbatch [--array=1-N] campaign.sbatch OUT_DIR [rdv-sim campaign options]}
shift
exec "${RDV_SIM:-rdv-sim}" campaign --out "$out" --resume --no-progress "$@"
