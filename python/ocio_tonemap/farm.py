"""A shot's two-pass tone map as one render-farm job (OpenCue).

    python -m ocio_tonemap.farm opencue SHOT.####.exr --frames 1001-1100 --chunk 10 \\
        -o OUT.####.exr [--temporal centered ...] [--write-grades DIR] [operator options]
    python -m ocio_tonemap.farm status JOB [--json]
    python -m ocio_tonemap.farm wait JOB [--timeout S]
    python -m ocio_tonemap.farm retry JOB [--wait]

``opencue`` builds the job with pyoutline (``pip install 'ocio_tonemap[opencue]'``) and submits
it to the Cuebot of ``CUEBOT_HOSTS``. The job has three layers of ``ocio-tonemap`` commands, the
steps of docs/shots.md, "Two passes on a render farm":

1. ``analyze``: the frames in chunks, ``analyze IN --frames CHUNK --stats-dir WORK/stats``;
2. ``plan``: one task, after every analyze chunk (layer on layer):
   ``plan WORK/stats -o WORK/plan.json`` with the temporal options and ``--write-grades``;
3. ``apply``: the frames in chunks, after the plan (layer on layer):
   ``apply IN --frames CHUNK --plan WORK/plan.json -o OUT``.

Each chunk's frames come from Cuebot's ``#FRAMESPEC#`` token (``1001-1010``, ``1001-1019x2``),
which ends where the chunk ends, also for a short last chunk. The frames come out bit-identical
to one process running ``apply IN --frames LIST --temporal ... -o OUT``.

Before submitting, the three steps run here on the first frame into a temporary folder, so a bad
option or file fails now, with the CLI's own one-line error, not in every task on the farm
(``--no-check`` skips it). Paths are made absolute: the farm runs each task in its own folder.
Options this tool does not know are the operator's: they go to analyze and apply alike.
"""

from __future__ import annotations

import argparse
import functools
import json
import os
import re
import shlex
import shutil
import subprocess
import sys
import tempfile
import time

PROG = "python -m ocio_tonemap.farm"

# apply's options that analyze does not take (output encoding, OCIO engine, bloom): NAME -> has a value
_APPLY_ONLY = {"--display": True, "--engine": True, "--look": True, "--gamut": True, "--depth": True,
               "--compression": True, "--force": False, "--bloom-radius": True, "--bloom-method": True,
               "--bloom-mix": True, "--bloom-threshold": True, "--report": True, "--auto-score": False}
# plan's options (the temporal model), given to plan only
_PLAN = ("--temporal", "--adapt-up", "--adapt-down", "--cut-threshold", "--cuts", "--fps")


# stands for a chunk's frames in a step's words: Cuebot's #FRAMESPEC# on the farm, one frame in the check
CHUNK = object()


class FarmError(Exception):
    """A one-line error for the user; the tool prints it and exits non-zero."""


# --- frame lists ---------------------------------------------------------------------------

_ITEM = re.compile(r"^(\d+)(?:-(\d+)(?:x(\d+))?)?$")


def parse_frames(spec: str) -> list[int]:
    """The frames of a list in the CLI's --frames syntax, which Cuebot's ranges share:
    ``1001-1100``, ``1001-1100x2``, ``1001,1005,1010-1020``, ascending and not negative (Cuebot
    names a task after its first frame, and cuts an unordered range into chunks the CLI refuses).
    Raises FarmError naming the item."""
    frames: list[int] = []
    for item in spec.split(","):
        m = _ITEM.match(item.strip())
        if not m:
            raise FarmError(f"--frames: '{item}' is not A, A-B or A-BxN (e.g. 1001-1100, 1001-1100x2)")
        a = int(m.group(1))
        b = int(m.group(2)) if m.group(2) is not None else a
        step = int(m.group(3)) if m.group(3) else 1
        if b < a or step < 1:
            raise FarmError(f"--frames: '{item}' must run upwards with a step >= 1")
        if frames and a <= frames[-1]:
            raise FarmError(f"--frames: '{item}' must come after frame {frames[-1]} (ascending, each frame once)")
        frames.extend(range(a, b + 1, step))
    return frames


