// A helix about the z axis, drawn in millimetres (the scene scales it by 1e-3 to metres):
// radius R = 5, pitch p = 5, 6 turns (length 6 sqrt((2 pi R)^2 + p^2) = 190.9 mm), as an
// OpenCASCADE spline interpolating N + 1 = 1921 points on it (320 per turn: the cubic
// interpolation is within ~3e-11 m of the analytic helix after scaling).
SetFactory("OpenCASCADE");
R = 5;
p = 5;
turns = 6;
N = 1920;
For k In {0:N}
  phi = 2 * Pi * turns * k / N;
  Point(k + 1) = {R * Cos(phi), R * Sin(phi), p * phi / (2 * Pi)};
EndFor
Spline(1) = {1:N + 1};
Physical Curve("helix") = {1};
