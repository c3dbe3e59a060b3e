"""Seeded mutants of the shipped designs and of the part catalogue.

``make_mutant(seed, case)`` is a pure function of its arguments (and of the shipped
``designs/`` and ``parts/``, and the design families of ``tests/data/``): case ``i`` of base
seed ``S`` draws everything from ``random.Random(S * 1_000_003 + i)``. A mutant is a design
file (bytes), the ``--set NAME=VALUE`` arguments it is compiled with, the part files it changes
(bytes, or None for a deleted file), hostile entries for the catalogue folder (a FIFO, a symlink
to /dev/zero, a directory named like a part file, ...) and the list of operators it applied,
each with what exactly it did.

A share of the design cases (:data:`FAMILY_SHARE`) start from a design family (a file with
``parameters:``, ``${...}`` and ``repeat:``) instead of a shipped design; the family operators
(``set_parameter``, ``template``, ``repeat_count``, ...) mutate its declarations, its ``${}``,
its repeats and the ``--set`` values, and try the same on the shipped designs.

Operators are small named functions in :data:`REGISTRY`, of three levels applied in this
order: structural ones on the parsed YAML (written back with ``yaml.safe_dump``), text ones
on the file's bytes, and folder ones on the catalogue folder.

Hostile absolute paths are written as ``@SANDBOX@/...``: the harness replaces the token by
the case's sandbox folder, so that a write to an absolute path is caught there and never
lands on the real file system.
"""

from __future__ import annotations

import copy
import random
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from functools import cache, lru_cache
from pathlib import Path
from typing import Any

import yaml

_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
_DUMPER = getattr(yaml, "CSafeDumper", yaml.SafeDumper)
REPO = Path(__file__).resolve().parents[2]
SANDBOX_TOKEN = "@SANDBOX@"
CASE_SEED_FACTOR = 1_000_003
DESIGN_SHARE = 0.7  # of the cases; the rest mutate the catalogue
FAMILY_SHARE = 0.25  # of the design cases: they start from a design family
FAMILIES = Path(__file__).resolve().parents[1] / "data"  # tests/data: the families' files
FAMILY_OPS = ("set_parameter", "set_form", "template", "repeat_count", "repeat_block", "parameter_decl")
FAMILY_BOOST = 6.0  # how much likelier the family operators are on a family than on a shipped design


def case_seed(seed: int, case: int) -> int:
    return seed * CASE_SEED_FACTOR + case


@dataclass
class Mutant:
    case: int
    seed: int  # the base seed
    design: str  # stem of the shipped design (or 'family:' and the family's) it starts from
    design_bytes: bytes
    settings: list = field(default_factory=list)  # the --set NAME=VALUE arguments, in order
    parts: dict = field(default_factory=dict)  # part file name -> bytes, or None: deleted
    special: list = field(default_factory=list)  # (kind, file name, argument) in the catalogue
    catalogue: str = "copy"  # "copy"; "missing": the folder does not exist; "file": it is a file
    arg_style: str = "abs"  # paths on the command line: absolute, or relative to the cwd
    focus: str = "design"  # "design" or "part:<file>"
    ops: list = field(default_factory=list)  # "operator(detail)", in the order applied
    output: list = field(default_factory=list)  # (name, bytes): a user's files in the output folder
    forge: str = ""  # "", or the format of a manifest forged to list them: "1" or "2"
    force: bool = False  # --force

    @property
    def op_names(self) -> list[str]:
        return [o.split("(", 1)[0] for o in self.ops]

    def describe(self, width: int = 300) -> str:
        sets = "".join(f" --set {_short(s, 40)}" for s in self.settings)
        force = ", --force" if self.force else ""
        text = "; ".join(self.ops) + (f" [{self.focus}, design {self.design}{sets}, {self.arg_style} "
                                      f"paths{force}]")
        return text if len(text) <= width else text[: width - 3] + "..."


class Skip(Exception):
    """The operator does not apply to this document; another one is drawn."""


# --------------------------------------------------------------------------- inputs


@dataclass(frozen=True)
class Inputs:
    designs: dict  # stem -> text
    parts: dict  # file name -> text
    part_info: dict  # part type name -> {"file", "kind", "ports", "bodies"}
    families: dict = field(default_factory=dict)  # 'family:' + stem -> text


def families() -> dict:
    """The design families of tests/data (files whose top level has ``parameters:``), by
    'family:' and their stems."""
    found = {}
    for p in sorted(FAMILIES.glob("*.yaml")):
        ok, data = _parsed_or_error(p.read_text())
        if ok and isinstance(data, dict) and "parameters" in data:
            found[f"family:{p.stem}"] = p.read_text()
    return found


@cache
def inputs(source: str = str(REPO)) -> Inputs:
    root = Path(source)
    designs = {p.stem: p.read_text() for p in sorted((root / "designs").glob("*.yaml"))}
    parts = {p.name: p.read_text() for p in sorted((root / "parts").glob("*.yaml"))}
    info = {}
    for fname, text in parts.items():
        try:
            d = yaml.safe_load(text)
            info[d["name"]] = {"file": fname, "kind": d.get("kind"),
                               "ports": list((d.get("ports") or {}).keys()),
                               "bodies": list((d.get("bodies") or {}).keys())}
        except Exception:  # a part file being edited right now: just not known
            continue
    return Inputs(designs, parts, info, families())


# --------------------------------------------------------------------------- documents


def unshare(x):
    """A copy with no object shared twice, so safe_dump writes no anchors of its own."""
    if isinstance(x, dict):
        return {k: unshare(v) for k, v in x.items()}
    if isinstance(x, list):
        return [unshare(v) for v in x]
    return x


@lru_cache(maxsize=64)
def _parsed_or_error(text: str):
    try:
        return True, yaml.load(text, Loader=_LOADER)
    except yaml.YAMLError:  # a shipped file being edited right now
        return False, None


def _parsed(text: str):
    ok, data = _parsed_or_error(text)
    if not ok:
        raise Skip("unparseable original")
    return data


class Doc:
    """One YAML file of the mutant: parsed on demand, written back when changed."""

    def __init__(self, name: str, text: str):
        self.name, self.text = name, text
        self._data = None
        self.dirty = False
        self.raw: bytes | None = None  # set once a text operator has run
        self.deleted = False

    def data(self):
        if self.raw is not None:
            raise Skip("already text-mutated")
        if self._data is None:
            self._data = unshare(_parsed(self.text))
        self.dirty = True
        return self._data

    def bytes_for_text(self, rng: random.Random) -> bytes:
        if self.raw is None:
            self.raw = self.render(rng)
        return self.raw

    def render(self, rng: random.Random) -> bytes:
        if self.raw is not None:
            return self.raw
        if not self.dirty:
            return self.text.encode()
        opts = dict(sort_keys=False, allow_unicode=rng.random() < 0.5,
                    default_flow_style=rng.choice([False, None]), width=rng.choice([80, 1_000_000]))
        try:
            text = yaml.dump(self._data, Dumper=_DUMPER, **opts)
        except Exception:  # libyaml refuses lone surrogates; the pure-Python dumper escapes them
            text = yaml.dump(self._data, Dumper=yaml.SafeDumper, **opts)
        return text.encode("utf-8", "surrogatepass")


class Ctx:
    def __init__(self, rng: random.Random, inp: Inputs, design: str, focus_part: str):
        self.rng, self.inp = rng, inp
        self.design = Doc(f"design {design}", inp.designs.get(design) or inp.families[design])
        self.focus_part = focus_part
        self.parts: dict[str, Doc] = {}
        self.special: list = []
        self.catalogue = "copy"
        self.settings: list[str] = []  # --set NAME=VALUE
        self.output: list[tuple[str, bytes]] = []  # a user's files in the output folder
        self.forge = ""
        self.force = False

    def part(self, fname: str) -> Doc:
        if fname not in self.parts:
            self.parts[fname] = Doc(fname, self.inp.parts[fname])
        return self.parts[fname]

    def part_file_of(self, type_name: str) -> str | None:
        info = self.inp.part_info.get(type_name)
        return info["file"] if info else None

    def placeable_types(self) -> list[str]:
        """The part type names a design can place (all but connectors), sorted."""
        return sorted(t for t, i in self.inp.part_info.items() if i["kind"] != "connector")

    def part_files(self, kind: str | None = None) -> list[str]:
        return sorted(i["file"] for i in self.inp.part_info.values()
                      if kind is None or i["kind"] == kind)


# --------------------------------------------------------------------------- hostile values

NAN, INF = float("nan"), float("inf")

HOSTILE_VALUES: list[tuple[str, Callable[[], Any]]] = [
    ("None", lambda: None), ("True", lambda: True), ("False", lambda: False),
    ("0", lambda: 0), ("-1", lambda: -1), ("10**400", lambda: 10 ** 400),
    ("-10**400", lambda: -(10 ** 400)), ("2**63", lambda: 2 ** 63), ("2**64+1", lambda: 2 ** 64 + 1),
    ("nan", lambda: NAN), ("inf", lambda: INF), ("-inf", lambda: -INF), ("1e308", lambda: 1e308),
    ("-1e308", lambda: -1e308), ("-0.0", lambda: -0.0), ("1e-320", lambda: 1e-320),
    ("0.5", lambda: 0.5),
    ("''", lambda: ""), ("'x'*50000", lambda: "x" * 50_000), ("'a\\0b'", lambda: "a\x00b"),
    ("'/'", lambda: "/"), ("'..'", lambda: ".."), ("'../../escaped'", lambda: "../../escaped"),
    ("'@SANDBOX@/abs'", lambda: SANDBOX_TOKEN + "/abs"), ("unicode", lambda: "ünïcødé-日本-✓"),
    ("lone surrogate", lambda: "\ud800"), ("'a\\nb'", lambda: "a\nb"),
    ("'<a&b\"c>'", lambda: "<a&b\"c'>"), ("'  '", lambda: "  "), ("'2001-12-14'", lambda: "2001-12-14"),
    ("'%s%n'", lambda: "%s%n%x{0}"),
    ("[]", lambda: []), ("{}", lambda: {}), ("[1, 2, 3]", lambda: [1, 2, 3]),
    ("{a: 1}", lambda: {"a": 1}), ("[[[]]]", lambda: [[[]]]), ("[None]", lambda: [None]),
    ("[nan, nan, nan]", lambda: [NAN, NAN, NAN]), ("['x', 'y', 'z']", lambda: ["x", "y", "z"]),
]

