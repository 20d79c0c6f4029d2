"""Makes annulus.msh (ASCII) and annulus_binary.msh (binary), MSH 4.1, with Gmsh's Python API.

An annular plate in the x-y plane, centred at the origin: outer radius 10, inner (hub) radius 2.
Physical groups: surface `plate` (all triangles), curve `outer` (the outer circle),
curve `hub` (the inner circle).

Run: pip install gmsh && python3 annulus.py   (Gmsh is not needed to build or test dualfem.)
"""
import gmsh

gmsh.initialize()
gmsh.option.setNumber("General.Terminal", 0)
gmsh.model.add("annulus")
geo = gmsh.model.geo
h_out, h_in = 1.0, 0.4  # element sizes at the outer circle and at the hub


def circle(r, h):
    c = geo.addPoint(0, 0, 0, h)
    q = [geo.addPoint(r, 0, 0, h), geo.addPoint(0, r, 0, h),
         geo.addPoint(-r, 0, 0, h), geo.addPoint(0, -r, 0, h)]
    arcs = [geo.addCircleArc(q[i], c, q[(i + 1) % 4]) for i in range(4)]
    return arcs


outer = circle(10.0, h_out)
hub = circle(2.0, h_in)
surf = geo.addPlaneSurface([geo.addCurveLoop(outer), geo.addCurveLoop(hub)])
geo.synchronize()
gmsh.model.addPhysicalGroup(2, [surf], name="plate")
gmsh.model.addPhysicalGroup(1, outer, name="outer")
gmsh.model.addPhysicalGroup(1, hub, name="hub")
gmsh.model.mesh.generate(2)
gmsh.option.setNumber("Mesh.MshFileVersion", 4.1)
gmsh.option.setNumber("Mesh.Binary", 0)
gmsh.write("annulus.msh")
gmsh.option.setNumber("Mesh.Binary", 1)
gmsh.write("annulus_binary.msh")
gmsh.finalize()
