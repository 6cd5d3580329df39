#!/usr/bin/env bash
# Peak resident memory of `hydroarc campaign` against its sample count (issue
# 17: the plan streamed, memory independent of the samples but for the
# outcomes the aggregates keep, 32 + 16 bytes an item, and the journal's index
# of 12). Runs of 2 ms of the paper scenario with pid, so that the sample count
# and not the simulation dominates: N and 10 N samples.
#   bench/run_campaign_memory.sh [HYDROARC_BIN] [N]
set -euo pipefail
bin=$(readlink -f "${1:-build/hydroarc}")
n=${2:-20000}
src=$(cd "$(dirname "$0")/.." && pwd)
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
cat > "$out/mem.toml" <<TOML
[campaign]
name = "mem"
base = "$src/configs/paper.toml"
controllers = ["pid"]
tuned = ""
samples = 1
seed = 1
set = ["simulation.duration_s=0.002", "simulation.window_start_s=0.0"]

[[draw]]
key = "plant.inertia_kgm2"
dist = "uniform"
low = 0.9
high = 1.1
relative = true
TOML
peak() {  # the child's peak RSS [MB] and wall time [s]
  /usr/bin/python3 -c 'import resource, subprocess, sys, time
t = time.perf_counter()
subprocess.run(sys.argv[1:], check=True, stdout=subprocess.DEVNULL)
print("%.1f MB, %.1f s" % (resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024.0,
                          time.perf_counter() - t))' "$@"
}
for samples in "$n" $((10 * n)); do
  echo "samples $samples: $(peak "$bin" campaign "$out/mem.toml" --quiet --set campaign.samples="$samples" --out "$out/c$samples")"
done
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), load $(cut -d' ' -f1 /proc/loadavg)"
