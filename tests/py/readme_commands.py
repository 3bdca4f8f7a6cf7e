#!/usr/bin/env python3
"""Runs every command the README shows, as a user would type it (ctest readme.commands).

readme_commands.py REPO BUILD WORK

The commands are read from README.md itself: every line of its ```sh blocks (with their
backslash continuations) and every inline `code` span that starts with one of our programs
(ocio-tonemap, build/bin/ocio-tonemap, oiiotool, ociomergeconfigs). Each runs in WORK, where the
README's placeholders are real files:

  IN.exr, in.exr, shot.exr, IN, HDR   the built-in sunlit_interior scene (from `scenes`)
  shot.####.exr                       frames 1001-1100 of a small scene
  IN.hdr, IN.pfm                      the same scene as Radiance RGBE and PFM
  OUT, LDR                            out.png (OUT.png, OUT.exr, OUT.tif are kept as written)
  DIR, /shows/x/...                   folders under WORK
  NAME, LOOK                          "Photographic key 0.18"; COMMAND: every command
  ocio/config.ocio                    a copy of the repository's config (make-config rewrites it)

A `[...]` group of options runs both ways: without every group, with every group, and once per
alternative of an `a|b` group. A command must exit 0. The few that cannot run here are listed
with the reason and the test that covers them instead, so that a new README command is run (or
explicitly excused) rather than silently left out.
"""
import os
import re
import shlex
import shutil
import subprocess
import sys

PROGRAMS = ("ocio-tonemap", "build/bin/ocio-tonemap", "oiiotool", "ociomergeconfigs")
LOOK = "Photographic key 0.18"

# Commands that cannot run here, by their first words, and where they are tested instead
EXCUSED = {
    "bash scripts/test.sh": "the README's second command: it is what .ci/run runs",
    "bash scripts/bench.sh": "a benchmark (minutes); docs/benchmarks.md",
    "bash scripts/fattal_bench.sh": "a benchmark (minutes); docs/fattal-bench.md",
    "bash scripts/png_bench.sh": "a benchmark (minutes); docs/png-bench.md",
    "bash scripts/quality.sh": "a benchmark (minutes); docs/quality.md",
    "bash scripts/fuzz.sh": "run by .ci/run (scripts/fuzz.sh)",
    "cmake": "install.consumer builds, installs and links the package",
    "pip install": "python.module installs the package into a venv",
    "blender": "Hosts.Blender* render through Blender 3.4",
    "ociodisplay": "an interactive viewer: Hosts.Ociodisplay* drive it under Xvfb",
    "python -m ocio_tonemap.farm": "farm.opencue submits it to a real OpenCue farm (tests/py/farm_opencue.py)",
    "export": None,  # sets the environment of the commands after it
}


def sh_blocks(text):
    """Each command of the ```sh blocks and of the indented code blocks (four spaces, after a
    blank line): continuations joined, comments dropped."""
    out = []
    prose = re.sub(r"^```.*?^```", "", text, flags=re.S | re.M)
    indented = re.findall(r"(?:(?<=\n\n)|^)((?:    \S.*\n)+)", prose)
    for block in re.findall(r"^```sh\n(.*?)^```", text, flags=re.S | re.M) + indented:
        joined = re.sub(r"\\\n\s*", " ", block)
        for line in joined.splitlines():
            # A comment starts at a '#' after white space (shot.####.exr is a frame pattern)
            tokens = shlex.split(re.sub(r"(^|\s)#.*$", "", line))
            if tokens:
                out.append(tokens)
    return out


def inline_spans(text):
    """Inline code spans outside the blocks that are commands of our programs."""
    prose = re.sub(r"^```.*?^```", "", text, flags=re.S | re.M)
    out = []
    for span in re.findall(r"`([^`\n]+(?:\n[^`\n]+)*)`", prose):
        span = " ".join(span.split())
        try:
            tokens = shlex.split(span)
        except ValueError:
            continue
        if tokens and tokens[0] in PROGRAMS and len(tokens) > 1:
            out.append(tokens)
    return out


