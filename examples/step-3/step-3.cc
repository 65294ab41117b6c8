/*
 * step-3: a PD/FE hybrid with a PD region of your own
 * (examples/step-3/README.md).
 *
 * The splice hybrid (doc/theory.md §17) is PD where `Coupling/PD region`
 * says and FE elsewhere. The region's parts are shapes, each a class
 * registered by name; this program registers one more: `band X1, Y1, X2, Y2,
 * W`, the points within W of the segment from (X1, Y1) to (X2, Y2), a band
 * along the path a crack is expected to take, at any angle.
 *
 * It runs the scene step-3.prm (B2 coarse, the brittle plate with a hole,
 * with the hybrid PD in a band of half width 15 mm along y = 0) three times:
 * with the band; with the box that covers the same cells (the built-in
 * shape), which must give the same load history, byte for byte; and PD
 * everywhere, whose failure load the hybrid must reproduce.
 */
#include <pdfe/base/exceptions.h>
#include <pdfe/coupling/region.h>
#include <pdfe/scene/scene.h>
#include <pdfe/simulator/simulator.h>

#include <deal.II/base/mpi.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <sstream>

namespace
{
  class Band : public pdfe::coupling::RegionShape
  {
  public:
    explicit Band(const std::vector<double> &v)
      : values(v)
    {
      if (v.size() != 5 || !(v[4] > 0) || (v[0] == v[2] && v[1] == v[3]))
        throw pdfe::InputError("a band is 'band X1, Y1, X2, Y2, W' with two different ends and W > 0");
    }

    bool
    contains(const dealii::Point<2> &x) const override
    {
      const dealii::Point<2> a(values[0], values[1]), b(values[2], values[3]);
      const double           t = std::clamp((x - a) * (b - a) / (b - a).norm_square(), 0., 1.);
      return x.distance(a + t * (b - a)) <= values[4];
    }

  private:
    const std::vector<double> values;
  };
} // namespace

PDFE_REGISTER(pdfe::coupling::RegionShapeRegistry, Band, "band",
              "band X1, Y1, X2, Y2, W (within W of the segment; examples/step-3)")

namespace
{
  std::string
  contents(const std::string &file)
  {
    std::ifstream     in(file);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }

  /// Runs @p file with @p overrides into @p folder; returns the load factor of its last step, or -1 if it did not end well.
  double
  run(const std::string &file, const std::vector<std::string> &overrides, const std::string &folder)
  {
    const pdfe::scene::Scene   scene = pdfe::scene::read_scene(file, overrides, folder);
    pdfe::simulator::Simulator simulator(scene, MPI_COMM_WORLD, std::cout, std::cerr);
    if (simulator.run() != 0)
      return -1;
    std::istringstream history(contents(folder + "/load_steps.csv"));
    std::string        line, last;
    while (std::getline(history, line))
      last = line;
    return std::stod(last.substr(last.find(',') + 1)); // the second column: load_factor
  }
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  try
    {
      const std::string scene = argc > 1 ? argv[1] : "step-3.prm";
      const double      band  = run(scene, {}, "step-3-band");
      const double      box   = run(scene, {"Coupling/PD region=box -0.03, -0.015, 0.03, 0.015"}, "step-3-box");
      const double      pd    = run(scene, {"Coupling/Method=none"}, "step-3-pd");
      const bool        same  = contents("step-3-band/load_steps.csv") == contents("step-3-box/load_steps.csv");
      std::cout << "\nthe specimen failed at load factor " << band << " (hybrid, PD in the band), " << box
                << " (hybrid, PD in the box), " << pd << " (PD everywhere)\n"
                << "band and box: " << (same ? "the same" : "DIFFERENT") << " load history\n";
      return band > 0 && same && band == pd ? 0 : 1;
    }
  catch (const std::exception &e)
    {
      std::cerr << "step-3: " << e.what() << std::endl;
      return 2;
    }
}
