#!/usr/bin/env python3
"""hsim view --xr through the real OpenXR loader, against the test runtime
(tests/viewer/xr_test_runtime.cpp: Debian 12 has no OpenXR runtime): the
session comes up on the window's GLX context, both eyes are drawn into the
runtime's swapchains and submitted as one projection layer, the head's roll
tilts the horizon in each eye (fog off: a crisp horizon), the HUD is head-locked (in both eyes, at the
same place), and the viewer ends when the runtime ends the session. Then
the desktop window with a head tracker on opentrack's protocol: the
horizon follows the head's roll.

  check_view_xr.py HSIM RUNTIME_JSON
"""
import json
import math
import os
import socket
import struct
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from viewer_check import fail, free_port, png_rgb  # noqa: E402

HSIM, MANIFEST = sys.argv[1], sys.argv[2]
ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
HEAD_ROLL_DEG = 20.0
FRAMES = 20




def horizon_angle_deg(rows, w, h):
    """The angle of the line where the brightness falls most going down (sky to sea), right end up positive."""
    xs, ys = [], []
    for x in range(w // 5, 4 * w // 5, 8):
        best, row = 0, -1
        prev = None
        for y in range(h):
            r = rows[y]
            b = (r[4 * x] + r[4 * x + 1] + r[4 * x + 2]) / 3.0
            if prev is not None and prev - b > best:
                best, row = prev - b, y
            prev = b
        if best > 30:
            xs.append(x)
            ys.append(row)
    if len(xs) < 20:
        fail(f"no horizon in the eye's image ({len(xs)} columns)")
    n = len(xs)
    mx, my = sum(xs) / n, sum(ys) / n
    slope = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)
    return math.degrees(math.atan(-slope))


def hud_pixels(rows, w, h):
    """The set of HUD-green pixels (0x30FF30)."""
    out = set()
    for y in range(h):
        r = rows[y]
        for x in range(w):
            if r[4 * x + 1] > 200 and r[4 * x] < 90 and r[4 * x + 2] < 90:
                out.add((x, y))
    return out


