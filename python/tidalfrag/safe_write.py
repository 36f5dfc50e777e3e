"""Writing files the way the C++ side does (core/safe_file.hpp): never through a link.

Every file a script writes (PNGs, CSV tables) goes to a fresh temporary beside the
target, created exclusively and without following links, and is renamed over the
target only when complete. A symbolic link planted at the target's name by another
user of a shared folder is replaced, never written through; an interrupted write
leaves the old file (and at most a temporary of the recognisable form below).

    with tidalfrag.replaced("table.csv") as f:   # text; mode="wb" for bytes
        f.write("a,b\\n")
    tidalfrag.savefig(fig, "plots/drift_speed.png", dpi=120)

The temporary's name is "<target>.tmp~tidalfrag-<pid>-<16 hex digits>", the form the
C++ cleanup recognises; when ``TIDALFRAG_TEMPORARY_RECORD`` names the run's record
(set by ``tidalfrag`` for the scripts it starts, under the output folder's lock), the
temporary is listed there before it is created, so a killed script's leftover can be
proven to be this program's and removed by the next run.
"""
from __future__ import annotations

import contextlib
import os
import secrets
from typing import IO, Any, Iterator, Tuple, Union

PathLike = Union[str, "os.PathLike[str]"]

TEMPORARY_MARK = ".tmp~tidalfrag-"
RECORD_ENV = "TIDALFRAG_TEMPORARY_RECORD"


def temporary_name(path: PathLike) -> str:
    """A fresh temporary's name beside ``path`` (same folder, so the rename is atomic)."""
    return f"{os.fspath(path)}{TEMPORARY_MARK}{os.getpid()}-{secrets.token_hex(8)}"


def _record(temporary: str) -> None:
    """Appends ``temporary`` (relative to the record's folder) to the run's record, when
    there is one and the temporary lies below its folder. The record is never followed
    through a link: a planted one makes the append fail, and the file is simply not
    listed (it is then never removed by the cleanup, which is the safe side)."""
    record = os.environ.get(RECORD_ENV)
    if not record:
        return
    relative = os.path.relpath(os.path.abspath(temporary), os.path.dirname(os.path.abspath(record)))
    if relative.startswith("..") or "\n" in relative:
        return
    try:
        fd = os.open(record, os.O_WRONLY | os.O_APPEND | os.O_NOFOLLOW | os.O_CLOEXEC)
    except OSError:
        return
    try:
        os.write(fd, (relative + "\n").encode("utf-8", "surrogateescape"))
    finally:
        os.close(fd)


def _create_temporary(path: PathLike) -> Tuple[str, int]:
    for _ in range(16):
        name = temporary_name(path)
        _record(name)
        try:
            fd = os.open(name, os.O_WRONLY | os.O_CREAT | os.O_EXCL | os.O_NOFOLLOW | os.O_CLOEXEC, 0o644)
        except FileExistsError:
            continue  # taken (or planted): draw another name
        return name, fd
    raise FileExistsError(f"cannot create a temporary file beside {path}")


@contextlib.contextmanager
def replaced(path: PathLike, mode: str = "w", encoding: str = "utf-8", **open_kwargs: Any) -> Iterator[IO[Any]]:
    """Opens a fresh temporary for writing; on a clean exit it is synced and renamed
    over ``path``; on an exception it is removed and ``path`` is left as it was."""
    if "w" not in mode or any(c in mode for c in "ax+r"):
        raise ValueError(f"replaced() writes a new file: mode 'w' or 'wb', not {mode!r}")
    name, fd = _create_temporary(path)
    try:
        kwargs = dict(open_kwargs) if "b" in mode else dict(open_kwargs, encoding=encoding)
        with os.fdopen(fd, mode, **kwargs) as f:
            yield f
            f.flush()
            os.fsync(f.fileno())
        os.replace(name, path)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(name)
        raise


def savefig(fig: Any, path: PathLike, **kwargs: Any) -> None:
    """``fig.savefig(path, **kwargs)`` through ``replaced``; the format is taken from
    the target's extension (the temporary's name has none)."""
    path = os.fspath(path)
    kwargs.setdefault("format", os.path.splitext(path)[1].lstrip(".") or None)
    with replaced(path, "wb") as f:
        fig.savefig(f, **kwargs)
