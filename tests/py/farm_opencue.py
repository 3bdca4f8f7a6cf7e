#!/usr/bin/env python3
"""A shot's two-pass tone map on a real OpenCue farm (ctest label `farm`).

Builds Cuebot from the OpenCue sources of ../shared/opencue (scripts/opencue_farm.sh build; the jar
and the Maven repository are kept between runs), installs the package as a user does
(pip install '.[opencue]' into the build's venv), starts a throwaway farm (PostgreSQL, Cuebot, one
RQD), and submits the 48-frame test shot in chunks of 8 with `python -m ocio_tonemap.farm opencue`.
It checks that
  - every frame's pixels equal the single-process `apply --temporal centered` run's, bit for bit;
  - the plan task started after every analyze chunk had stopped;
  - a chunk that fails (a truncated frame) is retried by the farm, then the job is reported failed
    with that frame's error; after the frame is fixed, retrying the dead chunk completes the job,
    with the same pixels;
and prints the farm's overhead: its analyze layer and its whole job against the single-process runs
of the same frames (docs/shots.md, "On OpenCue").
Every process the farm started is stopped by its PID. Exit 77 (skip) with the reason where Java,
Maven, PostgreSQL, the build's venv or ../shared/opencue are absent.

usage: farm_opencue.py SOURCE_DIR BUILD_DIR CLI WORKDIR
"""
import json
import os
import shutil
import subprocess
import sys
import time

src, build, cli, work = (os.path.abspath(a) for a in sys.argv[1:5])
farm_sh = os.path.join(src, "scripts", "opencue_farm.sh")
venv_py = os.path.join(build, "venv", "bin", "python")
FIRST, LAST, CHUNK = 97, 144, 8   # the test shot's frames 97-144: the lighting ramp, then a cut at 121
failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what, flush=True)
    if not ok:
        failures.append(what)


def run(args, **kw):
    return subprocess.run(args, capture_output=True, text=True, **kw)


def skip(why):
    print("SKIP: " + why)
    sys.exit(77)


if not os.path.isfile(os.path.join(os.environ.get("OTM_OPENCUE_DIR", os.path.join(src, "..", "shared", "opencue")),
                                   "cuebot-src-min.tgz")):
    skip("no ../shared/opencue (the Cuebot sources; set OTM_OPENCUE_DIR)")
if not os.access(venv_py, os.X_OK):
    skip(f"no venv at {build}/venv (scripts/setup.sh --venv makes it)")
if not shutil.which("oiiotool"):
    skip("no oiiotool (Debian: openimageio-tools), which compares the frames")

# 1. Cuebot and the farm's venv (RQD, cueadmin), built once
t0 = time.time()
r = subprocess.run(["bash", farm_sh, "build"])
if r.returncode == 77:
    sys.exit(77)
if r.returncode != 0:
    sys.exit("opencue_farm.sh build failed")
print(f"farm built or found in {time.time() - t0:.0f} s", flush=True)

# 2. The package as a user installs it, with the OpenCue extra (pyoutline, pycue)
t0 = time.time()
r = run([venv_py, "-m", "pip", "install", "-q", "--disable-pip-version-check", "--no-build-isolation",
         "-C", f"build-dir={build}/python-build", src + "[opencue]"],
        env=dict(os.environ, CMAKE_BUILD_PARALLEL_LEVEL=str(os.cpu_count() or 2)))
if r.returncode != 0:
    sys.exit("pip install '.[opencue]' failed:\n" + r.stdout + r.stderr)
print(f"pip install '.[opencue]' in {time.time() - t0:.0f} s", flush=True)

state = os.path.join(work, "farm")
if os.path.isdir(state):   # a farm a killed run left behind
    subprocess.run(["bash", farm_sh, "stop", state])
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
os.chdir(work)   # not the source folder: the installed package is imported
# a folder with a space, a printf pattern: the commands Cuebot runs are quoted
shot = os.path.join(work, "shot 1")
r = run([venv_py, os.path.join(src, "scripts", "temporal_shot.py"), "make", shot])
assert r.returncode == 0, r.stderr
pattern = os.path.join(shot, "shot.%04d.pfm")
frames = f"{FIRST}-{LAST}"
numbers = range(FIRST, LAST + 1)
farm_cmd = [venv_py, "-m", "ocio_tonemap.farm"]
# operator options (one in --opt=value form) for analyze and apply, an apply-only option, a plan option
ops = ["--key=0.25", "--white", "max"]
submit = farm_cmd + ["opencue", pattern, "--frames", frames, "--chunk", str(CHUNK), "--ocio-tonemap", cli,
                     "--user", "opencue", "--uid", "65534", "--show", "testing", "--shot", "sh010",
                     "--temporal", "centered", "--depth", "half"] + ops
