"""Reader/writer of the RN-Net model file format (the C++ side is pipeline/rnnet/model_file.cpp).

Layout (little endian): magic b"RNNETMDL" (8 bytes), u32 format version, u32 CRC-32 (zlib's)
of the payload, u64 payload length, then the payload: u64 JSON length, the JSON graph (UTF-8),
and the tensor blob that the JSON's {"dtype", "shape", "offset", "bytes"} records point into.
"""
import json
import struct
import zlib

MAGIC = b"RNNETMDL"
VERSION = 1


def write_model(path, graph, blob):
    text = json.dumps(graph, separators=(",", ":")).encode("utf-8")
    payload = struct.pack("<Q", len(text)) + text + bytes(blob)
    header = MAGIC + struct.pack("<IIQ", VERSION, zlib.crc32(payload) & 0xFFFFFFFF, len(payload))
    with open(path + ".tmp", "wb") as f:
        f.write(header + payload)
    import os
    os.replace(path + ".tmp", path)


def read_model(path):
    with open(path, "rb") as f:
        data = f.read()
    if data[:8] != MAGIC:
        raise ValueError(f"{path}: not an RN-Net model file")
    version, crc, length = struct.unpack("<IIQ", data[8:24])
    payload = data[24:24 + length]
    if version != VERSION or len(payload) != length or zlib.crc32(payload) != crc:
        raise ValueError(f"{path}: bad version, length or checksum")
    (jlen,) = struct.unpack("<Q", payload[:8])
    return json.loads(payload[8:8 + jlen]), payload[8 + jlen:]
