// The implicit quasi-static solver: a symmetric stiffness, the analytic bar,
// pure traction in ADR's gauge, agreement with ADR on B1, and the reports of
// systems without a unique equilibrium.
#include <pdfe/base/exceptions.h>
#include <pdfe/pd/bonds.h>
#include <pdfe/pd/fracture.h>
#include <pdfe/pd/loading.h>
#include <pdfe/pd/stiffness_correction.h>
#include <pdfe/scene/scene.h>
#include <pdfe/solvers/adr.h>
#include <pdfe/solvers/implicit.h>

#include <deal.II/grid/grid_tools.h>

#include <gtest/gtest.h>

#include <Epetra_Vector.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <grids.h>
#include <iostream>

using namespace pdfe;

namespace
{
  constexpr double E = 1e9, t = 1e-3;

  /// A PD model on a mesh, with the traction body force of @p tractions.
  struct Model
  {
    dealii::Triangulation<2> tria;
    pd::Particles            particles;
    pd::Family               family;
    pd::Bonds                bonds;
    std::vector<double>      body_force;
    double                   c0 = 0;

    void
    build(const double m, const pd::PartialVolume partial_volume, const std::string &correction,
          const std::vector<scene::TractionLoad> &tractions, const double youngs_modulus = E)
    {
      particles          = pd::make_particles(tria, t);
      const double delta = m * particles.reference_spacing();
      family             = pd::build_family(particles, delta);
      const pd::Micromodulus c("huang", youngs_modulus, t, delta);
      c0    = c.peak();
      bonds = pd::make_bonds(particles, family, c, partial_volume);
      pd::apply_stiffness_correction(correction, particles, family, youngs_modulus, bonds);
      body_force = pd::traction_body_force(tria, particles, tractions);
    }

    solvers::Result
    solve_implicit(const solvers::LinearSolver linear, const solvers::FixedDofs &fixed, const bool remove_rigid_modes,
                   std::vector<double> &u) const
    {
      solvers::Parameters prm;
      prm.method        = "implicit";
      prm.linear_solver = linear;
      prm.tolerance     = 1e-12;
      return solvers::ImplicitSolver(particles, family, bonds, prm)
        .solve(body_force, fixed, remove_rigid_modes, u, nullptr);
    }

    /// Breaks bond (i, j) in both directions.
    void
    cut(const unsigned int i, const unsigned int j)
    {
      for (const auto &[a, b] : {std::pair{i, j}, std::pair{j, i}})
        for (std::size_t e = family.offsets[a]; e < family.offsets[a + 1]; ++e)
          if (family.neighbours[e] == b)
            pd::break_bond(bonds, e);
    }
  };

  std::vector<scene::TractionLoad>
  normal_tractions(const std::vector<std::string> &boundaries, const double sigma)
  {
    std::vector<scene::TractionLoad> tractions(boundaries.size());
    for (std::size_t k = 0; k < boundaries.size(); ++k)
      {
        tractions[k].boundary      = mesh::BoundarySelector::parse(boundaries[k], "test");
        tractions[k].normal_stress = sigma;
      }
    return tractions;
  }

  /// A distorted 16 x 8 plate with its left third refined once (hanging nodes).
  void
  distorted_refined_plate(dealii::Triangulation<2> &tria)
  {
    test::uniform_grid(tria, 16, 8, 1e-3);
    dealii::GridTools::distort_random(0.25, tria, true, 7);
    for (const auto &cell : tria.active_cell_iterators())
      if (cell->center()[0] < 5e-3)
        cell->set_refine_flag();
    tria.execute_coarsening_and_refinement();
  }

  double
  norm(const std::vector<double> &v)
  {
    double s = 0;
    for (const double x : v)
      s += x * x;
    return std::sqrt(s);
  }

  double
  relative_difference(const std::vector<double> &a, const std::vector<double> &b)
  {
    std::vector<double> d(a.size());
    for (std::size_t k = 0; k < a.size(); ++k)
      d[k] = a[k] - b[k];
    return norm(d) / norm(b);
  }

  /// The message of the NumericalFailure that @p f throws ("" if none).
  template <typename F>
  std::string
  failure_of(const F &f)
  {
    try
      {
        f();
      }
    catch (const NumericalFailure &e)
      {
        return e.what();
      }
    return "";
  }
} // namespace

