#!/usr/bin/env bash
# The whole check, as CI runs it: installs what is missing, then lints, documents, tests
# natively, tests as wasm in Node, builds pkg/, type-checks and tests the JavaScript, runs
# the viewer in headless Chromium, and fuzzes every file reader for 10 s each. Stops at the
# first failing stage.
#
#   ./scripts/test.sh                 every stage
#   ./scripts/test.sh clippy test-node    only these stages (setup always runs first)
#   ./scripts/test.sh --list          the stages, in order
set -euo pipefail
source "$(dirname "$0")/lib.sh"

# Every workspace crate must build for wasm32-unknown-unknown (pure Rust, no I/O) except
# these native front ends.
NATIVE_ONLY_CRATES=(stancelab-cli)
wasm32_crates() {
  cargo metadata --no-deps --format-version 1 | node -e '
    const skip = new Set(process.argv.slice(1));
    let json = "";
    process.stdin.on("data", (chunk) => (json += chunk)).on("end", () => {
      for (const p of JSON.parse(json).packages) if (!skip.has(p.name)) console.log(p.name);
    });' "${NATIVE_ONLY_CRATES[@]}"
}

# Crates with wasm_bindgen_test tests: every crate whose Cargo.toml names wasm-bindgen-test.
wasm_test_crates() { grep -l '^wasm-bindgen-test' crates/*/Cargo.toml | xargs -n1 dirname; }

stage_fmt() { cargo fmt --all --check; }
stage_clippy() {
  cargo clippy --workspace --all-targets -- -D warnings
  # The wasm crate's wasm-only code (tests/js_errors.rs) is compiled out natively.
  cargo clippy -p stancelab-wasm --all-targets --target wasm32-unknown-unknown -- -D warnings
}
stage_doc() { RUSTDOCFLAGS="-D warnings" cargo doc --workspace --no-deps; }
stage_check_wasm32() {
  local args=() crate
  for crate in $(wasm32_crates); do args+=(-p "$crate"); done
  log "cargo check --target wasm32-unknown-unknown ${args[*]}"
  cargo check --target wasm32-unknown-unknown "${args[@]}"
}
stage_test_native() { cargo test --workspace; }
stage_test_wasm() {
  local crate
  for crate in $(wasm_test_crates); do
    log "wasm-pack test --node $crate"
    wasm-pack --log-level warn test --node "$crate"
  done
}
stage_build_wasm() { STANCELAB_SETUP_DONE=1 ./scripts/build-wasm.sh; }
stage_check_js() {
  tsc -p web   # the viewer (browser globals)
  tsc -p tests # the Node and browser tests and scripts/*.mjs (Node globals)
}
stage_test_node() { node --test tests/node/; }
stage_test_browser() { node --test tests/browser/; }
# The Python companion: its unit tests (bad input, colours) and, in headless Chromium, the
# viser page on two documents `stancelab export` writes of the example trial.
stage_test_companion() {
  local bin="${CARGO_TARGET_DIR:-target}/debug/stancelab" example=test-output/companion/example.dem.results.json
  # Absolute: the companion runs from companion/.
  case "$bin" in /*) ;; *) bin="$PWD/$bin" ;; esac
  cargo build -p stancelab-cli
  mkdir -p test-output/companion
  "$bin" export examples/synthetic.stlb --out "$example" >/dev/null
  STANCELAB="$bin" STANCELAB_RESULTS_EXAMPLE="$example" "$COMPANION_VENV/bin/python" -m unittest discover -s companion/tests
  STANCELAB="$bin" STANCELAB_COMPANION_PYTHON="$COMPANION_VENV/bin/python" node --test tests/companion/
}

# The foreign trial generator (tests/peer/foreign, numpy only): its unit tests. The suite that
# runs the diagnosis on its trials is tests/peer/foreign/run_suite.sh (minutes; not in CI).
stage_test_foreign() {
  "$COMPANION_VENV/bin/python" -m unittest discover -s tests/peer/foreign -p 'test_*.py'
  "$COMPANION_VENV/bin/python" -m unittest discover -s tests/peer/real_stances -p 'test_*.py'
}

# Every reader of untrusted bytes under libFuzzer (nightly and cargo-fuzz, installed by
# scripts/fuzz.sh when missing), 10 s per target: a smoke run that keeps the suite short; the
# long runs are `./scripts/fuzz.sh --seconds N` or `--long`.
stage_fuzz() { ./scripts/fuzz.sh --seconds 10; }

STAGES=(fmt clippy doc check-wasm32 test-native test-wasm build-wasm check-js test-node test-browser test-companion test-foreign fuzz)

if [ "${1:-}" = --list ]; then
  printf '%s\n' "${STAGES[@]}"
  exit 0
fi
selected=("${STAGES[@]}")
if [ "$#" -gt 0 ]; then
  for name in "$@"; do
    printf '%s\n' "${STAGES[@]}" | grep -qx -- "$name" \
      || die "unknown stage $name; stages: ${STAGES[*]}"
  done
  selected=("$@")
fi

summary=()
current=""
started_at=0
run_started=$SECONDS
on_exit() {
  local status=$?
  if [ "$status" != 0 ] && [ -n "$current" ]; then
    printf '\n[test] FAILED: stage %s after %ss (exit %s). Rerun it alone: ./scripts/test.sh %s\n' \
      "$current" "$((SECONDS - started_at))" "$status" "$current" >&2
    case "$current" in
      fmt) printf '[test] hint: cargo fmt --all\n' >&2 ;;
      check-js) printf '[test] hint: fix the JSDoc types above (npx tsc -p web; npx tsc -p tests)\n' >&2 ;;
      test-browser) printf '[test] hint: the screenshot is in test-output/\n' >&2 ;;
    esac
  fi
}
trap on_exit EXIT

run_stage() {
  current=$1
  started_at=$SECONDS
  printf '\n[test] ==> %s\n' "$current"
  "stage_${current//-/_}"
  printf '[test] <== %s ok in %ss\n' "$current" "$((SECONDS - started_at))"
  summary+=("$(printf '%-13s %4ss' "$current" "$((SECONDS - started_at))")")
  current=""
}

current=setup
started_at=$SECONDS
printf '[test] ==> setup\n'
./scripts/setup.sh --browser
summary+=("$(printf '%-13s %4ss' setup "$((SECONDS - started_at))")")
current=""

for name in "${selected[@]}"; do
  run_stage "$name"
done

printf '\n[test] all stages passed in %ss:\n' "$((SECONDS - run_started))"
printf '[test]   %s\n' "${summary[@]}"
