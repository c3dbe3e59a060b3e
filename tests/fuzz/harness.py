"""Run mutants through ``modkit compile`` in sandboxed worker processes and classify each run.

The property: a design (or part catalogue) either compiles, or fails with located
messages; never a traceback, a hang, a file outside the output folder, or a partial output.

A mutant of a design family is compiled with its ``--set NAME=VALUE`` arguments; a message
about one of them is located at it, ``--set NAME=VALUE: ...`` (:data:`SETTING_LOCATED`).

Each case gets a fresh sandbox::

    SANDBOX/in/design.yaml       the mutant design
    SANDBOX/in/parts/            a copy of the catalogue, mutated
    SANDBOX/work/                the process's cwd during the run
    SANDBOX/work/a/b/out         the output folder (deep, so '../../x' escapes land in the sandbox)

Every path under SANDBOX is snapshotted (type, mode, size, mtime, content hash) before and
after; any difference outside ``work/a/b/out`` is a write outside (``in/`` included).

Cases run in-process in a pool of worker processes ('forkserver' context), each of which
imports modkit once, limits its address space (RLIMIT_AS), and runs many cases. A case that
takes longer than the timeout is a hang: its worker is sent SIGUSR1 (faulthandler dumps its
stack, which says where it hung), killed and replaced. A worker that dies is a crash.

Outcome classes (one per case, the first violation in :data:`PRIORITY` wins; all are kept):
``compiled``, ``rejected`` and ``usage`` are fine; the rest are violations.
"""

from __future__ import annotations

import faulthandler
import hashlib
import io
import json
import multiprocessing as mp
import multiprocessing.connection
import os
import re
import resource
import shlex
import shutil
import signal
import stat
import sys
import tempfile
import time
import traceback
from collections import Counter, defaultdict
from dataclasses import dataclass, field
from pathlib import Path

from . import mutate

REPO = Path(__file__).resolve().parents[2]
REQUIRE_MANIFEST = True  # a compiled folder holds modkit-manifest.json, status complete
MANIFEST = "modkit-manifest.json"
OUT_REL = ("work", "a", "b", "out")

OK_CLASSES = ("compiled", "rejected", "usage")
PRIORITY = ("traceback", "crash/memory", "hang", "write-outside", "deleted-user-file", "partial-output",
            "other-exit-code", "unlocated-message", "message-too-long")
VIOLATIONS = PRIORITY + ("harness-error",)
CLASSES = OK_CLASSES + VIOLATIONS

MAX_LINES = 20
MAX_LINE_CHARS = 500
LOCATED_TAIL = re.compile(r"(:\d+){0,2}: .+")
GENERIC_LOCATED = re.compile(r"^\S[^\n]*?(:\d+){0,2}: .+")
SETTING_LOCATED = re.compile(r"^--set .+?: .+")  # a --set NAME=VALUE of the command line, as typed


@dataclass
class Config:
    seed: int = 0
    timeout: float = 20.0
    mem_bytes: int = 3 << 30
    require_manifest: bool = REQUIRE_MANIFEST
    source: str = str(REPO)  # the tree whose modkit, designs/ and parts/ are fuzzed
    max_lines: int = MAX_LINES
    max_line_chars: int = MAX_LINE_CHARS
    keep_sandboxes: bool = False  # debugging: leave every sandbox in the run folder


# =========================================================================== sandbox


def materialize(m: mutate.Mutant, sandbox: Path, source: Path) -> dict:
    """Write the mutant into ``sandbox``; return the paths and the command line."""
    token = str(sandbox).encode()
    inp, work = sandbox / "in", sandbox.joinpath(*OUT_REL).parent
    parts = inp / "parts"
    parts.mkdir(parents=True)
    work.mkdir(parents=True)
    (inp / "design.yaml").write_bytes(m.design_bytes.replace(mutate.SANDBOX_TOKEN.encode(), token))
    for f in sorted((source / "parts").glob("*.yaml")):
        if f.name in m.parts:
            if m.parts[f.name] is not None:
                (parts / f.name).write_bytes(m.parts[f.name].replace(mutate.SANDBOX_TOKEN.encode(), token))
        else:
            shutil.copyfile(f, parts / f.name)
    for kind, name, arg in m.special:
        target = parts / name
        if target.exists() or target.is_symlink():
            continue
        if kind == "fifo":
            os.mkfifo(target)
        elif kind == "symlink":
            os.symlink(arg, target)
        elif kind == "dir":
            target.mkdir()
        elif kind == "file":
            target.write_bytes(arg)
    catalogue = parts
    if m.catalogue == "missing":
        catalogue = inp / "no-such-parts"
    elif m.catalogue == "file":
        catalogue = inp / "parts-file"
        catalogue.write_text("not a folder\n")
    design = inp / "design.yaml"
    out = sandbox.joinpath(*OUT_REL)
    cwd = sandbox / "work"
    if m.arg_style == "rel":
        args = [os.path.relpath(design, cwd), os.path.relpath(out, cwd), os.path.relpath(catalogue, cwd)]
    else:
        args = [str(design), str(out), str(catalogue)]
    argv = ["compile", args[0], "-o", args[1], "--catalogue", args[2]]
    for setting in m.settings:  # a family's member: --set NAME=VALUE
        argv += ["--set", setting.replace(mutate.SANDBOX_TOKEN, str(sandbox))]
    if m.force:
        argv.append("--force")
    users = _users_files(m, out)
    return {"design": design, "catalogue": catalogue, "out": out, "cwd": cwd, "argv": argv,
            "design_arg": args[0], "catalogue_arg": args[2], "settings": bool(m.settings),
            "out_arg": args[1], "users": users}