TEST(Implicit, StiffnessIsSymmetricForPaperPartialVolumes)
{
  Model model;
  distorted_refined_plate(model.tria);
  ASSERT_TRUE(model.tria.has_hanging_nodes());
  model.build(3, pd::PartialVolume::paper, "none", {});
  const solvers::ImplicitSolver solver(model.particles, model.family, model.bonds, {});

  // the paper's bonds are not symmetric here: V_i k_ij != V_j k_ji
  const auto &p                 = model.particles;
  const auto &f                 = model.family;
  const auto  w                 = solver.pair_stiffness();
  double      largest_asymmetry = 0, largest = 0;
  for (unsigned int i = 0; i < p.size(); ++i)
    for (std::size_t b = f.offsets[i]; b < f.offsets[i + 1]; ++b)
      {
        const unsigned int j = f.neighbours[b];
        for (std::size_t r = f.offsets[j]; r < f.offsets[j + 1]; ++r)
          if (f.neighbours[r] == i)
            largest_asymmetry = std::max(largest_asymmetry, std::abs(p.volume[i] * model.bonds.stiffness[b] -
                                                                     p.volume[j] * model.bonds.stiffness[r]));
        largest = std::max(largest, w[b]);
      }
  EXPECT_GT(largest_asymmetry, 1e-3 * largest); // measured 1.4e-2

  const std::size_t n_dofs = 2 * p.size();
  const auto        rows   = solver.assemble(std::vector<std::uint8_t>(n_dofs, 0), std::vector<double>(n_dofs, 0.),
                                             std::vector<double>(n_dofs, 0.));
  // K_ij against K_ji, looked up in row j (columns sorted)
  double max_difference = 0, max_entry = 0;
  for (std::size_t r = 0; r < rows.n_rows(); ++r)
    for (std::size_t k = rows.offsets[r]; k < rows.offsets[r + 1]; ++k)
      {
        const unsigned int c     = rows.columns[k];
        const auto         first = rows.columns.begin() + rows.offsets[c];
        const auto         last  = rows.columns.begin() + rows.offsets[c + 1];
        const auto         found = std::lower_bound(first, last, static_cast<unsigned int>(r));
        ASSERT_TRUE(found != last && *found == r) << "K has (" << r << ", " << c << ") but not its mirror";
        max_difference = std::max(max_difference, std::abs(rows.values[k] - rows.values[found - rows.columns.begin()]));
        max_entry      = std::max(max_entry, std::abs(rows.values[k]));
      }
  std::cout << "K: " << rows.n_rows() << " rows, " << rows.columns.size()
            << " entries, max |K_ij - K_ji| = " << max_difference << " (max |K_ij| = " << max_entry << ")" << std::endl;
  // the entries of (i, j) and (j, i) are computed by the same operations
  EXPECT_EQ(max_difference, 0.);

  // a rank's share of the rows (doc/theory.md §18.7, U8): the same bits as in
  // the whole, right-hand side included, and the rows outside it empty; with
  // a load and held degrees of freedom
  std::vector<std::uint8_t> held(n_dofs, 0);
  std::vector<double>       values(n_dofs, 0.), force(n_dofs);
  for (std::size_t d = 0; d < n_dofs; ++d)
    {
      held[d]   = d % 7 == 0;
      values[d] = held[d] ? 1e-6 * static_cast<double>(d % 5) : 0.;
      force[d]  = std::cos(static_cast<double>(d));
    }
  const auto        whole = solver.assemble(held, values, force);
  const std::size_t first = p.size() / 3, last = 2 * p.size() / 3;
  const auto        part = solver.assemble(held, values, force, first, last);
  ASSERT_EQ(part.n_rows(), whole.n_rows());
  for (std::size_t r = 0; r < whole.n_rows(); ++r)
    {
      const bool        mine   = r >= 2 * first && r < 2 * last;
      const std::size_t length = whole.offsets[r + 1] - whole.offsets[r];
      ASSERT_EQ(part.offsets[r + 1] - part.offsets[r], mine ? length : 0) << "row " << r;
      ASSERT_EQ(part.rhs[r], mine ? whole.rhs[r] : 0.) << "row " << r;
      for (std::size_t k = 0; mine && k < length; ++k)
        {
          ASSERT_EQ(part.columns[part.offsets[r] + k], whole.columns[whole.offsets[r] + k]);
          ASSERT_EQ(std::memcmp(&part.values[part.offsets[r] + k], &whole.values[whole.offsets[r] + k], sizeof(double)),
                    0);
        }
    }

  // rigid motions are in the null space; the matrix-free force is -K u
  std::vector<double> rigid(n_dofs), u(n_dofs);
  for (unsigned int i = 0; i < p.size(); ++i)
    {
      rigid[2 * i]     = 1e-6 - 2e-4 * p.position[2 * i + 1];
      rigid[2 * i + 1] = -3e-6 + 2e-4 * p.position[2 * i];
      u[2 * i]         = 1e-3 * p.position[2 * i] * p.position[2 * i + 1];
      u[2 * i + 1]     = std::sin(300 * p.position[2 * i]) * 1e-6;
    }
  const double scale = max_entry * norm(rigid);
  EXPECT_LT(norm(solver.internal_force(rigid)), 1e-12 * scale);
  // K u from the rows, through the Trilinos matrix the solvers use
  const auto    K = solvers::ImplicitSolver::to_epetra(rows);
  Epetra_Vector uu(K->RowMap()), Ku(K->RowMap());
  for (std::size_t d = 0; d < n_dofs; ++d)
    uu[d] = u[d];
  K->Multiply(false, uu, Ku);
  const auto f_int = solver.internal_force(u);
  double     error = 0;
  for (std::size_t d = 0; d < n_dofs; ++d)
    error = std::max(error, std::abs(Ku[d] + f_int[d]));
  EXPECT_LT(error, 1e-12 * max_entry * norm(u));
}

