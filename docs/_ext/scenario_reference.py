"""The scenario-file reference, generated from the schema's pydantic models.

``landlab_subsidence.scenario.schema`` declares every table of a scenario
file as a pydantic model: its keys, their types, defaults and bounds. The
``scenario-reference`` directive walks those models from the top-level one
(``_Scenario``) and writes a section per table with a row per key, so the
reference cannot drift from what :func:`~landlab_subsidence.scenario.load_scenario`
accepts. What a value must be beyond its type (a positive thickness, an end
after the start) is checked by the constructors the tables feed, and their
own documentation (the API reference) says it.

:func:`tables` and :func:`describe` are plain functions, so that
``tests/tools`` can run them without Sphinx.
"""

from __future__ import annotations

import inspect
import types
import typing

import annotated_types
from pydantic import BaseModel

from landlab_subsidence.scenario import schema

#: Written under the table's heading: what each table is for. The keys, types
#: and defaults come from the models; only these sentences are written here.
PURPOSE = {
    "": "The top level of the file: its title and its tables.",
    "grid": "The raster of a synthetic topography (a DEM brings its own grid).",
    "topography": "The initial land surface, one ``kind`` of it.",
    "subsidence": "The parameters of ``FiniteCellSubsidence``.",
    "time": "The time step and how many steps (or when to end).",
    "seams.NAME": "A seam that sources mine, named ``NAME``.",
    "sources.NAME": "A void source, one ``type`` of it, named ``NAME``.",
    "cover": "The granular cover of a tectonic scenario.",
    "processes": "The Landlab processes run after the subsidence at every step.",
    "output": "What the run writes, and where.",
}


def _constraint(meta) -> str | None:
    for attr, sign in (("gt", ">"), ("ge", ">="), ("lt", "<"), ("le", "<=")):
        value = getattr(meta, attr, None)
        if value is not None and isinstance(
            meta, getattr(annotated_types, attr.title())
        ):
            return (
                f"{sign} {value:g}" if isinstance(value, float) else f"{sign} {value}"
            )
    if isinstance(meta, annotated_types.Len) and meta.min_length == meta.max_length:
        return f"{meta.min_length} long"
    if isinstance(meta, annotated_types.MinLen):
        return f"at least {meta.min_length} long"
    if isinstance(meta, annotated_types.MaxLen):
        return f"at most {meta.max_length} long"
    return None


def describe(annotation, metadata=()) -> str:
    """Say in words what a key's annotation accepts.

    Parameters
    ----------
    annotation : type
        A field's annotation (``Annotated``, unions, ``Literal``, ``list``,
        ``dict`` and models nest).
    metadata : sequence, optional
        The field's own constraints (pydantic moves a field's outermost
        ``Annotated`` metadata there).

    Returns
    -------
    str
        For example ``number (> 0) or none`` or ``"flat"``.

    Examples
    --------
    >>> from typing import Annotated, Literal
    >>> from pydantic import Field
    >>> describe(Annotated[float, Field(gt=0)] | None)
    'number (> 0) or none'
    >>> describe(list[Literal["right", "top"]])
    'list of "right" or "top"'
    """
    words = _describe(annotation)
    return _with_bounds(words, [_constraint(m) for m in metadata])


def _with_bounds(words: str, bounds: list) -> str:
    """``words (bounds)``, a length's two ends said once."""
    text = ", ".join(b for b in bounds if b)
    for n in range(1, 10):
        text = text.replace(f"at least {n} long, at most {n} long", f"{n} long")
    text = text.replace("at least 1 long", "not empty")
    return f"{words} ({text})" if text else words


