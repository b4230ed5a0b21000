#!/usr/bin/env python3
"""The bridge's irpos/can_status as it crosses the TAP link of soak_tap.sh, read off the wire.

The dashboard's status shows the bridge's sent and dropped fixes but not fixes_skipped (fixes
replaced in the latest-wins slot before the CAN thread took them), and the bridge's "stopped:"
line has no skipped count either; without it a difference between the fixes the service
published and those the bridge took cannot be told apart from fixes lost on the way. This reads
every frame on tap0 (a packet socket, in the soak's network namespace), finds the RTPS DATA
submessages from UML (10.213.0.2) that are a CanStatus (idl/irpos_msgs/msg/CanStatus.idl, CDR
or XCDR2, either byte order), and appends one CSV row per sample:
  wall_s, stamp_s, received, sent, skipped, dropped, frames_sent, uptime_s, to_uml, from_uml
(to_uml/from_uml: IPv4 UDP packets each way so far). Stops when tap0 goes away.
  ip netns exec NS python3 can_status_capture.py OUT.csv
"""
import socket
import struct
import sys
import time

UML = '10.213.0.2'
HOST = '10.213.0.1'
DATA = 0x15  # RTPS submessage id


def can_status(payload):
    """Decodes a serialized payload (encapsulation header first); None if not a CanStatus."""
    if len(payload) < 4:
        return None
    enc = struct.unpack_from('>H', payload, 0)[0]
    if enc not in (0x0000, 0x0001, 0x0006, 0x0007):  # CDR_BE/LE, PLAIN_CDR2_BE/LE
        return None
    buf = payload[4:]
    order = '<' if enc & 1 else '>'
    max_align = 4 if enc >= 0x0006 else 8  # XCDR2 aligns 8-byte values to 4
    pos = 0

    def get(fmt, size):
        nonlocal pos
        a = min(size, max_align)
        pos = (pos + a - 1) // a * a
        value = struct.unpack_from(order + fmt, buf, pos)[0]
        pos += size
        return value

    def string():
        nonlocal pos
        n = get('I', 4)
        if n == 0 or pos + n > len(buf):
            raise ValueError('bad string')
        text = buf[pos:pos + n - 1].decode()
        pos += n
        return text

    try:
        sec, nanosec = get('i', 4), get('I', 4)
        string()  # header.frame_id
        interface, link = string(), string()
        get('B', 1), get('B', 1), get('d', 8)  # bridge_state, publisher_alive, fix_age_s
        counters = [get('Q', 8) for _ in range(12)]  # fixes_received .. reconnects
        string()  # last_error
        uptime = get('d', 8)
    except (ValueError, struct.error, UnicodeDecodeError):
        return None
    if link not in ('up', 'down', 'no_af_can') or not interface:
        return None
    return sec + nanosec / 1e9, counters, uptime


def data_payloads(rtps):
    """The serialized payloads of the DATA submessages of one RTPS message."""
    pos = 20  # the RTPS header
    while pos + 4 <= len(rtps):
        kind, flags = rtps[pos], rtps[pos + 1]
        order = '<' if flags & 1 else '>'
        length = struct.unpack_from(order + 'H', rtps, pos + 2)[0]
        body = rtps[pos + 4:pos + 4 + length] if length else rtps[pos + 4:]
        if kind == DATA and flags & 4 and len(body) >= 4:
            at = 4 + struct.unpack_from(order + 'H', body, 2)[0]
            if flags & 2:  # inline QoS: a parameter list up to PID_SENTINEL
                while at + 4 <= len(body):
                    pid, size = struct.unpack_from(order + 'HH', body, at)
                    at += 4 + size
                    if pid == 1:
                        break
            yield body[at:]
        if not length:
            return
        pos += 4 + length


def main():
    if len(sys.argv) != 2:
        sys.exit('usage: can_status_capture.py OUT.csv')
    sock = socket.socket(socket.AF_PACKET, socket.SOCK_RAW, socket.ntohs(0x0003))
    sock.bind(('tap0', 0))
    sock.settimeout(5)
    to_uml = from_uml = 0
    with open(sys.argv[1], 'w', buffering=1) as out:
        out.write('wall_s,stamp_s,received,sent,skipped,dropped,frames_sent,uptime_s,to_uml,from_uml\n')
        while True:
            try:
                frame = sock.recv(65535)
            except socket.timeout:
                continue
            except OSError:  # tap0 deleted with the namespace
                return
            if len(frame) < 42 or frame[12:14] != b'\x08\x00' or frame[23] != 17:
                continue  # not IPv4 UDP
            src = socket.inet_ntoa(frame[26:30])
            if src == HOST:
                to_uml += 1
                continue
            if src != UML:
                continue
            from_uml += 1
            if struct.unpack_from('>H', frame, 20)[0] & 0x3fff:
                continue  # an IP fragment: a CanStatus fits one datagram
            udp = frame[14 + (frame[14] & 15) * 4 + 8:]
            if udp[:4] != b'RTPS':
                continue
            for payload in data_payloads(udp):
                status = can_status(payload)
                if status:
                    stamp, c, uptime = status
                    out.write(f'{time.time():.3f},{stamp:.3f},{c[0]},{c[1]},{c[2]},{c[3]},'
                              f'{c[4]},{uptime:.1f},{to_uml},{from_uml}\n')


if __name__ == '__main__':
    main()
