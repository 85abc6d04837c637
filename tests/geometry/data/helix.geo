// A helix about the z axis: radius R = 10 mm, pitch p = 5 mm, 3 turns (length
// 3 sqrt((2 pi R)^2 + p^2) = 0.19 m), as an OpenCASCADE spline interpolating N + 1 points on
// it. The cubic interpolation is within 6e-11 m of the analytic helix for N = 960 (gmsh has no
// exact helix; the error falls as N^-4). The spline's parameter range is not [0, 1].
SetFactory("OpenCASCADE");
R = 0.01;
p = 0.005;
turns = 3;
N = 960;
For k In {0:N}
  phi = 2 * Pi * turns * k / N;
  Point(k + 1) = {R * Cos(phi), R * Sin(phi), p * phi / (2 * Pi)};
EndFor
Spline(1) = {1:N + 1};
Physical Curve("helix") = {1};
