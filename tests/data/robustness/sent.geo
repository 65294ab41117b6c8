// Single-edge-notched tension (SENT) plate, unstructured all-quad mesh, in mm
// (scenes set Mesh/Length unit = 1e-3): 40 wide x 80 high, x in [0, 40],
// y in [0, 80]. The 10 mm edge notch from (0, 40) to (10, 40) is NOT in the mesh:
// the scenes give it as a pre-crack polyline (Fracture/Pre-cracks), so the mesh
// is a plain rectangle of irregular quads.
// Only the surface is a physical group (pdfe selects boundaries geometrically).
// Regenerate:
//   gmsh -2 sent.geo -format msh22 -o sent.msh

SetFactory("Built-in");

lc = 1.2;   // target element size [mm]

Point(1) = {0,  0,  0, lc};
Point(2) = {40, 0,  0, lc};
Point(3) = {40, 80, 0, lc};
Point(4) = {0,  80, 0, lc};

Line(1) = {1, 2};   // y = min
Line(2) = {2, 3};   // x = max
Line(3) = {3, 4};   // y = max
Line(4) = {4, 1};   // x = min

Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};

Physical Surface(1) = {1};   // the plate (material id 1)

Mesh.Algorithm = 6;
Mesh.RecombinationAlgorithm = 3;
Mesh.RecombineAll = 1;
Mesh.Smoothing = 1;
Mesh.RandomSeed = 1;
Mesh.SaveAll = 0;
Mesh.Binary = 0;