def _users_files(m: mutate.Mutant, out: Path) -> dict[str, bytes]:
    """Put the mutant's files of a user's into the output folder, and its forged manifest
    listing them; return them by name (each must be there, unchanged, after the run)."""
    if not m.output:
        return {}
    out.mkdir(parents=True)
    users = {}
    for name, data in m.output:
        if name == "meshes":  # a folder of the user's where modkit writes one
            (out / name).mkdir()
            (out / name / "mine.stl").write_bytes(data)
            users[f"{name}/mine.stl"] = data
        else:
            (out / name).write_bytes(data)
            users[name] = data
    if m.forge:
        entries = []
        for rel, data in users.items():
            entry = {"path": rel, "bytes": len(data), "sha256": hashlib.sha256(data).hexdigest()}
            if m.forge == "2":  # an inode and time made up: a stranger cannot know the true ones
                entry.update(inode=(out / rel).stat().st_ino + 1, mtime_ns=0)
            entries.append(entry)
        (out / MANIFEST).write_text(json.dumps({"format": f"modkit-manifest/{m.forge}", "kind": "compile",
                                                "status": "complete", "files": entries}))
        users[MANIFEST] = (out / MANIFEST).read_bytes()
    return users


def _hash(path: str) -> str | None:
    try:
        h = hashlib.sha1()
        with open(path, "rb") as f:
            for block in iter(lambda: f.read(1 << 20), b""):
                h.update(block)
        return h.hexdigest()
    except OSError as exc:
        return f"unreadable: {exc.strerror}"


def snapshot(root: Path, skip: Path) -> dict:
    """Every path under ``root`` except the subtree ``skip``: what it is, without following links."""
    out = {}
    skip_s = str(skip)
    stack = [str(root)]
    while stack:
        d = stack.pop()
        try:
            entries = list(os.scandir(d))
        except OSError:
            continue
        for e in entries:
            if e.path == skip_s:
                continue
            try:
                st = e.stat(follow_symlinks=False)
            except OSError:
                continue
            rel = os.path.relpath(e.path, root)
            kind = stat.S_IFMT(st.st_mode)
            mode = stat.S_IMODE(st.st_mode)
            if stat.S_ISDIR(st.st_mode):
                out[rel] = ("dir", mode)
                stack.append(e.path)
            elif stat.S_ISREG(st.st_mode):
                out[rel] = ("file", mode, st.st_size, st.st_mtime_ns,
                            _hash(e.path) if st.st_size < (64 << 20) else None)
            elif stat.S_ISLNK(st.st_mode):
                out[rel] = ("link", os.readlink(e.path))
            else:
                out[rel] = (f"special-{kind:o}", mode)
    return out


def diff_snapshots(before: dict, after: dict) -> list[str]:
    changes = []
    for rel in sorted(set(before) | set(after)):
        a, b = before.get(rel), after.get(rel)
        if a == b:
            continue
        if a is None:
            changes.append(f"new {b[0]}: {rel}")
        elif b is None:
            changes.append(f"removed {a[0]}: {rel}")
        else:
            changes.append(f"changed {a[0]}: {rel}")
    return changes


# =========================================================================== checks


def _inside(path: Path, folder: Path) -> bool:
    try:
        path.resolve().relative_to(folder.resolve())
        return True
    except (ValueError, OSError, RuntimeError):
        return False


def output_problems(out: Path, require_manifest: bool) -> list[str]:
    """Why ``out`` is not a complete compile output (empty list: it is complete)."""
    if not out.is_dir():
        return ["no output folder"]
    problems = []
    maps = out / "maps.json"
    doc = None
    if not maps.is_file() or maps.stat().st_size == 0:
        problems.append("maps.json missing or empty")
    else:
        try:
            doc = json.loads(maps.read_text(encoding="utf-8"))
        except (ValueError, UnicodeDecodeError) as exc:
            problems.append(f"maps.json is not JSON: {str(exc)[:80]}")
    for key, ext in (("urdf", ".urdf"), ("mjcf", ".xml")):
        named = doc.get(key) if isinstance(doc, dict) else None
        if isinstance(named, str):
            p = out / named
            if not _inside(p, out):
                problems.append(f"maps.json names {key} outside the folder: {named[:80]!r}")
            elif not p.is_file() or p.stat().st_size == 0:
                problems.append(f"{named[:80]} (the {key} maps.json names) missing or empty")
        elif not [p for p in out.glob("*" + ext) if p.is_file() and p.stat().st_size > 0]:
            problems.append(f"no non-empty *{ext}")
    meshes = out / "meshes"
    if not meshes.is_dir() or not any(p.suffix == ".stl" for p in meshes.iterdir()):
        problems.append("no meshes/*.stl")
    problems += mesh_reference_problems(out, doc)
    if require_manifest:
        problems += manifest_problems(out)
    return problems


_MESHDIR = re.compile(r'<compiler\b[^>]*\bmeshdir="([^"]*)"')
_MJCF_MESH = re.compile(r'<mesh\b[^>]*\bfile="([^"]*)"')
_URDF_MESH = re.compile(r'<mesh\b[^>]*\bfilename="([^"]*)"')


