// Scene entries of the FE reference and user errors that reach the solver:
// each is an InputError naming the entry, its value and where it came from.
#include <pdfe/base/exceptions.h>
#include <pdfe/fe/elasticity.h>

#include <deal.II/grid/grid_generator.h>

#include <gtest/gtest.h>

#include "fe_test_tools.h"

using namespace pdfe;
using namespace pdfe::fe::testing;

namespace
{
  /// Parses @p scene (text of a .prm file "a.prm") into FE reference parameters.
  fe::Parameters
  parse(const std::string &scene)
  {
    dealii::ParameterHandler prm;
    fe::Parameters::declare_parameters(prm);
    prm.parse_input_from_string(scene);
    scene::EntryOrigins origins;
    origins.index_scene_text(scene, "a.prm");
    scene::Entries entries(prm, origins);
    fe::Parameters parameters;
    parameters.parse_parameters(entries);
    return parameters;
  }

  /// The message of the InputError that parsing @p scene throws.
  std::string
  parse_error(const std::string &scene)
  {
    try
      {
        parse(scene);
      }
    catch (const InputError &error)
      {
        return error.what();
      }
    return "no InputError";
  }

  /// Loads parsed from the "Loads" entries @p traction and @p displacement.
  scene::Loads
  parse_loads(const std::string &traction, const std::string &displacement)
  {
    dealii::ParameterHandler prm;
    scene::Loads::declare_parameters(prm);
    const std::string scene = "subsection Loads\n  set Traction = " + traction +
                              "\n  set Prescribed displacement = " + displacement + "\nend\n";
    prm.parse_input_from_string(scene);
    scene::EntryOrigins origins;
    origins.index_scene_text(scene, "b.prm");
    scene::Entries entries(prm, origins);
    scene::Loads   loads;
    loads.parse_parameters(entries);
    return loads;
  }
} // namespace

TEST(FEParameters, Defaults)
{
  const auto p = parse("");
  EXPECT_TRUE(p.enabled);
  EXPECT_EQ(p.degree, 2u);
  EXPECT_EQ(p.refinements, 1u);
  EXPECT_EQ(p.tolerance, 1e-10);
}

TEST(FEParameters, ReadsAllEntries)
{
  const auto p = parse("subsection FE reference\n set Enabled = false\n set Degree = 1\n"
                       " set Refinements = 3\n set Solver tolerance = 1e-8\nend\n");
  EXPECT_FALSE(p.enabled);
  EXPECT_EQ(p.degree, 1u);
  EXPECT_EQ(p.refinements, 3u);
  EXPECT_EQ(p.tolerance, 1e-8);
}

TEST(FEParameters, BadEntriesAreInputErrors)
{
  EXPECT_EQ(parse_error("subsection FE reference\n  set Degree = 3\nend\n"),
            "a.prm:2: FE reference/Degree = 3: must be 1 or 2 (the degree of FE_Q and "
            "MappingQ)");
  EXPECT_EQ(parse_error("subsection FE reference\nset Refinements = -1\nend\n"),
            "a.prm:2: FE reference/Refinements = -1: must be a whole number from 0 to 8");
  EXPECT_EQ(parse_error("subsection FE reference\nset Refinements = 9\nend\n"),
            "a.prm:2: FE reference/Refinements = 9: must be a whole number from 0 to 8");
  EXPECT_EQ(parse_error("subsection FE reference\nset Enabled = maybe\nend\n"),
            "a.prm:2: FE reference/Enabled = maybe: must be true or false");
  EXPECT_EQ(parse_error("subsection FE reference\nset Solver tolerance = 0\nend\n"),
            "a.prm:2: FE reference/Solver tolerance = 0: must be > 0");
  EXPECT_EQ(parse_error("subsection FE reference\nset Solver tolerance = 2\nend\n"),
            "a.prm:2: FE reference/Solver tolerance = 2: must be < 1 (a relative residual)");
}

TEST(FEParameters, PreconditionerIsOneOfTheNamedOnes)
{
  EXPECT_EQ(parse("").preconditioner, fe::Preconditioner::amg_rigid);
  EXPECT_EQ(parse("subsection FE reference\n set Preconditioner = amg-translations\nend\n").preconditioner,
            fe::Preconditioner::amg_translations);
  for (const std::string bad : {"amg", "amg-rigid|amg-translations", "", "AMG-rigid"})
    EXPECT_EQ(parse_error("subsection FE reference\nset Preconditioner = " + bad + "\nend\n"),
              "a.prm:2: FE reference/Preconditioner = " + bad + ": must be amg-rigid or amg-translations");
}

TEST(FEParameters, TractionOnMissingBoundaryIdListsTheIds)
{
  dealii::Triangulation<2> mesh;
  dealii::GridGenerator::hyper_rectangle(mesh, dealii::Point<2>(0, 0), dealii::Point<2>(0.02, 0.01), /*colorize=*/true);
  const auto           loads = parse_loads("id 7: normal 1e6", "id 0: 0, 0");
  fe::ElasticitySolver solver(mesh, make_parameters(1, 0), make_material(), loads);
  try
    {
      solver.run();
      FAIL() << "no InputError";
    }
  catch (const InputError &error)
    {
      EXPECT_EQ(std::string(error.what()),
                "b.prm:2: Loads/Traction: the mesh has no boundary id 7 (it has: 0, 1, 2, 3)");
    }
}

TEST(FEParameters, DisplacementOnMissingLineIsInputError)
{
  dealii::Triangulation<2> mesh;
  dealii::GridGenerator::hyper_rectangle(mesh, dealii::Point<2>(0, 0), dealii::Point<2>(0.02, 0.01));
  const auto           loads = parse_loads("x=max: normal 1e6", "x=0.5: 0, 0");
  fe::ElasticitySolver solver(mesh, make_parameters(1, 0), make_material(), loads);
  EXPECT_THROW(solver.run(), InputError);
}
