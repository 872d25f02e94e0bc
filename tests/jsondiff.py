"""A readable difference of two JSON documents, for assertion messages."""


def json_diff(a, b, path="", limit=300):
    """Paths where ``a`` and ``b`` differ, with both values (truncated)."""
    if isinstance(a, dict) and isinstance(b, dict):
        return [d for k in sorted(set(a) | set(b)) for d in json_diff(a.get(k), b.get(k), f"{path}.{k}", limit)]
    if isinstance(a, list) and isinstance(b, list) and len(a) == len(b):
        return [d for i, (x, y) in enumerate(zip(a, b)) for d in json_diff(x, y, f"{path}[{i}]", limit)]
    return [] if a == b else [f"{path}: {a!r} != {b!r}"[:limit]]
