#include <pdfe/base/parallel.h>
#include <pdfe/pd/force.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#if defined(__AVX512F__)
#  include <immintrin.h>
#endif

namespace pdfe::pd
{
  ForceKernel::ForceKernel(const Particles &particles, const Family &family, const Bonds &bonds)
    : n_particles(family.n_particles())
  {
    // only the force-carrying entries: an entry without stiffness (beyond
    // the horizon, or broken) adds an exact 0 and never gets stiffness back
    const auto        carries   = [&](const std::size_t b) { return bonds.stiffness[b] != 0.f; };
    const std::size_t n_slices_ = (n_particles + lanes - 1) / lanes;
    slice_offsets.assign(1, 0);
    width.resize(n_slices_);
    for (std::size_t s = 0; s < n_slices_; ++s)
      {
        unsigned int w = 0;
        for (std::size_t i = s * lanes; i < std::min(n_particles, (s + 1) * lanes); ++i)
          {
            unsigned int stored = 0;
            for (std::size_t b = family.offsets[i]; b < family.offsets[i + 1]; ++b)
              stored += carries(b);
            w = std::max(w, stored);
          }
        width[s] = w;
        slice_offsets.push_back(slice_offsets.back() + std::size_t(w) * lanes);
      }
    neighbour.resize(slice_offsets.back());
    length.assign(slice_offsets.back(), 0.);
    stiffness.assign(slice_offsets.back(), 0.f);
    for (std::size_t s = 0; s < n_slices_; ++s)
      for (unsigned int lane = 0; lane < lanes; ++lane)
        {
          const std::size_t i = s * lanes + lane;
          // padding: the particle itself, no length, no stiffness
          for (unsigned int k = 0; k < width[s]; ++k)
            neighbour[slice_offsets[s] + std::size_t(k) * lanes + lane] =
              static_cast<unsigned int>(std::min(i, n_particles - 1));
          if (i >= n_particles)
            continue;
          std::size_t stored = slice_offsets[s] + lane;
          for (std::size_t b = family.offsets[i]; b < family.offsets[i + 1]; ++b)
            if (carries(b))
              {
                neighbour[stored] = family.neighbours[b];
                length[stored] =
                  reference_length(particles.position, static_cast<unsigned int>(i), family.neighbours[b]);
                stiffness[stored] = bonds.stiffness[b];
                stored += lanes;
              }
        }
  }

