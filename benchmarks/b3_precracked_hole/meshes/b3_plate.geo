// B3 pre-cracked plate with an off-centre hole (BENCHMARKS.md, B3) as an
// unstructured all-quadrilateral mesh, in mm: plate x in [0, 100], y in [-50, 50],
// hole radius 5 centred at (60, h). Included by model_a.geo, model_b.geo,
// model_c.geo and coarse_a.geo, which set
//   h:      height of the hole centre above the crack line y = 0 [mm],
//   fine:   cell size in the refined zone x in [25, 100], y in [-10, h + 10] [mm],
//   coarse: cell size elsewhere [mm],
//   n_arc:  segments on each quarter of the hole (even: full-quad
//           recombination halves it),
//   hole_parity: 0 or 1; 1 gives the last quarter 2 more segments. Blossom
//           recombination needs an even number of triangles, i.e. an even number
//           of boundary vertices at half resolution; the outer boundary count
//           follows from the size field, so each model sets this to make the sum
//           even (Gmsh warns "odd number of triangles" otherwise).
// The pre-crack (0, 0)-(30, 0) is not part of the mesh: pdfe cuts the bonds that
// cross it (scene entry Fracture/Pre-cracks). The size field is a box with a
// linear transition of width `transition` outside it; the hole lies inside the
// box for h <= 15. All meshing options are fixed here, so that the same Gmsh
// version (4.8.4) writes the same file.

SetFactory("Built-in");

radius = 5;
hole_x = 60;
transition = 10;

Point(1) = {0, -50, 0};
Point(2) = {100, -50, 0};
Point(3) = {100, 50, 0};
Point(4) = {0, 50, 0};
Point(5) = {hole_x, h, 0};
Point(6) = {hole_x + radius, h, 0};
Point(7) = {hole_x, h + radius, 0};
Point(8) = {hole_x - radius, h, 0};
Point(9) = {hole_x, h - radius, 0};

Line(1) = {1, 2};  // y = min
Line(2) = {2, 3};  // x = max
Line(3) = {3, 4};  // y = max
Line(4) = {4, 1};  // x = min
Circle(5) = {6, 5, 7};
Circle(6) = {7, 5, 8};
Circle(7) = {8, 5, 9};
Circle(8) = {9, 5, 6};

Transfinite Curve{5:7} = n_arc + 1;
Transfinite Curve{8} = n_arc + 1 + 2 * hole_parity;

Curve Loop(1) = {1, 2, 3, 4};
Curve Loop(2) = {5, 6, 7, 8};
Plane Surface(1) = {1, 2};

// Boundary ids as deal.II's colorized generators number them, 4 = the hole.
// (No names: a named physical group with tag 0 would get an automatic tag.)
Physical Curve(0) = {4};           // x = min
Physical Curve(1) = {2};           // x = max
Physical Curve(2) = {1};           // y = min
Physical Curve(3) = {3};           // y = max
Physical Curve(4) = {5, 6, 7, 8};  // hole
Physical Surface(1) = {1};         // the plate (material id 1)

// Cell size: `fine` in the box around the expected crack path, growing linearly
// to `coarse` over `transition` outside it.
Field[1] = Box;
Field[1].VIn = fine;
Field[1].VOut = coarse;
Field[1].XMin = 25;
Field[1].XMax = 100;
Field[1].YMin = -10;
Field[1].YMax = h + 10;
Field[1].Thickness = transition;
Background Field = 1;
Mesh.MeshSizeExtendFromBoundary = 0;
Mesh.MeshSizeFromPoints = 0;
Mesh.MeshSizeFromCurvature = 0;

// Frontal-Delaunay triangles, Blossom full-quad recombination: Gmsh meshes at
// twice the size, recombines every triangle pair and splits each quad into four,
// so that every cell is a quadrilateral (as B1's irregular meshes).
Mesh.Algorithm = 6;
Mesh.RecombinationAlgorithm = 3;
Mesh.RecombineAll = 1;
Mesh.Smoothing = 1;
Mesh.RandomSeed = 1;
Mesh.SaveAll = 0;
Mesh.MshFileVersion = 2.2;
Mesh.Binary = 0;
