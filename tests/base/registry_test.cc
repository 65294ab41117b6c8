// The registries through which models are added (base/registry.h): every
// model registers itself from its own file, the names are sorted (the order
// of static initialisation is unspecified), an unknown name is bad input
// naming the known ones; and the one enum <-> text mapping (base/enum_names.h).
#include <pdfe/base/enum_names.h>
#include <pdfe/base/exceptions.h>
#include <pdfe/base/registry.h>
#include <pdfe/postprocess/interface.h>
#include <pdfe/solvers/load_protocol.h>
#include <pdfe/solvers/solver.h>

#include <gtest/gtest.h>

using namespace pdfe;

namespace
{
  struct Shape
  {
    virtual ~Shape() = default;
    virtual double
    area() const = 0;
  };
  using ShapeRegistry = Registry<Shape, double>;

  struct Square : Shape
  {
    explicit Square(const double a_)
      : a(a_)
    {}
    double
    area() const override
    {
      return a * a;
    }
    double a;
  };
  struct Circle : Shape
  {
    explicit Circle(const double r_)
      : r(r_)
    {}
    double
    area() const override
    {
      return 3 * r * r;
    }
    double r;
  };
} // namespace

PDFE_REGISTER(ShapeRegistry, Square, "square", "a side a")
PDFE_REGISTER(ShapeRegistry, Circle, "circle", "a radius r")

TEST(Registry, ModelsRegisterThemselvesAndAreMadeByName)
{
  EXPECT_EQ(ShapeRegistry::names(), "circle|square");
  EXPECT_EQ(ShapeRegistry::descriptions(), "circle = a radius r; square = a side a");
  EXPECT_EQ(ShapeRegistry::create("square", 2.)->area(), 4.);
  EXPECT_EQ(ShapeRegistry::create("circle", 1.)->area(), 3.);
  EXPECT_TRUE(ShapeRegistry::has("circle"));
  EXPECT_FALSE(ShapeRegistry::has("triangle"));
  try
    {
      ShapeRegistry::create("triangle", 1.);
      FAIL() << "no InputError";
    }
  catch (const InputError &e)
    {
      EXPECT_STREQ(e.what(), "unknown model 'triangle' (known: circle|square)");
    }
  EXPECT_THROW(ShapeRegistry::add("square", "again", nullptr), std::logic_error);
}

TEST(Registry, PdfeModelsAreRegistered)
{
  EXPECT_EQ(solvers::SolverRegistry::names(), "adr|implicit");
  EXPECT_EQ(solvers::LoadProtocolRegistry::names(), "once|ramp|steps");
  EXPECT_EQ(postprocess::PostprocessorRegistry::names(), "crack|damage|fracture energy|reactions|stress-strain");

  solvers::Loading loading;
  loading.steps        = 4;
  loading.final_factor = 2;
  const auto steps     = solvers::LoadProtocolRegistry::create("steps", loading)->stages();
  ASSERT_EQ(steps.size(), 4u);
  EXPECT_EQ(steps[0].factor, 0.5);
  EXPECT_EQ(steps[3].factor, 2.);
  EXPECT_EQ(steps[3].index, 3u);
  EXPECT_FALSE(steps[3].ramp());
  const auto ramp = solvers::LoadProtocolRegistry::create("ramp", loading)->stages();
  ASSERT_EQ(ramp.size(), 1u);
  EXPECT_TRUE(ramp[0].ramp());
  EXPECT_EQ(ramp[0].ramp_rate, loading.ramp_rate);
}

TEST(EnumNames, OneMappingBothWays)
{
  EXPECT_EQ(enum_names<solvers::LinearSolver>(), "cg-amg|direct|gmres-amg");
  EXPECT_EQ(enum_name(solvers::LinearSolver::direct), "direct");
  EXPECT_EQ(enum_value<solvers::LinearSolver>("cg-amg"), solvers::LinearSolver::cg_amg);
  EXPECT_THROW(enum_value<solvers::LinearSolver>("lu"), std::logic_error);
}
