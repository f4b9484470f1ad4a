#!/usr/bin/env python3
"""Sort-last compositing on an emulated cluster with shaped links (bench/cluster-net.sh).

One network namespace per rank and one for the display (and, for whole
sessions, one for the master and the ARS), on a bridge
(scripts/netns-cluster.sh); every host's link is shaped with an HTB class to
the given rate, both ways (the head's end of the veth: to the host; eth0 in
the host: from it), as a switched full-duplex network would be.

Two kinds of run:
  composite (the default)  aura-bench-netcomposite: the strategies over
      the TcpCommunicator on the slaves' real brick images (dumped once per
      scene and n by aura-launch --dump), the tiles to a display process; a
      frame runs from the display's go to its assembled image. This is the
      network's and the compositing's part of a frame, which the thesis
      measured: on this machine's two shared cores llvmpipe spends seconds
      rendering a 512x512 frame, which would hide every link.
  session  whole sessions (aura-slave, aura-display, aura-volume): fps from
      the display's performance log and the bytes of the busiest link; the
      links are shaped once the first frame is shown (the first update ships
      the volume, which a real cluster reads from its disks).

The model, rgba8 (bpp 4), P = W*H*bpp, dense pixels, per frame:
  normal      nothing between ranks; the display's link carries n*P
  binaryswap  P*(1-1/n) out of (and into) each rank, then P into the display
  directsend  P*(n-1)/n out of each rank, then P into the display
  pipeline    n-1 ring steps of P/n out of each rank, then P into the display
  stencil     (sessions, 64 boxes) 2*n*P into the display (colour, depth)
A composite frame does the two phases one after the other: its time is at
least (rank bytes + display bytes) / B, with B the link's measured TCP
throughput. The same sum over the measured bytes (sparse forms, compression)
is the "wire" column.
"""

import argparse
import os
import shlex
import subprocess
import sys
import time

import cluster_session  # the session kind
import suite  # machine_info, renderer_string, shown

ROOT = suite.ROOT
MODES = ["normal", "binaryswap", "directsend", "pipeline", "stencil"]
NETNS = os.path.join(ROOT, "scripts", "netns-cluster.sh")
PROBE_PORT = 7702


def run(cmd, **kw):
    return subprocess.run(cmd, check=True, capture_output=True, text=True, timeout=60, **kw)


class Cluster:
    """netns-cluster.sh up HOSTS: host i is namespace aura<ID>h<i> at address 10+i."""

    def __init__(self, hosts):
        out = run(["bash", NETNS, "up", str(hosts), "--owner", str(os.getpid())]).stdout
        env = dict(line.split("=", 1) for line in out.splitlines() if "=" in line)
        self.id = env["AURA_NETNS_ID"]
        self.addresses = env["AURA_NETNS_HOSTS"].strip('"').split()
        self.namespaces = env["AURA_NETNS_NAMESPACES"].strip('"').split()

    def down(self):
        subprocess.run(["bash", NETNS, "down", self.id], capture_output=True, timeout=60)

    def address(self, host):
        return self.addresses[host - 1]

    def prefix(self, host):
        return ["ip", "netns", "exec", self.namespaces[host - 1]]

    def shape(self, host, rate):
        """Both directions of host's link at `rate` (tc syntax, e.g. 100mbit); None: unshaped."""
        for pre, dev in (([], self.namespaces[host - 1]), (self.prefix(host), "eth0")):
            subprocess.run(pre + ["tc", "qdisc", "del", "dev", dev, "root"], capture_output=True, timeout=10)
            if rate:
                run(pre + ["tc", "qdisc", "add", "dev", dev, "root", "handle", "1:", "htb", "default", "10"])
                run(pre + ["tc", "class", "add", "dev", dev, "parent", "1:", "classid", "1:10", "htb", "rate", rate,
                           "ceil", rate])

    def throughput(self, sender, receiver, megabytes):
        """Measured TCP payload bytes/s from host `sender` to `receiver` (both links shaped)."""
        sink = ("import socket,sys\ns=socket.socket();s.setsockopt(socket.SOL_SOCKET,socket.SO_REUSEADDR,1)\n"
                f"s.bind(('{self.address(receiver)}',{PROBE_PORT}));s.listen(1);c,_=s.accept()\n"
                "while c.recv(1<<20):pass\n")
        source = ("import socket,time\nb=bytes(1<<20);s=socket.create_connection(('%s',%d),5)\n"
                  "t=time.monotonic()\nfor _ in range(%d):s.sendall(b)\ns.shutdown(socket.SHUT_WR);s.recv(1)\n"
                  "print(time.monotonic()-t)\n") % (self.address(receiver), PROBE_PORT, megabytes)
        server = subprocess.Popen(self.prefix(receiver) + ["python3", "-c", sink])
        try:
            for _ in range(100):
                r = subprocess.run(self.prefix(sender) + ["python3", "-c", source], capture_output=True, text=True,
                                   timeout=120)
                if r.returncode == 0:
                    return megabytes * (1 << 20) / float(r.stdout)
                time.sleep(0.05)  # the sink is not listening yet
            raise RuntimeError("throughput probe: " + r.stderr.strip())
        finally:
            try:
                server.wait(timeout=30)
            except subprocess.TimeoutExpired:
                server.kill()
                server.wait(timeout=10)


