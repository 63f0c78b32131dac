#!/bin/sh
# The Slurm path of `cagex study` (issue 13): a single-node Slurm started by
# this test (munged, slurmctld and slurmd on this machine with a generated
# key and slurm.conf, all under a temporary folder, stopped at the end), the
# manifest's generated slurm.sbatch submitted unchanged as a job array
# (`sbatch --wait`), `cagex study --collect` on the finished jobs, and the
# result compared with the same grid studied in one process: the same ranking
# and numbers (study_compare.py) and the same T1 of every configuration, byte
# for byte. Skips with a message where Slurm cannot start: not root, no
# slurm-wlm (scripts/install-deps.sh --test-tools installs it), or the daemons
# do not come up.
# usage: study_slurm_test.sh CAGEX_BINARY SOURCE_DIR
set -u
CAGEX=$1
SRC=$2
EX=$SRC/resources/examples
if [ ! -f "$EX/quadruped-rest.obj" ]; then echo "skip: no examples in $EX"; exit 0; fi
if [ "$(id -u)" -ne 0 ]; then echo "skip: the test starts Slurm's daemons as root (here uid $(id -u))"; exit 0; fi
for tool in munged slurmctld slurmd sbatch sinfo scontrol; do
  command -v $tool >/dev/null || { echo "skip: $tool is not installed (slurm-wlm: scripts/install-deps.sh --test-tools)"; exit 0; }
done
TMP=$(mktemp -d)
chmod 700 "$TMP"
PIDS=""
cleanup() {
  for p in $PIDS; do kill "$p" 2>/dev/null; done
  sleep 1
  for p in $PIDS; do kill -9 "$p" 2>/dev/null; done
  rm -rf "$TMP"
}
trap cleanup EXIT
trap 'exit 130' INT TERM
fail=0
check() { if ! eval "$1"; then echo "FAIL: $2"; fail=1; else echo "ok: $2"; fi; }

# munge: its own key and socket (the system's munged, if any, is not touched).
mkdir -p "$TMP/munge" "$TMP/state" "$TMP/spool" "$TMP/log"
chmod 700 "$TMP/munge"
dd if=/dev/urandom of="$TMP/munge/munge.key" bs=1024 count=1 2>/dev/null
chmod 400 "$TMP/munge/munge.key"
SOCKET=$TMP/munge/munge.socket
munged -F -f --key-file="$TMP/munge/munge.key" --socket="$SOCKET" --pid-file="$TMP/munge/munged.pid" \
  --log-file="$TMP/log/munged.log" --seed-file="$TMP/munge/munged.seed" > "$TMP/log/munged.out" 2>&1 &
PIDS="$PIDS $!"
i=0
while [ ! -S "$SOCKET" ] && [ $i -lt 50 ]; do sleep 0.2; i=$((i + 1)); done
if [ ! -S "$SOCKET" ]; then echo "skip: munged did not start: $(tail -3 "$TMP/log/munged.out" "$TMP/log/munged.log" 2>/dev/null)"; exit 0; fi

# slurm.conf: this host as controller and the one compute node, ports of its own.
HOST=$(hostname -s)
CPUS=$(nproc)
PORT=$((20000 + $$ % 20000))
export SLURM_CONF=$TMP/slurm.conf
cat > "$SLURM_CONF" <<CONF
ClusterName=cagextest
SlurmctldHost=$HOST(127.0.0.1)
SlurmctldPort=$PORT
SlurmdPort=$((PORT + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$SOCKET
StateSaveLocation=$TMP/state
SlurmdSpoolDir=$TMP/spool
SlurmctldPidFile=$TMP/slurmctld.pid
SlurmdPidFile=$TMP/slurmd.pid
SlurmctldLogFile=$TMP/log/slurmctld.log
SlurmdLogFile=$TMP/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
ReturnToService=2
SchedulerType=sched/backfill
NodeName=$HOST NodeAddr=127.0.0.1 CPUs=$CPUS State=UNKNOWN
PartitionName=cagex Nodes=$HOST Default=YES MaxTime=INFINITE State=UP
CONF
slurmctld -D -f "$SLURM_CONF" > "$TMP/log/slurmctld.out" 2>&1 &
PIDS="$PIDS $!"
slurmd -D -f "$SLURM_CONF" > "$TMP/log/slurmd.out" 2>&1 &
PIDS="$PIDS $!"
up=0
i=0
while [ $i -lt 60 ]; do
  state=$(sinfo -h -N -o '%t' 2>/dev/null | head -1)
  case "$state" in idle*|mix*|alloc*) up=1; break ;; esac
  sleep 0.5
  i=$((i + 1))
done
if [ $up -ne 1 ]; then
  echo "skip: the single-node Slurm did not come up (node state '${state:-none}'):"
  tail -3 "$TMP/log/slurmctld.log" "$TMP/log/slurmd.log" "$TMP/log/slurmctld.out" "$TMP/log/slurmd.out" 2>/dev/null
  exit 0
fi
echo "ok: single-node Slurm up: $(sinfo -h -o '%P %D %t %c' | head -1) (SLURM_CONF=$SLURM_CONF)"

GRID="--s0 $EX/quadruped-rest.obj --s1 $EX/quadruped-gallop.obj --t0 $EX/longneck-rest.obj --reference $EX/longneck-gallop-reference.obj
  --coords mvc,gc --cage box,joint:20 --regularizer smoothness --regularize 0.1,0.3 --no-refine --no-optimize --frames 0 --no-pictures"
"$CAGEX" study $GRID --out "$TMP/inprocess" --quiet
check "[ \$? -eq 0 ]" "the grid in one process"
"$CAGEX" study $GRID --out "$TMP/jobs" --manifest-only --quiet
check "[ \$? -eq 0 ] && [ -x '$TMP/jobs/slurm.sbatch' ]" "--manifest-only writes slurm.sbatch"
# The script as written, submitted unchanged; --wait returns when every array task has ended.
timeout 280 sbatch --wait "$TMP/jobs/slurm.sbatch" > "$TMP/log/sbatch.out" 2>&1; rc=$?
check "[ $rc -eq 0 ]" "sbatch --wait slurm.sbatch: $(head -1 "$TMP/log/sbatch.out") (exit $rc)"
n=$(ls "$TMP"/jobs/logs/job_*.log 2>/dev/null | wc -l)
check "[ '$n' -eq 8 ]" "every array task wrote its log (logs/job_%a.log): $n"
check "[ \$(ls '$TMP'/jobs/runs/*/job.json | wc -l) -eq 8 ]" "every job left its job.json"
"$CAGEX" study --collect "$TMP/jobs" --no-pictures --quiet
check "[ \$? -eq 0 ] && [ -s '$TMP/jobs/study.json' ] && [ -s '$TMP/jobs/study.html' ]" "cagex study --collect ranks the finished jobs"
python3 "$SRC/tests/cli/study_compare.py" "$TMP/inprocess" "$TMP/jobs" || fail=1
for d in "$TMP"/inprocess/runs/*/; do
  name=$(basename "$d")
  cmp -s "$d/T1.obj" "$TMP/jobs/runs/$name/T1.obj" || { echo "FAIL: $name: T1 of the Slurm job differs"; fail=1; }
done
[ $fail -eq 0 ] && echo "ok: every Slurm job's T1 equals the in-process study's byte for byte"
if [ $fail -ne 0 ]; then tail -5 "$TMP/log/slurmctld.log" "$TMP/log/slurmd.log" "$TMP"/jobs/logs/job_0.log 2>/dev/null; fi
exit $fail