def variants(tokens):
    """The command without its [...] groups, with all of them, and once per alternative."""
    groups, plain, i = [], [], 0
    while i < len(tokens):
        if tokens[i].startswith("["):
            j = i
            while not tokens[j].endswith("]"):
                j += 1
            group = list(tokens[i:j + 1])
            group[0] = group[0][1:]
            group[-1] = group[-1][:-1]
            group = [t for t in group if t]
            groups.append((len(plain), group))
            i = j + 1
        else:
            plain.append(tokens[i])
            i += 1

    def build(choice):  # choice: per group, the tokens to insert (or None)
        out, at = [], 0
        for (pos, _), c in zip(groups, choice):
            out += plain[at:pos] + (c or [])
            at = pos
        return out + plain[at:]

    def alternatives(group):
        if len(group) == 2 and "|" in group[1]:  # --method direct|fft|fast
            return [[group[0], v] for v in group[1].split("|")]
        return [group]

    seen, result = set(), []
    for choice in ([None] * len(groups), [alternatives(g)[0] for _, g in groups]) + tuple(
            [None] * k + [alt] + [None] * (len(groups) - k - 1)
            for k, (_, g) in enumerate(groups) for alt in alternatives(g)):
        v = build(choice)
        if tuple(v) not in seen:
            seen.add(tuple(v))
            result.append(v)
    return result


def need(ok, what):
    """A setup step that must hold (not an assert: python -O drops those)."""
    if not ok:
        sys.exit(f"FAIL: {what}")


def excused(tokens):
    i = 0
    while i < len(tokens) - 1 and re.match(r"^[A-Z_]+=", tokens[i]):  # VAR=value program ...
        i += 1
    line = " ".join(tokens[i:])
    for prefix, why in EXCUSED.items():
        if line == prefix or line.startswith(prefix + " "):
            return prefix, why
    return None, None


