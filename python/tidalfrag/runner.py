"""Running tidalfrag scenes and stages from Python, through the command line.

The executable is called with an argument vector (never through a shell), so scene
paths and ``--set`` values with spaces or quotes pass through unchanged. Errors raise
``TidalfragError`` carrying the exit code (2: bad input, 1: failure) and the message.
"""
import os
import re
import shutil
import subprocess
from dataclasses import dataclass, field

class TidalfragError(RuntimeError):
    def __init__(self, command, returncode, output):
        self.command, self.returncode, self.output = command, returncode, output
        kind = {2: "bad input", 1: "failure"}.get(returncode, "exit code %d" % returncode)
        super().__init__(f"tidalfrag {kind} (exit {returncode}): {output.strip()[-2000:]}")


@dataclass
class RunResult:
    command: list
    output: str
    output_dir: str = ""
    statuses: dict = field(default_factory=dict)   # stage -> 'ran', 'reused', 'would run', 'skipped'
    artifacts: dict = field(default_factory=dict)  # artifact name ('dem', 'thermal', ...) -> path


def find_binary():
    """$TIDALFRAG_BIN, then the build tree of the checkout this package sits in
    (../../build/tidalfrag), then an installed ../../bin/tidalfrag, then PATH."""
    candidates = [os.environ.get("TIDALFRAG_BIN")]
    here = os.path.dirname(os.path.abspath(__file__))
    for up in (os.path.join(here, "..", ".."), os.path.join(here, "..", "..", "..", "..")):
        candidates += [os.path.join(up, "build", "tidalfrag"), os.path.join(up, "bin", "tidalfrag")]
    candidates.append(shutil.which("tidalfrag"))
    for c in candidates:
        if c and os.path.isfile(c) and os.access(c, os.X_OK):
            return os.path.abspath(c)
    raise FileNotFoundError("no tidalfrag executable: build it (bash scripts/setup.sh) or set TIDALFRAG_BIN")


def _call(args, binary=None, check=True):
    command = [binary or find_binary()] + [os.fspath(a) for a in args]
    p = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if check and p.returncode != 0:
        raise TidalfragError(command, p.returncode, p.stdout)
    return command, p.stdout


_OUTCOME = re.compile(r"^  (\w+): (ran|reused|would run|skipped)\b.*?->\s+(.+?)\s*$")


def run(scene, only=None, from_stage=None, out=None, sets=None, force=False, dry_run=False,
        report=False, quiet=False, binary=None):
    """``tidalfrag run SCENE`` with the same options; returns a RunResult whose
    ``artifacts`` maps each stage's artifact name to its path. ``sets``: a dict or a list
    of 'key=value' overrides (``--set``)."""
    args = ["run", scene]
    if out:
        args += ["--out", out]
    if only:
        args += ["--only", only]
    if from_stage:
        args += ["--from", from_stage]
    if force:
        args.append("--force")
    if dry_run:
        args.append("--dry-run")
    if not report:
        args.append("--no-report")
    items = sets.items() if isinstance(sets, dict) else [tuple(s.split("=", 1)) for s in (sets or [])]
    for k, v in items:
        args += ["--set", f"{k}={v}"]
    if quiet:
        args = ["-q"] + args
    command, output = _call(args, binary)
    result = RunResult(command=command, output=output)
    for line in output.splitlines():
        m = _OUTCOME.match(line)
        if m:
            stage, status, path = m.groups()
            result.statuses[stage] = status
            # the artifact's name is its file's: the program says which stage writes what
            result.artifacts[os.path.splitext(os.path.basename(path))[0]] = path
            result.output_dir = os.path.dirname(path)
    return result


def validate(scene, sets=None, binary=None):
    """``tidalfrag validate SCENE``: returns the resolved scene text; raises on bad input."""
    args = ["validate", scene, "--resolved"]
    items = sets.items() if isinstance(sets, dict) else [tuple(s.split("=", 1)) for s in (sets or [])]
    for k, v in items:
        args += ["--set", f"{k}={v}"]
    return _call(args, binary)[1]
