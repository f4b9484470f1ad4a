#!/usr/bin/env python3
"""Aura's benchmark suite: the thesis' chapter 5 figures, measured.

Runs real sort-last sessions on localhost (aura-launch: ARS, n slaves, the
display server, the master aura-volume) with the performance logs on
(docs/performance.md), and turns the per-frame CSVs into tables (CSV and
Markdown) and plots (PNG, with gnuplot) in out/bench/:

  fig5_1_strategies   fps per compositing strategy, n = 1, 2, 4, 8, 512x512
  fig5_2_window       fps per window size with binary swap
  fig5_3_slave        component usage on the slaves (n = 8), % of frame time
  fig5_4_display      component usage on the display server (n = 8)
  bytes_per_rank      bytes a slave sends per frame against xy*bpp*(1-1/n) + xy*bpp/n
  runs                every run: medians, bytes, load, the exact command

Started by bench/suite.sh (bench/README.md); plain python3, no packages.
"""

import argparse
import csv
import ctypes
import ctypes.util
import os
import shlex
import shutil
import statistics
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BPP = 4  # bytes per pixel of Renderer framebuffer="rgba8", the default the suite keeps
BOXES = 64  # the opaque mesh scene of the stencil row (stencil cannot composite a volume)

# (key, label, SortLast mode, premultiplied, scene). Labels have no commas (CSV, gnuplot).
STRATEGIES = [
    ("normal", "normal", "normal", True, "volume"),
    ("binaryswap", "binary swap", "binaryswap", True, "volume"),
    ("stencil", "stencil (64 boxes)", "stencil", True, "boxes"),
    ("directsend", "direct send", "directsend", True, "volume"),
    ("pipeline", "pipeline", "pipeline", True, "volume"),
    ("straight", "binary swap straight alpha", "binaryswap", False, "volume"),
]

# Stacking order of the component plots: the slave chain as it runs, then
# the barrier and the rest. Phases not listed here follow in the order seen.
SLAVE_PHASES = ["receive", "forward", "sort_last", "opengl", "readback", "composite", "peer_send",
                "peer_receive", "compose", "send_buffer", "gl_finish", "finish_frame"]
DISPLAY_PHASES = ["receive", "compose", "present"]


class Case:
    def __init__(self, strategy, n, size, sparse="off"):
        self.key, self.label, self.mode, self.premultiplied, self.scene = strategy
        self.n, self.size, self.sparse = n, size, sparse
        self.id = f"{self.key}-n{n}-{size}" + ("" if sparse == "off" else f"-{sparse}")
        self.result = None  # a dict once run

    def command(self, build, outdir, frames):
        """The aura-launch command line; values left at their default are not set."""
        sets = [f"SortLast.mode={self.mode}", f"Display.width={self.size}", f"Display.height={self.size}"]
        if not self.premultiplied:
            sets.append("SortLast.premultiplied=off")
        if self.sparse != "off":
            sets.append(f"SortLast.sparse={self.sparse}")
        # The first frame ships the 14 MB volume to every slave: on a loaded
        # machine that outlasts the default 5 s network wait.
        sets += ["Server.timeoutMs=120000", "Performance.enabled=on",
                 f"Performance.output={outdir}/perf-%s.csv"]
        cmd = [os.path.join(build, "apps", "aura-launch"), "-n", str(self.n), "--config",
               os.path.join(ROOT, "config", "sortlast.cfg"), "--display", "--out", os.path.join(outdir, "frames")]
        for s in sets:
            cmd += ["--set", s]
        cmd += ["--", "aura-volume"]
        if self.scene == "boxes":
            cmd += ["--boxes", str(BOXES)]
        else:
            cmd += ["--volume", os.path.join(ROOT, "data", "ct-head.mhd"), "--tf", "ct-bone"]
        return cmd + ["--frames", str(frames)]


def shown(cmd):
    """A command as one shell line, paths relative to the repository."""
    return " ".join(shlex.quote(a.replace(ROOT + "/", "")) for a in cmd)


