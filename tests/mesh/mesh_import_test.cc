// Mesh files: Gmsh 2.2 and 4.1, Abaqus, UCD and VTK readers with a length unit,
// boundary ids from the file, and the one-line errors for bad files.
#include <pdfe/base/exceptions.h>

#include <gtest/gtest.h>

#include "mesh_testing.h"

using namespace pdfe;

namespace
{
  /// Checks a w x h rectangle (in metres) with boundary ids 5 6 7 8 = x=min, x=max, y=min,
  /// y=max.
  void
  expect_tagged_rectangle(const dealii::Triangulation<2> &tria, const double w, const double h)
  {
    EXPECT_NEAR(test::total_area(tria), w * h, 1e-12 * w * h);
    const auto ids = mesh::boundary_ids(tria);
    EXPECT_EQ(ids, (std::vector<dealii::types::boundary_id>{5, 6, 7, 8}));
    EXPECT_EQ(test::misplaced_edge_faces(tria, {0, 0}, {w, h}, {5, 6, 7, 8}), 0u);
  }

  /// The message of the InputError that building @p p throws, or "" if none.
  std::string
  build_error(const mesh::Parameters &p)
  {
    dealii::Triangulation<2> tria;
    try
      {
        mesh::build(p, tria);
      }
    catch (const InputError &e)
      {
        return e.what();
      }
    return "";
  }
} // namespace

TEST(MeshImport, GmshV22InMillimetres)
{
  dealii::Triangulation<2> tria;
  mesh::build(test::file_mesh("rectangle_3x2_mm.msh", 1e-3), tria);
  EXPECT_EQ(tria.n_active_cells(), 6u);
  expect_tagged_rectangle(tria, 0.030, 0.020);
}

TEST(MeshImport, GmshV41InMillimetres)
{
  dealii::Triangulation<2> tria;
  mesh::build(test::file_mesh("rectangle_4x2_mm_v41.msh", 1e-3), tria);
  EXPECT_EQ(tria.n_active_cells(), 8u);
  expect_tagged_rectangle(tria, 0.040, 0.020);
}

TEST(MeshImport, AbaqusSurfacesBecomeBoundaryIds)
{
  dealii::Triangulation<2> tria;
  mesh::build(test::file_mesh("rectangle_3x2_mm.inp", 1e-3), tria);
  EXPECT_EQ(tria.n_active_cells(), 6u);
  expect_tagged_rectangle(tria, 0.030, 0.020);
}

TEST(MeshImport, UcdWithGlobalRefinement)
{
  auto p               = test::file_mesh("rectangle_3x2_mm.ucd", 1e-3);
  p.global_refinements = 1;
  dealii::Triangulation<2> tria;
  mesh::build(p, tria);
  EXPECT_EQ(tria.n_active_cells(), 24u);
  expect_tagged_rectangle(tria, 0.030, 0.020);
}

TEST(MeshImport, VtkCellsAndArea)
{
  dealii::Triangulation<2> tria;
  mesh::build(test::file_mesh("rectangle_3x2_mm.vtk", 0.5), tria);
  EXPECT_EQ(tria.n_active_cells(), 6u);
  EXPECT_NEAR(test::total_area(tria), 15. * 10., 1e-10);
}

TEST(MeshImport, ExtensionPicksFormatAndFileFormatOverridesIt)
{
  auto p = test::file_mesh("rectangle_3x2_mm.inp", 1);
  EXPECT_EQ(mesh::resolved_file_format(p), "abaqus");
  p.file_format = "ucd";
  EXPECT_EQ(mesh::resolved_file_format(p), "ucd");
  p.file        = "/data/PLATE.MSH";
  p.file_format = "auto";
  EXPECT_EQ(mesh::resolved_file_format(p), "msh");
}

TEST(MeshImport, ReaderFailureIsOneLineNamingTheFile)
{
  auto p                    = test::file_mesh("rectangle_3x2_mm.ucd", 1);
  p.file_format             = "msh";
  p.file_origin             = "scene.prm:4: Mesh/File";
  const std::string message = build_error(p);
  EXPECT_NE(message.find("mesh file '" + p.file +
                         "' (from scene.prm:4: Mesh/File) "
                         "is not a valid Gmsh file: "),
            std::string::npos)
    << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
}