def mesh_reference_problems(out: Path, maps_doc) -> list[str]:
    """Every mesh file the MJCF and the URDF refer to is in the folder."""
    problems = []
    for key, ext in (("mjcf", ".xml"), ("urdf", ".urdf")):
        named = maps_doc.get(key) if isinstance(maps_doc, dict) else None
        files = [out / named] if isinstance(named, str) else list(out.glob("*" + ext))
        for f in files:
            if not _inside(f, out) or not f.is_file():
                continue
            text = f.read_text(encoding="utf-8", errors="replace")
            if key == "mjcf":
                m = _MESHDIR.search(text)
                base = out / (m.group(1) if m else "")
                refs = _MJCF_MESH.findall(text)
            else:
                base, refs = out, _URDF_MESH.findall(text)
            for ref in sorted(set(refs)):
                ref = ref.removeprefix("package://")
                p = base / ref
                if not _inside(p, out):
                    problems.append(f"{f.name} refers to a mesh outside the folder: {ref[:80]!r}")
                elif not p.is_file():
                    problems.append(f"{f.name} refers to {ref[:80]}, which is not in the folder")
    return problems[:5]


def manifest_problems(out: Path) -> list[str]:
    path = out / MANIFEST
    if not path.is_file():
        return [f"no {MANIFEST}"]
    try:
        doc = json.loads(path.read_text(encoding="utf-8"))
    except (ValueError, UnicodeDecodeError) as exc:
        return [f"{MANIFEST} is not JSON: {str(exc)[:80]}"]
    if not isinstance(doc, dict):
        return [f"{MANIFEST} is not a JSON object"]
    problems = []
    if doc.get("status") != "complete":
        problems.append(f"{MANIFEST} status is {doc.get('status')!r}, not 'complete'")
    files = doc.get("files")
    if not isinstance(files, list):
        return problems + [f"{MANIFEST} has no 'files' list"]
    for e in files:
        rel = e.get("path") if isinstance(e, dict) else None
        if not isinstance(rel, str):
            problems.append(f"{MANIFEST} entry without a path: {str(e)[:80]}")
            continue
        p = out / rel
        if not _inside(p, out):
            problems.append(f"{MANIFEST} lists a path outside the folder: {rel[:80]!r}")
        elif not p.is_file():
            problems.append(f"{MANIFEST} lists {rel[:80]}, which does not exist")
        elif isinstance(e.get("bytes"), int) and p.stat().st_size != e["bytes"]:
            problems.append(f"{MANIFEST} lists {rel[:80]} with {e['bytes']} bytes, it has "
                            f"{p.stat().st_size}")
    return problems


def message_prefixes(paths: dict) -> tuple[list[str], list[str]]:
    """(design forms, catalogue forms): the ways a located message may name the design, the
    catalogue folder or a part file in it (as given, absolute, resolved)."""
    def forms(arg: str, path: Path) -> list[str]:
        out = {arg, str(path), os.path.abspath(path)}
        try:
            out.add(str(path.resolve()))
        except (OSError, RuntimeError):
            pass
        return sorted(out, key=len, reverse=True)

    design = forms(paths["design_arg"], paths["design"])
    cat = forms(paths["catalogue_arg"], paths["catalogue"])
    return design, cat


def _escaped(name: str) -> str:
    return "".join(c if c.isprintable() else repr(c)[1:-1] for c in name)


def line_is_located(line: str, design_forms: list[str], cat_forms: list[str],
                    part_names: list[str]) -> bool:
    if not GENERIC_LOCATED.match(line):
        return False
    for p in design_forms:
        if line.startswith(p) and LOCATED_TAIL.fullmatch(line[len(p):]):
            return True
    for p in cat_forms:
        if not line.startswith(p):
            continue
        rest = line[len(p):]
        if LOCATED_TAIL.fullmatch(rest):
            return True
        # a part file: the folder, '/', one of its file names (unprintable characters escaped,
        # as modkit prints them, so that a message stays on one line)
        for name in part_names + [_escaped(n) for n in part_names if not n.isprintable()]:
            if rest.startswith("/" + name) and LOCATED_TAIL.fullmatch(rest[len(name) + 1:]):
                return True
    return False


