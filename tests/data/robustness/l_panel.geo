// L-shaped panel with an off-centre hole, unstructured all-quad mesh, in mm
// (scenes set Mesh/Length unit = 1e-3).
// Outer 100 x 100 with the top-right 50 x 50 quadrant removed: re-entrant corner
// at (50, 50); hole of radius 8 centred at (25, 70) in the upper (left) leg.
// Edges: x=min (x = 0, y 0..100), y=min (y = 0, x 0..100), x=max (x = 100,
// y 0..50: the end of the lower leg), y=max (y = 100, x 0..50), and the two
// re-entrant edges x = 50 (y 50..100) and y = 50 (x 50..100).
// Only the surface is a physical group, so Gmsh writes the quads and no boundary
// lines (pdfe selects boundaries geometrically: x=min, x=max, ...).
// Regenerate:
//   gmsh -2 l_panel.geo -format msh22 -o l_panel.msh
//   gmsh -2 l_panel.geo -format inp   -o l_panel.inp

SetFactory("Built-in");

lc = 1.7;       // target element size [mm]
lc_hole = 1.0;

Point(1) = {0,   0,   0, lc};
Point(2) = {100, 0,   0, lc};
Point(3) = {100, 50,  0, lc};
Point(4) = {50,  50,  0, lc};   // re-entrant corner
Point(5) = {50,  100, 0, lc};
Point(6) = {0,   100, 0, lc};

xc = 25; yc = 70; r = 8;
Point(10) = {xc,     yc,     0, lc_hole};
Point(11) = {xc + r, yc,     0, lc_hole};
Point(12) = {xc,     yc + r, 0, lc_hole};
Point(13) = {xc - r, yc,     0, lc_hole};
Point(14) = {xc,     yc - r, 0, lc_hole};

Line(1) = {1, 2};   // y = min
Line(2) = {2, 3};   // x = max
Line(3) = {3, 4};   // y = 50 (re-entrant)
Line(4) = {4, 5};   // x = 50 (re-entrant)
Line(5) = {5, 6};   // y = max
Line(6) = {6, 1};   // x = min
Circle(7)  = {11, 10, 12};
Circle(8)  = {12, 10, 13};
Circle(9)  = {13, 10, 14};
Circle(10) = {14, 10, 11};

Curve Loop(1) = {1, 2, 3, 4, 5, 6};
Curve Loop(2) = {7, 8, 9, 10};
Plane Surface(1) = {1, 2};

Physical Surface(1) = {1};   // the panel (material id 1)

// Frontal-Delaunay triangles, Blossom full-quad recombination (as the B1/B3
// meshes): every cell a quadrilateral.
Mesh.Algorithm = 6;
Mesh.RecombinationAlgorithm = 3;
Mesh.RecombineAll = 1;
Mesh.Smoothing = 1;
Mesh.RandomSeed = 1;
Mesh.SaveAll = 0;
Mesh.Binary = 0;
