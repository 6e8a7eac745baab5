#!/usr/bin/python3
"""The SecOC authenticator computed independently, from docs/security.md ("Authenticator and
freshness") alone, with python3-cryptography's AES-CMAC, and compared with what the firmware's
Authenticator (mbedTLS) prints for the same frames (authenticator_frames_main.cpp).

    MAC input = data id (2 bytes, big-endian) | payload | freshness (6 bytes, big-endian)
    tag       = the first mac_bits bits of AES-128-CMAC(key, MAC input)

Usage: authenticator_crosscheck.py PROGRAM. Exits 0 when every frame agrees."""
import subprocess
import sys

from cryptography.hazmat.primitives import cmac
from cryptography.hazmat.primitives.ciphers import algorithms


def authenticator(key, data_id, payload, freshness, mac_bits):
    c = cmac.CMAC(algorithms.AES(key))
    c.update(data_id.to_bytes(2, "big") + payload + freshness.to_bytes(6, "big"))
    full = int.from_bytes(c.finalize(), "big")
    tag = full >> (128 - mac_bits) << (128 - mac_bits)  # the most significant bits, the rest 0
    return tag.to_bytes(16, "big")[: (mac_bits + 7) // 8]


def main():
    out = subprocess.run([sys.argv[1]], check=True, capture_output=True, text=True).stdout
    key = None
    frames = 0
    failures = 0
    for line in out.splitlines():
        fields = line.split()
        if fields[0] == "KEY":
            key = bytes.fromhex(fields[1])
            continue
        _, data_id, payload, freshness, mac_bits, wire_bits, tag = fields
        payload = b"" if payload == "-" else bytes.fromhex(payload)
        expected = authenticator(key, int(data_id, 16), payload, int(freshness), int(mac_bits))
        frames += 1
        if expected.hex() != tag:
            failures += 1
            print(f"MISMATCH {line}: expected tag {expected.hex()}")
        else:
            print(f"ok {data_id} freshness {freshness} ({wire_bits} on the wire) tag {tag}")
    if frames == 0:
        print("no frames printed")
        return 1
    print(f"{frames - failures} passed, {failures} failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
