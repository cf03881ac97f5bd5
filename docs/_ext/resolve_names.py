"""Resolve a docstring's short Python names the way Python itself would.

The package's docstrings name objects as the module they are in sees them:
``:func:`propagate``` in ``landlab_subsidence/engine/__init__.py`` is the
``propagate`` that module imports from ``engine.migration``. Sphinx looks
such a name up only in the current module and class, where autodoc does not
document re-exports (every object is documented once, where it is defined).
For a reference Sphinx could not resolve, this looks the name up in the
namespace of the module (and class) the reference is written in, takes the
object found there to the module and name it is defined under, and links to
that if it is documented. A name found nowhere stays unresolved, so nitpicky
mode still reports it.
"""

from __future__ import annotations

import importlib
import inspect

from sphinx.ext.intersphinx import missing_reference as intersphinx_missing_reference


def _walk(start, parts):
    """Follow ``parts`` from ``start``; return the name it is defined under.

    The name is that of the last class, function or module on the way, as
    Python defines it, followed by the parts after it (an attribute of a
    class, such as a dataclass field, is named after its class).
    """
    obj, owner, rest = start, None, []
    for i, part in enumerate(parts):
        if inspect.ismodule(obj) or inspect.isclass(obj) or callable(obj):
            owner, rest = obj, []
        found = getattr(obj, part, _MISSING)
        if found is _MISSING:
            fields = getattr(obj, "__dataclass_fields__", {})
            if inspect.isclass(obj) and part in fields and i == len(parts) - 1:
                return f"{_name(obj)}.{part}"
            return None
        rest.append(part)
        obj = found
    if inspect.ismodule(obj) or inspect.isclass(obj) or inspect.isroutine(obj):
        name = _name(obj)
        if name:
            return name
    return ".".join([_name(owner), *rest]) if owner is not None else None


def _name(obj) -> str | None:
    if inspect.ismodule(obj):
        return obj.__name__
    owner, qualname = (
        getattr(obj, "__module__", None),
        getattr(obj, "__qualname__", None),
    )
    return f"{owner}.{qualname}" if owner and qualname else None


_MISSING = object()


def _candidates(modname: str | None, classname: str | None, target: str):
    """Where ``target``, written in ``modname`` (class ``classname``), may live."""
    parts = target.split(".")
    scopes = []
    if modname:
        try:
            module = importlib.import_module(modname)
        except ImportError:
            module = None
        if module is not None:
            if classname:
                owner = _walk_object(module, classname.split("."))
                if owner is not None:
                    scopes.append(owner)
            scopes.append(module)
    found = [_walk(scope, parts) for scope in scopes]
    # an absolute name: the longest importable prefix, then attributes
    for i in range(len(parts), 0, -1):
        try:
            module = importlib.import_module(".".join(parts[:i]))
        except ImportError:
            continue
        found.append(_walk(module, parts[i:]) if parts[i:] else module.__name__)
        break
    return [name for name in found if name]


def _walk_object(start, parts):
    obj = start
    for part in parts:
        obj = getattr(obj, part, None)
        if obj is None:
            return None
    return obj


def missing_reference(app, env, node, contnode):
    if node.get("refdomain") != "py":
        return None
    target = node["reftarget"].lstrip(".~")
    domain = env.get_domain("py")
    for name in _candidates(node.get("py:module"), node.get("py:class"), target):
        owner = name.rpartition(".")[0]
        if name not in domain.objects and domain.objects.get(owner, (0, 0, 0))[2] in (
            "class",
            "exception",
        ):
            # an attribute its class describes in its Attributes section
            name = owner
        if name in domain.objects:
            return domain.resolve_xref(
                env, node["refdoc"], app.builder, "obj", name, node, contnode
            )
        # another project's object (a grid, an array...): ask its inventory
        # under the name it is defined as
        moved = node.deepcopy()
        moved["reftarget"] = name
        found = intersphinx_missing_reference(app, env, moved, contnode)
        if found is not None:
            return found
    # A name the module does not import (a docstring naming a class of the
    # package it only mentions, a constant imported from elsewhere): link it
    # if exactly one object of the role's kind has that name, as Sphinx does
    # for a name written with a leading dot.
    kinds = domain.objtypes_for_role(node["reftype"]) or []
    matches = [
        name
        for name, entry in domain.objects.items()
        if name.endswith("." + target) and entry.objtype in kinds
    ]
    if not matches and node["reftype"] == "data":
        # a constant imported from another module: the one documented
        # constant of that name holding the very same value
        value = _value(target, node.get("py:module"))
        last = target.rpartition(".")[2]
        matches = [
            name
            for name, entry in domain.objects.items()
            if entry.objtype == "data"
            and name.rpartition(".")[2] == last
            and value is not _MISSING
            and _value(name, None) is value
        ]
    if len(matches) == 1:
        return domain.resolve_xref(
            env, node["refdoc"], app.builder, "obj", matches[0], node, contnode
        )
    return None


def _value(target: str, modname: str | None):
    """The value ``target`` names, absolute or in module ``modname``."""
    parts = target.split(".")
    for i in range(len(parts) - 1, 0, -1):
        try:
            module = importlib.import_module(".".join(parts[:i]))
        except ImportError:
            continue
        found = _walk_object(module, parts[i:])
        if found is not None:
            return found
    if modname:
        try:
            found = _walk_object(importlib.import_module(modname), parts)
        except ImportError:
            found = None
        if found is not None:
            return found
    return _MISSING


def setup(app):
    app.connect("missing-reference", missing_reference)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