namespace
{
  /// The bar of adr_test.cc: 100 x 20 mm, h = 2 mm, m = 3, energy correction, sigma on x = max and x = min.
  struct Bar : Model
  {
    static constexpr double L = 0.1, h = 2e-3, sigma = 1e6;

    Bar()
    {
      test::uniform_grid(tria, 50, 10, h);
      build(3, pd::PartialVolume::paper, "energy", normal_tractions({"x=max", "x=min"}, sigma));
    }
  };
} // namespace

TEST(Implicit, BarUnderTractionMatchesAnalyticDisplacement)
{
  // uniaxial strain, as in Adr.BarUnderTractionMatchesAnalyticDisplacement:
  // u_y = 0, u_x = 0 on the first column, so u_x = sigma / C11 (x - x_0)
  Bar                bar;
  const auto        &p   = bar.particles;
  const double       c11 = E / (1 - 1. / 9.);
  solvers::FixedDofs fixed;
  for (unsigned int i = 0; i < p.size(); ++i)
    {
      if (p.position[2 * i] < Bar::h)
        {
          fixed.dofs.push_back(2 * i);
          bar.body_force[2 * i] = 0; // the fixed end carries the reaction
        }
      fixed.dofs.push_back(2 * i + 1);
    }
  fixed.values.assign(fixed.dofs.size(), 0.);

  for (const auto linear : {solvers::LinearSolver::cg_amg, solvers::LinearSolver::direct})
    {
      std::vector<double> u;
      const auto          result = bar.solve_implicit(linear, fixed, false, u);
      ASSERT_TRUE(result.converged);
      double sx = 0, su = 0, sxx = 0, sxu = 0, n = 0;
      for (unsigned int i = 0; i < p.size(); ++i)
        {
          const double x = p.position[2 * i];
          EXPECT_EQ(u[2 * i + 1], 0.);
          if (x < Bar::h)
            {
              EXPECT_EQ(u[2 * i], 0.);
            }
          if (x > 0.02 && x < 0.08)
            sx += x, su += u[2 * i], sxx += x * x, sxu += x * u[2 * i], n += 1;
        }
      const double strain = (n * sxu - sx * su) / (n * sxx - sx * sx);
      std::cout << enum_name(linear) << ": " << result.linear_iterations << " linear iterations, residual "
                << result.residual << ", interior strain " << strain / (Bar::sigma / c11) << " x analytic" << std::endl;
      EXPECT_NEAR(strain, Bar::sigma / c11, 0.01 * Bar::sigma / c11);
      EXPECT_LT(result.residual, 1e-10);
    }
}

