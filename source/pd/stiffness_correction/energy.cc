// The energy correction of Madenci & Oterkus (doc/theory.md §2).
#include <pdfe/base/parallel.h>
#include <pdfe/pd/distributed.h>
#include <pdfe/pd/stiffness_correction.h>

#include <array>
#include <cmath>

namespace pdfe::pd
{
  namespace
  {
    /**
     * With the uniform strains eps_xx = 1e-3 and eps_yy = 1e-3 applied
     * separately, g_i^a = W_cont / W_i^a, W_cont = E eps^2 / (2 (1 - nu^2)),
     * nu = 1/3; a bond is scaled by [cos^2/G_x^2 + sin^2/G_y^2]^(-1/2),
     * G_a = (g_i^a + g_j^a)/2.
     */
    class Energy : public StiffnessCorrection
    {
    public:
      std::vector<double>
      bond_factors(const Particles &particles, const Family &family, const double youngs_modulus, const Bonds &bonds,
                   CorrectionReport &, const Halo *halo) const override
      {
        constexpr double                   strain      = 1e-3;
        constexpr double                   nu          = 1. / 3.;
        const double                       w_continuum = youngs_modulus * strain * strain / (2 * (1 - nu * nu));
        const unsigned int                 n           = family.n_particles(); // rows; then the ghosts, if any
        const unsigned int                 n_local     = particles.size();
        std::array<std::vector<double>, 2> g;
        for (unsigned int a = 0; a < 2; ++a)
          {
            std::vector<double> u(2 * n_local, 0.);
            for (unsigned int i = 0; i < n_local; ++i)
              u[2 * i + a] = strain * particles.position[2 * i + a];
            const auto w = energy_density(particles, family, bonds, u);
            g[a].resize(n_local);
            for (unsigned int i = 0; i < n; ++i)
              g[a][i] = w[i] > 0 ? w_continuum / w[i] : 1.;
            if (halo != nullptr)
              halo->update_ghosts(g[a]);
          }

        std::vector<double> factor(family.n_entries());
        const auto         &x = particles.position;
        parallel::for_each_range(n, [&](const std::size_t begin, const std::size_t end) {
          for (std::size_t i = begin; i < end; ++i)
            for (std::size_t b = family.offsets[i]; b < family.offsets[i + 1]; ++b)
              {
                const unsigned int j     = family.neighbours[b];
                const double       gx    = (g[0][i] + g[0][j]) / 2;
                const double       gy    = (g[1][i] + g[1][j]) / 2;
                const double       l     = reference_length(x, static_cast<unsigned int>(i), j);
                const double       cos_t = (x[2 * j] - x[2 * i]) / l;
                const double       sin_t = (x[2 * j + 1] - x[2 * i + 1]) / l;
                factor[b]                = 1 / std::sqrt(cos_t * cos_t / (gx * gx) + sin_t * sin_t / (gy * gy));
              }
        });
        return factor;
      }
    };
  } // namespace

  PDFE_REGISTER(StiffnessCorrectionRegistry, Energy, "energy", "Madenci & Oterkus, exact under eps_xx and eps_yy")
} // namespace pdfe::pd
