#!/usr/bin/env bash
# The speed-up of a campaign from 1 to 2 MPI ranks (and 1 to 2 threads) on this
# machine: configs/campaigns/s4_box.toml with SAMPLES samples (default 40, all
# six controllers, the full 10 s runs), each layout run ROUNDS times
# (alternated, so a change of the machine's load hits every layout alike);
# median wall time per layout, speed-up against 1 rank x 1 thread, and a check
# that every layout gave the same runs.csv byte for byte. Prints the load
# average before and after: on a shared machine the numbers mean little
# without it.
#   bench/run_campaign_scaling.sh [HYDROARC_BIN] [SAMPLES] [ROUNDS]
# As root, mpirun needs --allow-run-as-root (set below).
set -euo pipefail
bin=${1:-build/hydroarc}
samples=${2:-40}
rounds=${3:-3}
src=$(cd "$(dirname "$0")/.." && pwd)
spec="$src/configs/campaigns/s4_box.toml"
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export OMPI_MCA_btl=self,vader OMPI_MCA_btl_vader_single_copy_mechanism=none
mpi=(mpirun --allow-run-as-root --bind-to none)
command -v mpirun > /dev/null || { echo "no mpirun (OpenMPI): nothing measured"; exit 1; }

layouts=("threads 1" "threads 2" "mpi 1" "mpi 2")
declare -A times
load0=$(cut -d' ' -f1-3 /proc/loadavg)
for r in $(seq "$rounds"); do
  for l in "${layouts[@]}"; do
    set -- $l
    dir="$out/${1}_${2}_$r"
    if [ "$1" = threads ]; then
      cmd=("$bin" campaign "$spec" --set "campaign.samples=$samples" --quiet --threads "$2" --out "$dir")
    else
      cmd=("${mpi[@]}" -np "$2" "$bin" campaign "$spec" --set "campaign.samples=$samples" --quiet
           --threads 1 --out "$dir")
    fi
    t0=$(date +%s.%N)
    "${cmd[@]}" > /dev/null
    t1=$(date +%s.%N)
    times[$l]+="$(awk -v a="$t0" -v b="$t1" 'BEGIN {print b - a}') "
    cmp -s "$dir/runs.csv" "$out/threads_1_1/runs.csv" ||
      { echo "runs.csv of '$l' (round $r) differs from 1 thread's"; exit 1; }
  done
done
load1=$(cut -d' ' -f1-3 /proc/loadavg)
median() { printf '%s\n' "$@" | sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
base=$(median ${times["threads 1"]})
runs=$(( samples * 6 ))
printf 's4_box, %d samples x 6 controllers = %d runs of 10 s; median of %d rounds\n' \
  "$samples" "$runs" "$rounds"
for l in "${layouts[@]}"; do
  m=$(median ${times[$l]})
  label=$l
  [ "${l%% *}" = mpi ] && label="mpirun -np ${l##* } --threads 1"
  [ "${l%% *}" = threads ] && label="--threads ${l##* } (no MPI)"
  printf '  %-32s %8.2f s  speed-up %.2f  (%s)\n' "$label" "$m" \
    "$(awk -v b="$base" -v m="$m" 'BEGIN {print b / m}')" "${times[$l]% }"
done
echo "  runs.csv identical for every layout and round"
printf 'load average before %s, after %s; machine: %s cores, %s\n' "$load0" "$load1" "$(nproc)" \
  "$(sed -n 's/^model name\s*: //p' /proc/cpuinfo | head -1)"
