"""The structure of a C3D file, checked from its bytes before ezc3d is given the file.

ezc3d trusts the lengths stored in a C3D file, and a damaged one can crash the whole Python
process (a segmentation fault that no ``except`` can catch). This module walks the 512-byte
header and every group and parameter record of the parameter section, and refuses, naming the
byte, exactly what would make a decoder read outside the file or outside a record. It follows
the C3D file format's documentation (c3d.org, "The C3D File Format: A Technical User Guide"),
and it accepts what the format allows and the major readers (ezc3d, BTK) read:

* **Names.** The guide asks for 7-bit ASCII names and recommends upper case, digits and the
  underscore; real writers also use spaces (Qualisys' ``PROCESSING:Uncropped Measurement
  Length``, Vicon's ``Marker Diameter``), which every reader accepts. A name is refused only
  when it holds a control character or a byte above 0x7f: then the record lengths before it
  are wrong, not its spelling.
* **The extent of the parameter section.** Byte 3 of the parameter section counts its
  512-byte blocks, but ezc3d and BTK walk the records until the one that closes the section
  and do not rely on it, and some writers (Peak Performance) store a count shorter than the gap
  to the data. The records may therefore run up to the start of the data section (header word
  9) or to the end of the counted blocks, whichever is further, and never past the end of the
  file.
* **Records.** Group number 0, a data type other than -1, 1, 2, 4, a dimension count outside
  0-7, a description length above 127, a record that points back into itself, and any length
  that runs past the section are damage. The parameters that ezc3d reads without looking
  whether they hold a value (``POINT:USED``, ``ANALOG:RATE``, ...) must hold one.
"""

from __future__ import annotations

import math
import struct
from dataclasses import dataclass
from pathlib import Path

from ..errors import FileFormatError
from . import require

BLOCK = 512  # bytes: the header is one block, the parameter section whole blocks
_KEY = 0x50  # byte 2 of every C3D file
_PROCESSORS = {84: "Intel", 85: "DEC", 86: "MIPS"}
# Parameter data types: -1 character, 1 byte, 2 16-bit integer, 4 32-bit float; bytes each.
_TYPE_SIZES = {-1: 1, 1: 1, 2: 2, 4: 4}
_MAX_DIMENSIONS = 7  # the format allows parameters of up to 7 dimensions
# ezc3d reads the first value of these without looking whether there is one, so an empty one
# crashes it; they must hold at least one number.
_SCALARS = {
    "POINT": ("USED", "SCALE", "RATE", "DATA_START", "FRAMES"),
    "ANALOG": ("USED", "RATE", "GEN_SCALE"),
    "FORCE_PLATFORM": ("USED",),
    "ROTATION": ("USED", "RATE", "DATA_START", "RATIO"),
}


@dataclass(frozen=True)
class Layout:
    """What the raw bytes of a C3D file say, read before ezc3d is given the file."""

    first_frame: int  # header word 4, 1-based (0 from some writers)
    last_frame: int  # header word 5
    data_start: int  # header word 9: first block of the data section, 1-based
    size: int  # bytes in the file
    parameters: dict  # (GROUP, NAME) -> (data type, dimensions, raw data bytes)
    processor: int  # 84 Intel, 85 DEC

    def first(self, group: str, name: str, kind: int = 2) -> float | None:
        """The first value of a parameter as stored, before ezc3d changes it.

        ``kind`` 2 reads a 16-bit integer, 4 a float of an Intel file (DEC floats differ);
        None when the parameter is absent, of another type or empty.
        """
        entry = self.parameters.get((group, name))
        if entry is None or entry[0] != kind or len(entry[2]) < kind or (
                kind == 4 and self.processor != 84):
            return None
        return struct.unpack("<H" if kind == 2 else "<f", entry[2][:kind])[0]


def _damaged(condition, path: Path, where: str, what: str, *args) -> None:
    """Refuse a damaged file unless ``condition``: where in the file, and what is wrong there.

    ``what`` is formatted with ``args`` only when it is said: the walk checks every record.
    """
    if not condition:
        raise FileFormatError(f"{path}: not a readable C3D file: {where}: {what.format(*args)}; "
                              "the file is damaged there, or is not C3D (export it again from "
                              "the capture software)")


