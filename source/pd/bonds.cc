#include <pdfe/base/exceptions.h>
#include <pdfe/base/parallel.h>
#include <pdfe/pd/bonds.h>

#include <cmath>

namespace pdfe::pd
{
  std::string
  partial_volume_names()
  {
    return "paper|symmetric";
  }

  std::string
  name(const PartialVolume kind)
  {
    return kind == PartialVolume::paper ? "paper" : "symmetric";
  }

  PartialVolume
  partial_volume_kind(const std::string &name)
  {
    if (name == "paper")
      return PartialVolume::paper;
    if (name == "symmetric")
      return PartialVolume::symmetric;
    throw InputError("unknown partial volume '" + name + "' (known: " +
                     partial_volume_names() + ")");
  }

  Bonds
  make_bonds(const Particles     &particles,
             const Family        &family,
             const Micromodulus  &micromodulus,
             const PartialVolume  partial_volume)
  {
    const std::size_t   n_entries = family.n_entries();
    const double        delta     = family.horizon;
    const auto         &x         = particles.position;
    Bonds               bonds;
    bonds.length.resize(n_entries);
    bonds.stiffness.resize(n_entries);
    bonds.damage_weight.resize(n_entries);
    bonds.intact.assign(n_entries, 1);

    parallel::for_each_range(family.n_particles(), [&](const std::size_t begin,
                                                       const std::size_t end) {
      for (std::size_t i = begin; i < end; ++i)
        for (std::size_t b = family.offsets[i]; b < family.offsets[i + 1]; ++b)
          {
            const unsigned int j  = family.neighbours[b];
            const double       xi = std::hypot(x[2 * j] - x[2 * i],
                                         x[2 * j + 1] - x[2 * i + 1]);
            const double beta_ij =
              partial_volume_factor(xi, delta, particles.radius[j]);
            const double beta =
              partial_volume == PartialVolume::paper ?
                beta_ij :
                (beta_ij + partial_volume_factor(xi, delta, particles.radius[i])) / 2;
            bonds.length[b]        = xi;
            bonds.damage_weight[b] = beta_ij * particles.volume[j];
            bonds.stiffness[b] = micromodulus(xi) * beta * particles.volume[j] / xi;
          }
    });
    return bonds;
  }

  std::vector<double>
  energy_density(const Particles           &particles,
                 const Family              &family,
                 const Bonds               &bonds,
                 const std::vector<double> &displacement)
  {
    const auto         &x = particles.position;
    const auto         &u = displacement;
    std::vector<double> w(family.n_particles());
    parallel::for_each_range(w.size(), [&](const std::size_t begin, const std::size_t end) {
      for (std::size_t i = begin; i < end; ++i)
        {
          double sum = 0;
          for (std::size_t b = family.offsets[i]; b < family.offsets[i + 1]; ++b)
            {
              const unsigned int j = family.neighbours[b];
              const double y0 = x[2 * j] + u[2 * j] - x[2 * i] - u[2 * i];
              const double y1 = x[2 * j + 1] + u[2 * j + 1] - x[2 * i + 1] - u[2 * i + 1];
              const double e  = std::hypot(y0, y1) - bonds.length[b];
              sum += bonds.intact[b] * bonds.stiffness[b] * e * e;
            }
          w[i] = sum / 4;
        }
    });
    return w;
  }

  std::vector<double>
  apply_energy_correction(const Particles &particles,
                          const Family    &family,
                          const double     youngs_modulus,
                          Bonds           &bonds)
  {
    constexpr double    strain = 1e-3;
    constexpr double    nu     = 1. / 3.;
    const double        w_continuum = youngs_modulus * strain * strain / (2 * (1 - nu * nu));
    const unsigned int  n           = particles.size();
    std::array<std::vector<double>, 2> g;
    for (unsigned int a = 0; a < 2; ++a)
      {
        std::vector<double> u(2 * n, 0.);
        for (unsigned int i = 0; i < n; ++i)
          u[2 * i + a] = strain * particles.position[2 * i + a];
        const auto w = energy_density(particles, family, bonds, u);
        g[a].resize(n);
        for (unsigned int i = 0; i < n; ++i)
          g[a][i] = w[i] > 0 ? w_continuum / w[i] : 1.;
      }

    std::vector<double> factor(family.n_entries());
    const auto         &x = particles.position;
    parallel::for_each_range(n, [&](const std::size_t begin, const std::size_t end) {
      for (std::size_t i = begin; i < end; ++i)
        for (std::size_t b = family.offsets[i]; b < family.offsets[i + 1]; ++b)
          {
            const unsigned int j  = family.neighbours[b];
            const double       gx = (g[0][i] + g[0][j]) / 2;
            const double       gy = (g[1][i] + g[1][j]) / 2;
            const double cos_t = (x[2 * j] - x[2 * i]) / bonds.length[b];
            const double sin_t = (x[2 * j + 1] - x[2 * i + 1]) / bonds.length[b];
            factor[b] = 1 / std::sqrt(cos_t * cos_t / (gx * gx) + sin_t * sin_t / (gy * gy));
            bonds.stiffness[b] *= factor[b];
          }
    });
    return factor;
  }

  std::vector<double>
  damage(const Family &family, const Bonds &bonds)
  {
    std::vector<double> d(family.n_particles());
    for (unsigned int i = 0; i < d.size(); ++i)
      {
        double intact = 0, total = 0;
        for (std::size_t b = family.offsets[i]; b < family.offsets[i + 1]; ++b)
          {
            total += bonds.damage_weight[b];
            intact += bonds.intact[b] * bonds.damage_weight[b];
          }
        // a particle without any bond has lost all its neighbours: D = 1
        d[i] = total > 0 ? 1 - intact / total : 1.;
      }
    return d;
  }

  std::vector<unsigned int>
  particles_without_bonds(const Family &family, const Bonds &bonds)
  {
    std::vector<unsigned int> lonely;
    for (unsigned int i = 0; i < family.n_particles(); ++i)
      {
        bool bonded = false;
        for (std::size_t b = family.offsets[i]; b < family.offsets[i + 1] && !bonded; ++b)
          bonded = bonds.intact[b] && bonds.stiffness[b] > 0;
        if (!bonded)
          lonely.push_back(i);
      }
    return lonely;
  }
} // namespace pdfe::pd
