"""The one TOML writer of planetherm (:mod:`tomli_w`): a case as used, and the ``init`` template.

:func:`case_document` turns a :class:`planetherm.case.Case` into plain tables in SI field names
(the names :func:`planetherm.case.load_case` accepts besides the edge-unit ones), so the text
loads back to an equal case: floats are written with ``repr`` (exact), tuples as arrays.
"""
from __future__ import annotations

import dataclasses

__all__ = ["case_document", "dumps"]


def _plain(v):
    if isinstance(v, tuple):
        return [_plain(x) for x in v]
    if hasattr(v, "tolist") and not isinstance(v, list):  # numpy scalar
        return v.tolist()
    return v


def case_document(case) -> dict:
    """``{"title": ..., section: {field: value}}`` of a case, every section a dataclass field.

    Fields whose value is None are left out (TOML has no null); ``load_case`` gives them their
    default, which is None for every optional field.
    """
    doc, tables = {}, {}
    for f in dataclasses.fields(case):
        v = getattr(case, f.name)
        if dataclasses.is_dataclass(v):
            tables[f.name] = {g.name: _plain(getattr(v, g.name)) for g in dataclasses.fields(v)
                              if getattr(v, g.name) is not None}
        elif v is not None:
            doc[f.name] = _plain(v)
    doc.update(tables)  # scalars first: a TOML key after a [table] would belong to it
    return doc


def dumps(doc: dict, header: str | None = None) -> str:
    """TOML text of ``doc`` with ``header`` (one or more lines) as comments on top."""
    import tomli_w

    text = tomli_w.dumps(doc)
    if header:
        text = "".join(f"# {line}\n" for line in header.splitlines()) + "\n" + text
    return text