HOSTILE_NAMES: list[tuple[str, Callable[[], Any]]] = [
    ("'../../escaped'", lambda: "../../escaped"), ("'../../../escaped'", lambda: "../../../escaped"),
    ("'@SANDBOX@/abs'", lambda: SANDBOX_TOKEN + "/abs"), ("''", lambda: ""),
    ("'a\\0b'", lambda: "a\x00b"), ("'x'*50000", lambda: "x" * 50_000), ("'x'*255", lambda: "x" * 255),
    ("'x'*300", lambda: "x" * 300), ("'.'", lambda: "."), ("'..'", lambda: ".."), ("'/'", lambda: "/"),
    ("'a/b'", lambda: "a/b"), ("unicode", lambda: "ünïcødé-日本"), ("lone surrogate", lambda: "\ud800"),
    ("'a\\nb'", lambda: "a\nb"), ("'<a&b>'", lambda: "<a&b>"), ("quotes", lambda: "a\"b'c"),
    ("' '", lambda: " "), ("'-rf'", lambda: "-rf"), ("'maps'", lambda: "maps"),
    ("'meshes'", lambda: "meshes"), ("'a:1:2'", lambda: "a:1:2"), ("'*'", lambda: "*"),
    ("'..\\\\..\\\\evil'", lambda: "..\\..\\evil"), ("'.modkit-tmp-x'", lambda: ".modkit-tmp-x"),
    ("'modkit-manifest'", lambda: "modkit-manifest"), ("'a b'", lambda: "a b"),
    ("'\\t'", lambda: "\t"), ("'CON'", lambda: "CON"),
    ("123", lambda: 123), ("None", lambda: None), ("True", lambda: True), ("1.5", lambda: 1.5),
    ("[]", lambda: []), ("{}", lambda: {}),
    # valid-looking names, so that a rename passes the name checks and reaches deeper code
    ("'a'*64", lambda: "a" * 64), ("'a'*65", lambda: "a" * 65), ("'A-b_9'", lambda: "A-b_9"),
    ("'x'", lambda: "x"), ("'main'", lambda: "main"), ("'body'", lambda: "body"),
    ("'l\u0435g' (Cyrillic e)", lambda: "l\u0435g"),
]
# the hostile strings alone (not the other types, nor the valid-looking names): for renaming
# a key that other places refer to by name
HOSTILE_KEY_NAMES = HOSTILE_NAMES[:29]

HOSTILE_TURNS: list[tuple[str, Callable[[], Any]]] = [
    ("-90", lambda: -90), ("45", lambda: 45), ("360", lambda: 360), ("450", lambda: 450),
    ("720", lambda: 720), ("90.0", lambda: 90.0), ("'90'", lambda: "90"), ("1e308", lambda: 1e308),
    ("10**400", lambda: 10 ** 400), ("-10**400", lambda: -(10 ** 400)),
    ("90*10**300", lambda: 90 * 10 ** 300),
    ("nan", lambda: NAN), ("inf", lambda: INF), ("True", lambda: True), ("None", lambda: None),
    ("-0.0", lambda: -0.0), ("2**63", lambda: 2 ** 63), ("90.5", lambda: 90.5),
    ("'ninety'", lambda: "ninety"), ("[90]", lambda: [90]), ("{deg: 90}", lambda: {"deg": 90}),
    ("1e-320", lambda: 1e-320), ("-270", lambda: -270), ("2**70*90", lambda: 2 ** 70 * 90),
]

HOSTILE_NUMBERS: list[tuple[str, Callable[[], Any]]] = [
    ("1e300", lambda: 1e300), ("0", lambda: 0), ("-1", lambda: -1), ("1e-320", lambda: 1e-320),
    ("10**400", lambda: 10 ** 400), ("nan", lambda: NAN), ("inf", lambda: INF), ("-0.0", lambda: -0.0),
    ("1e12", lambda: 1e12), ("1e308", lambda: 1e308), ("-1e308", lambda: -1e308),
    ("'1'", lambda: "1"), ("None", lambda: None), ("True", lambda: True), ("[1]", lambda: [1]),
    ("1e-300", lambda: 1e-300), ("2**1024", lambda: 2 ** 1024),
]

HOSTILE_VECTORS: list[tuple[str, Callable[[], Any]]] = [
    ("[nan, 0, 0]", lambda: [NAN, 0, 0]), ("[inf, 0, 0]", lambda: [INF, 0, 0]),
    ("[-inf, inf, nan]", lambda: [-INF, INF, NAN]), ("[1e308]*3", lambda: [1e308, 1e308, 1e308]),
    ("[1e-320, 0, 0]", lambda: [1e-320, 0, 0]), ("[10**400, 0, 0]", lambda: [10 ** 400, 0, 0]),
    ("[0, 0, 0]", lambda: [0, 0, 0]), ("[1, 0]", lambda: [1, 0]), ("[1, 0, 0, 0]", lambda: [1, 0, 0, 0]),
    ("['x', 0, 0]", lambda: ["x", 0, 0]), ("[True, False, True]", lambda: [True, False, True]),
    ("[[0], [0], [0]]", lambda: [[0], [0], [0]]), ("[None, None, None]", lambda: [None, None, None]),
    ("[1e-300, 1e-300, 1e-300]", lambda: [1e-300, 1e-300, 1e-300]), ("[1e6, 1e6, 1e6]", lambda: [1e6] * 3),
    ("'0 0 1'", lambda: "0 0 1"), ("nan", lambda: NAN),
]


def draw(rng: random.Random, pool) -> tuple[str, Any]:
    label, make = rng.choice(pool)
    return label, make()


# --------------------------------------------------------------------------- tree helpers


def walk(x, path=()):
    """Every (path, value) below ``x`` (not ``x`` itself), depth first, in order."""
    if isinstance(x, dict):
        items = list(x.items())
    elif isinstance(x, list):
        items = list(enumerate(x))
    else:
        return
    for k, v in items:
        yield path + (k,), v
        yield from walk(v, path + (k,))


def get(x, path):
    for k in path:
        x = x[k]
    return x


def put(x, path, value):
    get(x, path[:-1])[path[-1]] = value


def fmt_path(path) -> str:
    return ".".join(_short(str(k), 30) for k in path) or "<root>"


def _short(s: str, n: int = 60) -> str:
    s = repr(s)[1:-1] if isinstance(s, str) else repr(s)
    return s if len(s) <= n else s[: n - 3] + "..."


def pick(rng, data, test=lambda p, v: True):
    found = [(p, v) for p, v in walk(data) if test(p, v)]
    if not found:
        raise Skip("nothing to pick")
    return rng.choice(found)