env = dict(os.environ, CUEBOT_HOSTS="localhost")

# 3. Without a farm: the job's spec, and bad input refused before anything is submitted
r = run(submit + ["-o", os.path.join(work, "dry", "v.####.exr"), "--dry-run"], env=env)
spec = r.stdout
check(r.returncode == 0 and spec.count("<layer ") == 3, "--dry-run prints a spec of three layers")
check(f"<range>{frames}</range><chunk>{CHUNK}</chunk>" in spec.replace("\n", "").replace(" ", "")
      and "--frames #FRAMESPEC#" in spec, "analyze and apply are chunked over --frames with #FRAMESPEC#")
flat = spec.replace("\n", "").replace(" ", "")
check("--key=0.25 --white max --depth half" in spec and spec.count("--key=0.25 --white max") == 2
      and "--temporal centered" in spec, "operator options go to analyze and apply, --depth to apply, --temporal to plan")
check("<deplayer>plan</deplayer><onjob>tonemap</onjob><onlayer>analyze</onlayer>" in spec.replace("\n", "").replace(" ", "")
      and "<deplayer>apply</deplayer><onjob>tonemap</onjob><onlayer>plan</onlayer>" in spec.replace("\n", "").replace(" ", ""),
      "plan depends on analyze and apply on plan, layer on layer")
check(not os.path.exists(os.path.join(work, "dry")), "--dry-run writes nothing")
# --config reaches analyze and plan (its looks and grades), and apply only with --engine ocio
r = run(submit + ["-o", os.path.join(work, "dry", "v.####.exr"), "--dry-run", "--config",
                  os.path.join(src, "ocio", "config.ocio"), "--write-grades", os.path.join(work, "dry_grades")], env=env)
check(r.returncode == 0 and r.stdout.count("--config") == 2 and "--write-grades" in r.stdout,
      "--config and --write-grades pass the check: --config to analyze and plan" + ("" if r.returncode == 0 else ": " + r.stderr))
# Through a look: --engine ocio --look take --config to apply too, and pass the check
r = run(submit + ["-o", os.path.join(work, "dry", "v.####.exr"), "--dry-run", "--engine", "ocio", "--look",
                  "Photographic key 0.18", "--config", os.path.join(src, "ocio", "config.ocio")], env=env)
check(r.returncode == 0 and r.stdout.count("--config") == 3 and "--engine ocio --look 'Photographic key 0.18'" in r.stdout,
      "--engine ocio --look: --config to all three steps, and the check passes" + ("" if r.returncode == 0 else ": " + r.stderr))
for args, expect in (
        (["--frames", "144-97"], "--frames: '144-97' must run upwards with a step >= 1"),
        (["--frames", "120,97-100"], "--frames: '97-100' must come after frame 120"),
        (["--saturation", "9"], "check on frame 97, analyze: ocio-tonemap: --saturation: 9 is out of range; expected 0 <= saturation <= 2"),
        (["--chunk", "0"], "argument --chunk: 0 is outside [1, 100000]")):
    r = run(submit + ["-o", os.path.join(work, "bad", "v.####.exr"), "--dry-run"] + args, env=env)
    err = r.stderr.strip().splitlines()
    check(r.returncode != 0 and len(err) == 1 and expect in err[0], f"refused {' '.join(args)} in one line: {err}")

# 4. The single-process runs (the reference pixels and the overhead's baseline)
ref = os.path.join(work, "ref")
os.makedirs(ref)
t0 = time.time()
r = run([cli, "analyze", pattern, "--frames", frames, "--stats-dir", os.path.join(work, "ref_stats"), "-q"] + ops)
single_analyze = time.time() - t0
assert r.returncode == 0, r.stderr
t0 = time.time()
r = run([cli, "apply", pattern, "--frames", frames, "--temporal", "centered", "--depth", "half", "-o",
         os.path.join(ref, "v.####.exr"), "-q"] + ops)
single_apply = time.time() - t0
assert r.returncode == 0, r.stderr


