"""The uncompressed record stream of an MCAP file's chunks, concatenated: what the writer hands
zstd, so that `zstd -b` measures the compression alone at each level (benches/README.md,
"MCAP against Parquet").

    python tools/mcap_chunk_records.py run.mcap records.bin   # needs `pip install zstandard`
"""

import struct
import sys

import zstandard

MAGIC = b"\x89MCAP0\r\n"
CHUNK = 0x06


def chunk_records(data: bytes):
    if data[:8] != MAGIC:
        raise SystemExit("not an MCAP file: bad magic")
    pos = 8
    while pos + 9 <= len(data):
        op = data[pos]
        (length,) = struct.unpack_from("<Q", data, pos + 1)
        body = data[pos + 9 : pos + 9 + length]
        pos += 9 + length
        if op != CHUNK:
            continue
        _start, _end, size, _crc = struct.unpack_from("<QQQI", body, 0)
        (name_len,) = struct.unpack_from("<I", body, 28)
        compression = body[32 : 32 + name_len].decode()
        at = 32 + name_len
        (records_len,) = struct.unpack_from("<Q", body, at)
        records = body[at + 8 : at + 8 + records_len]
        if compression == "zstd":
            records = zstandard.ZstdDecompressor().decompress(records, max_output_size=size)
        elif compression != "":
            raise SystemExit(f"chunk compression {compression!r} is not zstd")
        yield records


def main() -> None:
    if len(sys.argv) != 3:
        raise SystemExit(__doc__)
    with open(sys.argv[1], "rb") as f:
        data = f.read()
    with open(sys.argv[2], "wb") as out:
        n = 0
        for records in chunk_records(data):
            out.write(records)
            n += len(records)
    print(f"{n} bytes of chunk records")


if __name__ == "__main__":
    main()
