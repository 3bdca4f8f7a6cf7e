#!/usr/bin/env python3
"""Checks that the folders are the layers (docs/architecture.md, "Layers").

  python3 scripts/check_layers.py [BUILD_DIR]

Fails (exit 1, one line per finding) on:
  - an include of a higher layer, or of a sibling that is not below (io and plugin, say);
  - a CMake target that links an otm_ target it may not, or a source list with a `../` path, or
    a folder whose sources feed a target defined elsewhere;
  - file or OCIO I/O headers in the layers that do none (util, core, filters, metrics, operators, engine);
  - with BUILD_DIR: an otm:: symbol that a layer's archive (lib/libotm_*.a) uses and only a layer
    it may not depend on defines (nm), so a dependency hidden from the includes is caught too.
"""
import os
import re
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# Each layer and the layers it may use (the closure is computed below).
LAYERS = {
    "util": [],
    "core": ["util"],
    "filters": ["core"],
    "operators": ["filters"],
    "metrics": ["core"],
    "engine": ["operators", "metrics"],
    "fs": ["util"],
    "io": ["engine", "fs"],
    "plugin": ["engine", "fs"],
    "scenes": ["core"],
    "options": ["operators"],
    "cli": ["io", "plugin", "scenes", "options"],
    "bench": ["io", "plugin", "scenes", "options"],
    "python": ["plugin"],
}
# The layers that do no I/O: they may not include these headers
NO_IO = {"util", "core", "filters", "metrics", "operators", "engine", "scenes"}
IO_HEADERS = re.compile(r"^(fstream|filesystem|fcntl\.h|unistd\.h|dirent\.h|signal\.h|sys/stat\.h|"
                        r"OpenImageIO/(imageio|imagebuf|imagebufalgo|filesystem)\.h|OpenEXR/.*|Imf\w*\.h|OpenColorIO/.*)$")
TARGETS = {"otm_util": "util", "otm_core": "core", "otm_filters": "filters", "otm_metrics": "metrics", "otm_operators": "operators",
           "otm_engine": "engine", "otm_fs": "fs", "otm_io": "io", "otm_ocio": "plugin",
           "otm_scenes": "scenes", "otm_options": "options"}
# Every target whose links are checked: the layers' archives and the programs and module above them
LINKERS = dict(TARGETS, **{"ocio-tonemap": "cli", "ocio-tonemap-bench": "bench", "_core": "python"})


def closure(layer):
    seen, todo = set(), list(LAYERS[layer])
    while todo:
        d = todo.pop()
        if d not in seen:
            seen.add(d)
            todo += LAYERS[d]
    return seen


ALLOWED = {layer: closure(layer) | {layer} for layer in LAYERS}


def layer_of_path(rel):
    """The layer of a file of the tree (relative path), or None (tests, third_party, ...)."""
    parts = rel.split("/")
    if parts[0] == "src" and len(parts) > 2:
        return parts[1] if parts[1] in LAYERS else "?"
    if parts[0] == "plugin":
        return "plugin"
    if parts[0] == "python" and rel.endswith((".cpp", ".h")):
        return "python"
    return None


def layer_of_include(inc, including):
    """The layer of a quoted include as the compiler resolves it."""
    here = os.path.join(ROOT, os.path.dirname(including), inc)
    if os.path.isfile(here):
        return layer_of_path(os.path.relpath(here, ROOT))
    if os.path.isfile(os.path.join(ROOT, "src", inc)):
        return layer_of_path("src/" + inc)
    if os.path.isfile(os.path.join(ROOT, "plugin", "src", inc)) or inc.startswith("ocio_tonemap/"):
        return "plugin"
    return "?"


def sources():
    out = subprocess.run(["git", "ls-files", "--cached", "--others", "--exclude-standard", "src", "plugin", "python"],
                         cwd=ROOT, capture_output=True, text=True, check=True).stdout.split()
    return sorted({f for f in out if f.endswith((".cpp", ".h", ".h.in")) and os.path.isfile(os.path.join(ROOT, f))})


def check_includes(problems):
    for rel in sources():
        layer = layer_of_path(rel)
        if layer is None:
            continue
        if layer == "?":
            problems.append(f"{rel}: src/{rel.split('/')[1]} is not a layer of scripts/check_layers.py LAYERS")
            continue
        with open(os.path.join(ROOT, rel), encoding="utf-8") as f:
            for n, line in enumerate(f, 1):
                m = re.match(r'\s*#\s*include\s+"([^"]+)"', line)
                if m:
                    dep = layer_of_include(m.group(1), rel)
                    if dep == "?":
                        problems.append(f"{rel}:{n}: includes \"{m.group(1)}\", which is no file of the tree")
                    elif dep not in ALLOWED[layer]:
                        problems.append(f"{rel}:{n}: {layer} includes {dep} (\"{m.group(1)}\"); "
                                        f"{layer} may use only {', '.join(sorted(ALLOWED[layer] - {layer})) or 'nothing'}")
                m = re.match(r"\s*#\s*include\s+<([^>]+)>", line)
                if m and layer in NO_IO and IO_HEADERS.match(m.group(1)):
                    problems.append(f"{rel}:{n}: {layer} does no I/O but includes <{m.group(1)}>")
                # <engine/x.h> resolves through the same -I as "engine/x.h": held to the same rule
                if m and (m.group(1).startswith("ocio_tonemap/") or os.path.isfile(os.path.join(ROOT, "src", m.group(1)))
                          or os.path.isfile(os.path.join(ROOT, "plugin", "src", m.group(1)))):
                    dep = layer_of_include(m.group(1), rel)
                    if dep not in ALLOWED[layer]:
                        problems.append(f"{rel}:{n}: {layer} includes {dep} (<{m.group(1)}>); "
                                        f"{layer} may use only {', '.join(sorted(ALLOWED[layer] - {layer})) or 'nothing'}")


