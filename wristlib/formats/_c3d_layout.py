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

import struct
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import FileFormatError

__all__ = ["BLOCK", "Layout", "layout", "structure_error"]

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
    points: int  # header word 2: 3-D points per frame
    data_start: int  # header word 9: first block of the data section, 1-based
    size: int  # bytes in the file
    parameters: dict  # (GROUP, NAME) -> (data type, dimensions, raw data bytes)
    processor: int  # 84 Intel, 85 DEC

    def integer(self, group: str, name: str) -> int | None:
        """The first value of a 16-bit integer parameter as stored, before ezc3d changes it."""
        entry = self.parameters.get((group, name))
        if entry is None or entry[0] != 2 or len(entry[2]) < 2:
            return None
        return struct.unpack("<H", entry[2][:2])[0]

    def float32(self, group: str, name: str) -> float | None:
        """The first value of a float parameter of an Intel file (DEC floats differ)."""
        entry = self.parameters.get((group, name))
        if self.processor != 84 or entry is None or entry[0] != 4 or len(entry[2]) < 4:
            return None
        return struct.unpack("<f", entry[2][:4])[0]


def structure_error(path: Path, where: str, what: str) -> FileFormatError:
    """The error for a damaged file: where in the file, and what is wrong there."""
    return FileFormatError(f"{path}: not a readable C3D file: {where}: {what}; the file is "
                           "damaged there, or is not C3D (export it again from the capture "
                              "software)")


def layout(path: Path) -> Layout:
    """Check the header and walk the parameter section; a FileFormatError if damaged."""
    size = path.stat().st_size
    if size < BLOCK:
        raise structure_error(path, "the header", f"the file has {size} bytes, fewer than the "
                              f"{BLOCK} of a C3D header")
    with path.open("rb") as file:
        header = file.read(BLOCK)
        start = _parameter_start(path, header, size)
        file.seek(start)
        blocks, processor = _section_header(path, file.read(4), start)
        # Intel and DEC both store integers little-endian (DEC differs only in its floats).
        points, first_frame, last_frame = struct.unpack("<H2xHH", header[2:10])
        data_start = struct.unpack("<H", header[16:18])[0]
        end = _section_end(start, blocks, data_start, size)
        section = file.read(end - start - 4)
    parameters = _walk(path, section, start + 4)
    return Layout(first_frame, last_frame, points, data_start, size, parameters, processor)


def _parameter_start(path: Path, header: bytes, size: int) -> int:
    """Byte offset of the parameter section, from header byte 1, after checking the key."""
    pointer, key = header[0], header[1]
    if key != _KEY:
        raise structure_error(path, "header byte 2", f"0x{key:02x} where every C3D file has "
                              f"the key 0x{_KEY:02x}")
    if pointer < 2:
        raise structure_error(path, "header byte 1", f"the parameter section pointer is "
                              f"{pointer}; block 1 is the header itself, so it must be 2 or more")
    start = (pointer - 1) * BLOCK
    if start + 4 > size:
        raise structure_error(path, "header byte 1", f"the parameter section would start at "
                              f"byte {start + 1}, past the end of the {size}-byte file (cut "
                              "short?)")
    return start


def _section_header(path: Path, head: bytes, start: int) -> tuple[int, int]:
    """The block count and processor type of the parameter section's first four bytes.

    Bytes 1 and 2 are left alone: the guide calls them meaningless in a C3D file, and Qualisys
    writes zeros there.
    """
    blocks, processor = head[2], head[3]
    if processor not in _PROCESSORS:
        raise structure_error(path, f"byte {start + 4} (processor type)", f"{processor}, where "
                              "a C3D file has 84 (Intel), 85 (DEC) or 86 (MIPS)")
    if processor == 86:
        raise FileFormatError(f"{path}: a big-endian (MIPS/SGI) C3D file, a variant of the "
                              "format that wristlib does not support (its C3D decoder, ezc3d, "
                                 "cannot read it); convert the file to Intel byte order first, "
                              "or export it as TRC")
    return blocks, processor


def _section_end(start: int, blocks: int, data_start: int, size: int) -> int:
    """Where the records must end: the data start or the counted blocks, the further one."""
    counted = start + blocks * BLOCK if blocks else 0
    data = (data_start - 1) * BLOCK if data_start >= 2 else 0
    end = max(counted, data)
    return min(end, size) if end > start + 4 else size


