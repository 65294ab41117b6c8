// The PD/FE splice hybrid (doc/theory.md §17): patch tests with a PD disc
// inside an FE body (uniform, distorted FE region, hanging nodes, Q1 and Q2,
// a quadratic bending field with Q2), the energy-based coupling as a negative
// control that must fail the same test, and PD everywhere equal to the
// implicit PD solver.
#include <pdfe/base/exceptions.h>
#include <pdfe/coupling/splice.h>
#include <pdfe/pd/bonds.h>
#include <pdfe/pd/micromodulus.h>
#include <pdfe/pd/stiffness_correction.h>
#include <pdfe/solvers/implicit.h>

#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>

using namespace pdfe;

namespace
{
  constexpr double E = 30e9, t = 1e-3, half_width = 0.025, disc_radius = 0.45 * half_width;

  using Field = std::function<dealii::Tensor<1, 2>(const dealii::Point<2> &)>;

  /// The square plate of the patch tests (50 x 50 mm, n x n cells) with PD in a centred disc of radius 11.25 mm.
  struct Plate
  {
    dealii::Triangulation<2>  tria;
    pd::Particles             particles;
    pd::Family                family;
    pd::Bonds                 bonds;
    std::vector<double>       w;
    std::vector<std::uint8_t> is_pd;

    explicit Plate(const unsigned int n)
    {
      dealii::GridGenerator::subdivided_hyper_rectangle(tria, {n, n}, dealii::Point<2>(-half_width, -half_width),
                                                        dealii::Point<2>(half_width, half_width));
    }

    /// Moves the interior vertices farther than @p radius from the centre by up to @p fraction of a cell size.
    void
    distort_beyond(const double radius, const double fraction)
    {
      const double                           h = 2 * half_width / std::sqrt(tria.n_active_cells());
      std::mt19937                           random(7);
      std::uniform_real_distribution<double> shift(-fraction * h / 2, fraction * h / 2);
      std::vector<bool>                      at_boundary(tria.n_vertices(), false);
      for (const auto &cell : tria.active_cell_iterators())
        for (const auto f : cell->face_indices())
          if (cell->face(f)->at_boundary())
            for (const auto v : cell->face(f)->vertex_indices())
              at_boundary[cell->face(f)->vertex_index(v)] = true;
      std::vector<bool> moved(tria.n_vertices(), false);
      for (const auto &cell : tria.active_cell_iterators())
        for (const auto v : cell->vertex_indices())
          {
            const auto index = cell->vertex_index(v);
            if (moved[index] || at_boundary[index] || cell->vertex(v).norm() <= radius)
              continue;
            moved[index] = true;
            cell->vertex(v) += dealii::Point<2>(shift(random), shift(random));
          }
    }

    /// The PD model at horizon factor m with the stiffness correction @p correction, PD in the disc (or everywhere).
    void
    build(const double m = 3, const bool all_pd = false, const std::string &correction = "tensor")
    {
      particles          = pd::make_particles(tria, t);
      const double delta = m * particles.reference_spacing();
      family             = pd::build_family(particles, delta);
      bonds = pd::make_bonds(particles, family, pd::Micromodulus("huang", E, t, delta), pd::PartialVolume::symmetric);
      pd::apply_stiffness_correction(correction, particles, family, E, bonds);
      solvers::Parameters prm;
      prm.method    = "implicit";
      prm.tolerance = 1e-12;
      w             = solvers::ImplicitSolver(particles, family, bonds, prm).pair_stiffness();
      is_pd.assign(tria.n_active_cells(), 0);
      for (const auto &cell : tria.active_cell_iterators())
        is_pd[cell->active_cell_index()] = all_pd || cell->center().norm() <= disc_radius;
    }
  };

  /// The patch-test figures (doc/theory.md §17.5).
  struct Patch
  {
    double       error          = 0; ///< max |q - q_exact| / max |q_exact| over all unknowns
    double       ghost_force    = 0; ///< max |K q_exact| over the free rows / (|sigma| h t)
    double       fe_ghost_force = 0; ///< the same over the free FE rows only
    unsigned int n_ghosts = 0, n_layer = 0, n_fe = 0;
  };

