#!/usr/bin/python3
"""Runs the commands the manual marks as cheap, so a documented command that breaks
fails the default test suite (ctest: docs.commands).

    /usr/bin/python3 tests/docs/run_doc_commands.py SOURCE_DIR TIDALFRAG [--list]

A block is tested when the line before it (blank lines aside) is the marker

    <!-- docs-test -->            or   <!-- docs-test: timeout=120 -->

and the block is a fenced code block or an indented (4-space) one. Each line of the
block is one shell command (a trailing backslash continues it; `#` comments are the
shell's). The commands run with bash, in order, in a scratch folder that holds links to
the checkout's configs/, scripts/, python/, examples/ and docs/ and a build/ whose
`tidalfrag` is the binary under test, so `build/tidalfrag run configs/x.yaml` works as
written; `/tmp/` in a command becomes the scratch folder's tmp/. A block fails on the
first command that exits non-zero or runs past its timeout (default 60 s), and the
report names the file and line."""
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

MARKER = re.compile(r"^\s*<!--\s*docs-test(?::\s*timeout=(\d+))?\s*-->\s*$")
LINKED = ["configs", "scripts", "python", "examples", "docs"]


def marked_blocks(path):
    """(first line number, timeout, [command lines]) for every marked block of a file."""
    lines = open(path, encoding="utf-8").read().split("\n")
    blocks, i = [], 0
    while i < len(lines):
        m = MARKER.match(lines[i])
        i += 1
        if not m:
            continue
        timeout = int(m.group(1) or 60)
        while i < len(lines) and not lines[i].strip():
            i += 1
        start, body = i + 1, []
        if i < len(lines) and lines[i].lstrip().startswith("```"):
            start, i = i + 2, i + 1  # the first command's line
            while i < len(lines) and not lines[i].lstrip().startswith("```"):
                body.append(lines[i])
                i += 1
        else:
            while i < len(lines):
                if lines[i].startswith("    "):
                    body.append(lines[i][4:])
                elif lines[i].strip() or i + 1 >= len(lines) or not lines[i + 1].startswith("    "):
                    break
                i += 1
        if not body:
            raise SystemExit("%s:%d: a docs-test marker with no code block after it" % (path, start - 1))
        blocks.append((start, timeout, join_continuations(body)))
    return blocks


def join_continuations(body):
    commands, current = [], ""
    for line in body:
        if line.rstrip().endswith("\\"):
            current += line.strip()[:-1].strip() + " "
            continue
        current += line.strip()
        if current.strip():
            commands.append(current.strip())
        current = ""
    if current.strip():
        commands.append(current.strip())
    return commands


def sandbox(source, binary):
    root = tempfile.mkdtemp(prefix="tidalfrag_docs_")
    for name in LINKED:
        os.symlink(os.path.join(source, name), os.path.join(root, name))
    os.makedirs(os.path.join(root, "build"))
    os.symlink(os.path.abspath(binary), os.path.join(root, "build", "tidalfrag"))
    os.makedirs(os.path.join(root, "tmp"))
    return root


def documents(source):
    found = [os.path.join(source, "README.md")]
    docs = os.path.join(source, "docs")
    found += sorted(os.path.join(docs, f) for f in os.listdir(docs) if f.endswith(".md"))
    return found


def main(argv):
    if len(argv) < 3:
        raise SystemExit(__doc__)
    source, binary = os.path.abspath(argv[1]), argv[2]
    blocks = [(path, *b) for path in documents(source) for b in marked_blocks(path)]
    if "--list" in argv:
        for path, line, timeout, commands in blocks:
            print("%s:%d (timeout %d s)" % (os.path.relpath(path, source), line, timeout))
            for c in commands:
                print("    " + c)
        return 0
    if not blocks:
        raise SystemExit("no docs-test blocks found under %s" % source)
    root = sandbox(source, binary)
    failures = 0
    try:
        env = dict(os.environ, TIDALFRAG_BIN=os.path.abspath(binary))
        for path, line, timeout, commands in blocks:
            where = "%s:%d" % (os.path.relpath(path, source), line)
            started = time.time()
            for command in commands:
                run = command.replace("/tmp/", root + "/tmp/")
                try:
                    p = subprocess.run(["bash", "-o", "pipefail", "-c", run], cwd=root, env=env, capture_output=True,
                                       text=True, timeout=max(1.0, timeout - (time.time() - started)))
                    ok, detail = p.returncode == 0, "exit %d" % p.returncode
                except subprocess.TimeoutExpired as e:
                    ok, detail, p = False, "past the block's %d s" % timeout, e
                if not ok:
                    failures += 1
                    out = ((p.stdout or "") + (p.stderr or "")) if not isinstance(p, subprocess.TimeoutExpired) else ""
                    print("FAIL %s: %s: %s\n%s" % (where, detail, command, out[-2000:]))
                    break
            else:
                print("ok   %s (%d commands, %.1f s)" % (where, len(commands), time.time() - started))
    finally:
        shutil.rmtree(root, ignore_errors=True)
    print("%d of %d documented blocks failed" % (failures, len(blocks)))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