  void
  ForceKernel::update(const Family &family, const Bonds &bonds, const std::size_t b)
  {
    // the stored place of entry (i, j): j in the lane of i (a row has each neighbour once)
    const std::size_t  i = family.owner(b), s = i / lanes;
    const unsigned int j = family.neighbours[b];
    for (std::size_t k = slice_offsets[s] + i % lanes; k < slice_offsets[s + 1]; k += lanes)
      if (neighbour[k] == j)
        {
          stiffness[k] = bonds.stiffness[b];
          return;
        }
    if (bonds.stiffness[b] != 0.f)
      throw std::logic_error("ForceKernel::update: entry " + std::to_string(b) +
                             " has stiffness but was not stored: stiffness never grows back");
  }

// GCC 12 flags the undefined pass-through operand of its own AVX-512
// intrinsics as "may be used uninitialized" (GCC bug 105593)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
  void
  ForceKernel::compute(const double *current, const double *body_force, double *force, const std::size_t slice_begin,
                       const std::size_t slice_end) const
  {
    for (std::size_t s = slice_begin; s < slice_end; ++s)
      {
        const std::size_t   first   = s * lanes;
        const unsigned int  n_lanes = static_cast<unsigned int>(std::min<std::size_t>(lanes, n_particles - first));
        const unsigned int *nb      = neighbour.data() + slice_offsets[s];
        const double       *l       = length.data() + slice_offsets[s];
        const float        *k       = stiffness.data() + slice_offsets[s];
#if defined(__AVX512F__)
        // the 8 particles of the slice: x and y de-interleaved
        const __mmask16 mask = static_cast<__mmask16>((1u << (2 * n_lanes)) - 1);
        const __m512d   lo   = _mm512_maskz_loadu_pd(static_cast<__mmask8>(mask), current + 2 * first);
        const __m512d   hi   = _mm512_maskz_loadu_pd(static_cast<__mmask8>(mask >> 8), current + 2 * first + 8);
        const __m512i   even = _mm512_set_epi64(14, 12, 10, 8, 6, 4, 2, 0);
        const __m512i   odd  = _mm512_set_epi64(15, 13, 11, 9, 7, 5, 3, 1);
        const __m512d   x0   = _mm512_permutex2var_pd(lo, even, hi);
        const __m512d   x1   = _mm512_permutex2var_pd(lo, odd, hi);
        const __m512d   half = _mm512_set1_pd(0.5), three_halves = _mm512_set1_pd(1.5), one = _mm512_set1_pd(1.),
                      tiny = _mm512_set1_pd(1e-300);
        __m512d f0 = _mm512_setzero_pd(), f1 = _mm512_setzero_pd();
        for (unsigned int c = 0; c < width[s]; ++c, nb += lanes, l += lanes, k += lanes)
          {
            const __m256i j2 = _mm256_slli_epi32(_mm256_loadu_si256(reinterpret_cast<const __m256i *>(nb)), 1);
            const __m512d y0 = _mm512_sub_pd(_mm512_i32gather_pd(j2, current, 8), x0);
            const __m512d y1 = _mm512_sub_pd(_mm512_i32gather_pd(j2, current + 1, 8), x1);
            // padding has y = 0: keep 1/|y| finite, its length and stiffness are 0
            const __m512d l2 = _mm512_max_pd(_mm512_fmadd_pd(y0, y0, _mm512_mul_pd(y1, y1)), tiny);
            __m512d       r  = _mm512_rsqrt14_pd(l2);
            const __m512d h  = _mm512_mul_pd(half, l2);
            r                = _mm512_mul_pd(r, _mm512_fnmadd_pd(h, _mm512_mul_pd(r, r), three_halves));
            r                = _mm512_mul_pd(r, _mm512_fnmadd_pd(h, _mm512_mul_pd(r, r), three_halves));
            const __m512d kk =
              _mm512_mul_pd(_mm512_cvtps_pd(_mm256_loadu_ps(k)), _mm512_fnmadd_pd(_mm512_loadu_pd(l), r, one));
            f0 = _mm512_fmadd_pd(kk, y0, f0);
            f1 = _mm512_fmadd_pd(kk, y1, f1);
          }
        // interleave back and add the body force
        const __m512i lo_index = _mm512_set_epi64(11, 3, 10, 2, 9, 1, 8, 0);
        const __m512i hi_index = _mm512_set_epi64(15, 7, 14, 6, 13, 5, 12, 4);
        const __m512d b_lo     = _mm512_maskz_loadu_pd(static_cast<__mmask8>(mask), body_force + 2 * first);
        const __m512d b_hi     = _mm512_maskz_loadu_pd(static_cast<__mmask8>(mask >> 8), body_force + 2 * first + 8);
        _mm512_mask_storeu_pd(force + 2 * first, static_cast<__mmask8>(mask),
                              _mm512_add_pd(b_lo, _mm512_permutex2var_pd(f0, lo_index, f1)));
        _mm512_mask_storeu_pd(force + 2 * first + 8, static_cast<__mmask8>(mask >> 8),
                              _mm512_add_pd(b_hi, _mm512_permutex2var_pd(f0, hi_index, f1)));
#else
        double x0[lanes], x1[lanes], f0[lanes] = {}, f1[lanes] = {};
        for (unsigned int lane = 0; lane < lanes; ++lane)
          {
            const std::size_t i = std::min<std::size_t>(first + lane, n_particles - 1);
            x0[lane]            = current[2 * i];
            x1[lane]            = current[2 * i + 1];
          }
        for (unsigned int c = 0; c < width[s]; ++c, nb += lanes, l += lanes, k += lanes)
#  pragma omp simd
          for (unsigned int lane = 0; lane < lanes; ++lane)
            {
              const double y0 = current[2 * nb[lane]] - x0[lane];
              const double y1 = current[2 * nb[lane] + 1] - x1[lane];
              const double l2 = std::max(y0 * y0 + y1 * y1, 1e-300);
              const double kk = k[lane] * (1 - l[lane] / std::sqrt(l2));
              f0[lane] += kk * y0;
              f1[lane] += kk * y1;
            }
        for (unsigned int lane = 0; lane < n_lanes; ++lane)
          {
            force[2 * (first + lane)]     = body_force[2 * (first + lane)] + f0[lane];
            force[2 * (first + lane) + 1] = body_force[2 * (first + lane) + 1] + f1[lane];
          }
#endif
      }
  }
#pragma GCC diagnostic pop

  void
  ForceKernel::compute(const std::vector<double> &current, const std::vector<double> &body_force,
                       std::vector<double> &force) const
  {
    parallel::for_each_range(
      n_slices(),
      [&](const std::size_t begin, const std::size_t end) {
        compute(current.data(), body_force.data(), force.data(), begin, end);
      },
      64);
  }

  std::array<double, 2>
  internal_force_density(const std::vector<double> &x, const Family &family, const Bonds &bonds,
                         const std::vector<double> &u, const unsigned int i)
  {
    std::array<double, 2> f{0., 0.};
    for (std::size_t b = family.offsets[i]; b < family.offsets[i + 1]; ++b)
      {
        const unsigned int j  = family.neighbours[b];
        const double       y0 = x[2 * j] + u[2 * j] - x[2 * i] - u[2 * i];
        const double       y1 = x[2 * j + 1] + u[2 * j + 1] - x[2 * i + 1] - u[2 * i + 1];
        const double       y  = std::hypot(y0, y1);
        const double       k  = bonds.stiffness[b] * (y - reference_length(x, i, j)) / y;
        f[0] += k * y0;
        f[1] += k * y1;
      }
    return f;
  }
} // namespace pdfe::pd