def is_number(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def rename_key(d: dict, old, new):
    """``d`` with key ``old`` renamed ``new`` in place, keeping the order."""
    items = [(new if k == old else k, v) for k, v in d.items()]
    d.clear()
    d.update(items)


def pick_child(rng, data, container: type):
    """A (path, value) picked among those whose parent is a ``container`` (dict or list)."""
    return pick(rng, data, lambda p, v: isinstance(get(data, p[:-1]), container))


def is_leaf(path, value) -> bool:
    return not isinstance(value, (dict, list))


def mapping(doc: Doc) -> dict:
    data = doc.data()
    if not isinstance(data, dict):
        raise Skip("not a mapping")
    return data


# --------------------------------------------------------------------------- registry


@dataclass(frozen=True)
class Op:
    name: str
    fn: Callable
    level: int  # 0 structural, 1 text, 2 catalogue folder
    target: str  # "any" (a design or a part file), "design", "part", "text", "folder"
    weight: float


REGISTRY: dict[str, Op] = {}
LEVELS = {"data": 0, "text": 1, "folder": 2}


def op(name: str, target: str, level: str = "data", weight: float = 1.0):
    def deco(fn):
        REGISTRY[name] = Op(name, fn, LEVELS[level], target, weight)
        return fn
    return deco


# ----------------------------------------------------------------- structural (any YAML)


def _delete_child(ctx, doc, container: type) -> str:
    data = doc.data()
    p, _ = pick_child(ctx.rng, data, container)
    del get(data, p[:-1])[p[-1]]
    return fmt_path(p)


@op("delete_key", "any", weight=2)
def delete_key(ctx, doc):
    return _delete_child(ctx, doc, dict)


@op("delete_item", "any")
def delete_item(ctx, doc):
    return _delete_child(ctx, doc, list)


@op("duplicate_item", "any")
def duplicate_item(ctx, doc):
    data = doc.data()
    p, v = pick_child(ctx.rng, data, list)
    get(data, p[:-1]).insert(p[-1], copy.deepcopy(v))
    return fmt_path(p)


@op("swap_keys", "any")
def swap_keys(ctx, doc):
    """Swap the values of two keys of one mapping."""
    p, m = pick(ctx.rng, doc.data(), lambda p, v: isinstance(v, dict) and len(v) >= 2)
    a, b = ctx.rng.sample(list(m), 2)
    m[a], m[b] = m[b], m[a]
    return f"{fmt_path(p)}: {_short(str(a))} <-> {_short(str(b))}"


@op("swap_items", "any")
def swap_items(ctx, doc):
    p, lst = pick(ctx.rng, doc.data(), lambda p, v: isinstance(v, list) and len(v) >= 2)
    i, j = ctx.rng.sample(range(len(lst)), 2)
    lst[i], lst[j] = lst[j], lst[i]
    return f"{fmt_path(p)}[{i}] <-> [{j}]"


@op("rename_key", "any", weight=1.5)
def rename_any_key(ctx, doc):
    data = doc.data()
    p, _ = pick_child(ctx.rng, data, dict)
    parent = get(data, p[:-1])
    label, new = draw(ctx.rng, HOSTILE_NAMES)
    if isinstance(new, (list, dict)) or new in parent:
        new = str(new) + "_"
    rename_key(parent, p[-1], new)
    return f"{fmt_path(p)} -> {label}"


def _replace_picked(ctx, doc, pool, test=lambda p, v: True) -> str:
    """Replace a value picked among those passing ``test`` by one drawn from ``pool``."""
    data = doc.data()
    p, _ = pick(ctx.rng, data, test)
    label, value = draw(ctx.rng, pool)
    put(data, p, value)
    return f"{fmt_path(p)} <- {label}"


@op("replace_value", "any", weight=4)
def replace_value(ctx, doc):
    return _replace_picked(ctx, doc, HOSTILE_VALUES)


@op("replace_leaf", "any", weight=3)
def replace_leaf(ctx, doc):
    return _replace_picked(ctx, doc, HOSTILE_VALUES, is_leaf)


@op("wrap_value", "any")
def wrap_value(ctx, doc):
    """A list or mapping where a scalar goes."""
    p, v = pick(ctx.rng, doc.data(), is_leaf)
    if ctx.rng.random() < 0.5:
        put(doc.data(), p, [v])
        return f"{fmt_path(p)} <- [{_short(str(v), 20)}]"
    put(doc.data(), p, {"value": v})
    return f"{fmt_path(p)} <- {{value: {_short(str(v), 20)}}}"


@op("unwrap_container", "any")
def unwrap_container(ctx, doc):
    """A scalar where a list or mapping goes."""
    return _replace_picked(ctx, doc, HOSTILE_VALUES[:30], lambda p, v: not is_leaf(p, v))


@op("copy_subtree", "any")
def copy_subtree(ctx, doc):
    """A real piece of the file in the wrong place (type confusion with plausible data)."""
    data = doc.data()
    src, v = pick(ctx.rng, data)
    dst, _ = pick(ctx.rng, data)
    if dst[: len(src)] == src:
        raise Skip("into itself")
    put(data, dst, copy.deepcopy(v))
    return f"{fmt_path(src)} -> {fmt_path(dst)}"


@op("number_perturb", "any", weight=2)
def number_perturb(ctx, doc):
    p, v = pick(ctx.rng, doc.data(), lambda p, v: is_number(v))
    factor = ctx.rng.choice([-1, 0, 2, 10, 1e3, 1e6, 1e-3, 1e-9, 1e300, -1e300, 0.999999])
    try:
        new = v * factor
    except OverflowError:  # an earlier mutation made v an int beyond any float
        raise Skip("too large to scale") from None
    put(doc.data(), p, new)
    return f"{fmt_path(p)}: {v!r} * {factor!r}"


# ----------------------------------------------------------------- design semantics


def assemblies(data) -> dict:
    a = data.get("assemblies")
    return a if isinstance(a, dict) else {}


def sections(data, key: str, kind: type) -> list[tuple[tuple, Any]]:
    """(path, value) of ``key`` where it is a ``kind``: the design's own, then each assembly's."""
    out = []
    if isinstance(data.get(key), kind):
        out.append(((key,), data[key]))
    for an, a in assemblies(data).items():
        if isinstance(a, dict) and isinstance(a.get(key), kind):
            out.append((("assemblies", an, key), a[key]))
    return out


def connection_lists(data) -> list[tuple[tuple, list]]:
    return sections(data, "connections", list)


def parts_maps(data) -> list[tuple[tuple, dict]]:
    return sections(data, "parts", dict)


def top_parts(data) -> dict:
    """The design's own parts map ({} when there is none)."""
    parts = data.get("parts")
    return parts if isinstance(parts, dict) else {}


def all_connections(data):
    return [(path + (i,), c) for path, lst in connection_lists(data)
            for i, c in enumerate(lst) if isinstance(c, dict)]


def free_ports(ctx, data, instance: str, type_name: str) -> list[str]:
    info = ctx.inp.part_info.get(type_name)
    if not info:
        return []
    used = {str(c.get(k)) for _, c in all_connections(data) for k in ("from", "to")}
    return [p for p in info["ports"] if f"{instance}.{p}" not in used]


def retype_instances(data, old, new) -> None:
    """Every instance of part type (or assembly) ``old``, anywhere in the design, made a ``new``."""
    for _, parts in parts_maps(data):
        for k, v in list(parts.items()):
            if v == old:
                parts[k] = new


def pick_instance(ctx, data) -> tuple[tuple, dict, str]:
    """(path, parts map, instance): a parts map of the design (its own or an assembly's) and one
    of its instances."""
    maps = parts_maps(data)
    if not maps:
        raise Skip("no parts")
    path, parts = ctx.rng.choice(maps)
    if not parts:
        raise Skip("empty parts")
    return path, parts, ctx.rng.choice(list(parts))


def pick_assembly(ctx, data) -> tuple[dict, str]:
    """The design's assemblies and the name of one of them."""
    asm = assemblies(data)
    if not asm:
        raise Skip("no assemblies")
    return asm, ctx.rng.choice(list(asm))


def pick_connection(ctx, data) -> tuple[list, tuple, dict]:
    """Every connection of the design (as ``all_connections``) and one of them: path, mapping."""
    conns = all_connections(data)
    if not conns:
        raise Skip("no connections")
    p, c = ctx.rng.choice(conns)
    return conns, p, c


def rename_to_hostile(ctx, keys: dict, old, pool=None) -> tuple[str, Any]:
    """Rename key ``old`` of ``keys`` to a name drawn from ``pool`` (HOSTILE_KEY_NAMES by default);
    the (label, new name). Skip when the new name is a list or mapping or is taken."""
    label, new = draw(ctx.rng, HOSTILE_KEY_NAMES if pool is None else pool)
    if isinstance(new, (list, dict)) or new in keys:
        raise Skip("unusable or taken")
    rename_key(keys, old, new)
    return label, new


@op("design_name", "design", weight=2)
def design_name(ctx, doc):
    label, value = draw(ctx.rng, HOSTILE_NAMES)
    mapping(doc)["name"] = value
    return f"name <- {label}"


@op("design_forward", "design", weight=0.5)
def design_forward(ctx, doc):
    label, value = draw(ctx.rng, [("'+z'", lambda: "+z"), ("'x'", lambda: "x"), ("None", lambda: None),
                                  ("1", lambda: 1), ("['+x']", lambda: ["+x"]), ("''", lambda: "")]
                        + HOSTILE_VALUES[17:30])
    mapping(doc)["forward"] = value
    return f"forward <- {label}"


@op("design_root", "design")
def design_root(ctx, doc):
    data = mapping(doc)
    parts = top_parts(data)
    choices = [(f"'{k}' (an instance)", (lambda k=k: k)) for k in list(parts)[:12]]
    label, value = draw(ctx.rng, choices + HOSTILE_NAMES)
    data["root"] = value
    return f"root <- {label}"


@op("turn", "design", weight=3)
def turn(ctx, doc):
    _, p, c = pick_connection(ctx, mapping(doc))
    label, value = draw(ctx.rng, HOSTILE_TURNS)
    c["turn"] = value
    return f"{fmt_path(p)}.turn <- {label}"


PORT_REFS = [("'a.b.c'", lambda: "a.b.c"), ("'.'", lambda: "."), ("'body.'", lambda: "body."),
             ("'.horn'", lambda: ".horn"), ("'body..front'", lambda: "body..front"),
             ("'body'", lambda: "body"), ("'leg_fl.mount.x'", lambda: "leg_fl.mount.x"),
             ("'body.front '", lambda: "body.front "), ("'BODY.FRONT'", lambda: "BODY.FRONT")]


@op("port_ref", "design", weight=1.5)
def port_ref(ctx, doc):
    conns, p, c = pick_connection(ctx, mapping(doc))
    key = ctx.rng.choice(["from", "to"])
    if ctx.rng.random() < 0.3 and conns:  # a real reference from elsewhere: ports reused, loops
        _, other = ctx.rng.choice(conns)
        value = other.get(ctx.rng.choice(["from", "to"]))
        c[key] = value
        return f"{fmt_path(p)}.{key} <- {_short(str(value))} (copied)"
    label, value = draw(ctx.rng, PORT_REFS + HOSTILE_NAMES)
    c[key] = value
    return f"{fmt_path(p)}.{key} <- {label}"


def _rename_refs(data, old: str, new: str, scope_conns) -> None:
    for c in scope_conns:
        for k in ("from", "to"):
            ref = c.get(k)
            if isinstance(ref, str) and ref.split(".", 1)[0] == old:
                c[k] = f"{new}.{ref.split('.', 1)[1]}" if "." in ref else new


@op("rename_instance", "design", weight=2.5)
def rename_instance(ctx, doc):
    """Rename a part instance to a hostile name, following its references when it is a string."""
    data = mapping(doc)
    path, parts, old = pick_instance(ctx, data)
    label, new = rename_to_hostile(ctx, parts, old)
    if isinstance(new, str):
        if path == ("parts",):
            scope = [c for c in (data.get("connections") or []) if isinstance(c, dict)]
            if data.get("root") == old:
                data["root"] = new
        else:
            a = get(data, path[:-1])
            conns, ports = a.get("connections"), a.get("ports")  # either may be mutated already
            scope = [c for c in (conns if isinstance(conns, list) else []) if isinstance(c, dict)]
            for alias, target in list((ports if isinstance(ports, dict) else {}).items()):
                if isinstance(target, str) and target.split(".", 1)[0] == old:
                    a["ports"][alias] = new + "." + target.split(".", 1)[1]
        _rename_refs(data, old, new, scope)
    return f"{fmt_path(path)}.{old} -> {label}"


@op("rename_assembly", "design")
def rename_assembly(ctx, doc):
    data = mapping(doc)
    asm, old = pick_assembly(ctx, data)
    label, new = rename_to_hostile(ctx, asm, old)
    retype_instances(data, old, new)
    return f"assemblies.{old} -> {label}"


@op("rename_port_alias", "design")
def rename_port_alias(ctx, doc):
    data = mapping(doc)
    cands = [(an, a) for an, a in assemblies(data).items()
             if isinstance(a, dict) and isinstance(a.get("ports"), dict) and a["ports"]]
    if not cands:
        raise Skip("no port aliases")
    an, a = ctx.rng.choice(cands)
    old = ctx.rng.choice(list(a["ports"]))
    label, new = rename_to_hostile(ctx, a["ports"], old)
    users = [k for k, v in (data.get("parts") or {}).items() if v == an]
    if isinstance(new, str):
        for c in data.get("connections") or []:
            for key in ("from", "to"):
                if isinstance(c, dict) and c.get(key) in {f"{u}.{old}" for u in users}:
                    c[key] = c[key].rsplit(".", 1)[0] + "." + new
    return f"assemblies.{an}.ports.{old} -> {label}"


@op("self_assembly", "design")
def self_assembly(ctx, doc):
    """An assembly that contains itself, directly or through another one."""
    asm, an = pick_assembly(ctx, mapping(doc))
    a = asm[an]
    if not isinstance(a, dict) or not isinstance(a.get("parts"), dict):
        raise Skip("odd assembly")
    if ctx.rng.random() < 0.5:
        a["parts"]["again"] = an
        return f"assemblies.{an}.parts.again = {an}"
    asm["other_" + str(an)] = {"parts": {"inner": an}, "ports": {"mount": "inner.mount"}}
    a["parts"]["back"] = "other_" + str(an)
    return f"{an} contains other_{an} contains {an}"


def _wrap_target(ctx, data):
    """An instance of the top-level parts to wrap, and the (alias -> port) map it exposes."""
    parts = data.get("parts")
    if not isinstance(parts, dict) or not parts:
        raise Skip("no parts")
    asm = assemblies(data)
    root = data.get("root")
    cands = [k for k in parts if k != root and isinstance(parts[k], str)]
    if not cands:
        raise Skip("nothing to wrap")
    inst = ctx.rng.choice(cands)
    t = parts[inst]
    if t in asm and isinstance(asm[t], dict):
        aliases = list((asm[t].get("ports") or {}).keys())
    else:
        aliases = list((ctx.inp.part_info.get(t) or {}).get("ports", []))
    return inst, t, [a for a in aliases if isinstance(a, str)]


@op("deep_assemblies", "design", weight=1.5)
def deep_assemblies(ctx, doc):
    """Wrap one instance in a chain of ``depth`` sub-assemblies, each exposing the ports."""
    data = mapping(doc)
    inst, t, aliases = _wrap_target(ctx, data)
    depth = ctx.rng.choice([50, 400, 999, 1000, 1001, 3000])
    asm = data.setdefault("assemblies", {})
    if not isinstance(asm, dict):
        raise Skip("odd assemblies")
    for k in range(depth):
        inner = f"nest_{k + 1}" if k + 1 < depth else t
        asm[f"nest_{k}"] = {"parts": {"inner": inner},
                            "ports": {a: f"inner.{a}" for a in aliases}}
    data["parts"][inst] = "nest_0"
    return f"{inst} ({t}) inside {depth} nested assemblies"


@op("many_parts", "design", weight=1.5)
def many_parts(ctx, doc):
    data = mapping(doc)
    parts = data.get("parts")
    if not isinstance(parts, dict):
        raise Skip("no parts")
    n = ctx.rng.choice([500, 2000, 2000])
    style = ctx.rng.choice(["loose", "chain", "chain", "legs"])
    if style == "legs" and assemblies(data):
        an = ctx.rng.choice(list(assemblies(data)))
        for k in range(n):
            parts[f"extra_{k}"] = an
        return f"{n} unconnected instances of assembly {an}"
    types = ctx.placeable_types()
    if style in ("loose", "legs"):
        for k in range(n):
            parts[f"extra_{k}"] = ctx.rng.choice(types)
        return f"{n} unconnected parts"
    root = data.get("root")
    free = free_ports(ctx, data, root, parts.get(root)) if isinstance(root, str) else []
    if not free:
        raise Skip("no free root port")
    start = ctx.rng.choice(free)
    conns = data.setdefault("connections", [])
    if not isinstance(conns, list):
        raise Skip("odd connections")
    beam = ctx.rng.choice(["beam_40", "beam_80"])
    prev = f"{root}.{start}"
    for k in range(n):
        parts[f"chain_{k}"] = beam
        conns.append({"from": prev, "to": f"chain_{k}.end_a"})
        prev = f"chain_{k}.end_b"
    return f"a chain of {n} {beam} from {root}.{start}"


@op("many_connections", "design", weight=0.5)
def many_connections(ctx, doc):
    data = mapping(doc)
    conns = [c for _, c in all_connections(data)]
    if not conns or not isinstance(data.get("connections"), list):
        raise Skip("no connections")
    n = ctx.rng.choice([100, 2000])
    c = ctx.rng.choice(conns)
    data["connections"].extend(copy.deepcopy(c) for _ in range(n))
    return f"one connection repeated {n} times"


@op("connector_part", "design")
def connector_part(ctx, doc):
    """A design instance of the catalogue's connector (or of another part of the wrong kind)."""
    path, parts, inst = pick_instance(ctx, mapping(doc))
    wrong = ctx.rng.choice(["connector", "connector", "foot", "load_cell", "spine", "ax12a", "hub"])
    parts[inst] = wrong
    return f"{fmt_path(path)}.{inst} <- {wrong}"


@op("servo_override", "design")
def servo_override(ctx, doc):
    data = mapping(doc)
    parts = top_parts(data)
    servos = [k for k, v in parts.items() if v == "ax12a"] or ["hip_fl"]
    name = ctx.rng.choice(servos + ["leg_fl.knee", "nope", "leg_fl", "", "a" * 5000])
    o = {}
    r = ctx.rng.random()
    if r < 0.4:
        label, o["sign"] = draw(ctx.rng, [("1.0", lambda: 1.0), ("True", lambda: True), ("2", lambda: 2),
                                          ("-1.0", lambda: -1.0), ("nan", lambda: NAN), ("'1'", lambda: "1"),
                                          ("None", lambda: None), ("10**400", lambda: 10 ** 400),
                                          ("[1]", lambda: [1])])
    elif r < 0.8:
        label, o["role"] = draw(ctx.rng, [("'lift'", lambda: "lift"), ("'LIFT'", lambda: "LIFT"),
                                          ("1", lambda: 1), ("None", lambda: None), ("[]", lambda: [])]
                                + HOSTILE_NAMES[:8])
    else:
        label, o = draw(ctx.rng, HOSTILE_VALUES)
    servos_map = data.get("servos")
    if not isinstance(servos_map, dict):
        servos_map = data["servos"] = {}
    servos_map[name] = o
    return f"servos.{_short(name, 20)} <- {label}"


@op("instance_collision", "design", weight=0.7)
def instance_collision(ctx, doc):
    """A top-level instance named like a part that an assembly expands to ('leg_fl.knee')."""
    data = mapping(doc)
    parts = top_parts(data)
    asm = assemblies(data)
    users = [(k, v) for k, v in parts.items() if isinstance(v, str) and v in asm]
    if not users:
        raise Skip("no assembly instances")
    inst, an = ctx.rng.choice(users)
    inner = list((asm[an].get("parts") or {}) if isinstance(asm[an], dict) else {})
    if not inner:
        raise Skip("empty assembly")
    name = f"{inst}.{ctx.rng.choice(inner)}"
    parts[name] = ctx.rng.choice(ctx.placeable_types())
    return f"parts.{name} <- {parts[name]}"


@op("identity", "design", weight=0.4)
def identity(ctx, doc):
    """No change at all (the design should compile: a check of the checker)."""
    return "unchanged"


# ----------------------------------------------------------------- families: parameters, ${}, repeat


HOSTILE_TEMPLATES: list[tuple[str, Callable[[], Any]]] = [
    ("'${legz}'", lambda: "${legz}"), ("'${legs +}'", lambda: "${legs +}"),
    ("'${legs // 0}'", lambda: "${legs // 0}"), ("'${1 % (legs - legs)}'", lambda: "${1 % (legs - legs)}"),
    ("os.system", lambda: "${__import__('os').system('touch @SANDBOX@/pwned')}"),
    ("dunders", lambda: "${().__class__.__mro__[1].__subclasses__()}"),
    ("'${'", lambda: "${"), ("'${}'", lambda: "${}"), ("'${legs'", lambda: "${legs"),
    ("'${{legs}}'", lambda: "${{legs}}"), ("'${${legs}}'", lambda: "${${legs}}"),
    ("'${9**9**9}'", lambda: "${9**9**9}"),
    ("500 parentheses", lambda: "${" + "(" * 500 + "1" + ")" * 500 + "}"),
    ("a sum of 5000", lambda: "${" + "+".join(["1"] * 5000) + "}"),
    ("'${1e308 * 10}'", lambda: "${1e308 * 10}"),
    ("a product of 20-digit numbers", lambda: "${99999999999999999999 * 99999999999999999999}"),
    ("2000 templates", lambda: "x${legs}" * 2000), ("'${legs}'", lambda: "${legs}"),
    ("'${femur}'", lambda: "${femur}"), ("'${i}'", lambda: "${i}"), ("'${legs / 3}'", lambda: "${legs / 3}"),
    ("'${-legs}'", lambda: "${-legs}"), ("NUL inside", lambda: "${le\x00gs}"),
    ("a line break inside", lambda: "${legs\n+ 1}"), ("'${l\u00e9gs}'", lambda: "${l\u00e9gs}"),
    ("'$legs'", lambda: "$legs"), ("a lambda", lambda: "${lambda: 0}"), ("a walrus", lambda: "${(x := 1)}"),
    ("an f-string", lambda: "${f'{legs}'}"), ("'${scale * 90}'", lambda: "${scale * 90}"),
    ("'${cells - 1}'", lambda: "${cells - 1}"), ("'@SANDBOX@/${legs}'", lambda: SANDBOX_TOKEN + "/${legs}"),
    ("'../../${femur}'", lambda: "../../${femur}"),
]

HOSTILE_SETTING_VALUES: list[tuple[str, Callable[[], str]]] = [
    ("''", lambda: ""), ("'six'", lambda: "six"), ("'4'", lambda: "4"), ("'8'", lambda: "8"),
    ("'6'", lambda: "6"), ("'4.0'", lambda: "4.0"), ("' 4 '", lambda: " 4 "), ("'+4'", lambda: "+4"),
    ("'-4'", lambda: "-4"), ("'0x10'", lambda: "0x10"), ("'1e400'", lambda: "1e400"),
    ("'nan'", lambda: "nan"),
    ("'inf'", lambda: "inf"), ("'-inf'", lambda: "-inf"), ("'1_000'", lambda: "1_000"),
    ("100 nines", lambda: "9" * 100), ("'x'*50000", lambda: "x" * 50_000), ("'a\\nb'", lambda: "a\nb"),
    ("NUL", lambda: "\x00"), ("unicode", lambda: "\u00fcn\u00ef-\u65e5"), ("'='", lambda: "="),
    ("'${legs}'", lambda: "${legs}"), ("'beam_40'", lambda: "beam_40"), ("'beam_99'", lambda: "beam_99"),
    ("'../../escaped'", lambda: "../../escaped"), ("'@SANDBOX@/abs'", lambda: SANDBOX_TOKEN + "/abs"),
    ("lone surrogate", lambda: "\ud800"), ("'0.5'", lambda: "0.5"), ("'2'", lambda: "2"),
    ("'1'", lambda: "1"),
]

HOSTILE_SETTING_NAMES = ["legs", "lges", "", " legs", "legs ", "x" * 5000, "l\u00e9gs", "-rf", "a.b",
                         "femur", "cells", "scale", "splay", "for", "True", "${legs}"]

HOSTILE_COUNTS: list[tuple[str, Callable[[], Any]]] = [
    ("-1", lambda: -1), ("0", lambda: 0), ("1", lambda: 1), ("400", lambda: 400), ("401", lambda: 401),
    ("10**9", lambda: 10 ** 9), ("10**400", lambda: 10 ** 400), ("1.5", lambda: 1.5), ("2.0", lambda: 2.0),
    ("nan", lambda: NAN), ("True", lambda: True), ("None", lambda: None), ("'x'", lambda: "x"),
    ("'6'", lambda: "6"), ("[]", lambda: []), ("{}", lambda: {}),
    ("'${legs * 1000}'", lambda: "${legs * 1000}"),
    ("'${legs / 2}'", lambda: "${legs / 2}"), ("'${-legs}'", lambda: "${-legs}"),
    ("'${legs // 0}'", lambda: "${legs // 0}"), ("'${legs * 100}'", lambda: "${legs * 100}"),
    ("'${i}'", lambda: "${i}"), ("'${legs}x'", lambda: "${legs}x"),
]

HOSTILE_INDEX_NAMES = [("'for'", lambda: "for"), ("'True'", lambda: "True"), ("'a-b'", lambda: "a-b"),
                       ("'legs'", lambda: "legs"), ("'i'", lambda: "i"), ("'k'", lambda: "k"),
                       ("'None'", lambda: "None"), ("'lambda'", lambda: "lambda")] + HOSTILE_NAMES[:20]


def declared(data) -> dict:
    """The design's ``parameters`` mapping ({} when there is none)."""
    p = data.get("parameters")
    return p if isinstance(p, dict) else {}


def repeat_blocks(data) -> list[tuple[tuple, dict]]:
    """(path, block) of every repeat block: the design's own, then each assembly's."""
    out = []
    for path, lst in sections(data, "repeat", list):
        out += [(path + (j,), b) for j, b in enumerate(lst) if isinstance(b, dict)]
    return out


def _setting_value(ctx, spec) -> tuple[str, str]:
    """A value for a --set of a parameter declared ``spec``: one of its own (valid or at its
    edges) or a hostile one."""
    if isinstance(spec, dict) and ctx.rng.random() < 0.5:
        values = spec.get("values") if isinstance(spec.get("values"), list) else []
        bounds = spec.get("range") if isinstance(spec.get("range"), list) else []
        own = [v for v in values + bounds if isinstance(v, (int, float, str))]
        if own:
            v = ctx.rng.choice(own)
            return f"{v!r} (its own)", str(v)
    return draw(ctx.rng, HOSTILE_SETTING_VALUES)


@op("set_parameter", "design", weight=3)
def set_parameter(ctx, doc):
    """A --set of a declared parameter (a valid or a hostile value), or of one it does not declare."""
    params = declared(mapping(doc))
    if params and ctx.rng.random() < 0.8:
        name = ctx.rng.choice(list(params))
        label, value = _setting_value(ctx, params[name])
    else:
        name = ctx.rng.choice(HOSTILE_SETTING_NAMES)
        label, value = draw(ctx.rng, HOSTILE_SETTING_VALUES)
    for _ in range(ctx.rng.choice([1, 1, 1, 2])):
        ctx.settings.append(f"{name}={value}")
    return f"--set {_short(str(name), 20)}={label}"


@op("set_form", "design", weight=0.7)
def set_form(ctx, doc):
    """A --set that is not NAME=VALUE, or two of one name."""
    params = list(declared(mapping(doc))) or ["legs"]
    name = ctx.rng.choice(params)
    form = ctx.rng.choice([name, f"={name}", f"{name}==4", "", "=", f"{name}=4", f" {name} =8"])
    ctx.settings.append(form)
    if ctx.rng.random() < 0.3:
        ctx.settings.append(f"{name}=8")
    return f"--set {form!r}"


@op("template", "design", weight=3)
def template(ctx, doc):
    """A hostile ${} in a value or a key, in place of it or written into it."""
    data = mapping(doc)
    p, v = pick(ctx.rng, data, lambda p, v: is_leaf(p, v) and p[0] not in ("parameters", "description"))
    label, t = draw(ctx.rng, HOSTILE_TEMPLATES)
    where = ctx.rng.choice(["value", "value", "into", "key"])
    if where == "key" and isinstance(get(data, p[:-1]), dict):
        parent = get(data, p[:-1])
        new = t if ctx.rng.random() < 0.5 else f"{p[-1]}{t}"
        if new in parent:
            raise Skip("taken")
        rename_key(parent, p[-1], new)
        return f"key {fmt_path(p)} -> {label}"
    if where == "into" and isinstance(v, str):
        at = ctx.rng.randrange(len(v) + 1)
        put(data, p, v[:at] + t + v[at:])
        return f"{fmt_path(p)}: {label} written in at {at}"
    put(data, p, t)
    return f"{fmt_path(p)} <- {label}"


@op("repeat_count", "design", weight=1.5)
def repeat_count(ctx, doc):
    """A repeat's count made negative, fractional, huge, a string or a bad ${}."""
    blocks = repeat_blocks(mapping(doc))
    if not blocks:
        raise Skip("no repeat")
    p, b = ctx.rng.choice(blocks)
    label, b["count"] = draw(ctx.rng, HOSTILE_COUNTS)
    return f"{fmt_path(p)}.count <- {label}"


@op("repeat_block", "design", weight=1.5)
def repeat_block(ctx, doc):
    """A repeat nested, broken, added where there was none, or of many parts."""
    data = mapping(doc)
    blocks = repeat_blocks(data)
    what = ctx.rng.choice(["nest", "index", "drop_key", "contents", "value", "add", "add_assembly"])
    if what in ("nest", "index", "drop_key", "contents") and blocks:
        p, b = ctx.rng.choice(blocks)
        if what == "nest":
            b["repeat"] = [copy.deepcopy(b)]
            return f"{fmt_path(p)}: a repeat inside it"
        if what == "index":
            label, b["for"] = draw(ctx.rng, HOSTILE_INDEX_NAMES)
            return f"{fmt_path(p)}.for <- {label}"
        if what == "drop_key":
            key = ctx.rng.choice(["for", "count", "parts", "connections"])
            b.pop(key, None)
            return f"{fmt_path(p)}: no {key}"
        key = ctx.rng.choice(["parts", "connections", "servos"])
        label, b[key] = draw(ctx.rng, HOSTILE_VALUES)
        return f"{fmt_path(p)}.{key} <- {label}"
    if what == "value":
        label, data["repeat"] = draw(ctx.rng, HOSTILE_VALUES)
        return f"repeat <- {label}"
    label, count = draw(ctx.rng, HOSTILE_COUNTS[:6])
    block = {"for": "j", "count": count, "parts": {"extra_${j}": ctx.rng.choice(["hub", "beam_40"])}}
    where, into = "", data
    if what == "add_assembly" and assemblies(data):
        an = ctx.rng.choice(list(assemblies(data)))
        where, into = f"assemblies.{an}: ", assemblies(data)[an]
    if not isinstance(into, dict) or not isinstance(into.setdefault("repeat", []), list):
        raise Skip("odd place for a repeat")
    into["repeat"].append(block)
    return f"{where}a repeat of {label} unconnected parts"


@op("parameter_decl", "design", weight=2)
def parameter_decl(ctx, doc):
    """A parameter's declaration made wrong, or the whole ``parameters:``."""
    data = mapping(doc)
    params = declared(data)
    what = ctx.rng.choice(["type", "default", "values", "range", "both", "drop", "rename", "block",
                           "description", "remove"])
    if what == "block" or not params:
        label, data["parameters"] = draw(ctx.rng, HOSTILE_VALUES[:30])
        return f"parameters <- {label}"
    if what == "remove":
        del data["parameters"]
        return "no parameters (their uses remain)"
    name = ctx.rng.choice(list(params))
    spec = params[name]
    if not isinstance(spec, dict):
        raise Skip("odd parameter")
    if what == "rename":
        label, new = rename_to_hostile(ctx, params, name, HOSTILE_INDEX_NAMES)
        return f"parameters.{name} -> {label}"
    if what == "type":
        label, spec["type"] = draw(ctx.rng, [("'int'", lambda: "int"), ("'float'", lambda: "float"),
                                             ("'string'", lambda: "string"), ("'str'", lambda: "str"),
                                             ("'bool'", lambda: "bool")] + HOSTILE_VALUES[:12])
    elif what == "default":
        label, spec["default"] = draw(ctx.rng, HOSTILE_VALUES)
    elif what == "values":
        label, spec["values"] = draw(ctx.rng, [("[]", lambda: []), ("[default] * 50000", lambda: [
            spec.get("default")] * 50_000)] + HOSTILE_VALUES)
        spec.pop("range", None)
    elif what == "range":
        label, spec["range"] = draw(ctx.rng, [("[2, 1]", lambda: [2, 1]), ("[nan, 1]", lambda: [NAN, 1]),
                                              ("[1]", lambda: [1]), ("[-inf, inf]", lambda: [-INF, INF]),
                                              ("[10**400, 10**401]", lambda: [10 ** 400, 10 ** 401])]
                                  + HOSTILE_VALUES)
        spec.pop("values", None)
    elif what == "both":
        spec["values"], spec["range"] = [spec.get("default")], [0, 1]
        label = "values and range"
    elif what == "drop":
        key = ctx.rng.choice(["type", "default", "values", "range"])
        spec.pop(key, None)
        label = f"no {key}"
    else:
        label, spec["description"] = draw(ctx.rng, HOSTILE_VALUES)
    return f"parameters.{name}.{what} <- {label}"


# ----------------------------------------------------------------- part semantics


def _part_doc(ctx, kind=None, prefer_focus=True) -> tuple[str, Doc]:
    """A part file of ``kind`` (any kind when None), the focus part if it is one, and its Doc."""
    files = ctx.part_files(kind)
    if not files:
        raise Skip("no such part")
    fname = ctx.focus_part if prefer_focus and ctx.focus_part in files else ctx.rng.choice(files)
    return fname, ctx.part(fname)


def _part_data(ctx, kind=None) -> tuple[str, dict]:
    """As ``_part_doc``, with the part file's mapping in place of its Doc."""
    fname, pdoc = _part_doc(ctx, kind)
    return fname, mapping(pdoc)


def _bodies(data) -> dict:
    b = data.get("bodies")
    if not isinstance(b, dict) or not b:
        raise Skip("no bodies")
    return b


def _pick_body(ctx, data) -> tuple[dict, str]:
    """The part's bodies and the name of one of them."""
    bodies = _bodies(data)
    return bodies, ctx.rng.choice(list(bodies))


def _ports(data) -> dict:
    ports = data.get("ports")
    if not isinstance(ports, dict) or not ports:
        raise Skip("no ports")
    return ports


def _rebody_ports(data, old, new) -> None:
    """The part's ports on body ``old`` moved to body ``new``."""
    for p in (data.get("ports") or {}).values():
        if isinstance(p, dict) and p.get("body") == old:
            p["body"] = new


def _retype_in_design(ctx, old, new) -> None:
    """``retype_instances`` in the design, when it is a mapping."""
    d = ctx.design.data()
    if isinstance(d, dict):
        retype_instances(d, old, new)


@op("part_name", "part", weight=2)
def part_name(ctx, doc):
    """Rename a part type (to '../../evil', '', ...), and its uses in the design when a string."""
    fname, data = _part_data(ctx)
    old = data.get("name")
    label, new = draw(ctx.rng, [("'../../evil'", lambda: "../../evil")] + HOSTILE_NAMES)
    data["name"] = new
    follow = isinstance(new, str) and ctx.rng.random() < 0.7
    if follow:
        _retype_in_design(ctx, old, new)
    return f"{fname}: name {old} -> {label}{' (design follows)' if follow else ''}"


@op("part_kind", "part")
def part_kind(ctx, doc):
    fname, data = _part_data(ctx)
    new = ctx.rng.choice(["servo", "connector", "load_cell", "foot", "body", "structure", "Servo", ""])
    old = data.get("kind")
    data["kind"] = new
    return f"{fname}: kind {old} -> {new}"


@op("mass", "part", weight=2)
def mass(ctx, doc):
    fname, data = _part_data(ctx)
    bodies, b = _pick_body(ctx, data)
    label, value = draw(ctx.rng, HOSTILE_NUMBERS)
    if not isinstance(bodies[b], dict) or not isinstance(bodies[b].get("mass"), dict):
        raise Skip("odd body")
    bodies[b]["mass"]["value"] = value
    return f"{fname}: bodies.{b}.mass <- {label}"


SERVO_FIELDS = ["kp", "damping", "armature", "frictionloss", "stall_torque", "no_load_speed",
                "resolution", "range", "point"]


@op("servo_gain", "part", weight=2)
def servo_gain(ctx, doc):
    fname, data = _part_data(ctx, "servo")
    servo = data.get("servo")
    if not isinstance(servo, dict):
        raise Skip("no servo")
    key = ctx.rng.choice(SERVO_FIELDS + ["axis"])
    if key == "range":
        label, value = draw(ctx.rng, [("[3, -3]", lambda: [3, -3]), ("[0, 0]", lambda: [0, 0]),
                                      ("[-1e308, 1e308]", lambda: [-1e308, 1e308]),
                                      ("[-100, 100]", lambda: [-100, 100]), ("[nan, 1]", lambda: [NAN, 1]),
                                      ("[1]", lambda: [1]), ("[-inf, inf]", lambda: [-INF, INF])])
    elif key == "point":
        label, value = draw(ctx.rng, HOSTILE_VECTORS)
    elif key == "axis":
        label, value = draw(ctx.rng, HOSTILE_VECTORS)
        servo["axis"] = value
        return f"{fname}: servo.axis <- {label}"
    else:
        label, value = draw(ctx.rng, HOSTILE_NUMBERS)
    if not isinstance(servo.get(key), dict):
        raise Skip("odd field")
    servo[key]["value"] = value
    return f"{fname}: servo.{key} <- {label}"


COLORS = [("['red', 1, 1, 1]", lambda: ["red", 1, 1, 1]), ("'red'", lambda: "red"),
          ("[nan]*4", lambda: [NAN] * 4), ("[1e308]*4", lambda: [1e308] * 4),
          ("[-1, 2, 3, 4]", lambda: [-1, 2, 3, 4]), ("[1, 1, 1]", lambda: [1, 1, 1]),
          ("None", lambda: None), ("[[1], [2], [3], [4]]", lambda: [[1], [2], [3], [4]]),
          ("[True]*4", lambda: [True] * 4), ("[10**400]*4", lambda: [10 ** 400] * 4),
          ("[None]*4", lambda: [None] * 4), ("['0x10', 0, 0, 1]", lambda: ["0x10", 0, 0, 1]),
          ("[inf, 0, 0, 1]", lambda: [INF, 0, 0, 1]), ("{r: 1}", lambda: {"r": 1})]


@op("color", "part", weight=1.5)
def color(ctx, doc):
    fname, pdoc = _part_doc(ctx)
    label, value = draw(ctx.rng, COLORS)
    mapping(pdoc)["color"] = value
    return f"{fname}: color <- {label}"


@op("vector", "part", weight=2)
def vector(ctx, doc):
    """NaN, inf, huge, zero or malformed vectors in ports, shapes, sensor and IMU sites."""
    fname, data = _part_data(ctx)
    cands = [p for p, v in walk(data)
             if isinstance(v, list) and len(v) == 3 and all(is_number(x) for x in v)
             and p[-1] in ("pos", "normal", "ref", "site", "box", "value", "axis")]
    if not cands:
        raise Skip("no vectors")
    p = ctx.rng.choice(cands)
    label, value = draw(ctx.rng, HOSTILE_VECTORS)
    put(data, p, value)
    return f"{fname}: {fmt_path(p)} <- {label}"


@op("shape_size", "part", weight=1.5)
def shape_size(ctx, doc):
    fname, data = _part_data(ctx)
    cands = [p for p, v in walk(data) if p[-1] in ("radius", "length", "box") and p[0] != "servo"]
    if not cands:
        raise Skip("no shapes")
    p = ctx.rng.choice(cands)
    if p[-1] == "box":
        label, value = draw(ctx.rng, [("[1e308]*3", lambda: [1e308] * 3),
                                      ("[1e-320]*3", lambda: [1e-320] * 3),
                                      ("[1e6]*3", lambda: [1e6] * 3), ("[-1, 1, 1]", lambda: [-1, 1, 1]),
                                      ("[10**400, 1, 1]", lambda: [10 ** 400, 1, 1]),
                                      ("[0.001, 1e9, 0.001]", lambda: [0.001, 1e9, 0.001])])
    else:
        label, value = draw(ctx.rng, HOSTILE_NUMBERS)
    put(data, p, value)
    return f"{fname}: {fmt_path(p)} <- {label}"


@op("connector", "part", weight=1.5)
def connector(ctx, doc):
    """The catalogue's connector made hostile: wrong kind, odd length, or a stand-in of another kind."""
    fname = ctx.part_file_of("connector") or "connector.yaml"
    if fname not in ctx.inp.parts:
        raise Skip("no connector")
    data = mapping(ctx.part(fname))
    r = ctx.rng.random()
    if r < 0.35:
        kind = ctx.rng.choice(["structure", "foot", "servo", "body", "load_cell"])
        data["kind"] = kind
        return f"{fname}: kind <- {kind}"
    if r < 0.7:
        label, value = draw(ctx.rng, HOSTILE_NUMBERS)
        if isinstance(data.get("length"), dict):
            data["length"]["value"] = value
        else:
            data["length"] = {"value": value, "source": "fuzz"}
        return f"{fname}: length <- {label}"
    # the connector renamed away and another part (of another kind) named 'connector'
    data["name"] = "connector_old"
    other = ctx.rng.choice([f for f in ctx.part_files() if f != fname])
    mapping(ctx.part(other))["name"] = "connector"
    return f"{fname} renamed; {other} is now named 'connector'"


@op("body_name", "part")
def body_name(ctx, doc):
    """Rename a body (meshes are named after part and body) and the ports that use it."""
    fname, data = _part_data(ctx)
    bodies, old = _pick_body(ctx, data)
    label, new = rename_to_hostile(ctx, bodies, old)
    _rebody_ports(data, old, new)
    for k in ("sensor", "imu"):
        if isinstance(data.get(k), dict) and data[k].get("body") == old:
            data[k]["body"] = new
    return f"{fname}: bodies.{old} -> {label}"


@op("mesh_collision", "part", weight=0.7)
def mesh_collision(ctx, doc):
    """Two part types whose '<part>_<body>' mesh names coincide ('beam_80' + 'x_main' and
    'beam_80_x' + 'main'), both used by the design."""
    used = [t for t in _design_part_types(ctx.inp.designs[_stem(ctx)]) if t in ctx.inp.part_info
            and ctx.inp.part_info[t]["kind"] in ("structure", "foot")
            and len(ctx.inp.part_info[t]["bodies"]) == 1]
    if len(used) < 2:
        raise Skip("too few single-body parts")
    a, b = ctx.rng.sample(used, 2)
    da, db = mapping(ctx.part(ctx.part_file_of(a))), mapping(ctx.part(ctx.part_file_of(b)))
    new_a = f"{b}_x"
    da["name"] = new_a
    bodies_b = _bodies(db)
    old_body = next(iter(bodies_b))
    body_a = next(iter(_bodies(da)))
    rename_key(bodies_b, old_body, f"x_{body_a}")
    _rebody_ports(db, old_body, f"x_{body_a}")
    _retype_in_design(ctx, a, new_a)
    return f"{a} renamed {new_a} (body {body_a}); {b}'s body {old_body} renamed x_{body_a}"


def _stem(ctx) -> str:
    return ctx.design.name.split(" ", 1)[1]


@op("port_name", "part")
def port_name(ctx, doc):
    fname, data = _part_data(ctx)
    ports = _ports(data)
    old = ctx.rng.choice(list(ports))
    label, _ = rename_to_hostile(ctx, ports, old, HOSTILE_NAMES)
    return f"{fname}: ports.{old} -> {label}"


@op("many_ports", "part", weight=0.5)
def many_ports(ctx, doc):
    fname, data = _part_data(ctx)
    ports = _ports(data)
    first = next(iter(ports.values()))
    n = ctx.rng.choice([9, 100, 5000])
    for k in range(n):
        ports[f"extra_{k}"] = copy.deepcopy(first)
    return f"{fname}: {n} more ports"


@op("many_shapes", "part", weight=0.5)
def many_shapes(ctx, doc):
    fname, data = _part_data(ctx)
    bodies, b = _pick_body(ctx, data)
    try:
        shapes = bodies[b]["geometry"]["shapes"]
        first = shapes[0]
    except (KeyError, IndexError, TypeError):
        raise Skip("odd body") from None
    n = ctx.rng.choice([100, 2000])
    shapes.extend(copy.deepcopy(first) for _ in range(n))
    return f"{fname}: bodies.{b}: {n} more shapes"


@op("description", "part", weight=0.5)
def description(ctx, doc):
    fname, pdoc = _part_doc(ctx)
    label, value = draw(ctx.rng, HOSTILE_VALUES[17:])
    mapping(pdoc)["description"] = value
    return f"{fname}: description <- {label}"


# ----------------------------------------------------------------- text level


def _positions(rng, n: int, k: int) -> list[int]:
    return sorted(rng.randrange(n + 1) for _ in range(k))


@op("truncate", "text", "text", weight=2)
def truncate(ctx, doc):
    b = doc.bytes_for_text(ctx.rng)
    at = ctx.rng.randrange(len(b) + 1)
    doc.raw = b[:at]
    return f"at byte {at} of {len(b)}"


@op("flip_bytes", "text", "text", weight=2)
def flip_bytes(ctx, doc):
    b = bytearray(doc.bytes_for_text(ctx.rng))
    if not b:
        raise Skip("empty")
    at = []
    for _ in range(ctx.rng.randint(1, 8)):
        i = ctx.rng.randrange(len(b))
        b[i] ^= ctx.rng.randrange(1, 256)
        at.append(i)
    doc.raw = bytes(b)
    return "at " + ",".join(map(str, sorted(at)))


INSERT_BYTES = [b"\x00", b"\xff", b"\xfe\xff", b"\x80", b"\t", b"\r", b"\x1b[31m", b"\xef\xbb\xbf",
                b"\xc3", b"\xed\xa0\x80", b"\x0b", b"\x85", b"\xe2\x80\xa8", b"\x7f"]


@op("insert_bytes", "text", "text", weight=2)
def insert_bytes(ctx, doc):
    b = doc.bytes_for_text(ctx.rng)
    out, done, last = [], [], 0
    for i in _positions(ctx.rng, len(b), ctx.rng.randint(1, 4)):
        chunk = ctx.rng.choice(INSERT_BYTES) if ctx.rng.random() < 0.7 else bytes(
            ctx.rng.randrange(256) for _ in range(ctx.rng.randint(1, 8)))
        out += [b[last:i], chunk]
        done.append(f"{chunk!r}@{i}")
        last = i
    out.append(b[last:])
    doc.raw = b"".join(out)
    return ", ".join(done)


YAML_SNIPPETS = [
    "&a ", "*a ", "*undefined ", "!!python/object/apply:os.system ['touch @SANDBOX@/pwned'] ",
    "!!python/name:os.system ", "!!binary aGVsbG8= ", "!!set {a, b} ", "!!omap [a: 1] ",
    "!!timestamp 2001-12-14 ", "2001-12-14 ", "<<: *x\n", "\t", "? [a, b]\n: c\n", "---\n", "...\n",
    "%YAML 1.1\n---\n", "%TAG ! tag:evil,2000:\n---\n", "!!float ", "!local ", "{", "}", "[", "]",
    ": ", "- ", "|\n", ">-\n", "'", '"', "# ", "&r [*r] ", "!!int ", "!!str ", "0x1F ", "0o17 ",
    "1_000 ", ".inf ", ".nan ", "=", "~ ", "null ", "yes ", "on ", "? ", "!!merge ", "<< ",
]


@op("insert_yaml", "text", "text", weight=3)
def insert_yaml(ctx, doc):
    text = doc.bytes_for_text(ctx.rng).decode("utf-8", "surrogateescape")
    snippet = ctx.rng.choice(YAML_SNIPPETS)
    lines = text.split("\n")
    i = ctx.rng.randrange(len(lines))
    line = lines[i]
    if ctx.rng.random() < 0.5:  # after the key of a line, where a value starts
        colon = line.find(": ")
        at = colon + 2 if colon >= 0 else ctx.rng.randrange(len(line) + 1)
    else:
        at = ctx.rng.randrange(len(line) + 1)
    lines[i] = line[:at] + snippet + line[at:]
    doc.raw = "\n".join(lines).encode("utf-8", "surrogateescape")
    return f"{snippet!r} at line {i + 1} col {at + 1}"


@op("merge_keys", "text", "text", weight=0.7)
def merge_keys(ctx, doc):
    """YAML merge keys, anchors and aliases used at the top level."""
    text = doc.bytes_for_text(ctx.rng).decode("utf-8", "surrogateescape")
    snippet = ctx.rng.choice([
        "\nextra: &x {a: 1}\nmore:\n  <<: *x\n",
        "\nbase: &b\n  name: x\nover:\n  <<: [*b, *b]\n",
        "\n<<: {name: merged}\n",
        "\nself: &s [1, *s]\n",
        "\nalias_of_nothing: *nothing\n",
    ])
    doc.raw = (text + snippet).encode("utf-8", "surrogateescape")
    return repr(snippet.strip())


@op("alias_bomb", "text", "text", weight=0.6)
def alias_bomb(ctx, doc):
    """The billion laughs: 9 levels of 9 aliases, appended as one top-level key."""
    levels, width = 9, 9
    lines = ["bomb:", "  l0: &a0 [" + ", ".join(["lol"] * width) + "]"]
    for k in range(1, levels):
        lines.append(f"  l{k}: &a{k} [" + ", ".join([f"*a{k - 1}"] * width) + "]")
    text = doc.bytes_for_text(ctx.rng).rstrip(b"\n") + b"\n" + "\n".join(lines).encode() + b"\n"
    doc.raw = text
    return f"{levels} levels of {width}"


@op("deep_nesting", "text", "text", weight=1)
def deep_nesting(ctx, doc):
    depth = ctx.rng.choice([1000, 5000, 5000, 50_000])
    style = ctx.rng.choice(["open", "balanced", "maps", "block"])
    if style == "open":
        body = "[" * depth
    elif style == "balanced":
        body = "[" * depth + "]" * depth
    elif style == "maps":
        body = "{a: " * depth + "1" + "}" * depth
    else:
        depth = min(depth, 2000)
        body = "\n" + "".join("  " * (k + 1) + "- \n" for k in range(depth))
    b = doc.bytes_for_text(ctx.rng)
    if ctx.rng.random() < 0.5:
        doc.raw = b.rstrip(b"\n") + b"\ndeep: " + body.encode() + b"\n"
    else:
        doc.raw = body.encode()
    return f"{style} x{depth}"


@op("non_utf8", "text", "text", weight=1)
def non_utf8(ctx, doc):
    text = doc.bytes_for_text(ctx.rng).decode("utf-8", "surrogateescape")
    r = ctx.rng.random()
    if r < 0.4:  # latin-1 text with an accented character in a comment or value
        i = ctx.rng.randrange(len(text) + 1)
        doc.raw = (text[:i] + "é" + text[i:]).encode("latin-1", "replace")
        return f"latin-1 with e-acute at char {i}"
    if r < 0.7:
        doc.raw = b"\xff\xfe\xfd" + text.encode("utf-8", "surrogateescape")
        return "leading 0xff 0xfe 0xfd"
    i = ctx.rng.randrange(len(text) + 1)
    doc.raw = (text[:i] + "‘quoted’" + text[i:]).encode("cp1252", "replace")
    return f"cp1252 quotes at char {i}"


@op("utf16", "text", "text", weight=0.7)
def utf16(ctx, doc):
    text = doc.bytes_for_text(ctx.rng).decode("utf-8", "replace")
    enc = ctx.rng.choice(["utf-16", "utf-16-le", "utf-16-be", "utf-32"])
    doc.raw = text.encode(enc)
    return enc


@op("bom_crlf", "text", "text", weight=0.7)
def bom_crlf(ctx, doc):
    """Harmless variants (BOM, CRLF, trailing spaces): the design should still compile."""
    b = doc.bytes_for_text(ctx.rng)
    r = ctx.rng.choice(["bom", "crlf", "cr", "bom+crlf", "trailing-space"])
    if "bom" in r:
        b = b"\xef\xbb\xbf" + b
    if "crlf" in r:
        b = b.replace(b"\n", b"\r\n")
    if r == "cr":
        b = b.replace(b"\n", b"\r")
    if r == "trailing-space":
        b = b.replace(b"\n", b"   \n")
    doc.raw = b
    return r


@op("line_edit", "text", "text", weight=2)
def line_edit(ctx, doc):
    lines = doc.bytes_for_text(ctx.rng).split(b"\n")
    i = ctx.rng.randrange(len(lines))
    what = ctx.rng.choice(["duplicate", "delete", "swap", "indent", "dedent"])
    if what == "duplicate":
        lines.insert(i, lines[i])
    elif what == "delete":
        del lines[i]
    elif what == "swap":
        j = ctx.rng.randrange(len(lines))
        lines[i], lines[j] = lines[j], lines[i]
        what += f" with {j + 1}"
    elif what == "indent":
        lines[i] = b" " * ctx.rng.randint(1, 3) + lines[i]
    else:
        lines[i] = lines[i][ctx.rng.randint(1, 3):]
    doc.raw = b"\n".join(lines)
    return f"{what} line {i + 1}"


WHOLE = [b"", b"   \n\n", b"# only a comment\n", b"null\n", b"~\n", b"[]\n", b"42\n", b"---\n---\n",
         b"name: x\n---\nname: y\n", b"'just a string'\n", b"!!binary aGVsbG8=\n", b"{}\n",
         b"name: [unclosed\n", b"\x00", b"- a\n- b\n", b"? a\n", b"&a a\n"]


@op("whole_file", "text", "text", weight=1)
def whole_file(ctx, doc):
    doc.raw = ctx.rng.choice(WHOLE)
    return repr(doc.raw)


@op("long_line", "text", "text", weight=0.5)
def long_line(ctx, doc):
    n = ctx.rng.choice([50_000, 1_000_000])
    b = doc.bytes_for_text(ctx.rng)
    where = ctx.rng.choice(["comment", "key", "value"])
    extra = {"comment": b"# " + b"x" * n, "key": b"k" * n + b": 1",
             "value": b"long_value: " + b"v" * n}[where]
    doc.raw = b.rstrip(b"\n") + b"\n" + extra + b"\n"
    return f"a {where} of {n} chars"


# ----------------------------------------------------------------- catalogue folder


# operators that add one fixed entry: (name, weight, (kind, file name, argument), what it did)
FIXED_ENTRIES = [
    ("fifo", 0.4, ("fifo", "x.yaml", ""), "x.yaml is a FIFO"),
    ("symlink_dev_zero", 0.4, ("symlink", "y.yaml", "/dev/zero"), "y.yaml -> /dev/zero"),
    ("dir_yaml", 0.7, ("dir", "z.yaml", ""), "z.yaml is a directory"),
]


def _fixed_entry_op(name: str, weight: float, entry: tuple, said: str) -> None:
    """Register operator ``name``, which adds ``entry`` to the catalogue folder."""
    def add_entry(ctx, doc):
        ctx.special.append(entry)
        return said
    op(name, "folder", "folder", weight)(add_entry)


for _fixed in FIXED_ENTRIES:
    _fixed_entry_op(*_fixed)


@op("dangling_symlink", "folder", "folder", weight=0.5)
def dangling_symlink(ctx, doc):
    if ctx.rng.random() < 0.5:
        ctx.special.append(("symlink", "w.yaml", "does-not-exist.yaml"))
        return "w.yaml -> does-not-exist.yaml"
    ctx.special.append(("symlink", "loop.yaml", "loop.yaml"))
    return "loop.yaml -> loop.yaml"


@op("odd_file", "folder", "folder", weight=1)
def odd_file(ctx, doc):
    """A part file under an odd name: empty, a copy of another part, with a newline in its name..."""
    name = ctx.rng.choice(["empty.yaml", "copy.yaml", "new\nline.yaml", "ünï.yaml", "a:1:2.yaml",
                           "-x.yaml", ".hidden.yaml", " .yaml", "UPPER.YAML", "x.yml", "x.yaml.bak"])
    content = ctx.rng.choice(["empty", "copy", "garbage"])
    if content == "empty":
        data = b""
    elif content == "copy":
        data = ctx.inp.parts[ctx.rng.choice(sorted(ctx.inp.parts))].encode()
    else:
        data = b"\xff\x00garbage: [\n"
    ctx.special.append(("file", name, data))
    return f"{name!r} holds {content}"


@op("delete_file", "folder", "folder", weight=1)
def delete_file(ctx, doc):
    r = ctx.rng.random()
    if r < 0.15:
        for f in sorted(ctx.inp.parts):
            ctx.part(f).deleted = True
        return "every part file deleted"
    if r < 0.35:
        f = ctx.part_file_of("connector") or "connector.yaml"
    else:
        f = ctx.rng.choice(sorted(ctx.inp.parts))
    ctx.part(f).deleted = True
    return f"{f} deleted"


@op("catalogue_path", "folder", "folder", weight=0.3)
def catalogue_path(ctx, doc):
    ctx.catalogue = ctx.rng.choice(["missing", "file"])
    return {"missing": "--catalogue names a folder that does not exist",
            "file": "--catalogue names a file"}[ctx.catalogue]


# --------------------------------------------------------------------------- the output folder
# (issue 32: a forged manifest deleted a user's file, and so did a file named as modkit names its own)

USERS_FILES = ["thesis.tex", "notes.txt", "report.md", "maps.json", "quadruped.urdf", "meshes",
               ".modkit-tmp-draft.md", ".modkit-lock", ".modkit-tmp-ab12_xyz.png", "modkit-manifest.jsonx"]


def _users_files(ctx) -> str:
    names = ctx.rng.sample(USERS_FILES, ctx.rng.choice([1, 2, 3]))
    ctx.output += [(n, f"{n}: the user's, {ctx.rng.random()}\n".encode()) for n in names]
    ctx.force = ctx.rng.random() < 0.5
    return ", ".join(names) + (" with --force" if ctx.force else "")


@op("users_files", "output", "folder", weight=1.5)
def users_files(ctx, doc):
    """The output folder holds files of the user's (some named as modkit names its own)."""
    return _users_files(ctx)


@op("forged_manifest", "output", "folder", weight=1.5)
def forged_manifest(ctx, doc):
    """A user's files and a manifest that lists them with their true size and hash (format 1),
    or with an inode and time made up too (format 2)."""
    said = _users_files(ctx)
    ctx.forge = ctx.rng.choice(["1", "2"])
    return f"{said}, listed by a forged modkit-manifest/{ctx.forge}"


@op("near_miss_names", "design", weight=0.7)
def near_miss_names(ctx, doc):
    """Hundreds of long part names and connections to names a letter away from them (a 63 kB
    design took a minute to refuse)."""
    data = mapping(doc)
    parts = data.get("parts")
    if not isinstance(parts, dict):
        raise Skip("no parts")
    n, refs = ctx.rng.choice([50, 200, 390]), ctx.rng.choice([50, 250, 1000])
    names = ["p" + "".join(ctx.rng.choice("abcdefghijklmnopqrstuvwxyz") for _ in range(59)) for _ in range(n)]
    for name in names:
        parts[name] = "hub"
    conns = data.setdefault("connections", [])
    if not isinstance(conns, list):
        raise Skip("odd connections")
    for i in range(refs):
        a, b = names[i % n], names[(7 * i + 3) % n]
        conns.append({"from": f"{a[:-1]}x.px", "to": f"{b[:-2]}yz.nx"})
    return f"{n} hubs of 60-character names, {refs} connections to near misses"


# --------------------------------------------------------------------------- cases


def _weighted(rng, ops: list[Op]) -> Op:
    total = sum(o.weight for o in ops)
    x = rng.random() * total
    for o in ops:
        x -= o.weight
        if x < 0:
            return o
    return ops[-1]


@lru_cache(maxsize=64)
def _design_part_types(text: str) -> tuple[str, ...]:
    try:
        data = _parsed(text)
        return tuple(sorted({v for _, m in parts_maps(data) for v in m.values() if isinstance(v, str)}))
    except Exception:
        return ()


def make_mutant(seed: int, case: int, source: str | Path = REPO) -> Mutant:
    rng = random.Random(case_seed(seed, case))
    inp = inputs(str(source))
    design = rng.choice(sorted(inp.designs))
    mode = "design" if rng.random() < DESIGN_SHARE else "catalogue"
    if mode == "design" and inp.families and rng.random() < FAMILY_SHARE:
        design = rng.choice(sorted(inp.families))
    used = [inp.part_info[t]["file"] for t in
            _design_part_types(inp.designs.get(design) or inp.families[design]) if t in inp.part_info]
    files = sorted(inp.parts)
    focus_part = rng.choice(used) if used and rng.random() < 0.8 else rng.choice(files)
    ctx = Ctx(rng, inp, design, focus_part)
    if mode == "design":
        pool = [o for o in REGISTRY.values() if o.target in ("design", "any", "text", "output")]
        if design in inp.families:
            pool = [replace(o, weight=o.weight * FAMILY_BOOST) if o.name in FAMILY_OPS else o for o in pool]
        doc = ctx.design
        focus = "design"
    else:
        pool = [o for o in REGISTRY.values() if o.target in ("part", "any", "text", "folder", "output")]
        doc = ctx.part(focus_part)
        focus = f"part:{focus_part}"
    n = rng.choices([1, 2, 3], weights=[0.6, 0.25, 0.15])[0]
    chosen = sorted((_weighted(rng, pool) for _ in range(n)), key=lambda o: o.level)
    applied = []
    for o in chosen:
        for _attempt in range(12):
            try:
                detail = o.fn(ctx, doc)
                applied.append(f"{o.name}({detail})")
                break
            except Skip:
                # draw a replacement of the same level, so the order stays structural-text-folder
                o = _weighted(rng, [p for p in pool if p.level == o.level])
    if not applied:
        applied.append("identity(no operator applied)")
    arg_style = rng.choice(["abs", "rel"])
    parts = {}
    for fname, pdoc in ctx.parts.items():
        if pdoc.deleted:
            parts[fname] = None
        elif pdoc.dirty or pdoc.raw is not None:
            parts[fname] = pdoc.render(rng)
    return Mutant(case=case, seed=seed, design=design, design_bytes=ctx.design.render(rng),
                  settings=list(ctx.settings), parts=parts, special=list(ctx.special),
                  catalogue=ctx.catalogue, arg_style=arg_style, focus=focus, ops=applied,
                  output=list(ctx.output), forge=ctx.forge, force=ctx.force)


def list_operators() -> str:
    rows = []
    for o in sorted(REGISTRY.values(), key=lambda o: (o.level, o.target, o.name)):
        doc = (o.fn.__doc__ or "").strip().split("\n")[0]
        rows.append(f"{o.name:20} {['structural', 'text', 'folder'][o.level]:10} {o.target:7} "
                    f"w={o.weight:<4} {doc}")
    return "\n".join(rows)
