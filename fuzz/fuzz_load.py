#!/usr/bin/python3
"""Fuzz target for the Python reader, ``tidalfrag.load`` (docs/fuzzing.md, target ``load``).

    /usr/bin/python3 fuzz/fuzz_load.py [--seconds 60] [--seed N] [--findings DIR] [SEED_DIR ...]

Contract: a sealed artifact (one that starts with the tidalfrag checksum block),
damaged in any way, either loads with unchanged content or raises
``ArtifactFormatError`` (``ArtifactChecksumError`` among them); never another
exception, a crash (a signal), or a hang over 10 s. Plain HDF5 seeds without the block
are loaded unmutated only: their bytes reach h5py unverified, as in the C++ reader
(docs/artifacts.md "Faults").

A plain-Python mutation loop: each case is a sealed seed of the seed folders
(default fuzz/corpus/artifact and fuzz/regressions/load) with 1-4 mutations (bit
flips, random bytes, runs of 0x00/0xff, truncation, appended bytes, a copied block,
an edited checksum line). The cases run in a worker process, so that a crash or a hang
is seen by this driver, which then copies the input to the findings folder (default
fuzz/regressions/load/) and starts a new worker. Every file already in
fuzz/regressions/load/ is replayed first. Exit status: 0 when nothing was found, 1
otherwise.
"""
import argparse
import os
import random
import select
import shutil
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
MARKER = b"tidalfrag-checksum v1 "
# Thousands of small files are written and read: memory, where there is a tmpfs.
SCRATCH = "/dev/shm" if os.path.isdir("/dev/shm") and os.access("/dev/shm", os.W_OK) else None


def same_content(a, b) -> bool:
    import numpy as np
    if a.names() != b.names() or a.attrs.keys() != b.attrs.keys():
        return False
    for n in a.names():
        x, y = np.asarray(a[n]), np.asarray(b[n])
        if x.shape != y.shape or x.dtype != y.dtype:
            return False
        if x.dtype.kind == "O" and list(x.ravel()) != list(y.ravel()):
            return False
        if x.dtype.kind != "O" and x.tobytes() != y.tobytes():
            return False
    return True


def mutate(data: bytes, rng: random.Random) -> bytes:
    b = bytearray(data)
    for _ in range(rng.randint(1, 4)):
        kind = rng.randrange(8)
        n = len(b)
        if n == 0:
            b += bytes([rng.randrange(256)])
            continue
        if kind == 0:  # bit flip anywhere
            i = rng.randrange(n)
            b[i] ^= 1 << rng.randrange(8)
        elif kind == 1:  # bit flip in the HDF5 bytes (after the user block)
            i = rng.randrange(min(512, n - 1), n)
            b[i] ^= 1 << rng.randrange(8)
        elif kind == 2:  # random bytes
            i = rng.randrange(n)
            for j in range(i, min(n, i + rng.randint(1, 16))):
                b[j] = rng.randrange(256)
        elif kind == 3:  # a run of 0x00 or 0xff
            i = rng.randrange(n)
            v = rng.choice((0, 0xFF))
            for j in range(i, min(n, i + rng.randint(1, 64))):
                b[j] = v
        elif kind == 4:  # truncation
            del b[rng.randrange(n):]
        elif kind == 5:  # appended bytes
            b += bytes(rng.randrange(256) for _ in range(rng.randint(1, 64)))
        elif kind == 6:  # a block copied over another
            i, j, k = rng.randrange(n), rng.randrange(n), rng.randint(1, 256)
            chunk = b[i:i + k]
            b[j:j + len(chunk)] = chunk
            del b[n:]
        else:  # the checksum line edited: the count or a digit
            line = bytes(b[:64]).split(b"\n", 1)[0]
            fields = line[len(MARKER):].split(b" ")
            if len(fields) == 2 and fields[1].isdigit():
                count = int(fields[1]) + rng.choice((-1, 1, 8, -512, 1 << 20))
                digits = bytearray(fields[0])
                if digits and rng.random() < 0.5:
                    digits[rng.randrange(len(digits))] = rng.choice(b"0123456789abcdefABCDEF g")
                new = MARKER + bytes(digits) + b" " + str(max(count, 0)).encode() + b"\n"
                b[:len(line) + 1] = new
    return bytes(b)


def seeds(dirs):
    sealed, plain = [], []
    for d in dirs:
        if not os.path.isdir(d):
            continue
        for name in sorted(os.listdir(d)):
            path = os.path.join(d, name)
            if os.path.isfile(path):
                with open(path, "rb") as f:
                    data = f.read()
                (sealed if data.startswith(MARKER) else plain).append((path, data))
    return sealed, plain