def model_bytes(mode, n, size):
    """(bytes out of one rank to its peers, bytes into the display), dense."""
    p = size * size * suite.BPP
    peers = {"normal": 0, "stencil": 0, "binaryswap": p * (1 - 1 / n)}.get(mode, p * (n - 1) / n)
    return peers, {"normal": n * p, "stencil": 2 * n * p}.get(mode, p)


def dump_images(build, volume, n, size, out):
    """The slaves' brick images of one orbit frame and its visibility order (aura-launch --dump)."""
    if os.path.exists(os.path.join(out, "order-frame_0000.txt")):
        return out
    cmd = [os.path.join(build, "apps", "aura-launch"), "-n", str(n), "--display", "--out", out + "/final", "--dump",
           out, "--config", os.path.join(ROOT, "config", "sortlast.cfg"), "--set", f"Display.width={size}",
           "--set", f"Display.height={size}", "--set", "Server.timeoutMs=120000", "--",
           os.path.join(build, "apps", "aura-volume"), "--volume", volume, "--tf", "ct-bone", "--frames", "1",
           "--size", f"{size}x{size}"]
    os.makedirs(out, exist_ok=True)
    with open(out + ".log", "w") as log:
        subprocess.run(cmd, stdout=log, stderr=subprocess.STDOUT, check=True, timeout=600)
    return out


def run_composite(cluster, case, build, images, frames, warmup, port, logs):
    """aura-bench-netcomposite: rank r on host r+1, the display on host n+1."""
    n = case["n"]
    hosts = " ".join(cluster.address(h) for h in range(1, n + 2))
    common = [os.path.join(build, "bench", "aura-bench-netcomposite"), "--hosts", hosts, "--images", images, "--mode",
              case["mode"], "--sparse", case["sparse"], "--compress", case["compress"], "--frames", str(frames), "--warmup", str(warmup), "--port",
              str(port)]
    env = ["env", f"LP_NUM_THREADS=1"] + [f"{k}={v}" for k, v in case.get("env", {}).items()]
    os.makedirs(os.path.dirname(logs), exist_ok=True)
    files = [open(f"{logs}-{who}.log", "w+") for who in ["display"] + [f"rank{r}" for r in range(n)]]
    procs = [subprocess.Popen(cluster.prefix(n + 1) + env + common + ["--display"], stdout=files[0],
                              stderr=subprocess.STDOUT, text=True)]
    deadline = time.monotonic() + 30
    while "listening" not in open(files[0].name).read() and procs[0].poll() is None and time.monotonic() < deadline:
        time.sleep(0.02)
    procs += [subprocess.Popen(cluster.prefix(r + 1) + env + common + ["--rank", str(r)], stdout=files[r + 1],
                               stderr=subprocess.STDOUT, text=True) for r in range(n)]
    result = {"command": suite.shown(env + common + ["--display"])}
    try:
        for p in procs:
            p.wait(timeout=120 + 5 * frames * n)
    except subprocess.TimeoutExpired:
        for p in procs:
            p.kill()
            p.wait(timeout=10)
        result["status"] = "failed: timed out"
        return result
    outs = [open(f.name).read() for f in files]
    if any(p.returncode != 0 for p in procs):
        result["status"] = "failed: " + " | ".join(o.strip() for o in outs if "error" in o)[:300]
        return result
    fields = dict(w.split("=", 1) for w in outs[0].split() if "=" in w)
    result.update({"status": "ok", "fps": 1000.0 / float(fields["median_ms"]), "peer_bytes": int(fields["peer_bytes"]),
                   "display_bytes": int(fields["display_bytes"]), "max_diff": int(fields["max_diff"])})
    return result


