#!/usr/bin/env python3
"""Probes a running `dtgcal emulator --tcp` the way issue 29's campaign did (docs/reliability.md).

  emulator_probe.py HOST:PORT reconnect [N]   N cycles of connect, *IDN?, close; counts the
                                              cycles answered with the busy reply (ERR -200)
  emulator_probe.py HOST:PORT fetch FIRST,MIN,MAX
                                              one DATA:FETCH?; prints the record count and the
                                              first and last seq of a block, or the error reply

Exit 0 when every reconnection was served / the fetch was answered; 1 otherwise.
"""
import socket
import struct
import sys

RECORD_BYTES = 32  # u64 seq, f64 t_s, f64 Jx_mA, f64 Jy_mA (docs/protocol.md)


def connect(address):
    host, port = address.rsplit(":", 1)
    return socket.create_connection((host, int(port)), timeout=30)


def read_reply(sock):
    """One framed reply: ('line', payload) or ('block', data); CRC not checked (a probe)."""
    buf = b""
    while True:
        if buf.startswith(b"#") and len(buf) >= 2:
            digits = int(buf[1:2])
            if len(buf) >= 2 + digits:
                length = int(buf[2:2 + digits])
                end = 2 + digits + length + 6  # data, '*CCCC', '\n'
                if len(buf) >= end:
                    return "block", buf[2 + digits:2 + digits + length]
        elif b"\n" in buf:
            return "line", buf[:buf.index(b"\n")].rsplit(b"*", 1)[0].decode()
        chunk = sock.recv(1 << 20)
        if not chunk:
            return "eof", buf
        buf += chunk


def reconnect(address, cycles):
    served = busy = other = 0
    for _ in range(cycles):
        with connect(address) as s:
            s.sendall(b"*IDN?\n")
            kind, payload = read_reply(s)
        if kind == "line" and payload.startswith("DTGLAB,"):
            served += 1
        elif kind == "line" and payload.startswith("ERR -200,"):
            busy += 1
        else:
            other += 1
    print(f"{cycles} reconnections: {served} served, {busy} busy, {other} other")
    return 0 if served == cycles else 1


def fetch(address, args):
    with connect(address) as s:
        s.sendall(f"DATA:FETCH? {args}\n".encode())
        kind, payload = read_reply(s)
    if kind != "block":
        print(f"{kind}: {payload}")
        return 0 if kind == "line" else 1
    n = len(payload) // RECORD_BYTES
    seqs = [struct.unpack_from("<Q", payload, i * RECORD_BYTES)[0] for i in (0, n - 1)] if n else []
    print(f"{n} records" + (f", seq {seqs[0]}..{seqs[1]}" if n else ""))
    return 0


def main(argv):
    if len(argv) < 3 or argv[2] not in ("reconnect", "fetch"):
        print(__doc__, file=sys.stderr)
        return 2
    if argv[2] == "reconnect":
        return reconnect(argv[1], int(argv[3]) if len(argv) > 3 else 200)
    if len(argv) != 4:
        print(__doc__, file=sys.stderr)
        return 2
    return fetch(argv[1], argv[3])


if __name__ == "__main__":
    sys.exit(main(sys.argv))
