"""Running tidalfrag scenes and stages from Python, through the command line.

The executable is called with an argument vector (never through a shell), so scene
paths and ``--set`` values with spaces or quotes pass through unchanged. Its output is
streamed line by line as it comes (the flyby's progress line included), and what ran
is taken from the machine-readable record that ``tidalfrag run --json FILE`` writes,
never from the printed text: a folder name holding a newline and a forged
"flyby: ran -> /etc/passwd" line cannot change ``RunResult.artifacts``. Errors raise
``TidalfragError`` carrying the exit code (2: bad input, 1: failure) and the message.
"""
from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import tempfile
from dataclasses import dataclass, field
from typing import Callable, Dict, List, Mapping, Optional, Sequence, Tuple, Union

PathLike = Union[str, "os.PathLike[str]"]
Sets = Union[Mapping[str, object], Sequence[str], None]
# stream: True prints each line of output to sys.stdout as it comes, False prints
# nothing, a callable is given each line (without its newline).
Stream = Union[bool, Callable[[str], None]]


class TidalfragError(RuntimeError):
    def __init__(self, command: List[str], returncode: int, output: str):
        self.command, self.returncode, self.output = command, returncode, output
        kind = {2: "bad input", 1: "failure"}.get(returncode, "exit code %d" % returncode)
        super().__init__(f"tidalfrag {kind} (exit {returncode}): {output.strip()[-2000:]}")


@dataclass
class RunResult:
    command: List[str]
    output: str
    output_dir: str = ""
    statuses: Dict[str, str] = field(default_factory=dict)   # stage -> 'ran', 'reused', 'would run', 'skipped'
    artifacts: Dict[str, str] = field(default_factory=dict)  # artifact name ('dem', 'thermal', ...) -> path
    report: Optional[str] = None                              # report.md, when the run wrote one
    record: dict = field(default_factory=dict)                # the `run --json` record itself


def find_binary() -> str:
    """$TIDALFRAG_BIN, then the build tree of the checkout this package sits in
    (../../build/tidalfrag), then an installed ../../bin/tidalfrag (share/tidalfrag/python
    or lib/python3.X/dist-packages), then PATH."""
    candidates = [os.environ.get("TIDALFRAG_BIN")]
    here = os.path.dirname(os.path.abspath(__file__))
    for up in (os.path.join(here, "..", ".."), os.path.join(here, "..", "..", "..", "..")):
        candidates += [os.path.join(up, "build", "tidalfrag"), os.path.join(up, "bin", "tidalfrag")]
    candidates.append(shutil.which("tidalfrag"))
    for c in candidates:
        if c and os.path.isfile(c) and os.access(c, os.X_OK):
            return os.path.abspath(c)
    raise FileNotFoundError("no tidalfrag executable: build it (bash scripts/setup.sh) or set TIDALFRAG_BIN")


def _echo(line: str) -> None:
    sys.stdout.write(line + "\n")
    sys.stdout.flush()


def _call(args: Sequence[PathLike], binary: Optional[str] = None, check: bool = True,
          stream: Stream = False) -> Tuple[List[str], str]:
    """Runs the executable; each line of its output (stdout and stderr together) goes to
    ``stream`` as it arrives. Returns the command and the whole output."""
    command = [binary or find_binary()] + [os.fspath(a) for a in args]
    sink = _echo if stream is True else (stream or None)
    lines = []
    with subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                          text=True, errors="replace", bufsize=1) as p:
        assert p.stdout is not None
        for line in p.stdout:
            lines.append(line)
            if sink:
                sink(line.rstrip("\n"))
        returncode = p.wait()
    output = "".join(lines)
    if check and returncode != 0:
        raise TidalfragError(command, returncode, output)
    return command, output


def _set_args(sets: Sets) -> List[str]:
    if isinstance(sets, Mapping):
        items = list(sets.items())
    else:
        items = [tuple(s.split("=", 1)) for s in (sets or [])]
    args = []
    for k, v in items:
        args += ["--set", f"{k}={v}"]
    return args


def _read_record(path: str) -> dict:
    # surrogateescape: a path that is not UTF-8 comes back as the same bytes (os.fsencode).
    with open(path, "rb") as f:
        return json.loads(f.read().decode("utf-8", "surrogateescape"))


def run(scene: PathLike, only: Optional[str] = None, from_stage: Optional[str] = None,
        out: Optional[PathLike] = None, sets: Sets = None, force: bool = False, dry_run: bool = False,
        report: bool = False, quiet: bool = False, binary: Optional[str] = None,
        stream: Stream = True) -> RunResult:
    """``tidalfrag run SCENE`` with the same options; returns a RunResult whose
    ``artifacts`` maps each stage's artifact name to its path. ``sets``: a dict or a list
    of 'key=value' overrides (``--set``). The output, progress line included, is
    streamed as it comes (``stream``: True to sys.stdout, False silent, or a callable
    given each line); ``RunResult.output`` holds all of it."""
    args: List[PathLike] = ["run", scene]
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
    args += _set_args(sets)
    if quiet:
        args = ["-q"] + args
    scratch = tempfile.mkdtemp(prefix="tidalfrag_run.")
    try:
        record_path = os.path.join(scratch, "run.json")
        command, output = _call(args + ["--json", record_path], binary, stream=stream)
        record = _read_record(record_path)
    finally:
        shutil.rmtree(scratch, ignore_errors=True)
    result = RunResult(command=command, output=output, output_dir=record.get("output_dir", ""),
                       report=record.get("report"), record=record)
    for entry in record.get("stages", []):
        result.statuses[entry["stage"]] = entry["status"]
        result.artifacts[entry["artifact"]] = entry["path"]
    return result


def validate(scene: PathLike, sets: Sets = None, binary: Optional[str] = None) -> str:
    """``tidalfrag validate SCENE``: returns the resolved scene text; raises on bad input."""
    return _call(["validate", scene, "--resolved"] + _set_args(sets), binary)[1]
