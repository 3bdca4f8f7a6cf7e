"""Run inside Blender: blender -b --factory-startup --python blender_render.py -- IN.exr OUT.png VIEW [EXPOSURE]
with OCIO=ocio/config.ocio. Prints the displays, views and looks Blender sees, then saves IN
through display sRGB / VIEW, with the view-settings exposure EXPOSURE (stops, default 0), to OUT
(8-bit PNG)."""
import sys

import bpy

argv = sys.argv[sys.argv.index("--") + 1:]
src, dst, view = argv[0], argv[1], argv[2]
exposure = float(argv[3]) if len(argv) > 3 else 0.0
scene = bpy.context.scene
vs = scene.view_settings
ds = scene.display_settings



def choices(obj, prop):
    """Blender's enums here are dynamic (read from OCIO); a wrong value lists the valid ones."""
    try:
        setattr(obj, prop, "__not_a_value__")
    except TypeError as e:
        text = str(e)
        return text[text.index("(") + 1:text.rindex(")")].replace("'", "").split(", ")
    return []


print("OTM displays:", "|".join(choices(ds, "display_device")))
ds.display_device = "sRGB"
print("OTM views:", "|".join(choices(vs, "view_transform")))
vs.view_transform = view
print("OTM looks:", "|".join(choices(vs, "look")))
vs.view_transform = view
vs.look = "None"
vs.exposure = exposure
vs.gamma = 1.0
scene.render.dither_intensity = 0.0
scene.render.image_settings.file_format = "PNG"
scene.render.image_settings.color_depth = "8"
scene.render.image_settings.color_mode = "RGB"
img = bpy.data.images.load(src)
img.colorspace_settings.name = "Linear Rec.709"
img.save_render(dst, scene=scene)
print("OTM saved", dst)
