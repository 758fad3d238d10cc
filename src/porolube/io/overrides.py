"""``--set KEY=VALUE`` settings: parsed, applied to a parsed case file, and tagged.

``KEY`` is dotted (``pad.permeability``; a Prony term by index, ``pad.prony[1].tau``
or ``pad.prony.1.tau``), ASCII only.  ``VALUE`` is a TOML value (``700``, ``true``,
``"1e-14 m^2"``, ``[{g = 0.2, k = 0.1, tau = "1 s"}]``) or, failing that, a bare
string (``swift_stieber``, ``1e-14 m^2``).  A bare string may not contain ``=``
(``operation.load=600 N/m=700`` is refused, not read as arithmetic) and no setting
may contain a line break or a control character.

:func:`override_tag` is the short, stable hash a case name carries when settings
changed it (``flexible_porous_k1e-15+set.3f2a1c``).

References
----------
docs/case-files.md, "Overrides".
"""
from __future__ import annotations

import copy
import hashlib
import json
import re
import tomllib
from collections.abc import Mapping, Sequence
from typing import Any

from porolube.errors import UserInputError
from porolube.io.units import printable

__all__ = ["MAX_SETTING_CHARS", "split_key", "dotted", "parse_setting", "apply_to_data", "override_tag"]

#: Longest ``KEY=VALUE`` accepted (a whole Prony series fits in a few hundred characters).
MAX_SETTING_CHARS = 4000
#: Deepest nesting of a value given with --set (an array of inline tables is 2).
MAX_VALUE_DEPTH = 4

_KEY_PART = re.compile(r"^([A-Za-z_][A-Za-z0-9_]*)((?:\[[0-9]+\])*)$", re.ASCII)


def split_key(key: str) -> list[str | int]:
    """``"pad.prony[1].tau"`` or ``"pad.prony.1.tau"`` → ``["pad", "prony", 1, "tau"]``."""
    parts: list[str | int] = []
    for part in key.split("."):
        if part.isascii() and part.isdigit():
            parts.append(int(part))
            continue
        match = _KEY_PART.match(part)
        if not match:
            raise UserInputError(
                f"--set {printable(key)}: bad key '{printable(part)}' "
                "(write KEY=VALUE with a dotted ASCII key, e.g. pad.permeability=...)"
            )
        parts.append(match.group(1))
        parts.extend(int(i) for i in re.findall(r"\[([0-9]+)\]", match.group(2)))
    return parts


def dotted(loc: Sequence[str | int]) -> str:
    """``("pad", "prony", 2, "tau")`` → ``"pad.prony[2].tau"``; a part that is not a bare key
    (empty, spaces, dots) is quoted as TOML quotes it, and non-printable characters are escaped."""
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
            continue
        text = str(part) if _BARE_KEY.fullmatch(str(part)) else json.dumps(str(part), ensure_ascii=False)
        out += f".{text}" if out else text
    return printable(out, 120)


_BARE_KEY = re.compile(r"[A-Za-z0-9_-]+", re.ASCII)


#: Most tables, arrays and values :func:`depth` walks (a case has a few dozen).
MAX_NODES = 100_000


def depth(value: Any, limit: int | None = None) -> int:
    """Nesting depth of tables and arrays (a scalar is 0), without recursion.

    Parameters
    ----------
    value : any — nested mappings and lists
    limit : int, optional — raise as soon as a table or array lies deeper than this

    Raises
    ------
    UserInputError
        Deeper than ``limit`` (naming the first such key), or more than :data:`MAX_NODES`
        items (a case is small; this also ends a cycle).
    """
    deepest, stack, seen = 0, [(value, 0, ())], 0
    while stack:
        seen += 1
        if seen > MAX_NODES:
            raise UserInputError(f"case: holds more than {MAX_NODES} values, tables and arrays")
        node, level, path = stack.pop()
        if isinstance(node, Mapping):
            children = [(child, (*path, str(key))) for key, child in node.items()]
        elif isinstance(node, (list, tuple)):
            children = [(child, (*path, i)) for i, child in enumerate(node)]
        else:
            deepest = max(deepest, level)
            continue
        if limit is not None and level + 1 > limit:
            raise UserInputError(f"{dotted(path) or 'case'}: tables and arrays nested more than {limit} deep")
        deepest = max(deepest, level + 1)
        stack.extend((child, level + 1, where) for child, where in children)
    return deepest