TEST(MeshImport, FileWithoutCellsIsRejected)
{
  const std::string message = build_error(test::file_mesh("lines_only.msh", 1));
  EXPECT_NE(message.find("is not a valid Gmsh file: While reading a gmsh file, the reader "
                         "function did not find any cells."),
            std::string::npos)
    << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
}

TEST(MeshImport, TrianglesAreRejectedAndCounted)
{
  const auto        p       = test::file_mesh("triangles.msh", 1);
  const std::string message = build_error(p);
  EXPECT_EQ(message, "the mesh in '" + p.file + "' has 2 triangular cells; pdfe needs quadrilaterals");
}

TEST(MeshImport, NonConvexCellIsRejected)
{
  const std::string message = build_error(test::file_mesh("nonconvex_cell.msh", 1));
  EXPECT_NE(message.find("1 of 1 cells are inverted or not convex"), std::string::npos) << message;
}

TEST(MeshImport, MissingFileNamesPathAndOrigin)
{
  mesh::Parameters p = test::file_mesh("x.msh", 1);
  p.file             = "/nonexistent/plate.msh";
  p.file_origin      = "scene.prm:7: Mesh/File";
  EXPECT_EQ(build_error(p), "cannot read mesh file '/nonexistent/plate.msh' "
                            "(from scene.prm:7: Mesh/File): no such file");
}

TEST(MeshImport, DirectoryIsNotAMeshFile)
{
  mesh::Parameters p = test::file_mesh("x.msh", 1);
  p.file             = PDFE_TEST_DATA;
  EXPECT_EQ(build_error(p), "cannot read mesh file '" + p.file + "': not a regular file");
}

TEST(MeshImport, UnknownExtensionNamesPath)
{
  mesh::Parameters  p       = test::file_mesh("plate.xyz", 1);
  const std::string message = build_error(p);
  EXPECT_NE(message.find("mesh file '" + p.file + "' has an unknown extension '.xyz'"), std::string::npos) << message;
}

// Abaqus node sets, element sets and surfaces select boundary faces by name,
// after global refinement and distortion too: each count and line below is
// that of the 30 x 20 mm rectangle of tests/data/rectangle_3x2_mm_sets.inp
TEST(MeshImport, AbaqusSetNamesSelectBoundaries)
{
  const auto p = test::parse_mesh("subsection Mesh\n set Source = file\n set File = rectangle_3x2_mm_sets.inp\n"
                                  " set Length unit = 1e-3\n set Global refinements = 1\n"
                                  " set Random distortion = 0.2\nend\n");
  dealii::Triangulation<2> tria;
  mesh::build(p, tria);
  const auto faces_on = [&](const std::string &name, const int axis, const double line) {
    const auto   faces = mesh::BoundarySelector::parse(name, "test", p.boundary_names).select(tria);
    unsigned int on    = 0;
    for (const auto &[cell, f] : faces)
      on += std::abs(cell->face(f)->center()[axis] - line) < 1e-12;
    EXPECT_EQ(on, faces.size()) << name;
    return faces.size();
  };
  EXPECT_EQ(faces_on("Bottom", 1, 0), 6u); // *NSET, listed
  EXPECT_EQ(faces_on("left", 0, 0), 4u);   // *NSET, GENERATE; any case
  EXPECT_EQ(faces_on("RIGHT", 0, 0.030), 4u);
  EXPECT_EQ(faces_on(" TopEdge ", 1, 0.020), 6u); // *SURFACE on an element set's S3
  const auto count = [&](const std::string &name) {
    return mesh::BoundarySelector::parse(name, "test", p.boundary_names).select(tria).size();
  };
  EXPECT_EQ(count("top_row"), 6u + 2u + 2u);            // *ELSET, GENERATE: its elements' boundary edges
  EXPECT_EQ(count("right_column_nodes"), 2u + 4u + 2u); // *NSET, ELSET=: edges with both nodes in it
  EXPECT_EQ(count("allnodes"), 20u);                    // *NODE, NSET=
  try
    {
      count("Corner");
      ADD_FAILURE() << "a single node selects no face";
    }
  catch (const InputError &e)
    {
      EXPECT_NE(std::string(e.what()).find("test: no boundary face of the mesh is an edge of the mesh file's "
                                           "set 'Corner'"),
                std::string::npos)
        << e.what();
    }
}
