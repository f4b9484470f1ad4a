"""A long sort-last session (bench/soak.sh runs it): `frames` frames (default
10,000) with 4 slaves at 128x128 through aura-launch, the session of
bench/faults.py without a fault. Every `interval` seconds it samples the RSS
(VmRSS) and the open file descriptors (/proc/PID/fd) of every process of the
session, with the frames written so far, into OUT/samples.csv. At the end it
prints, per process, RSS and fds at the first sample, at 10% of the frames
and at the end, and whether they stayed flat: from 10% (start-up, the GL
context and Mesa's warm-up are done by then) to the end, RSS may grow by at
most FLAT_RSS_MIB and the fd count not at all (at 10% and at the end, each
the least of WINDOW samples: a transient fd is no leak). It passes
when aura-launch exits 0, every process is flat and every frame 0..N-1 is
written, whole and equal to frame 0 (the camera is fixed).
"""

import argparse
import os
import re
import signal
import subprocess
import sys
import time

from faults import ROOT, Session, png_pixels

# 4 MiB over the 9,000 frames after the 10% mark of the default soak: a leak
# of 470 bytes a frame fails; malloc's arena noise (about 1 MiB) passes.
FLAT_RSS_MIB = 4.0
# Samples (at --interval) of which the least is taken at 10% and at the end.
WINDOW = 5


def sample(pid):
    """(RSS in KiB, open fds) of pid, or None once it is gone."""
    try:
        with open(f"/proc/{pid}/status") as f:
            rss = next(int(line.split()[1]) for line in f if line.startswith("VmRSS:"))
        return rss, len(os.listdir(f"/proc/{pid}/fd"))
    except (OSError, StopIteration):
        return None


def frames_written(session):
    """Frame files so far (a cheap count: no PNG is read)."""
    d = os.path.join(session.out, "frames")
    try:
        return sum(1 for f in os.scandir(d) if f.name.endswith(".png"))
    except OSError:
        return 0


def check_frames(session, frames):
    """The reasons the frames are not exactly 0..frames-1, whole and alike (an empty list when they are)."""
    names = session.frames()
    indices = sorted(int(m.group(1)) for m in (re.fullmatch(r"frame_(\d+)\.png", n) for n in names) if m)
    reasons = []
    missing = sorted(set(range(frames)) - set(indices))
    if missing or len(indices) != frames or len(names) != frames:
        reasons.append(f"{len(names)} frame files for {frames} frames; missing {missing[:5]}{'...' if len(missing) > 5 else ''}")
    reference = png_pixels(os.path.join(session.out, "frames", names[0])) if names else None
    bad = [n for n in names if reference is None or png_pixels(os.path.join(session.out, "frames", n)) != reference]
    if bad:
        reasons.append(f"{len(bad)} frames not whole or not frame 0's image: {', '.join(bad[:3])}")
    return reasons


def report(samples, frames):
    """Prints the table and returns the roles that are not flat."""
    print(f"\n| process | samples | RSS MiB start / 10% / end | fds start / 10% / end | flat |\n|---|---|---|---|---|")
    grown = []
    for role in sorted(samples):
        rows = samples[role]
        # The samples from the first one at 10% of the frames, and those before the last frame
        # (after it the processes close their links and exit).
        at = next((i for i, r in enumerate(rows) if r[0] >= frames / 10), len(rows) - 1)
        before = [r for r in rows[at:] if r[0] < frames] or rows[at:]
        # Each the least of WINDOW samples: a leak stays, a file open for one frame's PNG does not.
        mark = [min(r[k] for r in rows[at:at + WINDOW]) for k in (1, 2)]
        end = [min(r[k] for r in before[-WINDOW:]) for k in (1, 2)]
        flat = (end[0] - mark[0]) / 1024 <= FLAT_RSS_MIB and end[1] <= mark[1]
        if not flat:
            grown.append(role)
        print(f"| {role} | {len(rows)} | {rows[0][1] / 1024:.1f} / {mark[0] / 1024:.1f} / {end[0] / 1024:.1f} | "
              f"{rows[0][2]} / {mark[1]} / {end[1]} | {'yes' if flat else 'NO'} |")
    print(f"\nflat: RSS at the end at most {FLAT_RSS_MIB:g} MiB over RSS at 10% of the frames, fds not more; "
          f"each the least of {WINDOW} samples")
    return grown


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--frames", type=int, default=10000, help="frames of the session (default 10000)")
    p.add_argument("--interval", type=float, default=3.0, help="seconds between samples (default 3)")
    p.add_argument("--volume", default=os.path.join(ROOT, "data", "mri-head.nii.gz"))
    p.add_argument("--build", default=os.path.join(ROOT, "build"))
    p.add_argument("--out", default=os.path.join(ROOT, "out", "soak"))
    args = p.parse_args()
    session = Session(args.build, args.out, 5000, args.volume, args.frames)
    # SIGINT or SIGTERM ends the session early and reports what was sampled (the run then fails).
    stopped = []
    for signum in (signal.SIGINT, signal.SIGTERM):
        signal.signal(signum, lambda *_: stopped.append(frames_written(session)) if not stopped else None)
    samples = {}  # role -> [(frames written, RSS KiB, fds)]
    start = time.monotonic()
    with open(os.path.join(args.out, "samples.csv"), "w") as csv:
        csv.write("seconds,frames,process,rss_kib,fds\n")
        while session.proc.poll() is None:
            written = frames_written(session)
            for role, pid in session.processes().items():
                s = sample(pid)
                if s:
                    samples.setdefault(role, []).append((written,) + s)
                    csv.write(f"{time.monotonic() - start:.1f},{written},{role},{s[0]},{s[1]}\n")
            csv.flush()
            if stopped:
                os.killpg(session.proc.pid, signal.SIGTERM)
                break
            time.sleep(args.interval)
    try:
        status = session.proc.wait(timeout=30)
    except subprocess.TimeoutExpired:
        os.killpg(session.proc.pid, signal.SIGKILL)
        status = session.proc.wait()
    session.reader.join(timeout=5)
    seconds = time.monotonic() - start
    reasons = check_frames(session, args.frames)
    print(f"soak: {args.frames} frames in {seconds:.0f} s, {len(session.frames())} written, "
          f"aura-launch exited with {status}; samples in {os.path.join(args.out, 'samples.csv')}")
    grown = report(samples, args.frames) if samples else ["no process sampled"]
    if stopped:
        reasons.insert(0, f"stopped by a signal at {stopped[0]} of {args.frames} frames (the table's end is that point)")
    if status != 0:
        reasons.append(f"aura-launch exited with {status}")
    if grown:
        reasons.append("not flat: " + ", ".join(grown))
    for reason in reasons:
        print(f"soak: FAIL {reason}")
    if not reasons:
        print("soak: PASS")
    return 1 if reasons else 0


if __name__ == "__main__":
    sys.exit(main())
