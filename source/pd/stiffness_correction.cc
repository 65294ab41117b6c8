#include <pdfe/base/exceptions.h>
#include <pdfe/base/parallel.h>
#include <pdfe/pd/stiffness_correction.h>

// 5x5 matrices gain nothing from SIMD, and Eigen's AVX-512 code trips GCC 12's
// false -Wmaybe-uninitialized (GCC bug 105593) under -march=native
#define EIGEN_DONT_VECTORIZE
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <array>
#include <cmath>

namespace pdfe::pd
{
  namespace
  {
    constexpr const char *names[] = {"none", "energy", "tensor"};

    /// The bond factors of the energy method (Madenci & Oterkus).
    std::vector<double>
    energy_factors(const Particles &particles,
                   const Family    &family,
                   const double     youngs_modulus,
                   const Bonds     &bonds)
    {
      constexpr double   strain      = 1e-3;
      constexpr double   nu          = 1. / 3.;
      const double       w_continuum = youngs_modulus * strain * strain / (2 * (1 - nu * nu));
      const unsigned int n           = particles.size();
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
              const unsigned int j     = family.neighbours[b];
              const double       gx    = (g[0][i] + g[0][j]) / 2;
              const double       gy    = (g[1][i] + g[1][j]) / 2;
              const double       cos_t = (x[2 * j] - x[2 * i]) / bonds.length[b];
              const double       sin_t = (x[2 * j + 1] - x[2 * i + 1]) / bonds.length[b];
              factor[b] = 1 / std::sqrt(cos_t * cos_t / (gx * gx) + sin_t * sin_t / (gy * gy));
            }
      });
      return factor;
    }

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
      const Vector5 &lambda  = eigen.eigenvalues();
      const double   largest = lambda.cwiseAbs().maxCoeff();
      Vector5        x       = Vector5::Zero();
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

    /// The bond factors of the tensor correction; counts limited fits in @p n_limited.
    std::vector<double>
    tensor_factors(const Particles &particles,
                   const Family    &family,
                   const double     youngs_modulus,
                   const Bonds     &bonds,
                   unsigned int    &n_limited)
    {
      // softest and stiffest bond factor, relative to the scalar factor
      constexpr double   floor = 0.25, cap = 4;
      const double       target = 6 * youngs_modulus;
      const unsigned int n      = particles.size();
      const auto        &x      = particles.position;
      std::vector<std::array<double, 5>> coefficients(n);
      std::vector<std::uint8_t>          limited(n, 0);

      parallel::for_each_range(n, [&](const std::size_t begin, const std::size_t end) {
        for (std::size_t i = begin; i < end; ++i)
          {
            Matrix5 gram = Matrix5::Zero();
            for (std::size_t b = family.offsets[i]; b < family.offsets[i + 1]; ++b)
              {
                const unsigned int j = family.neighbours[b];
                const double       l = bonds.length[b];
                const auto h = harmonics((x[2 * j] - x[2 * i]) / l, (x[2 * j + 1] - x[2 * i + 1]) / l);
                const double w = bonds.stiffness[b] * l * l;
                for (unsigned int p = 0; p < 5; ++p)
                  for (unsigned int q = 0; q < 5; ++q)
                    gram(p, q) += w * h[p] * h[q];
              }
            auto &a = coefficients[i];
            a.fill(0.);
            if (!(gram(0, 0) > 0))
              {
                a[0] = 1;  // no force-carrying bond: nothing to correct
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
                  const double       l = bonds.length[b];
                  const auto h = harmonics((x[2 * j] - x[2 * i]) / l, (x[2 * j + 1] - x[2 * i + 1]) / l);
                  double f = 0;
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
      n_limited = std::count(limited.begin(), limited.end(), 1);

      std::vector<double> factor(family.n_entries());
      parallel::for_each_range(n, [&](const std::size_t begin, const std::size_t end) {
        for (std::size_t i = begin; i < end; ++i)
          for (std::size_t b = family.offsets[i]; b < family.offsets[i + 1]; ++b)
            {
              const unsigned int j = family.neighbours[b];
              const double       l = bonds.length[b];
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
  } // namespace

  std::string
  stiffness_correction_names()
  {
    return "none|energy|tensor";
  }

  StiffnessCorrection
  stiffness_correction_kind(const std::string &name_)
  {
    for (unsigned int k = 0; k < std::size(names); ++k)
      if (name_ == names[k])
        return static_cast<StiffnessCorrection>(k);
    throw InputError("unknown stiffness correction '" + name_ + "' (known: " +
                     stiffness_correction_names() + ")");
  }

  std::string
  name(const StiffnessCorrection kind)
  {
    return names[static_cast<int>(kind)];
  }

  CorrectionReport
  apply_stiffness_correction(const StiffnessCorrection kind,
                             const Particles          &particles,
                             const Family             &family,
                             const double              youngs_modulus,
                             Bonds                    &bonds)
  {
    CorrectionReport report;
    if (kind == StiffnessCorrection::none)
      return report;
    const std::vector<double> factor =
      kind == StiffnessCorrection::energy ?
        energy_factors(particles, family, youngs_modulus, bonds) :
        tensor_factors(particles, family, youngs_modulus, bonds, report.n_limited);
    report.min_factor = std::numeric_limits<double>::max();
    report.max_factor = 0;
    for (std::size_t b = 0; b < factor.size(); ++b)
      if (bonds.stiffness[b] > 0)
        {
          bonds.stiffness[b] = static_cast<float>(bonds.stiffness[b] * factor[b]);
          report.min_factor = std::min(report.min_factor, factor[b]);
          report.max_factor = std::max(report.max_factor, factor[b]);
        }
    return report;
  }
} // namespace pdfe::pd
