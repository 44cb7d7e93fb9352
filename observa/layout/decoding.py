"""A layout file's bytes into its TOML table: UTF-8 (with or without a
byte-order mark), another encoding named with the fix, then parsed.
"""

from __future__ import annotations

import tomllib
from pathlib import Path

from observa.errors import LayoutError


def read_table(path: str | Path) -> dict:
    """A layout file's TOML, parsed but not yet checked (``observa resolve``
    rewrites it)."""
    text = read_text(path, "a layout file")
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise LayoutError([f"{path}: TOML syntax error: {exc}"]) from None
    return data


def read_text(path: str | Path, what: str = "a layout file") -> str:
    """A text file's content, decoded as :func:`read_table` decodes a
    layout (also the YAML of ``observa ros``); ``what`` names what the file
    should have been in the message for a folder."""
    source = str(path)
    try:
        raw = Path(path).read_bytes()
    except IsADirectoryError:
        raise LayoutError([f"{source}: is a directory, not {what}"]) from None
    except FileNotFoundError:
        raise LayoutError([f"{source}: no such file"]) from None
    except OSError as exc:
        raise LayoutError([f"{source}: cannot read: {exc.strerror or exc}"]) from None
    return _decode(raw, source)


#: Byte-order marks of encodings a text editor may save a layout in, longest first.
_BOMS = (
    (b"\x00\x00\xfe\xff", "UTF-32"),
    (b"\xff\xfe\x00\x00", "UTF-32"),
    (b"\xfe\xff", "UTF-16"),
    (b"\xff\xfe", "UTF-16"),
)


def _decode(raw: bytes, source: str) -> str:
    """The text of a layout file: UTF-8, with or without a byte-order mark
    (Windows editors write one).  Another encoding is named, so that the fix
    (save it as UTF-8) is in the message."""
    for bom, name in _BOMS:
        if raw.startswith(bom):
            raise LayoutError([f"{source}: looks like {name} (it starts with a {name} byte-order mark); "
                               "save it as UTF-8"])  # fmt: skip
    if b"\x00" in raw:
        wide = _utf16_without_bom(raw)
        if wide:
            raise LayoutError([f"{source}: looks like UTF-16 ({wide}-endian, without a byte-order mark); "
                               "save it as UTF-8"])  # fmt: skip
        raise LayoutError([f"{source}: not a text file (NUL byte at offset {raw.index(0)})"])
    try:
        return raw.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        line = raw.count(b"\n", 0, exc.start) + 1
        column = exc.start - (raw.rfind(b"\n", 0, exc.start) + 1) + 1
        where = f"byte 0x{raw[exc.start]:02x} at line {line}, column {column}"
        raise LayoutError([f"{source}: not UTF-8 text ({where}); looks like {_legacy_encoding(raw)}: "
                           "save it as UTF-8"]) from None  # fmt: skip


def _utf16_without_bom(raw: bytes) -> str | None:
    """``"little"`` or ``"big"`` (endian UTF-16) when the NUL bytes sit at every other
    offset, as ASCII text in UTF-16 does; else None (a binary file)."""
    if len(raw) < 2:
        return None
    even, odd = raw[0::2], raw[1::2]
    for nuls, text, codec, order in ((odd, even, "utf-16-le", "little"), (even, odd, "utf-16-be", "big")):
        if nuls.count(0) >= 0.9 * len(nuls) and text.count(0) <= 0.1 * len(text):
            try:
                raw.decode(codec)
            except UnicodeDecodeError:
                continue
            return order
    return None


def _legacy_encoding(raw: bytes) -> str:
    """A guess at the 8-bit encoding of text that is not UTF-8."""
    if any(0x80 <= b <= 0x9F for b in raw):
        return "Windows-1252 (or another 8-bit encoding)"
    return "Latin-1 or Windows-1252 (or another 8-bit encoding)"
