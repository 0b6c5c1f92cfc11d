#!/usr/bin/env python3
"""tools/visual/fgfs-hsim --dry-run: the FlightGear command a rig file gives (origin, ports, rate
from its [visual] section, the multiplayer model detail range raised), command-line options
winning over the file, and the defaults without one. FlightGear itself is not needed."""
import os
import shlex
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
LAUNCHER = os.path.join(HERE, "..", "..", "tools", "visual", "fgfs-hsim")


def fail(what):
    print("FAIL:", what)
    sys.exit(1)


def dry(*args):
    p = subprocess.run([sys.executable, LAUNCHER, "--dry-run", *args], capture_output=True, text=True, timeout=30)
    if p.returncode != 0:
        fail(f"fgfs-hsim {' '.join(args)}: exit {p.returncode}: {p.stderr}")
    cmd = shlex.split(p.stdout.strip())
    if os.path.basename(cmd[0]) != "fgfs":
        fail(f"not an fgfs command: {cmd[0]}")
    return cmd[1:]


def expect(cmd, want, what):
    missing = [w for w in want if w not in cmd]
    if missing:
        fail(f"{what}: {missing} not in {cmd}")


with tempfile.TemporaryDirectory() as tmp:
    rig = os.path.join(tmp, "rig.toml")
    with open(rig, "w") as f:
        f.write("""[visual]
divisor = 12
origin_latitude_deg = 43.1
origin_longitude_deg = 5.9

[[visual.destination]]
protocol = "flightgear-fdm"
port = 5511
every_frames = 2

[[visual.destination]]
protocol = "flightgear-ship"
port = 5011
""")
    cmd = dry("--rig", rig)
    # 12 ticks of 2.6 ms: 32 frames per second; one in 2 of them to FlightGear.
    expect(cmd, ["--fdm=null", "--native-fdm=socket,in,16,,5511,udp", "--multiplay=in,16,127.0.0.1,5011",
                 "--multiplay=out,1,127.0.0.1,5013", "--lat=43.1", "--lon=5.9",
                 "--prop:/sim/rendering/static-lod/aimp-detailed=20000"], "from the rig file")
    cmd = dry("--rig", rig, "--lat", "50.0", "--rate-hz", "60", "--", "--timeofday=dusk")
    expect(cmd, ["--lat=50.0", "--lon=5.9", "--native-fdm=socket,in,60,,5511,udp", "--timeofday=dusk"],
           "the command line over the rig file")
    # A rig with [visual] but default ports.
    with open(rig, "w") as f:
        f.write('[visual]\n[[visual.destination]]\nprotocol = "flightgear-fdm"\n[[visual.destination]]\nprotocol = "flightgear-ship"\n')
    expect(dry("--rig", rig), ["--native-fdm=socket,in,64,,5500,udp", "--multiplay=in,64,127.0.0.1,5000"],
           "the protocols' default ports")
expect(dry(), ["--native-fdm=socket,in,64,,5500,udp", "--lat=0.0", "--lon=0.0"], "without a rig file")
print("ok: fgfs-hsim gives the expected commands")
