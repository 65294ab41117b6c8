# Regenerates the B3 meshes from their Gmsh sources:
#   make            # model_a.msh, model_b.msh, model_c.msh, coarse_a.msh
#   make clean      # removes them (they are committed: pdfe and CI do not need Gmsh)
# Needs Gmsh (tested with 4.8.4, Debian 12: apt-get install gmsh). Another Gmsh
# version may write a different (equally valid) mesh, and may need another
# hole_parity in a model's .geo (see b3_plate.geo) if it warns "odd number of
# triangles".
GMSH ?= gmsh
MESHES = model_a.msh model_b.msh model_c.msh coarse_a.msh

all: $(MESHES)

%.msh: %.geo b3_plate.geo
	$(GMSH) -2 $< -o $@ -v 2

clean:
	rm -f $(MESHES)

.PHONY: all clean
