// B3 model C: hole centre at (60, 15) mm; 0.5 mm cells around the crack path, 1.25 mm elsewhere.
h = 15;
fine = 0.5;
coarse = 1.25;
n_arc = 18;     // 0.44 mm on the hole
hole_parity = 0;
Include "b3_plate.geo";
