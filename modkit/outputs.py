"""Output folders that modkit owns: nothing written outside them, nothing of the user's deleted.

A folder is modkit's when it holds a manifest, ``modkit-manifest.json``, listing every file
modkit wrote into it with its size and SHA-256. modkit

* writes only into a folder that is new, empty, or its own (:meth:`OutputFolder.claim`);
* before reusing its own folder, removes the files the manifest lists, and only those, and
  only while they are as modkit wrote them, so no earlier run's file stays beside the new ones;
* refuses a folder that holds files it did not write, unless ``force`` is given (they are
  then kept), and never writes over such a file;
* builds every path from the folder and a relative name of plain pieces
  (:data:`PIECE`), checked to stay inside the folder;
* lists a file in the manifest before writing it, and writes it through a temporary file in
  the same folder (``.modkit-tmp-*``) renamed into place, so that a run stopped at any point
  leaves a manifest that names everything it wrote and a status that says how it ended:
  ``running`` while writing, then ``complete``, ``interrupted`` or ``failed``.

A transactional folder (a compile) is removed again, with what it wrote, when its writing
fails or is interrupted: it is complete or absent.
"""

from __future__ import annotations

import hashlib
import json
import os
import re
import shutil
import tempfile
from contextlib import contextmanager
from dataclasses import dataclass
from enum import Enum
from pathlib import Path
from typing import Iterator

from . import __version__
from .errors import ModkitError

MANIFEST = "modkit-manifest.json"
MANIFEST_FORMAT = "modkit-manifest/1"
TMP_PREFIX = ".modkit-tmp-"
PIECE = re.compile(r"[A-Za-z0-9_][A-Za-z0-9_.-]{0,127}")  # one piece of a relative output name
MAX_LISTED = 5  # foreign files named in a refusal


class Status(str, Enum):
    RUNNING = "running"
    COMPLETE = "complete"
    INTERRUPTED = "interrupted"
    FAILED = "failed"


class OutputRefused(ModkitError):
    """modkit will not write here; ``reason`` says why and ``foreign`` lists what is in the way."""

    def __init__(self, path: Path, reason: str, foreign: tuple[str, ...] = ()):
        self.path, self.reason, self.foreign = path, reason, foreign
        super().__init__(f"{path}: {reason}")


def _listing(names) -> str:
    names = sorted(names)
    shown = ", ".join(names[:MAX_LISTED])
    return shown + (f" and {len(names) - MAX_LISTED} more" if len(names) > MAX_LISTED else "")


def check_relative(rel: str) -> str:
    """``rel`` as a relative output name of plain pieces (``figures/fig3.png``), or ValueError."""
    pieces = rel.split("/")
    for piece in pieces:
        if not PIECE.fullmatch(piece) or piece.startswith(TMP_PREFIX) or set(piece) == {"."}:
            shown = rel if len(rel) <= 60 else rel[:57] + "..."
            raise ValueError(f"output name {shown!r} is not a relative path of plain names "
                             "(letters, digits, '_', '-', '.'; at most 128 characters each)")
    return "/".join(pieces)