# --- the job ---------------------------------------------------------------------------------

def _split_args(extra: list[str]) -> tuple[list[str], list[str]]:
    """Splits the options this tool does not know into (operator options for analyze and apply,
    apply-only options); the plan's are this tool's own."""
    op, app = [], []
    i = 0
    while i < len(extra):
        a = extra[i]
        name = a.split("=", 1)[0]
        if name in _APPLY_ONLY:
            n = 1 if (_APPLY_ONLY[name] and "=" not in a) else 0
            app.extend(extra[i:i + 1 + n])
            i += 1 + n
        elif not a.startswith("-"):
            raise FarmError(f"unexpected argument '{a}' (one input pattern, IN; operator options go after it)")
        else:
            # an operator option and its value, if the next word is not an option
            n = 1 if (i + 1 < len(extra) and not extra[i + 1].startswith("--") and "=" not in a) else 0
            op.extend(extra[i:i + 1 + n])
            i += 1 + n
    return op, app


def _engine_ocio(apply_args: list[str]) -> bool:
    return any(a == "--engine=ocio" or (a == "--engine" and apply_args[i + 1:i + 2] == ["ocio"])
               for i, a in enumerate(apply_args))


def commands(args, op_args: list[str], apply_args: list[str], cli: str,
             work: str | None = None, output: str | None = None, grades_dir: str | None = None) -> dict:
    """The three steps' command lines (lists of words; CHUNK stands for a chunk's frames).
    work, output and grades_dir replace the job's (the submit-time check's temporary folder).
    --config goes to analyze (its looks) and plan (its grades), and to apply with --engine ocio
    (apply refuses it otherwise)."""
    work = work or args.work
    output = output or args.output
    stats, plan = os.path.join(work, "stats"), os.path.join(work, "plan.json")
    config = ["--config", args.config] if args.config else []
    plan_opts = []
    for name in _PLAN:
        value = getattr(args, name[2:].replace("-", "_"))
        if value is not None:
            plan_opts += [name, str(value)]
    grades = ["--write-grades", grades_dir or args.write_grades] if args.write_grades else []
    return {
        "analyze": [cli, "analyze", args.input, "--frames", CHUNK, "--stats-dir", stats, "-q"]
                   + config + op_args,
        "plan": [cli, "plan", stats, "-o", plan, "-q"] + plan_opts + grades + config,
        "apply": [cli, "apply", args.input, "--frames", CHUNK, "--plan", plan, "-o", output, "-q"]
                 + (config if _engine_ocio(apply_args) else []) + op_args + apply_args,
    }


def _shell(words: list, chunk_token: str) -> str:
    return " ".join(chunk_token if w is CHUNK else shlex.quote(w) for w in words)


def _check(args, op_args: list[str], apply_args: list[str], cli: str) -> None:
    """Runs the three steps on the first frame into a temporary folder (its stats, plan, grades
    and output); raises FarmError with the CLI's own message when one fails."""
    frame = str(args.frame_list[0])
    with tempfile.TemporaryDirectory(prefix="otm-farm-check-") as tmp:
        os.makedirs(os.path.join(tmp, "out"))
        cmds = commands(args, op_args, apply_args, cli, work=tmp,
                        output=os.path.join(tmp, "out", os.path.basename(args.output)),
                        grades_dir=os.path.join(tmp, "grades"))
        for step in ("analyze", "plan", "apply"):
            words = [frame if w is CHUNK else w for w in cmds[step]]
            try:
                r = subprocess.run(words, capture_output=True, text=True)
            except OSError as e:
                raise FarmError(f"--ocio-tonemap: cannot run '{cli}' here: {e.strerror} (--no-check skips the "
                                "check, for an executable only the farm's nodes have)")
            if r.returncode != 0:
                lines = [ln for ln in (r.stderr or r.stdout).splitlines() if ln.strip()]
                raise FarmError(f"check on frame {frame}, {step}: {lines[-1] if lines else f'exit {r.returncode}'}"
                                " (--no-check skips this check)")


