"""surfindent: DEM modelling of steel surfaces indented by granular material, on YADE.

The surface is one layer of fixed spheres on a hexagonal lattice; the C++ engine
``SurfaceIndentationEngine`` (a YADE plugin, see ``src/plugin``) moves a sphere along
the surface's inward normal once the summed contact load on it exceeds a_s*H.

Modules (one job each):
  yadeenv    locate and import Debian's YADE from plain python3
  grid       surface grid builder and grid properties (N, a_s, hd, phi)
  masks      collision masks that keep surface spheres from interacting with each other
  reference  pure-Python implementation of the flow rule (slow fallback, ABI guard)
  engine     helpers to attach the engine (C++ or reference) to a scene
  h5out      atomic HDF5 output with inputs, seeds and versions
"""
__version__ = "0.1.0"
