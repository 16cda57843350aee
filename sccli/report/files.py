"""Writing output files atomically: a failed run never leaves a truncated file behind."""

from __future__ import annotations

import glob
import json
import os
import re
import tempfile
from contextlib import ExitStack
from functools import cache
from pathlib import Path

import numpy as np


@cache
def machine() -> str:
    """This machine as it appears in the names of temporary files: its host name (readable,
    cut to 24 characters) and a hash of the full name and of the process-id namespace (two
    hosts, or two containers sharing a folder, never take each other's pids for their own).

    The host name is ``os.uname()``'s (what ``socket.gethostname`` returns on POSIX) and the
    hash a CRC-32: loading ``socket`` and ``hashlib`` (OpenSSL) took 5 ms of every command
    that writes a file."""
    import zlib

    if hasattr(os, "uname"):
        host = os.uname().nodename
    else:  # Windows
        import socket

        host = socket.gethostname()
    try:
        namespace = os.readlink("/proc/self/ns/pid")
    except OSError:
        namespace = ""
    digest = format(zlib.crc32(f"{host}\0{namespace}".encode()), "08x")
    readable = "".join(c if c.isalnum() else "-" for c in host)[:24] or "host"
    return f"{readable}-{digest}"


#: Suffixes of the temporary files this module makes.
SUFFIXES = (".tmp", ".gif")


def temporary_beside(path: Path, suffix: str = ".tmp") -> tuple[int, str]:
    """A new temporary file ``.{name}.{machine}.{pid}.XXXXXXXX{suffix}`` beside ``path``
    (``mkstemp``: ``(fd, name)``), after removing those that dead processes of this machine
    left for the same target (a run killed by SIGKILL cannot remove its own)."""
    path = Path(path)
    remove_stale(path)
    prefix = f".{path.name}.{machine()}.{os.getpid()}."
    return tempfile.mkstemp(dir=path.parent, prefix=prefix, suffix=suffix)


def remove_stale(path: Path) -> list[Path]:
    """Remove the temporary files beside ``path`` that a process of this machine, no longer
    running, left for it (killed before it could rename or remove them); returns them.

    Only names of exactly :func:`temporary_beside`'s form for this target are considered
    (``mkstemp``'s eight random characters, one of :data:`SUFFIXES`), so no other file, no
    other target's temporary file, no other machine's and no live process's is touched.
    Nothing is removed on Windows, where a process cannot be probed without harm."""
    if os.name == "nt":
        return []
    form = re.compile(
        rf"\.{re.escape(path.name)}\.{re.escape(machine())}\.(\d+)\.[a-z0-9_]{{8}}"
        rf"({'|'.join(map(re.escape, SUFFIXES))})"
    )
    gone = []
    for tmp in Path(path).parent.glob(f".{glob.escape(path.name)}.{machine()}.*"):
        match = form.fullmatch(tmp.name)
        if match and int(match[1]) != os.getpid() and not _alive(int(match[1])):
            tmp.unlink(missing_ok=True)
            gone.append(tmp)
    return gone


def _alive(pid: int) -> bool:
    """A process ``pid`` runs on this machine (signal 0 probes without sending anything)."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except OSError:  # PermissionError: another user's process
        return True
    return True


def write_atomic(path: Path, text: str) -> None:
    """Write ``text`` to ``path`` via a temporary file in the same folder and a rename."""
    write_set({Path(path): text})


class Staged:
    """A file written piece by piece (as a run goes): a temporary file beside ``path`` until
    :func:`write_set` renames it together with the other files of the set, or :meth:`discard`.

    Text (UTF-8, no newline translation) unless ``binary``.
    """

    def __init__(self, path, binary: bool = False):
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        fd, self.tmp = temporary_beside(self.path)
        self._stack = ExitStack()
        mode = {"mode": "wb"} if binary else {"mode": "w", "encoding": "utf-8", "newline": ""}
        try:
            self.handle = self._stack.enter_context(os.fdopen(fd, **mode))
        except BaseException:
            os.close(fd)
            self.discard()
            raise

    def write(self, data) -> None:
        self.handle.write(data)

    def close(self) -> None:
        """Close the temporary file, with the usual permissions (mkstemp makes 0600)."""
        self._stack.close()
        os.chmod(self.tmp, 0o666 & ~_umask())

    def discard(self) -> None:
        """Close and remove the temporary file; the target is not touched."""
        try:
            self._stack.close()
        finally:
            Path(self.tmp).unlink(missing_ok=True)


class Background:
    """Write a :class:`Staged` file from one worker thread, beside the caller's work.

    :meth:`submit` queues a job, a callable returning bytes-like pieces made in the worker
    (compiled code that releases the GIL runs in parallel with the caller); at most
    ``depth`` jobs wait, so memory stays bounded. An error of the worker is raised by the
    next :meth:`submit` or by :meth:`close`, which waits for every job; :meth:`cancel`
    drops the jobs left. The file itself stays the caller's to rename or discard.
    """

    def __init__(self, file: Staged, depth: int = 2):
        import queue
        import threading

        self.file, self.error, self.cancelled = file, None, False
        self.jobs = queue.Queue(maxsize=depth)
        self.thread = threading.Thread(target=self._run, daemon=True,
                                       name=f"writing {file.path.name}")  # fmt: skip
        self.thread.start()

    def _run(self) -> None:
        while (job := self.jobs.get()) is not None:
            if self.error is None and not self.cancelled:
                try:
                    for piece in job():
                        self.file.write(piece)
                except BaseException as e:  # raised in the caller's thread
                    self.error = e

    def submit(self, job) -> None:
        self._raise()
        self.jobs.put(job)

    def close(self) -> None:
        """Wait until every job is written; raise the worker's error if there was one."""
        self._stop()
        self._raise()

    def cancel(self) -> None:
        """Drop the jobs not started, wait for the one running; errors are ignored."""
        self.cancelled = True
        self._stop()

    def _stop(self) -> None:
        if self.thread.is_alive():
            self.jobs.put(None)
            self.thread.join()

    def _raise(self) -> None:
        if self.error is not None:
            raise self.error


