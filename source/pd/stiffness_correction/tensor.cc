// The tensor correction: per particle, the whole elastic tensor of the continuum.
#include <pdfe/base/parallel.h>
#include <pdfe/pd/distributed.h>
#include <pdfe/pd/stiffness_correction.h>

// 5x5 matrices gain nothing from SIMD, and Eigen's AVX-512 code trips GCC 12's
// false -Wmaybe-uninitialized (GCC bug 105593) under -march=native
#define EIGEN_DONT_VECTORIZE
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

namespace pdfe::pd
{
  namespace
  {
    using Matrix5 = Eigen::Matrix<double, 5, 5>;
    using Vector5 = Eigen::Matrix<double, 5, 1>;

    /**
     * The minimum-norm least-squares solution of the symmetric positive
     * semi-definite system A x = b: the eigen-decomposition of A, with the
     * eigenvalues below 1e-10 of the largest treated as zero.
     */
    Vector5
    pseudo_inverse_solve(const Matrix5 &a, const Vector5 &b)
    {
      const Eigen::SelfAdjointEigenSolver<Matrix5> eigen(a);
      const Vector5                               &lambda  = eigen.eigenvalues();
      const double                                 largest = lambda.cwiseAbs().maxCoeff();
      Vector5                                      x       = Vector5::Zero();
      for (int p = 0; p < 5; ++p)
        if (lambda[p] > 1e-10 * largest)
          x += eigen.eigenvectors().col(p) * (eigen.eigenvectors().col(p).dot(b) / lambda[p]);
      return x;
    }

    /// 1, cos 2t, sin 2t, cos 4t, sin 4t of the bond direction (c, s) = (cos t, sin t).
    std::array<double, 5>
    harmonics(const double c, const double s)
    {
      const double c2 = c * c - s * s, s2 = 2 * c * s;
      return {1., c2, s2, c2 * c2 - s2 * s2, 2 * s2 * c2};
    }