def _import_outline(session_dir: str):
    # pyoutline reads its configuration when imported: its session folder (the serialized
    # outline) goes into the work folder unless the user set one
    os.environ.setdefault("OUTLINE_OUTLINE_SESSION_DIR", session_dir)
    try:
        import outline  # noqa: F401
        import outline.cuerun
        import outline.util
        from outline.depend import DependType
        from outline.modules.shell import Shell
    except ImportError as e:
        raise FarmError(f"OpenCue's pyoutline is not installed ({e}): pip install 'ocio_tonemap[opencue]'")
    return outline, Shell, DependType


def build_outline(args, cmds: dict):
    """The pyoutline Outline of the job: three Shell layers, layer-on-layer dependencies."""
    outline, Shell, DependType = _import_outline(os.path.join(args.work, "sessions"))
    if args.uid is not None:
        outline.util.get_uid = lambda: args.uid
    ol = outline.Outline(args.name, shot=args.shot, show=args.show, user=args.user)
    if os.environ.get("OCIO") and not args.config:
        ol.set_env("OCIO", _abs(os.environ["OCIO"]), pre=True)
    common = {"service": args.service} if args.service else {}
    if args.cores:
        common["cores"] = args.cores
    if args.memory:
        common["memory"] = args.memory
    frames = args.frames.replace(" ", "")
    analyze = Shell("analyze", command=_shell(cmds["analyze"], "#FRAMESPEC#"), range=frames,
                    chunk=args.chunk, **common)
    plan = Shell("plan", command=_shell(cmds["plan"], ""), range=str(args.frame_list[0]), chunk=1, **common)
    plan.depend_on(analyze, DependType.LayerOnLayer)
    apply_ = Shell("apply", command=_shell(cmds["apply"], "#FRAMESPEC#"), range=frames,
                   chunk=args.chunk, **common)
    apply_.depend_on(plan, DependType.LayerOnLayer)
    for layer in (analyze, plan, apply_):
        ol.add_layer(layer)
    return ol


def _abs(path: str) -> str:
    """An absolute path; an OCIO URI (ocio://default) as it is."""
    return path if "://" in path else os.path.abspath(path)


def _launcher(args, ol):
    import outline.cuerun
    flags = {"maxretries": args.max_retries, "priority": args.priority, "pause": args.pause}
    return outline.cuerun.OutlineLauncher(ol, **flags)


# --- querying the farm -----------------------------------------------------------------------

def _api():
    try:
        import opencue
        import opencue.api  # noqa: F401
    except ImportError as e:
        raise FarmError(f"OpenCue's pycue is not installed ({e}): pip install 'ocio_tonemap[opencue]'")
    return opencue


def _first_line(e: BaseException) -> str:
    lines = [ln for ln in str(e).splitlines() if ln.strip()]
    return lines[0] if lines else type(e).__name__


def _cuebot_error(e: BaseException) -> FarmError:
    return FarmError(f"Cuebot at CUEBOT_HOSTS={os.environ.get('CUEBOT_HOSTS', 'localhost')}: {_first_line(e)}")


def _find_job(name: str):
    """The job named `name` (its callers turn Cuebot's errors into one line: _cuebot_call)."""
    jobs = _api().api.getJobs(job=[name], include_finished=True)
    if not jobs:
        raise FarmError(f"JOB: no job named '{name}' on Cuebot")
    # the newest, where one name was used twice
    return max(jobs, key=lambda j: j.data.start_time)


_LOG_TAIL = 64 * 1024  # bytes of a frame's RQD log read for its error: the CLI's error is its last line


def _frame_error(job, frame) -> str:
    """The last ocio-tonemap error line of a frame's RQD log (a regular file; its last 64 KB), or
    where the log is."""
    path = os.path.join(job.data.log_dir, f"{job.data.name}.{frame.data.name}.rqlog")
    try:
        if not os.path.isfile(path):  # absent here, a folder or a FIFO
            return f"log: {path}"
        with open(path, "rb") as f:
            f.seek(max(0, os.path.getsize(path) - _LOG_TAIL))
            lines = f.read(_LOG_TAIL).decode(errors="replace").splitlines()
    except OSError:
        return f"log: {path}"
    for line in reversed(lines):
        i = line.find("ocio-tonemap")
        if i >= 0 and ": " in line[i:]:
            return line[i:]
    return f"log: {path}"


