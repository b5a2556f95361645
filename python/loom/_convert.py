"""Between Loom's JSON documents and Python data with numpy arrays."""

import json
import numbers

import numpy as np


def _is_number(x):
    return isinstance(x, numbers.Number) and not isinstance(x, bool)


def _numeric_array(values):
    """values as an array if it is a non-empty rectangular nest of numbers, else None."""
    if not values:
        return None
    if all(_is_number(v) for v in values):
        kind = np.int64 if all(isinstance(v, int) for v in values) else np.float64
        return np.array(values, dtype=kind)
    if all(isinstance(v, list) for v in values):
        rows = [_numeric_array(v) for v in values]
        if all(r is not None for r in rows) and len({r.shape for r in rows}) == 1:
            return np.stack(rows)
    return None


def with_arrays(doc):
    """doc with every non-empty list of numbers (or rectangular nest of them) a numpy
    array: float64, or int64 where every entry is an integer."""
    if isinstance(doc, dict):
        return {k: with_arrays(v) for k, v in doc.items()}
    if isinstance(doc, list):
        array = _numeric_array(doc)
        return array if array is not None else [with_arrays(v) for v in doc]
    return doc


def read_document(path):
    with open(path, encoding="utf-8") as f:
        return with_arrays(json.load(f))


def plain(x):
    """x with numpy arrays and scalars as lists and numbers (for json)."""
    if isinstance(x, np.ndarray):
        return x.tolist()
    if isinstance(x, np.generic):
        return x.item()
    if isinstance(x, dict):
        return {k: plain(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [plain(v) for v in x]
    return x


def write_document(doc, path):
    """doc (arrays allowed) as a JSON file."""
    with open(path, "w", encoding="utf-8") as f:
        json.dump(plain(doc), f)