def fmt(v, d=1):
    return "" if v is None else f"{v:.{d}f}"


def make_volume_256(out):
    """The CT head (256x256x108) resampled to 256 slices, nearest in z: a 256^3 int16 volume."""
    path = os.path.join(out, "ct-head-256.mhd")
    if os.path.exists(path):
        return path
    src = os.path.join(ROOT, "data", "ct-head.raw")
    slice_bytes = 256 * 256 * 2
    with open(src, "rb") as f:
        data = f.read()
    if len(data) != slice_bytes * 108:
        raise RuntimeError(f"{src}: {len(data)} bytes, expected 256x256x108 int16")
    with open(os.path.join(out, "ct-head-256.raw"), "wb") as f:
        for z in range(256):
            k = min(107, int((z + 0.5) * 108 / 256))
            f.write(data[k * slice_bytes:(k + 1) * slice_bytes])
    with open(path, "w") as f:
        f.write("ObjectType = Image\nNDims = 3\nDimSize = 256 256 256\nElementType = MET_SHORT\n"
                f"ElementSpacing = 0.9570312 0.9570312 {1.5 * 108 / 256:.6f}\nElementByteOrderMSB = False\n"
                "ElementDataFile = ct-head-256.raw\n")
    return path


def main():
    ap = argparse.ArgumentParser(description="Sort-last compositing over shaped links (bench/cluster-net.sh).")
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--out", default=os.path.join(ROOT, "out", "cluster-net"))
    ap.add_argument("--kind", choices=["composite", "session"], default="composite")
    ap.add_argument("--rates", default="100mbit 1gbit", help="HTB rates, tc syntax (default: 100mbit 1gbit)")
    ap.add_argument("--ranks", default="2 4 8")
    ap.add_argument("--modes", default="", help="default: every mode (composite: not stencil)")
    ap.add_argument("--scenes", default="ct 256", help="ct: data/ct-head.mhd; 256: it resampled to 256^3")
    ap.add_argument("--size", type=int, default=512)
    ap.add_argument("--frames", type=int, default=8, help="timed frames (session: warm-up included)")
    ap.add_argument("--warmup", type=int, default=3)
    ap.add_argument("--sparse", default="off", help="composite: SortLast sparse values to run, e.g. 'off rle'")
    ap.add_argument("--compress", default="off", help="composite: SortLast compress values to run, e.g. 'off lz4'")
    ap.add_argument("--sets", default="", help="session: extra --set for every process, e.g. 'SortLast.sparse=rle'")
    ap.add_argument("--label", default="", help="a name for this run's table file")
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    ranks = [int(n) for n in args.ranks.split()]
    modes = args.modes.split() or [m for m in MODES if args.kind == "session" or m != "stencil"]
    volumes = {"ct": os.path.join(ROOT, "data", "ct-head.mhd")}
    if "256" in args.scenes.split():
        volumes["256"] = make_volume_256(args.out)
    extra = dict(s.split("=", 1) for s in args.sets.split())
    cluster = Cluster(max(ranks) + 2)
    rows = []
    port = 7710
    try:
        for rate in args.rates.split():
            for h in range(1, max(ranks) + 3):
                cluster.shape(h, rate)
            bw = cluster.throughput(1, 2, 64 if "g" in rate else 16)
            print(f"cluster-net: {rate}: measured {bw / 1e6:.1f} MB/s host 1 -> host 2", flush=True)
            for scene in args.scenes.split():
                for mode in modes:
                    if mode == "stencil" and scene != args.scenes.split()[0]:
                        continue  # stencil renders boxes, not the volume: once per n
                    for n in ranks:
                        variants = [(s, c) for s in args.sparse.split() for c in args.compress.split()]
                        for sparse, compress in (variants if args.kind == "composite" else [("-", "-")]):
                            name = f"{rate}-{scene}-{mode}-n{n}" + ("" if sparse == "-" else f"-{sparse}-{compress}")
                            t = time.monotonic()
                            case = {"n": n, "mode": mode, "size": args.size, "volume": volumes[scene], "sets": extra,
                                    "sparse": sparse, "compress": compress}
                            if args.kind == "composite":
                                images = dump_images(args.build, volumes[scene], n, args.size,
                                                     os.path.join(args.out, "images", f"{scene}-n{n}"))
                                port += 2
                                r = run_composite(cluster, case, args.build, images, args.frames, args.warmup, port,
                                                  os.path.join(args.out, "runs", name))
                            else:
                                r = cluster_session.run_case(cluster, case, args.build, os.path.join(args.out, "runs", name),
                                             args.frames, args.warmup, rate)
                            peers, display = model_bytes(mode, n, args.size)
                            r.update({"rate": rate, "bw": bw, "scene": "64 boxes" if mode == "stencil" else scene,
                                      "mode": mode, "n": n, "sparse": sparse, "compress": compress, "model_peers": peers,
                                      "model_display": display})
                            print(f"cluster-net: {name}: {r['status']} fps {fmt(r.get('fps'))} "
                                  f"({time.monotonic() - t:.0f} s)", flush=True)
                            rows.append(r)
    finally:
        cluster.down()
    write(args, rows)
    return 0 if all(r["status"] == "ok" for r in rows) else 1


