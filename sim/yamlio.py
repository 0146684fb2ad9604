"""Reading the project's YAML input files (platforms, calibrations, configs): safe, YAML 1.2.

:func:`read_yaml` uses :class:`yaml.SafeLoader` (no Python objects are ever constructed) with
two changes:

- PyYAML implements YAML 1.1, where a float needs a dot and a signed exponent, so ``1.0e9`` and
  ``1e9`` are read as the *strings* "1.0e9" / "1e9". YAML 1.2 (2009) reads them as numbers, as
  does every JSON parser; :class:`Yaml12Loader` does too.
- **Aliases are refused** (``*name`` referring to an ``&name`` anchor). None of the project's
  files needs one, and nested aliases are the "billion laughs" attack: a 1 kB file whose
  aliases expand to 10^9 nodes, which every consumer that walks the data (schema validation,
  merging, the finiteness check) expands. PyYAML builds the shared structure cheaply, so the
  file is refused while it is parsed, before anything walks it. :func:`check_no_aliases` finds
  the same sharing in data loaded by someone else's YAML reader (Snakemake's config files).

The file is read through :func:`sim.infiles.read_bytes`: a regular file of at most
:data:`MAX_YAML_BYTES`. Errors name the file, the line and column and what is wrong, never the
file's text (PyYAML's own messages quote the offending line): missing, unreadable, not UTF-8
text (e.g. a binary file), malformed YAML or an alias.
"""

from __future__ import annotations

import os
import re
from collections import deque
from pathlib import Path
from typing import Any

import yaml

from sim.infiles import InputFileError, read_bytes

__all__ = [
    "MAX_YAML_BYTES",
    "Yaml12Loader",
    "YamlFileError",
    "check_no_aliases",
    "read_yaml",
]

#: Largest YAML input file (bytes): 1 MiB. The platform files are 3-6 kB, a calibration file
#: 2 kB, the configuration 20 kB.
MAX_YAML_BYTES = 1024 * 1024


class YamlFileError(ValueError):
    """A YAML file cannot be read or parsed (the message names the file)."""


class _AliasError(yaml.YAMLError):
    def __init__(self, mark: Any) -> None:
        super().__init__("alias")
        self.mark = mark


class Yaml12Loader(yaml.SafeLoader):
    """:class:`yaml.SafeLoader` that reads YAML 1.2 exponent floats (``1e9``, ``1.0e9``) and
    refuses aliases (module docstring)."""

    def compose_node(self, parent: Any, index: Any) -> Any:  # type: ignore[override]
        if self.check_event(yaml.AliasEvent):
            raise _AliasError(self.peek_event().start_mark)
        return super().compose_node(parent, index)


# YAML 1.2 core schema floats with an exponent that YAML 1.1's resolver leaves as strings
_FLOAT12 = re.compile(r"^[-+]?(?:[0-9][0-9_]*(?:\.[0-9_]*)?|\.[0-9][0-9_]*)[eE][-+]?[0-9]+$")
Yaml12Loader.add_implicit_resolver("tag:yaml.org,2002:float", _FLOAT12, list("-+0123456789."))


def _where(mark: Any) -> str:
    return f"line {mark.line + 1}, column {mark.column + 1}" if mark is not None else "?"


def _describe(exc: yaml.YAMLError) -> str:
    """A PyYAML error without the snippet of the file it quotes: what, and where."""
    if isinstance(exc, _AliasError):
        return (
            f"an alias (*name) at {_where(exc.mark)}: aliases are not allowed in the project's "
            "YAML files (they can expand to billions of entries); write the values out"
        )
    problem = getattr(exc, "problem", None)
    mark = getattr(exc, "problem_mark", None)
    if problem:
        # PyYAML's problems name the token kind and at most one character, e.g. "could not
        # find expected ':'" or "found character '\t' that cannot start any token"
        return f"{' '.join(str(problem).split())[:100]} at {_where(mark)}"
    return "not valid YAML"


def read_yaml(path: str | os.PathLike[str], what: str = "YAML file") -> Any:
    """Parse ``path`` with :class:`Yaml12Loader`; ``what`` names the file's role in errors.

    Raises:
        YamlFileError: the file is missing, not a regular file, larger than
            :data:`MAX_YAML_BYTES`, unreadable, not UTF-8 text, not valid YAML, or it holds an
            alias.
    """
    p = Path(path)
    try:
        data = read_bytes(p, what, str(p), MAX_YAML_BYTES)
    except InputFileError as exc:
        raise YamlFileError(str(exc)) from None
    if b"\x00" in data:
        raise YamlFileError(f"{what} {p}: is a binary file, not YAML text")
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise YamlFileError(
            f"{what} {p}: is not UTF-8 text (byte {data[exc.start]:#04x} at offset {exc.start}); "
            "a binary file?"
        ) from None
    loader = Yaml12Loader(text)  # what yaml.safe_load does, with the YAML 1.2 float resolver
    try:
        return loader.get_single_data()
    except yaml.YAMLError as exc:
        raise YamlFileError(f"{what} {p}: invalid YAML: {_describe(exc)}") from None
    finally:
        loader.dispose()


def check_no_aliases(data: Any, what: str) -> None:
    """Refuse data in which a mapping or list appears twice (what a YAML alias makes).

    For data that another reader loaded (Snakemake reads ``--configfile`` files itself): the
    walk visits every container once, so it is fast however large the aliases would expand.

    Raises:
        YamlFileError: a container is shared; the message names its first key path.
    """
    seen: set[int] = set()
    queue: deque[tuple[Any, str]] = deque([(data, "")])
    while queue:
        node, where = queue.popleft()  # breadth first: the shallowest repeat is named
        if not isinstance(node, dict | list):
            continue
        if id(node) in seen:
            raise YamlFileError(
                f"{what}: {where or 'the top level'} repeats another entry by a YAML alias "
                "(*name); aliases are not allowed (they can expand to billions of entries): "
                "write the values out"
            )
        seen.add(id(node))
        items = node.items() if isinstance(node, dict) else enumerate(node)
        for k, v in items:
            if isinstance(node, list):
                queue.append((v, f"{where}[{k}]"))
            else:
                queue.append((v, f"{where}.{k}" if where else str(k)))
