#!/usr/bin/env python3
"""No datagram from a stranger moves hsim (config/rig/README.md, "What each link listens on").

A second network namespace, made here (ip netns, a veth pair), holds two addresses on the
veth network: 10.231.<k>.3, the rig computer (tools/rig-sim as motion platform and control
loader, and the allowed UDP stick), and 10.231.<k>.2, a stranger. hsim runs in real time in the
first namespace with its UDP inceptor, its loader link and its motion link bound to
10.231.<k>.1, the pilot's stick from the UDP inceptor (autopilot off). The stranger sends
well-formed datagrams to every port hsim has open on that address: inceptor samples with the
stick hard over, loader reports with the stick hard over and every button pressed, motion
datagrams. Checked from summary.json and history.csv:
- the UDP inceptor accepted only the rig computer's samples (the stranger's all rejected);
- the loader link took the rig-sim loader's reports and rejected every one of the stranger's;
- the motion link counted the stranger's datagrams as rejected;
- the pilot's stick in history.csv never took the stranger's values.
Needs root (CAP_NET_ADMIN) and iproute2; otherwise it says why and exits 77 (skipped).

Usage: check_strangers.py HSIM RIG_SIM"""
import csv
import json
import os
import shutil
import struct
import subprocess
import sys
import tempfile
import time

hsim, rig_sim = sys.argv[1], sys.argv[2]
HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
K = os.getpid() % 200 + 20
NS = f"hsimstr{os.getpid()}"
VA, VB = f"hsa{os.getpid() % 100000}", f"hsb{os.getpid() % 100000}"
HOST, RIG, STRANGER = f"10.231.{K}.1", f"10.231.{K}.3", f"10.231.{K}.2"
INCEPTOR_PORT = 47311
HSIN = struct.Struct("<4sHHIIqffffQII")  # docs/udp-inceptor.md, version 1, 56 bytes


def fail(what):
    print("FAIL:", what)
    sys.exit(1)


def sh(*args, check=True):
    p = subprocess.run(list(args), capture_output=True, text=True)
    if check and p.returncode != 0:
        raise RuntimeError(f"{' '.join(args)}: {p.stderr.strip()}")
    return p


def setup():
    sh("ip", "netns", "add", NS)
    sh("ip", "link", "add", VA, "type", "veth", "peer", "name", VB)
    sh("ip", "link", "set", VB, "netns", NS)
    sh("ip", "addr", "add", f"{HOST}/24", "dev", VA)
    sh("ip", "link", "set", VA, "up")
    for addr in (RIG, STRANGER):
        sh("ip", "-n", NS, "addr", "add", f"{addr}/24", "dev", VB)
    sh("ip", "-n", NS, "link", "set", VB, "up")
    sh("ip", "-n", NS, "link", "set", "lo", "up")


def teardown():
    sh("ip", "link", "del", VA, check=False)
    sh("ip", "netns", "del", NS, check=False)


def loader_report(seq):
    """An HSCL report (docs/control-loading.md): the sticks at 0.2 m, every button pressed."""
    head = b"HSCL" + struct.pack("<HBB", 1, 2, 0)
    body = struct.pack("<IqIII", seq, 0, 0, 0, 0xFF)
    axes = b"".join(struct.pack("<4f", 0.2, 0.0, 50.0, 0.0) for _ in range(4))
    return head + body + axes  # 96 bytes


def in_ns(code):
    """A Python sender inside the namespace."""
    return subprocess.Popen(["ip", "netns", "exec", NS, sys.executable, "-c", code])


def hsim_ports(pid):
    """UDP ports hsim has bound on HOST."""
    out = sh("ss", "-uanpH").stdout
    ports = set()
    for line in out.splitlines():
        if f"pid={pid}," in line:
            local = line.split()[3]
            addr, _, port = local.rpartition(":")
            if addr == HOST:
                ports.add(int(port))
    return ports


if os.geteuid() != 0 or shutil.which("ip") is None or shutil.which("ss") is None:
    print("skipped: needs root and iproute2 (ip, ss) to make a network namespace")
    sys.exit(77)
try:
    setup()
except RuntimeError as e:
    teardown()
    print(f"skipped: cannot make a network namespace here ({e})")
    sys.exit(77)

