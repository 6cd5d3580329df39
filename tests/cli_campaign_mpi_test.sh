#!/usr/bin/env bash
# hydroarc campaign under mpirun (OpenMPI): the same runs.csv, row for row, for
# 2 ranks x 1 thread, 2 ranks x 2 threads, 4 oversubscribed ranks and the
# threads-only engine; a stop signal, then --resume under mpirun. Skipped, with
# the reason, when the CLI was built without MPI. As root (CI) mpirun needs
# --allow-run-as-root (and the two OMPI_ALLOW_RUN_AS_ROOT variables).
source "$(dirname "$0")/cli_lib.sh"
with_mpi=$3
mpirun=${4:-mpirun}
if [ "$with_mpi" != "ON" ]; then
  echo "SKIP: hydroarc was built without MPI (find_package(MPI) found none): no mpirun test"
  exit 0
fi
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
# Loopback only, no daemons on other hosts; quiet about the missing InfiniBand.
export OMPI_MCA_btl=self,vader OMPI_MCA_btl_vader_single_copy_mechanism=none
mpi=("$mpirun" --allow-run-as-root --oversubscribe --bind-to none)
spec="$src/configs/campaigns/s4_box.toml"
small=(--set simulation.duration_s=1.0 --set simulation.window_start_s=0.5 --set campaign.samples=12
       --quiet)

"$bin" campaign "$spec" "${small[@]}" --threads 2 --out "$tmp/threads" > /dev/null 2>&1
check "threads only: exit 0" "[ $? -eq 0 ]"
"$bin" campaign "$spec" "${small[@]}" --sample 0 --print-scenario > /dev/null
check "the MPI-built binary runs without mpirun" "[ $? -eq 0 ]"
"$bin" run "$src/configs/paper.toml" --set simulation.duration_s=0.1 --set simulation.window_start_s=0.05 \
  --out "$tmp/run" > /dev/null 2>&1
check "hydroarc run needs no mpirun" "[ $? -eq 0 ]"

for layout in "2 1" "2 2" "4 1"; do
  set -- $layout
  timeout 300 "${mpi[@]}" -np "$1" "$bin" campaign "$spec" "${small[@]}" --threads "$2" \
    --out "$tmp/mpi_$1_$2" > "$tmp/mpi_$1_$2.out" 2>&1
  check "mpirun -np $1 --threads $2: exit 0" "[ $? -eq 0 ]"
  check "mpirun -np $1 --threads $2: reports $1 ranks" "grep -Eq '$1 ranks x $2 threads?' '$tmp/mpi_$1_$2.out'"
  check "mpirun -np $1 --threads $2: runs.csv == threads only" \
    "cmp -s '$tmp/mpi_$1_$2/runs.csv' '$tmp/threads/runs.csv'"
  check "mpirun -np $1 --threads $2: aggregate.csv == threads only" \
    "cmp -s '$tmp/mpi_$1_$2/aggregate.csv' '$tmp/threads/aggregate.csv'"
done

# Bad input under mpirun: exit 2 from every rank, printed once, nothing written.
timeout 120 "${mpi[@]}" -np 2 "$bin" campaign "$spec" --set campaign.samples=0 --out "$tmp/bad" \
  > "$tmp/bad.out" 2>&1
check "mpirun, bad spec: exit 2" "[ $? -eq 2 ]"
check "mpirun, bad spec: the key named once" "[ \$(grep -c \"'campaign.samples'\" '$tmp/bad.out') -eq 1 ]"
check "mpirun, bad spec: nothing written" "[ ! -e '$tmp/bad' ]"

# SIGTERM to mpirun part-way (it forwards it to the ranks), then --resume under mpirun.
long=(--set simulation.duration_s=1.0 --set simulation.window_start_s=0.5 --set campaign.samples=60
      --quiet)
"$bin" campaign "$spec" "${long[@]}" --threads 2 --out "$tmp/whole" > /dev/null 2>&1
"${mpi[@]}" -np 2 "$bin" campaign "$spec" "${long[@]}" --threads 1 --out "$tmp/cut" \
  > "$tmp/cut.out" 2>&1 &
pid=$!
journal="$tmp/.cut.journal.csv"
wait_for_lines "$journal" 12
kill -TERM $pid
wait $pid
check "mpirun stopped: nothing published" "[ ! -e '$tmp/cut' ]"
check "mpirun stopped: the journal holds rows" "[ \$(wc -l < '$journal') -ge 12 ]"
timeout 300 "${mpi[@]}" -np 2 "$bin" campaign "$spec" "${long[@]}" --threads 1 --resume \
  --out "$tmp/cut" > "$tmp/resume.out" 2>&1
check "mpirun --resume: exit 0" "[ $? -eq 0 ]"
check "mpirun --resume: runs.csv == uninterrupted" "cmp -s '$tmp/cut/runs.csv' '$tmp/whole/runs.csv'"

