#!/usr/bin/env bash
# tests/sil_campaign/slurm_test.sh RDV_SIM SCENARIO WORKDIR — the campaign as a REAL Slurm job
# array. Starts a private single-node Slurm on localhost (munged with a generated key, slurmctld,
# slurmd; free ports, every file in a temporary directory), submits scripts/slurm/campaign.sbatch
# as --array=1-3 and scripts/slurm/merge.sbatch with --dependency=afterok, waits (bounded), and
# requires the merged aggregate and every summary.json to equal the same campaign run locally,
# byte for byte. The daemons are stopped (by their pids) on every exit path; nothing may hang.
# Needs root (the daemons run as SlurmUser=root); exits 77 (CTest: skipped) otherwise.
set -euo pipefail
sim=$(readlink -f "$1") scenario=$(readlink -f "$2") work=$3
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
sbatch_dir=$(cd "$here/../../scripts/slurm" && pwd)
WAIT_S=${RDV_SLURM_TEST_TIMEOUT:-300}  # the jobs' whole budget
log() { echo "slurm_test: $*"; }
fail() { echo "slurm_test: FAIL: $*" >&2; exit 1; }

if [[ $(id -u) -ne 0 ]]; then
  echo "slurm_test: SKIPPED: needs root to run munged, slurmctld and slurmd"
  exit 77
fi
if ! command -v slurmctld > /dev/null || ! command -v slurmd > /dev/null || ! command -v sbatch > /dev/null ||
   ! command -v munged > /dev/null; then
  log "installing slurm-wlm and munge (scripts/packages.d/slurm.list)"
  export DEBIAN_FRONTEND=noninteractive
  timeout 300 apt-get -o DPkg::Lock::Timeout=120 update -q > /dev/null || true
  timeout 600 apt-get -o DPkg::Lock::Timeout=120 install -y -q --no-install-recommends slurm-wlm munge ||
    fail "cannot install slurm-wlm munge"
fi

rm -rf "$work"
mkdir -p "$work"
work=$(readlink -f "$work")
tmp=$(mktemp -d /tmp/rdv-slurm.XXXXXX)  # short: the munge socket path must fit in sun_path
chmod 755 "$tmp"
mkdir -p "$tmp/run" "$tmp/state" "$tmp/spool" "$tmp/log" "$tmp/key"
chmod 755 "$tmp/run"
chmod 700 "$tmp/key"

