#!/usr/bin/env python3
"""Writes a config folder as an OCIO config archive (.ocioz, read by OCIO 2.2 and later).

usage: build/venv/bin/python scripts/archive.py CONFIG.ocio OUT.ocioz

Runs in a Python with the PyPI OpenColorIO wheel (2.2+; OCIO 2.1, which the project builds on,
has no archive writer), and archives with OCIO's own Config.archive, as ocioarchive does.

OCIO archives refuse a file path that starts with a context variable (Config::isArchivable), and
the looks read their grades from $OTM_GRADES/<look>_grade.clf. In the archive those paths name
the variable's default instead (OTM_GRADES: grades, the neutral grades inside the archive); the
config's description says so. The plugin's dynamic exposure is untouched; per-shot grade files
(OTM_GRADES=DIR) need the folder config.
"""
import os
import re
import sys

import PyOpenColorIO as OCIO

VAR_AT_START = re.compile(r"^\$(\{)?([A-Za-z_][A-Za-z0-9_]*)(?(1)\})")


def frozen(transform, defaults, replaced):
    """The transform with each FileTransform src that starts with a declared variable rewritten."""
    if isinstance(transform, OCIO.GroupTransform):
        for t in transform:
            frozen(t, defaults, replaced)
    elif isinstance(transform, OCIO.FileTransform):
        m = VAR_AT_START.match(transform.getSrc())
        if m and m.group(2) in defaults:
            transform.setSrc(defaults[m.group(2)] + transform.getSrc()[m.end():])
            replaced.add(m.group(2))
    return transform


def main():
    if len(sys.argv) != 3:
        print(__doc__.strip().splitlines()[2], file=sys.stderr)
        return 2
    src, out = sys.argv[1], sys.argv[2]
    if not out.endswith(".ocioz"):
        print("archive.py: %s: the archive's name must end in .ocioz" % out, file=sys.stderr)
        return 2
    if os.path.abspath(src) == os.path.abspath(out):
        print("archive.py: %s: the archive would overwrite its input" % out, file=sys.stderr)
        return 2
    config = OCIO.Config.CreateFromFile(src)
    defaults = {n: config.getEnvironmentVarDefault(n) for n in config.getEnvironmentVarNames()}
    replaced = set()
    for name in list(config.getLookNames()):
        look = config.getLook(name)
        for get, set_ in ((look.getTransform, look.setTransform), (look.getInverseTransform, look.setInverseTransform)):
            t = get()
            if t is not None:
                set_(frozen(t, defaults, replaced))
        config.addLook(look)
    if replaced:
        config.setDescription(config.getDescription().rstrip("\n") + "\n\nArchived with scripts/archive.py: file paths "
                              "starting with a context variable read its default here ("
                              + ", ".join("%s: %s" % (v, defaults[v]) for v in sorted(replaced))
                              + "), as OCIO archives cannot hold them; per-shot files need the folder config.\n")
    config.setWorkingDir(os.path.dirname(os.path.abspath(src)))
    if not config.isArchivable():
        print("archive.py: %s: OCIO cannot archive this config (an absolute search path or file path, one "
              "above its folder, or one starting with an undeclared context variable)" % src, file=sys.stderr)
        return 1
    tmp = out + ".tmp.ocioz"
    config.archive(tmp)
    os.replace(tmp, out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