// The sequentially linear analysis's re-solves (doc/theory.md §12): after
// bonds break, the CHOLMOD factor is downdated, not made anew, and the
// solution is a fresh factorisation's; a change of the holds factorises anew
TEST(Implicit, DowndatedFactorEqualsAFreshOne)
{
  Bar                bar;
  const auto        &p = bar.particles;
  solvers::FixedDofs fixed;
  for (unsigned int i = 0; i < p.size(); ++i)
    if (p.position[2 * i] < Bar::h)
      {
        fixed.dofs.push_back(2 * i);
        fixed.dofs.push_back(2 * i + 1);
        bar.body_force[2 * i] = 0;
      }
  fixed.values.assign(fixed.dofs.size(), 0.);
  solvers::Parameters prm;
  prm.method        = "implicit";
  prm.linear_solver = solvers::LinearSolver::direct;
  solvers::ImplicitSolver solver(bar.particles, bar.family, bar.bonds, prm);
  std::vector<double>     u;
  solver.solve(bar.body_force, fixed, false, u, nullptr);
  // cut the bonds of a particle pair row across the middle, as a crack would
  unsigned int cut = 0;
  for (unsigned int i = 0; i < p.size(); ++i)
    for (std::size_t b = bar.family.offsets[i]; b < bar.family.offsets[i + 1]; ++b)
      {
        const unsigned int j = bar.family.neighbours[b];
        if (j > i && (p.position[2 * i] - 0.05) * (p.position[2 * j] - 0.05) < 0 && p.position[2 * i + 1] < 0.008 &&
            bar.bonds.intact[b])
          {
            bar.cut(i, j);
            ++cut;
          }
      }
  ASSERT_GT(cut, 10u);
  const auto updated = solver.solve(bar.body_force, fixed, false, u, nullptr);
  EXPECT_EQ(solver.factorisations(), 1u);
  std::vector<double> fresh;
  const auto          reference  = bar.solve_implicit(solvers::LinearSolver::direct, fixed, false, fresh);
  double              difference = 0, size = 0;
  for (std::size_t d = 0; d < u.size(); ++d)
    {
      difference = std::max(difference, std::abs(u[d] - fresh[d]));
      size       = std::max(size, std::abs(fresh[d]));
    }
  std::cout << cut << " pairs cut: downdated against fresh, largest difference " << difference / size << ", residuals "
            << updated.residual << " and " << reference.residual << "\n";
  EXPECT_LE(difference, 1e-10 * size);
  // another hold (the last particle's y, the largest DoF: the list stays sorted): a new factorisation
  fixed.dofs.push_back(2 * (p.size() - 1) + 1);
  fixed.values.push_back(0.);
  solver.solve(bar.body_force, fixed, false, u, nullptr);
  EXPECT_EQ(solver.factorisations(), 2u);
}

TEST(Implicit, PureTractionPlateHasNoRigidMotionAndBothSolversAgree)
{
  // traction on x = min and x = max of a distorted, locally refined plate,
  // paper partial volumes: no supports
  Model model;
  distorted_refined_plate(model.tria);
  model.build(3, pd::PartialVolume::paper, "tensor", normal_tractions({"x=max", "x=min"}, 1e6));
  std::vector<double> u_cg, u_lu;
  const auto          cg = model.solve_implicit(solvers::LinearSolver::cg_amg, {}, true, u_cg);
  const auto          lu = model.solve_implicit(solvers::LinearSolver::direct, {}, true, u_lu);
  ASSERT_TRUE(cg.converged && lu.converged);
  EXPECT_GT(cg.linear_iterations, 0u);
  EXPECT_EQ(lu.linear_iterations, 1u);

  const auto &p     = model.particles;
  const auto  gauge = pd::rigid_motion(p, u_lu);
  double      u_max = 0;
  for (const double v : u_lu)
    u_max = std::max(u_max, std::abs(v));
  const double difference = relative_difference(u_cg, u_lu);
  std::cout << "plate: CG " << cg.linear_iterations << " iterations (residual " << cg.residual << "), LU residual "
            << lu.residual << "; |u_CG - u_LU| / |u_LU| = " << difference << "; rigid motion (" << gauge.translation[0]
            << ", " << gauge.translation[1] << ", " << gauge.rotation << "), max |u| " << u_max << std::endl;
  EXPECT_LT(difference, 1e-8);
  EXPECT_LT(std::hypot(gauge.translation[0], gauge.translation[1]), 1e-12 * u_max);
  EXPECT_LT(std::abs(gauge.rotation) * 0.016, 1e-12 * u_max); // 16 mm: the plate's length
  // the plate stretches along x: u_x grows with x on the whole
  const unsigned int left = test::closest_particle(p, {0, 4e-3}), right = test::closest_particle(p, {16e-3, 4e-3});
  EXPECT_GT(u_lu[2 * right] - u_lu[2 * left], 0.5 * u_max);
}