def _layer_frames(layer) -> list:
    """Every frame of a layer: Cuebot answers 500 at a time."""
    frames, page = [], 1
    while True:
        got = layer.getFrames(page=page, limit=500)
        frames += got
        if len(got) < 500:
            return frames
        page += 1


def _cuebot_call(f):
    """f with Cuebot's errors (grpc's, many lines) as one FarmError line."""
    @functools.wraps(f)
    def call(*a, **kw):
        try:
            return f(*a, **kw)
        except FarmError:
            raise
        except Exception as e:
            raise _cuebot_error(e)
    return call


@_cuebot_call
def job_status(name: str) -> dict:
    """The job's state and each frame's, as plain data (times in seconds since the epoch)."""
    opencue = _api()
    job = _find_job(name)
    state_name = opencue.api.job_pb2.FrameState.Name
    layers = []
    for layer in job.getLayers():
        frames = []
        for f in _layer_frames(layer):
            d = f.data
            entry = {"name": d.name, "number": d.number, "state": state_name(d.state),
                     "retries": d.retry_count, "exit_status": d.exit_status,
                     "start_time": d.start_time, "stop_time": d.stop_time, "host": d.last_resource}
            if entry["state"] == "DEAD":
                entry["error"] = _frame_error(job, f)
            frames.append(entry)
        frames.sort(key=lambda e: e["number"])
        layers.append({"name": layer.data.name, "frames": frames})
    order = {"analyze": 0, "plan": 1, "apply": 2}
    layers.sort(key=lambda l: order.get(l["name"], 9))
    # counted from the frames: the job's own totals lag behind a retry
    counts = {k: 0 for k in ("total", "succeeded", "running", "waiting", "depend", "dead", "eaten")}
    for l in layers:
        for f in l["frames"]:
            counts["total"] += 1
            key = f["state"].lower()
            if key in counts:
                counts[key] += 1
    return {"job": job.data.name, "state": opencue.api.job_pb2.JobState.Name(job.data.state),
            "start_time": job.data.start_time, "stop_time": job.data.stop_time,
            "log_dir": job.data.log_dir, "frames": counts,
            "layers": layers}


def _dead(status: dict) -> list[str]:
    # Cuebot's retry_count counts the runs after the first
    return [f"{f['name']} DEAD after {f['retries'] + 1} runs (exit {f['exit_status']}): {f['error']}"
            for l in status["layers"] for f in l["frames"] if f["state"] == "DEAD"]


def wait(name: str, timeout: float, quiet: bool = False) -> dict:
    """Waits until every frame succeeded (returns the status) or one is dead (raises FarmError
    naming each dead frame and its error). Cuebot retries a failed frame --max-retries times
    before it is dead."""
    t0 = time.time()
    last = None
    while True:
        st = job_status(name)
        n = st["frames"]
        line = (f"{st['job']}: {n['succeeded']}/{n['total']} succeeded, {n['running']} running, "
                f"{n['waiting']} waiting, {n['depend']} depend, {n['dead']} dead")
        if not quiet and line != last:
            print(line, file=sys.stderr, flush=True)
            last = line
        if n["dead"]:
            dead = _dead(st)
            raise FarmError(f"job {st['job']} failed: " + "; ".join(dead)
                            + f" (fix it, then: {PROG} retry {st['job']})")
        if n["total"] and n["succeeded"] == n["total"]:
            return st
        if st["state"] == "FINISHED":   # killed, or frames eaten
            raise FarmError(f"job {st['job']} finished with {n['total'] - n['succeeded']} of {n['total']} "
                            f"tasks not succeeded ({n['eaten']} eaten; killed?)")
        if time.time() - t0 > timeout:
            raise FarmError(f"--timeout: job {st['job']} still running after {timeout:g} s")
        # poll often at first (a short job's end is seen within 0.25 s), then once a second
        time.sleep(0.25 if time.time() - t0 < 60 else 1.0)


