#!/usr/bin/env bash
# Fuzzes every reader of untrusted bytes (the libFuzzer targets in fuzz/, nightly Rust and
# cargo-fuzz, installed here when missing) for a bounded time each, then prints one line per
# target: executions, corpus size, crashes. Exits 1 if any target crashed, ran out of memory
# or hung.
#
#   ./scripts/fuzz.sh                        every target for 30 s (what CI runs)
#   ./scripts/fuzz.sh --seconds 300          every target for 300 s
#   ./scripts/fuzz.sh --long                 every target for an hour
#   ./scripts/fuzz.sh --jobs 1               one target at a time (default: one per core)
#   ./scripts/fuzz.sh kinetics_c3d bundle    only these targets
#   ./scripts/fuzz.sh --list                 the targets
#
# Seeds come from the real recordings in ../shared/data/real (copied at run time, never
# committed), the examples, the test fixtures and a few small files written below; the corpus
# grows in fuzz/corpus/TARGET and findings land in fuzz/artifacts/TARGET (both gitignored).
# Reproduce one: cargo +$FUZZ_TOOLCHAIN fuzz run -a TARGET fuzz/artifacts/TARGET/crash-...;
# shrink it: cargo +$FUZZ_TOOLCHAIN fuzz tmin -a TARGET FILE (FUZZ_TOOLCHAIN: scripts/lib.sh).
set -euo pipefail
source "$(dirname "$0")/lib.sh"

seconds=30
jobs=$(nproc 2>/dev/null || echo 2)
targets=()
list_only=0
while [ "$#" -gt 0 ]; do
  case "$1" in
    --seconds)
      [ "$#" -ge 2 ] && [[ "$2" =~ ^[0-9]+$ ]] || die "--seconds needs a whole number of seconds"
      seconds=$2
      shift
      ;;
    --jobs)
      [ "$#" -ge 2 ] && [[ "$2" =~ ^[1-9][0-9]*$ ]] || die "--jobs needs a whole number >= 1"
      jobs=$2
      shift
      ;;
    --long) seconds=3600 ;;
    --list) list_only=1 ;;
    -*) die "unknown option $1; use --seconds N, --jobs N, --long or --list" ;;
    *) targets+=("$1") ;;
  esac
  shift
done

all_targets() { sed -n 's/^name = "\(.*\)"$/\1/p' fuzz/Cargo.toml | grep -v '^stancelab-fuzz$'; }
if [ "$list_only" = 1 ]; then
  all_targets
  exit 0
fi
if [ "${#targets[@]}" = 0 ]; then
  mapfile -t targets < <(all_targets)
fi
for target in "${targets[@]}"; do
  all_targets | grep -qx -- "$target" || die "unknown target $target; targets: $(all_targets | tr '\n' ' ')"
done

# --- Tools -------------------------------------------------------------------------------
if ! rustup run "$FUZZ_TOOLCHAIN" rustc --version >/dev/null 2>&1; then
  log "installing the $FUZZ_TOOLCHAIN toolchain (libFuzzer needs -Z sanitizer flags)"
  rustup toolchain install "$FUZZ_TOOLCHAIN" --profile minimal
fi
if ! cargo fuzz --version 2>/dev/null | grep -qF "$CARGO_FUZZ_VERSION"; then
  cargo_install_pinned cargo-fuzz "$CARGO_FUZZ_VERSION" 3
fi

# --- Corpora -----------------------------------------------------------------------------
REAL="${STANCELAB_SHARED:-$STANCELAB_ROOT/../shared}/data/real"
[ -d "$REAL" ] || die "no real data at $REAL: the seeds need ../shared/data/real (or set STANCELAB_SHARED)"
SEED_SOURCES=("$REAL" examples crates/trial/tests/fixtures crates/meshio/tests/data)
# The results document the test-companion stage exports, when it has run.
[ -d test-output/companion ] && SEED_SOURCES+=(test-output/companion)
small="fuzz/corpus/.small"   # small valid files cut from the real ones (fast to mutate)

# Files under the seed sources whose names end in one of the given suffixes.
files_ending() {
  local pattern=() suffix
  for suffix in "$@"; do pattern+=(-o -iname "*$suffix"); done
  find "${SEED_SOURCES[@]}" "$small" -type f \( "${pattern[@]:1}" \) -size -4M
}