# ---------------------------------------------------------------- machine

def machine_info():
    model = "unknown"
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    model = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    uptime = subprocess.run(["uptime"], capture_output=True, text=True).stdout.strip()
    return {"nproc": len(os.sched_getaffinity(0)), "cpu": model, "uptime": uptime}


def renderer_string():
    """GL_RENDERER of an OSMesa context, the slaves' default Renderer context.

    The slaves do not print theirs, so the suite asks Mesa the same way.
    """
    try:
        lib = ctypes.CDLL(ctypes.util.find_library("OSMesa") or "libOSMesa.so.8")
        lib.OSMesaCreateContextExt.restype = ctypes.c_void_p
        lib.OSMesaCreateContextExt.argtypes = [ctypes.c_uint, ctypes.c_int, ctypes.c_int, ctypes.c_int,
                                               ctypes.c_void_p]
        lib.OSMesaMakeCurrent.argtypes = [ctypes.c_void_p, ctypes.c_void_p, ctypes.c_uint, ctypes.c_int,
                                          ctypes.c_int]
        lib.OSMesaDestroyContext.argtypes = [ctypes.c_void_p]
        lib.glGetString.restype = ctypes.c_char_p
        ctx = lib.OSMesaCreateContextExt(0x1908, 24, 0, 0, None)  # GL_RGBA
        if not ctx:
            raise OSError("OSMesaCreateContextExt failed")
        buf = (ctypes.c_ubyte * 64)()
        try:
            if not lib.OSMesaMakeCurrent(ctx, buf, 0x1401, 4, 4):  # GL_UNSIGNED_BYTE
                raise OSError("OSMesaMakeCurrent failed")
            name = lib.glGetString(0x1F01).decode()  # GL_RENDERER
        finally:
            lib.OSMesaDestroyContext(ctx)
        return f"{name} (Mesa OSMesa, GL_RENDERER)"
    except (OSError, AttributeError) as e:
        return f"llvmpipe (Mesa OSMesa) (not probed: {e})"


# ---------------------------------------------------------------- running

def read_perf(path, warmup):
    """The measured rows of one performance CSV: whole frames after the warm-up."""
    with open(path, newline="") as f:
        rows = [{k: float(v) for k, v in r.items()} for r in csv.DictReader(f)]
    return [r for r in rows if r["frames"] == 1 and r["frame"] >= warmup]


def phase_of(column):
    """The component a CSV column counts in (peer steps folded by direction), or None."""
    if not column.endswith("_ms") or column == "frame_ms":
        return None
    name = column[:-3]
    if name.startswith("step") and name.endswith("_send"):
        return "peer_send"
    if name.startswith("step") and name.endswith("_receive"):
        return "peer_receive"
    return name


def components(rows_per_process):
    """Mean ms per frame of each component over all frames of all processes."""
    total = {}
    count = 0
    for rows in rows_per_process:
        for r in rows:
            count += 1
            for column, value in r.items():
                phase = phase_of(column)
                if phase:
                    total[phase] = total.get(phase, 0.0) + value
            total["frame"] = total.get("frame", 0.0) + r["frame_ms"]
    return {k: v / count for k, v in total.items()} if count else {}


def quantile(values, q):
    s = sorted(values)
    i = q * (len(s) - 1)
    lo = int(i)
    return s[lo] + (s[min(lo + 1, len(s) - 1)] - s[lo]) * (i - lo)