def write_set(files: dict) -> None:
    """Write several files as one set: all are written to temporary files first, then
    renamed; if any write fails, none of the targets is touched.

    ``files`` maps paths to text, or to a :class:`Staged` file already written (renamed with
    the others, removed if the set fails). (The renames themselves are atomic one by one.)
    """
    temps = []
    try:
        for file in files.values():
            if isinstance(file, Staged):
                temps.append((file.tmp, file.path))
                file.close()
        for path, text in files.items():
            if isinstance(text, Staged):
                continue
            path = Path(path)
            path.parent.mkdir(parents=True, exist_ok=True)
            fd, tmp = temporary_beside(path)
            temps.append((tmp, path))
            with os.fdopen(fd, "w", encoding="utf-8", newline="") as handle:
                handle.write(text)
            os.chmod(tmp, 0o666 & ~_umask())  # mkstemp makes 0600; give the usual permissions
        for tmp, path in temps:
            os.replace(tmp, path)
    except BaseException:
        for tmp, _ in temps:
            Path(tmp).unlink(missing_ok=True)
        raise


def check_output_dir(path: Path, files: tuple[str, ...] = ()) -> Path:
    """Make sure ``path`` is, or can become, a writable folder in which ``files`` can be
    written (none of them is a folder); raises OSError otherwise, or ValueError for a name
    the file system cannot hold (a NUL byte, a lone surrogate)."""
    path = Path(path)
    os.fsencode(path)  # UnicodeEncodeError (a ValueError) before any file system call
    if "\0" in str(path):
        raise ValueError("the path holds a NUL byte")
    if path.exists() and not path.is_dir():
        raise FileExistsError(f"{path} exists and is not a folder")
    path.mkdir(parents=True, exist_ok=True)
    if not os.access(path, os.W_OK):
        raise PermissionError(f"{path} is not writable")
    for name in files:
        if (path / name).is_dir():
            raise IsADirectoryError(f"{path / name} is a folder, where the file {name} goes")
    return path


#: Longest folder name :func:`safe_name` returns.
MAX_NAME = 64


def safe_name(name: str, fallback: str = "scenario") -> str:
    """``name`` as one safe path component (the default output folder of a scenario).

    Letters, digits, ``.``, ``_`` and ``-`` (ASCII) are kept and every other character
    becomes ``_``; leading dots and dashes are dropped (so ``..`` or ``-x`` cannot mean a
    parent folder or an option), the result is cut to :data:`MAX_NAME` characters, and an
    empty result is ``fallback``. ``"../x"`` gives ``"_x"``, ``"/tmp/x"`` gives
    ``"_tmp_x"``: a scenario file never chooses where files go.
    """
    kept = "".join(c if c.isascii() and (c.isalnum() or c in "._-") else "_" for c in name)
    kept = kept.lstrip(".-")[:MAX_NAME]
    return kept if kept.strip("_") else fallback


def check_output_file(path: Path) -> Path:
    """Make sure ``path`` can be written as a file (its folder is created if needed)."""
    path = Path(path)
    os.fsencode(path)
    if "\0" in str(path):
        raise ValueError("the path holds a NUL byte")
    if path.is_dir():
        raise IsADirectoryError(f"{path} is a folder, not a file")
    check_output_dir(path.parent)
    return path


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def to_json(data) -> str:
    """JSON text with numpy values converted and non-finite numbers as null.

    Every null carries its reason in the same object: a ``KEY_reason`` (or ``reason``) beside
    it, set by whoever made the value None; a non-finite number nobody explained gets
    ``KEY_reason: "not a finite number (nan)"``.
    """
    return json.dumps(plain(data), indent=2) + "\n"


def plain(x):
    """``x`` as plain JSON values: numpy arrays and numbers converted, non-finite as None
    (with a ``KEY_reason`` beside it, see :func:`to_json`)."""
    if isinstance(x, dict):
        out = {str(k): plain(v) for k, v in x.items()}
        for k, v in x.items():
            unexplained = f"{k}_reason" not in out and "reason" not in out
            if unexplained and isinstance(v, (float, np.floating)) and not np.isfinite(v):
                out[f"{k}_reason"] = f"not a finite number ({float(v)})"
        return out
    if isinstance(x, (list, tuple)):
        return [plain(v) for v in x]
    if isinstance(x, np.ndarray):
        return plain(x.tolist())
    if isinstance(x, (np.integer,)):
        return int(x)
    if isinstance(x, (float, np.floating)):
        return float(x) if np.isfinite(x) else None
    return x
