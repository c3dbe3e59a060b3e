"""Output folders that modkit owns: nothing written outside them, nothing of the user's deleted.

A folder is modkit's when it holds a manifest, ``modkit-manifest.json``, listing every file
modkit put there with its size, SHA-256, inode and modification time. The last two are what a
manifest from elsewhere cannot know of a file put here (a stranger's archive or repository,
copied files): a listed file counts as modkit's only while all four match. modkit

* writes only into a folder that is new, empty, or its own (:meth:`OutputFolder.claim`), and
  one at a time (a lock, ``.modkit-lock``, while it writes);
* refuses a folder that holds files it did not write, unless ``force`` is given (they are
  then kept), and never writes over such a file, nor over its own files once changed;
* deletes only files its manifest lists, reached without following a link, and only while
  they are as modkit wrote them (same size and hash);
* builds every path from the folder and a relative name of plain pieces (:data:`PIECE`),
  checked, folder by folder, to stay inside it;
* writes each file through a temporary file in the same folder (``.modkit-tmp-*``), notes its
  hash in the manifest and only then renames it into place, so the manifest always names every
  file modkit put there; its status says how the writing ended: ``running`` while writing,
  then ``complete``, ``interrupted`` or ``failed``.

A run (learn, walk, run, experiment, reproduce) removes the previous run's files when it
claims the folder, so no earlier file stays beside the new ones. A compile is a transaction:
its files are renamed into place together when it finishes and the previous compile's files
removed then; if it fails, the folder is as it was (or absent, if the compile made it).
"""

from __future__ import annotations

import fcntl
import hashlib
import json
import os
import re
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from enum import Enum
from pathlib import Path

from modkit._version import __version__
from modkit.errors import ModkitError, one_line
from modkit.io import documents
from modkit.signals import Interrupted, signals_held, stop_noted

MANIFEST = "modkit-manifest.json"
MANIFEST_FORMAT = documents.MANIFEST  # /1 listed no inode and time: its files are not provably ours
LOCK = ".modkit-lock"
TMP_PREFIX = ".modkit-tmp-"
# a temporary file's whole name, as tempfile.mkstemp makes it: the prefix, 8 of its characters and
# the output's suffix; a user's ".modkit-tmp-draft.md" is not one, and is never removed
TEMPORARY = re.compile(re.escape(TMP_PREFIX) + r"[a-z0-9_]{8}(\.[A-Za-z0-9]{1,16})?")
LOCK_TEXT = b"modkit lock: another modkit may be writing into this folder\n"  # what modkit's lock holds
PIECE = re.compile(r"[A-Za-z0-9_][A-Za-z0-9_.-]{0,254}")  # one piece of a relative output name
SHA256 = re.compile(r"[0-9a-f]{64}")
MAX_LISTED = 5  # foreign files named in a refusal
FAMILIES = {"learn": "run", "walk": "run"}  # kinds whose folders may replace each other


class Status(str, Enum):
    """How the writing of an output folder stands, as its manifest records it: ``running``, then
    ``complete``, ``interrupted`` or ``failed``."""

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


def _family(kind: str) -> str:
    first = kind.split(" ")[0]
    return FAMILIES.get(first, first)


def check_relative(rel: str) -> str:
    """``rel`` as a relative output name of plain pieces (``figures/fig3.png``), or ValueError."""
    for piece in rel.split("/"):
        if not PIECE.fullmatch(piece) or piece.startswith(TMP_PREFIX):
            shown = rel if len(rel) <= 60 else rel[:57] + "..."
            raise ValueError(f"output name {shown!r} is not a relative path of plain names "
                             "(letters, digits, '_', '-', '.'; at most 255 characters each)")
    return rel


def is_temporary(name: str) -> bool:
    """Whether a file's ``name`` is one modkit gives its temporary files (:data:`TEMPORARY`)."""
    return TEMPORARY.fullmatch(name) is not None


def _is_lock(path: Path) -> bool:
    """``path`` is modkit's lock file: a regular file holding :data:`LOCK_TEXT` (or nothing, a
    lock of an older modkit, or one a hard stop cut short), not somebody's ``.modkit-lock``."""
    try:
        if path.is_symlink() or not path.is_file() or path.stat().st_size > len(LOCK_TEXT):
            return False
        return LOCK_TEXT.startswith(path.read_bytes())
    except OSError:
        return False


