#!/usr/bin/env python3
"""hsim view as a pilot starts it, under Xvfb: the banner while nothing
arrives; then a real hsim run's stream (recorded from `hsim run --fast`)
replayed at its own pace for REPLAY_S seconds of simulated time with
datagrams of a wrong magic, version and length mixed in (counted, ignored);
then silence: LINK LOST over the frozen last picture.

  check_view.py HSIM [REPLAY_S]      (CI: 30; the long variant: 600)
"""
import json
import os
import socket
import struct
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from viewer_check import fail, free_port, png_rgb  # noqa: E402

HSIM = sys.argv[1]
REPLAY_S = float(sys.argv[2]) if len(sys.argv) > 2 else 30.0
ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
W, H = 800, 450




def banner_pixels(path):
    """(white, red) text pixels in the banner band across the middle of the view."""
    w, h, rows = png_rgb(path)
    white = red = 0
    for y in range(int(h * 0.30), int(h * 0.62)):
        r = rows[y]
        for x in range(0, w * 4, 4):
            if r[x] > 200 and r[x + 1] > 200 and r[x + 2] > 200:
                white += 1
            elif r[x] > 200 and r[x + 1] < 80 and r[x + 2] < 80:
                red += 1
    return white, red


def view(port, duration_s, tmp, name):
    shot, report = os.path.join(tmp, name + ".png"), os.path.join(tmp, name + ".json")
    cmd = ["xvfb-run", "-a", "-n", "110", "-s", f"-screen 0 {W}x{H}x24", HSIM, "view", "--listen", f"127.0.0.1:{port}",
           "--size", f"{W}x{H}", "--duration-s", str(duration_s), "--screenshot", shot, "--report", report, "--quiet"]
    env = dict(os.environ, LIBGL_ALWAYS_SOFTWARE="1")
    return subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env), shot, report


def finish(proc, what):
    out, err = proc.communicate(timeout=120)
    if proc.returncode != 0:
        fail(f"{what}: hsim view exit {proc.returncode}: {err.strip()}")
    return out, err


KEEP = os.environ.get("HSIM_VIEW_KEEP")
with tempfile.TemporaryDirectory() as tmp:
    if KEEP:
        tmp = KEEP
    # 1. Nothing arrives: "waiting for hsim on 127.0.0.1:PORT" (white on the dark band).
    port = free_port()
    p, shot, report = view(port, 2.0, tmp, "waiting")
    finish(p, "waiting")
    white, red = banner_pixels(shot)
    r = json.load(open(report))
    if r["link"]["frames"] != 0 or white < 300 or red > 50:
        fail(f"waiting: {r['link']['frames']} frames, banner white {white} red {red} px")
    print(f"waiting banner: {white} white text pixels")

    # 2. Record a real run's stream.
    rx = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    rx.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 64 << 20)
    rx.bind(("127.0.0.1", 0))
    rx.settimeout(0.5)
    run = subprocess.Popen([HSIM, "run", "--fast", "--no-plots", "--duration-s", str(REPLAY_S), "--report",
                            os.path.join(tmp, "run"), "--visual-to", f"hsim-visual:127.0.0.1:{rx.getsockname()[1]}"],
                           stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, cwd=ROOT)
    stream = []
    while True:
        try:
            stream.append(rx.recv(4096))
        except socket.timeout:
            if run.poll() is not None:
                break
    if run.returncode != 0:
        fail(f"hsim run --fast: exit {run.returncode}: {run.stderr.read()}")
    frames = [d for d in stream if d[:4] == b"HSVF"]
    scenes = [d for d in stream if d[:4] == b"HSVD"]
    if len(frames) < REPLAY_S * 50 or not scenes:
        fail(f"recorded {len(frames)} frames and {len(scenes)} scenes from {REPLAY_S} s")
    print(f"recorded {len(frames)} frames, {len(scenes)} scene datagrams")

    # 3. Replay them at their own pace with bad datagrams mixed in, then fall silent.
    port = free_port()
    p, shot, report = view(port, REPLAY_S + 4.0, tmp, "replay")
    tx = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    time.sleep(1.5)  # the window and its GL context
    good = frames[0]
    bad = {"bad_magic": b"XXXX" + good[4:], "bad_version": good[:4] + b"\x09\x00" + good[6:],
           "bad_length": good[:-8]}
    sent_bad = {k: 0 for k in bad}
    t0 = time.monotonic()
    sim0 = struct.unpack_from("<d", good, 24)[0]
    sent = 0
    next_bad = 1.0
    for d in stream:
        if d[:4] == b"HSVF":
            due = t0 + struct.unpack_from("<d", d, 24)[0] - sim0
            while time.monotonic() < due:
                time.sleep(max(0.0, min(0.002, due - time.monotonic())))
            sent += 1
        tx.sendto(d, ("127.0.0.1", port))
        if time.monotonic() - t0 > next_bad:
            next_bad += 1.0
            for k, b in bad.items():
                tx.sendto(b, ("127.0.0.1", port))
                sent_bad[k] += 1
        if time.monotonic() - t0 > REPLAY_S:
            break
    out, err = finish(p, "replay")
    r = json.load(open(report))
    link = r["link"]
    print(f"replayed {sent} frames in {time.monotonic() - t0:.1f} s; viewer: {r['frames_drawn']} frames drawn, "
          f"link {json.dumps(link)}")
    if link["frames"] < 0.99 * sent or link["frames"] > sent:
        fail(f"the viewer took {link['frames']} of {sent} frames")
    for k, n in sent_bad.items():
        if link["rejected"][k] != n:
            fail(f"{k}: sent {n}, counted {link['rejected'][k]}")
    if link["rejected"]["bad_value"] != 0 or link["scenes"] < 1 or r["scene"] is None:
        fail(f"scene: {r['scene']}, link {link}")
    if r["frames_drawn"] < REPLAY_S * 5:
        fail(f"only {r['frames_drawn']} frames drawn in {REPLAY_S} s")
    # The last picture stays (the sky above the band) under LINK LOST in red.
    white, red = banner_pixels(shot)
    w, h, rows = png_rgb(shot)
    top = rows[int(h * 0.1)]
    sky = sum(1 for x in range(0, w * 4, 4) if top[x + 2] > 120 and top[x + 2] > top[x])
    if red < 200 or sky < w // 2:
        fail(f"link lost: red banner {red} px, sky pixels in the top row {sky} of {w}")
    lat = r["latency"]["dynamics_read_to_swap"]
    print(f"LINK LOST: {red} red text pixels over the frozen picture; chain read->swap p50 {lat['p50_us']:.0f} us "
          f"(replayed: the replay's pacing, not hsim's)")
print("ok")