def main():
    repo, build, work = (os.path.abspath(p) for p in sys.argv[1:4])
    readme = open(os.path.join(repo, "README.md"), encoding="utf-8").read()
    cli = os.path.join(build, "bin", "ocio-tonemap")
    venv_bin = os.path.join(build, "venv", "bin")
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    env = dict(os.environ)
    env.pop("OCIO", None)
    env.pop("OTM_GRADES", None)
    env["OTM_BUILD"] = build  # scripts/ociom.sh's build folder
    if os.path.isdir(venv_bin):  # PyOpenColorIO 2.6 and ociomergeconfigs (scripts/setup.sh --venv)
        env["PATH"] = venv_bin + os.pathsep + env["PATH"]
    have = lambda p: shutil.which(p, path=env["PATH"]) is not None

    # The placeholders' files
    def run(argv, cwd=work, **kw):
        return subprocess.run(argv, cwd=cwd, env=env, capture_output=True, text=True, timeout=600, **kw)

    if not have("oiiotool"):  # it makes the placeholders' files
        print("SKIP: no oiiotool (OpenImageIO's tools) on PATH")
        return 77
    r = run([cli, "scenes", "-o", "scenes"])
    if r.returncode != 0:
        sys.exit(f"FAIL: {cli} scenes: {r.stderr}")
    scene = os.path.join(work, "scenes", "sunlit_interior.exr")
    shutil.copy(scene, os.path.join(work, "in.exr"))
    need(run(["oiiotool", scene, "-o", os.path.join(work, "in.hdr")]).returncode == 0, "oiiotool: in.hdr")
    need(run([sys.executable, os.path.join(repo, "tests", "consumer", "pfm.py"), "convert", scene,
              os.path.join(work, "in.pfm")]).returncode == 0, "pfm.py convert: in.pfm")
    shutil.copytree(os.path.join(repo, "ocio"), os.path.join(work, "ocio"))
    r = run([cli, "scenes", "-o", "small", "--size", "96x64"])
    need(r.returncode == 0, f"{cli} scenes --size 96x64: {r.stderr}")
    for f in range(1001, 1101):
        shutil.copy(os.path.join(work, "small", "lights.exr"), os.path.join(work, f"shot.{f}.exr"))
    commands = []
    # The commands, from the top-level usage's "commands:" list
    listing = run([cli, "--help"]).stdout.split("\ncommands:\n", 1)[1].split("\n\n", 1)[0]
    names = sorted(set(re.findall(r"^  ([a-z][a-z-]*)\b", listing, flags=re.M)))
    need("apply" in names and "analyze" in names, f"no commands in the usage text: {listing}")

    def substitute(tokens):
        out = []
        for t in tokens:
            if t in ("ocio-tonemap", "build/bin/ocio-tonemap"):
                t = cli
            elif t in ("IN.exr", "in.exr", "shot.exr", "IN", "HDR"):
                t = "in.exr"
            elif t in ("IN.hdr", "IN.pfm"):
                t = "in" + t[2:]
            elif t in ("OUT", "LDR"):
                t = "out.png"
            elif t in ("NAME", "LOOK"):
                t = LOOK
            elif t == "DIR":
                t = "dir"
            elif t in ("A", "T"):  # bloom's --mix A, --threshold T
                t = {"A": "0.5", "T": "1.0"}[t]
            t = t.replace("/shows/x/", work + "/shows/x/").replace("=/shows/x", "=" + work + "/shows/x")
            t = t.replace("=DIR", "=" + work + "/dir")
            out.append(t)
        return out

    def is_command(tokens):  # an inline span that is a whole command, not a name or a fragment
        if tokens[0] == "oiiotool":
            return "-o" in tokens
        if tokens[0] == "ociomergeconfigs":
            return True
        sub = tokens[1]
        if sub.startswith("-") or sub == "COMMAND":
            return True
        return sub in names and (sub not in ("apply", "bloom") or "-o" in tokens)

    for tokens in sh_blocks(readme) + [t for t in inline_spans(readme) if is_command(t)]:
        if "COMMAND" in tokens:  # ocio-tonemap COMMAND --help: every command
            for n in names:
                commands.append([n if t == "COMMAND" else t for t in tokens])
        else:
            commands.append(tokens)

    failures, ran, skipped = [], 0, []
    for tokens in commands:
        prefix, why = excused(tokens)
        if tokens[0] == "bash" and tokens[1].endswith("scripts/demo.sh"):
            # The README's first command: scripts/setup.sh (what .ci/run runs before the tests),
            # then the script's job, which runs here as the script runs it
            job = [l.split(None, 1)[1] for l in open(os.path.join(repo, "scripts", "demo.sh"))
                   if l.startswith('"$root/build/bin/ocio-tonemap"')]
            need(len(job) == 1, "scripts/demo.sh: expected one ocio-tonemap command")
            tokens = ["ocio-tonemap"] + shlex.split(job[0].replace('"$root/out"', "out"))
        if prefix == "export":  # export OCIO=/path/to/...: the config's path here
            var = tokens[1].split("=", 1)[0]
            env[var] = os.path.join(work, "ocio", "config.ocio")
            continue
        if why:
            skipped.append(f"{' '.join(tokens)}: {why}")
            continue
        if tokens[0] not in PROGRAMS and not re.match(r"^[A-Z_]+=", tokens[0]) and tokens[0] not in ("python", "python3"):
            failures.append(f"{' '.join(tokens)}: not a command this test knows; run it here or excuse it in EXCUSED")
            continue
        for v in map(substitute, variants(tokens)):
            program = next(t for t in v if not re.match(r"^[A-Z_]+=", t))
            cwd = work
            if program == "ociomergeconfigs":
                # Its kit first (README: "scripts/ociom.sh KIT writes a merge kit ... In the kit folder:")
                kit = os.path.join(work, "kit")
                r = run(["bash", os.path.join(repo, "scripts", "ociom.sh"), kit])
                if r.returncode != 0:
                    failures.append(f"scripts/ociom.sh {kit}: exit {r.returncode}: {r.stderr.strip()[-400:]}")
                    continue
                cwd = kit
            if program in ("python", "python3", "ociomergeconfigs") and not os.path.isdir(venv_bin):
                skipped.append(f"{shlex.join(v)}: needs build/venv (scripts/setup.sh --venv)")
                continue
            if program == "oiiotool" and not have("oiiotool"):
                skipped.append(f"{shlex.join(v)}: no oiiotool")
                continue
            os.makedirs(os.path.join(work, "shows", "x"), exist_ok=True)
            line = shlex.join(v)
            if ">" in tokens:  # a redirection in the README: run through the shell
                line = " ".join(shlex.quote(t) if t != ">" else ">" for t in v)
            try:
                r = subprocess.run(line, shell=True, cwd=cwd, env=env, capture_output=True, text=True, timeout=300)
            except subprocess.TimeoutExpired:
                ran += 1
                failures.append(f"{line}: still running after 300 s")
                continue
            ran += 1
            status = "ok" if r.returncode == 0 else f"FAIL (exit {r.returncode})"
            print(f"{status}: {line}", flush=True)
            if r.returncode != 0:
                failures.append(f"{line}: exit {r.returncode}: {(r.stderr or r.stdout).strip()[-600:]}")
    if not os.path.isfile(os.path.join(work, "out", "contact_sheet.png")):
        failures.append("scripts/demo.sh's job wrote no out/contact_sheet.png")
    for s in skipped:
        print(f"not run: {s}")
    print(f"{ran} README commands run, {len(skipped)} not run (reasons above), {len(failures)} failed")
    for f in failures:
        print(f"FAIL: {f}")
    return 1 if failures or ran == 0 else 0


if __name__ == "__main__":
    sys.exit(main())