  Patch
  patch_test(const Plate &plate, const unsigned int degree, const Field &exact, const double sigma,
             const coupling::SpliceSystem::Variant variant = coupling::SpliceSystem::Variant::splice)
  {
    const coupling::SpliceSystem system(plate.tria, plate.particles, plate.family, plate.w, plate.is_pd, degree,
                                        {E, 1. / 3, t}, variant);
    const unsigned int           n = system.n_unknowns();
    std::vector<double>          q_exact(n), zero(n, 0.);
    std::vector<uint8_t>         held(n);
    double                       largest = 0;
    for (unsigned int r = 0; r < n; ++r)
      {
        q_exact[r] = exact(system.unknown_point(r))[system.unknown_component(r)];
        held[r]    = system.on_boundary(r);
        largest    = std::max(largest, std::abs(q_exact[r]));
      }
    Patch                  patch;
    const double           h = 2 * half_width / std::sqrt(plate.tria.n_active_cells());
    dealii::Vector<double> kq(n);
    system.matrix().vmult(kq, dealii::Vector<double>(q_exact.begin(), q_exact.end()));
    for (unsigned int r = 0; r < n; ++r)
      if (!held[r])
        {
          patch.ghost_force = std::max(patch.ghost_force, std::abs(kq[r]) / (sigma * h * t));
          if (r < system.n_fe_unknowns())
            patch.fe_ghost_force = std::max(patch.fe_ghost_force, std::abs(kq[r]) / (sigma * h * t));
        }
    const auto q = system.solve(zero, held, q_exact);
    for (unsigned int r = 0; r < n; ++r)
      patch.error = std::max(patch.error, std::abs(q[r] - q_exact[r]) / largest);
    patch.n_ghosts = system.n_ghosts();
    patch.n_layer  = system.n_layer_cells();
    patch.n_fe     = system.n_fe_unknowns();
    return patch;
  }

  /// u = eps x plus a rigid rotation of 1e-3, with sigma = |C eps| about E 1e-3.
  dealii::Tensor<1, 2>
  affine(const dealii::Point<2> &x)
  {
    const double         exx = 1e-3, eyy = -4e-4, gxy = 6e-4, rotation = 1e-3;
    dealii::Tensor<1, 2> u;
    u[0] = exx * x[0] + (gxy / 2 - rotation) * x[1];
    u[1] = (gxy / 2 + rotation) * x[0] + eyy * x[1];
    return u;
  }

  void
  expect_exact(const Patch &patch, const std::string &what)
  {
    EXPECT_GT(patch.n_ghosts, 0u) << what;
    EXPECT_GT(patch.n_layer, 0u) << what;
    EXPECT_LE(patch.error, 1e-10) << what;
    EXPECT_LE(patch.ghost_force, 1e-12) << what;
    std::cout << what << ": patch error " << patch.error << ", ghost force " << patch.ghost_force << " (" << patch.n_fe
              << " FE unknowns, " << patch.n_ghosts << " ghosts, " << patch.n_layer << " layer cells)\n";
  }
} // namespace

// PT-1: uniform meshes, Q1 and Q2
TEST(Splice, AffinePatchTestUniform)
{
  for (const unsigned int n : {32u, 64u})
    {
      Plate plate(n);
      plate.build();
      for (const unsigned int degree : {1u, 2u})
        expect_exact(patch_test(plate, degree, affine, E * 1e-3), std::to_string(n) + "^2, Q" + std::to_string(degree));
    }
}

// PT-2: the FE region distorted (0.3), the PD disc, its ghost band and layer not
TEST(Splice, AffinePatchTestDistortedFeRegion)
{
  Plate        plate(32);
  const double h = 2 * half_width / 32;
  plate.distort_beyond(disc_radius + 3 * h + 3 * h, 0.3);
  plate.build();
  expect_exact(patch_test(plate, 1, affine, E * 1e-3), "distorted FE region, Q1");
}

// PT-3a: hanging nodes in the FE region and the ghost band, more than delta + R from every real particle
TEST(Splice, AffinePatchTestHangingNodesInFeRegion)
{
  Plate plate(32);
  for (const auto &cell : plate.tria.active_cell_iterators())
    if (cell->center()[0] > 0.017)
      cell->set_refine_flag();
  plate.tria.execute_coarsening_and_refinement();
  plate.build();
  for (const unsigned int degree : {1u, 2u})
    expect_exact(patch_test(plate, degree, affine, E * 1e-3), "hanging nodes, Q" + std::to_string(degree));
}

