"""bench/soak.py's verdicts must be able to fail: a process whose RSS grows
past the bound or whose fd count grows is not flat (one sample's transient
fd or buffer is no growth), and a missing, cut or
different frame is reported, on samples and frames made up here."""

import atexit
import os
import shutil
import sys
import tempfile
import zlib

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "bench"))
import soak  # noqa: E402


def png(pixel):
    """A whole 1x1 grey PNG of the given value."""
    def chunk(kind, data):
        return len(data).to_bytes(4, "big") + kind + data + zlib.crc32(kind + data).to_bytes(4, "big")
    header = (1).to_bytes(4, "big") * 2 + bytes([8, 0, 0, 0, 0])
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(bytes([0, pixel]))) + chunk(b"IEND", b"")


class Frames:
    """What check_frames reads of a Session: out and frames()."""

    def __init__(self, files):
        self.out = tempfile.mkdtemp(prefix="soak-verdict-")
        atexit.register(shutil.rmtree, self.out, True)
        os.makedirs(os.path.join(self.out, "frames"))
        for name, data in files.items():
            with open(os.path.join(self.out, "frames", name), "wb") as f:
                f.write(data)

    def frames(self):
        return sorted(os.listdir(os.path.join(self.out, "frames")))


def expect(what, got, want):
    if got != want:
        print(f"FAIL {what}: got {got!r}, want {want!r}")
        sys.exit(1)


def main():
    mib = 1024
    warm = [(0, 70 * mib, 20), (1, 120 * mib, 40)]  # start-up: before the 10% mark, not judged

    def run(end_rss, end_fds, after=()):
        """Warm-up, 5 samples at 10% (120 MiB, 40 fds), 5 at the end, then those after the last frame."""
        return warm + [(100 + i, 120 * mib, 40) for i in range(5)] + \
            [(990 + i, rss, fds) for i, (rss, fds) in enumerate(zip(end_rss, end_fds))] + list(after)

    bound = 120 * mib + int(soak.FLAT_RSS_MIB * mib)
    samples = {
        "flat": run([121 * mib] * 5, [40] * 5),
        "at the bound": run([bound] * 5, [40] * 5),
        "rss grows": run([bound + 1] * 5, [40] * 5),
        "fds grow": run([120 * mib] * 5, [41] * 5),
        # A PNG being written at one sample, a buffer held for one frame: no leak.
        "transient": run([120 * mib] * 4 + [200 * mib], [40, 41, 40, 40, 40]),
        # After the last frame the processes close their links and exit: not judged.
        "closing": run([120 * mib] * 5, [40] * 5, after=[(1000, 200 * mib, 4)]),
    }
    expect("not flat", soak.report(samples, 1000), ["fds grow", "rss grows"])

    good = {f"frame_{i:04d}.png": png(7) for i in range(3)}
    expect("whole frames", soak.check_frames(Frames(good), 3), [])
    missing = dict(good)
    del missing["frame_0001.png"]
    expect("a missing frame", soak.check_frames(Frames(missing), 3), ["2 frame files for 3 frames; missing [1]"])
    cut = dict(good, **{"frame_0002.png": png(7)[:-5]})
    expect("a cut frame", soak.check_frames(Frames(cut), 3), ["1 frames not whole or not frame 0's image: frame_0002.png"])
    other = dict(good, **{"frame_0001.png": png(8)})
    expect("another image", soak.check_frames(Frames(other), 3),
           ["1 frames not whole or not frame 0's image: frame_0001.png"])
    print("soak verdicts: flat, growth, fds, missing, cut and different frames judged as expected")


if __name__ == "__main__":
    main()