# The first frames of the real recordings, with the header's frame count set to match: a
# 3 KB F-Scan movie mutates hundreds of times faster than the 575 KB one.
write_small_seeds() {
  mkdir -p "$small"
  local fscan="$REAL/tekscan_fscan_footpress/FrasP01L.asf"
  awk 'BEGIN { frames = 0 } /^Frame / { if (++frames > 2) { print "@@\r"; exit } }
       /^END_FRAME/ { print "END_FRAME 2\r"; next } { print }' "$fscan" >"$small/two_frames.asf"
  local pedar="$REAL/pedar_salford_example/pressure_example.asc"
  awk 'NR <= 9 { sub(/total time \[secs\]:  22.280/, "total time [secs]:  0.060"); print; next }
       NR <= 13 { print }' "$pedar" >"$small/three_frames.asc"
  local gait="$REAL/opensim_gait/gait2354_subject01"
  awk '/^nRows=/ { print "nRows=40\r"; next } { print } /^endheader/ { header = 1 }
       header && ++rows > 41 { exit }' "$gait/subject01_walk1_grf.mot" >"$small/forty_rows_grf.mot"
  awk -F'\t' -v OFS='\t' 'NR == 3 { $3 = 10; $8 = 10 } { print } NR >= 16 { exit }' \
    "$gait/subject01_walk1.trc" >"$small/ten_frames.trc"
  cat >"$small/two_frames.csv" <<'EOF'
# stancelab-pressure-csv: 1
# rows: 2
# cols: 3
# pitch_mm: 5
# rate_hz: 100
# units: kPa
# frames: 2
t_s,c0,c1,c2,c3,c4,c5
0,0,100,300,,12.5,NaN
0.01,0,0,0,,0,NaN
EOF
  cat >"$small/sensor_map.csv" <<'EOF'
sensor,x_mm,y_mm,area_mm2,foot
# two sensors per foot
1,12.5,240.0,190.0,left
2,-12.5,40.0,210.0,left
1,-12.5,240.0,190.0,right
2,12.5,40.0,210.0,right
EOF
  cat >"$small/loads.csv" <<'EOF'
t,fz,cop_x,cop_y,mtp_deg
0,0,0,0,0
0.01,250.5,0.02,-0.01,5
0.02,700,0.08,0.0,12
EOF
  cat >"$small/poses.csv" <<'EOF'
t,x,y,z,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz
# foot lowered onto the ground
0,0,0,0.01,1,0,0,0,0,0,-0.5,0,0,0
0.01,0,0,0.005,0.9999,0.0141,0,0,0,0,-0.5,0.1,0,0
EOF
  printf '%s\n' '{}' >"$small/model_default.json"
  cat >"$small/model_linear_friction.json" <<'EOF'
{"law": {"kind": "linear", "stiffness_pa_per_m": 3e7, "dissipation_s_per_m": 0.5},
 "friction": {"kind": "none"}, "regional_stiffness": true,
 "effects": {"nonlinear_stiffness": {"exponent": 1.5}, "sensor_blur": {"sigma_cells": 0.8},
             "geometry_offset": {"x_m": 0.01, "y_m": 0, "yaw_rad": 0.05},
             "sensor_saturation": {"ceiling_pa": 6e5}}}
EOF
  cat >"$small/model_neptune.json" <<'EOF'
{"law": {"kind": "neptune", "c1": 6000000, "c2": 1.5, "c3": -16000, "c4": 0.5, "c5": 1.0,
         "w_m": 0.01, "a_pend_m2": 0.0001}}
EOF
  printf '%s\n' '{"format": "stancelab-results", "version": 1}' >"$small/results.json"
}

# target -> the file name endings of its seeds.
seeds_of() {
  case "$1" in
    read_any) echo .asf .asc .npy .stlb .mot .sto .trc .c3d two_frames.csv ;;
    pressure_asf) echo .asf ;;
    pressure_pedar) echo .asc ;;
    pressure_csv) echo two_frames.csv ;;
    pressure_npy) echo .npy ;;
    bundle) echo .stlb ;;
    pedar_sensor_map) echo sensor_map.csv ;;
    kinetics_c3d) echo .c3d ;;
    kinetics_mot) echo .mot .sto ;;
    kinetics_trc) echo .trc ;;
    kinetics_external_loads) echo .xml ;;
    loads_csv) echo loads.csv ;;
    image_csv) echo MUN104L.csv MUN104R.csv _reference.csv ;;
    poses_csv) echo poses.csv ;;
    model_json) echo .json ;;
    results_document) echo results.json ;;  # and *.results.json
    mesh) echo .stl .obj .vtp .vtk ;;
    mesh_stl) echo .stl ;;
    mesh_obj) echo .obj ;;
    mesh_vtp) echo .vtp ;;
    mesh_vtk_legacy) echo .vtk ;;
    *) die "no seeds named for target $1: add it to seeds_of in scripts/fuzz.sh" ;;
  esac
}