def classify(rec: dict, paths: dict, stderr: str, out: Path, changes: list[str],
             cfg: Config) -> None:
    """Fill ``rec['violations']`` and ``rec['klass']``."""
    v = rec["violations"]
    exc = rec.get("exc")
    if exc:
        v.append(("crash/memory" if exc["type"] == "MemoryError" else "traceback",
                  f"{exc['type']}: {exc['message'][:200]}"))
    if "Traceback (most recent call last)" in stderr:
        v.append(("traceback", "a traceback was printed"))
    if changes:
        v.append(("write-outside", "; ".join(changes[:5])))
    code = rec["exit_code"]
    out_exists = out.exists() or out.is_symlink()
    rec["out_exists"] = out_exists
    users = paths.get("users") or {}
    gone = [rel for rel, data in users.items() if rel != MANIFEST
            and (not (out / rel).is_file() or (out / rel).read_bytes() != data)]
    if gone:
        v.append(("deleted-user-file", f"the user's {', '.join(gone[:4])} deleted or changed"))
    left = sorted(str(p.relative_to(out)) for p in out.rglob("*") if p.is_file()) if out.is_dir() else []
    if code == 0 and not exc:
        missing = output_problems(out, cfg.require_manifest)
        if missing:
            v.append(("partial-output", "success, but: " + "; ".join(missing[:4])))
    elif users and out.is_dir():  # a folder of the user's, refused: it must hold what it held
        extra = sorted(set(left) - set(users))
        if extra:
            v.append(("partial-output", f"failed (exit {code}) and left {', '.join(extra[:6])} "
                      "beside the user's files"))
    elif out_exists:
        what = sorted(str(p.relative_to(out)) for p in out.rglob("*"))[:6] if out.is_dir() else []
        v.append(("partial-output", f"failed (exit {code}) and left the output folder"
                  + (f" holding {', '.join(what)}" if what else " (empty)")))
    if code == 1 and not exc:
        lines = [l for l in stderr.splitlines() if l.strip()]
        if not lines:
            v.append(("unlocated-message", "exit 1 with nothing on stderr"))
        design_forms, cat_forms = message_prefixes(paths)
        if users:  # a refusal of the output folder is located at it
            design_forms = design_forms + [f for f in {paths["out_arg"], str(out), os.path.abspath(out)}]
        part_names = sorted(os.listdir(paths["catalogue"])) if paths["catalogue"].is_dir() else []
        bad = [l for l in lines if not line_is_located(l, design_forms, cat_forms, part_names)
               and not (paths.get("settings") and SETTING_LOCATED.match(l))]
        if bad:
            v.append(("unlocated-message", bad[0][:300]))
        longest = max((len(l) for l in lines), default=0)
        if len(lines) > cfg.max_lines or longest > cfg.max_line_chars:
            v.append(("message-too-long", f"{len(lines)} lines, the longest {longest} chars"))
    elif code not in (0, 1) and not exc and rec.get("usage") is None:
        v.append(("other-exit-code", f"exit code {code!r}"))
    rec["klass"] = _primary(v, "compiled" if code == 0 else "usage" if rec.get("usage") else "rejected")


def _primary(violations, ok: str) -> str:
    for cls in PRIORITY + ("harness-error",):
        if any(c == cls for c, _ in violations):
            return cls
    return ok


# =========================================================================== one case


def _frame(fs) -> str:
    return f"{_rel(fs.filename)}:{fs.lineno} {fs.name}"


def _rel(filename: str) -> str:
    for pkg in ("/modkit/", "/controller/"):
        if pkg in filename and "site-packages" not in filename:
            return pkg[1:] + filename.rsplit(pkg, 1)[1]
    for root in (REPO, Path(sys.prefix)):
        try:
            return str(Path(filename).resolve().relative_to(root.resolve()))
        except (ValueError, OSError):
            continue
    return filename


def _exception_info(exc: BaseException) -> dict:
    frames = traceback.extract_tb(exc.__traceback__)
    ours = [f for f in frames if "/modkit/" in f.filename or "/controller/" in f.filename]
    tb = traceback.format_exception(type(exc), exc, exc.__traceback__, limit=-12)
    text = "".join(tb)
    return {"type": type(exc).__name__,
            "message": _clip(_safe_str(exc), 400),
            "last_frame": _frame(frames[-1]) if frames else "?",
            "modkit_frame": _frame(ours[-1]) if ours else None,
            "traceback": _clip(text, 6000)}


def _safe_str(exc: BaseException) -> str:
    try:
        return str(exc)
    except Exception:
        return repr(exc)


def _clip(s: str, n: int) -> str:
    return s if len(s) <= n else s[:n] + f"... [{len(s) - n} more chars]"


class _Streams:
    """sys.stdout / sys.stderr as a terminal's would be (UTF-8; stdout strict, stderr
    backslashreplace), kept in memory."""

    def __init__(self):
        self.out_b, self.err_b = io.BytesIO(), io.BytesIO()
        self.out = io.TextIOWrapper(self.out_b, encoding="utf-8", errors="strict", write_through=True)
        self.err = io.TextIOWrapper(self.err_b, encoding="utf-8", errors="backslashreplace",
                                    write_through=True)

    def text(self, which: str) -> str:
        s = self.out if which == "out" else self.err
        try:
            s.flush()
        except Exception:
            pass
        b = (self.out_b if which == "out" else self.err_b).getvalue()
        return b.decode("utf-8", "replace")


