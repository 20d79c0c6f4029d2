"""Makes cushion.msh (ASCII) and cushion_binary.msh (binary), MSH 4.1, with Gmsh's Python API.

A rectangular cushion 40 x 20 cm (units: cm), origin at a corner, in the x-y plane.
Physical groups: surface `skin` (all triangles), curve `rim` (the whole boundary),
point `centre` (a mesh node at (20, 10), embedded in the surface).

Run: pip install gmsh && python3 cushion.py   (Gmsh is not needed to build or test dualfem.)
"""
import gmsh

gmsh.initialize()
gmsh.option.setNumber("General.Terminal", 0)
gmsh.model.add("cushion")
occ = gmsh.model.geo
h = 2.0  # target element size, cm
p = [occ.addPoint(x, y, 0.0, h) for (x, y) in [(0, 0), (40, 0), (40, 20), (0, 20)]]
lines = [occ.addLine(p[i], p[(i + 1) % 4]) for i in range(4)]
loop = occ.addCurveLoop(lines)
surf = occ.addPlaneSurface([loop])
centre = occ.addPoint(20.0, 10.0, 0.0, h)
occ.synchronize()
gmsh.model.mesh.embed(0, [centre], 2, surf)
gmsh.model.addPhysicalGroup(2, [surf], name="skin")
gmsh.model.addPhysicalGroup(1, lines, name="rim")
gmsh.model.addPhysicalGroup(0, [centre], name="centre")
gmsh.model.mesh.generate(2)
gmsh.option.setNumber("Mesh.MshFileVersion", 4.1)
gmsh.option.setNumber("Mesh.Binary", 0)
gmsh.write("cushion.msh")
gmsh.option.setNumber("Mesh.Binary", 1)
gmsh.write("cushion_binary.msh")
gmsh.finalize()
