// OpenCASCADE kernel: a full circle of radius 20 mm about (0, 0, 0.01) (one closed curve,
// parameter range [0, 2 pi]), an arc of radius 30 mm from angle 0.3 to 2.0 rad about the
// origin in the plane z = 0.05 (a parameter range that is neither [0, 1] nor starts at 0), and
// an ellipse arc.
SetFactory("OpenCASCADE");
Circle(1) = {0, 0, 0.01, 0.02};
Circle(2) = {0, 0, 0.05, 0.03, 0.3, 2.0};
Physical Curve("circle") = {1};
Physical Curve("arc") = {2};