def run_case(m: mutate.Mutant, cfg: Config, sandbox: Path, fd_files=None) -> dict:
    """Run one mutant in ``sandbox``; return its record (a plain dict)."""
    rec = {"case": m.case, "seed": m.seed, "ops": list(m.ops), "describe": m.describe(),
           "design": m.design, "focus": m.focus, "violations": [], "exit_code": None,
           "exc": None, "usage": None}
    try:
        paths = materialize(m, sandbox, Path(cfg.source))
    except Exception as exc:  # the harness's own trouble, never modkit's
        rec["violations"].append(("harness-error", f"materialize: {type(exc).__name__}: {exc}"))
        rec["klass"] = "harness-error"
        return rec
    rec["argv"] = [a.replace(str(sandbox), "<SANDBOX>") for a in paths["argv"]]
    out = paths["out"]
    before = snapshot(sandbox, out)
    from modkit.cli import main

    _reset_modkit_caches()
    for f in fd_files or ():
        os.ftruncate(f, 0)
        os.lseek(f, 0, os.SEEK_SET)
    streams = _Streams()
    old = sys.stdout, sys.stderr, os.getcwd()
    t0 = time.perf_counter()
    try:
        os.chdir(paths["cwd"])
        sys.stdout, sys.stderr = streams.out, streams.err
        code = main(list(paths["argv"]))
    except SystemExit as exc:
        code = exc.code if isinstance(exc.code, int) or exc.code is None else repr(exc.code)
        code = 0 if code is None else code
        if code == 2:
            rec["usage"] = "argparse usage error"
    except BaseException as exc:  # noqa: B902 - everything escaping main is the finding
        code = None
        rec["exc"] = _exception_info(exc)
        exc.__traceback__ = None
    finally:
        sys.stdout, sys.stderr = old[0], old[1]
        os.chdir(old[2])
    rec["wall"] = time.perf_counter() - t0
    rec["exit_code"] = code
    stdout, stderr = streams.text("out"), streams.text("err")
    c_out = _read_fd_file(fd_files[1]) if fd_files else ""
    stderr_all = stderr + c_out  # what a user would see on the terminal's stderr
    rec["stdout_head"] = _clip(stdout, 2000)
    rec["stderr_head"] = [_clip(l, 400) for l in stderr_all.splitlines()[:12]]
    lines = [l for l in stderr_all.splitlines() if l.strip()]
    rec["stderr_nlines"] = len(lines)
    rec["stderr_maxlen"] = max((len(l) for l in lines), default=0)
    after = snapshot(sandbox, out)
    changes = [c.replace(str(sandbox), "<SANDBOX>") for c in diff_snapshots(before, after)]
    rec["outside"] = changes[:20]
    classify(rec, paths, stderr_all, out, changes, cfg)
    rec["signature"] = signature(rec, str(sandbox))
    rec["stderr_head"] = [l.replace(str(sandbox), "<SANDBOX>") for l in rec["stderr_head"]]
    for i, (c, d) in enumerate(rec["violations"]):
        rec["violations"][i] = (c, d.replace(str(sandbox), "<SANDBOX>"))
    if not cfg.keep_sandboxes:
        shutil.rmtree(sandbox, ignore_errors=True)
    return rec


def _read_fd_file(fd: int) -> str:
    try:
        size = os.lseek(fd, 0, os.SEEK_END)
        os.lseek(fd, 0, os.SEEK_SET)
        return os.read(fd, min(size, 100_000)).decode("utf-8", "replace")
    except OSError:
        return ""


def _reset_modkit_caches() -> None:
    """modkit caches catalogues by folder; sandboxes are new folders, but keep memory flat."""
    try:
        from modkit.catalogue import parts as catalogue
    except Exception:
        return
    cache = getattr(catalogue, "_CATALOGUES", None)
    if isinstance(cache, dict):
        cache.clear()


# =========================================================================== signatures

_NORMALIZE = [
    (re.compile(r"<SANDBOX>[^\s:'\"]*"), "<PATH>"),
    (re.compile(r"'[^']{0,200}'"), "'…'"),
    (re.compile(r'"[^"]{0,200}"'), '"…"'),
    (re.compile(r"\d+(\.\d+)?(e[+-]?\d+)?"), "N"),
]


def normalize(line: str, sandbox: str = "") -> str:
    if sandbox:
        line = line.replace(sandbox, "<SANDBOX>")
    for rx, rep in _NORMALIZE:
        line = rx.sub(rep, line)
    return line[:120]


def signature(rec: dict, sandbox: str = "") -> str:
    """A short key that groups cases of the same probable root cause."""
    cls = rec.get("klass")
    detail = next((d for c, d in rec["violations"] if c == cls), "")
    exc = rec.get("exc")
    if cls in ("traceback", "crash/memory") and exc:
        return f"{exc['type']} at {exc['modkit_frame'] or exc['last_frame']}"
    if cls in ("hang", "crash/memory"):
        return rec.get("where") or detail[:120]
    if cls == "write-outside":
        first = (rec.get("outside") or [detail])[0].replace(sandbox, "<SANDBOX>")
        return re.sub(r"\.modkit-tmp-[^/\s]+|\.out\.[^/\s]+", ".TMP", first)[:120]
    if cls in ("unlocated-message", "partial-output"):
        return normalize(detail, sandbox)
    if cls == "message-too-long":
        n, longest = rec.get("stderr_nlines", 0), rec.get("stderr_maxlen", 0)
        why = []
        if n > MAX_LINES:
            why.append(f">{MAX_LINES} lines")
        if longest > MAX_LINE_CHARS:
            why.append(f"a line >{MAX_LINE_CHARS} chars")
        return " and ".join(why) or detail
    return detail[:120]


# =========================================================================== workers


