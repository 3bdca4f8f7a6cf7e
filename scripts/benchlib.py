"""What the benchmark scripts share (quality.py, fattal_bench.py): running a command and timing it."""
import os
import subprocess
import sys
import time


def sh(cmd):
    """Runs a shell command and returns its stdout; on failure, exits naming the script and the command"""
    r = subprocess.run(cmd, shell=True, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"{os.path.basename(sys.argv[0])}: failed ({r.returncode}): {cmd}\n{r.stderr}")
    return r.stdout


def wall_times(cmd, runs):
    """The wall time, in seconds, of each of `runs` runs of a shell command"""
    walls = []
    for _ in range(runs):
        t0 = time.perf_counter()
        sh(cmd)
        walls.append(time.perf_counter() - t0)
    return walls
