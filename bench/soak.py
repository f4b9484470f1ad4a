"""A long sort-last session (bench/soak.sh runs it): `frames` frames (default
10,000) with 4 slaves at 128x128 through aura-launch, the session of
bench/faults.py without a fault. Every `interval` seconds it samples the RSS
(VmRSS) and the open file descriptors (/proc/PID/fd) of every process of the
session; at the end it prints, per process, the first, last and largest of
each, checks that aura-launch exited 0 and that every frame was written.
"""

import argparse
import os
import sys
import time

from faults import ROOT, Session


def sample(pid):
    """(RSS in KiB, open fds) of pid, or None once it is gone."""
    try:
        with open(f"/proc/{pid}/status") as f:
            rss = next(int(line.split()[1]) for line in f if line.startswith("VmRSS:"))
        return rss, len(os.listdir(f"/proc/{pid}/fd"))
    except (OSError, StopIteration):
        return None


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--frames", type=int, default=10000, help="frames of the session (default 10000)")
    p.add_argument("--interval", type=float, default=3.0, help="seconds between samples (default 3)")
    p.add_argument("--volume", default=os.path.join(ROOT, "data", "mri-head.nii.gz"))
    p.add_argument("--build", default=os.path.join(ROOT, "build"))
    p.add_argument("--out", default=os.path.join(ROOT, "out", "soak"))
    args = p.parse_args()
    session = Session(args.build, args.out, 5000, args.volume, args.frames)
    samples = {}  # role -> [(rss, fds)]
    start = time.monotonic()
    while session.proc.poll() is None:
        for role, pid in session.processes().items():
            s = sample(pid)
            if s:
                samples.setdefault(role, []).append(s)
        time.sleep(args.interval)
    status = session.proc.wait()
    session.reader.join(timeout=5)
    seconds = time.monotonic() - start
    written = len(session.frames())
    print(f"soak: {args.frames} frames in {seconds:.0f} s, {written} written, aura-launch exited with {status}")
    print("\n| process | samples | RSS MiB first / last / max | fds first / last / max |\n|---|---|---|---|")
    for role in sorted(samples):
        rss = [s[0] / 1024 for s in samples[role]]
        fds = [s[1] for s in samples[role]]
        print(f"| {role} | {len(rss)} | {rss[0]:.1f} / {rss[-1]:.1f} / {max(rss):.1f} | "
              f"{fds[0]} / {fds[-1]} / {max(fds)} |")
    return 0 if status == 0 and written == args.frames else 1


if __name__ == "__main__":
    sys.exit(main())
