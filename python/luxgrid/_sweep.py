"""luxgrid.sweep: the CLI sweep's cartesian product in Python, in-process or on a Dask cluster.

Variants are grouped by geometry (Scene.geometry_key: everything but luminaire poses and
fluxes). One Engine serves a whole group, in this process or in each Dask worker process,
which keeps its engines between tasks, so a pose sweep builds its kernels once per worker.
"""
from __future__ import annotations

import atexit
import copy
import itertools
import json
import os
from typing import Any, Dict, List, Optional, Sequence

from ._luxgrid import Engine, InputError, PhotometryCache, Scene

_SUMMARY_COLUMNS = [
    ("workplane.mean_lux", ("workplane", "mean_lux")),
    ("workplane.min_lux", ("workplane", "min_lux")),
    ("workplane.max_lux", ("workplane", "max_lux")),
    ("workplane.uniformity_u0", ("workplane", "uniformity_u0")),
    ("workplane.diversity_ud", ("workplane", "diversity_ud")),
    ("utilance", ("utilance",)),
]

# Per process: geometry key -> Engine, and the photometric files read so far (each is read once
# per process, as in the CLI sweep). Dask workers are processes that live across tasks.
_ENGINES: Dict[str, Engine] = {}
_PHOTOMETRY = PhotometryCache()
# Engines hold OpenCL contexts: release them before the interpreter tears the module down.
atexit.register(_ENGINES.clear)


def _pointer_tokens(pointer: str) -> List[str]:
    if not pointer.startswith("/"):
        raise InputError(f"{pointer}: a JSON pointer starts with '/'")
    return [t.replace("~1", "/").replace("~0", "~") for t in pointer[1:].split("/")]


def _parent(doc: Any, pointer: str, what: str):
    """The node that holds the pointer's last token, and that token."""
    tokens = _pointer_tokens(pointer)
    node = doc
    for t in tokens[:-1]:
        try:
            node = node[int(t)] if isinstance(node, list) else node[t]
        except (KeyError, IndexError, ValueError, TypeError):
            raise InputError(f"{what}{pointer}: {t} is not in the scene") from None
    return node, tokens[-1]


def _set(doc: Any, pointer: str, value: Any) -> None:
    node, last = _parent(doc, pointer, "")
    if isinstance(node, list):
        try:
            node[int(last)] = value
        except (IndexError, ValueError):
            raise InputError(f"{pointer}: {last} is not an index of the array") from None
    elif isinstance(node, dict):
        node[last] = value
    else:
        raise InputError(f"{pointer}: the parent is not an object or an array")


def _check_pointer(doc: Any, pointer: str) -> None:
    _parent(doc, pointer, "--set ")


def _run_batch(base_dir: str, file_name: str, variants: List[Dict[str, Any]],
               photometry: Optional[PhotometryCache] = None) -> List[Dict[str, Any]]:
    """Runs variants in order; each is {"variant", "set", "doc"}; returns CLI-style lines.
    Photometric files come from `photometry`, else from this process's cache (Dask workers)."""
    cache = _PHOTOMETRY if photometry is None else photometry
    lines = []
    for v in variants:
        line: Dict[str, Any] = {"variant": v["variant"], "set": v["set"]}
        try:
            scene = Scene.from_dict(v["doc"], base_dir, file_name, cache)
            key = scene.geometry_key()
            engine = _ENGINES.get(key)
            if engine is None:
                engine = Engine(scene)
                _ENGINES.clear()  # one geometry at a time per process: engines hold device memory
                _ENGINES[key] = engine
            else:
                engine.update_from(scene)
            line["summary"] = engine.compute().summary
        except InputError as e:
            line["error"] = str(e)
        lines.append(line)
    return lines


def _row(line: Dict[str, Any], pointers: Sequence[str]) -> Dict[str, Any]:
    row: Dict[str, Any] = {p: line["set"].get(p) for p in pointers}
    summary = line.get("summary")
    for name, path in _SUMMARY_COLUMNS:
        value = summary
        for k in path:
            value = value.get(k) if isinstance(value, dict) else None
        row[name] = value
    if summary:
        for area, figures in summary.get("areas", {}).items():
            for k, v in figures.items():
                if not isinstance(v, (dict, list)):
                    row[f"areas.{area}.{k}"] = v
        for name, obs in summary.get("observers", {}).items():
            row[f"observers.{name}.UGR"] = obs.get("UGR")
    row["error"] = line.get("error")
    return row


def sweep(scene, grid: Dict[str, Sequence[Any]], client: Optional[Any] = None):
    """The cartesian product of `grid` ({pointer: [values]}, the first key varying slowest) over
    `scene` (a path, a Scene or a dict). Returns a pandas DataFrame, one row per variant: a
    column per pointer, the working-plane figures, utilance and `error` (None when it ran).
    With a dask.distributed Client, variants are batched per geometry and run on its workers."""
    import pandas as pd

    if isinstance(scene, (str, os.PathLike)):
        with open(scene, "r", encoding="utf-8") as f:
            base = json.load(f)
        base_dir, file_name = os.path.dirname(os.path.abspath(scene)), os.fspath(scene)
    elif isinstance(scene, Scene):
        base, base_dir, file_name = scene.to_dict(), os.getcwd(), scene.name
    else:
        base, base_dir, file_name = copy.deepcopy(dict(scene)), os.getcwd(), "<dict>"
    pointers = list(grid)
    for p in pointers:
        _check_pointer(base, p)
        if len(list(grid[p])) == 0:
            raise InputError(f"--set {p}: no values")

    variants = []
    for i, values in enumerate(itertools.product(*(list(grid[p]) for p in pointers))):
        doc = copy.deepcopy(base)
        chosen = dict(zip(pointers, values))
        try:
            for p, v in chosen.items():
                _set(doc, p, v)
        except InputError as e:
            variants.append({"variant": i, "set": chosen, "doc": None, "error": str(e)})
            continue
        variants.append({"variant": i, "set": chosen, "doc": doc})

    # Batches of consecutive variants of one geometry (a pose sweep is one batch per worker).
    good = [v for v in variants if v["doc"] is not None]
    lines = {v["variant"]: {"variant": v["variant"], "set": v["set"], "error": v["error"]}
             for v in variants if v["doc"] is None}
    photometry = PhotometryCache()  # this sweep's: each file read once here
    if client is None:
        for line in _run_batch(base_dir, file_name, good, photometry):
            lines[line["variant"]] = line
    else:
        workers = max(1, len(client.scheduler_info().get("workers", {})))
        keys = []
        for v in good:
            try:
                keys.append(Scene.from_dict(v["doc"], base_dir, file_name, photometry).geometry_key())
            except InputError:
                keys.append("invalid")  # reported by the worker, in the variant's line
        groups: Dict[str, List[Dict[str, Any]]] = {}
        for v, k in zip(good, keys):
            groups.setdefault(k, []).append(v)
        batches = []
        for members in groups.values():
            size = max(1, -(-len(members) // workers))
            batches += [members[j:j + size] for j in range(0, len(members), size)]
        futures = client.map(_run_batch, [base_dir] * len(batches), [file_name] * len(batches), batches, pure=False)
        for batch in client.gather(futures):
            for line in batch:
                lines[line["variant"]] = line
    return pd.DataFrame([_row(lines[i], pointers) for i in range(len(variants))])