def same_pixels(out_dir, label):
    bad = []
    for n in numbers:
        a, b = os.path.join(out_dir, f"v.{n:04d}.exr"), os.path.join(ref, f"v.{n:04d}.exr")
        d = run(["oiiotool", "--fail", "0", "--failpercent", "0", a, b, "--diff"])
        if d.returncode != 0 or "PASS" not in d.stdout:
            bad.append(n)
    check(not bad, f"{label}: all {len(numbers)} frames bit-identical to the single run" +
          (f" (differ: {bad[:8]})" if bad else ""))


def status(job):
    r = run(farm_cmd + ["status", job, "--json"], env=env)
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout)


# The pass job runs the CLI through a wrapper that logs each task's start and stop (ns clock):
# Cuebot's frame times have 1 s resolution, and it records a stop after dispatching what waited on it
tasks_log = os.path.join(work, "tasks.log")
wrapper = os.path.join(work, "ocio-tonemap-timed")
with open(wrapper, "w") as f:
    f.write(f"""#!/bin/sh
echo "start $(date +%s.%N) $*" >> {tasks_log}
{cli} "$@"; rc=$?
echo "stop $(date +%s.%N) $*" >> {tasks_log}
exit $rc
""")
os.chmod(wrapper, 0o755)


def task_times():
    """{(step, frames): [start, stop]} of the farm's tasks (not the submit-time check's)."""
    times = {}
    for line in open(tasks_log):
        what, t, words = line.split(" ", 2)
        words = words.split()
        if os.path.join(work, "out") not in " ".join(words):
            continue
        cmd = words[0]
        key = (cmd, words[words.index("--frames") + 1] if "--frames" in words else "")
        times.setdefault(key, [None, None])[0 if what == "start" else 1] = float(t)
    return times


# 5. The farm
pids = {}
try:
    r = subprocess.run(["bash", farm_sh, "start", state])
    if r.returncode != 0:
        sys.exit("the farm did not start")
    pids = {n: int(open(os.path.join(state, f"{n}.pid")).read()) for n in ("cuebot", "rqd")}
    pg_dir = open(os.path.join(state, "pg.dir")).read().strip()
    pids["postgres"] = int(open(os.path.join(pg_dir, "data", "postmaster.pid")).readline())
    # 5a. The shot in chunks of 8
    out = os.path.join(work, "out")
    t0 = time.time()
    timed = [wrapper if w == cli else w for w in submit]
    r = run(timed + ["-o", os.path.join(out, "v.####.exr"), "--name", "pass", "--wait", "--timeout", "600"], env=env)
    farm_job = time.time() - t0
    submitted_at = t0
    check(r.returncode == 0, "the job succeeded" + ("" if r.returncode == 0 else ": " + r.stderr[-400:]))
    job = r.stdout.strip().splitlines()[-1] if r.stdout.strip() else ""
    check(job == "testing-sh010-opencue_pass", f"the job's name in pyoutline's convention: {job}")
    same_pixels(out, "chunked on the farm")
    st = status(job)
    layers = {l["name"]: l["frames"] for l in st["layers"]}
    chunks = list(range(FIRST, LAST + 1, CHUNK))
    check([f["name"] for f in layers.get("analyze", [])] == [f"{c:04d}-analyze" for c in chunks]
          and [f["name"] for f in layers.get("apply", [])] == [f"{c:04d}-apply" for c in chunks]
          and [f["name"] for f in layers.get("plan", [])] == [f"{FIRST:04d}-plan"],
          f"{len(chunks)} analyze chunks, one plan task, {len(chunks)} apply chunks")
    tt = task_times()
    spans = {step: [v for k, v in tt.items() if k[0] == step] for step in ("analyze", "plan", "apply")}
    check([len(spans[s_]) for s_ in ("analyze", "plan", "apply")] == [len(chunks), 1, len(chunks)]
          and all(None not in v for vs in spans.values() for v in vs), "every task ran once, start to stop")
    check(sorted(k[1] for k in tt if k[0] == "analyze") == sorted(f"{c}-{min(c + CHUNK - 1, LAST)}" for c in
          range(FIRST, LAST + 1, CHUNK)), "each chunk's --frames is its own frames (#FRAMESPEC#)")
    last_analyze = max(v[1] for v in spans["analyze"])
    plan_start, plan_stop = spans["plan"][0]
    first_apply = min(v[0] for v in spans["apply"])
    check(plan_start > last_analyze, f"plan started {plan_start - last_analyze:.3f} s after the last analyze chunk stopped")
    check(first_apply > plan_stop, f"apply started {first_apply - plan_stop:.3f} s after plan stopped")
    analyze_wall = last_analyze - min(v[0] for v in spans["analyze"])
    task_s = {step: sum(v[1] - v[0] for v in vs) for step, vs in spans.items()}
    to_first = min(v[0] for vs in spans.values() for v in vs) - submitted_at
    after_last = submitted_at + farm_job - max(v[1] for vs in spans.values() for v in vs)
    gaps = plan_start - last_analyze, first_apply - plan_stop

    # 5b. A chunk that fails: frame 110 truncated, in chunk 0105
    bad = os.path.join(shot, "shot.0110.pfm")
    good = open(bad, "rb").read()
    with open(bad, "wb") as f:
        f.write(good[:300])
    out2 = os.path.join(work, "out2")
    r = run(submit + ["-o", os.path.join(out2, "v.####.exr"), "--name", "fail", "--max-retries", "1",
                      "--wait", "--timeout", "600"], env=env)
    err = r.stderr.strip().splitlines()[-1] if r.stderr.strip() else ""
    check(r.returncode == 1 and "job testing-sh010-opencue_fail failed: 0105-analyze DEAD after 2 runs (exit 1): "
          f"ocio-tonemap: {bad}: PFM file is truncated" in err, f"the failed job is reported with its frame's error: {err}")
    st = status("testing-sh010-opencue_fail")
    layers = {l["name"]: l["frames"] for l in st["layers"]}
    dead = [f for f in layers["analyze"] if f["state"] == "DEAD"]
    logs = sorted(os.listdir(st["log_dir"]))
    runs = [n for n in logs if n.startswith("testing-sh010-opencue_fail.0105-analyze.rqlog")]
    check([f["name"] for f in dead] == ["0105-analyze"] and len(runs) == 2,
          f"the farm ran the failing chunk twice (--max-retries 1): {runs}")
    written = sorted(n for n in os.listdir(out2) if n.startswith("v.")) if os.path.isdir(out2) else []
    check(layers["plan"][0]["state"] == "DEPEND" and all(f["state"] == "DEPEND" for f in layers["apply"])
          and not written, f"plan and apply wait; no frame was written {written[:4]}")
    # 5c. Fixed, the dead chunk re-run completes the job
    with open(bad, "wb") as f:
        f.write(good)
    r = run(farm_cmd + ["retry", "testing-sh010-opencue_fail", "--wait", "--timeout", "600"], env=env)
    check(r.returncode == 0, "retrying the dead chunk completed the job" + ("" if r.returncode == 0 else ": " + r.stderr[-400:]))
    same_pixels(out2, "after the retry")