pids=()  # daemons we started
jobs_submitted=()
cleanup() {
  local rc=$?
  set +e
  if ((${#jobs_submitted[@]})) && [[ -e "$tmp/run/slurmctld.pid" ]]; then
    timeout 10 scancel "${jobs_submitted[@]}" 2> /dev/null
    for _ in $(seq 1 20); do  # let slurmd end the job steps it started
      [[ -z $(timeout 5 squeue -h -o %i 2> /dev/null) ]] && break
      sleep 0.5
    done
  fi
  for f in slurmd slurmctld munged; do
    [[ -s "$tmp/run/$f.pid" ]] && kill "$(cat "$tmp/run/$f.pid")" 2> /dev/null
  done
  for p in "${pids[@]}"; do
    for _ in $(seq 1 20); do kill -0 "$p" 2> /dev/null || break; sleep 0.25; done
    kill -0 "$p" 2> /dev/null && kill -9 "$p" 2> /dev/null
  done
  mkdir -p "$work/daemon-logs"
  cp -r "$tmp/log/." "$tmp/slurm.conf" "$work/daemon-logs/" 2> /dev/null
  rm -rf "$tmp"
  if [[ $rc -ne 0 && $rc -ne 77 ]]; then
    echo "slurm_test: daemon logs (tails) from $work/daemon-logs:" >&2
    for f in "$work"/daemon-logs/*.log; do [[ -f "$f" ]] && { echo "--- $f" >&2; tail -n 25 "$f" >&2; }; done
  fi
  exit $rc
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# Free TCP ports (not listening on this machine), so concurrent runs of this test do not collide.
listening() { awk 'NR > 1 && $4 == "0A" { split($2, a, ":"); print strtonum("0x" a[2]) }' /proc/net/tcp /proc/net/tcp6 2> /dev/null; }
pick_port() {
  local p
  for _ in $(seq 1 50); do
    p=$((20000 + RANDOM % 20000))
    if ! listening | grep -qx "$p" && [[ "$p" != "${1:-}" ]]; then echo "$p"; return; fi
  done
  fail "no free port"
}
ctld_port=$(pick_port)
slurmd_port=$(pick_port "$ctld_port")

# munge: a fresh key, a private socket.
dd if=/dev/urandom of="$tmp/key/munge.key" bs=1024 count=1 status=none
chmod 400 "$tmp/key/munge.key"
timeout 20 munged --key-file="$tmp/key/munge.key" --socket="$tmp/run/munge.sock" --pid-file="$tmp/run/munged.pid" \
  --log-file="$tmp/log/munged.log" --seed-file="$tmp/key/munged.seed" || fail "munged did not start"
pids+=("$(cat "$tmp/run/munged.pid")")
echo probe | timeout 10 munge -S "$tmp/run/munge.sock" | timeout 10 unmunge -S "$tmp/run/munge.sock" > /dev/null ||
  fail "munge round trip failed"

mem_mb=$(($(awk '/MemTotal/ { print $2 }' /proc/meminfo) / 1024 / 2))
cat > "$tmp/slurm.conf" <<EOF
# A private single-node cluster for tests/sil_campaign/slurm_test.sh.
ClusterName=rdvtest
SlurmctldHost=localhost
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$tmp/run/munge.sock
CredType=cred/munge
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/run/slurmctld.pid
SlurmdPidFile=$tmp/run/slurmd.pid
SlurmctldLogFile=$tmp/log/slurmctld.log
SlurmdLogFile=$tmp/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
# No cgroups: plain process tracking, no task containment, no accounting.
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
SlurmctldTimeout=30
SlurmdTimeout=30
InactiveLimit=0
KillWait=5
MinJobAge=600
NodeName=localhost NodeAddr=127.0.0.1 CPUs=$(nproc) RealMemory=$mem_mb State=UNKNOWN
PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF="$tmp/slurm.conf"
timeout 30 slurmctld -f "$SLURM_CONF" || fail "slurmctld did not start"
for _ in $(seq 1 40); do [[ -s "$tmp/run/slurmctld.pid" ]] && break; sleep 0.25; done
pids+=("$(cat "$tmp/run/slurmctld.pid")")
timeout 30 slurmd -f "$SLURM_CONF" -N localhost || fail "slurmd did not start"
for _ in $(seq 1 40); do [[ -s "$tmp/run/slurmd.pid" ]] && break; sleep 0.25; done
[[ -s "$tmp/run/slurmd.pid" ]] || fail "slurmd wrote no pid file"
pids+=("$(cat "$tmp/run/slurmd.pid")")
state=""
for _ in $(seq 1 120); do
  state=$(timeout 5 sinfo -h -n localhost -o %T 2> /dev/null || true)
  [[ "$state" == idle ]] && break
  sleep 0.5
done
[[ "$state" == idle ]] || fail "the node did not become idle (state '$state')"
log "single-node Slurm up (slurmctld :$ctld_port, slurmd :$slurmd_port): $(timeout 5 sinfo -h -o '%P %a %D %T %N %c')"

# The campaign as a job array, then the merge job after all of it succeeded (docs/campaigns.md).
args=(--scenarios "$scenario" --algos de,pso --runs 3 --base-seed 11)
export RDV_SIM="$sim"
array_id=$(timeout 20 sbatch --parsable --array=1-3 --cpus-per-task=1 --time=00:10:00 --chdir="$work" \
  --output="$work/campaign-%A_%a.out" "$sbatch_dir/campaign.sbatch" "$work/slurm" "${args[@]}") ||
  fail "sbatch of the array failed"
array_id=${array_id%%;*}
jobs_submitted+=("$array_id")
merge_id=$(timeout 20 sbatch --parsable --dependency="afterok:$array_id" --time=00:05:00 --chdir="$work" \
  --output="$work/merge-%j.out" "$sbatch_dir/merge.sbatch" "$work/slurm") || fail "sbatch of the merge failed"
merge_id=${merge_id%%;*}
jobs_submitted+=("$merge_id")
log "submitted array job $array_id (3 tasks) and merge job $merge_id (afterok:$array_id)"

# Meanwhile, the same campaign locally (the reference).
timeout 120 "$sim" campaign "${args[@]}" --jobs 1 --out "$work/local" --no-progress > "$work/local.log" 2>&1 ||
  { cat "$work/local.log"; fail "the local campaign failed"; }

deadline=$((SECONDS + WAIT_S))
while [[ -n $(timeout 5 squeue -h -j "$array_id,$merge_id" -o %i 2> /dev/null || echo busy) ]]; do
  ((SECONDS < deadline)) || { timeout 5 squeue || true; fail "the jobs did not finish within ${WAIT_S} s"; }
  if timeout 5 squeue -h -j "$merge_id" -o %r 2> /dev/null | grep -q DependencyNeverSatisfied; then
    for f in "$work"/campaign-*.out; do echo "--- $f"; cat "$f"; done
    fail "an array task failed: the merge job's dependency can never be satisfied"
  fi
  sleep 1
done
job_state() { timeout 10 scontrol show job "$1" 2> /dev/null | grep -o 'JobState=[A-Z_]*' | sort | uniq -c | tr -s ' '; }
log "array tasks: $(job_state "$array_id"); merge: $(job_state "$merge_id")"
for f in "$work"/campaign-*.out "$work"/merge-*.out; do echo "--- $f"; cat "$f"; done
[[ $(job_state "$array_id") == " 3 JobState=COMPLETED" ]] || fail "not every array task completed"
[[ $(job_state "$merge_id") == " 1 JobState=COMPLETED" ]] || fail "the merge job did not complete"
for i in 1 2 3; do
  [[ -s "$work/slurm/shards/shard-$i-of-3.json" ]] || fail "array task $i wrote no shard record"
done

# The merged result equals the local campaign.
strip_timing() { sed '/<!-- timing:/,/<!-- \/timing -->/d' "$1"; }
cmp "$work/local/aggregate.csv" "$work/slurm/aggregate.csv" || fail "aggregate.csv differs from the local run"
for f in aggregate.md aggregate.html; do
  cmp <(strip_timing "$work/local/$f") <(strip_timing "$work/slurm/$f") || fail "$f differs from the local run"
done
(cd "$work/local" && find runs -name summary.json | sort) > "$work/list_local"
(cd "$work/slurm" && find runs -name summary.json | sort) > "$work/list_slurm"
cmp "$work/list_local" "$work/list_slurm" || fail "different runs"
[[ $(wc -l < "$work/list_local") -eq 6 ]] || fail "expected 6 runs"
while read -r f; do cmp "$work/local/$f" "$work/slurm/$f" || fail "$f differs"; done < "$work/list_local"
cat "$work/slurm/aggregate.csv"
log "PASS: the Slurm array's merged aggregate equals the local campaign byte for byte"
