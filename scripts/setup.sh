#!/usr/bin/env bash
# Installs what the build and the tests need on a fresh machine; skips what is already there.
#
#   ./scripts/setup.sh            Rust wasm target, wasm-pack, wasm-bindgen CLI, Node packages
#   ./scripts/setup.sh --browser  ... and Chromium for the browser tests (apt-get), and the
#                                 Python companion's venv (pip)
#   ./scripts/setup.sh --check    only report what is missing; exit 1 if anything is
#
# Pins live in scripts/lib.sh. First run on a fresh machine: about 6 min of cargo installs.
set -euo pipefail
source "$(dirname "$0")/lib.sh"

want_browser=0
check_only=0
for arg in "$@"; do
  case "$arg" in
    --browser) want_browser=1 ;;
    --check) check_only=1 ;;
    *) die "unknown argument $arg; use --browser and/or --check" ;;
  esac
done
missing=()

# --- Rust --------------------------------------------------------------------------------
have cargo && have rustup \
  || die "cargo and rustup are needed: install Rust with rustup (https://rustup.rs), then rerun"
for component in rustfmt clippy; do
  if ! rustup component list --installed 2>/dev/null | grep -q "^$component"; then
    missing+=("rustup component $component")
    [ "$check_only" = 1 ] || { log "adding the $component component"; rustup component add "$component"; }
  fi
done
if ! rustup target list --installed | grep -qx wasm32-unknown-unknown; then
  missing+=("rust target wasm32-unknown-unknown")
  [ "$check_only" = 1 ] || { log "adding the wasm32-unknown-unknown target"; rustup target add wasm32-unknown-unknown; }
fi

if ! wasm-pack --version 2>/dev/null | grep -qF "$WASM_PACK_VERSION"; then
  missing+=("wasm-pack $WASM_PACK_VERSION")
  [ "$check_only" = 1 ] || cargo_install_pinned wasm-pack "$WASM_PACK_VERSION" 2
fi
if ! wasm-bindgen --version 2>/dev/null | grep -qF "$WASM_BINDGEN_VERSION" \
  || ! wasm-bindgen-test-runner --version 2>/dev/null | grep -qF "$WASM_BINDGEN_VERSION"; then
  missing+=("wasm-bindgen-cli $WASM_BINDGEN_VERSION")
  [ "$check_only" = 1 ] || cargo_install_pinned wasm-bindgen-cli "$WASM_BINDGEN_VERSION" 4
fi
grep -qF "wasm-bindgen = \"=$WASM_BINDGEN_VERSION\"" Cargo.toml \
  || die "Cargo.toml must pin wasm-bindgen = \"=$WASM_BINDGEN_VERSION\" (the CLI version in scripts/lib.sh)"

# --- Node --------------------------------------------------------------------------------
node_major() { node -p 'process.versions.node.split(".")[0]' 2>/dev/null || echo 0; }
if ! have node || ! have npm || [ "$(node_major)" -lt "$NODE_MAJOR_MIN" ]; then
  missing+=("node >= $NODE_MAJOR_MIN and npm")
  if [ "$check_only" = 0 ]; then
    log "installing Node.js and npm from Debian"
    export DEBIAN_FRONTEND=noninteractive
    as_root apt-get update -qq
    as_root apt-get install -y -qq nodejs npm >/dev/null
    [ "$(node_major)" -ge "$NODE_MAJOR_MIN" ] \
      || die "node $(node --version) is too old: install Node.js $NODE_MAJOR_MIN or newer"
  fi
fi
# npm ci when package-lock.json (or node itself) changed since the last install.
npm_stamp=node_modules/.stancelab-installed
want_stamp="$(sha256sum <package-lock.json | cut -d' ' -f1) node-$(node --version 2>/dev/null)"
if [ "$(cat "$npm_stamp" 2>/dev/null)" != "$want_stamp" ]; then
  missing+=("node_modules (npm ci)")
  if [ "$check_only" = 0 ]; then
    log "installing Node packages (npm ci)"
    npm ci --no-audit --no-fund --loglevel=error
    printf '%s' "$want_stamp" >"$npm_stamp"
  fi
fi

# --- Browser -----------------------------------------------------------------------------
if [ "$want_browser" = 1 ] && [ ! -x "$CHROMIUM" ]; then
  missing+=("chromium ($CHROMIUM)")
  if [ "$check_only" = 0 ]; then
    log "installing Debian's chromium for the browser test (a few minutes)"
    export DEBIAN_FRONTEND=noninteractive
    as_root apt-get update -qq
    as_root apt-get install -y -qq chromium >/dev/null
    [ -x "$CHROMIUM" ] || die "chromium was installed but $CHROMIUM is missing; set STANCELAB_CHROMIUM"
  fi
fi

# --- Python companion (companion/, tested with the browser) -------------------------------
# A venv outside the work tree (pip install -r companion/requirements.txt), rebuilt when the
# requirements or the Python change.
if [ "$want_browser" = 1 ]; then
  venv="$COMPANION_VENV"
  venv_stamp="$venv/.stancelab-installed"
  want_venv="$(sha256sum <companion/requirements.txt | cut -d' ' -f1) $(python3 --version 2>&1)"
  if [ "$(cat "$venv_stamp" 2>/dev/null)" != "$want_venv" ]; then
    missing+=("companion venv ($venv)")
    if [ "$check_only" = 0 ]; then
      if ! have python3; then
        log "installing Debian's python3 for the companion"
        as_root apt-get update -qq
        as_root apt-get install -y -qq python3 >/dev/null
      fi
      log "installing the companion's Python packages into $venv"
      python3 -m venv "$venv" 2>/dev/null || {
        as_root apt-get update -qq
        as_root apt-get install -y -qq python3-venv >/dev/null
        python3 -m venv "$venv"
      }
      "$venv/bin/pip" install --quiet --disable-pip-version-check -r companion/requirements.txt
      printf '%s' "$want_venv" >"$venv_stamp"
    fi
  fi
fi

if [ "$check_only" = 1 ]; then
  if [ "${#missing[@]}" -gt 0 ]; then
    log "missing: ${missing[*]}"
    exit 1
  fi
  log "nothing missing"
else
  log "ready: $(rustc --version | cut -d' ' -f1-2), $(wasm-pack --version), $(wasm-bindgen --version)," \
    "node $(node --version)$([ "$want_browser" = 1 ] && printf ', %s' "$("$CHROMIUM" --version 2>/dev/null)")"
fi
