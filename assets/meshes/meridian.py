"""Makes meridian.msh (2-node lines) and meridian_cubic.msh (4-node cubic lines), MSH 4.1 ASCII.

A quarter circle of radius 10 centred at the origin of the x-y plane = (r, z), from the pole
(0, 10) to the equator (10, 0): the meridian of a hemispherical membrane.
Physical groups: curve `membrane` (all lines), point `pole`, point `equator`.
meridian.msh has 24 straight 2-node lines; meridian_cubic.msh has 8 cubic lines (element order 3,
the interior nodes placed on the arc by Gmsh).

Run: pip install gmsh && python3 meridian.py   (Gmsh is not needed to build or test dualfem.)
"""
import gmsh


def meridian(name, n_elements, order):
    gmsh.model.add(name)
    geo = gmsh.model.geo
    centre = geo.addPoint(0, 0, 0)
    pole = geo.addPoint(0, 10, 0)
    equator = geo.addPoint(10, 0, 0)
    arc = geo.addCircleArc(pole, centre, equator)
    geo.mesh.setTransfiniteCurve(arc, n_elements + 1)
    geo.synchronize()
    gmsh.model.addPhysicalGroup(1, [arc], name="membrane")
    gmsh.model.addPhysicalGroup(0, [pole], name="pole")
    gmsh.model.addPhysicalGroup(0, [equator], name="equator")
    gmsh.model.mesh.generate(1)
    gmsh.model.mesh.setOrder(order)
    gmsh.option.setNumber("Mesh.MshFileVersion", 4.1)
    gmsh.option.setNumber("Mesh.Binary", 0)
    gmsh.write(name + ".msh")
    gmsh.model.remove()


gmsh.initialize()
gmsh.option.setNumber("General.Terminal", 0)
meridian("meridian", 24, 1)
meridian("meridian_cubic", 8, 3)
gmsh.finalize()
