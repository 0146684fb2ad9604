"""Reading the project's YAML input files (platforms, calibrations): safe, YAML 1.2 numbers.

:func:`read_yaml` uses :class:`yaml.SafeLoader` (no Python objects are ever constructed) with
one change: PyYAML implements YAML 1.1, where a float needs a dot and a signed exponent, so
``1.0e9`` and ``1e9`` are read as the *strings* "1.0e9" / "1e9". YAML 1.2 (2009) reads them as
numbers, as does every JSON parser; :class:`Yaml12Loader` does too. Errors name the file:
missing, unreadable, not UTF-8 text (e.g. a binary file), or malformed YAML.
"""

from __future__ import annotations

import os
import re
from pathlib import Path
from typing import Any

import yaml

__all__ = ["Yaml12Loader", "YamlFileError", "read_yaml"]


class YamlFileError(ValueError):
    """A YAML file cannot be read or parsed (the message names the file)."""


class Yaml12Loader(yaml.SafeLoader):
    """:class:`yaml.SafeLoader` that also reads YAML 1.2 exponent floats (``1e9``, ``1.0e9``)."""


# YAML 1.2 core schema floats with an exponent that YAML 1.1's resolver leaves as strings
_FLOAT12 = re.compile(r"^[-+]?(?:[0-9][0-9_]*(?:\.[0-9_]*)?|\.[0-9][0-9_]*)[eE][-+]?[0-9]+$")
Yaml12Loader.add_implicit_resolver("tag:yaml.org,2002:float", _FLOAT12, list("-+0123456789."))


def read_yaml(path: str | os.PathLike[str], what: str = "YAML file") -> Any:
    """Parse ``path`` with :class:`Yaml12Loader`; ``what`` names the file's role in errors.

    Raises:
        YamlFileError: the file is missing, unreadable, not UTF-8 text or not valid YAML.
    """
    p = Path(path)
    try:
        data = p.read_bytes()
    except OSError as exc:
        raise YamlFileError(f"{what} {p}: cannot read it ({exc.strerror or exc})") from None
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
        msg = " ".join(str(exc).split())
        raise YamlFileError(f"{what} {p}: invalid YAML: {msg}") from None
    finally:
        loader.dispose()