def worker(args) -> int:
    """Runs cases, announcing each on stdout before it starts ("case K") and after it
    passed ("ok K"); the driver watches. TIDALFRAG_FUZZ_LOAD_SELF_TEST=crash|hang makes
    the fourth case crash or hang, to test the driver. An exception outside the contract is printed
    and ends the worker with exit status 3."""
    sys.path.insert(0, os.path.join(ROOT, "python"))
    import warnings
    import tidalfrag
    warnings.simplefilter("ignore")
    sealed, plain = seeds(args.seed_dirs)
    rng = random.Random(args.seed)
    current = os.path.join(args.scratch, "current.h5")
    deadline = time.monotonic() + args.seconds
    cases = [data for _, data in plain] + [data for _, data in sealed] + \
        [data for path, data in seeds([args.regressions])[0] + seeds([args.regressions])[1]]
    k = args.first
    reference = {}
    for path, data in sealed:
        reference[data] = tidalfrag.load(path)

    def case_inputs():
        for data in cases:
            yield data, None
        while time.monotonic() < deadline and sealed:
            path, data = rng.choice(sealed)
            yield mutate(data, rng), data

    self_test = os.environ.get("TIDALFRAG_FUZZ_LOAD_SELF_TEST", "")
    for data, parent in case_inputs():
        with open(current, "wb") as f:
            f.write(data)
        print(f"case {k}", flush=True)
        if self_test and k == args.first + 3:  # the driver's own test: a crash or a hang
            if self_test == "crash":
                os.kill(os.getpid(), 11)
            time.sleep(60)
        try:
            art = tidalfrag.load(current)
            if parent is not None and data[512:] != parent[512:]:
                # loaded although the covered bytes changed: only the same content is fine
                if not same_content(art, reference[parent]):
                    print(f"changed content loaded silently (case {k})", flush=True)
                    return 3
        except tidalfrag.ArtifactFormatError:
            pass
        except Exception as e:  # noqa: BLE001 -- outside the contract: a finding
            print(f"unexpected {type(e).__name__}: {e}", flush=True)
            return 3
        print(f"ok {k}", flush=True)
        k += 1
        if time.monotonic() >= deadline and parent is not None:
            break
    print(f"done {k}", flush=True)
    return 0


def drive(args) -> int:
    scratch = tempfile.mkdtemp(prefix="tidalfrag_fuzz_load.", dir=SCRATCH)
    findings = 0
    executed = 0
    deadline = time.monotonic() + args.seconds
    seed = args.seed
    first = 0
    try:
        while True:
            left = deadline - time.monotonic()
            command = [sys.executable, os.path.abspath(__file__), "--worker", "--scratch", scratch,
                       "--seconds", str(max(left, 0.0)), "--seed", str(seed), "--first", str(first),
                       "--regressions", args.regressions] + args.seed_dirs
            p = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
            last_case, message, outcome = None, "", None
            started = False  # the worker's start-up (python, h5py: ~1 s on a loaded box) is no case's time
            while outcome is None:
                wait = args.hang_seconds if started else max(args.hang_seconds, 60.0)
                ready, _, _ = select.select([p.stdout], [], [], wait)
                if not ready:
                    p.kill()
                    p.wait()
                    outcome = f"hang: case {last_case} ran over {args.hang_seconds:g} s"
                    break
                line = p.stdout.readline()
                started = True
                if not line:
                    rc = p.wait()
                    if rc == 0:
                        outcome = "done"
                    elif rc < 0:
                        outcome = f"crash: signal {-rc} in case {last_case}"
                    else:
                        outcome = f"failure: exit {rc} in case {last_case}: {message.strip()}"
                    break
                if line.startswith("case "):
                    last_case = int(line.split()[1])
                elif line.startswith("ok "):
                    executed += 1
                elif not line.startswith("done "):
                    message += line
            if outcome == "done":
                break
            findings += 1
            os.makedirs(args.findings, exist_ok=True)
            saved = os.path.join(args.findings, f"finding-{seed}-{last_case}.h5")
            shutil.copyfile(os.path.join(scratch, "current.h5"), saved)
            print(f"fuzz_load: {outcome}; input saved as {saved}")
            if time.monotonic() >= deadline or os.environ.get("TIDALFRAG_FUZZ_LOAD_SELF_TEST"):
                break
            seed += 1
            first = (last_case or 0) + 1
    finally:
        shutil.rmtree(scratch, ignore_errors=True)
    print(f"fuzz_load: {executed} cases in {args.seconds:g} s, {findings} finding(s)")
    return 1 if findings else 0


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seconds", type=float, default=60.0, help="time budget (default 60)")
    ap.add_argument("--seed", type=int, default=1, help="random seed of the mutations (default 1)")
    ap.add_argument("--findings", default=os.path.join(HERE, "regressions", "load"),
                    help="where an input that breaks the contract is copied")
    ap.add_argument("--regressions", default=os.path.join(HERE, "regressions", "load"),
                    help="inputs replayed first (default fuzz/regressions/load)")
    ap.add_argument("seed_dirs", nargs="*", default=[os.path.join(HERE, "corpus", "artifact")])
    ap.add_argument("--hang-seconds", type=float, default=10.0, help="a case longer than this is a hang (10)")
    ap.add_argument("--worker", action="store_true", help=argparse.SUPPRESS)
    ap.add_argument("--scratch", help=argparse.SUPPRESS)
    ap.add_argument("--first", type=int, default=0, help=argparse.SUPPRESS)
    args = ap.parse_args()
    if not args.seed_dirs:
        args.seed_dirs = [os.path.join(HERE, "corpus", "artifact")]
    return worker(args) if args.worker else drive(args)


if __name__ == "__main__":
    sys.exit(main())
