"""Writes the PNGs the hostile-input test feeds to `vibrobed compare` (standard library only):
small.png (4×4 RGB), huge.png (a header claiming 65535×65535 over a few bytes of data) and bomb.png
(9000×9000 grey zeros that inflate from about 80 KB to 81 MB) and big.png (4096×4097 grey zeros, just
over compare's default of 16 Mpixel, from about 16 KB)."""
import os
import struct
import sys
import zlib


def chunk(kind, data):
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)


def png(width, height, colour, idat):
    ihdr = struct.pack(">IIBBBBB", width, height, 8, colour, 0, 0, 0)
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", idat) + chunk(b"IEND", b"")


def main(out):
    rows = b"".join(b"\x00" + bytes([40 * y, 10, 200] * 4) for y in range(4))
    with open(os.path.join(out, "small.png"), "wb") as f:
        f.write(png(4, 4, 2, zlib.compress(rows)))
    with open(os.path.join(out, "huge.png"), "wb") as f:
        f.write(png(65535, 65535, 2, zlib.compress(b"\x00" * 64)))
    z = zlib.compressobj(9)
    row = b"\x00" * 9001
    idat = b"".join(z.compress(row) for _ in range(9000)) + z.flush()
    with open(os.path.join(out, "bomb.png"), "wb") as f:
        f.write(png(9000, 9000, 0, idat))
    z = zlib.compressobj(9)
    row = b"\x00" * 4097
    idat = b"".join(z.compress(row) for _ in range(4097)) + z.flush()
    with open(os.path.join(out, "big.png"), "wb") as f:
        f.write(png(4096, 4097, 0, idat))


if __name__ == "__main__":
    main(sys.argv[1])
