#!/usr/bin/env python3
"""hsim run takes the rig file's [visual] section: a mission started with a rig file whose
[visual] section names a FlightGear FDM destination (one frame in 2) and a FlightGear ship
destination (with its divisor, origin and callsign; the ship model left to its default) sends
both streams there, at those rates, placed at that origin; the helicopter's and the ship's poses decoded from the wire
equal the run's history.csv at the same sim time; and a bad [visual] key is refused with
file:line: key. Both streams are decoded from the documented layouts (FlightGear
src/Network/net_fdm.hxx and src/MultiPlayer/mpmessages.hxx) with struct, independently of hsim.

Usage: check_run_rig_visual.py HSIM"""
import csv
import json
import math
import os
import socket
import struct
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
hsim = sys.argv[1]
LAT0, LON0 = 43.10, 5.90  # off Toulon
DIVISOR = 12
DEFAULT_MODEL = "Models/Maritime/Military/OliverPerryFFG.xml"


def fail(what):
    print("FAIL:", what)
    sys.exit(1)


# ---- the globe (WGS-84) and hsim's flat-earth mapping (hal/visual_geodesy.hpp)
A = 6378137.0
FL = 1.0 / 298.257223563
E2 = FL * (2.0 - FL)


def radii(lat):
    s = math.sin(lat)
    w = 1.0 - E2 * s * s
    return A * (1.0 - E2) / w ** 1.5, A / math.sqrt(w)  # meridian, prime vertical


def ned_of(lat, lon):
    rm, rn = radii(math.radians(LAT0))
    return (lat - math.radians(LAT0)) * rm, (lon - math.radians(LON0)) * rn * math.cos(math.radians(LAT0))


def geodetic(x, y, z):
    lon = math.atan2(y, x)
    p = math.hypot(x, y)
    lat = math.atan2(z, p * (1.0 - E2))
    for _ in range(10):
        rn = A / math.sqrt(1.0 - E2 * math.sin(lat) ** 2)
        alt = p / math.cos(lat) - rn
        lat = math.atan2(z, p * (1.0 - E2 * rn / (rn + alt)))
    return lat, lon, alt


def qmul(a, b):
    return (a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
            a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
            a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
            a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0])


def q_ecef_ned(lat, lon):
    hz, hy = 0.5 * lon, 0.5 * (-0.5 * math.pi - lat)
    return qmul((math.cos(hz), 0.0, 0.0, math.sin(hz)), (math.cos(hy), 0.0, math.sin(hy), 0.0))


def euler(q):
    w, x, y, z = q
    roll = math.atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    pitch = math.asin(max(-1.0, min(1.0, 2 * (w * y - z * x))))
    yaw = math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
    return roll, pitch, yaw


def from_angle_axis(v):
    ang = math.sqrt(sum(c * c for c in v))
    if ang == 0.0:
        return (1.0, 0.0, 0.0, 0.0)
    s = math.sin(0.5 * ang) / ang
    return (math.cos(0.5 * ang), v[0] * s, v[1] * s, v[2] * s)


def wrap_deg(a):
    return (a + 180.0) % 360.0 - 180.0


def receiver():
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    s.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 8 << 20)
    s.bind(("127.0.0.1", 0))
    s.setblocking(False)
    return s


def drain(s):
    out = []
    while True:
        try:
            out.append(s.recv(4096))
        except BlockingIOError:
            return out


with open(os.path.join(ROOT, "config", "rig", "default.toml")) as f:
    default_rig = f.read()
fdm_rx, mp_rx = receiver(), receiver()
visual = f"""
[visual]
divisor = {DIVISOR}
origin_latitude_deg = {LAT0}
origin_longitude_deg = {LON0}

[[visual.destination]]
protocol = "flightgear-fdm"
port = {fdm_rx.getsockname()[1]}
every_frames = 2

[[visual.destination]]
protocol = "flightgear-ship"
port = {mp_rx.getsockname()[1]}

[visual.flightgear]
ship_callsign = "FREMM"
"""
with tempfile.TemporaryDirectory() as tmp:
    rig = os.path.join(tmp, "rig.toml")
    with open(rig, "w") as f:
        f.write(default_rig + visual)
    rep = os.path.join(tmp, "run")
    res = subprocess.run([hsim, "run", "--fast", "--json", "--no-plots", "--duration-s", "8", "--rig", rig,
                          "--report", rep], capture_output=True, text=True, timeout=300, cwd=ROOT)
    if res.returncode != 0:
        fail(f"hsim run --rig with [visual]: exit {res.returncode}: {res.stderr}")
    summary = json.loads(res.stdout)
    with open(os.path.join(rep, "history.csv")) as f:
        rows = {round(float(r["t_s"]), 4): r for r in csv.DictReader(f)}
    visual_task = [t for t in summary["executive"]["tasks"] if t["name"] == "visual"]
    if not visual_task or visual_task[0]["divisor"] != DIVISOR:
        fail(f"the visual task does not run at [visual] divisor {DIVISOR}: {visual_task}")
    fdm, mp = drain(fdm_rx), drain(mp_rx)

    # A bad key of [visual] names the file, the line and the key.
    bad = os.path.join(tmp, "bad.toml")
    with open(bad, "w") as f:
        f.write(default_rig + "\n[visual]\ndivisor = 0\n")
    res = subprocess.run([hsim, "run", "--fast", "--no-plots", "--rig", bad, "--report", os.path.join(tmp, "bad")],
                         capture_output=True, text=True, timeout=120, cwd=ROOT)
    line = default_rig.count("\n") + 3
    if res.returncode == 0 or f"bad.toml:{line}: visual.divisor" not in res.stderr:
        fail(f"a bad [visual] key: exit {res.returncode}, stderr {res.stderr!r} (expected bad.toml:{line}: visual.divisor)")

