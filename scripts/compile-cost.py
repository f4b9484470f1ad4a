#!/usr/bin/env python3
# The CPU time (user + sys) of a cold build's compiles, from a sample: every
# K-th translation unit of a compile_commands.json (sorted by path), compiled
# one at a time with ccache off, scaled to all. With a second database, the
# same files are compiled with its flags too, and the ratio is printed (the
# sanitizer build against the plain one). CPU time, not wall time, so that a
# machine shared with others still measures (docs/testing.md).
#   scripts/compile-cost.py build/compile_commands.json 6 [build-asan/compile_commands.json]
import json, os, resource, shlex, subprocess, sys, tempfile


def compile_cpu(entry, out):
    args = shlex.split(entry["command"])
    if os.path.basename(args[0]) == "ccache":
        args = args[1:]
    args[args.index("-o") + 1] = out
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    subprocess.run(args, cwd=entry["directory"], check=True, env=dict(os.environ, CCACHE_DISABLE="1"))
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime


db = sorted(json.load(open(sys.argv[1])), key=lambda e: e["file"])
step = int(sys.argv[2])
other = {e["file"]: e for e in json.load(open(sys.argv[3]))} if len(sys.argv) > 3 else None
sample = [e for e in db[::step] if other is None or e["file"] in other]
total = other_total = 0.0
with tempfile.TemporaryDirectory() as tmp:
    for e in sample:
        t = compile_cpu(e, os.path.join(tmp, "a.o"))
        line = f"{t:7.2f}"
        total += t
        if other is not None:
            u = compile_cpu(other[e["file"]], os.path.join(tmp, "b.o"))
            other_total += u
            line += f" {u:7.2f}"
        print(f"{line} {os.path.relpath(e['file'])}", flush=True)
print(f"{len(sample)} of {len(db)} TUs: {total:.1f} CPU-s, all {total * len(db) / len(sample):.0f} CPU-s (estimate)")
if other is not None:
    print(f"second build: {other_total:.1f} CPU-s, {other_total / total:.2f} times the first")
