"""A small PNG reader for the render tests (no Pillow): 8-bit grey, RGB or RGBA, non-interlaced,
as ParaView's SaveScreenshot writes them. Follows the PNG specification (W3C, 2nd ed.):
chunks, zlib-compressed IDAT, per-row filters 0-4 with the Paeth predictor."""

import struct
import zlib

import numpy as np

SIGNATURE = b"\x89PNG\r\n\x1a\n"
CHANNELS = {0: 1, 2: 3, 4: 2, 6: 4}  # colour type: samples per pixel


class PngError(Exception):
    pass


def png_size(path):
    """(width, height) from the IHDR chunk, without decoding the image."""
    data = open(path, "rb").read(33)
    if data[:8] != SIGNATURE or data[12:16] != b"IHDR":
        raise PngError(f"{path}: not a PNG file")
    return struct.unpack(">II", data[16:24])


def read_png(path):
    """The image as a uint8 array of shape (height, width, channels)."""
    data = open(path, "rb").read()
    if data[:8] != SIGNATURE:
        raise PngError(f"{path}: not a PNG file")
    pos, header, idat = 8, None, []
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        crc = struct.unpack(">I", data[pos + 8 + length:pos + 12 + length])[0]
        if zlib.crc32(kind + body) != crc:
            raise PngError(f"{path}: bad CRC in chunk {kind!r}")
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat.append(body)
        elif kind == b"IEND":
            break
        pos += 12 + length
    if header is None:
        raise PngError(f"{path}: no IHDR chunk")
    width, height, depth, colour, _, _, interlace = header
    if depth != 8 or colour not in CHANNELS or interlace != 0:
        raise PngError(f"{path}: unsupported PNG (bit depth {depth}, colour type {colour}, "
                       f"interlace {interlace}); expected 8-bit, non-interlaced")
    bpp = CHANNELS[colour]
    raw = zlib.decompress(b"".join(idat))
    stride = width * bpp
    if len(raw) != height * (stride + 1):
        raise PngError(f"{path}: image data has {len(raw)} bytes, expected {height * (stride + 1)}")

    rows = np.frombuffer(raw, dtype=np.uint8).reshape(height, stride + 1)
    out = np.zeros((height, stride), dtype=np.uint8)
    previous = np.zeros(stride, dtype=np.int64)
    for y in range(height):
        kind, line = rows[y, 0], rows[y, 1:].astype(np.int64)
        if kind == 0:  # None
            current = line
        elif kind == 1:  # Sub: a running sum along each channel
            current = np.cumsum(line.reshape(width, bpp), axis=0).reshape(stride) & 0xFF
        elif kind == 2:  # Up
            current = (line + previous) & 0xFF
        elif kind in (3, 4):  # Average, Paeth: need the reconstructed left neighbour
            current = _sequential(kind, line.tolist(), previous.tolist(), bpp)
        else:
            raise PngError(f"{path}: row {y} has unknown filter type {kind}")
        out[y] = current
        previous = current
    return out.reshape(height, width, bpp)


def _sequential(kind, line, up, bpp):
    """Reverses the Average (3) or Paeth (4) filter of one row (plain Python: each sample
    depends on the one reconstructed before it)."""
    cur = [0] * len(line)
    for x, value in enumerate(line):
        a = cur[x - bpp] if x >= bpp else 0
        b = up[x]
        if kind == 3:
            predictor = (a + b) >> 1
        else:
            c = up[x - bpp] if x >= bpp else 0
            p = a + b - c
            pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
            predictor = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
        cur[x] = (value + predictor) & 0xFF
    return np.array(cur, dtype=np.int64)