def _sha256(path: Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


@dataclass(frozen=True)
class Entry:
    """One file modkit wrote: where, and what it was when written (None until it is)."""

    path: str
    bytes: int | None = None
    sha256: str | None = None

    def to_dict(self) -> dict:
        return {"path": self.path, "bytes": self.bytes, "sha256": self.sha256}


def _read_manifest(folder: Path) -> tuple[str, tuple[Entry, ...]] | None:
    """(kind, entries) of ``folder``'s manifest; None when there is none or it is not modkit's."""
    path = folder / MANIFEST
    if path.is_symlink() or not path.is_file() or path.stat().st_size > 10_000_000:
        return None
    try:
        doc = json.loads(path.read_text(encoding="utf-8"))
        if not isinstance(doc, dict) or doc.get("format") != MANIFEST_FORMAT:
            return None
        entries = []
        for e in doc["files"]:
            size, digest = e.get("bytes"), e.get("sha256")
            if not (size is None or (isinstance(size, int) and size >= 0)) or not (
                    digest is None or isinstance(digest, str)):
                return None
            entries.append(Entry(check_relative(e["path"]), size, digest))
        return str(doc.get("kind", "")), tuple(entries)
    except (OSError, ValueError, KeyError, TypeError, AttributeError, RecursionError):
        return None


def _is_ours(folder: Path, entry: Entry) -> bool:
    """A listed file still as modkit wrote it (a regular file, not a link; same size and hash)."""
    path = folder / entry.path
    if path.is_symlink() or not path.is_file():
        return False
    if entry.sha256 is None:  # listed, renamed into place, stopped before its hash was noted
        return True
    return path.stat().st_size == entry.bytes and _sha256(path) == entry.sha256


def _scan(folder: Path, listed: set[str]) -> tuple[list[str], list[str]]:
    """Relative names in ``folder`` that are not listed (foreign) and modkit's leftover temps."""
    parents = {"/".join(p.split("/")[:i]) for p in listed for i in range(1, p.count("/") + 1)}
    foreign, temps = [], []
    stack = [""]
    while stack:
        base = stack.pop()
        for entry in os.scandir(folder / base if base else folder):
            rel = f"{base}/{entry.name}" if base else entry.name
            if entry.name.startswith(TMP_PREFIX):
                temps.append(rel)
            elif rel == MANIFEST or rel in listed:
                continue
            elif rel in parents and entry.is_dir(follow_symlinks=False):
                stack.append(rel)
            else:
                foreign.append(rel)
    return foreign, temps


@dataclass(frozen=True)
class _Inspection:
    """What is in a folder before modkit writes there: its earlier output (``entries``),
    leftover temporary files of a stopped modkit, and files modkit did not write."""

    created: bool
    entries: tuple[Entry, ...]
    temps: tuple[str, ...]
    foreign: tuple[str, ...]

    @classmethod
    def of(cls, folder: Path, force: bool) -> _Inspection:
        if folder.exists() and not folder.is_dir():
            raise OutputRefused(folder, "is a file, not a folder; choose a folder for the output")
        if not folder.exists():
            return cls(True, (), (), ())
        manifest = _read_manifest(folder)
        entries = manifest[1] if manifest else ()
        foreign, temps = _scan(folder, {e.path for e in entries})
        if not manifest:  # leftovers of a modkit that was stopped hard count only in its folders,
            # and a manifest modkit cannot read is not its own
            unreadable = [MANIFEST] if (folder / MANIFEST).exists() or (folder / MANIFEST).is_symlink() else []
            foreign, temps = foreign + temps + unreadable, []
        present = [e for e in entries if (folder / e.path).exists() or (folder / e.path).is_symlink()]
        changed = [e.path for e in present if not _is_ours(folder, e)]
        if changed:
            raise OutputRefused(folder, f"files modkit wrote here were changed since: "
                                f"{_listing(changed)}; move them elsewhere to keep them, or choose "
                                "another folder", tuple(sorted(changed)))
        if foreign and not force:
            whose = "a folder modkit made, holding" if manifest else "not a folder modkit made; it holds"
            raise OutputRefused(folder, f"{whose} files modkit did not write: {_listing(foreign)}; "
                                "choose another folder, or give --force to write beside them "
                                "(they are kept)", tuple(sorted(foreign)))
        return cls(False, entries, tuple(temps), tuple(foreign))


class OutputFolder:
    """A folder being written by modkit. Make one with :meth:`claim`; write through it; end with
    :meth:`finish` (or use it as a context manager, which finishes it as the block ends)."""

    def __init__(self, path: Path, kind: str, created: bool, transactional: bool,
                 foreign: frozenset[str]):
        self.path, self.kind = path, kind
        self._created, self._transactional, self._foreign = created, transactional, foreign
        self._entries: dict[str, Entry] = {}
        self._dirs: list[Path] = []  # folders this claim made inside, to remove on a rollback
        self.status = Status.RUNNING
        self._save()

    @classmethod
    def check(cls, path: str | Path, *, force: bool = False) -> None:
        """Raise :class:`OutputRefused` if :meth:`claim` would; change nothing."""
        _Inspection.of(Path(path).absolute(), force)

    @classmethod
    def claim(cls, path: str | Path, kind: str, *, force: bool = False,
              transactional: bool = False) -> OutputFolder:
        """Make ``path`` ready for a new output of ``kind``: new, empty, or modkit's own (its
        listed files are removed). Raise :class:`OutputRefused` before changing anything when
        it holds files modkit did not write (unless ``force``), files modkit wrote that were
        changed since, or is not a folder."""
        folder = Path(path).absolute()
        seen = _Inspection.of(folder, force)
        folder.mkdir(parents=True, exist_ok=True)
        for rel in seen.temps:
            target = folder / rel
            if target.is_dir() and not target.is_symlink():
                shutil.rmtree(target, ignore_errors=True)
            else:
                target.unlink(missing_ok=True)
        for e in seen.entries:
            (folder / e.path).unlink(missing_ok=True)
        _remove_empty_parents(folder, [folder / e.path for e in seen.entries])
        return cls(folder, kind, seen.created, transactional, frozenset(seen.foreign))

    # writing

    def path_for(self, rel: str) -> Path:
        """The checked path of output ``rel``, listed in the manifest before anything is
        written there; its folders are made. The caller writes it, preferably through
        :func:`atomic_path`, and the file's hash is noted when the folder is finished."""
        rel = check_relative(rel)
        target = self.path / rel
        if rel in self._foreign or (rel not in self._entries and (target.exists() or target.is_symlink())):
            raise OutputRefused(self.path, f"'{rel}' is there already and modkit did not write it; "
                                "move it elsewhere, or choose another folder", (rel,))
        parent = target.parent
        missing = []
        while not parent.exists():
            missing.append(parent)
            parent = parent.parent
        for d in reversed(missing):
            d.mkdir()
            self._dirs.append(d)
        if not target.parent.resolve().is_relative_to(self.path.resolve()):
            raise OutputRefused(self.path, f"'{rel}' would be written outside the folder (through "
                                "a link); remove the link or choose another folder", (rel,))
        if rel not in self._entries:
            self._entries[rel] = Entry(rel)
            self._save()
        return target

    def write_bytes(self, rel: str, data: bytes) -> Path:
        target = self.path_for(rel)
        with atomic_path(target) as tmp:
            tmp.write_bytes(data)
        self._noted(rel, target)
        return target

    def write_text(self, rel: str, text: str) -> Path:
        return self.write_bytes(rel, text.encode("utf-8"))

    def write_json(self, rel: str, doc) -> Path:
        return self.write_text(rel, json.dumps(doc, indent=1, allow_nan=False) + "\n")

    def _noted(self, rel: str, target: Path) -> None:
        self._entries[rel] = Entry(rel, target.stat().st_size, _sha256(target))
        self._save()

    # ending

    def finish(self, status: Status = Status.COMPLETE) -> None:
        """Note the hash of every file written by path, and the status, in the manifest."""
        for rel, e in list(self._entries.items()):
            target = self.path / rel
            if e.sha256 is None and target.is_file() and not target.is_symlink():
                self._entries[rel] = Entry(rel, target.stat().st_size, _sha256(target))
        self.status = Status(status)
        self._save()

    def rollback(self) -> None:
        """Remove everything this claim wrote (and the folder, if it made it)."""
        for rel in self._entries:
            (self.path / rel).unlink(missing_ok=True)
        (self.path / MANIFEST).unlink(missing_ok=True)
        for d in reversed(self._dirs):
            _rmdir_if_empty(d)
        if self._created:
            _rmdir_if_empty(self.path)

    def __enter__(self) -> OutputFolder:
        return self

    def __exit__(self, kind, exc, tb) -> None:
        if exc is None:
            if self.status is Status.RUNNING:
                self.finish(Status.COMPLETE)
        elif self._transactional:
            self.rollback()
        else:
            self.finish(Status.INTERRUPTED if isinstance(exc, KeyboardInterrupt) else Status.FAILED)

    def _save(self) -> None:
        doc = {"format": MANIFEST_FORMAT, "kind": self.kind, "status": self.status.value,
               "generator": {"modkit": __version__},
               "files": [e.to_dict() for e in self._entries.values()]}
        with atomic_path(self.path / MANIFEST) as tmp:
            tmp.write_text(json.dumps(doc, indent=1) + "\n", encoding="utf-8")


@contextmanager
def atomic_path(target: Path) -> Iterator[Path]:
    """A temporary path beside ``target`` (same suffix, for writers that go by it), renamed
    onto ``target`` when the block succeeds and removed when it does not."""
    fd, name = tempfile.mkstemp(prefix=TMP_PREFIX, suffix=target.suffix, dir=target.parent)
    os.close(fd)
    tmp = Path(name)
    try:
        yield tmp
        os.replace(tmp, target)
    finally:
        tmp.unlink(missing_ok=True)


def _rmdir_if_empty(d: Path) -> None:
    try:
        d.rmdir()
    except OSError:
        pass


def _remove_empty_parents(folder: Path, paths) -> None:
    """Remove the now-empty folders that held ``paths``, deepest first, never ``folder``."""
    dirs = {p.parent for p in paths}
    for d in sorted({a for d in dirs for a in [d, *d.parents] if a != folder and folder in a.parents},
                    key=lambda p: -len(p.parts)):
        _rmdir_if_empty(d)
