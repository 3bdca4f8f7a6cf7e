"""Image-adaptive tone-mapping looks for OpenColorIO.

OCIO processes one pixel at a time and cannot measure an image. Each adaptive look of the
ocio-tonemap config has a GradingPrimary dynamic property whose exposure multiplies by
2**stops. :func:`measure` computes the statistic the look's operator needs (log-average for
the photographic looks, log-average in cd/m^2 for Ward 1994, the robust maximum for
Normalize) and the stops; :func:`set_exposure` sets them on a PyOpenColorIO processor.

Example::

    import numpy as np, PyOpenColorIO as OCIO, ocio_tonemap

    config_path = ocio_tonemap.bundled_config()
    look = "Photographic key 0.18"
    rgb = np.asarray(pixels, dtype=np.float32)       # H x W x 3, scene-linear Rec.709
    m = ocio_tonemap.measure(rgb, look=look, config=config_path)
    cpu = ocio_tonemap.look_processor(OCIO.Config.CreateFromFile(config_path), look,
                                      "Linear Rec.709", "sRGB Display")
    ocio_tonemap.set_exposure(cpu, m["viewer_exposure_stops"])
    out = rgb.copy(); cpu.applyRGB(out)
"""

from __future__ import annotations

import os

from . import _core

__version__ = _core.__version__
Error = _core.Error

ExposureAdapter = _core.ExposureAdapter  # a live host's temporal adaptation: update(stops, dt, cut), update_target(target, dt, cut)

__all__ = ["tonemap", "measure", "read_calibration", "tmqi", "set_exposure", "look_processor", "write_grades", "tagged_looks", "bundled_config", "ExposureAdapter", "Error",
           "__version__"]


def _native(a):
    """A numpy array in the machine's byte order: a big-endian array on a little-endian machine
    (e.g. read from a FITS or a raw file) is converted, not read as if it were native."""
    dtype = getattr(a, "dtype", None)
    if dtype is not None and not dtype.isnative:
        return a.astype(dtype.newbyteorder("="))
    return a


def bundled_config() -> str:
    """Path of the ocio-tonemap config installed with this package (config.ocio + luts/)."""
    return os.path.join(os.path.dirname(os.path.abspath(__file__)), "ocio", "config.ocio")


def measure(rgb, look: str, config: str | os.PathLike | None = None, nits_per_unit: float | None = None,
            threads: int = 0, source_colorspace: str | None = None) -> dict:
    """Measures an image for one look of an ocio-tonemap config.

    rgb: numpy array, height x width x 3 or 4 (alpha ignored), float16, float32 or float64 (read as
        float32, as the engine holds pixels), any strides,
        scene-linear in the config's Linear Rec.709, or in ``source_colorspace``.
    look: the look's name in the config. It is recognised from the tag line its description
        ends with ("ocio-tonemap-look: {...}"), so renamed or re-keyed looks are measured for
        their own parameters; a look that is not ours raises ocio_tonemap.Error (ValueError).
    config: path of the config; default: :func:`bundled_config`.
    nits_per_unit: cd/m^2 of scene value 1.0 (Ward 1994, night); default: the look's own, else
        100, which the result's "calibration" then says was assumed for a look that works in
        absolute luminance ("uses_absolute_luminance"). :func:`read_calibration` gives a file's.
    threads: threads of the measurement, 0 for all cores. The GIL is released meanwhile.
    source_colorspace: the image's colour space in the config (e.g. "ACEScg" in a studio
        config); it is converted with the config to the look's process space before measuring.
        Default: the look's process space (Linear Rec.709).

    Input policy (the same as ``ocio-tonemap analyze``): NaN channels count as 0, a pixel with
    +Inf is the frame's white, -Inf and negative channels count as 0; the log-average takes every
    finite pixel with Y <= 0 as 0.

    Returns the dict ``ocio-tonemap analyze IN --json --look NAME`` prints as "look": name,
    operator, adaptive, measured (False for an image without a finite pixel of Y > 0: all NaN, all
    Inf or all black, which carries no measurement: viewer_exposure_stops is then 0, the grade
    unchanged, and scale_stops None), viewer_exposure_stops (the value for :func:`set_exposure`:
    scale_stops minus grade_scale_stops, that of the look's grade file in effect, the neutral one
    unless OTM_GRADES is set; 0 for the gamma looks, which have nothing to measure) and, for
    adaptive looks, scale_stops (log2 of the look's scale for this image), grade_scale_stops,
    scale (2**scale_stops),
    nits_per_unit, calibration, robust_max and stats (log_average with its delta, min, max,
    mean, p1, p50, p99, p99_9, ranges and the NaN/Inf/non-positive counts).
    """
    path = os.fspath(config) if config is not None else bundled_config()
    if not os.path.isfile(path):
        raise Error(f"config: {path}: no such config file")
    return _core.measure(_native(rgb), look, path, nits_per_unit, int(threads), source_colorspace or "")