@_cuebot_call
def retry(name: str) -> int:
    """Retries the job's dead frames; returns how many."""
    opencue = _api()
    job = _find_job(name)
    dead_state = opencue.api.job_pb2.FrameState.Value("DEAD")
    dead = {f["name"]: f for l in job_status(name)["layers"] for f in l["frames"] if f["state"] == "DEAD"}
    if not dead:
        raise FarmError(f"JOB: '{job.data.name}' has no dead frame to retry")
    job.retryFrames(state=[dead_state])
    # Cuebot queues the retry: wait until each of those frames has left DEAD or has run again (a
    # later start), so that a wait right after this reads the new state, not the old one
    t0 = time.time()
    while True:
        now = {f["name"]: f for l in job_status(name)["layers"] for f in l["frames"]}
        if all(now[n]["state"] != "DEAD" or now[n]["start_time"] > d["start_time"] or
               now[n]["retries"] != d["retries"] for n, d in dead.items()):
            return len(dead)
        if time.time() - t0 > 60:
            raise FarmError(f"JOB: Cuebot did not retry the dead frames of '{job.data.name}' in 60 s")
        time.sleep(0.1)


# --- the command line ------------------------------------------------------------------------

def _positive(name, kind=int, lo=1, hi=None):
    def parse(s):
        try:
            v = kind(s)
        except ValueError:
            raise argparse.ArgumentTypeError(f"'{s}' is not a number")
        if v < lo or (hi is not None and v > hi):
            raise argparse.ArgumentTypeError(f"{s} is outside [{lo}, {hi if hi is not None else 'inf'}]")
        return v
    return parse


class _Parser(argparse.ArgumentParser):
    """argparse with one-line errors ("PROG COMMAND: argument --chunk: 0 is outside [1, 100000]")
    and no abbreviated options (an operator option is never taken for a prefix of ours)."""

    def __init__(self, *a, **kw):
        kw.setdefault("allow_abbrev", False)
        super().__init__(*a, **kw)

    def error(self, message):
        print(f"{self.prog}: {message} (--help lists the options)", file=sys.stderr)
        sys.exit(2)


