#!/usr/bin/env python3
"""tools/latency/stick-to-display with an image generator's echo: hsim sends FlightGear's native
FDM stream (one frame in 2) to an image generator that echoes what it drew, as FlightGear's
--native-fdm=socket,out does (tests/latency/fake_flightgear.py: FlightGear's read-all-then-write
channel logic, at 30 frames per second), and the probe reports which of hsim's frames it drew and
how old they were. Checked: every echo of hsim's frames names a frame hsim sent, the figures are
complete and causal (the echo arrives after hsim sent the frame; the picture is replaced after it
was drawn; a step reaches the image generator no sooner than the probe's own socket). No timing
thresholds: delays are measurements of the machine. A real FlightGear run is in docs/visual.md."""
import json
import os
import socket
import subprocess
import sys
import tempfile

probe, hsim = sys.argv[1], sys.argv[2]
HERE = os.path.dirname(os.path.abspath(__file__))


def check(cond, what):
    if not cond:
        print("FAIL:", what)
        sys.exit(1)


def free_port():
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    s.bind(("127.0.0.1", 0))
    p = s.getsockname()[1]
    s.close()
    return p


fdm_port, echo_port = free_port(), free_port()
fake = subprocess.Popen([sys.executable, os.path.join(HERE, "fake_flightgear.py"), "--in-port", str(fdm_port),
                         "--out-port", str(echo_port), "--fps", "30", "--duration-s", "120"])
try:
    with tempfile.TemporaryDirectory() as tmp:
        res = subprocess.run([probe, "--hsim", hsim, "--duration-s", "6", "--report", os.path.join(tmp, "run"), "--json",
                              "--hsim-arg=--no-plots", "--flightgear-to", f"127.0.0.1:{fdm_port}",
                              "--flightgear-every-frames", "2", "--flightgear-echo-port", str(echo_port)],
                             capture_output=True, text=True, timeout=180)
        check(res.returncode == 0, f"probe exit {res.returncode}: {res.stderr[-2000:]}")
        j = json.loads(res.stdout)
finally:
    fake.terminate()
    fake.wait(timeout=10)

fg = j.get("flightgear")
check(fg is not None, "a flightgear section")
check(fg["echo_rejected"] == 0, "every echo is an FGNetFDM v24 packet")
check(fg["echo_frames_matched"] > 0, f"echoes of hsim's frames: {fg}")
check(fg["echo_frames_unknown_tag"] == 0, "every echoed tag is a frame hsim sent")
check(fg["echo_frames"] == fg["echo_frames_before_hsim"] + fg["echo_frames_matched"], "echo counts add up")
check(0 < fg["age_us_p50"] <= fg["age_us_max"], f"the echo comes after hsim sent the frame: {fg}")
check(fg["image_age_us_p50"] >= fg["age_us_p50"] and fg["image_age_us_max"] >= fg["age_us_max"],
      "a picture is replaced after it was drawn")
check(fg["frame_interval_us_p50"] > 0, "frames drawn one after another")
check(fg["pose_difference_m_max"] < 1e-6, f"the echo carries the pose of the frame it names: {fg['pose_difference_m_max']} m")
check(fg["steps_seen"] > 0, "steps reached the image generator")
for st in j["steps"]:
    if st["detected"] and st["to_flightgear_us"] is not None:
        check(st["to_flightgear_us"] >= st["end_to_end_us"] - st["end_to_end_uncertainty_us"] - 1.0,
              f"a step reaches the image generator after the probe's hsim-visual socket: {st}")
check(fg["stick_to_flightgear_us_p50"] <= fg["stick_to_flightgear_us_max"], "percentiles ordered")
print(f"ok: {fg['echo_frames_matched']} echoed frames, age p50 {fg['age_us_p50'] / 1e3:.1f} ms, "
      f"stick to image generator p50 {fg['stick_to_flightgear_us_p50'] / 1e3:.1f} ms over {fg['steps_seen']} steps")
