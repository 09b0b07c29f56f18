"""pytest set-up: import rtlab from this checkout's python/ folder, with the
library from $RTLAB_BUILD_DIR (the Makefile sets it) or build/."""
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent.parent
sys.path.insert(0, str(ROOT / "python"))
