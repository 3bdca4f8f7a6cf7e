# The layers, one folder = one target, bottom to top; a target links only those below it, and a
# folder's sources include only headers of its own layer and below (docs/architecture.md;
# scripts/check_layers.py checks both, and .ci/run runs it).
#   util        strings, numbers, the error type, thread helpers (OIIO's thread pool)
#   core        colour, encodings, the image in memory, statistics. No I/O
#   filters     Gaussians (an exact DCT bank), bloom's kernels and blurs. No I/O
#   metrics     image quality: TMQI (Yeganeh & Wang 2013). No I/O
#   operators   the operator interface, the registry and each operator in its folder, with its
#               local and spatial variants. No I/O
#   engine      tone map, one pipeline, local step, temporal adaptation, the auto policy. No I/O
#   fs          the guarded writer every output file goes through (POSIX only)
#   io          image files (OIIO, OpenEXR), preflight, bands, frame sequences, shot files
#   scenes      the procedural scenes (demo, tests, benchmarks)
#   options     the command line's option tables and parser (OIIO ArgParse)
#   cli, bench  the programs ocio-tonemap and ocio-tonemap-bench
# The OCIO side (config generation, look recognition, dynamic properties, the host API) is
# plugin/ (otm_ocio), above engine and fs.
add_subdirectory(util)
add_subdirectory(core)
add_subdirectory(filters)
add_subdirectory(metrics)
add_subdirectory(operators)
add_subdirectory(engine)
add_subdirectory(fs)
add_subdirectory(io)
add_subdirectory(scenes)
add_subdirectory(options)
add_subdirectory(cli)
add_subdirectory(bench)
