#!/usr/bin/env bash
# The cost of the two-chamber servo plant (docs/plant.md, "Cost"): each feature
# alone and all together against the load-pressure plant, closed loop (the
# paper scenario, nnarc, control period 1e-4 s, the same plant step 1e-5 s).
#   instructions: valgrind callgrind of a 1 s run minus a start-up run (1e-4 s)
#     of the same feature set, output decimated to one row: independent of the
#     machine's load;
#   wall: the simulation's own wall_time_s (summary.json) of a DURATION_S run,
#     median of N rounds; each round runs every feature set once, in turn
#     (alternated, so a slow drift of a shared machine's load spreads over all
#     sets alike; hyperfine, which runs each command's batch in turn, would not).
# With BASE_BIN, the paper run (load-pressure plant) of that binary is the
# first row, against this build's: the "within 3 % of before" check.
# Writes a markdown table to stdout; progress on stderr.
#   bench/run_plant_cost.sh [HYDROARC_BIN] [N] [DURATION_S] [BASE_BIN]
#   e.g. bench/run_plant_cost.sh build/hydroarc 5 10 /tmp/main/hydroarc
# Needs valgrind (Debian: valgrind). Takes 5-10 minutes (callgrind ~50x slower).
set -euo pipefail
bin=${1:-build/hydroarc}
n=${2:-5}
duration=${3:-10}
base=${4:-}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
command -v valgrind > /dev/null || { echo "install valgrind" >&2; exit 2; }

# The feature sets of docs/plant.md's table, values from its "typical" column
# (those of tests/python/test_servo_scipy.py, stops at their default +-1 rad).
tc="plant.model=two_chamber"
air="plant.oil.air_fraction=0.004 plant.oil.air_polytropic_index=1"
air+=" plant.oil.hose_volume_m3=2e-5 plant.oil.hose_bulk_modulus_Pa=8e8"
leak="plant.chambers.internal_leakage_m3_per_sPa=1e-12"
leak+=" plant.chambers.external_leakage_m3_per_sPa=2e-13"
leak+=" plant.valve.overlap_pa_V=0.02 plant.valve.overlap_at_V=-0.01"
leak+=" plant.valve.overlap_pb_V=0.03 plant.valve.null_bias_V=0.01"
leak+=" plant.valve.null_leakage_m3_s=2e-6"
spool="plant.valve.natural_frequency_rad_s=900 plant.valve.damping=0.6"
lugre="plant.friction.bristle_stiffness_N_per_m=1e6 plant.friction.bristle_damping_Ns_per_m=300"
lugre+=" plant.friction.viscous_Ns_per_m=200 plant.friction.coulomb_N=60"
lugre+=" plant.friction.pressure_coefficient_N_per_Pa=1e-6 plant.friction.stiction_excess_N=25"
lugre+=" plant.friction.stribeck_velocity_m_s=0.005"
stops="plant.stops.stiffness_Nm_per_rad=3e3 plant.stops.damping_Nms_per_rad=5"
sensors="sensors.chamber_a.enabled=true sensors.chamber_b.enabled=true"
names=() sets=() bins=()
add() { names+=("$1"); bins+=("$2"); sets+=("$3"); }
[[ -n "$base" ]] && add "load_pressure (the paper run), BASE_BIN" "$base" ""
add "load_pressure (the paper run)" "$bin" ""
add "two_chamber, features off (floor width 0)" "$bin" "$tc plant.oil.floor_width_Pa=0"
add "+ pressure floor (default)" "$bin" "$tc"
add "+ air (n = 1) and hose" "$bin" "$tc $air"
add "+ leakage, overlap, null leakage" "$bin" "$tc $leak"
add "+ 2nd-order spool" "$bin" "$tc $spool"
add "+ LuGre" "$bin" "$tc $lugre"
add "+ end stops" "$bin" "$tc $stops"
add "+ chamber sensors" "$bin" "$tc $sensors"
add "every feature" "$bin" "$tc $air $leak $spool $lugre $stops $sensors"
ref=$([[ -n "$base" ]] && echo 1 || echo 0)  # the row of this build's paper run

# hydroarc run of set i for duration d [s] with extra leading words (valgrind ...).
runset() {
  local i=$1 d=$2 dir=$3
  shift 3
  local args=()
  for kv in ${sets[$i]}; do args+=(--set "$kv"); done
  "$@" "${bins[$i]}" run configs/paper.toml --quiet --out "$dir" \
    --set simulation.duration_s="$d" --set simulation.window_start_s=0 \
    --set output.decimation=100000000 "${args[@]}" > /dev/null
}
instructions() {  # callgrind's total Ir of set i at duration d
  local f="$out/cg.$1.$2"
  runset "$1" "$2" "$out/cg" valgrind --tool=callgrind --callgrind-out-file="$f" 2> /dev/null
  sed -n 's/^totals: \([0-9]*\).*/\1/p' "$f"
}

ir=()
for i in "${!names[@]}"; do
  echo "callgrind: ${names[$i]}" >&2
  long=$(instructions "$i" 1)
  short=$(instructions "$i" 1e-4)
  ir+=("$((long - short))")
done

walls=()  # walls[i] = "t1 t2 ..." over the rounds
for r in $(seq "$n"); do
  echo "wall: round $r of $n" >&2
  for i in "${!names[@]}"; do
    runset "$i" "$duration" "$out/w"
    walls[i]="${walls[i]:-} $(sed -n 's/.*"wall_time_s": \([0-9.e+-]*\).*/\1/p' "$out/w/summary.json")"
  done
done
median() { printf '%s\n' $1 | sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
spread() { printf '%s\n' $1 | sort -g | awk '{a[NR]=$1} END {printf "%.3f-%.3f", a[1], a[NR]}'; }

echo "| plant | instructions per simulated s | x | wall per ${duration} s [s], median (range) of $n | x |"
echo "|---|---|---|---|---|"
wref=$(median "${walls[$ref]}")
for i in "${!names[@]}"; do
  w=$(median "${walls[$i]}")
  awk -v name="${names[$i]}" -v ir="${ir[$i]}" -v r="${ir[$ref]}" -v w="$w" -v wr="$wref" \
    -v sp="$(spread "${walls[$i]}")" \
    'BEGIN {printf "| %s | %.4g | %.3f | %.3f (%s) | %.2f |\n", name, ir, ir / r, w, sp, w / wr}'
done
printf '\nmachine: %s cores, %s, load average %s; %s\n' "$(nproc)" \
  "$(sed -n 's/^model name\s*: //p' /proc/cpuinfo | head -1)" \
  "$(cut -d' ' -f1-3 /proc/loadavg)" "$("$bin" --version 2>/dev/null | head -1)"