def _describe(annotation) -> str:
    origin = typing.get_origin(annotation)
    args = typing.get_args(annotation)
    if origin is typing.Annotated:
        inner, *meta = args
        # a discriminated union's metadata is its dispatch, not a bound
        bounds = []
        for m in meta:
            bounds += [
                c for c in (_constraint(x) for x in getattr(m, "metadata", [m])) if c
            ]
        return _with_bounds(_describe(inner), bounds)
    if origin in (typing.Union, types.UnionType):
        parts = [_describe(a) for a in args if a is not type(None)]
        if type(None) in args:
            parts.append("none")
        return " or ".join(dict.fromkeys(parts))
    if origin is typing.Literal:
        return " or ".join(f'"{a}"' if isinstance(a, str) else repr(a) for a in args)
    if origin is list:
        return f"list of {_describe(args[0])}"
    if origin is dict:
        return f"table of {_describe(args[1])}"
    if inspect.isclass(annotation) and issubclass(annotation, BaseModel):
        keys = ", ".join(annotation.model_fields)
        return f"table {{{keys}}}"
    return {
        float: "number",
        int: "integer",
        str: "text",
        bool: "true or false",
        typing.Any: "any value",
    }.get(annotation, getattr(annotation, "__name__", str(annotation)))


def _default(field) -> str:
    if field.is_required():
        return "required"
    value = field.get_default(call_default_factory=True)
    if value is None:
        return "none"
    if isinstance(value, BaseModel):
        return "its keys' defaults"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return f'"{value}"'
    return repr(value)


def _models_of(annotation) -> list[type[BaseModel]]:
    """The models a key's value may be, in the order of its annotation."""
    found = []
    if inspect.isclass(annotation) and issubclass(annotation, BaseModel):
        return [annotation]
    for arg in typing.get_args(annotation):
        for model in _models_of(arg):
            if model not in found:
                found.append(model)
    return found


def _tag(model: type[BaseModel]) -> str | None:
    """The ``kind`` or ``type`` that selects a model of a union, as ``key = "x"``."""
    for key in ("kind", "type"):
        field = model.model_fields.get(key)
        if field is not None and typing.get_origin(field.annotation) is typing.Literal:
            values = typing.get_args(field.annotation)
            return f'{key} = "{values[0]}"'
    return None


def _extra_keys(model: type[BaseModel]) -> list[str]:
    """The keys a table of Landlab parameters also takes: its component's."""
    known = getattr(model, "_known", None)
    if known is None or model.model_config.get("extra") != "allow":
        return []
    fluvial = (
        typing.get_args(model.model_fields["component"].annotation)
        if ("component" in model.model_fields)
        else (None,)
    )
    lines = []
    for name in fluvial:
        keys = [
            k
            for k in known({"component": name} if name else {}) or []
            if k not in model.model_fields
        ]
        component = name or model._component({})
        lines.append(f"``{component}``: " + ", ".join(f"``{k}``" for k in keys))
    return lines


def tables(root: type[BaseModel] | None = None):
    """Every table of a scenario file, as the models declare it.

    Parameters
    ----------
    root : pydantic model, optional
        The top-level model; the schema's ``_Scenario`` when omitted.

    Returns
    -------
    list of dict
        One dict per table, in the order a file lists them: ``name`` (the
        TOML header, ``""`` for the top level, ``NAME`` for a name the file
        chooses), ``selector`` (``kind = "flat"`` and the like for one of
        several kinds of table, else None), ``doc`` (the model's docstring,
        or ``""``), ``keys`` (a list of ``(key, accepts, default)``) and
        ``extra`` (lines naming the Landlab keywords a table also takes).

    Examples
    --------
    >>> names = [t["name"] for t in tables()]
    >>> names[:3]
    ['', 'grid', 'topography']
    >>> "sources.NAME" in names and "processes.flow" in names
    True
    """
    root = root or schema._Scenario
    found = []
    seen = set()

    def visit(model, name, selector=None):
        if (name, model) in seen:  # a roof table under every kind of source
            return
        seen.add((name, model))
        keys, children = [], []
        for key, field in model.model_fields.items():
            models = _models_of(field.annotation)
            child = f"{name}.{key}" if name else key
            if _is_dict(field.annotation):
                child += ".NAME"
            if not (_is_table(field.annotation) or _is_dict(field.annotation)):
                # a value: its row; a table it may also be gets a section
                keys.append(
                    (key, describe(field.annotation, field.metadata), _default(field))
                )
            for model_ in models:
                tagged = _tag(model_) if len(models) > 1 else None
                children.append((child, model_, tagged))
        doc = model.__doc__ if model.__doc__ != BaseModel.__doc__ else ""
        found.append(
            {
                "name": name,
                "selector": selector,
                "doc": inspect.cleandoc(doc or ""),
                "keys": keys,
                "extra": _extra_keys(model),
            }
        )
        for child, model_, tagged in children:
            if tagged is None and not _is_table_of(model, child):
                tagged = f"a table {{{', '.join(model_.model_fields)}}}"
            visit(model_, child, tagged)
        if model is schema._Scenario:
            # a source's outlines from a GIS layer: read before the schema
            # sees the file, so not one of _Scenario's tables
            visit(schema._Plan, "sources.NAME", "file = ... (a GIS layer)")

    visit(root, "")
    return found


