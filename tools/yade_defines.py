#!/usr/bin/python3
"""Compile definitions for a plugin, derived from the installed YADE's build configuration.

YADE's class layouts depend on its feature defines (YADE_OPENMP, YADE_MPI, YADE_OPENGL,
YADE_FEM, EIGEN_DONT_ALIGN, YADE_REAL_BIT, ...): a plugin compiled with other defines loads
but corrupts memory silently. The installed ``yade/config.py`` records the features
(``features``) and the precision; this maps them to the -D flags of YADE's CMakeLists.txt.

Usage: yade_defines.py LIBDIR [--cmake]   prints the flags, space- or ;-separated.
"""
import os
import runpy
import sys

# feature in yade.config.features -> definitions YADE's CMakeLists.txt adds for it
FEATURE_DEFINES = {
    "LOGGER": ["YADE_BOOST_LOG", "BOOST_LOG_DYN_LINK"],
    "COMPLEX_MP": ["YADE_COMPLEX_MP"],
    "MPFR": ["YADE_MPFR"],
    "VTK": ["YADE_VTK"],
    "OPENMP": ["YADE_OPENMP"],
    "GTS": ["YADE_GTS"],
    "QT5": ["YADE_OPENGL", "YADE_QT5", "QT_NO_KEYWORDS"],
    "CGAL": ["YADE_CGAL", "CGAL_DISABLE_ROUNDING_MATH_CHECK"],
    "PFVFLOW": ["FLOW_ENGINE"],
    "LINSOLV": ["LINSOLV"],
    "MPI": ["YADE_MPI"],
    "TWOPHASEFLOW": ["TWOPHASEFLOW"],
    "SPH": ["YADE_SPH"],
    "LS_DEM": ["YADE_LS_DEM"],
    "DEFORM": ["YADE_DEFORM"],
    "FEMLIKE": ["YADE_FEM"],
    "LIQMIGRATION": ["YADE_LIQMIGRATION"],
    "GL2PS": ["YADE_GL2PS"],
    "LBMFLOW": ["LBM_ENGINE"],
    "THERMAL": ["THERMAL"],
    "PARTIALSAT": ["PARTIALSAT"],
    "PROFILING": ["USE_TIMING_DELTAS", "ISC_TIMING"],
    "POTENTIAL_PARTICLES": ["YADE_POTENTIAL_PARTICLES"],
    "POTENTIAL_BLOCKS": ["YADE_POTENTIAL_BLOCKS"],
}
# Features that change nothing in the headers' layout, or only select libraries.
NO_DEFINES = {"USEFUL_ERRORS", "MPC", "ASAN", "FAST_NATIVE", "VECTORIZE", "CHOLMOD_GPU"}
# Layout-affecting features whose extra parameters config.py does not record.
UNSUPPORTED = {"MASK_ARBITRARY": "its mask size is not recorded in yade.config"}


def read_config(libdir):
    path = os.path.join(libdir, "py", "yade", "config.py")
    if not os.path.isfile(path):
        sys.exit(f"yade_defines: error: {path} not found: is Debian's 'yade' installed?")
    os.environ.setdefault("HOME", "/root")
    return runpy.run_path(path)


def defines(config):
    features = [f for f in config["features"] if f]
    out = ["MAX_LOG_LEVEL=5", "YADE_ODEINT",
           f"YADE_REAL_BIT={config['highPrecisionBits']}", f"YADE_REAL_DEC={config['highPrecisionDecimalPlaces']}"]
    if not config.get("highPrecisionMpmath", False):
        out.append("YADE_DISABLE_REAL_MULTI_HP")
    if "VECTORIZE" not in features:
        out += ["EIGEN_DONT_VECTORIZE", "EIGEN_DONT_ALIGN", "EIGEN_DISABLE_UNALIGNED_ARRAY_ASSERT"]
    for f in features:
        if f in UNSUPPORTED:
            sys.exit(f"yade_defines: error: feature {f} is not supported: {UNSUPPORTED[f]}")
        if f in NO_DEFINES:
            continue
        if f not in FEATURE_DEFINES:
            sys.exit(f"yade_defines: error: unknown YADE feature {f!r}; its defines are unknown, "
                     "so the plugin's class layout could not be guaranteed")
        out += [d for d in FEATURE_DEFINES[f] if d not in out]
    return out


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    config = read_config(sys.argv[1])
    defs = defines(config)
    if "--cmake" in sys.argv:
        print(";".join(defs), end="")
    elif "--features" in sys.argv:
        print(" ".join(f for f in config["features"] if f))
    else:
        print(" ".join("-D" + d for d in defs))


if __name__ == "__main__":
    main()