def _parser() -> argparse.ArgumentParser:
    p = _Parser(prog=PROG, description="A shot's two-pass tone map as a render-farm job.")
    sub = p.add_subparsers(dest="command", required=True, metavar="COMMAND", parser_class=_Parser)

    s = sub.add_parser("opencue", help="submit analyze, plan and apply as one OpenCue job (pyoutline)",
                       description="Submits the shot's analyze (chunked), plan (one task) and apply (chunked) "
                                   "as one OpenCue job. Options it does not list are operator options "
                                   "(see 'ocio-tonemap apply --help'), given to analyze and apply.",
                       usage=f"{PROG} opencue IN --frames LIST -o OUT [options] [operator options]")
    s.add_argument("input", metavar="IN", help="the shot's frame pattern (shot.####.exr, shot.%%04d.exr)")
    s.add_argument("--frames", required=True, metavar="LIST",
                   help="the frames: 1001-1100, 1001-1100x2, 1001,1005,1010-1020 (the job's range)")
    s.add_argument("-o", dest="output", required=True, metavar="OUT", help="the output frame pattern")
    s.add_argument("--chunk", type=_positive("--chunk", hi=100000), default=10, metavar="N",
                   help="frames per analyze and apply task, [1, 100000] [10]")
    s.add_argument("--work", metavar="DIR",
                   help="where the per-frame statistics (DIR/stats) and the plan (DIR/plan.json) go, on "
                        "storage every node sees; a DIR/stats with files is refused [OUT's folder/"
                        "ocio-tonemap-farm/NAME]")
    s.add_argument("--write-grades", metavar="DIR", help="plan also writes one grade folder per frame, DIR/FRAME")
    s.add_argument("--config", metavar="PATH", help="the OCIO config (analyze's looks, plan's grades, apply "
                   "--engine ocio) [$OCIO, passed to the job, else the bundled config]")
    t = s.add_argument_group("temporal options (plan)")
    t.add_argument("--temporal", choices=["none", "causal", "centered"], help="[centered]")
    t.add_argument("--adapt-up", metavar="S", help="seconds [1]")
    t.add_argument("--adapt-down", metavar="S", help="seconds [0.333]")
    t.add_argument("--cut-threshold", metavar="STOPS", help="[1.5]")
    t.add_argument("--cuts", metavar="FILE", help="frames that start a new shot")
    t.add_argument("--fps", metavar="FPS", help="[the frames' framesPerSecond, else 24]")
    j = s.add_argument_group("the job (pyoutline's conventions)")
    j.add_argument("--name", default="tonemap", help="the job's name; Cuebot makes it SHOW-SHOT-USER_NAME [tonemap]")
    j.add_argument("--show", help="[$SHOW, else pyoutline's default_show]")
    j.add_argument("--shot", help="[$SHOT, else pyoutline's default_shot]")
    j.add_argument("--user", help="[the current user]")
    j.add_argument("--uid", type=_positive("--uid", lo=1), help="the uid the job is submitted as "
                   "(Cuebot refuses 0, root) [the current uid]")
    j.add_argument("--service", help="the Cuebot service of every layer [default]")
    j.add_argument("--cores", type=_positive("--cores", float, lo=0.01), help="cores per task [the service's]")
    j.add_argument("--memory", metavar="SIZE", help="memory per task, e.g. 2g [the service's]")
    j.add_argument("--priority", type=_positive("--priority", lo=0), default=1, help="[1]")
    j.add_argument("--max-retries", type=_positive("--max-retries", lo=0, hi=16), default=2,
                   help="tries of a failed task before it is dead, [0, 16] [2]")
    j.add_argument("--pause", action="store_true", help="submit the job paused")
    s.add_argument("--ocio-tonemap", dest="cli", metavar="PATH",
                   help="the ocio-tonemap executable, as the farm's nodes find it [the absolute path of "
                        "ocio-tonemap on this machine's PATH]")
    s.add_argument("--no-check", action="store_true",
                   help="do not run the three steps on the first frame here before submitting")
    s.add_argument("--dry-run", action="store_true", help="print the job's spec (Cuebot XML) and submit nothing")
    s.add_argument("--wait", action="store_true", help="wait for the job; exit 1 if a frame is dead, naming its error")
    s.add_argument("--timeout", type=_positive("--timeout", float, lo=0), default=86400.0, metavar="S",
                   help="with --wait: seconds [86400]")

    st = sub.add_parser("status", help="a job's frames and their states")
    st.add_argument("job", metavar="JOB", help="the job's name as Cuebot shows it")
    st.add_argument("--json", action="store_true", help="as JSON (times in seconds since the epoch)")
    w = sub.add_parser("wait", help="wait for a job; exit 1 if a frame is dead, naming its error")
    w.add_argument("job", metavar="JOB")
    w.add_argument("--timeout", type=_positive("--timeout", float, lo=0), default=86400.0, metavar="S")
    r = sub.add_parser("retry", help="retry a job's dead frames (after fixing what failed)")
    r.add_argument("job", metavar="JOB")
    r.add_argument("--wait", action="store_true", help="then wait for the job")
    r.add_argument("--timeout", type=_positive("--timeout", float, lo=0), default=86400.0, metavar="S")
    return p