// PT-3b: a level change inside the PD disc, on the interface and just
// outside it. Near a level change the PD rows are not exact for an affine
// field at m = 3 (their families are irregular): that is PD's own error, the
// same with PD everywhere. The coupling must add nothing to it: at every real
// particle the residual K q_exact equals the all-PD one on the same mesh, and
// the FE rows see no force.
TEST(Splice, AffinePatchTestLevelChangeOnInterface)
{
  const double h = 2 * half_width / 32;
  for (const double offset : {-3 * h, 0., 0.5 * h, 2 * h})
    {
      Plate plate(32);
      for (const auto &cell : plate.tria.active_cell_iterators())
        if (cell->center().norm() <= disc_radius + offset)
          cell->set_refine_flag();
      plate.tria.execute_coarsening_and_refinement();
      plate.build();
      // K q_exact of PD everywhere, at the particles
      const std::vector<std::uint8_t> all(plate.tria.n_active_cells(), 1);
      const coupling::SpliceSystem all_pd(plate.tria, plate.particles, plate.family, plate.w, all, 1, {E, 1. / 3, t});
      const auto                   residual = [](const coupling::SpliceSystem &system) {
        dealii::Vector<double> q(system.n_unknowns()), kq(system.n_unknowns());
        for (unsigned int r = 0; r < q.size(); ++r)
          q[r] = affine(system.unknown_point(r))[system.unknown_component(r)];
        system.matrix().vmult(kq, q);
        return kq;
      };
      const auto   pd_residual = residual(all_pd);
      const double scale       = E * 1e-3 * h * t;
      for (const unsigned int degree : {1u, 2u})
        {
          const coupling::SpliceSystem system(plate.tria, plate.particles, plate.family, plate.w, plate.is_pd, degree,
                                              {E, 1. / 3, t});
          const auto                   hybrid_residual = residual(system);
          double                       difference = 0, pd_own = 0;
          for (unsigned int i = 0; i < plate.particles.size(); ++i)
            for (unsigned int k = 0; k < 2; ++k)
              if (const unsigned int r = system.particle_unknown(i, k); r < system.n_unknowns())
                {
                  difference =
                    std::max(difference, std::abs(hybrid_residual[r] - pd_residual[all_pd.particle_unknown(i, k)]));
                  pd_own = std::max(pd_own, std::abs(hybrid_residual[r]));
                }
          const Patch       patch = patch_test(plate, degree, affine, E * 1e-3);
          const std::string what  = "level change at " + std::to_string(offset / h) + " h, Q" + std::to_string(degree);
          EXPECT_GT(system.n_ghosts(), 0u) << what;
          EXPECT_LE(patch.fe_ghost_force, 1e-12) << what;
          EXPECT_LE(difference / scale, 1e-12) << what;
          std::cout << what << ": patch error " << patch.error << ", PD rows' own residual " << pd_own / scale
                    << ", coupling's share " << difference / scale << ", FE rows " << patch.fe_ghost_force << "\n";
        }
    }
}

// PT-4 and PT-5: the whole mesh distorted (0.3), PD disc included. With
// 'tensor' the PD rows of irregular families are not exact for affine fields
// (their third moments), so the patch error is the PD's own; with
// 'tensor+consistent' (m = 4) the third moments of every particle with a
// complete family vanish, to the float precision of the stored bond
// stiffnesses (about 1e-7 relative), and the affine field is reproduced to
// that precision. The FE rows never see a ghost force: the coupling adds none.
TEST(Splice, AffinePatchTestFullyDistortedConsistent)
{
  const auto run = [](const double m, const std::string &correction) {
    Plate plate(32);
    plate.distort_beyond(0, 0.3);
    plate.build(m, false, correction);
    return patch_test(plate, 1, affine, E * 1e-3);
  };
  const Patch tensor = run(3, "tensor"), tensor4 = run(4, "tensor"), consistent = run(4, "tensor+consistent");
  std::cout << "fully distorted, Q1: patch error tensor m = 3 " << tensor.error << ", tensor m = 4 " << tensor4.error
            << ", tensor+consistent m = 4 " << consistent.error << " (ghost force " << consistent.ghost_force
            << "; at the FE rows " << tensor.fe_ghost_force << ", " << consistent.fe_ghost_force << ")\n";
  // PT-5: with 'tensor' at m = 3 the error is the PD rows' own; the FE rows see no ghost force
  EXPECT_LE(tensor.fe_ghost_force, 1e-12);
  EXPECT_LE(consistent.fe_ghost_force, 1e-12);
  EXPECT_GE(tensor4.error, 1e-4);    // the PD rows' own error, so the test can fail
  EXPECT_LE(consistent.error, 1e-8); // float bond stiffnesses: measured 1.4e-9, not 1e-10
  EXPECT_LE(consistent.error, 1e-2 * tensor4.error);
  EXPECT_THROW(run(3, "tensor+consistent"), InputError);
}