def run_case(case, build, runs_dir, frames, warmup):
    outdir = os.path.join(runs_dir, case.id)
    os.makedirs(outdir, exist_ok=True)
    cmd = case.command(build, outdir, frames)
    load = os.getloadavg()[0]
    start = time.monotonic()
    with open(os.path.join(outdir, "launch.log"), "w") as log:
        try:
            rc = subprocess.run(cmd, stdout=log, stderr=subprocess.STDOUT, cwd=ROOT,
                                timeout=120 + 20 * frames * max(1, case.size // 512) ** 2).returncode
        except subprocess.TimeoutExpired:
            rc = "timeout"
    result = {"command": shown(cmd), "load1": load, "wall_s": time.monotonic() - start}
    # Keep the last frame to look at; the others are only a cost on disk.
    frames_dir = os.path.join(outdir, "frames")
    pngs = sorted(os.listdir(frames_dir)) if os.path.isdir(frames_dir) else []
    for png in pngs[:-1]:
        os.remove(os.path.join(frames_dir, png))
    if rc != 0:
        with open(os.path.join(outdir, "launch.log")) as f:
            lines = [l.strip() for l in f if "error" in l or "aura-launch:" in l]
        result["status"] = f"failed ({rc}): " + (lines[0] if lines else "see " + outdir + "/launch.log")
        return result
    try:
        display = read_perf(os.path.join(outdir, "perf-display.csv"), warmup)
        master = read_perf(os.path.join(outdir, "perf-master.csv"), warmup)
        slaves = [read_perf(os.path.join(outdir, f"perf-slave{r}.csv"), warmup) for r in range(case.n)]
    except (OSError, KeyError, ValueError) as e:
        result["status"] = f"failed: performance log: {e}"
        return result
    if not display or not master or not all(slaves):
        result["status"] = f"failed: fewer than {warmup + 1} frames in a performance log"
        return result
    frame_ms = [r["frame_ms"] for r in display]
    sent = [statistics.mean(r["bytes_sent"] for r in rows) for rows in slaves]
    result.update({
        "status": "ok",
        "frames": len(frame_ms),
        "display_ms": statistics.median(frame_ms),
        "display_p25": quantile(frame_ms, 0.25),
        "display_p75": quantile(frame_ms, 0.75),
        "master_ms": statistics.median(r["frame_ms"] for r in master),
        "sent_mean": statistics.mean(sent),
        "sent_max": max(sent),
        "display_received": statistics.mean(r["bytes_received"] for r in display),
        "slave_components": components(slaves),
        "display_components": components([display]),
    })
    return result


# ---------------------------------------------------------------- output

def fmt(value, digits=2):
    return "" if value is None else f"{value:.{digits}f}"


class Writer:
    """Writes each table as CSV (with '#' header lines) and Markdown, and its plot."""

    def __init__(self, out, header_lines, gnuplot):
        self.out, self.header, self.gnuplot = out, header_lines, gnuplot
        self.sections = []  # (title, markdown) for summary.md
        self.plot_notes = []

    def table(self, name, title, note, command, columns, rows):
        meta = self.header + [f"command: {command}"] + ([note] if note else [])
        with open(os.path.join(self.out, name + ".csv"), "w", newline="") as f:
            for line in [title] + meta:
                f.write("# " + line + "\n")
            w = csv.writer(f, lineterminator="\n")
            w.writerow(columns)
            w.writerows(rows)
        md = [f"## {title}", ""] + [f"- {line}" for line in meta] + [""]
        md.append("| " + " | ".join(columns) + " |")
        md.append("|" + "---|" * len(columns))
        md += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
        text = "\n".join(md) + "\n"
        with open(os.path.join(self.out, name + ".md"), "w") as f:
            f.write(text)
        self.sections.append((name, text))

    def plot(self, name, script):
        """Runs gnuplot on the script (kept as NAME.gp beside the PNG)."""
        gp = os.path.join(self.out, name + ".gp")
        with open(gp, "w") as f:
            f.write(f"set terminal pngcairo size 960,600 noenhanced font ',11'\n"
                    f"set output '{name}.png'\nset datafile separator ','\n"
                    f"set key autotitle columnheader outside right\nset grid ytics\n" + script)
        if not self.gnuplot:
            return
        p = subprocess.run([self.gnuplot, os.path.basename(gp)], cwd=self.out, capture_output=True, text=True)
        if p.returncode != 0:
            self.plot_notes.append(f"{name}.png: gnuplot failed: {p.stderr.strip()}")


# Distinct bar colours (gnuplot's own cycle repeats after 8); not_measured is grey.
COLOURS = ["#9400d3", "#009e73", "#56b4e9", "#e69f00", "#f0e442", "#0072b2", "#e51e10", "#000000",
           "#cc79a7", "#8b4513", "#00ced1", "#228b22", "#ff69b4", "#4b0082", "#bdb76b"]


def histogram(csvname, ylabel, columns, titles, xlabel, stacked=False, ymax="*"):
    """A gnuplot clustered (or row-stacked) bar chart of COLUMNS of CSVNAME, labelled by column 1."""
    style = "rowstacked" if stacked else "clustered gap 1"
    lines = [f"set style data histograms\nset style histogram {style}\nset style fill solid 0.85 border -1\n"
             f"set boxwidth 0.75\nset yrange [0:{ymax}]\nset ylabel '{ylabel}'\nset xlabel '{xlabel}'\n"
             f"set xtics rotate by -20\n"]
    parts = []
    for i, (column, title) in enumerate(zip(columns, titles)):
        src = f"'{csvname}'" if i == 0 else "''"
        colour = "#a0a0a0" if title == "not_measured" else COLOURS[i % len(COLOURS)]
        parts.append(f"{src} using {column}{':xtic(1)' if i == 0 else ''} lc rgb '{colour}' title '{title}'")
    return "".join(lines) + "plot " + ", \\\n     ".join(parts) + "\n"


def fps(result):
    return 1000.0 / result["display_ms"] if result and result.get("status") == "ok" else None


def main():
    ap = argparse.ArgumentParser(description="Aura's benchmark suite (thesis chapter 5); see bench/README.md.")
    ap.add_argument("--build", default=os.path.join(ROOT, "build"), help="build folder with apps/ (default build/)")
    ap.add_argument("--out", default=os.path.join(ROOT, "out", "bench"), help="output folder (default out/bench/)")
    ap.add_argument("--quick", action="store_true",
                    help="a short test of the suite: n = 1, 4, no 1024x1024, 6 frames")
    ap.add_argument("--frames", type=int, help="frames per run, warm-up included (default 23, --quick 6)")
    ap.add_argument("--warmup", type=int, default=3, help="frames left out at the start of each run (default 3)")
    ap.add_argument("--command", help=argparse.SUPPRESS)  # how the suite was started, for the tables
    args = ap.parse_args()
    args.command = args.command or shown(["python3", "bench/suite.py"] + sys.argv[1:])
    frames = args.frames or (6 if args.quick else 23)
    if frames <= args.warmup:
        ap.error(f"--frames {frames} leaves nothing after {args.warmup} warm-up frames")
    ns = [1, 4] if args.quick else [1, 2, 4, 8]
    sizes = [256, 512] if args.quick else [256, 512, 1024]
    for tool in ("aura-launch", "aura-ars", "aura-slave", "aura-display", "aura-volume"):
        if not os.access(os.path.join(args.build, "apps", tool), os.X_OK):
            sys.exit(f"suite: {args.build}/apps/{tool} not found: build first (bench/suite.sh does)")
    if not os.path.exists(os.path.join(ROOT, "data", "ct-head.mhd")):
        sys.exit("suite: data/ct-head.mhd not found: run scripts/setup.sh")

    out = os.path.abspath(args.out)
    shutil.rmtree(out, ignore_errors=True)
    runs_dir = os.path.join(out, "runs")
    os.makedirs(runs_dir)
    machine = machine_info()
    renderer = renderer_string()
    gnuplot = shutil.which("gnuplot")

    by_id = {}

    def case(strategy, n, size, sparse="off"):
        c = Case(strategy, n, size, sparse)
        return by_id.setdefault(c.id, c)

    swap = STRATEGIES[1]
    fig1 = [[case(s, n, 512) for n in ns] for s in STRATEGIES]
    fig2 = [[case(swap, n, size) for n in ns] for size in sizes]
    sparse_rows = {sp: [case(swap, n, 512, sp) for n in ns] for sp in ("off", "rect", "rle")}
    cases = list(by_id.values())

    print(f"suite: {len(cases)} runs of {frames} frames ({args.warmup} warm-up) on {machine['nproc']} cores "
          f"({machine['cpu']}), {renderer}; results in {out}", flush=True)
    began = time.monotonic()
    sparse_missing = None
    for i, c in enumerate(cases, 1):
        what = f"[{i}/{len(cases)}] {c.label}, n = {c.n}, {c.size}x{c.size}" + \
               ("" if c.sparse == "off" else f", sparse {c.sparse}")
        if c.sparse != "off" and sparse_missing:
            c.result = {"status": "skipped: " + sparse_missing, "command": "", "load1": 0, "wall_s": 0}
            print(f"{what}: skipped", flush=True)
            continue
        print(f"{what} ...", end=" ", flush=True)
        c.result = run_case(c, args.build, runs_dir, frames, args.warmup)
        r = c.result
        if r["status"] == "ok":
            print(f"{1000 / r['display_ms']:.2f} fps ({r['display_ms']:.0f} ms/frame, {r['wall_s']:.0f} s, "
                  f"{time.monotonic() - began:.0f} s so far)", flush=True)
        else:
            print(r["status"], flush=True)
            if c.sparse != "off" and "sparse" in r["status"]:
                sparse_missing = "this build has no SortLast sparse: " + r["status"]

    header = [f"machine: {machine['nproc']} cores, {machine['cpu']}; at start: {machine['uptime']}; "
              f"at end: {subprocess.run(['uptime'], capture_output=True, text=True).stdout.strip()}",
              f"renderer: {renderer}; llvmpipe threads per slave: aura-launch's default, "
              f"LP_NUM_THREADS = max(1, {machine['nproc']} / n)",
              f"frames: {frames} per run, the first {args.warmup} left out; fps = 1000 / median of the display "
              f"server's frame_ms (present to present: the delivered frame rate)"]
    w = Writer(out, header, gnuplot)
    cols = [f"n={n}" for n in ns]
    largest = by_id[f"binaryswap-n{ns[-1]}-512"]
    template = shown(largest.command(args.build, os.path.join(runs_dir, "CASE"), frames))
    template = template.replace(f"-n {ns[-1]}", "-n N")

    # Fig 5.1
    w.table("fig5_1_strategies", "Fig. 5.1: frames per second per compositing strategy, 512x512, CT head",
            f"stencil renders {BOXES} opaque boxes (aura-volume --boxes {BOXES}): it composites by depth and "
            f"cannot composite a volume; straight alpha = SortLast.premultiplied=off",
            f"{args.command}; each run: {template} (with the strategy's SortLast.mode)",
            ["strategy"] + cols, [[row[0].label] + [fmt(fps(c.result)) for c in row] for row in fig1])
    w.plot("fig5_1_strategies", histogram("fig5_1_strategies.csv", "frames per second",
                                          range(2, 2 + len(ns)), cols, "compositing strategy"))

    # Fig 5.2
    w.table("fig5_2_window", "Fig. 5.2: frames per second per window size, binary swap, CT head", "",
            f"{args.command}; each run: {template} (with the size in Display.width, Display.height)",
            ["window"] + cols, [[f"{size}x{size}"] + [fmt(fps(c.result)) for c in row]
                                for size, row in zip(sizes, fig2)])
    w.plot("fig5_2_window", histogram("fig5_2_window.csv", "frames per second", range(2, 2 + len(ns)), cols,
                                      "window size (pixels)"))

    # Figs 5.3 and 5.4: the largest n.
    for name, title, key, order in (
            ("fig5_3_slave", "Fig. 5.3: component usage on the slave side", "slave_components", SLAVE_PHASES),
            ("fig5_4_display", "Fig. 5.4: component usage on the display server", "display_components",
             DISPLAY_PHASES)):
        runs = [row[-1] for row in fig1]
        seen = [p for c in runs if c.result["status"] == "ok" for p in c.result[key] if p != "frame"]
        phases = [p for p in order if p in seen]
        phases += [p for p in dict.fromkeys(seen) if p not in phases and p != "not_measured"]
        phases.append("not_measured")
        rows = []
        for c in runs:
            comp = c.result.get(key) if c.result["status"] == "ok" else None
            if comp:
                rows.append([c.label, fmt(comp["frame"], 1)] +
                            [fmt(100.0 * comp.get(p, 0.0) / comp["frame"], 1) for p in phases])
            else:
                rows.append([c.label, ""] + [""] * len(phases))
        w.table(name, f"{title}, n = {ns[-1]}, 512x512: percent of the frame time",
                "mean over the measured frames" + (" and the ranks" if key == "slave_components" else "") +
                "; frame_ms = mean frame time; peer_send/peer_receive = all steps step<T>_send/_receive "
                "(the compositing peers); finish_frame = the barrier (waiting for the children's FrameDone); "
                "not_measured = frame time outside every scope (docs/performance.md)",
                f"{args.command}; each run: {template.replace('-n N', f'-n {ns[-1]}')} "
                "(with the strategy's SortLast.mode)",
                ["strategy", "frame_ms"] + [p + "_pct" for p in phases], rows)
        # The parts add up to 100% (rounding aside) unless a phase ran on another thread.
        top = max([sum(float(v) for v in row[2:] if v) for row in rows] + [0.0])
        w.plot(name, histogram(name + ".csv", "percent of frame time", range(3, 3 + len(phases)), phases,
                               "compositing strategy", stacked=True, ymax="100" if top <= 100.5 else "*"))

    # Bytes per rank per frame, binary swap.
    rows = []
    for k, n in enumerate(ns):
        swap_bytes = 512 * 512 * BPP * (1 - 1 / n)
        tile = 512 * 512 * BPP / n
        row = [str(n), f"{swap_bytes:.0f}", f"{tile:.0f}", f"{swap_bytes + tile:.0f}"]
        for sp in ("off", "rect", "rle"):
            r = sparse_rows[sp][k].result
            ok = r["status"] == "ok"
            row += [fmt(r["sent_mean"], 0) if ok else "", fmt(r["sent_max"], 0) if ok else "",
                    fmt(r["sent_mean"] / (swap_bytes + tile), 3) if ok else ""]
        r = sparse_rows["off"][k].result
        row.append(fmt(r["display_received"], 0) if r["status"] == "ok" else "")
        rows.append(row)
    sparse_note = f"; sparse: {sparse_missing}" if sparse_missing else ""
    # A chain that accepts SortLast sparse but does not hand it to the
    # strategy sends dense messages: say so rather than show equal columns.
    same = [sp for sp in ("rect", "rle") if all(
        a.result["status"] == b.result["status"] == "ok" and abs(a.result["sent_mean"] - b.result["sent_mean"]) <=
        1e-3 * b.result["sent_mean"] for a, b in zip(sparse_rows[sp], sparse_rows["off"]) if a.n > 1)]
    if same and any(n > 1 for n in ns):
        sparse_note += (f"; {' and '.join(same)} sent as many bytes as dense (within 0.1%): SortLast.sparse had "
                        "no effect on the wire in this build")
    w.table("bytes_per_rank", "Bytes sent per slave per frame, binary swap, 512x512, CT head",
            f"model: swap = xy*bpp*(1-1/n), tile = xy*bpp/n (the final tile to the display), bpp = {BPP} (rgba8); "
            "measured: bytes_sent of each slave's log, mean per frame, then mean and max over the ranks "
            "(headers, the scene delta forwarded to the children and FrameDone included); "
            "ratio = mean / model total; display_received = bytes the display read per frame (dense)"
            + sparse_note,
            f"{args.command}; each run: {template} (with SortLast.sparse=rect or rle for the sparse columns)",
            ["n", "model_swap", "model_tile", "model_total", "dense_mean", "dense_max", "dense_ratio",
             "rect_mean", "rect_max", "rect_ratio", "rle_mean", "rle_max", "rle_ratio", "display_received"],
            rows)
    w.plot("bytes_per_rank",
           "set logscale x 2\nset xlabel 'slaves n'\nset ylabel 'bytes per slave per frame'\nset yrange [0:*]\n"
           "set xtics (" + ", ".join(f"'{n}' {n}" for n in ns) + f")\nset xrange [0.8:{ns[-1] * 1.25}]\n"
           "set key outside below\n"
           "plot 'bytes_per_rank.csv' using 1:4 with linespoints lw 2 title 'model xy*bpp', "
           "'' using 1:2 with lines dt 2 title 'model swap xy*bpp*(1-1/n)', "
           "'' using 1:5 with linespoints title 'dense', '' using 1:8 with linespoints title 'sparse rect', "
           "'' using 1:11 with linespoints title 'sparse rle'\n")

    # Every run.
    run_rows = []
    for c in cases:
        r = c.result
        ok = r["status"] == "ok"
        run_rows.append([c.id, c.mode, "on" if c.premultiplied else "off", c.sparse, c.scene, c.n,
                         f"{c.size}x{c.size}", r.get("frames", ""), fmt(r.get("display_ms"), 1),
                         fmt(r.get("display_p25"), 1), fmt(r.get("display_p75"), 1), fmt(fps(r)),
                         fmt(r.get("master_ms"), 1), fmt(r.get("sent_mean"), 0) if ok else "",
                         fmt(r["load1"]), fmt(r["wall_s"], 0), r["status"], r["command"]])
    w.table("runs", "Every run", "display_ms = median frame_ms of the display server (p25, p75: quartiles); "
            "master_ms = median frame_ms of the master; sent_mean = bytes a slave sends per frame (mean); "
            "load1 = 1-minute load average before the run",
            args.command,
            ["case", "mode", "premultiplied", "sparse", "scene", "n", "window", "frames", "display_ms",
             "display_p25", "display_p75", "fps", "master_ms", "sent_mean", "load1", "wall_s", "status",
             "command"], run_rows)

    images = [s for s, _ in w.sections if s != "runs"]
    with open(os.path.join(out, "summary.md"), "w") as f:
        f.write("# Aura benchmark suite: thesis chapter 5\n\n"
                f"Made by `{args.command}` in {time.monotonic() - began:.0f} s. Tables: CSV (lines starting "
                "with # are comments) and Markdown beside this file; plots: PNG from the .gp gnuplot scripts; "
                "each run's logs in runs/CASE/.\n\n")
        if not gnuplot:
            f.write("**No plots**: gnuplot not found (bench/setup-bench.sh installs Debian's gnuplot-nox).\n\n")
        for note in w.plot_notes:
            f.write(f"**{note}**\n\n")
        for name, text in w.sections:
            f.write(text + "\n")
            if name in images and gnuplot and os.path.exists(os.path.join(out, name + ".png")):
                f.write(f"![{name}]({name}.png)\n\n")
    failed = [c for c in cases if c.result["status"].startswith("failed")]
    print(f"suite: done in {time.monotonic() - began:.0f} s; {out}/summary.md" +
          ("" if gnuplot else " (no plots: gnuplot not found)") +
          (f"; {len(failed)} runs failed: " + ", ".join(c.id for c in failed) if failed else ""))
    for note in w.plot_notes:
        print("suite: " + note)
    return 1 if failed or w.plot_notes else 0


if __name__ == "__main__":
    sys.exit(main())