def _worker_main(conn, wid: int, cfg: Config, run_root: str) -> None:
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    os.environ.setdefault("MKL_NUM_THREADS", "1")
    root = Path(run_root)
    fault = open(root / f"worker-{wid}.fault", "w+")
    faulthandler.enable(file=fault, all_threads=True)
    faulthandler.register(signal.SIGUSR1, file=fault, all_threads=True)
    # C-level writes to fd 1 and 2 (MuJoCo, libyaml) go to files, read back per case
    fd_out = os.open(root / f"worker-{wid}.stdout", os.O_RDWR | os.O_CREAT | os.O_TRUNC)
    fd_err = os.open(root / f"worker-{wid}.stderr", os.O_RDWR | os.O_CREAT | os.O_TRUNC)
    os.dup2(fd_out, 1)
    os.dup2(fd_err, 2)
    try:
        resource.setrlimit(resource.RLIMIT_AS, (cfg.mem_bytes, cfg.mem_bytes))
    except (ValueError, OSError):
        pass
    # the source tree first: its modkit and controller, never tests/controller (a namespace
    # package that shadows the real one when tests/ is on the path, as it is for 'fuzz')
    sys.path.insert(0, cfg.source)
    try:
        import modkit.cli.commands  # noqa: F401  (imported once, reused by every case)
    except BaseException:
        conn.send(("import-error", traceback.format_exc()))
        return
    conn.send(("ready", os.getpid()))
    while True:
        msg = conn.recv()
        if msg is None:
            break
        seed, case = msg
        fault.seek(0)
        fault.truncate()
        try:
            m = mutate.make_mutant(seed, case, cfg.source)
        except Exception:
            conn.send(("result", {"case": case, "seed": seed, "ops": ["<generation failed>"],
                                  "describe": "", "design": "", "focus": "", "exit_code": None,
                                  "violations": [("harness-error", traceback.format_exc()[-800:])],
                                  "klass": "harness-error", "signature": "mutant generation",
                                  "wall": 0.0}))
            continue
        sandbox = root / f"c{case}"
        try:
            rec = run_case(m, cfg, sandbox, (fd_out, fd_err))
        except BaseException:
            rec = {"case": case, "seed": seed, "ops": m.ops, "describe": m.describe(),
                   "design": m.design, "focus": m.focus, "exit_code": None,
                   "violations": [("harness-error", traceback.format_exc()[-800:])],
                   "klass": "harness-error", "signature": "harness", "wall": 0.0}
            shutil.rmtree(sandbox, ignore_errors=True)
        conn.send(("result", rec))


class ModkitImportError(RuntimeError):
    pass


@dataclass
class _Worker:
    wid: int
    proc: mp.Process
    conn: object
    case: int | None = None
    started: float = 0.0
    done: int = 0


class Pool:
    """N worker processes, each running cases one at a time; hung workers are killed."""

    def __init__(self, n: int, cfg: Config, run_root: Path, max_cases_per_worker: int = 400):
        methods = mp.get_all_start_methods()
        self.ctx = mp.get_context("forkserver" if "forkserver" in methods else "spawn")
        self.cfg, self.run_root, self.n = cfg, run_root, n
        self.max_cases = max_cases_per_worker
        self._next_wid = 0
        self.workers: list[_Worker] = []

    def _start(self) -> _Worker:
        parent, child = self.ctx.Pipe()
        wid = self._next_wid
        self._next_wid += 1
        p = self.ctx.Process(target=_worker_main, args=(child, wid, self.cfg, str(self.run_root)),
                             daemon=True, name=f"fuzz-worker-{wid}")
        p.start()
        child.close()
        if not parent.poll(120):
            p.kill()
            raise ModkitImportError("a fuzz worker did not start within 120 s")
        try:
            kind, info = parent.recv()
        except EOFError:
            raise ModkitImportError(f"a fuzz worker died while starting (exit {p.exitcode})") from None
        if kind == "import-error":
            p.join(5)
            raise ModkitImportError("the workers cannot import modkit:\n" + info)
        return _Worker(wid, p, parent)

    def _stop(self, w: _Worker, kill: bool = False) -> None:
        if kill:
            w.proc.kill()
        else:
            try:
                w.conn.send(None)
            except (OSError, BrokenPipeError):
                w.proc.kill()
        w.proc.join(10)
        if w.proc.is_alive():
            w.proc.kill()
            w.proc.join(5)
        w.conn.close()
        for suffix in ("fault", "stdout", "stderr"):
            try:
                (self.run_root / f"worker-{w.wid}.{suffix}").unlink()
            except OSError:
                pass

    def _read(self, w: _Worker, suffix: str, n: int = 6000) -> str:
        try:
            return (self.run_root / f"worker-{w.wid}.{suffix}").read_text(errors="replace")[-n:]
        except OSError:
            return ""

    def run(self, cases: list[int], on_result) -> None:
        pending = list(reversed(cases))
        self.workers = [self._start() for _ in range(min(self.n, len(cases)))]
        try:
            while pending or any(w.case is not None for w in self.workers):
                for w in self.workers:
                    if w.case is None and pending:
                        w.case = pending.pop()
                        w.started = time.monotonic()
                        w.conn.send((self.cfg.seed, w.case))
                busy = [w for w in self.workers if w.case is not None]
                now = time.monotonic()
                wait = max(0.01, min(w.started + self.cfg.timeout - now for w in busy))
                ready = mp.connection.wait([w.conn for w in busy], timeout=wait)
                for w in busy:
                    if w.conn in ready:
                        try:
                            kind, rec = w.conn.recv()
                        except (EOFError, OSError):
                            self._crashed(w, on_result)
                            continue
                        w.case = None
                        w.done += 1
                        on_result(rec)
                        if rec.get("klass") == "crash/memory" or w.done >= self.max_cases:
                            self._replace(w)
                    elif time.monotonic() - w.started > self.cfg.timeout:
                        self._hung(w, on_result)
        finally:
            for w in self.workers:
                self._stop(w, kill=w.case is not None)

    def _replace(self, w: _Worker, kill: bool = False) -> None:
        i = self.workers.index(w)
        self._stop(w, kill=kill)
        self.workers[i] = self._start()

    def _lost(self, w: _Worker, cls: str, detail: str, where: str, on_result) -> None:
        case = w.case
        m = mutate.make_mutant(self.cfg.seed, case, self.cfg.source)
        rec = {"case": case, "seed": self.cfg.seed, "ops": m.ops, "describe": m.describe(),
               "design": m.design, "focus": m.focus, "exit_code": None, "exc": None,
               "violations": [(cls, detail)], "klass": cls, "where": where,
               "wall": time.monotonic() - w.started, "stderr_head": [],
               "stack": self._read(w, "fault"), "c_stderr": self._read(w, "stderr", 2000)}
        rec["signature"] = signature(rec)
        w.case = None
        self._replace(w, kill=True)
        shutil.rmtree(self.run_root / f"c{case}", ignore_errors=True)
        on_result(rec)

    def _hung(self, w: _Worker, on_result) -> None:
        try:
            os.kill(w.proc.pid, signal.SIGUSR1)  # faulthandler: dump the stack of the hang
            time.sleep(0.5)
        except OSError:
            pass
        stack = self._read(w, "fault")
        self._lost(w, "hang", f"no result within {self.cfg.timeout:g} s", _where(stack), on_result)

    def _crashed(self, w: _Worker, on_result) -> None:
        w.proc.join(2)
        code = w.proc.exitcode
        how = f"signal {-code}" if isinstance(code, int) and code < 0 else f"exit {code}"
        stack = self._read(w, "fault")
        self._lost(w, "crash/memory", f"worker died ({how})", f"{how} at {_where(stack)}", on_result)