write_small_seeds
for target in "${targets[@]}"; do
  mkdir -p "fuzz/corpus/$target"
  # shellcheck disable=SC2046 # one word per suffix
  files_ending $(seeds_of "$target") | while read -r file; do
    cp -f "$file" "fuzz/corpus/$target/seed-$(basename "$file")"
  done
done

# --- Build and run -------------------------------------------------------------------------
# Debug assertions on: an integer overflow on user data is a finding, not a wrap-around.
# Limits: a reader that allocates without bound fails at 2 GiB, one that loops at 10 s.
RSS_LIMIT_MB=2048
TIMEOUT_S=10
# Inputs up to 128 KiB (longer seeds are cut there): a 1.8 MB pedar export mutates at a few
# runs a second, its 3-frame cut at thousands. C3D files and bundles are only valid whole.
max_len_of() {
  case "$1" in
    kinetics_c3d | bundle) echo 0 ;; # 0: the longest seed
    *) echo 131072 ;;
  esac
}
log "building ${#targets[@]} fuzz targets ($FUZZ_TOOLCHAIN, address sanitizer, debug assertions)"
if [ "${#targets[@]}" = "$(all_targets | wc -l)" ]; then
  cargo "+$FUZZ_TOOLCHAIN" fuzz build --debug-assertions # all at once: links in parallel
else
  for target in "${targets[@]}"; do
    cargo "+$FUZZ_TOOLCHAIN" fuzz build --debug-assertions "$target"
  done
fi

# One target's run; its summary line goes to test-output/fuzz/TARGET.result and its status
# (0, or 1 for a finding) to TARGET.status.
fuzz_one() {
  local target=$1 artifacts="fuzz/artifacts/$1" output="test-output/fuzz/$1.log"
  mkdir -p "$artifacts"
  local before status=0 executions corpus crashes
  before=$(find "$artifacts" -type f | wc -l)
  cargo "+$FUZZ_TOOLCHAIN" fuzz run --debug-assertions "$target" -- \
    -max_total_time="$seconds" -rss_limit_mb="$RSS_LIMIT_MB" -malloc_limit_mb="$RSS_LIMIT_MB" \
    -timeout="$TIMEOUT_S" -max_len="$(max_len_of "$target")" -print_final_stats=1 >"$output" 2>&1 \
    || status=$?
  executions=$(sed -n 's/^stat::number_of_executed_units: *//p' "$output" | tail -1)
  corpus=$(find "fuzz/corpus/$target" -type f | wc -l)
  crashes=$(($(find "$artifacts" -type f | wc -l) - before))
  if [ "$status" != 0 ] && [ "$crashes" = 0 ]; then
    crashes="failed (exit $status)"
  fi
  if [ "$crashes" != 0 ]; then
    grep -m1 -E 'panicked at|ERROR: libFuzzer|SUMMARY' "$output" >&2 || tail -5 "$output" >&2
    echo 1 >"test-output/fuzz/$target.status"
  else
    echo 0 >"test-output/fuzz/$target.status"
  fi
  printf '%-24s %12s %8s  %s\n' "$target" "${executions:-?}" "$corpus" "$crashes" >"test-output/fuzz/$target.result"
}

mkdir -p test-output/fuzz
running=0
for target in "${targets[@]}"; do
  rm -f "test-output/fuzz/$target.result" "test-output/fuzz/$target.status"
  log "fuzzing $target for ${seconds}s (log: test-output/fuzz/$target.log)"
  fuzz_one "$target" &
  running=$((running + 1))
  if [ "$running" -ge "$jobs" ]; then
    wait -n || true
    running=$((running - 1))
  fi
done
wait

results=()
failed=0
for target in "${targets[@]}"; do
  results+=("$(cat "test-output/fuzz/$target.result" 2>/dev/null || printf '%-24s %12s %8s  %s' "$target" '?' '?' 'no result')")
  [ "$(cat "test-output/fuzz/$target.status" 2>/dev/null || echo 1)" = 0 ] || failed=1
done

printf '\n%-24s %12s %8s  %s\n' target executions corpus crashes
printf '%s\n' "${results[@]}"
if [ "$failed" = 1 ]; then
  die "a target crashed, ran out of memory or hung: see fuzz/artifacts/ and test-output/fuzz/"
fi