def _sha256(path: Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


@dataclass(frozen=True)
class Entry:
    """One file modkit put in a folder, as it was when written: its content (size and hash) and
    the file itself (inode and modification time, which a copy or a forged manifest lacks)."""

    path: str
    bytes: int
    sha256: str
    inode: int
    mtime_ns: int

    @classmethod
    def of(cls, rel: str, path: Path) -> Entry:
        """The entry of the file at ``path``, to be output ``rel`` (a rename keeps all four)."""
        st = path.stat()
        return cls(rel, st.st_size, _sha256(path), st.st_ino, st.st_mtime_ns)

    def to_dict(self) -> dict:
        """The entry as its manifest lists it: ``path``, ``bytes``, ``sha256``, ``inode``, ``mtime_ns``."""
        return {"path": self.path, "bytes": self.bytes, "sha256": self.sha256, "inode": self.inode,
                "mtime_ns": self.mtime_ns}


def _count(value) -> bool:
    return isinstance(value, int) and not isinstance(value, bool) and value >= 0


OLD_FORMATS = ("modkit-manifest/1",)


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
            if not all(_count(e[k]) for k in ("bytes", "inode", "mtime_ns")) or \
                    not isinstance(e["sha256"], str) or not SHA256.fullmatch(e["sha256"]):
                return None
            entries.append(Entry(check_relative(e["path"]), e["bytes"], e["sha256"], e["inode"],
                                 e["mtime_ns"]))
        kind = doc["kind"]
        return (kind, tuple(entries)) if isinstance(kind, str) else None
    except (OSError, ValueError, KeyError, TypeError, AttributeError, RecursionError):
        return None


def _old_format(folder: Path) -> bool:
    """``folder``'s manifest is one an older modkit wrote (it cannot prove its files are ours)."""
    try:
        doc = json.loads((folder / MANIFEST).read_text(encoding="utf-8"))
        return isinstance(doc, dict) and doc.get("format") in OLD_FORMATS
    except (OSError, ValueError, RecursionError):
        return False


def _no_link_on_the_way(folder: Path, rel: str) -> bool:
    """Every folder from ``folder`` down to ``rel`` is a real folder, not a link."""
    at = folder
    for piece in rel.split("/")[:-1]:
        at = at / piece
        if at.is_symlink() or not at.is_dir():
            return False
    return True


def _same_content(folder: Path, entry: Entry) -> bool:
    """A listed file reached without a link, a regular file, of the listed size and hash."""
    path = folder / entry.path
    return (_no_link_on_the_way(folder, entry.path) and not path.is_symlink() and path.is_file()
            and path.stat().st_size == entry.bytes and _sha256(path) == entry.sha256)


def _same_file(folder: Path, entry: Entry) -> bool:
    """A listed file (of the listed content) is the one modkit wrote: the same inode and
    modification time, not a copy of it nor somebody's file a forged manifest names."""
    st = (folder / entry.path).stat()
    return st.st_ino == entry.inode and st.st_mtime_ns == entry.mtime_ns


def _present(folder: Path, rel: str) -> bool:
    path = folder / rel
    return path.exists() or path.is_symlink()


def _scan(folder: Path, listed: set[str]) -> tuple[list[str], list[str]]:
    """Relative names in ``folder`` that are not listed (foreign), and modkit's leftover
    temporary files (plain files named ``.modkit-tmp-*``)."""
    parents = {"/".join(p.split("/")[:i]) for p in listed for i in range(1, p.count("/") + 1)}
    foreign, temps = [], []
    stack = [""]
    while stack:
        base = stack.pop()
        for entry in os.scandir(folder / base if base else folder):
            rel = f"{base}/{entry.name}" if base else entry.name
            if is_temporary(entry.name) and entry.is_file(follow_symlinks=False):
                temps.append(rel)
            elif rel == MANIFEST or (rel == LOCK and _is_lock(folder / LOCK)) or rel in listed:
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

    entries: tuple[Entry, ...]
    temps: tuple[str, ...]
    foreign: tuple[str, ...]

    @classmethod
    def of(cls, folder: Path, kind: str, force: bool, writes: tuple[str, ...] = ()) -> _Inspection:
        if folder.exists() and not folder.is_dir():
            raise OutputRefused(folder, "is a file, not a folder; choose a folder for the output")
        if folder.is_symlink() and not folder.exists():
            raise OutputRefused(folder, f"is a link to {one_line(os.readlink(folder))[:80]!r}, which is "
                                "not there; make that folder, or choose another")
        if not folder.exists():
            return cls((), (), ())
        manifest = _read_manifest(folder)
        if manifest is None and _present(folder, MANIFEST):
            older = "an older modkit wrote, which cannot tell its files from copies" \
                if _old_format(folder) else "modkit did not write"
            raise OutputRefused(folder, f"holds a {MANIFEST} that {older}; move it and the files it "
                                "lists elsewhere (or delete the folder if it is modkit's output), or "
                                "choose another folder", (MANIFEST,))
        entries = manifest[1] if manifest else ()
        foreign, temps = _scan(folder, {e.path for e in entries})
        if not manifest:  # leftovers of a modkit stopped hard count as modkit's only in its folders
            foreign, temps = foreign + temps, []
        present = [e for e in entries if _present(folder, e.path)]
        changed = [e.path for e in present if not _same_content(folder, e)]
        if changed:
            raise OutputRefused(folder, f"files modkit wrote here were changed since: "
                                f"{_listing(changed)}; move them elsewhere to keep them, or choose "
                                "another folder", tuple(sorted(changed)))
        copies = [e.path for e in present if not _same_file(folder, e)]  # their content is as listed
        if copies:  # the content listed, but not the file modkit wrote: copied here, or forged
            raise OutputRefused(folder, f"its {MANIFEST} lists files that are not the ones modkit "
                                f"wrote here (copied from elsewhere, or the manifest is not "
                                f"modkit's): {_listing(copies)}; move them elsewhere to keep them, "
                                "or choose another folder", tuple(sorted(copies)))
        if manifest and _family(manifest[0]) != _family(kind) and not force:
            raise OutputRefused(folder, f"holds the output of `modkit {manifest[0]}`; choose another "
                                "folder, or give --force to replace it")
        if foreign and not force:
            whose = "a folder modkit made, holding" if manifest else "not a folder modkit made; it holds"
            raise OutputRefused(folder, f"{whose} files modkit did not write: {_listing(foreign)}; "
                                "choose another folder, or give --force to write beside them "
                                "(they are kept)", tuple(sorted(foreign)))
        clash = sorted(set(foreign) & set(writes))
        if clash:  # --force writes beside them, not over them: said now, not after the work
            raise OutputRefused(folder, f"{_listing(clash)}: modkit writes a file of this name here, "
                                "and the one there is not modkit's; move it elsewhere, or choose "
                                "another folder", tuple(clash))
        return cls(entries, tuple(temps), tuple(foreign))


_PENDING: dict[Path, tuple[OutputFolder, str]] = {}  # path_for targets not yet written


class OutputFolder:
    """A folder being written by modkit. Make one with :meth:`claim`; write through it; end with
    :meth:`finish` (or use it as a context manager, which finishes it as the block ends)."""

    def __init__(self, path: Path, kind: str, seen: _Inspection, created: tuple[Path, ...],
                 transactional: bool, lock):
        self.path, self.kind = path, kind
        self._created, self._foreign = created, frozenset(seen.foreign)  # the folders claim made
        self._transactional, self._lock = transactional, lock
        self._previous = {e.path: e for e in seen.entries} if transactional else {}
        self._entries: dict[str, Entry] = {}
        self._staged: list[tuple[Path, Path]] = []  # a transaction's (temporary, final) files
        self._dirs: list[Path] = []  # folders this claim made inside, to remove on a rollback
        self.status = Status.RUNNING
        if not transactional:
            self._save()

    @classmethod
    def check(cls, path: str | Path, kind: str, *, force: bool = False,
              writes: tuple[str, ...] = ()) -> None:
        """Raise :class:`OutputRefused` if :meth:`claim` would; change nothing."""
        _Inspection.of(Path(path).absolute(), kind, force, writes)

    @classmethod
    def claim(cls, path: str | Path, kind: str, *, force: bool = False,
              transactional: bool = False, writes: tuple[str, ...] = ()) -> OutputFolder:
        """Make ``path`` ready for a new output of ``kind``: new, empty, or modkit's own. Raise
        :class:`OutputRefused`, before changing anything, when it holds files modkit did not
        write (unless ``force``; even then one named as an output in ``writes``), the output of
        another kind of command (unless ``force``),
        files modkit wrote that were changed since, or is not a folder, or another modkit is
        writing there. A run's earlier files are removed now; a transaction's when it finishes."""
        folder = Path(path).absolute()
        _Inspection.of(folder, kind, force, writes)
        created = tuple(p for p in (folder, *folder.parents) if not (p.exists() or p.is_symlink()))
        folder.mkdir(parents=True, exist_ok=True)
        lock = _lock(folder)
        try:
            seen = _Inspection.of(folder, kind, force, writes)  # again, now that no other modkit can write
            for rel in seen.temps:
                (folder / rel).unlink(missing_ok=True)
            if not transactional:
                _remove(folder, seen.entries)
        except BaseException:
            _unlock(folder, lock)
            raise
        return cls(folder, kind, seen, created, transactional, lock)

    # writing

    def path_for(self, rel: str) -> Path:
        """The checked path of output ``rel``; its folders are made. Write it through
        :func:`atomic_path`, which notes it in the manifest before renaming it into place."""
        rel = check_relative(rel)
        target = self.path / rel
        ours = rel in self._entries or rel in self._previous
        if rel in self._foreign or (not ours and _present(self.path, rel)):
            raise OutputRefused(self.path, f"'{rel}' is there already and modkit did not write it; "
                                "move it elsewhere, or choose another folder", (rel,))
        at = self.path
        for piece in rel.split("/")[:-1]:
            at = at / piece
            if at.is_symlink() or (at.exists() and not at.is_dir()):
                raise OutputRefused(self.path, f"'{rel}' would be written through "
                                    f"'{at.relative_to(self.path)}', which is not a folder of "
                                    "modkit's (a link or a file); move it or choose another folder")
            if not at.exists():
                at.mkdir()
                self._dirs.append(at)
        _PENDING[target] = (self, rel)
        return target

    def write_bytes(self, rel: str, data: bytes) -> Path:
        """Write ``data`` to output ``rel`` (through :meth:`path_for` and :func:`atomic_path`);
        return its path. Raise ValueError for a name that is not plain pieces, OutputRefused when a
        file modkit did not write is in the way."""
        target = self.path_for(rel)
        with atomic_path(target) as tmp:
            tmp.write_bytes(data)
        return target

    def write_text(self, rel: str, text: str) -> Path:
        """Write ``text`` to output ``rel`` as UTF-8, as :meth:`write_bytes` does; return its path."""
        return self.write_bytes(rel, text.encode("utf-8"))

    def write_json(self, rel: str, doc, finite: bool = True) -> Path:
        """Write ``doc`` to output ``rel`` as modkit writes every JSON document
        (:func:`modkit.io.documents.dumps`); return its path. Raise ValueError for a NaN or
        infinite number when ``finite``."""
        return self.write_text(rel, documents.dumps(doc, finite))

    def place(self, rel: str, written: Path) -> Path:
        """Put ``written``, a file another process wrote for output ``rel`` under a temporary
        name in the same folder as ``rel``'s (:mod:`modkit.report.background`), in place: noted
        in the manifest, then renamed; return its path. Raise OutputRefused as
        :meth:`path_for` does, ValueError for a file that is not such a temporary one."""
        target = self.path_for(rel)
        _PENDING.pop(target, None)
        if (written.parent != target.parent or not written.name.startswith(TMP_PREFIX)
                or written.is_symlink() or not written.is_file()):
            raise ValueError(f"{written} is not a temporary file of modkit's beside {target}")
        self._place(rel, written, target)
        return target

    def _place(self, rel: str, tmp: Path, target: Path) -> None:
        """Note a written file, then put it in place (a transaction: when it finishes)."""
        self._entries[rel] = Entry.of(rel, tmp)
        if self._transactional:
            self._staged.append((tmp, target))
            return
        self._save()
        os.replace(tmp, target)

    def remove_temporaries(self) -> None:
        """Remove modkit's temporary files (:func:`is_temporary`) at the folder's top that were
        not there when it was claimed: what a drawing process left when it was stopped."""
        for entry in os.scandir(self.path):
            if is_temporary(entry.name) and entry.name not in self._foreign \
                    and entry.is_file(follow_symlinks=False):
                (self.path / entry.name).unlink(missing_ok=True)

    # ending

    def finish(self, status: Status = Status.COMPLETE) -> None:
        """Note the status in the manifest; a transaction puts its files in place now and removes
        the previous output's other files."""
        if self._transactional and status is Status.COMPLETE:
            _remove(self.path, [e for p, e in self._previous.items() if p not in self._entries])
            for tmp, target in self._staged:
                os.replace(tmp, target)
            self._staged.clear()
        self.status = Status(status)
        self._save()
        self._release()

    def rollback(self) -> None:
        """Leave the folder as it was: remove what this claim wrote but did not put in place yet,
        the folders it made, and the folder itself and its parents if it made them."""
        for tmp, _ in self._staged:
            tmp.unlink(missing_ok=True)
        self._staged.clear()
        for d in reversed(self._dirs):
            _rmdir_if_empty(d)
        self._release()
        for made in self._created:  # deepest first: the folder, then the parents it needed
            _rmdir_if_empty(made)

    def __enter__(self) -> OutputFolder:
        return self

    def __exit__(self, kind, exc, tb) -> None:
        if self.status is not Status.RUNNING:
            return
        lost = stop_noted() if exc is None else None
        if lost is not None:  # a stop that a library lost (modkit.signals.note_stop): not complete
            if self._transactional:
                self.rollback()
            else:
                self.finish(Status.INTERRUPTED)
            raise Interrupted(lost)
        if exc is None:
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
            tmp.write_text(documents.dumps(doc, finite=False), encoding="utf-8")

    def _release(self) -> None:
        for target in [t for t, (owner, _) in _PENDING.items() if owner is self]:
            del _PENDING[target]
        if self._lock is not None:
            _unlock(self.path, self._lock)
            self._lock = None


@contextmanager
def atomic_path(target: Path) -> Iterator[Path]:
    """A temporary path beside ``target`` (same suffix, for writers that go by it). When the
    block succeeds it is renamed onto ``target`` (if ``target`` came from
    :meth:`OutputFolder.path_for`, after its folder's manifest notes it); when it fails, removed."""
    tmp = None
    try:
        # Ctrl-C and SIGTERM held while the file is made and named here, and while it is put in
        # place: one raised between the two (a temporary file made, not yet named) left it behind
        with signals_held():
            fd, name = tempfile.mkstemp(prefix=TMP_PREFIX, suffix=target.suffix, dir=target.parent)
            tmp = Path(name)
            os.fchmod(fd, 0o666 & ~_umask())  # as an ordinary new file, not mkstemp's 0600
            os.close(fd)
        yield tmp
        with signals_held():
            owner = _PENDING.pop(target, None)
            if owner is None:
                os.replace(tmp, target)
            else:
                owner[0]._place(owner[1], tmp, target)
    except BaseException:
        if tmp is not None:
            with signals_held():
                tmp.unlink(missing_ok=True)
        raise


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def _lock(folder: Path):
    """Hold ``folder``'s lock, or refuse: another modkit is writing there, or a ``.modkit-lock``
    that is not modkit's is in the way (it is kept)."""
    path = folder / LOCK
    if (path.exists() or path.is_symlink()) and not _is_lock(path):
        raise OutputRefused(folder, f"holds a {LOCK} that modkit did not write; move it elsewhere, "
                            "or choose another folder", (LOCK,))
    fd = os.open(path, os.O_RDWR | os.O_CREAT | getattr(os, "O_NOFOLLOW", 0), 0o644)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        os.close(fd)
        raise OutputRefused(folder, "another modkit is writing into this folder now; wait for it, "
                            "or choose another folder") from None
    os.ftruncate(fd, 0)
    os.write(fd, LOCK_TEXT)
    return fd


def _unlock(folder: Path, fd) -> None:
    (folder / LOCK).unlink(missing_ok=True)
    os.close(fd)


def _remove(folder: Path, entries) -> None:
    """Delete listed files (checked as modkit's by the inspection) and the folders they leave
    empty, deepest first, never ``folder``."""
    for e in entries:
        if _no_link_on_the_way(folder, e.path):
            (folder / e.path).unlink(missing_ok=True)
    held = {(folder / e.path).parent for e in entries}
    inside = {a for d in held for a in [d, *d.parents] if a != folder and folder in a.parents}
    for d in sorted(inside, key=lambda p: -len(p.parts)):
        if not d.is_symlink():
            _rmdir_if_empty(d)


def _rmdir_if_empty(d: Path) -> None:
    try:
        d.rmdir()
    except OSError:
        pass