TEST(Implicit, AgreesWithAdrOnCoarseB1)
{
  // a small load, so that ADR's nonlinear bonds stay in the linear range
  const std::string  sigma = "3e3";
  const scene::Scene scene =
    scene::read_scene(std::string(PDFE_SOURCE_DIR) + "/benchmarks/b1_plate_hole_elastic/b1_locally_refined.prm",
                      {"Mesh/Global refinements=2",
                       "Loads/Traction=y=max: normal " + sigma + "; y=min: normal " + sigma},
                      "/tmp/pdfe_implicit_test_unused");
  Model model;
  mesh::build(scene.mesh, model.tria);
  ASSERT_EQ(model.tria.n_active_cells(), 868u);
  model.build(3, pd::PartialVolume::symmetric, "tensor", scene.loads.tractions, scene.material.youngs_modulus);

  std::vector<double> u_implicit, u_adr(2 * model.particles.size(), 0.);
  const auto          implicit = model.solve_implicit(solvers::LinearSolver::direct, {}, true, u_implicit);
  solvers::Parameters prm;
  // ADR's own floor on this mesh is a residual of ~1e-7 (rounding in the force sums)
  prm.tolerance = 1e-7;
  solvers::AdrSolver adr(model.particles, model.family, model.bonds, prm, model.c0);
  const auto         relaxed    = adr.solve(model.body_force, {}, true, u_adr, nullptr);
  const double       difference = relative_difference(u_adr, u_implicit);
  std::cout << "B1 coarse: implicit residual " << implicit.residual << "; ADR " << relaxed.iterations
            << " iterations, residual " << relaxed.residual << "; |u_ADR - u_implicit| / |u_implicit| = " << difference
            << std::endl;
  EXPECT_TRUE(relaxed.converged);
  // agreement to the ADR tolerance: measured 2.1e-7 (1.3e-7 at ADR's floor)
  EXPECT_LT(difference, 10 * prm.tolerance);
}

TEST(Implicit, DetachedPiecesAreReportedNotSolved)
{
  // a crack across the bar at x = 50 mm (between two columns of particles)
  // leaves its right half without supports, or, without supports, two bodies
  Bar               bar;
  const std::size_t n_cut =
    pd::cut_bonds(bar.particles, bar.family, {{dealii::Point<2>(0.05, -1), dealii::Point<2>(0.05, 1)}}, bar.bonds);
  ASSERT_GT(n_cut, 0u);
  solvers::FixedDofs fixed;
  for (unsigned int i = 0; i < bar.particles.size(); ++i)
    if (bar.particles.position[2 * i] < Bar::h)
      for (const unsigned int c : {0u, 1u})
        fixed.dofs.push_back(2 * i + c);
  fixed.values.assign(fixed.dofs.size(), 0.);

  for (const auto linear : {solvers::LinearSolver::cg_amg, solvers::LinearSolver::direct})
    {
      std::vector<double> u;
      const std::string   supported = failure_of([&] { bar.solve_implicit(linear, fixed, false, u); });
      std::cout << supported << std::endl;
      EXPECT_NE(supported.find("250 particles"), std::string::npos);
      EXPECT_NE(supported.find("detached from the supports"), std::string::npos);
      const std::string free = failure_of([&] { bar.solve_implicit(linear, {}, true, u); });
      std::cout << free << std::endl;
      EXPECT_NE(free.find("detached from the body"), std::string::npos);
    }

  // a particle with every bond broken: frozen where it is when it carries
  // no load, no equilibrium when it does
  Bar        lonely;
  const auto cut_all = [&](const unsigned int i) {
    for (std::size_t b = lonely.family.offsets[i]; b < lonely.family.offsets[i + 1]; ++b)
      lonely.cut(i, lonely.family.neighbours[b]);
  };
  const unsigned int inner = test::closest_particle(lonely.particles, {0.03, 0.01});
  cut_all(inner);
  std::vector<double> u(2 * lonely.particles.size(), 0.);
  u[2 * inner]      = 1e-7;
  u[2 * inner + 1]  = -2e-7;
  const auto result = lonely.solve_implicit(solvers::LinearSolver::direct, fixed, false, u);
  EXPECT_TRUE(result.converged);
  EXPECT_EQ(u[2 * inner], 1e-7);
  EXPECT_EQ(u[2 * inner + 1], -2e-7);

  const unsigned int edge = test::closest_particle(lonely.particles, {0.1, 0.01});
  ASSERT_NE(lonely.body_force[2 * edge], 0.);
  cut_all(edge);
  const std::string message =
    failure_of([&] { lonely.solve_implicit(solvers::LinearSolver::direct, fixed, false, u); });
  std::cout << message << std::endl;
  EXPECT_NE(message.find("1 particle"), std::string::npos);
  EXPECT_NE(message.find("detached from the supports and loaded"), std::string::npos);
}
