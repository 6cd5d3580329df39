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

# SIGTERM to one worker rank only (a job manager's signal to one node): the whole
# campaign stops (no more items are handed out), rank 0 publishes nothing, says why
# and exits 143; --resume gives the uninterrupted runs.csv. (Before: rank 0 tried to
# publish with the worker's items missing and aborted the job.)
rank_pid() {  # the pid of rank $1 of the campaign writing --out $2
  for p in $(pgrep -f "campaign $spec.*--out $2"); do
    if tr '\0' '\n' < "/proc/$p/environ" 2> /dev/null | grep -qx "OMPI_COMM_WORLD_RANK=$1"; then
      echo "$p"
    fi
  done
}
"${mpi[@]}" -np 2 "$bin" campaign "$spec" "${long[@]}" --threads 1 --out "$tmp/worker" \
  > "$tmp/worker.out" 2>&1 &
pid=$!
journal="$tmp/.worker.journal.csv"
wait_for_lines "$journal" 12
victim=$(rank_pid 1 "$tmp/worker")
check "worker SIGTERM: rank 1 found" "[ -n '$victim' ]"
[ -n "$victim" ] && kill -TERM "$victim"
wait $pid
rc=$?
check "worker SIGTERM: exit 143" "[ $rc -eq 143 ]"
check "worker SIGTERM: nothing published" "[ ! -e '$tmp/worker' ]"
check "worker SIGTERM: rank 0 says another rank stopped it" \
  "grep -q 'signal 15 on another rank' '$tmp/worker.out'"
check "worker SIGTERM: the journal holds rows" "[ \$(wc -l < '$journal') -ge 12 ]"
timeout 300 "${mpi[@]}" -np 2 "$bin" campaign "$spec" "${long[@]}" --threads 1 --resume \
  --out "$tmp/worker" > "$tmp/worker_resume.out" 2>&1
check "worker SIGTERM, --resume: exit 0" "[ $? -eq 0 ]"
check "worker SIGTERM, --resume: runs.csv == uninterrupted" \
  "cmp -s '$tmp/worker/runs.csv' '$tmp/whole/runs.csv'"

# --set of a key no controller of the campaign reads: warned once, by rank 0.
timeout 300 "${mpi[@]}" -np 2 "$bin" campaign "$spec" "${small[@]}" --set pid.kp=1 \
  --set campaign.controllers='["nnarc"]' --out "$tmp/warn" > "$tmp/warn.out" 2>&1
check "mpirun --set warning: exit 0" "[ $? -eq 0 ]"
check "mpirun --set warning: said once" "[ \$(grep -c 'has no effect' '$tmp/warn.out') -eq 1 ]"

# A rank killed outright (SIGKILL, as a lost node): mpirun ends the job, the rows in the
# journal stay (a torn last line is dropped), --resume gives the uninterrupted runs.csv.
"${mpi[@]}" -np 2 "$bin" campaign "$spec" "${long[@]}" --threads 1 --out "$tmp/killed" \
  > "$tmp/killed.out" 2>&1 &
pid=$!
journal="$tmp/.killed.journal.csv"
wait_for_lines "$journal" 12
victim=$(rank_pid 1 "$tmp/killed")
check "killed rank: rank 1 found" "[ -n '$victim' ]"
[ -n "$victim" ] && kill -KILL "$victim"
wait $pid
check "killed rank: the job ended unpublished" "[ ! -e '$tmp/killed' ]"
check "killed rank: the journal holds rows" "[ \$(wc -l < '$journal') -ge 12 ]"
timeout 300 "${mpi[@]}" -np 2 "$bin" campaign "$spec" "${long[@]}" --threads 1 --resume \
  --out "$tmp/killed" > "$tmp/killed_resume.out" 2>&1
check "killed rank, --resume: exit 0" "[ $? -eq 0 ]"
check "killed rank, --resume: runs.csv == uninterrupted" \
  "cmp -s '$tmp/killed/runs.csv' '$tmp/whole/runs.csv'"
exit $fail