_FAULT_FRAME = re.compile(r'File "([^"]+)", line (\d+) in (\S+)')


def _where(dump: str) -> str:
    """The innermost modkit frame (else the innermost frame) of a faulthandler dump."""
    frames = _FAULT_FRAME.findall(dump)  # most recent call first
    if not frames:
        return "(no stack)"
    own = [f for f in frames if "/fuzz/" not in f[0] and "multiprocessing" not in f[0]]
    ours = [f for f in own if "/modkit/" in f[0] or "/controller/" in f[0]]
    inner = (own or frames)[0]
    text = f"{_rel(inner[0])}:{inner[1]} {inner[2]}"
    if ours and ours[0] != inner:
        text += f" (from {_rel(ours[0][0])}:{ours[0][1]} {ours[0][2]})"
    return text


# =========================================================================== a run


@dataclass
class Result:
    records: list = field(default_factory=list)
    wall: float = 0.0
    cfg: Config | None = None

    @property
    def counts(self) -> Counter:
        return Counter(r["klass"] for r in self.records)

    @property
    def violations(self) -> list:
        return [r for r in self.records if r["klass"] in VIOLATIONS]


def run(cases, cfg: Config, workers: int = 2, progress=None, keep: Path | None = None) -> Result:
    cases = list(cases)
    run_root = Path(tempfile.mkdtemp(prefix="modkit-fuzz-"))
    result = Result(cfg=cfg)
    t0 = time.monotonic()

    def on_result(rec):
        result.records.append(rec)
        if keep is not None and rec["klass"] in VIOLATIONS:
            keep_mutant(mutate.make_mutant(cfg.seed, rec["case"], cfg.source), rec, keep, cfg)
        if progress:
            progress(rec, len(result.records), len(cases))

    try:
        Pool(workers, cfg, run_root).run(cases, on_result)
    finally:
        shutil.rmtree(run_root, ignore_errors=True)
    result.wall = time.monotonic() - t0
    result.records.sort(key=lambda r: r["case"])
    return result


def keep_mutant(m: mutate.Mutant, rec: dict, keep: Path, cfg: Config) -> Path:
    """The violating mutant's files, as a folder one can compile by hand."""
    folder = Path(keep) / f"seed{m.seed}-case{m.case}"
    shutil.rmtree(folder, ignore_errors=True)
    folder.mkdir(parents=True)
    m2 = mutate.Mutant(**{**m.__dict__, "arg_style": "abs"})
    paths = materialize(m2, folder / "sandbox", Path(cfg.source))
    info = {"case": m.case, "seed": m.seed, "class": rec["klass"], "signature": rec.get("signature"),
            "ops": m.ops, "violations": rec["violations"], "argv": rec.get("argv"),
            "stderr_head": rec.get("stderr_head"),
            "reproduce": repro_command(m.seed, m.case, cfg.source),
            "by_hand": f"modkit compile {paths['design']} -o {folder}/out --catalogue {paths['catalogue']}"
                       + "".join(f" --set {shlex.quote(a)}" for a in paths["argv"][7::2]),
            "note": "'@SANDBOX@' in the files was replaced by this case's sandbox folder"}
    if rec.get("exc"):
        info["traceback"] = rec["exc"]["traceback"]
    if rec.get("stack"):
        info["stack"] = rec["stack"]
    (folder / "case.json").write_text(json.dumps(info, indent=2, default=str) + "\n")
    return folder


# =========================================================================== reports


def repro_command(seed: int, case: int, source: str | None = None) -> str:
    extra = f" --source {source}" if source and Path(source).resolve() != REPO else ""
    return f"python tests/fuzz/run_fuzz.py --only {case} --seed {seed}{extra} -v"