def check_cmake(problems):
    for dirpath, dirs, files in os.walk(ROOT):
        rel_dir = os.path.relpath(dirpath, ROOT)
        if rel_dir.startswith(("build", "third_party", ".git", "tests", "out", "dist", ".venv", "shared")):
            dirs[:] = []
            continue
        if "CMakeLists.txt" not in files:
            continue
        text = open(os.path.join(dirpath, "CMakeLists.txt"), encoding="utf-8").read()
        text = re.sub(r"#[^\n]*", "", text)
        for m in re.finditer(r"(?:add_library|add_executable|target_sources|pybind11_add_module)\(\s*(\S+)([^)]*)\)", text):
            for src in re.findall(r"[^\s\"]+\.(?:cpp|h)\b", m.group(2)):
                path = src.replace("${CMAKE_CURRENT_SOURCE_DIR}", dirpath).replace("${PROJECT_SOURCE_DIR}", ROOT)
                path = os.path.normpath(os.path.join(dirpath, path))
                if not path.startswith(dirpath + os.sep):
                    problems.append(f"{rel_dir}/CMakeLists.txt: {m.group(1)} takes {src}, outside its folder")
            if m.group(0).startswith("target_sources"):
                problems.append(f"{rel_dir}/CMakeLists.txt: target_sources({m.group(1)} ...): list a target's sources in its add_library")
        for m in re.finditer(r"target_link_libraries\(\s*(\S+)([^)]*)\)", text):
            target, deps = m.group(1), re.findall(r"\b(otm_\w+)", m.group(2))
            layer = LINKERS.get(target)
            if layer is None:
                continue
            for d in deps:
                if d in TARGETS and TARGETS[d] not in ALLOWED[layer]:
                    problems.append(f"{rel_dir}/CMakeLists.txt: {target} ({layer}) links {d} ({TARGETS[d]})")
        # The host library's objects: the layers up to otm_ocio only (no image files, no command line)
        for m in re.finditer(r"set\(\s*OTM_HOST_LAYERS([^)]*)\)", text):
            for d in re.findall(r"\b(otm_\w+)", m.group(1)):
                if TARGETS.get(d) not in ALLOWED["plugin"]:
                    problems.append(f"{rel_dir}/CMakeLists.txt: ocio_tonemap takes the objects of {d} ({TARGETS.get(d)})")
    # Every layer folder has its own CMakeLists.txt, naming its own target
    for layer in LAYERS:
        if layer in ("plugin", "python"):
            continue
        path = os.path.join(ROOT, "src", layer, "CMakeLists.txt")
        if not os.path.isfile(path):
            problems.append(f"src/{layer}: no CMakeLists.txt (one folder, one target)")


def nm_symbols(archive, undefined):
    """The otm:: symbols an archive defines (or, with undefined, uses without defining)."""
    args = ["nm", "-C", "--format=posix"] + (["-u"] if undefined else ["--defined-only"]) + [archive]
    out = subprocess.run(args, capture_output=True, text=True, check=True).stdout
    syms = set()
    for line in out.splitlines():
        m = re.match(r"^(.*?) ([A-Za-z])( [0-9a-f]+)?( [0-9a-f]+)?\s*$", line)
        if m and re.match(r"^((vtable|typeinfo|typeinfo name) for )?otm::", m.group(1)):
            syms.add(m.group(1))
    return syms


def check_archives(build, problems):
    libs = {}
    for target, layer in TARGETS.items():
        path = os.path.join(build, "lib", f"lib{target}.a")
        if os.path.isfile(path):
            libs[layer] = path
    if len(libs) < len(TARGETS):
        problems.append(f"{build}/lib: the layers' archives are not all built ({len(libs)} of {len(TARGETS)})")
        return
    defined = {layer: nm_symbols(path, False) for layer, path in libs.items()}
    for layer, path in libs.items():
        allowed = set().union(*(defined[d] for d in ALLOWED[layer] if d in defined))
        above = {}
        for other, syms in defined.items():
            if other not in ALLOWED[layer]:
                for s in syms:
                    above.setdefault(s, other)
        for s in sorted(nm_symbols(path, True)):
            if s not in allowed and s in above:
                problems.append(f"{os.path.basename(path)} ({layer}) uses {s}, defined in {above[s]}")


def main():
    problems = []
    check_includes(problems)
    check_cmake(problems)
    if len(sys.argv) > 1:
        check_archives(sys.argv[1], problems)
    for p in problems:
        print("check_layers: " + p)
    if problems:
        return 1
    print(f"check_layers: {len(sources())} files of {len(LAYERS)} layers, no upward include or link"
          + (" (archives checked)" if len(sys.argv) > 1 else ""))
    return 0


if __name__ == "__main__":
    sys.exit(main())
