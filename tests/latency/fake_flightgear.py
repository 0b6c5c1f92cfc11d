#!/usr/bin/env python3
"""A stand-in for FlightGear's native-FDM input and output channels, for tests on machines
without FlightGear (or without a GPU to draw it at a useful rate).

It does per "drawn frame", at --fps, what FlightGear 2020.3's FGNativeFDM does
(src/Network/native_fdm.cxx): the input channel reads every FGNetFDM packet waiting on its UDP
socket and copies each into the properties (the last one wins), then the output channel
(--native-fdm=socket,out) writes the properties back as one FGNetFDM packet: position,
attitude and the engine values, among them tit[0], which carries hsim's frame tag. FlightGear
itself also extrapolates the position between packets and draws; this does neither.

  fake_flightgear.py --in-port 5500 --out-port 5502 [--fps 30] [--duration-s 20]
"""
import argparse
import select
import socket
import struct
import time

SIZE = 408
VERSION = 24


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--in-port", type=int, required=True)
    ap.add_argument("--out-port", type=int, required=True)
    ap.add_argument("--fps", type=float, default=30.0)
    ap.add_argument("--duration-s", type=float, default=20.0)
    a = ap.parse_args()
    rx = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    rx.bind(("127.0.0.1", a.in_port))
    rx.setblocking(False)
    tx = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    # FlightGear's state before any packet: its start position, engine values 0.
    state = bytearray(struct.pack(">I", VERSION) + bytes(SIZE - 4))
    period = 1.0 / a.fps
    end = time.monotonic() + a.duration_s
    next_frame = time.monotonic()
    while time.monotonic() < end:
        while True:  # the input channel: every waiting packet, in order
            try:
                pkt = rx.recv(2048)
            except BlockingIOError:
                break
            if len(pkt) == SIZE and struct.unpack_from(">I", pkt, 0)[0] == VERSION:
                state[:] = pkt
        # The output channel: the properties as FGProps2NetFDM writes them (the fields hsim sends
        # come back as they were received).
        try:
            tx.sendto(bytes(state), ("127.0.0.1", a.out_port))
        except OSError:
            pass  # nobody listening yet, as FlightGear logs "Error writing data" and goes on
        next_frame += period
        delay = next_frame - time.monotonic()
        if delay > 0:
            select.select([], [], [], delay)
        else:
            next_frame = time.monotonic()


if __name__ == "__main__":
    main()
