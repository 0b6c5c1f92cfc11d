#!/usr/bin/env python3
"""tools/visual/fgfs-hsim --dry-run: the FlightGear command a rig file and a scenario give (ports
and rate from the rig's [visual] section; place and time of day from the rig's origin and utc where
it gives them, else from the scenario's [place]; the multiplayer model detail range raised; the
echo stream on request), command-line options winning over the files, and the defaults without
them. FlightGear itself is not needed."""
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
    scenario = os.path.join(tmp, "scenario.toml")
    with open(scenario, "w") as f:
        f.write('[scenario]\nname = "x"\n[place]\nlatitude_deg = -33.9\nlongitude_deg = 18.4\n'
                'utc = 2026-12-21T19:30:00+02:00\n')
    cmd = dry("--rig", rig, "--scenario", scenario)
    # 12 ticks of 2.6 ms: 32 frames per second; one in 2 of them to FlightGear. The rig's origin
    # replaces the scenario's place; the scenario's time (17:30 UTC) stays.
    expect(cmd, ["--fdm=null", "--native-fdm=socket,in,16,,5511,udp", "--multiplay=in,16,127.0.0.1,5011",
                 "--multiplay=out,1,127.0.0.1,5013", "--lat=43.1", "--lon=5.9",
                 "--start-date-gmt=2026:12:21:17:30:00",
                 "--prop:/sim/rendering/static-lod/aimp-detailed=20000"], "from the rig file and the scenario")
    if any(c.startswith("--native-fdm=socket,out") for c in cmd):
        fail("an echo stream nobody asked for")
    cmd = dry("--rig", rig, "--lat", "50.0", "--rate-hz", "60", "--utc", "2026-03-20T06:30:00Z",
              "--echo-port", "5502", "--", "--enable-fullscreen")
    expect(cmd, ["--lat=50.0", "--lon=5.9", "--native-fdm=socket,in,60,,5511,udp", "--enable-fullscreen",
                 "--start-date-gmt=2026:03:20:06:30:00", "--native-fdm=socket,out,1000,127.0.0.1,5502,udp"],
           "the command line over the files")
    # A rig without an origin: the scenario's place.
    with open(rig, "w") as f:
        f.write('[visual]\nutc = 2026-06-21T04:00:00Z\n[[visual.destination]]\nprotocol = "flightgear-fdm"\n')
    expect(dry("--rig", rig, "--scenario", scenario), ["--lat=-33.9", "--lon=18.4", "--start-date-gmt=2026:06:21:04:00:00"],
           "the scenario's place, the rig's time")
    # A rig with [visual] but default ports.
    with open(rig, "w") as f:
        f.write('[visual]\n[[visual.destination]]\nprotocol = "flightgear-fdm"\n[[visual.destination]]\nprotocol = "flightgear-ship"\n')
    expect(dry("--rig", rig), ["--native-fdm=socket,in,64,,5500,udp", "--multiplay=in,64,127.0.0.1,5000"],
           "the protocols' default ports")
# Without files: the default scenario's place and time (config/scenarios/port-quarter-12kt.toml).
expect(dry(), ["--native-fdm=socket,in,64,,5500,udp", "--lat=43.95", "--lon=9.8", "--start-date-gmt=2026:06:21:08:00:00"],
       "without a rig file")
print("ok: fgfs-hsim gives the expected commands")
