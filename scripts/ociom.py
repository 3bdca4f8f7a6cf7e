#!/usr/bin/env python3
"""Writes the OCIO 2.5+ merge kit: an input config holding only our additions, its files, and an
.ociom file with which `ociomergeconfigs` adds them to a built-in ACES config.

usage: build/venv/bin/python scripts/ociom.py MERGED_DIR OUT_DIR
  MERGED_DIR: `ocio-tonemap make-config MERGED_DIR --base STUDIO21` of the ACES 1.3 studio config
              v1.0.0 in its OCIO 2.1 form (scripts/ociom.sh does both steps)
  OUT_DIR:    gets NAME.ociom, NAME_merge-input.ocio and ocio-tonemap/ (luts, grades), NAME being
              the merged config's name without the base's (ocio-tonemap-config-vX_ocio-vY)

Then, in OUT_DIR (OCIO 2.5+):
  ociomergeconfigs NAME.ociom --out config.ocio --validate
writes config.ocio beside ocio-tonemap/: ocio://studio-config-latest with our looks and views,
named and made as `make-config --base` would. For another base, edit the .ociom's `base:` and `name:`.

The input config is what make-config --base added, taken from MERGED_DIR: the looks, the views
on the displays that every built-in ACES config of this OCIO has (with the view transform and
display colour space they name), the colour spaces those use and the interchange roles, which
ociomergeconfigs needs to map the input's reference spaces onto the base's. The merge prefers the
base for every name both have (default_strategy PreferBase) and drops the input's colour spaces
the base has an equivalent of (avoid_duplicates), so nothing of the base changes.
"""
import os
import shutil
import sys

import PyOpenColorIO as OCIO

PREFIX = "ocio-tonemap "  # plugin/src/naming.cpp merged_name()
FOLDER = "ocio-tonemap"   # merged_folder()


def main():
    if len(sys.argv) != 3:
        print("usage: ociom.py MERGED_DIR OUT_DIR", file=sys.stderr)
        return 2
    merged_dir, out = sys.argv[1:3]
    m = OCIO.Config.CreateFromFile(os.path.join(merged_dir, "config.ocio"))
    ours = [l for l in m.getLookNames() if l.startswith(PREFIX)]
    if not ours:
        print("ociom.py: %s has no ocio-tonemap looks (not a make-config --base result)" % merged_dir, file=sys.stderr)
        return 1
    # "<base name>_ocio-tonemap-vX": the kit is named after our config, ocio-tonemap-config-vX_ocio-vY
    version = m.getName().rsplit("_ocio-tonemap-v", 1)[1]
    name = "ocio-tonemap-config-v%s_ocio-v%d.%d" % (version, m.getMajorVersion(), m.getMinorVersion())

    # The displays of every built-in ACES config in this OCIO
    common = None
    for cfg, *_ in OCIO.BuiltinConfigRegistry().getBuiltinConfigs():
        d = set(OCIO.Config.CreateFromFile("ocio://" + cfg).getDisplaysAll())
        common = d if common is None else common & d
    inp = OCIO.Config.CreateRaw()
    inp.setMajorVersion(m.getMajorVersion())
    inp.setMinorVersion(m.getMinorVersion())
    inp.setName(name + "_merge-input")
    inp.setDescription("The ocio-tonemap looks and views, for ociomergeconfigs (see %s.ociom); made from %s."
                       % (name, m.getName()))
    inp.removeDisplayView("sRGB", "Raw")
    inp.setRole("default", None)
    for cs in list(inp.getColorSpaceNames()):
        inp.removeColorSpace(cs)
    needed = set()
    for role in ("aces_interchange", "cie_xyz_d65_interchange"):
        needed.add(m.getColorSpace(role).getName())
    for l in ours:
        inp.addLook(m.getLook(l))
        needed.add(m.getLook(l).getProcessSpace())
    views, displays, vts = [], [], set()
    for d in m.getDisplaysAll():
        if d not in common:
            continue
        for v in m.getViews(OCIO.VIEW_DISPLAY_DEFINED, d):
            if not v.startswith(PREFIX):
                continue
            vt, cs = m.getDisplayViewTransformName(d, v), m.getDisplayViewColorSpaceName(d, v)
            inp.addDisplayView(d, v, vt, cs, m.getDisplayViewLooks(d, v), "", m.getDisplayViewDescription(d, v))
            vts.add(vt)
            needed.add(cs)
            if v not in views:
                views.append(v)
            if d not in displays:
                displays.append(d)
    for cs in m.getColorSpaceNames(OCIO.SEARCH_REFERENCE_SPACE_ALL, OCIO.COLORSPACE_ALL):
        if cs in needed:
            inp.addColorSpace(m.getColorSpace(cs))
    for vt in vts:
        inp.addViewTransform(m.getViewTransform(vt))
    for role in ("aces_interchange", "cie_xyz_d65_interchange"):
        inp.setRole(role, m.getColorSpace(role).getName())
    # No default role: a base without one would get ours (ACES2065-1) from the merge, and every host
    # would warn about it; the file rules' default names the interchange space instead
    rules = inp.getFileRules()
    rules.setColorSpace(rules.getNumEntries() - 1, m.getColorSpace("aces_interchange").getName())
    inp.setFileRules(rules)
    for var in m.getEnvironmentVarNames():
        if var in ("OTM_GRADES", "SHOT"):
            inp.addEnvironmentVar(var, m.getEnvironmentVarDefault(var))
    inp.setSearchPath("%s/luts:%s" % (FOLDER, FOLDER))
    inp.setActiveDisplays(", ".join(displays))
    inp.setActiveViews(", ".join(views))

    # The merged config's name as make-config --base forms it (plugin/src/naming.cpp merged_name):
    # the base's name, resolved by this OCIO, and our suffix
    suffix = m.getName()[m.getName().rindex("_ocio-tonemap-v"):]
    base = "ocio://studio-config-latest"
    merged_name = OCIO.Config.CreateFromFile(base).getName() + suffix

    os.makedirs(out, exist_ok=True)
    if os.path.exists(os.path.join(out, FOLDER)):
        shutil.rmtree(os.path.join(out, FOLDER))
    shutil.copytree(os.path.join(merged_dir, FOLDER), os.path.join(out, FOLDER))
    inp.setWorkingDir(os.path.abspath(out))
    inp.validate()
    with open(os.path.join(out, name + "_merge-input.ocio"), "w") as f:
        f.write(inp.serialize())
    with open(os.path.join(out, name + ".ociom"), "w") as f:
        f.write("""ociom_version: 1.0
# Adds the ocio-tonemap looks and views to an ACES config (OCIO 2.5+). In this folder:
#   ociomergeconfigs %(name)s.ociom --out config.ocio --validate
# config.ocio then reads its LUTs and grades from %(folder)s/ beside it. Another base: edit `base:`
# (a built-in ocio:// name or a config file; its displays need an 'Un-tone-mapped' view transform)
# and `name:` (the base's name followed by %(suffix)s).
search_path:
  - .
merge:
  %(name)s_merged:
    base: %(base)s
    input: %(name)s_merge-input.ocio
    options:
      input_family_prefix: ""
      base_family_prefix: ""
      input_first: false
      error_on_conflict: false
      default_strategy: PreferBase
      avoid_duplicates: true
      adjust_input_reference_space: true
    overrides:
      name: %(merged_name)s
""" % {"name": name, "folder": FOLDER, "suffix": suffix, "base": base, "merged_name": merged_name})
    print(os.path.join(out, name + ".ociom"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
