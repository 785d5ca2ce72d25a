"""Writes a dict as TOML text, for Study.from_dict (Python's tomllib only reads TOML)."""
import json
import math


def _key(name):
    name = str(name)
    if name and all(c.isalnum() or c in "_-" for c in name):
        return name
    return json.dumps(name)


def value(v):
    """One TOML value: bool, int, float (inf and nan too), str, list, or an inline table."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, str):
        return json.dumps(v)  # a JSON string is a TOML basic string
    if isinstance(v, dict):
        return "{ " + ", ".join(f"{_key(k)} = {value(x)}" for k, x in v.items()) + " }"
    if hasattr(v, "tolist"):  # numpy arrays and scalars
        return value(v.tolist())
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(value(x) for x in v) + "]"
    raise TypeError(f"cannot write {type(v).__name__} {v!r} as a TOML value")


def _is_table_array(v):
    return isinstance(v, (list, tuple)) and len(v) > 0 and all(isinstance(x, dict) for x in v)


def dumps(tree, prefix=()):
    """The TOML text of `tree`: plain values first, then sub-tables ([a.b]) and arrays of tables ([[compare]])."""
    lines = []
    tables = []
    for k, v in tree.items():
        if isinstance(v, dict):
            tables.append((k, v, False))
        elif _is_table_array(v):
            tables.append((k, v, True))
        else:
            lines.append(f"{_key(k)} = {value(v)}")
    out = "\n".join(lines) + ("\n" if lines else "")
    for k, v, is_array in tables:
        path = ".".join(_key(p) for p in (*prefix, k))
        if is_array:
            for item in v:
                out += f"\n[[{path}]]\n" + dumps(item, (*prefix, k))
        else:
            scalars = {a: b for a, b in v.items() if not isinstance(b, dict) and not _is_table_array(b)}
            if scalars or not v:
                out += f"\n[{path}]\n"
            out += dumps(v, (*prefix, k)).lstrip("\n") if scalars or not v else dumps(v, (*prefix, k))
    return out