// The switching indicator's strain (doc/theory.md §17.8): the largest
// principal strain of an affine field, in every FE cell of a distorted FE
// region, Q1 and Q2; 0 in the PD cells
TEST(Splice, FePrincipalStrainOfAnAffineField)
{
  Plate plate(32);
  plate.distort_beyond(disc_radius + 6 * 2 * half_width / 32, 0.3);
  plate.build();
  const double exx = 1e-3, eyy = -4e-4, exy = 3e-4; // affine()'s strain
  const double e1 = (exx + eyy) / 2 + std::hypot((exx - eyy) / 2, exy);
  for (const unsigned int degree : {1u, 2u})
    {
      const coupling::SpliceSystem system(plate.tria, plate.particles, plate.family, plate.w, plate.is_pd, degree,
                                          {E, 1. / 3, t});
      std::vector<double>          q(system.n_unknowns());
      for (unsigned int r = 0; r < q.size(); ++r)
        q[r] = affine(system.unknown_point(r))[system.unknown_component(r)];
      const auto   largest = system.fe_principal_strain(q);
      double       worst   = 0;
      unsigned int n_fe    = 0;
      for (unsigned int c = 0; c < largest.size(); ++c)
        if (plate.is_pd[c])
          EXPECT_EQ(largest[c], 0.);
        else
          {
            worst = std::max(worst, std::abs(largest[c] - e1) / e1);
            ++n_fe;
          }
      EXPECT_GT(n_fe, 0u);
      EXPECT_LE(worst, 1e-10) << "Q" << degree;
      std::cout << "Q" << degree << ": largest principal strain in " << n_fe << " FE cells within " << worst << " of "
                << e1 << "\n";
    }
}

// PT-6: Q2 reproduces the quadratic pure-bending field (zero body force) on a uniform mesh
TEST(Splice, QuadraticBendingWithQ2)
{
  Plate plate(32);
  plate.build();
  const double kappa   = 0.04;
  const auto   bending = [kappa](const dealii::Point<2> &x) {
    dealii::Tensor<1, 2> u;
    u[0] = kappa * x[0] * x[1];
    u[1] = -kappa * (x[0] * x[0] + x[1] * x[1] / 3) / 2;
    return u;
  };
  const Patch patch = patch_test(plate, 2, bending, E * kappa * half_width);
  EXPECT_LE(patch.error, 1e-10);
  std::cout << "bending, Q2: patch error " << patch.error << "\n";
}

// PT-7: the negative control. The symmetric energy-based ghost coupling has
// ghost forces: the same patch test must fail, by far
TEST(Splice, EnergyCouplingFailsThePatchTest)
{
  Plate plate(32);
  plate.build();
  const Patch patch = patch_test(plate, 1, affine, E * 1e-3, coupling::SpliceSystem::Variant::energy);
  EXPECT_GE(patch.error, 1e-2);
  EXPECT_GE(patch.ghost_force, 1e-2);
  std::cout << "energy coupling: patch error " << patch.error << ", ghost force " << patch.ghost_force << "\n";
}

// PT-8: PD everywhere is the implicit PD solver's system: the same solution
// for a non-affine field held on the particles of the boundary cells
TEST(Splice, AllPdEqualsImplicitSolver)
{
  Plate plate(32);
  plate.build(3, true);
  const coupling::SpliceSystem system(plate.tria, plate.particles, plate.family, plate.w, plate.is_pd, 1,
                                      {E, 1. / 3, t});
  ASSERT_EQ(system.n_fe_unknowns(), 0u);
  ASSERT_EQ(system.n_ghosts(), 0u);
  const unsigned int   n = system.n_unknowns();
  std::vector<uint8_t> held(n, 0);
  std::vector<double>  values(n, 0.), zero(n, 0.);
  solvers::FixedDofs   fixed;
  const double         edge = half_width - 2 * half_width / 32;
  for (unsigned int i = 0; i < plate.particles.size(); ++i)
    {
      const dealii::Point<2> x(plate.particles.position[2 * i], plate.particles.position[2 * i + 1]);
      if (std::max(std::abs(x[0]), std::abs(x[1])) < edge)
        continue;
      for (unsigned int k = 0; k < 2; ++k)
        {
          const unsigned int r = system.particle_unknown(i, k);
          held[r]              = 1;
          values[r]            = 1e-5 * std::sin(40 * x[0] + 10 * k) * std::cos(30 * x[1]);
          fixed.dofs.push_back(2 * i + k);
          fixed.values.push_back(values[r]);
        }
    }
  const auto          u_hybrid = system.particle_displacement(system.solve(zero, held, values));
  std::vector<double> u_pd(2 * plate.particles.size(), 0.);
  solvers::Parameters prm;
  prm.method        = "implicit";
  prm.linear_solver = solvers::LinearSolver::direct;
  prm.tolerance     = 1e-14;
  solvers::ImplicitSolver(plate.particles, plate.family, plate.bonds, prm)
    .solve(std::vector<double>(u_pd.size(), 0.), fixed, false, u_pd, nullptr);
  double difference = 0, size = 0;
  for (std::size_t k = 0; k < u_pd.size(); ++k)
    {
      difference += (u_hybrid[k] - u_pd[k]) * (u_hybrid[k] - u_pd[k]);
      size += u_pd[k] * u_pd[k];
    }
  EXPECT_LE(std::sqrt(difference / size), 1e-12);
  std::cout << "PD everywhere: relative difference " << std::sqrt(difference / size) << "\n";
}
