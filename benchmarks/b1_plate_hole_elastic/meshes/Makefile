# Regenerates the B1 irregular meshes from their Gmsh sources:
#   make            # irregular_sparse.msh, irregular_dense.msh
#   make clean      # removes them (they are committed: pdfe and CI do not need Gmsh)
# Needs Gmsh (tested with 4.8.4, Debian 12: apt-get install gmsh). Another Gmsh
# version may write a different (equally valid) mesh; the tests in tests/mesh check
# the cell counts to +-2 %.
GMSH ?= gmsh
MESHES = irregular_sparse.msh irregular_dense.msh

all: $(MESHES)

%.msh: %.geo plate_hole_irregular.geo
	$(GMSH) -2 $< -o $@ -v 2

clean:
	rm -f $(MESHES)

.PHONY: all clean