def write_grades(rgb, directory: str | os.PathLike, config: str | os.PathLike | None = None,
                 nits_per_unit: float | None = None, threads: int = 0, source_colorspace: str | None = None,
                 source: str = "array") -> list:
    """Writes the image's grade files for every adaptive look of the config, as
    ``ocio-tonemap analyze IN --write-grades DIR`` does: ``<look id>_grade.clf`` (the scale) and,
    for a look whose curve is the image's own (Histogram adjustment), ``<look id>_curve.clf``.

    Point OCIO's context variable OTM_GRADES at ``directory`` (:func:`look_processor`'s
    ``grades``, the environment, or a host's context) and the config's looks show this image
    as the plugin would. rgb, config, nits_per_unit, threads and source_colorspace as
    :func:`measure`; ``source`` names the image in the files' metadata. The folder is created;
    the files are written all or none. Returns their paths.
    """
    path = os.fspath(config) if config is not None else bundled_config()
    if not os.path.isfile(path):
        raise Error(f"config: {path}: no such config file")
    return _core.write_grades(_native(rgb), os.fspath(directory), path, nits_per_unit, int(threads),
                              source_colorspace or "", str(source))


def read_calibration(path: str | os.PathLike) -> dict:
    """A file's absolute calibration, as ``ocio-tonemap analyze`` reads it (OpenImageIO): an
    OpenEXR whiteLuminance attribute (cd/m^2 of RGB 1,1,1), else 179 lm/W for a Radiance RGBE
    file, else none. Returns {"nits_per_unit": float or None, "source": one line}; give
    nits_per_unit to :func:`measure`. Raises ocio_tonemap.Error if the file cannot be opened.
    """
    return _core.read_calibration(os.fspath(path))


def tonemap(rgb, operator: str = "reinhard", display: str = "linear", nits_per_unit: float | None = None,
            threads: int = 0, **options) -> tuple:
    """Tone-maps ``rgb`` with the exact engine, as ``ocio-tonemap apply --operator NAME`` does.

    For every operator, also those without an OCIO look (``ward97``, histogram adjustment, whose
    curve is drawn from the image's own histogram).

    rgb: numpy array, height x width x 3 or 4 (alpha ignored), float16, float32 or float64,
        scene-linear Rec.709 (the engine's input policy: NaN as 0, +Inf as white).
    operator: an operator name of ``ocio-tonemap list``.
    display: "linear" (display-linear [0, 1]), "srgb" or "gamma" (encoded).
    nits_per_unit: cd/m^2 of scene value 1.0 (operators on absolute luminance: ward94, ward97,
        night); None assumes 100.
    threads: 0 for all cores. The GIL is released meanwhile.
    options: the operator's options by name, as ``apply`` takes them without the dashes and with
        ``_`` for ``-``: ``key=0.5``, ``white="max"``, ``ceiling="linear"``, ``per_channel=True``.

    Returns (out, info): out, a float32 array height x width x 3; info, a dict of operator,
    explain (one line: how the scale and the curve were resolved, with the numbers), scale,
    target (``scale_stops`` and the operator's adaptive values, as a frame-stats file's
    "target"), nits_per_unit and calibration. Raises ValueError naming the option and its range.
    """
    flags = {}
    for name, value in options.items():
        flag = "--" + name.replace("_", "-")
        if isinstance(value, bool) or getattr(getattr(value, "dtype", None), "kind", "") == "b":  # numpy's too
            if value:
                flags[flag] = ""
            continue
        if value is None:
            continue
        else:
            flags[flag] = value if isinstance(value, str) else repr(float(value)) if isinstance(value, float) else str(value)
    # an error names the option's Python name, not its command-line flag (the extension's translator)
    return _core.tonemap(_native(rgb), operator, flags, display, nits_per_unit, int(threads))