def _walk(path: Path, section: bytes, offset: int) -> dict:
    """Check every group and parameter record; return the parameters by (group, name).

    ``offset`` is the file position of ``section[0]``, for messages (1-based bytes).
    """
    groups: dict[int, str] = {}
    raw: list[tuple[int, str, int, tuple[int, ...], bytes]] = []
    pos = 0
    while True:
        record = _record(path, section, pos, offset)
        if record is None:
            break  # a zero name length ends the section
        group, name, end, following, where, body = record
        if group < 0:
            groups[-group] = name
        else:
            raw.append((group, name, *body))
        if following is None:
            break  # the last record points nowhere
        if following < end:
            raise structure_error(path, where, f"it says the next record starts at byte "
                                  f"{offset + following + 1}, inside its own data (which ends "
                                  f"at byte {offset + end})")
        pos = following
    parameters = {}
    for group, name, kind, shape, data in raw:
        parameters[(groups.get(group, f"group {group}"), name)] = (kind, shape, data)
    _check_scalars(path, parameters)
    return parameters


def _record(path: Path, section: bytes, pos: int, offset: int):
    """One record at ``pos``: (group, name, end, next position or None, where, body).

    ``body`` is ``(data type, dimensions, data bytes)`` for a parameter, None for a group;
    None instead of the tuple when the record closes the section.
    """
    length = len(section)
    where = f"parameter record at byte {offset + pos + 1}"
    if pos + 2 > length:
        raise structure_error(path, where, "the parameter section ends without the record "
                              "that closes it")
    size, group = struct.unpack("bb", section[pos:pos + 2])
    if size == 0:
        return None
    if group == 0:
        raise structure_error(path, where, "group number 0 (groups are numbered from 1)")
    name_end = pos + 2 + abs(size)
    if name_end + 2 > length:
        raise structure_error(path, where, f"its name ({abs(size)} characters) runs past the "
                              "end of the parameter section")
    name = _name(path, where, section[pos + 2:name_end])
    # A damaged length can make a name of hundreds of characters; show its start.
    shown = name if len(name) <= 32 else name[:32] + "..."
    where = f"{'group' if group < 0 else 'parameter'} {shown} (byte {offset + pos + 1})"
    step = struct.unpack("<H", section[name_end:name_end + 2])[0]
    if group < 0:
        end, body = _group_body(path, where, section, name_end + 2), None
    else:
        end, body = _parameter_body(path, where, section, name_end + 2)
    if end > length:
        raise structure_error(path, where, "its description runs past the end of the "
                              "parameter section")
    return group, name, end, (name_end + step if step else None), where, body


def _name(path: Path, where: str, name: bytes) -> str:
    """A record's name, upper case; any printable 7-bit ASCII, spaces included."""
    bad = [b for b in name if not 0x20 <= b < 0x7f]
    if bad:
        raise structure_error(path, where, f"its name {name[:40]!r} holds byte 0x{bad[0]:02x}, "
                              "which is not printable 7-bit ASCII text as the C3D format "
                              "requires of names (so the lengths before it are wrong)")
    return name.decode("ascii").upper()


def _group_body(path: Path, where: str, section: bytes, body: int) -> int:
    """End of a group record whose description length byte is at ``body``."""
    if body + 1 > len(section):
        raise structure_error(path, where, "it runs past the end of the section")
    return body + 1 + _description_length(path, where, section[body])


def _parameter_body(path: Path, where: str, section: bytes, body: int):
    """End of a parameter record from ``body`` (its data type), and (type, shape, data)."""
    length = len(section)
    if body + 2 > length:
        raise structure_error(path, where, "it runs past the end of the section")
    kind, dimensions = struct.unpack("bb", section[body:body + 2])
    if kind not in _TYPE_SIZES:
        raise structure_error(path, where, f"data type {kind}; a C3D parameter is -1 (text), "
                              "1 (byte), 2 (integer) or 4 (float)")
    if not 0 <= dimensions <= _MAX_DIMENSIONS:
        raise structure_error(path, where, f"{dimensions} dimensions; a C3D parameter has 0 "
                              f"to {_MAX_DIMENSIONS}")
    if kind == -1 and dimensions == 0:
        # ezc3d reads a text parameter's length from its first dimension.
        raise structure_error(path, where, "a text parameter with no dimensions")
    shape = tuple(section[body + 2:body + 2 + dimensions])
    count = int(np.prod(shape)) if dimensions else 1
    data_start = body + 2 + dimensions
    data_end = data_start + count * _TYPE_SIZES[kind]
    if data_end + 1 > length:
        raise structure_error(path, where, f"its {count} value(s) run past the end of the "
                              "parameter section")
    end = data_end + 1 + _description_length(path, where, section[data_end])
    return end, (kind, shape, section[data_start:data_end])


def _description_length(path: Path, where: str, byte: int) -> int:
    if byte > 127:
        # ezc3d reads this byte as signed: a negative length would make it read past the file.
        raise structure_error(path, where, f"description length {byte} (at most 127)")
    return byte


def _check_scalars(path: Path, parameters: dict) -> None:
    for group_name, names in _SCALARS.items():
        for name in names:
            entry = parameters.get((group_name, name))
            if entry is not None and (entry[0] == -1 or not entry[2]):
                raise structure_error(path, f"parameter {group_name}:{name}", "it must hold a "
                                      "number, and it holds none")