def _is_dict(annotation) -> bool:
    """Whether a key's value is a table of named tables (``[sources.NAME]``)."""
    return any(typing.get_origin(a) is dict for a in _flat_union(annotation))


def _is_table_of(model, child: str) -> bool:
    """Whether ``child``, a key of ``model``, is only ever a table."""
    key = child.removesuffix(".NAME").rsplit(".", 1)[-1]
    annotation = model.model_fields[key].annotation
    return _is_table(annotation) or _is_dict(annotation)


def _is_table(annotation) -> bool:
    """Whether a key's value is only ever a table (a model, or a model or none)."""
    models = _models_of(annotation)
    if not models:
        return False
    others = [
        a
        for a in _flat_union(annotation)
        if a is not type(None) and not (inspect.isclass(a) and issubclass(a, BaseModel))
    ]
    return not others


def _flat_union(annotation) -> list:
    origin = typing.get_origin(annotation)
    if origin is typing.Annotated:
        return _flat_union(typing.get_args(annotation)[0])
    if origin in (typing.Union, types.UnionType):
        return [x for a in typing.get_args(annotation) for x in _flat_union(a)]
    return [annotation]


def reference_markdown() -> str:
    """The reference as MyST Markdown: a section and a table per table.

    Examples
    --------
    >>> print(reference_markdown().splitlines()[0])
    ## The top level
    """
    out = []
    for table in tables():
        header = f"[{table['name']}]" if table["name"] else "The top level"
        if table["selector"]:
            header += f" with {table['selector']}"
        out += [f"## {_cell(header, code=False)}", ""]
        purpose = PURPOSE.get(table["name"])
        if purpose and not table["selector"]:
            out += [purpose, ""]
        if table["doc"]:
            out += [table["doc"], ""]
        if table["keys"]:
            out += ["| key | accepts | default |", "|---|---|---|"]
            for key, accepts, default in table["keys"]:
                out.append(f"| `{key}` | {_cell(accepts)} | {_cell(default)} |")
            out.append("")
        if table["extra"]:
            out += ["It also takes the keywords of the Landlab component it runs:", ""]
            out += [f"- {line.replace('``', '`')}" for line in table["extra"]]
            out.append("")
    return "\n".join(out)


def _cell(text: str, code: bool = True) -> str:
    """Text for a Markdown table cell or heading: markup characters made literal."""
    if code and any(c in text for c in "*[]`_<>"):
        return "`" + text.replace("|", "\\|") + "`"
    return text.replace("|", "\\|").replace("*", "\\*").replace("_", "\\_")


def setup(app):
    from docutils import nodes
    from docutils.parsers.rst import Directive
    from docutils.statemachine import StringList
    from sphinx.util.nodes import nested_parse_with_titles

    class ScenarioReference(Directive):
        """Insert the reference; the page is MyST, so the text is Markdown."""

        has_content = False

        def run(self):
            # rebuild the page when the schema changes, as autodoc does
            self.state.document.settings.record_dependencies.add(schema.__file__)
            node = nodes.section()
            node.document = self.state.document
            text = StringList(reference_markdown().splitlines(), "<scenario>")
            nested_parse_with_titles(self.state, text, node)
            return node.children

    app.add_directive("scenario-reference", ScenarioReference)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
