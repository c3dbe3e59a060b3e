"""Content digests of domain objects: the same structure gives the same digest, in any process.

A design or a catalogue is a tree of frozen dataclasses. :func:`digest` hashes what their
equality compares (fields with ``compare=False``, such as where in a file something was
written, are left out), so two designs that differ only in their files' layout or comments
have one digest, and a compiled model can be kept under it (:mod:`modkit.runs.worker`).
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
from enum import Enum
from pathlib import PurePath


def canonical(value):
    """``value`` as plain JSON data: a dataclass as its compared fields by name, an enum as its
    value, a mapping with sorted keys, a float by its shortest exact repr, arrays as lists."""
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return {"__type__": type(value).__name__,
                **{f.name: canonical(getattr(value, f.name))
                   for f in dataclasses.fields(value) if f.compare}}
    if isinstance(value, Enum):
        return canonical(value.value)
    if isinstance(value, dict):
        return {str(k): canonical(v) for k, v in sorted(value.items(), key=lambda kv: str(kv[0]))}
    if isinstance(value, (list, tuple, frozenset, set)):
        items = [canonical(v) for v in value]
        return sorted(items, key=json.dumps) if isinstance(value, (set, frozenset)) else items
    if isinstance(value, float):
        return repr(value)
    if isinstance(value, (str, int, bool)) or value is None:
        return value
    if isinstance(value, PurePath):
        return str(value)
    if hasattr(value, "tolist"):  # a numpy array or scalar
        return canonical(value.tolist())
    raise TypeError(f"no canonical form for a {type(value).__name__}")


def digest(*values) -> str:
    """The SHA-256 (hex) of the canonical form of ``values``."""
    text = json.dumps([canonical(v) for v in values], sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode("utf-8")).hexdigest()
