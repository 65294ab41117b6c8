// A 40 mm x 20 mm rectangle of 4 x 2 square quads, saved as Gmsh 4.1 ASCII.
// Regenerate: gmsh -2 rectangle_4x2_mm_v41.geo -o rectangle_4x2_mm_v41.msh
// Boundary tags: 5 = x=min, 6 = x=max, 7 = y=min, 8 = y=max.
Point(1) = {0, 0, 0};
Point(2) = {40, 0, 0};
Point(3) = {40, 20, 0};
Point(4) = {0, 20, 0};
Line(1) = {1, 2};
Line(2) = {2, 3};
Line(3) = {3, 4};
Line(4) = {4, 1};
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};
Transfinite Curve{1, 3} = 5;
Transfinite Curve{2, 4} = 3;
Transfinite Surface{1};
Recombine Surface{1};
Physical Curve("x=min", 5) = {4};
Physical Curve("x=max", 6) = {2};
Physical Curve("y=min", 7) = {1};
Physical Curve("y=max", 8) = {3};
Physical Surface("plate", 1) = {1};
Mesh.MshFileVersion = 4.1;
Mesh.Binary = 0;
