"""Command line: load results documents (or simulate trial files with `stancelab export`),
start the viser server on a local port, print its URL, serve until interrupted.

Exit status 2 with one `error: ...` line on standard error for bad input, as the stancelab CLI.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Optional, Sequence

from .document import ResultsFileError, load_results

REPO_ROOT = Path(__file__).resolve().parents[2]


class UsageError(Exception):
    """Bad arguments or a failed export; printed as `error: ...`, exit status 2."""


def is_results_file(path: Path) -> bool:
    """A .json file is a results document; anything else is a trial for `stancelab export`."""
    return path.suffix.lower() == ".json"


def stancelab_command() -> list[str]:
    """How to run the native CLI: $STANCELAB, `stancelab` on PATH, a built binary of this
    repository, or `cargo run --release`."""
    env = os.environ.get("STANCELAB")
    if env:
        return [env]
    found = shutil.which("stancelab")
    if found:
        return [found]
    target = Path(os.environ.get("CARGO_TARGET_DIR", REPO_ROOT / "target"))
    for profile in ("release", "debug"):
        binary = target / profile / "stancelab"
        if binary.is_file():
            return [str(binary)]
    if shutil.which("cargo") and (REPO_ROOT / "Cargo.toml").is_file():
        return ["cargo", "run", "--quiet", "--release", "-p", "stancelab-cli", "--manifest-path", str(REPO_ROOT / "Cargo.toml"), "--"]
    raise UsageError("cannot find the stancelab CLI to simulate a trial: build it (cargo build --release -p stancelab-cli), put it on PATH, or set STANCELAB")


def export_trial(trial: Path, export_args: Sequence[str], out_dir: Path) -> Path:
    """Runs `stancelab export TRIAL --out FILE [model args]` and returns FILE."""
    out = out_dir / f"{trial.stem}.results.json"
    cmd = [*stancelab_command(), "export", str(trial), "--out", str(out), *export_args]
    try:
        done = subprocess.run(cmd, capture_output=True, text=True)
    except OSError as e:
        raise UsageError(f"cannot run {cmd[0]}: {e.strerror}") from None
    if done.returncode != 0:
        message = " ".join(done.stderr.split()).removeprefix("error: ") or f"exit status {done.returncode}"
        raise UsageError(f"stancelab export {trial}: {message}")
    return out


def parse_args(argv: Optional[Sequence[str]]) -> argparse.Namespace:
    parser = argparse.ArgumentParser(
        prog="python -m stancelab_companion",
        description="Show stancelab results in 3-D in the browser (viser). Several files give a results selector.",
        epilog="Arguments after `--` go to `stancelab export` for trial files, e.g. `-- --law neptune`.",
    )
    parser.add_argument("inputs", nargs="+", metavar="RESULTS.json|TRIAL", help="results documents (.json) or trial files to simulate")
    parser.add_argument("--port", type=int, default=8080, help="local port (default 8080; the next free one if taken)")
    parser.add_argument("--host", default="127.0.0.1", help="address to listen on (default 127.0.0.1)")
    parser.add_argument("--exit-after", type=float, default=None, metavar="S", help=argparse.SUPPRESS)
    argv = list(sys.argv[1:] if argv is None else argv)
    export_args: list[str] = []
    if "--" in argv:
        cut = argv.index("--")
        argv, export_args = argv[:cut], argv[cut + 1 :]
    args = parser.parse_args(argv)
    args.export_args = export_args
    return args


def main(argv: Optional[Sequence[str]] = None) -> int:
    args = parse_args(argv)
    started = time.monotonic()
    try:
        with tempfile.TemporaryDirectory(prefix="stancelab-companion-") as tmp:
            documents = []
            for name in args.inputs:
                path = Path(name)
                if not path.exists():
                    raise UsageError(f"{path}: no such file")
                if not is_results_file(path):
                    path = export_trial(path, args.export_args, Path(tmp))
                documents.append(load_results(path))
            return serve(documents, args, started)
    except (ResultsFileError, UsageError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2


def serve(documents: list, args: argparse.Namespace, started: float) -> int:
    import viser  # imported late: bad input is reported without starting anything

    from .scene import Companion

    server = viser.ViserServer(host=args.host, port=args.port, verbose=False)
    try:
        companion = Companion(server, documents)
        url = f"http://{args.host}:{server.get_port()}"
        print(url, flush=True)
        print(json.dumps({"url": url, "documents": [d.path for d in documents], "startup_s": round(time.monotonic() - started, 3)}), file=sys.stderr, flush=True)
        deadline = None if args.exit_after is None else time.monotonic() + args.exit_after
        while deadline is None or time.monotonic() < deadline:
            time.sleep(0.2)
        companion.playing = False
    except KeyboardInterrupt:
        pass
    finally:
        server.stop()
    return 0
