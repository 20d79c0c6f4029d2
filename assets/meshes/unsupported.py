"""Makes the small meshes of element types dualfem has no element for, and a file that is not MSH 4.1,
for the bad-input tests of tests/gmsh.rs.

- quad.msh: a 2 x 1 rectangle of 4-node quadrangles (Gmsh type 3), MSH 4.1 ASCII;
- tri6.msh: the same rectangle in 6-node triangles (Gmsh type 9), MSH 4.1 ASCII;
- square_v22.msh: the same rectangle in 3-node triangles, legacy MSH 2.2 ASCII.

Run: pip install gmsh && python3 unsupported.py   (Gmsh is not needed to build or test dualfem.)
"""
import gmsh


def rectangle(name, recombine, order, version):
    gmsh.model.add(name)
    geo = gmsh.model.geo
    p = [geo.addPoint(x, y, 0, 0.5) for (x, y) in [(0, 0), (2, 0), (2, 1), (0, 1)]]
    lines = [geo.addLine(p[i], p[(i + 1) % 4]) for i in range(4)]
    surf = geo.addPlaneSurface([geo.addCurveLoop(lines)])
    for (line, n) in zip(lines, [3, 2, 3, 2]):
        geo.mesh.setTransfiniteCurve(line, n)
    geo.mesh.setTransfiniteSurface(surf)
    if recombine:
        geo.mesh.setRecombine(2, surf)
    geo.synchronize()
    gmsh.model.addPhysicalGroup(2, [surf], name="sheet")
    gmsh.model.addPhysicalGroup(1, lines, name="rim")
    gmsh.model.mesh.generate(2)
    gmsh.model.mesh.setOrder(order)
    gmsh.option.setNumber("Mesh.MshFileVersion", version)
    gmsh.option.setNumber("Mesh.Binary", 0)
    gmsh.write(name + ".msh")
    gmsh.model.remove()


gmsh.initialize()
gmsh.option.setNumber("General.Terminal", 0)
rectangle("quad", True, 1, 4.1)
rectangle("tri6", False, 2, 4.1)
rectangle("square_v22", False, 1, 2.2)
gmsh.finalize()
