"""Run as `yade -n -x tools/smoke.py`: the plugin is loaded and its engine works."""
from yade import config
from yade.wrapper import SurfaceIndentationEngine

e = SurfaceIndentationEngine()
assert e.normal[2] == -1
print(f"surfindent: SurfaceIndentationEngine loads into YADE {config.version} (libDir {config.libDir})")
