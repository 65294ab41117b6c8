#include <pdfe/base/exceptions.h>
#include <pdfe/base/parallel.h>
#include <pdfe/pd/bonds.h>

#include <cmath>

namespace pdfe::pd
{
  Bonds
  make_bonds(const Particles &particles, const Family &family, const Micromodulus &micromodulus,
             const PartialVolume partial_volume)
  {
    const std::size_t n_entries = family.n_entries();
    const double      delta     = family.horizon;
    const auto       &x         = particles.position;
    Bonds             bonds;
    bonds.stiffness.resize(n_entries);
    bonds.intact.assign(n_entries, 1);

    parallel::for_each_range(family.n_particles(), [&](const std::size_t begin, const std::size_t end) {
      for (std::size_t i = begin; i < end; ++i)
        for (std::size_t b = family.offsets[i]; b < family.offsets[i + 1]; ++b)
          {
            const unsigned int j       = family.neighbours[b];
            const double       xi      = reference_length(x, static_cast<unsigned int>(i), j);
            const double       beta_ij = partial_volume_factor(xi, delta, particles.radius[j]);
            const double       beta    = partial_volume == PartialVolume::paper ?
                                           beta_ij :
                                           (beta_ij + partial_volume_factor(xi, delta, particles.radius[i])) / 2;
            bonds.stiffness[b]         = static_cast<float>(micromodulus(xi) * beta * particles.volume[j] / xi);
          }
    });
    return bonds;
  }

  std::vector<double>
  energy_density(const Particles &particles, const Family &family, const Bonds &bonds,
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
              const unsigned int j  = family.neighbours[b];
              const double       y0 = x[2 * j] + u[2 * j] - x[2 * i] - u[2 * i];
              const double       y1 = x[2 * j + 1] + u[2 * j + 1] - x[2 * i + 1] - u[2 * i + 1];
              const double       e  = std::hypot(y0, y1) - reference_length(x, static_cast<unsigned int>(i), j);
              sum += bonds.stiffness[b] * e * e;
            }
          w[i] = sum / 4;
        }
    });
    return w;
  }

  std::vector<double>
  damage(const Particles &particles, const Family &family, const Bonds &bonds)
  {
    std::vector<double> d(family.n_particles());
    for (unsigned int i = 0; i < d.size(); ++i)
      {
        double intact = 0, total = 0;
        for (std::size_t b = family.offsets[i]; b < family.offsets[i + 1]; ++b)
          {
            double left = bonds.intact[b];
            if (!bonds.kappa.empty() && bonds.undamaged_stiffness[b] > 0)
              left = static_cast<double>(bonds.stiffness[b]) / bonds.undamaged_stiffness[b];
            const double weight = damage_weight(particles, family, i, b);
            total += weight;
            intact += left * weight;
          }
        // a particle without family members (the FE cell of an adaptive
        // hybrid coarser than the horizon) has no bond to lose: D = 0
        d[i] = total > 0 ? 1 - intact / total : 0.;
      }
    return d;
  }

  std::vector<unsigned int>
  particles_without_shear_stiffness(const Particles &particles, const Family &family, const Bonds &bonds)
  {
    const auto               &x = particles.position;
    std::vector<unsigned int> singular;
    for (unsigned int i = 0; i < family.n_particles(); ++i)
      {
        // the Voigt (xx, yy, xy) elastic tensor of the particle's bonds
        double c[3][3] = {};
        for (std::size_t b = family.offsets[i]; b < family.offsets[i + 1]; ++b)
          {
            const unsigned int j = family.neighbours[b];
            const double       l = reference_length(x, i, j);
            const double n[3] = {std::pow((x[2 * j] - x[2 * i]) / l, 2), std::pow((x[2 * j + 1] - x[2 * i + 1]) / l, 2),
                                 (x[2 * j] - x[2 * i]) * (x[2 * j + 1] - x[2 * i + 1]) / (l * l)};
            const double w    = bonds.stiffness[b] * l * l;
            for (unsigned int p = 0; p < 3; ++p)
              for (unsigned int q = 0; q < 3; ++q)
                c[p][q] += w * n[p] * n[q];
          }
        const double trace = c[0][0] + c[1][1] + c[2][2];
        const double det   = c[0][0] * (c[1][1] * c[2][2] - c[1][2] * c[2][1]) -
                           c[0][1] * (c[1][0] * c[2][2] - c[1][2] * c[2][0]) +
                           c[0][2] * (c[1][0] * c[2][1] - c[1][1] * c[2][0]);
        if (!(det > 1e-9 * std::pow(trace / 3, 3)))
          singular.push_back(i);
      }
    return singular;
  }

  std::vector<unsigned int>
  particles_without_bonds(const Family &family, const Bonds &bonds)
  {
    std::vector<unsigned int> lonely;
    for (unsigned int i = 0; i < family.n_particles(); ++i)
      {
        bool bonded = false;
        for (std::size_t b = family.offsets[i]; b < family.offsets[i + 1] && !bonded; ++b)
          bonded = bonds.stiffness[b] > 0;
        if (!bonded)
          lonely.push_back(i);
      }
    return lonely;
  }
} // namespace pdfe::pd
