"""pytest set-up: import rtlab from this checkout's python/ folder, with the
library from $RTLAB_BUILD_DIR (the Makefile sets it) or build/."""
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent.parent
sys.path.insert(0, str(ROOT / "python"))


def generate(out, *args):
    """experiments/generate.py with args, writing into out."""
    subprocess.run([sys.executable, str(ROOT / "experiments" / "generate.py"), *args, "-o", str(out)], check=True,
                   capture_output=True)


def orbit_frames(out, frames, triangles):
    """The scene files of generate.py orbit, in order."""
    generate(out, "orbit", "--frames", str(frames), "--triangles", str(triangles))
    return sorted(Path(out).glob("orbit-*-f*.json"))


@pytest.fixture
def rtlab_exe():
    """The rtlab program of the build under test."""
    return os.path.join(os.environ.get("RTLAB_BUILD_DIR", str(ROOT / "build")), "rtlab")
