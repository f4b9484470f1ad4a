"""Fault survival of a sort-last session (bench/faults.sh runs it).

For each role (slave, display, ars, master) and kind (kill: SIGKILL, stop:
SIGSTOP), `runs` times: an aura-launch session of 4 slaves and the display
at 128x128 with a fixed camera, so that every frame is the same image; at a
random frame the victim gets the signal (a slave of a random rank). A run
passes when
  - the display and the master name the victim (a slave's rank, the
    display, the master; the launcher the ARS) within Server.timeoutMs + 1 s,
    each on a line of its own (see NAMERS);
  - aura-launch exits, non-zero where the session failed (every case but a
    frozen ARS, which the wired session no longer needs: there the frames
    go on and aura-launch is stopped with SIGTERM, 143);
  - none of the session's processes is left;
  - every frame written is whole: the PNG decodes to the image of frame 0.
Prints the table role x kind: passes/runs, and the failures' reasons.
"""

import argparse
import os
import random
import re
import shutil
import signal
import subprocess
import sys
import threading
import time
import zlib

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ROLES = ["slave", "display", "ars", "master"]
KINDS = {"kill": signal.SIGKILL, "stop": signal.SIGSTOP}


def namers(role, rank):
    """The (prefix, pattern) lines that must name the victim."""
    if role == "slave":
        return [("[display]", rf"\brank {rank}\b"), ("[master]", rf"\b(slave|rank) {rank}\b")]
    if role == "display":
        return [("[master]", r"display")]
    if role == "master":
        return [("[display]", r"master")]
    return [("aura-launch:", r"\bars\b")]


class Session:
    """One aura-launch session; its output lines kept with their times."""

    def __init__(self, build, out, timeout_ms, volume, frames=100000):
        self.out = out
        shutil.rmtree(out, ignore_errors=True)
        os.makedirs(out)
        cmd = [os.path.join(build, "apps", "aura-launch"), "-n", "4", "--display", "--out", os.path.join(out, "frames"),
               "--config", os.path.join(ROOT, "config", "aura.cfg"), "--set", f"Server.timeoutMs={timeout_ms}", "--",
               "aura-volume", "--volume", volume, "--tf", "mri-brain", "--frames", str(frames), "--size", "128x128",
               "--eye", "0", "-3", "1"]
        env = dict(os.environ, AURA_TOKEN="faults-bench", LP_NUM_THREADS="1")
        self.proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, env=env, text=True,
                                     start_new_session=True, errors="replace")
        self.lines = []
        self.lock = threading.Lock()
        self.reader = threading.Thread(target=self._read, daemon=True)
        self.reader.start()

    def _read(self):
        with open(os.path.join(self.out, "launch.log"), "w") as log:
            for line in self.proc.stdout:
                log.write(line)
                log.flush()
                with self.lock:
                    self.lines.append((time.monotonic(), line.rstrip("\n")))

    def frames(self):
        d = os.path.join(self.out, "frames")
        return sorted(f for f in os.listdir(d) if f.endswith(".png")) if os.path.isdir(d) else []

    def processes(self):
        """role name -> pid of aura-launch's children (a slave as 'slave R' by its --rank-hint)."""
        found = {}
        for pid in os.listdir("/proc"):
            if not pid.isdigit():
                continue
            try:
                with open(f"/proc/{pid}/stat") as f:
                    ppid = int(f.read().rsplit(")", 1)[1].split()[1])
                with open(f"/proc/{pid}/cmdline", "rb") as f:
                    args = f.read().decode(errors="replace").split("\0")
            except (OSError, IndexError, ValueError):
                continue
            if ppid != self.proc.pid:
                continue
            name = os.path.basename(args[0])
            if name == "aura-slave":
                found[f"slave {args[args.index('--rank-hint') + 1]}"] = int(pid)
            elif name in ("aura-ars", "aura-display"):
                found[name[5:]] = int(pid)
            else:
                found["master"] = int(pid)
        return found

    def named(self, since, prefix, pattern):
        """The time of the first line after `since` that starts with prefix and matches pattern, or None."""
        with self.lock:
            for t, line in self.lines:
                if t >= since and line.startswith(prefix) and re.search(pattern, line[len(prefix):]):
                    return t
        return None


def alive(pid):
    """True for a process that exists and is no zombie."""
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().rsplit(")", 1)[1].split()[0] != "Z"
    except OSError:
        return False


def png_pixels(path):
    """The decompressed IDAT stream of a PNG (the filtered rows), or None if the file is not a whole PNG."""
    try:
        with open(path, "rb") as f:
            data = f.read()
    except OSError:
        return None
    if data[:8] != b"\x89PNG\r\n\x1a\n" or not data.endswith(b"IEND\xaeB`\x82"):
        return None
    idat, pos = b"", 8
    while pos + 8 <= len(data):
        n = int.from_bytes(data[pos:pos + 4], "big")
        kind = data[pos + 4:pos + 8]
        if kind == b"IDAT":
            idat += data[pos + 8:pos + 8 + n]
        pos += 12 + n
    try:
        return zlib.decompress(idat)
    except zlib.error:
        return None