def _submit(args, extra: list[str]) -> int:
    args.frame_list = parse_frames(args.frames)
    op_args, apply_args = _split_args(extra)
    cli = args.cli or shutil.which("ocio-tonemap")
    if not cli:
        raise FarmError("--ocio-tonemap: no ocio-tonemap on PATH; give the executable as the farm's nodes find it")
    if os.sep in cli:
        cli = os.path.abspath(cli)
    args.input = os.path.abspath(args.input)
    args.output = os.path.abspath(args.output)
    if args.input == args.output:
        raise FarmError(f"-o: '{args.output}' is the input pattern; the input is never overwritten")
    if not re.fullmatch(r"[A-Za-z0-9_.-]+", args.name):
        raise FarmError(f"--name: '{args.name}' may hold only letters, digits, '_', '.' and '-'")
    args.work = os.path.abspath(args.work or os.path.join(os.path.dirname(args.output), "ocio-tonemap-farm",
                                                          args.name))
    # plan reads every file of WORK/stats: another job's would be planned with this one's
    stats = os.path.join(args.work, "stats")
    if os.path.isdir(stats) and os.listdir(stats):
        raise FarmError(f"--work: {stats} holds statistics of an earlier job; remove it or give another --work "
                        "or --name (retry a dead job with: retry JOB)")
    for name in ("write_grades", "cuts"):
        v = getattr(args, name)
        if v:
            setattr(args, name, os.path.abspath(v))
    if args.config:
        args.config = _abs(args.config)
    if args.uid is None and not args.dry_run and os.getuid() == 0:
        raise FarmError("--uid: Cuebot refuses jobs submitted as root; give --user and --uid of the account "
                        "the job runs as")
    if not args.no_check:
        _check(args, op_args, apply_args, cli)
    cmds = commands(args, op_args, apply_args, cli)
    if args.dry_run:
        # pyoutline sets up a session folder even to serialize: a temporary one, removed
        with tempfile.TemporaryDirectory(prefix="otm-farm-dry-") as tmp:
            os.environ["OUTLINE_OUTLINE_SESSION_DIR"] = tmp
            spec = _launcher(args, build_outline(args, cmds)).serialize(use_pycuerun=False)
        print(_pretty(spec))
        return 0
    ol = build_outline(args, cmds)
    launcher = _launcher(args, ol)
    os.makedirs(args.work, exist_ok=True)
    try:
        jobs = launcher.launch(use_pycuerun=False)
    except Exception as e:
        raise FarmError(f"Cuebot refused the job: {_first_line(e)}")
    name = jobs[0].name()
    print(name, flush=True)
    if args.wait:
        wait(name, args.timeout)
    return 0


def _pretty(spec: str) -> str:
    """Cuebot's XML spec, indented (its DOCTYPE line kept)."""
    import xml.dom.minidom
    try:
        return xml.dom.minidom.parseString(spec).toprettyxml(indent="  ")
    except Exception:
        return spec


def _print_status(st: dict) -> None:
    n = st["frames"]
    print(f"{st['job']} {st['state']}: {n['succeeded']}/{n['total']} succeeded, {n['dead']} dead")
    for l in st["layers"]:
        for f in l["frames"]:
            span = (f"{f['stop_time'] - f['start_time']} s" if f["stop_time"] else "")
            err = f"  {f['error']}" if "error" in f else ""
            runs = f"runs {f['retries'] + 1}" if f["start_time"] else ""
            print(f"  {f['name']:<20} {f['state']:<10} {runs:<7} {span}{err}")


def main(argv: list[str] | None = None) -> int:
    p = _parser()
    argv = sys.argv[1:] if argv is None else argv
    args, extra = p.parse_known_args(argv)
    try:
        if args.command == "opencue":
            return _submit(args, extra)
        if extra:
            p.error(f"unrecognized arguments: {' '.join(extra)}")
        if args.command == "status":
            st = job_status(args.job)
            if args.json:
                print(json.dumps(st, indent=1))
            else:
                _print_status(st)
            return 0
        if args.command == "wait":
            wait(args.job, args.timeout)
            return 0
        if args.command == "retry":
            n = retry(args.job)
            print(f"retrying {n} dead frame{'s' if n != 1 else ''} of {args.job}", file=sys.stderr)
            if args.wait:
                wait(args.job, args.timeout)
            return 0
    except FarmError as e:
        print(f"{PROG} {args.command}: {e}", file=sys.stderr)
        return 1
    return 2


if __name__ == "__main__":
    sys.exit(main())
