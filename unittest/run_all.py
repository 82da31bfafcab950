#!/usr/bin/env python3
"""Every test of SPH-LSM: `tools/devenv test [PYTEST ARGS...]` runs this inside
the userland.  pytest's own summary line is the last line; the exit status is
non-zero on any failure."""

import os
import sys
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent

if __name__ == "__main__":
    os.chdir(HERE)
    args = sys.argv[1:] or ["-m", "not slow"]
    sys.exit(pytest.main(["-p", "no:cacheprovider", *args]))
