"""Run inside Blender: blender -b --factory-startup --python blender_merged.py -- IN.exr OUT.png DISPLAY VIEW COLORSPACE
with OCIO=<a studio config with our looks>. Prints the views Blender lists on DISPLAY, then saves
IN (tagged COLORSPACE) through DISPLAY / VIEW, no look, exposure 0, to OUT (8-bit RGB PNG)."""
import sys

import bpy

src, dst, display, view, colorspace = sys.argv[sys.argv.index("--") + 1:][:5]
scene = bpy.context.scene


def choices(obj, prop):
    """Blender's enums here are dynamic (read from OCIO); a wrong value lists the valid ones."""
    try:
        setattr(obj, prop, "__not_a_value__")
    except TypeError as e:
        text = str(e)
        return text[text.index("(") + 1:text.rindex(")")].replace("'", "").split(", ")
    return []


scene.display_settings.display_device = display
print("OTM views:", "|".join(choices(scene.view_settings, "view_transform")))
scene.view_settings.view_transform = view
scene.view_settings.look = "None"
scene.view_settings.exposure = 0.0
scene.view_settings.gamma = 1.0
scene.render.dither_intensity = 0.0
scene.render.image_settings.file_format = "PNG"
scene.render.image_settings.color_depth = "8"
scene.render.image_settings.color_mode = "RGB"
img = bpy.data.images.load(src)
img.colorspace_settings.name = colorspace
img.save_render(dst, scene=scene)
print("OTM saved", dst)