    /**
     * The linearised energy of particle i under a uniform strain eps is
     * 1/4 sum_j w_j (n_j . eps . n_j)^2, w_j = stiffness_ij |xi_ij|^2, so its
     * elastic tensor is fixed by the angular moments of w: the continuum
     * (plane stress, nu = 1/3) has sum_j w_j = 6 E and no harmonics of order
     * 2 and 4. Each particle gets the factor f_i(theta) = a0 + a1 cos 2theta +
     * b1 sin 2theta + a2 cos 4theta + b2 sin 4theta that gives its family
     * exactly these moments (least squares where the family cannot resolve
     * them, e.g. four bonds); a bond takes (f_i + f_j)/2. Where the fit would
     * take a bond below 1/4 or above 4 times the scalar factor 6 E / sum w, it
     * is blended toward that scalar factor, so that every bond stays stiff and
     * no nearly weightless bond is made to carry the correction.
     */
    class Tensor : public StiffnessCorrection
    {
    public:
      std::vector<double>
      bond_factors(const Particles &particles, const Family &family, const double youngs_modulus, const Bonds &bonds,
                   CorrectionReport &report, const Halo *halo) const override
      {
        // softest and stiffest bond factor, relative to the scalar factor
        constexpr double                   floor = 0.25, cap = 4;
        const double                       target = 6 * youngs_modulus;
        const unsigned int                 n      = family.n_particles(); // rows; then the ghosts, if any
        const auto                        &x      = particles.position;
        std::vector<std::array<double, 5>> coefficients(particles.size());
        std::vector<std::uint8_t>          limited(n, 0);

        parallel::for_each_range(n, [&](const std::size_t begin, const std::size_t end) {
          for (std::size_t i = begin; i < end; ++i)
            {
              Matrix5 gram = Matrix5::Zero();
              for (std::size_t b = family.offsets[i]; b < family.offsets[i + 1]; ++b)
                {
                  const unsigned int j = family.neighbours[b];
                  const double       l = reference_length(x, static_cast<unsigned int>(i), j);
                  const auto         h = harmonics((x[2 * j] - x[2 * i]) / l, (x[2 * j + 1] - x[2 * i + 1]) / l);
                  const double       w = bonds.stiffness[b] * l * l;
                  for (unsigned int p = 0; p < 5; ++p)
                    for (unsigned int q = 0; q < 5; ++q)
                      gram(p, q) += w * h[p] * h[q];
                }
              auto &a = coefficients[i];
              a.fill(0.);
              if (!(gram(0, 0) > 0))
                {
                  a[0] = 1; // no force-carrying bond: nothing to correct
                  continue;
                }
              const double scalar = target / gram(0, 0);
              // least squares, so that a family that cannot resolve the
              // harmonics (four bonds at right angles) gets what it can
              const Vector5 fit = pseudo_inverse_solve(gram, Vector5(target, 0, 0, 0, 0));
              // the softest and stiffest bond of the fit; blend toward the
              // scalar factor where they leave [floor, cap] x scalar
              double softest = scalar, stiffest = scalar;
              for (std::size_t b = family.offsets[i]; b < family.offsets[i + 1]; ++b)
                if (bonds.stiffness[b] > 0)
                  {
                    const unsigned int j = family.neighbours[b];
                    const double       l = reference_length(x, static_cast<unsigned int>(i), j);
                    const auto         h = harmonics((x[2 * j] - x[2 * i]) / l, (x[2 * j + 1] - x[2 * i + 1]) / l);
                    double             f = 0;
                    for (unsigned int p = 0; p < 5; ++p)
                      f += fit[p] * h[p];
                    softest  = std::min(softest, f);
                    stiffest = std::max(stiffest, f);
                  }
              double blend = 1;
              if (softest < floor * scalar)
                blend = std::min(blend, (1 - floor) * scalar / (scalar - softest));
              if (stiffest > cap * scalar)
                blend = std::min(blend, (cap - 1) * scalar / (stiffest - scalar));
              limited[i] = blend < 1;
              for (unsigned int p = 0; p < 5; ++p)
                a[p] = blend * fit[p] + (p == 0 ? (1 - blend) * scalar : 0.);
            }
        });
        report.n_limited = std::count(limited.begin(), limited.end(), 1);
        if (halo != nullptr)
          {
            std::vector<double> flat(5 * coefficients.size());
            for (std::size_t i = 0; i < n; ++i)
              std::copy(coefficients[i].begin(), coefficients[i].end(), flat.begin() + 5 * i);
            halo->update_ghosts(flat, 5);
            for (std::size_t i = n; i < coefficients.size(); ++i)
              std::copy(flat.begin() + 5 * i, flat.begin() + 5 * i + 5, coefficients[i].begin());
          }

        std::vector<double> factor(family.n_entries());
        parallel::for_each_range(n, [&](const std::size_t begin, const std::size_t end) {
          for (std::size_t i = begin; i < end; ++i)
            for (std::size_t b = family.offsets[i]; b < family.offsets[i + 1]; ++b)
              {
                const unsigned int j = family.neighbours[b];
                const double       l = reference_length(x, static_cast<unsigned int>(i), j);
                // even harmonics: the same for the bond seen from j
                const auto h = harmonics((x[2 * j] - x[2 * i]) / l, (x[2 * j + 1] - x[2 * i + 1]) / l);
                double     f = 0;
                for (unsigned int p = 0; p < 5; ++p)
                  f += (coefficients[i][p] + coefficients[j][p]) / 2 * h[p];
                factor[b] = f;
              }
        });
        return factor;
      }
    };
  } // namespace

  PDFE_REGISTER(StiffnessCorrectionRegistry, Tensor, "tensor",
                "per particle, the whole elastic tensor (also nu = 1/3 on structured meshes)")
} // namespace pdfe::pd
