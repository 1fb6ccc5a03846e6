"""The header line of a results page: the commit, date and machine that made it."""
from __future__ import annotations

import datetime
import os
import pathlib
import platform
import subprocess

REPO = pathlib.Path(__file__).resolve().parents[1]


def header() -> str:
    """'commit <sha>, <date>, <n> CPUs (<model>), Python <version>'."""
    commit = subprocess.run(["git", "-C", str(REPO), "rev-parse", "--short", "HEAD"], capture_output=True,
                            text=True).stdout.strip() or "unknown"
    cpu = platform.processor()
    if os.path.exists("/proc/cpuinfo"):
        with open("/proc/cpuinfo") as info:
            cpu = next((line.split(":", 1)[1].strip() for line in info if line.startswith("model name")), cpu)
    return (f"commit {commit}, {datetime.date.today().isoformat()}, {os.cpu_count()} CPUs ({cpu}), "
            f"Python {platform.python_version()}")