def layout(path: Path) -> Layout:
    """Check the header and walk the parameter section; a FileFormatError if damaged."""
    size = path.stat().st_size
    _damaged(size >= BLOCK, path, "the header", f"the file has {size} bytes, fewer than the "
             f"{BLOCK} of a C3D header")
    with path.open("rb") as file:
        header = file.read(BLOCK)
        pointer, key = header[0], header[1]
        _damaged(key == _KEY, path, "header byte 2", f"0x{key:02x} where every C3D file has "
                 f"the key 0x{_KEY:02x}")
        _damaged(pointer >= 2, path, "header byte 1", f"the parameter section pointer is "
                 f"{pointer}; block 1 is the header itself, so it must be 2 or more")
        start = (pointer - 1) * BLOCK
        _damaged(start + 4 <= size, path, "header byte 1", f"the parameter section would "
                 f"start at byte {start + 1}, past the end of the {size}-byte file (cut short?)")
        file.seek(start)
        # Bytes 1 and 2 are left alone: the guide calls them meaningless in a C3D file, and
        # Qualisys writes zeros there.
        blocks, processor = file.read(4)[2:]
        _damaged(processor in _PROCESSORS, path, f"byte {start + 4} (processor type)",
                 f"{processor}, where a C3D file has 84 (Intel), 85 (DEC) or 86 (MIPS)")
        require(processor != 86, f"{path}: a big-endian (MIPS/SGI) C3D file, a variant of the "
                "format that wristlib does not support (its C3D decoder, ezc3d, cannot read "
                "it); convert the file to Intel byte order first, or export it as TRC")
        # Intel and DEC both store integers little-endian (DEC differs only in its floats).
        # Header words 4, 5 (first and last frame) and 9 (the data start).
        first_frame, last_frame, data_start = struct.unpack("<6xHH6xH", header[:18])
        # The records end at the data start or the counted blocks, the further one; when
        # neither is past the section's first 4 bytes (no count, no data start), at the end
        # of the file.
        end = max(start + blocks * BLOCK, (data_start - 1) * BLOCK)
        section = file.read((min(end, size) if end > start + 4 else size) - start - 4)
    parameters = _walk(path, section, start + 4)
    return Layout(first_frame, last_frame, data_start, size, parameters, processor)


def _walk(path: Path, section: bytes, offset: int) -> dict:
    """Check every group and parameter record; return the parameters by (group, name).

    ``offset`` is the file position of ``section[0]``, for messages (1-based bytes).
    """
    groups: dict[int, str] = {}
    raw = []
    pos, length = 0, len(section)
    while True:
        where = f"parameter record at byte {offset + pos + 1}"
        _damaged(pos + 2 <= length, path, where, "the parameter section ends without the "
                 "record that closes it")
        size, group = struct.unpack("bb", section[pos:pos + 2])
        if size == 0:
            break  # a zero name length ends the section
        _damaged(group != 0, path, where, "group number 0 (groups are numbered from 1)")
        name_end = pos + 2 + abs(size)
        _damaged(name_end + 2 <= length, path, where, "its name ({} characters) runs past the "
                 "end of the parameter section", abs(size))
        name = section[pos + 2:name_end]
        bad = [b for b in name if not 0x20 <= b < 0x7f]
        _damaged(not bad, path, where, "its name {!r} holds byte 0x{:02x}, which is not "
                 "printable 7-bit ASCII text as the C3D format requires of names (so the "
                 "lengths before it are wrong)", name[:40], bad[0] if bad else 0)
        name = name.decode("ascii").upper()
        # A damaged length can make a name of hundreds of characters; show its start.
        where = (f"{'group' if group < 0 else 'parameter'} "
                 f"{name if len(name) <= 32 else name[:32] + '...'} (byte {offset + pos + 1})")
        step = struct.unpack("<H", section[name_end:name_end + 2])[0]
        at = name_end + 2
        if group < 0:
            groups[-group] = name
        else:
            at, body = _parameter(path, where, section, at)
            raw.append((group, name, body))
        # Both kinds of record end with a description: its length byte, then its text.
        _damaged(at + 1 <= length, path, where, "it runs past the end of the section")
        # ezc3d reads this byte as signed: a negative length would make it read past the file.
        _damaged(section[at] <= 127, path, where, "description length {} (at most 127)",
                 section[at])
        end = at + 1 + section[at]
        _damaged(end <= length, path, where, "its description runs past the end of the "
                 "parameter section")
        if not step:
            break  # the last record points nowhere
        _damaged(name_end + step >= end, path, where, "it says the next record starts at byte {}, "
                 "inside its own data (which ends at byte {})", offset + name_end + step + 1,
                 offset + end)
        pos = name_end + step
    parameters = {(groups.get(group, f"group {group}"), name): body for group, name, body in raw}
    for group, names in _SCALARS.items():
        for name in names:
            entry = parameters.get((group, name))
            _damaged(entry is None or (entry[0] != -1 and entry[2]), path,
                     f"parameter {group}:{name}", "it must hold a number, and it holds none")
    return parameters


def _parameter(path: Path, where: str, section: bytes, at: int):
    """End of a parameter's data from ``at`` (its data type), and (type, shape, data)."""
    _damaged(at + 2 <= len(section), path, where, "it runs past the end of the section")
    kind, dimensions = struct.unpack("bb", section[at:at + 2])
    _damaged(kind in _TYPE_SIZES, path, where, "data type {}; a C3D parameter is -1 (text), "
             "1 (byte), 2 (integer) or 4 (float)", kind)
    _damaged(0 <= dimensions <= _MAX_DIMENSIONS, path, where, "{} dimensions; a C3D parameter "
             "has 0 to {}", dimensions, _MAX_DIMENSIONS)
    # ezc3d reads a text parameter's length from its first dimension.
    _damaged(kind != -1 or dimensions, path, where, "a text parameter with no dimensions")
    shape = tuple(section[at + 2:at + 2 + dimensions])
    count = math.prod(shape)
    data_start = at + 2 + dimensions
    data_end = data_start + count * _TYPE_SIZES[kind]
    _damaged(data_end + 1 <= len(section), path, where, "its {} value(s) run past the end of "
             "the parameter section", count)
    return data_end, (kind, shape, section[data_start:data_end])
