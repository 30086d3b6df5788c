# Shared helpers for the scripts in this folder; source it, do not run it.
# Sets the repository root as the working directory and puts the tools on PATH.

STANCELAB_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$STANCELAB_ROOT"

# Pins. wasm-bindgen must equal the `wasm-bindgen = "=..."` pin in Cargo.toml, or wasm-pack
# refuses the package; wasm-pack and wasm-bindgen-cli are installed with cargo (prebuilt
# downloads do not work without general network access).
WASM_PACK_VERSION=0.15.1
WASM_BINDGEN_VERSION=0.2.130
NODE_MAJOR_MIN=20
# scripts/fuzz.sh: libFuzzer needs nightly's -Z sanitizer flags; the main build stays on stable.
# A dated nightly, so that a nightly regression cannot fail the fuzz stage overnight.
FUZZ_TOOLCHAIN=nightly-2026-05-20
CARGO_FUZZ_VERSION=0.13.2
CHROMIUM="${STANCELAB_CHROMIUM:-/usr/bin/chromium}"
# The Python companion's venv (scripts/setup.sh --browser makes it; kept out of the work tree).
COMPANION_VENV="${STANCELAB_COMPANION_VENV:-$HOME/.cache/stancelab/companion-venv}"

export PATH="$HOME/.cargo/bin:$STANCELAB_ROOT/node_modules/.bin:$PATH"

script_name="$(basename "$0" .sh)"
log() { printf '[%s] %s\n' "$script_name" "$*"; }
die() {
  printf '[%s] error: %s\n' "$script_name" "$*" >&2
  exit 1
}
have() { command -v "$1" >/dev/null 2>&1; }

# Runs a command as root (directly, or through sudo when not root).
as_root() {
  if [ "$(id -u)" = 0 ]; then
    "$@"
  elif have sudo; then
    sudo "$@"
  else
    die "need root for: $* (run as root or install sudo)"
  fi
}

# Installs a pinned cargo binary. --locked first (the versions its authors tested); if that
# lock file no longer resolves against the registry (wasm-bindgen-cli 0.2.130 pins a
# webpki-roots release the index lacks), retry with freshly resolved dependencies.
cargo_install_pinned() {
  local crate=$1 version=$2 minutes=$3
  log "installing $crate $version with cargo (about $minutes min, once per machine)"
  if ! cargo install "$crate" --version "$version" --locked; then
    log "$crate $version: its lock file does not resolve here; retrying without --locked"
    cargo install "$crate" --version "$version"
  fi
}