def composite_row(r, bw):
    mb = lambda b: fmt(b / 1e6, 2)
    model_s = (r["model_peers"] + r["model_display"]) / bw
    cells = [r["scene"], r["mode"], str(r["n"]), r["sparse"], r["compress"]]
    if r["status"] != "ok":
        return cells + [r["status"]] + [""] * 6
    wire_s = (r["peer_bytes"] + r["display_bytes"]) / bw
    return cells + [fmt(r["fps"]), mb(r["peer_bytes"]), mb(r["display_bytes"]), fmt(1 / wire_s),
                    mb(r["model_peers"]) + " + " + mb(r["model_display"]), fmt(1 / model_s), str(r["max_diff"])]


def session_row(r, bw):
    model = max(r["model_peers"] + r["model_display"] / r["n"], r["model_display"])  # the busiest link
    cells = [r["scene"], r["mode"], str(r["n"])]
    if r["status"] != "ok":
        return cells + [r["status"]] + [""] * 6
    return cells + [fmt(r["fps"]), r["busiest"], fmt(r["busiest_bytes"] / 1e6, 2), fmt(bw / r["busiest_bytes"]),
                    fmt(model / 1e6, 2), fmt(bw / model), fmt(r["render_max_ms"])]


def write(args, rows):
    m = suite.machine_info()
    composite = args.kind == "composite"
    lines = [f"# Emulated cluster, {args.kind}, {args.size}x{args.size}", "",
             f"Machine: {m['cpu']}, {m['nproc']} cores; {m['uptime']}. Renderer: {suite.renderer_string()}.", ""]
    if composite:
        lines += [f"{args.frames} timed frames after {args.warmup}; fps = 1000 / the median frame (the display's go "
                  "to its assembled image). MB per frame: out of the busiest rank to its peers, into the display. "
                  "wire fps: B / (both), the measured bytes; model: the dense bytes and B / their sum. max diff: "
                  "of the final image from the sequential composite, /255.", ""]
        header = ["scene", "mode", "n", "sparse", "compress", "fps", "rank MB", "display MB", "wire fps", "model MB",
                  "model fps", "max diff"]
    else:
        lines += [f"{args.frames} frames per session, the first {args.warmup} not timed; fps = 1000 / the display's "
                  "median frame_ms. Busiest link: the process direction that moved the most bytes per frame; "
                  "link fps: B / those bytes. Model: the dense bytes on the busiest link and B / them (frames "
                  "overlap in a session: framesInFlight 2). render: the slowest slave's opengl + readback ms.", ""]
        header = ["scene", "mode", "n", "fps", "busiest link", "MB", "link fps", "model MB", "model fps",
                  "render ms"]
    for rate in args.rates.split():
        part = [r for r in rows if r["rate"] == rate]
        if not part:
            continue
        bw = part[0]["bw"]
        lines += [f"## {rate} (measured B = {bw / 1e6:.1f} MB/s)", "", "| " + " | ".join(header) + " |",
                  "|" + "---|" * len(header)]
        lines += ["| " + " | ".join((composite_row if composite else session_row)(r, bw)) + " |" for r in part]
        lines.append("")
    lines += ["Command: " + " ".join(shlex.quote(a) for a in ["bash", "bench/cluster-net.sh"] + sys.argv[1:]), ""]
    if rows:
        lines += ["One run's display, for instance:", "", "    " + rows[-1]["command"], ""]
    name = "cluster-net-" + args.kind + (f"-{args.label}" if args.label else "")
    with open(os.path.join(args.out, name + ".md"), "w") as f:
        f.write("\n".join(lines))
    print("\n".join(lines))


if __name__ == "__main__":
    sys.exit(main())
