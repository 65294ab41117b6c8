// B1 plate with a central hole as an unstructured all-quadrilateral mesh, in mm:
// square 50 x 50 centred at the origin, hole radius 5 (BENCHMARKS.md, B1).
// Included by irregular_sparse.geo and irregular_dense.geo, which set
//   n_edge: segments on each outer edge (even; full-quad recombination halves it),
//   n_arc:  segments on each quarter of the hole (even).
// The cell size follows from these boundary divisions (Gmsh extends the boundary
// size into the interior). Gmsh warns that full-quad recombination and transfinite
// curves may not agree; with even divisions they do. All meshing options are fixed here, so that the same
// Gmsh version (4.8.4) writes the same file.

SetFactory("Built-in");

half_width = 25;
radius = 5;

Point(1) = {-half_width, -half_width, 0};
Point(2) = { half_width, -half_width, 0};
Point(3) = { half_width,  half_width, 0};
Point(4) = {-half_width,  half_width, 0};
Point(5) = {0, 0, 0};
Point(6) = { radius, 0, 0};
Point(7) = {0,  radius, 0};
Point(8) = {-radius, 0, 0};
Point(9) = {0, -radius, 0};

Line(1) = {1, 2};  // y = min
Line(2) = {2, 3};  // x = max
Line(3) = {3, 4};  // y = max
Line(4) = {4, 1};  // x = min
Circle(5) = {6, 5, 7};
Circle(6) = {7, 5, 8};
Circle(7) = {8, 5, 9};
Circle(8) = {9, 5, 6};

Transfinite Curve{1:4} = n_edge + 1;
Transfinite Curve{5:8} = n_arc + 1;

Curve Loop(1) = {1, 2, 3, 4};
Curve Loop(2) = {5, 6, 7, 8};
Plane Surface(1) = {1, 2};

// Boundary ids as deal.II's colorized generators number them. (No names: a named
// physical group with tag 0 would get an automatic tag.)
Physical Curve(0) = {4};           // x = min
Physical Curve(1) = {2};           // x = max
Physical Curve(2) = {1};           // y = min
Physical Curve(3) = {3};           // y = max
Physical Curve(4) = {5, 6, 7, 8};  // hole
Physical Surface(1) = {1};         // the plate (material id 1)

// Frontal-Delaunay triangles, Blossom full-quad recombination: Gmsh meshes at
// twice the size, recombines every triangle pair and splits each quad into four,
// so that every cell is a quadrilateral. (Frontal-Delaunay for quads, algorithm 8,
// crashes in Gmsh 4.8.4.)
Mesh.Algorithm = 6;
Mesh.RecombinationAlgorithm = 3;
Mesh.RecombineAll = 1;
Mesh.Smoothing = 1;
Mesh.RandomSeed = 1;
Mesh.SaveAll = 0;
Mesh.MshFileVersion = 2.2;
Mesh.Binary = 0;