frames = visual_task[0]["releases"]
# The helicopter's stream gets one frame in 2 (every_frames), the ship's every frame.
if not (fdm and mp and len(mp) == frames and len(fdm) == (frames + 1) // 2):
    fail(f"{len(fdm)} FDM and {len(mp)} ship datagrams for {frames} visual frames (expected {(frames + 1) // 2} and {frames})")

# The sim time of frame k: FGNetFDM carries none, the ship's message of the same frame does
# (both destinations are sent in one frame, in order; loopback keeps each stream's order).
frame_time = [struct.unpack_from(">d", pkt, 128)[0] for pkt in mp]

# The helicopter: FGNetFDM v24, network byte order: version, padding, lon, lat, alt, agl, phi, theta, psi.
checked = 0
for k, pkt in enumerate(fdm):
    if len(pkt) != 408:
        fail(f"FDM datagram of {len(pkt)} bytes")
    version, _, lon, lat, alt, agl, phi, theta, psi = struct.unpack_from(">II3d4f", pkt, 0)
    if version != 24:
        fail(f"FDM version {version}")
    t = round(frame_time[2 * k], 4)
    r = rows.get(t)
    if r is None:
        continue
    north, east = ned_of(lat, lon)
    if abs(north - float(r["north_m"])) > 0.01 or abs(east - float(r["east_m"])) > 0.01 or \
            abs(alt + float(r["down_m"])) > 0.01:
        fail(f"t {t}: helicopter at {north:.3f} N {east:.3f} E {alt:.3f} up on the wire, "
             f"{r['north_m']} N {r['east_m']} E {-float(r['down_m']):.3f} up in history.csv")
    for got, want in ((phi, r["roll_deg"]), (theta, r["pitch_deg"]), (psi, r["heading_deg"])):
        if abs(wrap_deg(math.degrees(got) - float(want))) > 0.002:
            fail(f"t {t}: helicopter attitude {math.degrees(got):.4f} deg on the wire, {want} in history.csv")
    checked += 1
if checked < 0.9 * len(fdm):
    fail(f"only {checked} of {len(fdm)} FDM frames had a history row at their time")

# The ship: multiplayer position message (XDR): header, model, time, lag, ECEF position, angle-axis.
checked = 0
for pkt in mp:
    if len(pkt) != 232:
        fail(f"ship datagram of {len(pkt)} bytes")
    magic, _, msg_id, length = struct.unpack_from(">4I", pkt, 0)
    callsign = pkt[24:32].split(b"\0")[0].decode()
    model = pkt[32:128].split(b"\0")[0].decode()
    if (magic, msg_id, length, callsign, model) != (0x46474653, 7, 232, "FREMM", DEFAULT_MODEL):
        fail(f"ship message header {hex(magic)} id {msg_id} length {length} callsign {callsign} model {model}")
    t_sim, _lag, x, y, z = struct.unpack_from(">5d", pkt, 128)
    aa = struct.unpack_from(">3f", pkt, 168)
    lat, lon, alt = geodetic(x, y, z)
    r = rows.get(round(t_sim, 4))
    if r is None:
        continue
    north, east = ned_of(lat, lon)
    if abs(north - float(r["ship_north_m"])) > 0.01 or abs(east - float(r["ship_east_m"])) > 0.01 or abs(alt) > 0.01:
        fail(f"t {t_sim}: ship at {north:.3f} N {east:.3f} E {alt:.3f} up on the wire, "
             f"{r['ship_north_m']} N {r['ship_east_m']} E in history.csv")
    qc = q_ecef_ned(lat, lon)
    q_ship = qmul((qc[0], -qc[1], -qc[2], -qc[3]), from_angle_axis(aa))
    roll, pitch, yaw = (math.degrees(a) for a in euler(q_ship))
    # Roll and pitch are the deck's; the heading in history.csv is the low-frequency one
    # (the wave-frequency yaw of sea state 5 adds a fraction of a degree).
    if abs(roll - float(r["ship_roll_deg"])) > 0.01 or abs(pitch - float(r["ship_pitch_deg"])) > 0.01 or \
            abs(wrap_deg(yaw - float(r["ship_heading_deg"]))) > 1.0:
        fail(f"t {t_sim}: ship attitude {roll:.3f} {pitch:.3f} {yaw:.3f} deg on the wire, "
             f"{r['ship_roll_deg']} {r['ship_pitch_deg']} {r['ship_heading_deg']} in history.csv")
    checked += 1
if checked < 0.9 * len(mp):
    fail(f"only {checked} of {len(mp)} ship frames had a history row at their time")
print(f"ok: {len(fdm)} FDM (one frame in 2) and {len(mp)} ship datagrams from the rig file's [visual] section, at divisor {DIVISOR}, "
      f"placed at {LAT0} N {LON0} E, equal to history.csv")