KEEP = os.environ.get("HSIM_VIEW_KEEP")
with tempfile.TemporaryDirectory() as tmp:
    if KEEP:
        tmp = KEEP
    # A real run's scene and frames, with the helicopter put level at 500 ft, heading north, the ship out of sight.
    rx = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    rx.bind(("127.0.0.1", 0))
    rx.settimeout(0.5)
    run = subprocess.run([HSIM, "run", "--fast", "--no-plots", "--duration-s", "2", "--report", os.path.join(tmp, "run"),
                          "--visual-to", f"hsim-visual:127.0.0.1:{rx.getsockname()[1]}"], capture_output=True, text=True,
                         cwd=ROOT, timeout=120)
    if run.returncode != 0:
        fail(f"hsim run: {run.stderr}")
    stream = []
    try:
        while True:
            stream.append(rx.recv(4096))
    except socket.timeout:
        pass
    scene = next((d for d in stream if d[:4] == b"HSVD"), None)
    frame = next((d for d in stream if d[:4] == b"HSVF"), None)
    if scene is None or frame is None:
        fail("no scene or frame recorded")
    f = bytearray(frame)
    struct.pack_into("<3d4d3d", f, 128, 0.0, 0.0, -152.4, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    struct.pack_into("<3d4d", f, 424, -20000.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0)
    struct.pack_into("<3d", f, 552, -20055.0, 0.0, -6.0)

    port = free_port()
    report = os.path.join(tmp, "view.json")
    env = dict(os.environ, XR_RUNTIME_JSON=MANIFEST, HSIM_XR_TEST_FRAMES=str(FRAMES),
               HSIM_XR_TEST_POSE=f"0,0,{HEAD_ROLL_DEG}", HSIM_XR_TEST_OUT=tmp, LIBGL_ALWAYS_SOFTWARE="1")
    view = subprocess.Popen(["xvfb-run", "-a", "-n", "150", "-s", "-screen 0 800x600x24", HSIM, "view", "--xr",
                             "--listen", f"127.0.0.1:{port}", "--size", "800x450", "--duration-s", "60", "--visibility-m", "1e7",
                             "--report", report, "--quiet"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env=env)
    tx = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    seq = 1
    t0 = time.monotonic()
    while view.poll() is None and time.monotonic() - t0 < 60:
        struct.pack_into("<Q", f, 8, seq)
        struct.pack_into("<d", f, 24, seq * 0.0156)
        if seq % 16 == 1:
            tx.sendto(scene, ("127.0.0.1", port))
        tx.sendto(bytes(f), ("127.0.0.1", port))
        seq += 1
        time.sleep(0.0156)
    out, err = view.communicate(timeout=30)
    if view.returncode != 0:
        fail(f"hsim view --xr: exit {view.returncode}: {err}")
    if "stereo on the headset of OpenXR runtime hsim test runtime" not in err:
        fail(f"hsim view --xr did not open the stereo session: {err.strip()}")
    r = json.load(open(report))
    rt = json.load(open(os.path.join(tmp, "runtime.json")))
    print(f"viewer: {r['xr']}; runtime: {rt}")
    if not r["xr"]["stereo"] or r["xr"]["frames_submitted"] < FRAMES or rt["frames"] != FRAMES or rt["problems"]:
        fail(f"stereo frames: viewer {r['xr']}, runtime {rt}")
    if abs(rt["left_x"] + 0.032) > 0.002 or abs(rt["right_x"] - 0.032) > 0.002:
        fail(f"the eyes' poses submitted are not the located ones: {rt}")
    hud = {}
    for eye in ("left", "right"):
        w, h, rows = png_rgb(os.path.join(tmp, eye + ".png"))
        a = horizon_angle_deg(rows, w, h)
        hud[eye] = hud_pixels(rows, w, h)
        print(f"{eye} eye {w}x{h}: horizon at {a:+.2f} deg (head roll {HEAD_ROLL_DEG:+.0f}), {len(hud[eye])} HUD pixels")
        if abs(a - HEAD_ROLL_DEG) > 1.0:
            fail(f"{eye} eye: horizon at {a:.2f} deg, the head rolls {HEAD_ROLL_DEG} deg")
    common = len(hud["left"] & hud["right"])
    if min(len(hud["left"]), len(hud["right"])) < 500 or common < 0.95 * max(len(hud["left"]), len(hud["right"])):
        fail(f"the HUD is not head-locked: left {len(hud['left'])}, right {len(hud['right'])}, common {common}")

    # The desktop window with a head tracker: opentrack's "UDP over network" datagrams
    # (six little-endian doubles) roll the pilot's head; the horizon follows.
    port, tracker = free_port(), free_port()
    shot = os.path.join(tmp, "tracked.png")
    view = subprocess.Popen(["xvfb-run", "-a", "-n", "160", "-s", "-screen 0 800x600x24", HSIM, "view", "--listen",
                             f"127.0.0.1:{port}", "--head-tracker", str(tracker), "--size", "800x450", "--no-hud",
                             "--no-panel", "--visibility-m", "1e7", "--duration-s", "6", "--screenshot", shot,
                             "--report", report, "--quiet"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env=dict(os.environ, LIBGL_ALWAYS_SOFTWARE="1"))
    t0 = time.monotonic()
    while view.poll() is None and time.monotonic() - t0 < 30:
        struct.pack_into("<Q", f, 8, seq)
        seq += 1
        if seq % 16 == 1:
            tx.sendto(scene, ("127.0.0.1", port))
        tx.sendto(bytes(f), ("127.0.0.1", port))
        tx.sendto(struct.pack("<6d", 0.0, 0.0, 0.0, 0.0, 0.0, -HEAD_ROLL_DEG), ("127.0.0.1", tracker))
        time.sleep(0.0156)
    out, err = view.communicate(timeout=30)
    if view.returncode != 0:
        fail(f"hsim view --head-tracker: exit {view.returncode}: {err}")
    r = json.load(open(report))
    w, h, rows = png_rgb(shot)
    a = horizon_angle_deg(rows, w, h)
    print(f"head tracker: {r['head_tracker']}; desktop horizon at {a:+.2f} deg (head roll {-HEAD_ROLL_DEG:+.0f})")
    if r["head_tracker"]["poses"] < 100 or r["head_tracker"]["rejected"] != 0 or abs(a + HEAD_ROLL_DEG) > 1.0:
        fail(f"head tracker: {r['head_tracker']}, horizon {a:.2f} deg")
print("ok")
