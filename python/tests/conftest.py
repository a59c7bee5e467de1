"""Shared fixtures: the CLI binary the binding is compared with, the shared BEM data."""

import os
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def cli():
    """Runs the command line (`target/release/wecstudy`, built by `cargo test --release`)."""
    exe = Path(os.environ.get("WECSTUDY_CLI", REPO / "target" / "release" / "wecstudy"))
    if not exe.is_file():
        pytest.fail(f"the CLI {exe} is not built: run `cargo build --release` first")

    def run(*args, cwd=None, check=True):
        p = subprocess.run([str(exe), *map(str, args)], capture_output=True, text=True, cwd=cwd)
        if check and p.returncode != 0:
            raise AssertionError(f"wecstudy {' '.join(map(str, args))} failed:\n{p.stderr}")
        return p

    return run


@pytest.fixture(scope="session")
def shared_data():
    """The third-party BEM files (`../shared/data` beside the checkout, or
    `$WECSTUDY_SHARED_DATA`): a visible skip when absent, a failure under
    WECSTUDY_REQUIRE_SHARED=1 (CI)."""
    d = Path(os.environ.get("WECSTUDY_SHARED_DATA", REPO.parent / "shared" / "data"))
    if not d.is_dir():
        msg = f"shared BEM data not found at {d}"
        if os.environ.get("WECSTUDY_REQUIRE_SHARED") == "1":
            pytest.fail(msg + " but WECSTUDY_REQUIRE_SHARED=1")
        pytest.skip("SKIPPED: " + msg)
    return d