def tmqi(hdr, ldr, threads: int = 0) -> dict:
    """The tone-mapped image quality index of ``ldr`` against its scene ``hdr``.

    Yeganeh & Wang 2013, "Objective quality assessment of tone-mapped images" (IEEE TIP 22(2)),
    as ``ocio-tonemap score HDR LDR --json`` computes it (the same code).

    hdr: numpy array, height x width x 3 or 4 (alpha ignored), float16, float32 or float64,
        scene-linear Rec.709, any scale (TMQI normalises it). NaN counts as 0, +Inf as the
        brightest finite luminance, negative channels as 0 (the engine's input policy).
    ldr: the tone-mapped image as displayed on an sRGB display: uint8 (codes 0..255), uint16
        (0..65535) or float (display-encoded values in [0, 1]), the same height and width.
    threads: 0 for all cores. The GIL is released meanwhile.

    Returns a dict: tmqi (Q, 0..1, higher is better), structural_fidelity (S), naturalness (N),
    structural_fidelity_per_scale (5 values, finest first), brightness (the LDR's mean luminance,
    0..255), contrast (its mean 11 x 11 block standard deviation), nan_count, inf_count.
    Raises ValueError for a shape or size mismatch or an image under 11 x 11, TypeError for
    another dtype.
    """
    return _core.tmqi(_native(hdr), _native(ldr), int(threads))


def set_exposure(processor, stops: float) -> None:
    """Sets an ocio-tonemap look's exposure (stops) on a PyOpenColorIO processor.

    processor: a PyOpenColorIO CPUProcessor (or GpuShaderDesc) built with the look. Only
        PyOpenColorIO's own DynamicProperty API is called, so any PyOpenColorIO >= 2.1 works.

    Raises ocio_tonemap.Error (ValueError) when the processor has no GradingPrimary dynamic
    property: a gamma look, a look that is not ours, or optimisation flags such as
    OPTIMIZATION_DRAFT that removed it.

    Processor cache: with OCIO's default processor cache a second ``config.getProcessor()`` for
    the same transforms returns the *same* processor, so setting the exposure for a second
    image changes the first one's too, and a processor fetched later carries the previous
    image's value. Build one processor per image or thread from a config whose cache is off
    (:func:`look_processor` does), or call ``set_exposure`` right before every apply.
    """
    import PyOpenColorIO as OCIO

    stops = float(stops)
    if not abs(stops) <= 126:  # the C++ host API's kMaxDynamicStops (plugin/src/plugin.h); NaN fails too
        raise Error(f"stops: {stops:g} is out of range; expected -126 <= stops <= 126 (2^126: beyond it the float "
                    "scale overflows or flushes to 0)")
    kind = OCIO.DynamicPropertyType.DYNAMIC_PROPERTY_GRADING_PRIMARY
    if not processor.hasDynamicProperty(kind):
        raise Error("set_exposure: the processor has no GradingPrimary dynamic property (a gamma look, a look "
                    "that is not an ocio-tonemap look, or optimisation flags such as OPTIMIZATION_DRAFT "
                    "removed it); expected a processor built with an adaptive look")
    prop = processor.getDynamicProperty(kind)
    value = prop.getGradingPrimary()
    exposure = value.exposure
    exposure.master = stops
    value.exposure = exposure
    prop.setGradingPrimary(value)


def look_processor(config, look: str, src: str = "Linear Rec.709", dst: str = "Display Linear",
                   optimization=None, grades: str | os.PathLike | None = None):
    """A PyOpenColorIO CPUProcessor src -> look -> dst of its own (processor cache off).

    config: a PyOpenColorIO Config. It is copied with the processor cache off, so the processor
    (and its dynamic exposure) is never shared with another image's (see :func:`set_exposure`).
    grades: a folder of :func:`write_grades` (or ``analyze --write-grades``), set as the
    context variable OTM_GRADES of this processor only: the look's scale and, for Histogram
    adjustment, its curve come from there (OCIO's file caches are cleared first, so a folder
    written again for another image is read again). Default: the config's (the neutral grades
    unless OTM_GRADES is set in the environment).
    """
    import copy

    import PyOpenColorIO as OCIO

    own = copy.deepcopy(config)  # PyOpenColorIO's Config.__deepcopy__: createEditableCopy()
    own.setProcessorCacheFlags(OCIO.ProcessorCacheFlags.PROCESSOR_CACHE_OFF)
    lt = OCIO.LookTransform(src=src, dst=dst, looks=look)
    if grades is None:
        proc = own.getProcessor(lt)
    else:
        # OCIO caches a file's transform by its path: a folder rewritten by write_grades() for
        # another image would otherwise give that image the first one's grades
        OCIO.ClearAllCaches()
        ctx = copy.deepcopy(own.getCurrentContext())
        ctx["OTM_GRADES"] = os.path.abspath(os.fspath(grades))
        proc = own.getProcessor(ctx, lt, OCIO.TransformDirection.TRANSFORM_DIR_FORWARD)
    if optimization is None:
        return proc.getDefaultCPUProcessor()
    return proc.getOptimizedCPUProcessor(optimization)


def tagged_looks(config: str | os.PathLike | None = None) -> list:
    """The names of the config's ocio-tonemap looks (path; default :func:`bundled_config`)."""
    return _core.tagged_looks(os.fspath(config) if config is not None else bundled_config())
