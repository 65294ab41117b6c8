// B3 model A, coarse (ctest): hole centre at (60, 5) mm; 1.5 mm cells around the crack path, 2.5 mm elsewhere.
h = 5;
fine = 1.5;
coarse = 2.5;
n_arc = 6;     // 1.31 mm on the hole
hole_parity = 1;
Include "b3_plate.geo";
