// B1 irregular sparse mesh (paper Table 1: 11,488 elements): 11,356 quads.
n_edge = 100;  // 0.5 mm on the outer edges
n_arc = 16;    // 0.49 mm on the hole
Include "plate_hole_irregular.geo";
