// Six fibers in two physical groups, meshed into bundle.msh with second-order line elements:
//   gmsh -1 -order 2 -format msh41 bundle.geo -o bundle.msh
// "thick": three bowed fibers 40 mm long (splines) at z = 20 mm, 12 mm apart;
// "thin":  two quarter-circle arcs of radius 15 mm at z = 30 and 34 mm, and a closed ring of
//          radius 8 mm at z = 40 mm (four arcs: a closed loop becomes a ring).
mm = 1e-3;
Mesh.MeshSizeMax = 1 * mm;
For k In {0:2}
  y = (k - 1) * 12 * mm;
  p = newp;
  Point(p) = {-20 * mm, y, 20 * mm};
  Point(p + 1) = {-7 * mm, y + 2 * mm, 22 * mm};
  Point(p + 2) = {7 * mm, y - 2 * mm, 22 * mm};
  Point(p + 3) = {20 * mm, y, 20 * mm};
  c = newc;
  Spline(c) = {p:p + 3};
  thick[] += c;
EndFor
// Quarter arcs about (0, 0, z), from +x to +y.
For k In {0:1}
  z = (30 + 4 * k) * mm;
  p = newp;
  Point(p) = {0, 0, z};
  Point(p + 1) = {15 * mm, 0, z};
  Point(p + 2) = {0, 15 * mm, z};
  c = newc;
  Circle(c) = {p + 1, p, p + 2};
  thin[] += c;
EndFor
// The ring: four quarter arcs about (0, -2 mm, 40 mm).
p = newp;
Point(p) = {0, -2 * mm, 40 * mm};
Point(p + 1) = {8 * mm, -2 * mm, 40 * mm};
Point(p + 2) = {0, 6 * mm, 40 * mm};
Point(p + 3) = {-8 * mm, -2 * mm, 40 * mm};
Point(p + 4) = {0, -10 * mm, 40 * mm};
c = newc;
Circle(c) = {p + 1, p, p + 2};
Circle(c + 1) = {p + 2, p, p + 3};
Circle(c + 2) = {p + 3, p, p + 4};
Circle(c + 3) = {p + 4, p, p + 1};
thin[] += {c:c + 3};
Physical Curve("thick") = thick[];
Physical Curve("thin") = thin[];
