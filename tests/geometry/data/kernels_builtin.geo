// Built-in kernel: a circle of radius 20 mm about the origin made of four quarter arcs (group
// "ring", a closed loop of four curves given out of order and one reversed) and a straight
// segment of 30 mm along z (group "line").
R = 0.02;
Point(1) = {0, 0, 0};
Point(2) = {R, 0, 0};
Point(3) = {0, R, 0};
Point(4) = {-R, 0, 0};
Point(5) = {0, -R, 0};
Circle(1) = {2, 1, 3};
Circle(2) = {4, 1, 5};
Circle(3) = {4, 1, 3};
Circle(4) = {5, 1, 2};
Point(6) = {0.05, 0, 0};
Point(7) = {0.05, 0, 0.03};
Line(5) = {6, 7};
Physical Curve("ring") = {1, 2, 3, 4};
Physical Curve("line") = {5};
