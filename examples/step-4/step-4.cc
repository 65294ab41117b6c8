/*
 * step-4: a micromodulus of your own, registered in one file and used from
 * a scene file (examples/step-4/README.md).
 *
 * The conical kernel c(xi) = c0 (1 - xi / delta) for xi < delta. Its two
 * constants follow from two integrals over the horizon (doc/theory.md §2,
 * §3): the PD energy density under an isotropic strain eps,
 *   W_PD = 1/4 eps^2 t int_0^delta c(xi) xi 2 pi xi dxi = (pi / 24) c0 t delta^3 eps^2,
 * equals the plane-stress continuum's W = E / (1 - nu) eps^2 = 3/2 E eps^2
 * (nu = 1/3) when c0 = 36 E / (pi t delta^3); and the energy of the bonds
 * that cross a unit crack,
 *   G0 = s0^2 t int_0^delta c(xi) xi^3 dxi = (9 / (5 pi)) E delta s0^2,
 * gives the critical stretch s0 from the fracture energy G0.
 *
 * The program checks both against the library's discrete sums: W_PD / W of
 * an interior particle of a uniform grid (which tends to the closed form, 1,
 * as the horizon holds more particles) and the integral of G0 over the crack.
 * Then it runs the scene step-4.prm, B1's plate with a hole with
 * `Micromodulus = conical`, through pdfe's Simulator, as `pdfe step-4.prm`
 * would, with the FE reference beside it.
 */
#include <pdfe/base/registry.h>
#include <pdfe/pd/bonds.h>
#include <pdfe/pd/family.h>
#include <pdfe/pd/micromodulus.h>
#include <pdfe/pd/particles.h>
#include <pdfe/scene/scene.h>
#include <pdfe/simulator/simulator.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/tria.h>

#include <cmath>
#include <iostream>

namespace
{
  // The kernel: this class and the one line that registers it are all that a
  // new micromodulus takes. The scene entry Peridynamics/Micromodulus then
  // accepts its name, and --print-parameters lists it with its description.
  class Conical : public pdfe::pd::MicromodulusKernel
  {
  public:
    double
    shape(const double r) const override
    {
      return r < 1 ? 1 - r : 0.;
    }

    double
    c0_coefficient() const override
    {
      return 36. / M_PI;
    }

    double
    g0_coefficient(const bool) const override
    {
      return 9. / (5 * M_PI);
    }
  };
} // namespace

PDFE_REGISTER(pdfe::pd::MicromodulusRegistry, Conical, "conical",
              "c0 (1 - xi/delta), c0 = 36 E / (pi t delta^3) (examples/step-4)")

namespace
{
  constexpr double E = 30e9, t = 1e-3;

  /// W_PD / W of the centre particle of a uniform 31 x 31 grid of spacing h under the isotropic strain eps.
  double
  energy_ratio(const std::string &kernel, const double m)
  {
    const double             h = 1e-3, eps = 1e-6;
    dealii::Triangulation<2> grid;
    dealii::GridGenerator::subdivided_hyper_rectangle(grid, {31, 31}, dealii::Point<2>(0, 0),
                                                      dealii::Point<2>(31 * h, 31 * h));
    const pdfe::pd::Particles    particles = pdfe::pd::make_particles(grid, t);
    const double                 delta     = m * particles.reference_spacing();
    const pdfe::pd::Family       family    = pdfe::pd::build_family(particles, delta);
    const pdfe::pd::Micromodulus c(kernel, E, t, delta);
    const pdfe::pd::Bonds        bonds = pdfe::pd::make_bonds(particles, family, c, pdfe::pd::PartialVolume::paper);
    std::vector<double>          u(2 * particles.size());
    unsigned int                 centre = 0;
    for (unsigned int i = 0; i < particles.size(); ++i)
      {
        u[2 * i]     = eps * particles.position[2 * i];
        u[2 * i + 1] = eps * particles.position[2 * i + 1];
        if (std::hypot(particles.position[2 * i] - 15.5 * h, particles.position[2 * i + 1] - 15.5 * h) < h / 2)
          centre = i;
      }
    return pdfe::pd::energy_density(particles, family, bonds, u)[centre] / (1.5 * E * eps * eps);
  }

  /// G0 of the critical stretch s0: the energy of the bonds across a unit crack, by Gauss quadrature.
  double
  fracture_energy(const pdfe::pd::Micromodulus &c, const double delta, const double s0)
  {
    const dealii::QGauss<1> q(40);
    double                  g = 0;
    for (unsigned int a = 0; a < q.size(); ++a) // z: the distance of the bond's start from the crack
      for (unsigned int b = 0; b < q.size(); ++b)
        {
          const double z = delta * q.point(a)[0], w = q.point(b)[0];
          const double xi = z + (delta - z) * w * w; // z .. delta, graded towards z
          g +=
            q.weight(a) * delta * q.weight(b) * 2 * (delta - z) * w * c(xi) * s0 * s0 * xi / 2 * xi * std::acos(z / xi);
        }
    return 2 * t * g;
  }
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  try
    {
      std::cout << "W_PD / W under isotropic strain, centre of a uniform grid (closed form: 1)\n";
      bool ok = true;
      for (const double m : {3., 5., 8.})
        {
          const double conical = energy_ratio("conical", m), huang = energy_ratio("huang", m);
          std::cout << "  m = " << m << ": conical " << conical << ", huang " << huang << "\n";
          if (m == 8. && std::abs(conical - 1) > 0.02)
            ok = false;
        }
      const double                 delta = 1.5e-3, G0 = 110;
      const pdfe::pd::Micromodulus c("conical", E, t, delta);
      const double                 s0 = c.critical_stretch(G0);
      const double                 g  = fracture_energy(c, delta, s0);
      std::cout << "critical stretch s0 = " << s0 << " for G0 = " << G0 << " J/m^2; integrated back: G0 = " << g
                << " J/m^2\n";
      if (std::abs(g - G0) > 1e-6 * G0)
        ok = false;

      const std::string          scene_file = argc > 1 ? argv[1] : "step-4.prm";
      const pdfe::scene::Scene   scene      = pdfe::scene::read_scene(scene_file, {}, "");
      pdfe::simulator::Simulator simulator(scene, MPI_COMM_WORLD, std::cout, std::cerr);
      const int                  status = simulator.run();
      return status != 0 ? status : ok ? 0 : 1;
    }
  catch (const std::exception &e)
    {
      std::cerr << "step-4: " << e.what() << std::endl;
      return 2;
    }
}
