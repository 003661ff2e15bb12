"""Run every benchmark script in this folder (``make bench``).

Each ``bench_*.py`` is a standalone script that prints its own table; pass
``--quick`` to run the smaller sizes only.
"""

from __future__ import annotations

import pathlib
import subprocess
import sys


def main(argv=None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    here = pathlib.Path(__file__).parent
    status = 0
    for script in sorted(here.glob("bench_*.py")):
        print(f"\n=== {script.name} ===", flush=True)
        rc = subprocess.call([sys.executable, str(script), *argv])
        if rc:
            print(f"{script.name} exited with {rc}", flush=True)
            status = 1
    return status


if __name__ == "__main__":
    sys.exit(main())