def run_once(args, role, kind, index, rng):
    out = os.path.join(args.out, f"{role}-{kind}-{index}")
    session = Session(args.build, out, args.timeout_ms, args.volume)
    reasons = []
    try:
        at = rng.randint(2, 8)
        deadline = time.monotonic() + 60
        while len(session.frames()) <= at and session.proc.poll() is None and time.monotonic() < deadline:
            time.sleep(0.02)
        procs = session.processes()
        if len(session.frames()) <= at or len(procs) != 7:
            return [f"no frame {at} within 60 s ({len(procs)} processes)"], out
        rank = rng.randrange(4)
        victim = procs[f"slave {rank}" if role == "slave" else role]
        frames_before = len(session.frames())
        os.kill(victim, KINDS[kind])
        t0 = time.monotonic()
        limit = args.timeout_ms / 1000.0 + 1.0
        needs = namers(role, rank)
        frozen_ars = role == "ars" and kind == "stop"
        while time.monotonic() < t0 + limit and session.proc.poll() is None:
            if all(session.named(t0, p, r) for p, r in needs) and not frozen_ars:
                break
            time.sleep(0.02)
        if frozen_ars:
            if len(session.frames()) <= frames_before:
                reasons.append("the frames stopped with the ARS frozen")
            session.proc.send_signal(signal.SIGTERM)
        try:
            status = session.proc.wait(timeout=args.timeout_ms / 1000.0 + 15)
        except subprocess.TimeoutExpired:
            reasons.append("aura-launch did not exit")
            os.killpg(session.proc.pid, signal.SIGKILL)
            status = session.proc.wait()
        # Judged once aura-launch is gone, so that a late line gives its delay.
        session.reader.join(timeout=5)
        for prefix, pattern in [] if frozen_ars else needs:
            t = session.named(t0, prefix, pattern)
            if t is None:
                reasons.append(f"no '{prefix}' line matching /{pattern}/")
            elif t - t0 > limit:
                reasons.append(f"'{prefix}' named the victim after {t - t0:.1f} s, over {limit:.1f} s")
        expected = 143 if frozen_ars else None
        if expected is not None and status != expected:
            reasons.append(f"aura-launch exited with {status}, expected {expected}")
        if expected is None and status == 0:
            reasons.append("aura-launch exited with 0 after the fault")
        time.sleep(0.5)  # init reaps what aura-launch left
        left = [f"{name} ({pid})" for name, pid in procs.items() if alive(pid)]
        if left:
            reasons.append("left running: " + ", ".join(left))
            for pid in procs.values():
                try:
                    os.kill(pid, signal.SIGKILL)
                except OSError:
                    pass
        names = session.frames()
        reference = png_pixels(os.path.join(out, "frames", names[0])) if names else None
        bad = [n for n in names if reference is None or png_pixels(os.path.join(out, "frames", n)) != reference]
        if bad:
            reasons.append(f"{len(bad)} of {len(names)} frames not whole or not frame 0's image: {', '.join(bad[:3])}")
        return reasons, out
    finally:
        if session.proc.poll() is None:
            os.killpg(session.proc.pid, signal.SIGKILL)
            session.proc.wait()
        session.reader.join(timeout=5)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--runs", type=int, default=20, help="runs per role and kind (default 20)")
    p.add_argument("--roles", default=" ".join(ROLES), help="roles to fault (default: all)")
    p.add_argument("--kinds", default=" ".join(KINDS), help="kill, stop or both (default)")
    p.add_argument("--timeout-ms", type=int, default=5000, help="Server.timeoutMs of the session (default 5000, the shipped one)")
    p.add_argument("--volume", default=os.path.join(ROOT, "data", "mri-head.nii.gz"))
    p.add_argument("--build", default=os.path.join(ROOT, "build"))
    p.add_argument("--out", default=os.path.join(ROOT, "out", "faults"))
    p.add_argument("--seed", type=int, default=None, help="random seed (default: from the clock, printed)")
    p.add_argument("--keep", action="store_true", help="keep the folders of passing runs too")
    args = p.parse_args()
    seed = args.seed if args.seed is not None else int(time.time())
    rng = random.Random(seed)
    print(f"faults: seed {seed}, {args.runs} runs per cell, Server.timeoutMs={args.timeout_ms}", flush=True)
    table, failures = {}, []
    for role in args.roles.split():
        for kind in args.kinds.split():
            passes = 0
            for i in range(args.runs):
                reasons, out = run_once(args, role, kind, i, rng)
                if reasons:
                    failures.append(f"{role} {kind} #{i} ({out}): " + "; ".join(reasons))
                    print(f"faults: FAIL {failures[-1]}", flush=True)
                else:
                    passes += 1
                    if not args.keep:
                        shutil.rmtree(out, ignore_errors=True)
            table[(role, kind)] = passes
            print(f"faults: {role} {kind}: {passes}/{args.runs}", flush=True)
    kinds = args.kinds.split()
    print("\n| role | " + " | ".join(kinds) + " |\n|---|" + "---|" * len(kinds))
    for role in args.roles.split():
        print(f"| {role} | " + " | ".join(f"{table[(role, k)]}/{args.runs}" for k in kinds) + " |")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