def _parse_value(key: str, raw: str) -> Any:
    """A TOML value or, failing that, the bare string (refused if it holds ``=``)."""
    try:
        value = tomllib.loads(f"value = {raw}")
    except tomllib.TOMLDecodeError:
        if "=" in raw:
            raise UserInputError(
                f"--set {key}: the value '{printable(raw)}' contains '=' (one setting is KEY=VALUE; "
                f"quote a string that holds '=')"
            ) from None
        return raw
    except RecursionError:
        raise UserInputError(f"--set {key}: the value is nested too deeply") from None
    except ValueError as exc:  # Python refuses to read an integer of more than 4300 digits
        reason = "an integer of more than 4300 digits" if "digits" in str(exc) else printable(str(exc))
        raise UserInputError(f"--set {key}: the value is not a TOML value ({reason})") from None
    if set(value) != {"value"}:  # "1 \n b = 2" cannot get here (no line breaks), but keep the guard
        raise UserInputError(f"--set {key}: expected one value, got '{printable(raw)}'")
    try:
        depth(value["value"], MAX_VALUE_DEPTH)
    except UserInputError:
        raise UserInputError(f"--set {key}: the value is nested too deeply (more than {MAX_VALUE_DEPTH} levels)") from None
    return value["value"]


def parse_setting(setting: str) -> tuple[str, list[str | int], Any]:
    """One ``KEY=VALUE`` → (the key as written, its path, the parsed value).

    Raises
    ------
    UserInputError
        One line naming the setting: no ``=``, an empty side, a bad key, a line break,
        a bare value holding ``=``, too long.
    """
    if not isinstance(setting, str):
        raise UserInputError(f"--set: expected KEY=VALUE text, got {type(setting).__name__}")
    if len(setting) > MAX_SETTING_CHARS:
        raise UserInputError(f"--set '{printable(setting, 40)}': longer than {MAX_SETTING_CHARS} characters")
    if not setting.isprintable():
        raise UserInputError(f"--set '{printable(setting)}': contains a line break or control character")
    key, eq, raw = setting.partition("=")
    key, raw = key.strip(), raw.strip()
    if not eq or not key or not raw:
        raise UserInputError(
            f'--set \'{printable(setting)}\': expected KEY=VALUE, e.g. pad.permeability="1e-14 m^2"'
        )
    path = split_key(key)
    if not isinstance(path[0], str):
        raise UserInputError(f"--set {printable(key)}: a key starts with a section name")
    return key, path, _parse_value(printable(key), raw)


def apply_to_data(data: Mapping[str, Any], overrides: Sequence[str]) -> dict[str, Any]:
    """Apply the settings, in order, to a parsed case file (nested mappings); returns a new dict."""
    out = copy.deepcopy(dict(data))
    for setting in overrides:
        key, path, value = parse_setting(setting)
        shown = printable(key)
        node: Any = out
        for level, part in enumerate(path[:-1]):
            here = dotted(path[: level + 1])
            child = node[part] if _has(node, part) else None
            if child is None:
                if isinstance(part, int) or isinstance(path[level + 1], int):
                    raise UserInputError(f"--set {shown}: {here} has no item {path[level + 1]}")
                child = {}
            elif isinstance(child, tuple):
                child = list(child)
            elif isinstance(child, Mapping):
                child = dict(child)
            if isinstance(path[level + 1], int):
                if not isinstance(child, list):
                    raise UserInputError(f"--set {shown}: {here} is not an array")
                if path[level + 1] >= len(child):
                    raise UserInputError(
                        f"--set {shown}: {here} has {len(child)} items (indices 0 to {len(child) - 1})"
                    )
            elif not isinstance(child, dict):
                raise UserInputError(f"--set {shown}: {here} is not a table")
            node[part] = child
            node = child
        node[path[-1]] = value
    return out


def _has(node: Any, part: str | int) -> bool:
    if isinstance(part, int):
        return isinstance(node, list) and part < len(node)
    return isinstance(node, dict) and part in node


def override_tag(overrides: Sequence[str]) -> str:
    """Six hex digits of SHA-256 over the settings as parsed (key path and TOML value, in order).

    Spelling does not matter (``pad.prony.1.tau`` and ``pad.prony[1].tau``, quoted or bare
    strings, spaces around ``=`` give the same tag); the order and the values do.
    """
    canonical = []
    for setting in overrides:
        _, path, value = parse_setting(setting)
        canonical.append([path, value])
    text = json.dumps(canonical, sort_keys=True, separators=(",", ":"), ensure_ascii=True, default=str)
    return hashlib.sha256(text.encode("ascii")).hexdigest()[:6]
