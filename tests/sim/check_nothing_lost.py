#!/usr/bin/env python3
"""Nothing lost when a run ends badly (the real hsim binary, real signals):

- SIGKILL in the middle of a real-time run: summary.json is a whole file
  that says the run did not finish (written at the start, updated about once
  a second), and history.csv ends on a whole row no more than 1 s of
  simulated time before the moment of the kill;
- SIGTERM and SIGINT: the run ends cleanly, summary.json says which signal
  ended it, the plots are drawn, every recorded row is on disk;
- a model's crash (NaN, injected with the test build's --test-fault
  nan@T): the mission is judged crashed, summary.json and the plots are
  written, history.csv stops at the crash.

Usage: check_nothing_lost.py HSIM"""
import csv
import json
import os
import signal
import subprocess
import sys
import tempfile
import time

HSIM = sys.argv[1]
TMP = tempfile.mkdtemp(prefix="hsim-lost-")
PLOTS = ("ship.png", "approach.png", "controls.png", "helicopter.png", "executive.png")
failures = []


def check(cond, what):
    print(("ok    " if cond else "FAIL  ") + what)
    if not cond:
        failures.append(what)


def start(name, *extra):
    report = os.path.join(TMP, name)
    proc = subprocess.Popen([HSIM, "run", "--realtime", "--rt", "try", "--no-visual", "--quiet", "--report", report, *extra],
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    return proc, report


def progress(report):
    """The summary.json on disk now, or None (not there yet)."""
    try:
        with open(os.path.join(report, "summary.json")) as f:
            return json.load(f)
    except (OSError, json.JSONDecodeError):
        return None


def wait_until_sim(proc, report, t_s, limit_s=120):
    deadline = time.time() + limit_s
    while time.time() < deadline and proc.poll() is None:
        s = progress(report)
        if s is not None and s.get("run", {}).get("sim_time_s", 0.0) >= t_s:
            return s
        time.sleep(0.05)
    raise SystemExit(f"{report}: the run did not reach {t_s} s (exit {proc.poll()})")


def history(report):
    with open(os.path.join(report, "history.csv"), newline="") as f:
        text = f.read()
    lines = text.split("\n")
    header = lines[0].split(",")
    rows = [line for line in lines[1:] if line]
    return text, header, rows


# 1. SIGKILL at about 6 s of a real-time run.
proc, report = start("sigkill")
s = wait_until_sim(proc, report, 5.0)
check(s["run"]["finished"] is False, "during the run summary.json says it has not finished")
check(s["run"]["updated_unix_s"] > 0 and s["recorder"]["rows"] > 0, "and how far it got (time, recorder rows)")
time.sleep(0.7)
s = progress(report)  # the newest before the kill: the simulation runs on the real clock from there
killed_at = time.time()
proc.send_signal(signal.SIGKILL)
proc.wait(timeout=30)
sim_at_kill = s["run"]["sim_time_s"] + (killed_at - s["run"]["updated_unix_s"])
after = progress(report)
check(after is not None and after["run"]["finished"] is False,
      "after SIGKILL summary.json is a whole JSON file that says the run did not finish")
with open(os.path.join(report, "events.jsonl")) as f:
    lines = f.read().split("\n")
check(lines[-1] == "" and all(json.loads(x)["source"] for x in lines[:-1]), "events.jsonl ends on a whole line")
text, header, rows = history(report)
check(text.endswith("\n") and all(len(r.split(",")) == len(header) for r in rows),
      f"history.csv ends on a whole row and every row has its {len(header)} columns")
last_t = float(rows[-1].split(",")[0])
check(sim_at_kill - 1.0 <= last_t <= sim_at_kill + 0.1,
      f"history.csv reaches {last_t:.2f} s, the kill came at {sim_at_kill:.2f} s (at most 1 s lost)")
ts = [float(r.split(",")[0]) for r in rows]
check(all(b > a for a, b in zip(ts, ts[1:])), "its rows are in time order, none repeated")

# 2. SIGTERM and SIGINT at about 3 s.
for sig, name in ((signal.SIGTERM, "SIGTERM"), (signal.SIGINT, "SIGINT")):
    proc, report = start(name.lower())
    wait_until_sim(proc, report, 3.0)
    proc.send_signal(sig)
    _, err = proc.communicate(timeout=120)
    check(proc.returncode == 0, f"{name}: hsim run exits 0 (got {proc.returncode}: {err.strip()[-200:]})")
    s = progress(report)
    check(s is not None and s["run"]["finished"] is True and s["run"]["ended_by"] == name and s["interrupted"] is True,
          f"{name}: summary.json says the run finished, ended by {name}")
    check(s is not None and s["mission"]["result"] == "interrupted", f"{name}: the mission is 'interrupted'")
    check(all(os.path.getsize(os.path.join(report, p)) > 1000 for p in PLOTS), f"{name}: the plots are drawn")
    _, _, rows = history(report)
    check(s is not None and len(rows) == s["recorder"]["rows"] and s["recorder"]["dropped"] == 0,
          f"{name}: history.csv holds every row the recorder wrote ({len(rows)})")
    with open(os.path.join(report, "events.jsonl")) as f:
        events = [json.loads(line) for line in f]
    check(s is not None and len(events) == s["events"]["lines"] and
          any(e["source"] == "mission" and e["event"] == "phase" and e["phase"] == "approach" for e in events),
          f"{name}: events.jsonl is whole JSON lines, as many as summary.json counts, from the approach on")

# 3. A NaN in the flight model at 4 s (the test build's fault injection), on the virtual clock.
report = os.path.join(TMP, "nan")
p = subprocess.run([HSIM, "run", "--fast", "--quiet", "--test-fault", "nan@4", "--report", report],
                   capture_output=True, text=True, timeout=300)
check(p.returncode == 0, f"a crashed model still ends the run normally (exit {p.returncode}: {p.stderr.strip()[-200:]})")
s = progress(report)
check(s is not None and s["run"]["finished"] is True and s["run"]["ended_by"] == "mission",
      "summary.json is the final one, the mission ended the run")
check(s is not None and s["mission"]["result"] == "crashed" and "NaN" in s["mission"]["reason"],
      f"the mission is judged crashed, and why ({s and s['mission']['reason']})")
check(s is not None and abs(s["mission"]["time_s"] - 4.0) < 0.01, "at the moment of the fault")
check(all(os.path.getsize(os.path.join(report, p)) > 1000 for p in PLOTS), "the plots are drawn")
_, _, rows = history(report)
check(all("nan" not in r for r in rows) and float(rows[-1].split(",")[0]) <= 4.0 + 1e-9,
      "history.csv ends at the crash, with no NaN written")
# 4. A campaign's worker (hsim run --parent-pid P) ends with its parent, even one killed with
# SIGKILL: the kernel sends it SIGTERM (PR_SET_PDEATHSIG), so it writes its report and exits.
report = os.path.join(TMP, "orphan")
parent = subprocess.Popen([sys.executable, "-c", f"""
import os, subprocess, sys, time
subprocess.Popen([{HSIM!r}, "run", "--realtime", "--rt", "off", "--no-visual", "--quiet", "--no-plots",
                  "--report", {report!r}, "--parent-pid", str(os.getpid())], stderr=subprocess.DEVNULL)
time.sleep(600)
"""])
wait_until_sim(parent, report, 2.0)
parent.send_signal(signal.SIGKILL)
parent.wait(timeout=30)
end = time.time() + 10
while time.time() < end and not (progress(report) or {}).get("run", {}).get("finished"):
    time.sleep(0.05)
s = progress(report)
check(s is not None and s["run"]["finished"] and s["run"]["ended_by"] == "SIGTERM",
      "a worker whose parent was killed ends within 10 s, by SIGTERM, with its report")

# A run that reaches mission.duration_s says so.
report = os.path.join(TMP, "duration")
p = subprocess.run([HSIM, "run", "--fast", "--quiet", "--no-plots", "--duration-s", "2", "--report", report],
                   capture_output=True, text=True, timeout=120)
s = progress(report)
check(p.returncode == 0 and s["run"]["ended_by"] == "duration" and s["mission"]["result"] == "timed_out",
      "a run that reaches its duration is ended by 'duration'")

# A release build knows nothing of --test-fault; a wrong fault is refused with the reason.
p = subprocess.run([HSIM, "run", "--fast", "--quiet", "--test-fault", "overrun@1:nosuchtask:3:4", "--report",
                    os.path.join(TMP, "bad")], capture_output=True, text=True, timeout=120)
check(p.returncode != 0 and "no task 'nosuchtask'" in p.stderr, "an unknown task in a fault is refused, named")

if failures:
    print(f"{len(failures)} check(s) failed; reports in {TMP}")
    sys.exit(1)
print("nothing lost")
