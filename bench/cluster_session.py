"""Whole sort-last sessions on the emulated cluster (bench/cluster-net.py --kind session).

The ARS and the master (aura-volume) on host n+2, aura-display on host n+1,
slave rank r on host r+1, each in its namespace; the links are shaped once
the display has shown the first frame, since the first update ships the
volume, which a real cluster reads from its disks. fps and bytes come from
the performance logs (docs/performance.md).
"""

import os
import signal
import statistics
import subprocess
import time

import suite  # read_perf, shown

ROOT = suite.ROOT
TOKEN = "cluster-net-bench"
ARS_PORT, DISPLAY_PORT = 7700, 7701


def wait_rows(path, rows, timeout, alive):
    """Waits until the CSV at path has `rows` data rows; False on timeout or when alive() fails."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline and alive():
        try:
            with open(path) as f:
                if sum(1 for line in f if line[:1].isdigit()) >= rows:
                    return True
        except OSError:
            pass
        time.sleep(0.05)
    return False


class Session:
    """ARS and master on host n+2, the display on host n+1, slave rank i on host i+1."""

    def __init__(self, cluster, case, build, outdir, frames):
        self.cluster, self.case, self.outdir = cluster, case, outdir
        n = case["n"]
        os.makedirs(outdir, exist_ok=True)
        master, display = n + 2, n + 1
        ars = f"{cluster.address(master)}:{ARS_PORT}"
        disp = f"{cluster.address(display)}:{DISPLAY_PORT}"
        cfg = os.path.join(ROOT, "config", "sortlast.cfg")
        sets = [f"SortLast.mode={case['mode']}", f"Display.width={case['size']}", f"Display.height={case['size']}",
                "Server.timeoutMs=60000", "Performance.enabled=on", f"Performance.output={outdir}/perf-%s.csv"]
        sets += [f"{k}={v}" for k, v in case.get("sets", {}).items()]
        common = ["--config", cfg] + [a for s in sets for a in ("--set", s)]
        apps = os.path.join(build, "apps")
        threads = str(max(1, (os.cpu_count() or 1) // n))
        env = ["env", f"AURA_TOKEN={TOKEN}", f"LP_NUM_THREADS={threads}"]
        self.commands = {
            "ars": (master, [f"{apps}/aura-ars"] + common + ["--expect", str(n), "--port", str(ARS_PORT), "--set",
                                                            f"Server.bind={cluster.address(master)}"]),
            "display": (display, [f"{apps}/aura-display"] + common + [
                "--expect", str(n), "--port", str(DISPLAY_PORT), "--set", f"Server.bind={cluster.address(display)}"]),
        }
        for r in range(n):
            self.commands[f"slave{r}"] = (r + 1, [f"{apps}/aura-slave"] + common + [
                "--set", f"Server.ars={ars}", "--set", f"Server.display={disp}", "--set", "Server.bind=0.0.0.0",
                "--rank-hint", str(r)])
        scene = (["--boxes", "64"] if case["mode"] == "stencil" else ["--volume", case["volume"], "--tf", "ct-bone"])
        self.commands["master"] = (master, [f"{apps}/aura-volume"] + common + [
            "--set", "Server.mode=remote", "--set", f"Server.ars={ars}", "--set", f"Server.display={disp}",
            "--frames", str(frames), "--size", f"{case['size']}x{case['size']}", "--quiet"] + scene)
        self.env = env
        self.procs = {}

    def start(self, name):
        host, cmd = self.commands[name]
        log = open(os.path.join(self.outdir, name + ".log"), "w")
        self.procs[name] = subprocess.Popen(self.cluster.prefix(host) + self.env + cmd, stdout=log,
                                            stderr=subprocess.STDOUT)

    def log_has(self, name, text):
        with open(os.path.join(self.outdir, name + ".log")) as f:
            return text in f.read()

    def wait_listening(self, name, timeout=20):
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline and self.procs[name].poll() is None:
            if self.log_has(name, "listening on"):
                return
            time.sleep(0.05)
        raise RuntimeError(f"{name} did not start listening, see {self.outdir}/{name}.log")

    def stop(self):
        for p in self.procs.values():
            if p.poll() is None:
                p.send_signal(signal.SIGTERM)
        for p in self.procs.values():
            try:
                p.wait(timeout=10)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait(timeout=10)


def run_case(cluster, case, build, outdir, frames, warmup, rate):
    """One session; the links are shaped once the first frame is shown (the first update ships the volume)."""
    n = case["n"]
    hosts = range(1, n + 3)
    for h in hosts:
        cluster.shape(h, None)
    s = Session(cluster, case, build, outdir, frames)
    result = {"command": suite.shown(s.env + s.commands["master"][1])}
    try:
        s.start("ars")
        s.start("display")
        s.wait_listening("ars")
        s.wait_listening("display")
        for r in range(n):
            s.start(f"slave{r}")
        s.start("master")
        master = s.procs["master"]
        if not wait_rows(os.path.join(outdir, "perf-display.csv"), 1, 120, lambda: master.poll() is None):
            raise RuntimeError(f"no first frame, see {outdir}/master.log")
        for h in hosts:
            cluster.shape(h, rate)
        rc = master.wait(timeout=60 + 10 * frames * n)
        if rc != 0:
            raise RuntimeError(f"master exited {rc}, see {outdir}/master.log")
        s.procs["display"].wait(timeout=30)
    except (RuntimeError, subprocess.TimeoutExpired) as e:
        result["status"] = f"failed: {e}"
        return result
    finally:
        s.stop()
    perf = {name: suite.read_perf(os.path.join(outdir, f"perf-{name}.csv"), warmup)
            for name in ["display", "master"] + [f"slave{r}" for r in range(n)]}
    if not all(perf.values()):
        result["status"] = f"failed: fewer than {warmup + 1} frames in a performance log"
        return result
    links = {}
    for name, rows in perf.items():
        links[name + " out"] = statistics.mean(r["bytes_sent"] for r in rows)
        links[name + " in"] = statistics.mean(r["bytes_received"] for r in rows)
    busiest = max(links, key=links.get)
    slaves = [perf[f"slave{r}"] for r in range(n)]
    render = [statistics.mean(r.get("opengl_ms", 0) + r.get("readback_ms", 0) for r in rows) for rows in slaves]
    result.update({
        "status": "ok",
        "frames": len(perf["display"]),
        "fps": 1000.0 / statistics.median(r["frame_ms"] for r in perf["display"]),
        "busiest": busiest,
        "busiest_bytes": links[busiest],
        "slave_sent": statistics.mean(links[f"slave{r} out"] for r in range(n)),
        "render_max_ms": max(render),
    })
    return result