procs = []
try:
    with tempfile.TemporaryDirectory() as tmp:
        rig = os.path.join(tmp, "rig.toml")
        with open(rig, "w") as f:
            f.write(f"""[rig]
name = "strangers"
failsafe = "hold_attitude"

[[device]]
name = "stick"
kind = "udp"
bind_address = "{HOST}"
port = {INCEPTOR_PORT}
peers = "{RIG}"
period_ms = 10.0

[motion]
engage_at_start = true

[motion.output]
host = "{RIG}"
bind_address = "{HOST}"

[loading.link]
host = "{RIG}"
bind_address = "{HOST}"
""")
        rs = subprocess.Popen(["ip", "netns", "exec", NS, rig_sim, "--bind", RIG, "--host", HOST, "--duration-s", "40",
                               "--log", os.path.join(tmp, "rig.jsonl")])
        procs.append(rs)
        # The rig computer's stick: centred, 100 Hz.
        procs.append(in_ns(f"""
import socket, struct, time
s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM); s.bind(("{RIG}", 0))
H = struct.Struct("{HSIN.format}"); seq = 0; end = time.time() + 30
while time.time() < end:
    seq += 1
    s.sendto(H.pack(b"HSIN", 1, 56, seq, 0x0F, time.monotonic_ns(), 0.0, 0.0, 0.5, 0.0, 0, 10000, 0), ("{HOST}", {INCEPTOR_PORT}))
    time.sleep(0.01)
"""))
        rep = os.path.join(tmp, "run")
        run = subprocess.Popen([hsim, "run", "--realtime", "--rig", rig, "--duration-s", "12", "--no-plots", "--quiet",
                                "--set", "mission.autopilot=false", "--report", rep, "--no-visual"],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=ROOT)
        procs.append(run)
        ports = set()
        for _ in range(200):
            ports = hsim_ports(run.pid)
            if len(ports) >= 3 or run.poll() is not None:
                break
            time.sleep(0.1)
        if len(ports) < 3:
            out, err = run.communicate(timeout=60) if run.poll() is not None else ("", "")
            fail(f"hsim has {sorted(ports)} open on {HOST}, expected the inceptor, loader and motion sockets; {err[-1500:]}")
        time.sleep(2.0)  # the run is flying
        # The stranger: to every port, well-formed datagrams of every protocol, for 4 s.
        stranger = in_ns(f"""
import socket, struct, time
s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM); s.bind(("{STRANGER}", 0))
H = struct.Struct("{HSIN.format}")
rep = bytes.fromhex("{loader_report(1).hex()}")
motion = b"HSMO" + struct.pack("<HBBIq6f6f", 1, 1, 3, 7, 0, *([0.0] * 6), *([0.6] * 6))  # docs/motion-output.md, 68 bytes
seq = 1 << 20; end = time.time() + 4
while time.time() < end:
    seq += 1
    for p in {sorted(ports)}:
        s.sendto(H.pack(b"HSIN", 1, 56, seq, 0x0F, time.monotonic_ns(), 1.0, -1.0, 1.0, 1.0, 0xFFFF, 10000, 0), ("{HOST}", p))
        s.sendto(rep[:8] + struct.pack("<I", seq) + rep[12:], ("{HOST}", p))
        s.sendto(motion, ("{HOST}", p))
    time.sleep(0.01)
""")
        stranger.wait(timeout=30)
        out, err = run.communicate(timeout=120)
        if run.returncode != 0:
            fail(f"hsim run exit {run.returncode}: {err[-2000:]}")
        with open(os.path.join(rep, "summary.json")) as f:
            s = json.load(f)
        with open(os.path.join(rep, "history.csv")) as f:
            rows = list(csv.DictReader(f))
finally:
    for p in procs:
        if p.poll() is None:
            p.terminate()
            try:
                p.wait(timeout=10)
            except subprocess.TimeoutExpired:
                p.kill()
    teardown()

src = s["inceptors"]["sources"][0]
sent_each = 400  # 4 s at 100 Hz, per port and protocol (some may be lost: at least half arrive)
if src["rejected"] < sent_each * 3 // 2:
    fail(f"the UDP inceptor rejected {src['rejected']} datagrams, expected the stranger's (about {sent_each * 3}): {src}")
if src["accepted"] == 0:
    fail(f"the rig computer's stick was not accepted: {src}")
lo, mo = s.get("loading", {}), s.get("motion", {})
if lo.get("reports", 0) == 0:
    fail(f"the loader link took no report from rig-sim: {lo}")
if lo.get("rejected_datagrams", 0) < sent_each * 3 // 2:
    fail(f"the loader link rejected {lo.get('rejected_datagrams')} datagrams: {lo}")
if mo.get("rejected_datagrams", 0) < sent_each * 3 // 2:
    fail(f"the motion link rejected {mo.get('rejected_datagrams')} datagrams: {mo}")
stick_cols = [c for c in ("pilot_lon", "pilot_lat", "pilot_col", "pilot_ped") if rows and c in rows[0]]
for r in rows:
    for c in stick_cols:
        if abs(float(r[c])) >= 0.999:
            fail(f"t {r['t_s']}: {c} = {r[c]}: the stranger's value reached the controls")
print(f"ok: {src['rejected']} inceptor, {lo['rejected_datagrams']} loader and {mo['rejected_datagrams']} motion datagrams "
      f"from {STRANGER} rejected; {src['accepted']} stick samples and {lo['reports']} loader reports from {RIG} taken")
