// B1 irregular dense mesh (paper Table 1: 18,412 elements): 18,228 quads.
n_edge = 128;  // 0.39 mm on the outer edges
n_arc = 20;    // 0.39 mm on the hole
Include "plate_hole_irregular.geo";