finally:
    subprocess.run(["bash", farm_sh, "stop", state])


def alive(pid):
    """Running (a zombie, which init has not reaped yet, is not)."""
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().rsplit(")", 1)[1].split()[0] != "Z"
    except OSError:
        return False


for _ in range(50):
    left = [name for name, p in pids.items() if alive(p)]
    if not left:
        break
    time.sleep(0.2)
check(len(pids) == 3 and not left, f"Cuebot, RQD and PostgreSQL are stopped {left}")

print(f"\nfarm overhead, {len(numbers)} frames of 256x144 in chunks of {CHUNK}, {os.cpu_count()} cores, "
      "one RQD (seconds; the farm's tasks timed by themselves):")
print("| step | single process | on the farm | farm / single |")
print("| --- | --- | --- | --- |")
print(f"| analyze (layer wall, first task start to last stop) | {single_analyze:.2f} | {analyze_wall:.2f} | "
      f"{analyze_wall / single_analyze:.1f}x |")
print(f"| whole shot (apply --temporal centered; farm: submit to done) | {single_apply:.2f} | {farm_job:.1f} | "
      f"{farm_job / single_apply:.1f}x |")
print(f"task seconds summed: analyze {task_s['analyze']:.2f}, plan {task_s['plan']:.2f}, apply {task_s['apply']:.2f}")
print(f"whole job: {to_first:.2f} s from the command to the first task (the check, pyoutline, Cuebot booking the "
      f"host at its next RQD report), {after_last:.2f} s from the last task's end to --wait returning; "
      f"analyze to plan {gaps[0]:.3f} s, plan to apply {gaps[1]:.3f} s")
if failures:
    sys.exit(f"{len(failures)} check(s) failed")
print("all checks passed")
