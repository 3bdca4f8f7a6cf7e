"""Blender's own names in a .blend file, against our config.
  save: blender -b --factory-startup --python blender_names.py -- save OUT.blend
        (run with OCIO unset: Blender's bundled config) saves a file whose scene asks for view
        Filmic and look High Contrast, with a float texture in Non-Color and a byte one in sRGB.
  load: OCIO=ocio/config.ocio blender -b FILE.blend --python blender_names.py -- load
        prints what each name became under our config ("OTM view ...", "OTM image ...").
  script: OCIO=ocio/config_blender.ocio blender -b --factory-startup --python blender_names.py -- script NAME...
        sets a new image's colour space to each NAME in a script, as an add-on does, and prints
        "OTM set NAME -> NAME | is_data B" or "OTM refused NAME: the error"."""
import sys

import bpy

argv = sys.argv[sys.argv.index("--") + 1:]
scene = bpy.context.scene
if argv[0] == "save":
    scene.view_settings.view_transform = "Filmic"
    scene.view_settings.look = "High Contrast"
    for name, space, is_float in (("data", "Non-Color", True), ("colour", "sRGB", False),
                                  ("aces", "Linear ACES", True), ("acescg", "Linear ACEScg", True),
                                  ("xyz", "XYZ", True)):
        img = bpy.data.images.new(name, 4, 4, float_buffer=is_float)
        img.colorspace_settings.name = space
        img.use_fake_user = True
    bpy.ops.wm.save_as_mainfile(filepath=argv[1])
elif argv[0] == "script":
    img = bpy.data.images.new("scripted", 4, 4, float_buffer=True)
    for name in argv[1:]:
        try:
            img.colorspace_settings.name = name
            print("OTM set", name, "->", img.colorspace_settings.name, "| is_data", img.colorspace_settings.is_data)
        except TypeError as e:
            print("OTM refused", name + ":", str(e).splitlines()[0][:120])
else:
    vs = scene.view_settings
    print("OTM view", vs.view_transform, "| look", vs.look, "| display", scene.display_settings.display_device)
    for img in bpy.data.images:
        if img.name in ("data", "colour", "aces", "acescg", "xyz"):
            print("OTM image", img.name, "->", img.colorspace_settings.name,
                  "| is_data", img.colorspace_settings.is_data)
