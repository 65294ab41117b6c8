// Coupling/Adaptive (doc/theory.md §17.9): switching FE cells to PD keeps
// the model and carries the state; the re-solved state is the one a hybrid
// built with the switched cells from the start has, and switching every cell
// gives the all-PD state.
#include <pdfe/coupling/hybrid.h>
#include <pdfe/mesh/mesh.h>
#include <pdfe/pd/loaded_body.h>
#include <pdfe/pd/model.h>
#include <pdfe/scene/scene.h>
#include <pdfe/solvers/implicit.h>

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <sstream>

using namespace pdfe;

namespace
{
  /**
   * B2 coarse (868 cells, m = 3, a free body under traction), elastic, as
   * the hybrid with @p method and a PD band |y| <= 4 mm; switch_cells() is
   * what Coupling/Adaptive calls.
   */
  struct Plate
  {
    scene::Scene                    scene;
    dealii::Triangulation<2>        tria;
    std::ostringstream              log;
    std::unique_ptr<pd::Model>      model;
    std::unique_ptr<pd::LoadedBody> body;

    explicit Plate(const std::string &method)
      : scene(scene::read_scene(std::string(PDFE_SOURCE_DIR) + "/benchmarks/b2_plate_hole_brittle/b2_coarse.prm",
                                {"Solver/Method=" + method, "Solver/Linear solver=direct", "Solver/Tolerance=1e-11",
                                 "Fracture/Enabled=false", "Coupling/Method=splice",
                                 "Coupling/PD region=box -0.025, -0.004, 0.025, 0.004"},
                                "/tmp/pdfe_adaptive_test_unused"))
    {
      mesh::build(scene.mesh, tria);
      model = std::make_unique<pd::Model>(tria, scene.material, scene.peridynamics, scene.fracture, scene.loads, log);
      body  = std::make_unique<pd::LoadedBody>(*model, false, scene.loads.pure_traction());
    }

    std::unique_ptr<coupling::HybridSolver>
    hybrid(std::vector<std::uint8_t> pd = {})
    {
      return std::make_unique<coupling::HybridSolver>(tria, *model, scene.loads, scene.material, scene.solver,
                                                      scene.coupling, std::move(pd));
    }

    /// The hybrid's equilibrium at load factor 1, from its current state.
    std::vector<double>
    solve(coupling::HybridSolver &h)
    {
      std::vector<double> u;
      const auto result = h.solve(body->load, {model->constraints.dofs(), body->held_values(1)}, true, u, nullptr);
      EXPECT_TRUE(result.converged);
      return u;
    }
  };

  double
  relative_difference(const std::vector<double> &a, const std::vector<double> &b)
  {
    double difference = 0, size = 0;
    for (std::size_t k = 0; k < a.size(); ++k)
      {
        difference += (a[k] - b[k]) * (a[k] - b[k]);
        size += b[k] * b[k];
      }
    return std::sqrt(difference / size);
  }

  /// The cells with a barycentre in |y| <= @p half_height: the band grown.
  std::vector<std::uint8_t>
  band(const dealii::Triangulation<2> &tria, const double half_height)
  {
    std::vector<std::uint8_t> pd(tria.n_active_cells(), 0);
    for (const auto &cell : tria.active_cell_iterators())
      pd[cell->active_cell_index()] = std::abs(cell->barycenter()[1]) <= half_height;
    return pd;
  }
} // namespace

TEST(Adaptive, SwitchedStateEqualsAFreshHybridOnTheSameCells)
{
  for (const std::string method : {"implicit", "adr"})
    {
      Plate      plate(method);
      const auto h        = plate.hybrid();
      const auto n_before = h->n_pd_cells();
      plate.solve(*h);
      h->switch_cells(band(plate.tria, 0.012), 0.5);
      ASSERT_GT(h->n_pd_cells(), n_before);
      const auto switched = plate.solve(*h);

      Plate      fresh_plate(method);
      const auto fresh = fresh_plate.hybrid(h->pd_flags());
      ASSERT_EQ(fresh->n_pd_cells(), h->n_pd_cells());
      const auto   reference  = fresh_plate.solve(*fresh);
      const double difference = relative_difference(switched, reference);
      std::cout << method << ": " << n_before << " PD cells, switched to " << h->n_pd_cells()
                << "; |u_switched - u_fresh| / |u_fresh| = " << difference << std::endl;
      // direct: round-off; ADR: both relaxed to the tolerance 1e-11 from other starts
      EXPECT_LT(difference, method == "implicit" ? 1e-12 : 1e-8);
      // the new particles are breakable, the FE cells' not
      for (unsigned int i = 0; i < plate.model->particles.size(); ++i)
        EXPECT_EQ(plate.model->unbreakable[i], h->pd_flags()[plate.model->particles.cell[i]] ? 0 : 1);
    }
}

TEST(Adaptive, SwitchedCellsNeverRevert)
{
  Plate      plate("implicit");
  const auto h = plate.hybrid();
  h->switch_cells(band(plate.tria, 0.012), 0.5);
  const auto grown = h->pd_flags();
  // a smaller set, and none at all: the PD cells stay PD
  h->switch_cells(band(plate.tria, 0.002), 0.6);
  EXPECT_EQ(h->pd_flags(), grown);
  h->switch_cells(std::vector<std::uint8_t>(plate.tria.n_active_cells(), 0), 0.7);
  EXPECT_EQ(h->pd_flags(), grown);
  // each cell keeps the load factor it switched at
  for (unsigned int c = 0; c < grown.size(); ++c)
    EXPECT_EQ(h->switch_factors()[c] >= 0, grown[c] != 0);
}

TEST(Adaptive, SwitchingEveryCellGivesTheAllPdState)
{
  Plate      plate("implicit");
  const auto h = plate.hybrid();
  plate.solve(*h);
  h->switch_cells(std::vector<std::uint8_t>(plate.tria.n_active_cells(), 1), 0.5);
  ASSERT_EQ(h->n_pd_cells(), plate.tria.n_active_cells());
  const auto hybrid = plate.solve(*h);

  // the implicit PD solver on the same bonds, in the same gauge (rigid motion removed)
  solvers::Parameters prm;
  prm.method        = "implicit";
  prm.linear_solver = solvers::LinearSolver::direct;
  prm.tolerance     = 1e-14;
  std::vector<double> pd(hybrid.size(), 0.);
  const auto         &m = *plate.model;
  solvers::ImplicitSolver(m.particles, m.family, m.bonds, prm).solve(plate.body->load, {}, true, pd, nullptr);
  const double difference = relative_difference(hybrid, pd);
  std::cout << "every cell switched: |u_hybrid - u_PD| / |u_PD| = " << difference << std::endl;
  EXPECT_LT(difference, 1e-10);
}
