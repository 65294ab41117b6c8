/*
 * step-2: a fracture run with a load protocol of your own
 * (examples/step-2/README.md).
 *
 * The protocol "coarse-then-fine" takes the load to half its final value in
 * five steps, where the plate stays elastic, and the rest in `Load steps`
 * fine steps, where the cracks start and run. It is one class (the stages
 * of the load history) and one registering line; the scene entry
 * Loading/Protocol then accepts its name.
 *
 * The program runs the scene step-2.prm (B2 coarse: the plate with a hole,
 * brittle, 30 MPa at load factor 1) with it, and again with pdfe's `steps`
 * protocol of 20 equal steps, and prints from each run's load_steps.csv
 * the load factor at which the first bonds broke and the one at which the
 * specimen failed. The fine steps must find both inside the brackets that
 * the equal steps give.
 */
#include <pdfe/base/registry.h>
#include <pdfe/scene/scene.h>
#include <pdfe/simulator/simulator.h>
#include <pdfe/solvers/load_protocol.h>

#include <deal.II/base/mpi.h>

#include <fstream>
#include <iostream>
#include <sstream>

namespace
{
  class CoarseThenFine : public pdfe::solvers::LoadProtocol
  {
  public:
    explicit CoarseThenFine(const pdfe::solvers::Loading &loading_)
      : loading(loading_)
    {}

    std::vector<pdfe::solvers::LoadStage>
    stages() const override
    {
      const double        final = loading.final_factor;
      std::vector<double> factors;
      for (unsigned int k = 1; k <= 5; ++k)
        factors.push_back(0.5 * final * k / 5);
      for (unsigned int k = 1; k <= loading.steps; ++k)
        factors.push_back(0.5 * final + 0.5 * final * k / loading.steps);
      std::vector<pdfe::solvers::LoadStage> s(factors.size());
      for (unsigned int k = 0; k < s.size(); ++k)
        {
          s[k].index  = k;
          s[k].count  = static_cast<unsigned int>(s.size());
          s[k].factor = factors[k];
        }
      return s;
    }

  private:
    const pdfe::solvers::Loading loading;
  };
} // namespace

PDFE_REGISTER(pdfe::solvers::LoadProtocolRegistry, CoarseThenFine, "coarse-then-fine",
              "five steps to half the final load, then Load steps steps to the final load (examples/step-2)")

namespace
{
  /// From a run's load_steps.csv: the load factor of the first step with broken bonds and of the last step.
  struct History
  {
    double first_break = 0, last = 0, before_first_break = 0;
  };

  History
  read_history(const std::string &folder)
  {
    std::ifstream file(folder + "/load_steps.csv");
    std::string   line;
    std::getline(file, line);
    std::vector<std::string> names;
    {
      std::istringstream header(line);
      for (std::string name; std::getline(header, name, ',');)
        names.push_back(name);
    }
    const auto column = [&](const std::string &name) {
      for (std::size_t c = 0; c < names.size(); ++c)
        if (names[c] == name)
          return c;
      throw std::runtime_error(folder + "/load_steps.csv has no column " + name);
    };
    const std::size_t factor = column("load_factor"), broken = column("broken_bonds");
    History           h;
    while (std::getline(file, line))
      {
        std::vector<double> row;
        std::istringstream  values(line);
        for (std::string v; std::getline(values, v, ',');)
          row.push_back(std::stod(v));
        if (row[broken] > 0 && h.first_break == 0)
          h.first_break = row[factor];
        if (h.first_break == 0)
          h.before_first_break = row[factor];
        h.last = row[factor];
      }
    return h;
  }

  /// Runs @p file with @p overrides into @p folder; returns the Simulator's exit status.
  int
  run(const std::string &file, const std::vector<std::string> &overrides, const std::string &folder)
  {
    const pdfe::scene::Scene   scene = pdfe::scene::read_scene(file, overrides, folder);
    pdfe::simulator::Simulator simulator(scene, MPI_COMM_WORLD, std::cout, std::cerr);
    return simulator.run();
  }
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  try
    {
      const std::string scene = argc > 1 ? argv[1] : "step-2.prm";
      if (const int status = run(scene, {}, "step-2-fine"); status != 0)
        return status;
      if (const int status = run(scene, {"Loading/Protocol=steps", "Loading/Load steps=20"}, "step-2-steps");
          status != 0)
        return status;
      const History fine = read_history("step-2-fine"), coarse = read_history("step-2-steps");
      std::cout << "\nfirst broken bonds: coarse-then-fine at load factor " << fine.first_break
                << ", 20 equal steps at " << coarse.first_break << " (none at " << coarse.before_first_break
                << ")\nspecimen failed:    coarse-then-fine at load factor " << fine.last << ", 20 equal steps at "
                << coarse.last << "\n";
      const bool inside = fine.first_break > coarse.before_first_break && fine.first_break <= coarse.first_break &&
                          fine.last <= coarse.last && fine.last >= fine.first_break;
      std::cout << (inside ? "the fine steps find both inside the equal steps' brackets\n" :
                             "the fine steps find them OUTSIDE the equal steps' brackets\n");
      return inside ? 0 : 1;
    }
  catch (const std::exception &e)
    {
      std::cerr << "step-2: " << e.what() << std::endl;
      return 2;
    }
}
