#!/usr/bin/env python3
"""Runs tools/latency/stick-to-display against the built hsim for a few
seconds and checks that its --json output is complete and consistent with
hsim's summary.json and with itself. No timing thresholds: the delays are
measurements of the machine, not properties of the code."""
import json
import math
import os
import subprocess
import sys
import tempfile

probe, hsim = sys.argv[1], sys.argv[2]
KEYS = ["budget_us", "internal_us_p50", "internal_us_p99", "internal_us_max", "budget_violations",
        "end_to_end_us_p50", "end_to_end_us_p99", "end_to_end_us_max", "frames"]
AXES = ["cyclic_x", "cyclic_y", "collective", "pedals"]


def check(cond, what):
    if not cond:
        print("FAIL:", what)
        sys.exit(1)


with tempfile.TemporaryDirectory() as tmp:
    rep = os.path.join(tmp, "run")
    res = subprocess.run([probe, "--hsim", hsim, "--duration-s", "6", "--report", rep, "--json", "--hsim-arg=--no-plots"],
                         capture_output=True, text=True, timeout=180)
    check(res.returncode == 0, f"probe exit {res.returncode}: {res.stderr[-2000:]}")
    j = json.loads(res.stdout)
    for k in KEYS:
        check(k in j, f"key {k}")
        check(j[k] is not None, f"{k} is null")
    check(j["hsim_exit_code"] == 0, "hsim exit code")
    with open(os.path.join(rep, "summary.json")) as f:
        s = json.load(f)
    lat = s["latency"]
    # The in-process figures are hsim's own.
    check(j["internal_source"] == "summary.json", "internal figures from summary.json")
    check(j["budget_us"] == lat["budget_us"], "budget")
    check(j["internal_us_p50"] == lat["stick_to_display_us_p50"], "p50")
    check(j["internal_us_max"] == lat["stick_to_display_us_max"], "max")
    check(j["budget_violations"] == lat["budget_violations"], "violations")
    check(len(lat["violations"]) == min(lat["budget_violations"], 256), "every violation listed (up to 256)")
    check(sum(lat["violations_by_cause"].values()) == lat["budget_violations"], "causes add up")
    check(j["internal_us_p50"] <= j["internal_us_p99"] <= j["internal_us_max"], "internal percentiles ordered")
    # Frames: the probe received what hsim sent (loopback: no loss expected, never more).
    check(0 < j["frames"] <= lat["visual_datagrams_sent"], f"frames {j['frames']} vs sent {lat['visual_datagrams_sent']}")
    check(j["frames_rejected"] == 0, "no malformed frame")
    # Steps: detected ones add up per axis, every axis was tested.
    check(j["steps_detected"] > 0, "some steps detected")
    check(sum(j["axes"][a]["steps"] for a in AXES) == j["steps_detected"], "per-axis counts add up")
    for a in AXES:
        check(j["axes"][a]["steps"] > 0, f"axis {a} tested")
        v = j["axes"][a]
        check(v["min_us"] <= v["p50_us"] <= v["p99_us"] <= v["max_us"], f"{a} percentiles ordered")
    check(j["end_to_end_us_p50"] <= j["end_to_end_us_p99"] <= j["end_to_end_us_max"], "end-to-end percentiles ordered")
    check(j["end_to_end_us_max"] == max(v["max_us"] for v in j["axes"].values()), "overall max = max of the axes")
    # The chain of every detected step is causal on the one clock:
    # send -> hsim kernel receive -> dynamics read -> visual send -> probe receive.
    for st in j["steps"]:
        if not st["detected"]:
            continue
        chain = [0.0, st["to_hsim_kernel_us"], st["to_dynamics_read_us"], st["to_visual_send_us"], st["end_to_end_us"]]
        check(all(x is not None for x in chain), f"chain complete: {st}")
        check(all(chain[i] <= chain[i + 1] for i in range(len(chain) - 2)), f"chain ordered: {chain}")
        # The probe's receive time is the kernel's CLOCK_REALTIME stamp moved to
        # CLOCK_MONOTONIC; that conversion carries the uncertainty the probe reports.
        check(chain[3] <= chain[4] + st["end_to_end_uncertainty_us"] + 0.001, f"send before receive: {chain} {st}")
        check(abs(st["internal_us"] - (st["to_visual_send_us"] - st["to_dynamics_read_us"])) < 1.0, "internal = send - read")
        check(st["phase_ticks"] >= 0, "decimation phase")
    # hsim reported the inceptor it was flown with: input age for the probe's source.
    inc = s["inceptors"]
    check(len(inc["sources"]) == 1 and inc["sources"][0]["kind"] == "udp", "one udp source")
    src = inc["sources"][0]
    check(src["frames"] > 0 and src["rejected"] == 0, f"udp datagrams accepted: {src}")
    ia = src["input_age"]
    check(ia["steps"] > 0 and ia["p50_us"] <= ia["p99_us"], "input age per source")
    check(isinstance(inc["events"], list), "events listed")
    # Events may precede the first step (the source waits or goes stale while
    # the start condition is trimmed, which takes seconds under a sanitizer):
    # their sim time is then negative. None happens after the run ended.
    end_s = s["mission"]["time_s"]
    for e in inc["events"]:
        check(e["sim_time_s"] is None or (math.isfinite(e["sim_time_s"]) and e["sim_time_s"] <= end_s + 1.0),
              f"event sim time {e}")
    # The report page assembles the run and the probe: PNG and HTML written,
    # and the page names the probe's figures.
    pj = os.path.join(tmp, "probe.json")
    with open(pj, "w") as f:
        f.write(res.stdout)
    report_tool = os.path.join(os.path.dirname(probe), "report")
    r = subprocess.run([report_tool, rep, "--probe", f"short={pj}"], capture_output=True, text=True, timeout=120)
    check(r.returncode == 0, f"report: {r.stderr}")
    check(os.path.getsize(os.path.join(rep, "end_to_end.png")) > 1000, "end_to_end.png")
    with open(os.path.join(rep, "latency.md")) as f:
        md = f.read()
    check(f"| all | {j['steps_detected']} |" in md, "the page carries the probe's figures")
    check(os.path.isfile(os.path.join(rep, "latency.html")), "latency.html")
    check(os.path.isfile(os.path.join(rep, "index.html")), "index.html (the run's debrief page, linking latency.html)")
print("stick-to-display JSON consistent")
