// The Mesh subsection: defaults, "auto" entries, file resolution and range checks
// with messages that name the entry, its value and its line.
#include <pdfe/base/exceptions.h>

#include <gtest/gtest.h>

#include "mesh_testing.h"

using namespace pdfe;
using Source = mesh::Parameters::Source;

namespace
{
  /// The message of the InputError that parsing @p text throws, or "" if none.
  std::string
  parse_error(const std::string &text)
  {
    try
      {
        test::parse_mesh(text);
      }
    catch (const InputError &e)
      {
        return e.what();
      }
    return "";
  }
} // namespace

TEST(MeshParameters, DefaultsAreTheLocallyRefinedB1Plate)
{
  const auto p = test::parse_mesh("");
  EXPECT_EQ(p.source, Source::plate_with_hole);
  EXPECT_EQ(p.centre, dealii::Point<2>(0, 0));
  EXPECT_EQ(p.hole_radius, 0.005);
  EXPECT_EQ(p.half_width, 0.025);
  EXPECT_EQ(p.hole_block_half_width, 0.010);
  EXPECT_EQ(p.global_refinements, 4u);
  EXPECT_EQ(p.refinement_box, (std::vector<double>{-0.025, -0.005, 0.025, 0.005}));
  EXPECT_EQ(p.refinement_levels, 1u);
  EXPECT_EQ(p.refinement_area_fraction, 0.55);
  EXPECT_EQ(p.random_distortion, 0.);
  // the struct's own defaults say the same
  const mesh::Parameters d;
  EXPECT_EQ(d.global_refinements, p.global_refinements);
  EXPECT_EQ(d.refinement_box, p.refinement_box);
  EXPECT_EQ(d.refinement_area_fraction, p.refinement_area_fraction);
}

TEST(MeshParameters, AutoMeansNoRefinementForRectangles)
{
  const auto p = test::parse_mesh("subsection Mesh\n  set Source = rectangle\nend\n");
  EXPECT_EQ(p.source, Source::rectangle);
  EXPECT_EQ(p.global_refinements, 0u);
  EXPECT_TRUE(p.refinement_box.empty());
  EXPECT_EQ(p.subdivisions, (std::vector<unsigned int>{10, 10}));
}

TEST(MeshParameters, AutoBandFollowsThePlate)
{
  const auto p = test::parse_mesh("subsection Mesh\n  subsection Plate with hole\n"
                                  "    set Centre = 0.06, 0.01\n    set Hole radius = 0.004\n"
                                  "    set Half width = 0.05\n  end\nend\n");
  EXPECT_EQ(p.hole_block_half_width, 0.008);
  const std::vector<double> band{0.01, 0.006, 0.11, 0.014};
  ASSERT_EQ(p.refinement_box.size(), 4u);
  for (unsigned int i = 0; i < 4; ++i)
    EXPECT_NEAR(p.refinement_box[i], band[i], 1e-15);
}

TEST(MeshParameters, RelativeFileIsResolvedAgainstTheSceneFolder)
{
  const auto p = test::parse_mesh("subsection Mesh\n  set Source = file\n"
                                  "  set File = ./rectangle_3x2_mm.msh\n  set Length unit = 1e-3\nend\n");
  EXPECT_EQ(p.file, std::string(PDFE_TEST_DATA) + "/rectangle_3x2_mm.msh");
  EXPECT_EQ(p.file_origin, "scene.prm:3: Mesh/File");
  EXPECT_EQ(p.length_unit, 1e-3);
  EXPECT_EQ(p.global_refinements, 0u);
  EXPECT_TRUE(p.refinement_box.empty());
}

TEST(MeshParameters, MissingFileFailsWhileParsing)
{
  EXPECT_EQ(parse_error("subsection Mesh\n  set Source = file\n  set File = /nonexistent/plate.msh\nend\n"),
            "cannot read mesh file '/nonexistent/plate.msh' (from scene.prm:3: Mesh/File): "
            "no such file");
  EXPECT_EQ(parse_error("subsection Mesh\n  set Source = file\nend\n"),
            "default: Mesh/File = : is empty; Source = file needs a mesh file");
}

TEST(MeshParameters, RangeErrorsNameEntryValueAndLine)
{
  EXPECT_EQ(parse_error("subsection Mesh\n  subsection Plate with hole\n"
                        "    set Hole radius = 0.03\n  end\nend\n"),
            "scene.prm:3: Mesh/Plate with hole/Hole radius = 0.03: the hole must be "
            "smaller than the plate (Half width = 0.025 m)");
  EXPECT_EQ(parse_error("subsection Mesh\n  subsection Plate with hole\n"
                        "    set Hole block half width = 0.004\n  end\nend\n"),
            "scene.prm:3: Mesh/Plate with hole/Hole block half width = 0.004: must lie in "
            "(Hole radius, Half width] = (0.005, 0.025] m");
  EXPECT_EQ(parse_error("subsection Mesh\n  subsection Local refinement\n"
                        "    set Box = 0, 0, -1, 1\n  end\nend\n"),
            "scene.prm:3: Mesh/Local refinement/Box = 0, 0, -1, 1: must be 'xmin, ymin, "
            "xmax, ymax' with xmin < xmax and ymin < ymax");
  EXPECT_EQ(parse_error("subsection Mesh\n  set Length unit = 0\nend\n"),
            "scene.prm:2: Mesh/Length unit = 0: must be > 0");
  EXPECT_EQ(parse_error("subsection Mesh\n  set Global refinements = two\nend\n"),
            "scene.prm:2: Mesh/Global refinements = two: must be a whole number");
  EXPECT_EQ(parse_error("subsection Mesh\n  set Random distortion = 1.5\nend\n"),
            "scene.prm:2: Mesh/Random distortion = 1.5: must lie in [0, 1)");
  EXPECT_EQ(parse_error("subsection Mesh\n  subsection Rectangle\n"
                        "    set Subdivisions = 4, 0\n  end\nend\n"),
            "scene.prm:3: Mesh/Rectangle/Subdivisions = 4, 0: '0' is not a whole number >= 1");
  EXPECT_EQ(parse_error("subsection Mesh\n  subsection Rectangle\n"
                        "    set Upper right corner = 0.1, -0.03\n  end\nend\n"),
            "scene.prm:3: Mesh/Rectangle/Upper right corner = 0.1, -0.03: must lie above "
            "and to the right of the Lower left corner (-0.025, -0.025)");
}

TEST(MeshParameters, SourceAndFormatNamesFeedTheSelections)
{
  EXPECT_EQ(enum_names<mesh::Parameters::Source>(), "plate with hole|rectangle|file");
  EXPECT_EQ(mesh::file_format_names(), "auto|msh|abaqus|ucd|vtk");
}
