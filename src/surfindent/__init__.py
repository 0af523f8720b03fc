"""surfindent: DEM modelling of steel surfaces indented by granular material, on YADE.

The surface is one layer of fixed spheres on a hexagonal lattice; the C++ engine
``SurfaceIndentationEngine`` (a YADE plugin, see ``src/plugin``) moves a sphere along
the surface's inward normal once the summed contact load on it exceeds a_s*H.

Modules (one job each):
  yadeenv        locate and import Debian's YADE from plain python3
  grid           surface grid builder and grid properties (N, a_s, hd, phi)
  masks          collision masks that keep surface spheres from interacting with each other
  materials      Hertz-Mindlin parameters of the spec's Tables 1 and 2
  scene          the engine list shared by all scenarios
  engine         attach the flow rule (C++ or reference) to a scene, read its state
  reference      pure-Python implementation of the flow rule (slow fallback, ABI guard)
  pyhooks        run Python callables from YADE's loop
  theory         closed forms: Hertz impact, eq. 10, ideal plasticity
  rain           small test scene: grains shot at a grid (tests, benchmark)
  impact         sphere impact scenario (spec section 5); impact_sweeps: its sweeps
  calibration    simulated hardness test (spec section 7)
  profilometry   profilometer point clouds and measurement CSV files
  hardness_fit   least-squares fit of H to measurements
  h5out          atomic HDF5 output with inputs, seeds and versions
  plots          the figures
"""
__version__ = "0.1.0"
