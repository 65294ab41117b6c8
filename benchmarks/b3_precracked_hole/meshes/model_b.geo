// B3 model B: hole centre at (60, 10) mm; 0.5 mm cells around the crack path, 1.25 mm elsewhere.
h = 10;
fine = 0.5;
coarse = 1.25;
n_arc = 18;     // 0.44 mm on the hole
hole_parity = 1;
Include "b3_plate.geo";
