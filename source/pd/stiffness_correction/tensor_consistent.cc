// The tensor correction, then symmetric bond weights without third moments
// (doc/theory.md §10.1): PD rows that are exact for affine fields on any mesh.
#include <pdfe/base/exceptions.h>
#include <pdfe/pd/stiffness_correction.h>

#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/sparse_direct.h>
#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/sparsity_pattern.h>
#include <deal.II/lac/vector.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>

namespace pdfe::pd
{
  namespace
  {
    /// |xi| (e_x^3, e_x^2 e_y, e_x e_y^2, e_y^3) of the bond xi = x_j - x_i.
    std::array<double, 4>
    third_moment(const double dx, const double dy)
    {
      const double l = std::hypot(dx, dy), ex = dx / l, ey = dy / l;
      return {l * ex * ex * ex, l * ex * ex * ey, l * ex * ey * ey, l * ey * ey * ey};
    }

    /**
     * After the tensor correction (weights w0), the symmetric weights w
     * closest to w0 in sum_b (w_b - w0_b)^2 / w0_b whose third moments
     * T_i = sum_j w_ij M_ij vanish at every bulk particle i. A bond of
     * particles i, j gets w0 (1 - (l_i - l_j) . M_ij), with the multipliers
     * l (4 per bulk particle, 0 elsewhere) from the block weighted graph
     * Laplacian sum_j w0 M M^T (l_i - l_j) = T_i(w0). A particle is bulk when
     * its family is complete: the volume-weighted first moment of its family
     * is below a tenth of sum V_j |xi| (a free surface or the mesh's edge
     * within the horizon leaves it near a half). Needs m >= 4: at m = 3 such
     * weights go negative.
     */
    class TensorConsistent : public StiffnessCorrection
    {
    public:
      std::vector<double>
      bond_factors(const Particles &particles, const Family &family, const double youngs_modulus, const Bonds &bonds,
                   CorrectionReport &report, const Halo *halo) const override
      {
        if (halo != nullptr)
          throw InputError("Peridynamics/Stiffness correction = tensor+consistent: its bond weights solve one "
                           "system over all particles, which pdfe does not distribute yet; use 'tensor' on "
                           "several MPI ranks");
        const double m = family.horizon / particles.reference_spacing();
        if (m < 4 - 1e-9)
          {
            std::ostringstream message;
            message << "Peridynamics/Stiffness correction = tensor+consistent needs a horizon factor m >= 4 (here " << m
                    << "): at m = 3 the consistent bond weights are negative; use 'tensor'";
            throw InputError(message.str());
          }
        std::vector<double> factor =
          StiffnessCorrectionRegistry::create("tensor")->bond_factors(particles, family, youngs_modulus, bonds, report,
                                                                      nullptr);
        const unsigned int n = particles.size();
        const auto        &x = particles.position;
        const auto        &v = particles.volume;
        // the reverse entry of every entry (rows are sorted)
        std::vector<std::size_t> reverse(family.n_entries());
        for (unsigned int i = 0; i < n; ++i)
          for (std::size_t b = family.offsets[i]; b < family.offsets[i + 1]; ++b)
            {
              const unsigned int j     = family.neighbours[b];
              const auto         first = family.neighbours.begin() + static_cast<std::ptrdiff_t>(family.offsets[j]);
              const auto         last  = family.neighbours.begin() + static_cast<std::ptrdiff_t>(family.offsets[j + 1]);
              reverse[b] = static_cast<std::size_t>(std::lower_bound(first, last, i) - family.neighbours.begin());
            }
        // w0: the pair weight the PD rows use, (V_i s_ij + V_j s_ji) / 2, after the tensor factors
        std::vector<double> w0(family.n_entries());
        for (unsigned int i = 0; i < n; ++i)
          for (std::size_t b = family.offsets[i]; b < family.offsets[i + 1]; ++b)
            {
              const unsigned int j = family.neighbours[b];
              w0[b]                = (v[i] * bonds.stiffness[b] + v[j] * bonds.stiffness[reverse[b]]) / 2 * factor[b];
            }
        // the bulk particles, numbered
        constexpr unsigned int    none = static_cast<unsigned int>(-1);
        std::vector<unsigned int> bulk(n, none);
        unsigned int              n_bulk = 0;
        for (unsigned int i = 0; i < n; ++i)
          {
            double first[2] = {0, 0}, total = 0;
            for (std::size_t b = family.offsets[i]; b < family.offsets[i + 1]; ++b)
              if (bonds.stiffness[b] > 0)
                {
                  const unsigned int j  = family.neighbours[b];
                  const double       dx = x[2 * j] - x[2 * i], dy = x[2 * j + 1] - x[2 * i + 1];
                  first[0] += v[j] * dx, first[1] += v[j] * dy;
                  total += v[j] * std::hypot(dx, dy);
                }
            if (total > 0 && std::hypot(first[0], first[1]) < 0.1 * total)
              bulk[i] = n_bulk++;
          }
        if (n_bulk == 0)
          return factor;

        // the block Laplacian and T_i(w0)
        dealii::DynamicSparsityPattern dsp(4 * n_bulk, 4 * n_bulk);
        for (unsigned int i = 0; i < n; ++i)
          if (bulk[i] != none)
            for (std::size_t b = family.offsets[i]; b <= family.offsets[i + 1]; ++b)
              {
                const unsigned int j = b < family.offsets[i + 1] ? family.neighbours[b] : i;
                if (bulk[j] != none)
                  for (unsigned int p = 0; p < 4; ++p)
                    for (unsigned int q = 0; q < 4; ++q)
                      dsp.add(4 * bulk[i] + p, 4 * bulk[j] + q);
              }
        dealii::SparsityPattern pattern;
        pattern.copy_from(dsp);
        dealii::SparseMatrix<double> laplacian(pattern);
        dealii::Vector<double>       moments(4 * n_bulk);
        for (unsigned int i = 0; i < n; ++i)
          if (bulk[i] != none)
            for (std::size_t b = family.offsets[i]; b < family.offsets[i + 1]; ++b)
              if (w0[b] > 0)
                {
                  const unsigned int j = family.neighbours[b];
                  const auto         M = third_moment(x[2 * j] - x[2 * i], x[2 * j + 1] - x[2 * i + 1]);
                  const unsigned int r = 4 * bulk[i];
                  for (unsigned int p = 0; p < 4; ++p)
                    {
                      moments[r + p] += w0[b] * M[p];
                      for (unsigned int q = 0; q < 4; ++q)
                        {
                          laplacian.add(r + p, r + q, w0[b] * M[p] * M[q]);
                          if (bulk[j] != none)
                            laplacian.add(r + p, 4 * bulk[j] + q, -w0[b] * M[p] * M[q]);
                        }
                    }
                }
        dealii::SparseDirectUMFPACK solver;
        solver.initialize(laplacian);
        solver.solve(moments); // now the multipliers

        // the factors, the same for both entries of a bond
        for (unsigned int i = 0; i < n; ++i)
          for (std::size_t b = family.offsets[i]; b < family.offsets[i + 1]; ++b)
            if (w0[b] > 0)
              {
                const unsigned int j      = family.neighbours[b];
                const auto         M      = third_moment(x[2 * j] - x[2 * i], x[2 * j + 1] - x[2 * i + 1]);
                double             change = 0;
                for (unsigned int p = 0; p < 4; ++p)
                  change += ((bulk[i] != none ? moments[4 * bulk[i] + p] : 0.) -
                             (bulk[j] != none ? moments[4 * bulk[j] + p] : 0.)) *
                            M[p];
                const double consistent = 1 - change;
                if (!(consistent >= 0.25))
                  {
                    std::ostringstream message;
                    message << "Peridynamics/Stiffness correction = tensor+consistent: the bond of the particles at ("
                            << x[2 * i] << ", " << x[2 * i + 1] << ") and (" << x[2 * j] << ", " << x[2 * j + 1]
                            << ") would keep " << consistent
                            << " of its tensor-corrected stiffness, less than 0.25 (the mesh is too irregular for "
                               "this horizon: a larger horizon factor, or 'tensor')";
                    throw InputError(message.str());
                  }
                factor[b] *= consistent;
              }
        return factor;
      }
    };
  } // namespace

  PDFE_REGISTER(StiffnessCorrectionRegistry, TensorConsistent, "tensor+consistent",
                "tensor, then symmetric bond weights without third moments at the particles with a complete "
                "family: affine fields exact on any mesh (horizon factor m >= 4)")
} // namespace pdfe::pd