# One rank stopped from outside, then --resume under mpirun:
#   signal_rank1 SIGNAL NAME "WHAT": starts a 2-rank campaign into $tmp/NAME, sends
#   SIGNAL to rank 1 only once 12 rows are journaled, and checks what every stop
#   must give (nothing published, the rows kept, --resume == uninterrupted); the exit
#   code is left in $rc and rank 0's output in $tmp/NAME.out for the caller's checks.
rank_pid() {  # the pid of rank $1 of the campaign writing --out $2
  for p in $(pgrep -f "campaign $spec.*--out $2"); do
    if tr '\0' '\n' < "/proc/$p/environ" 2> /dev/null | grep -qx "OMPI_COMM_WORLD_RANK=$1"; then
      echo "$p"
    fi
  done
}
signal_rank1() {
  local sig=$1 name=$2 what=$3
  "${mpi[@]}" -np 2 "$bin" campaign "$spec" "${long[@]}" --threads 1 --out "$tmp/$name" \
    > "$tmp/$name.out" 2>&1 &
  local job=$!
  local journal="$tmp/.$name.journal.csv"
  wait_for_lines "$journal" 12
  local victim
  victim=$(rank_pid 1 "$tmp/$name")
  check "$what: rank 1 found" "[ -n '$victim' ]"
  [ -n "$victim" ] && kill "-$sig" "$victim"
  wait $job
  rc=$?
  check "$what: nothing published" "[ ! -e '$tmp/$name' ]"
  check "$what: the journal holds rows" "[ \$(wc -l < '$journal') -ge 12 ]"
  local status=$rc
  timeout 300 "${mpi[@]}" -np 2 "$bin" campaign "$spec" "${long[@]}" --threads 1 --resume \
    --out "$tmp/$name" > "$tmp/${name}_resume.out" 2>&1
  check "$what, --resume: exit 0" "[ $? -eq 0 ]"
  check "$what, --resume: runs.csv == uninterrupted" \
    "cmp -s '$tmp/$name/runs.csv' '$tmp/whole/runs.csv'"
  rc=$status
}

# SIGTERM to one worker rank only (a job manager's signal to one node): the whole
# campaign stops (no more items are handed out), rank 0 says why and exits 143.
# (Before: rank 0 tried to publish with the worker's items missing and aborted the job.)
signal_rank1 TERM worker "worker SIGTERM"
check "worker SIGTERM: exit 143" "[ $rc -eq 143 ]"
check "worker SIGTERM: rank 0 says another rank stopped it" \
  "grep -q 'signal 15 on another rank' '$tmp/worker.out'"

# SIGTERM to rank 0 only while the worker is inside a one-hour run: rank 0 pushes the
# stop, so the worker's run in flight stops within 1024 samples (before: it ran to its
# end, minutes here, before its next request heard of it). The bound is generous.
hour=(--set simulation.duration_s=3600 --set simulation.window_start_s=1800
      --set campaign.samples=2 --quiet)
"${mpi[@]}" -np 2 "$bin" campaign "$spec" "${hour[@]}" --threads 1 --out "$tmp/push" \
  > "$tmp/push.out" 2>&1 &
job=$!
for _ in $(seq 300); do  # both ranks up and running (at most 30 s)
  r0=$(rank_pid 0 "$tmp/push"); r1=$(rank_pid 1 "$tmp/push")
  [ -n "$r0" ] && [ -n "$r1" ] && break
  sleep 0.1
done
check "pushed stop: both ranks found" "[ -n '$r0' ] && [ -n '$r1' ]"
sleep 2  # inside their first runs
t0=$(date +%s)
[ -n "$r0" ] && kill -TERM "$r0"
for _ in $(seq 600); do kill -0 "$job" 2> /dev/null || break; sleep 0.1; done
t1=$(date +%s)
kill -0 "$job" 2> /dev/null && kill -KILL "$job"
wait "$job"
rc=$?
check "pushed stop: the job ends within 60 s of rank 0's signal ($((t1 - t0)) s)" \
  "[ $((t1 - t0)) -lt 60 ]"
check "pushed stop: exit 143" "[ $rc -eq 143 ]"
check "pushed stop: rank 0 says it was stopped" "grep -q 'stopped by signal 15' '$tmp/push.out'"
check "pushed stop: nothing published" "[ ! -e '$tmp/push' ]"

# --set of a key no controller of the campaign reads: warned once, by rank 0.
timeout 300 "${mpi[@]}" -np 2 "$bin" campaign "$spec" "${small[@]}" --set pid.kp=1 \
  --set campaign.controllers='["nnarc"]' --out "$tmp/warn" > "$tmp/warn.out" 2>&1
check "mpirun --set warning: exit 0" "[ $? -eq 0 ]"
check "mpirun --set warning: said once" "[ \$(grep -c 'has no effect' '$tmp/warn.out') -eq 1 ]"

# A rank killed outright (SIGKILL, as a lost node): mpirun ends the job, the rows in the
# journal stay (a torn last line is dropped).
signal_rank1 KILL killed "killed rank"
exit $fail