def first_line(rec: dict) -> str:
    exc = rec.get("exc")
    if exc:
        return f"{exc['type']}: {exc['message'].splitlines()[0] if exc['message'] else ''}"[:240] + \
            f"  [{exc['modkit_frame'] or exc['last_frame']}]"
    if rec["klass"] in ("hang", "crash/memory"):
        return f"{rec['violations'][0][1]}; at {rec.get('where', '?')}"
    cls = rec["klass"]
    detail = next((d for c, d in rec["violations"] if c == cls), "")
    if cls in ("unlocated-message",):
        return detail[:240]
    head = rec.get("stderr_head") or []
    return (detail + (" | stderr: " + head[0][:200] if head else ""))[:300]


def format_counts(result: Result) -> str:
    counts = result.counts
    n = len(result.records)
    lines = [f"{n} cases in {result.wall:.1f} s (seed {result.cfg.seed}, timeout "
             f"{result.cfg.timeout:g} s, manifest "
             f"{'required' if result.cfg.require_manifest else 'optional'})"]
    for cls in CLASSES:
        if counts.get(cls) or cls in OK_CLASSES:
            mark = "  " if cls in OK_CLASSES else "!!"
            lines.append(f"  {mark} {cls:18} {counts.get(cls, 0):6}")
    also = Counter(c for r in result.records for c in {c for c, _ in r["violations"]} if c != r["klass"])
    if also:
        lines.append("  (also seen as a secondary violation: "
                     + ", ".join(f"{c} {k}" for c, k in also.most_common()) + ")")
    return "\n".join(lines)


def format_slowest(result: Result, k: int = 8) -> str:
    recs = sorted(result.records, key=lambda r: -(r.get("wall") or 0))[:k]
    lines = ["slowest cases:"]
    for r in recs:
        lines.append(f"  {r.get('wall', 0):7.2f} s  case {r['case']:5} {r['klass']:16} {r['describe'][:110]}")
    return "\n".join(lines)


def format_violations(result: Result, examples: int = 3, verbose: bool = False) -> str:
    by_class = defaultdict(lambda: defaultdict(list))
    for r in result.violations:
        by_class[r["klass"]][r.get("signature", "?")].append(r)
    out = []
    for cls in VIOLATIONS:
        if cls not in by_class:
            continue
        sigs = sorted(by_class[cls].items(), key=lambda kv: -len(kv[1]))
        total = sum(len(v) for _, v in sigs)
        out.append(f"=== {cls}: {total} case(s), {len(sigs)} signature(s)")
        for sig, recs in sigs:
            out.append(f"  --- [{len(recs)}] {sig}")
            for r in recs[:examples]:
                out.append(f"      case {r['case']} (seed {r['seed']}): {r['describe'][:260]}")
                out.append(f"        -> {first_line(r)}")
                out.append(f"        repro: {repro_command(r['seed'], r['case'], result.cfg.source)}")
                if verbose:
                    out.append(indent(format_record(r), 8))
    return "\n".join(out)


def indent(text: str, n: int) -> str:
    return "\n".join(" " * n + l for l in text.splitlines())


def format_record(r: dict) -> str:
    lines = [f"case {r['case']} seed {r['seed']}: {r['klass']}  ({r.get('wall', 0):.2f} s)",
             f"operators: {'; '.join(r['ops'])}",
             f"start: design {r.get('design')}, focus {r.get('focus')}"]
    if r.get("argv"):
        lines.append("argv: modkit " + " ".join(_short_arg(a) for a in r["argv"]))
    lines.append(f"exit code: {r.get('exit_code')!r}")
    for c, d in r["violations"]:
        lines.append(f"violation {c}: {d[:600]}")
    if r.get("stderr_head"):
        lines.append("stderr (first lines):")
        lines += ["  " + l[:300] for l in r["stderr_head"][:10]]
    if r.get("stdout_head"):
        lines.append("stdout: " + r["stdout_head"][:300].replace("\n", "\n        "))
    if r.get("outside"):
        lines.append("outside the output folder: " + "; ".join(r["outside"][:10]))
    if r.get("exc"):
        lines.append("traceback:\n" + indent(r["exc"]["traceback"], 2))
    if r.get("stack"):
        lines.append("stack (faulthandler):\n" + indent(r["stack"][-3000:], 2))
    if r.get("c_stderr"):
        lines.append("worker stderr:\n" + indent(r["c_stderr"][-1500:], 2))
    return "\n".join(lines)


def _short_arg(a: str) -> str:
    return a if len(a) < 120 else a[:117] + "..."


def failure_message(result: Result, limit: int = 40) -> str:
    """For the test suite: each violating case with what a developer needs to reproduce it."""
    bad = result.violations
    lines = [f"{len(bad)} of {len(result.records)} fuzz cases violate the property "
             f"(compile, or fail with located messages):"]
    for r in bad[:limit]:
        lines.append(f"- case {r['case']} [{r['klass']}] {r['describe'][:200]}")
        lines.append(f"    {first_line(r)}")
        lines.append(f"    reproduce: {repro_command(r['seed'], r['case'], result.cfg.source)}")
    if len(bad) > limit:
        lines.append(f"... and {len(bad) - limit} more")
    lines.append(format_counts(result))
    return "\n".join(lines)
