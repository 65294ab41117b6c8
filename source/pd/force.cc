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
    stiffness.assign(slice_offsets.back(), 0.f);
    xi_x.assign(slice_offsets.back(), 0.f);
    xi_y.assign(slice_offsets.back(), 0.f);
    for (std::size_t s = 0; s < n_slices_; ++s)
      for (unsigned int lane = 0; lane < lanes; ++lane)
        {
          const std::size_t i = s * lanes + lane;
          // padding: the particle itself, xi = 0, no stiffness
          for (unsigned int k = 0; k < width[s]; ++k)
            neighbour[slice_offsets[s] + std::size_t(k) * lanes + lane] =
              static_cast<unsigned int>(std::min(i, n_particles - 1));
          if (i >= n_particles)
            continue;
          std::size_t stored = slice_offsets[s] + lane;
          for (std::size_t b = family.offsets[i]; b < family.offsets[i + 1]; ++b)
            if (carries(b))
              {
                const unsigned int j  = family.neighbours[b];
                const auto         xi = reference_vector(particles.position, static_cast<unsigned int>(i), j);
                neighbour[stored]     = j;
                stiffness[stored]     = bonds.stiffness[b];
                xi_x[stored]          = xi[0];
                xi_y[stored]          = xi[1];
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
  ForceKernel::compute(const double *displacement, const double *body_force, double *force,
                       const std::size_t slice_begin, const std::size_t slice_end) const
  {
    for (std::size_t s = slice_begin; s < slice_end; ++s)
      {
        const std::size_t   first   = s * lanes;
        const unsigned int  n_lanes = static_cast<unsigned int>(std::min<std::size_t>(lanes, n_particles - first));
        const unsigned int *nb      = neighbour.data() + slice_offsets[s];
        const float        *k       = stiffness.data() + slice_offsets[s];
        const float        *ex      = xi_x.data() + slice_offsets[s];
        const float        *ey      = xi_y.data() + slice_offsets[s];
#if defined(__AVX512F__)
        // the 8 particles of the slice: u de-interleaved
        const __mmask16 mask = static_cast<__mmask16>((1u << (2 * n_lanes)) - 1);
        const __m512i   even = _mm512_set_epi64(14, 12, 10, 8, 6, 4, 2, 0);
        const __m512i   odd  = _mm512_set_epi64(15, 13, 11, 9, 7, 5, 3, 1);
        const auto      load = [&](const double *v, const __m512i index) {
          const __m512d lo = _mm512_maskz_loadu_pd(static_cast<__mmask8>(mask), v + 2 * first);
          const __m512d hi = _mm512_maskz_loadu_pd(static_cast<__mmask8>(mask >> 8), v + 2 * first + 8);
          return _mm512_permutex2var_pd(lo, index, hi);
        };
        const __m512d u0 = load(displacement, even), u1 = load(displacement, odd);
        const __m512d half = _mm512_set1_pd(0.5), three_halves = _mm512_set1_pd(1.5), tiny = _mm512_set1_pd(1e-300);
        __m512d       f0 = _mm512_setzero_pd(), f1 = _mm512_setzero_pd();
        for (unsigned int c = 0; c < width[s]; ++c, nb += lanes, k += lanes, ex += lanes, ey += lanes)
          {
            const __m256i j2  = _mm256_slli_epi32(_mm256_loadu_si256(reinterpret_cast<const __m256i *>(nb)), 1);
            const __m512d xi0 = _mm512_cvtps_pd(_mm256_loadu_ps(ex));
            const __m512d xi1 = _mm512_cvtps_pd(_mm256_loadu_ps(ey));
            const __m512d e0  = _mm512_sub_pd(_mm512_i32gather_pd(j2, displacement, 8), u0);
            const __m512d e1  = _mm512_sub_pd(_mm512_i32gather_pd(j2, displacement + 1, 8), u1);
            // relative_elongation(): d = |y|^2 - |xi|^2 = e . (xi + y), then
            // (|y| - |xi|) / |y| = d / (|y|^2 + sqrt(|y|^2 |xi|^2)); padding has xi = e = 0
            const __m512d xi2 = _mm512_fmadd_pd(xi0, xi0, _mm512_mul_pd(xi1, xi1));
            const __m512d y0 = _mm512_add_pd(xi0, e0), y1 = _mm512_add_pd(xi1, e1);
            const __m512d d  = _mm512_fmadd_pd(e0, _mm512_add_pd(xi0, y0), _mm512_mul_pd(e1, _mm512_add_pd(xi1, y1)));
            const __m512d y2 = _mm512_add_pd(xi2, d);
            const __m512d p  = _mm512_max_pd(_mm512_mul_pd(y2, xi2), tiny);
            __m512d       r  = _mm512_rsqrt14_pd(p);
            const __m512d h  = _mm512_mul_pd(half, p);
            r                = _mm512_mul_pd(r, _mm512_fnmadd_pd(h, _mm512_mul_pd(r, r), three_halves));
            r                = _mm512_mul_pd(r, _mm512_fnmadd_pd(h, _mm512_mul_pd(r, r), three_halves));
            const __m512d kk =
              _mm512_div_pd(_mm512_mul_pd(_mm512_cvtps_pd(_mm256_loadu_ps(k)), d), _mm512_fmadd_pd(p, r, y2));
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
        double u0[lanes], u1[lanes], f0[lanes] = {}, f1[lanes] = {};
        for (unsigned int lane = 0; lane < lanes; ++lane)
          {
            const std::size_t i = std::min<std::size_t>(first + lane, n_particles - 1);
            u0[lane]            = displacement[2 * i];
            u1[lane]            = displacement[2 * i + 1];
          }
        for (unsigned int c = 0; c < width[s]; ++c, nb += lanes, k += lanes, ex += lanes, ey += lanes)
#  pragma omp simd
          for (unsigned int lane = 0; lane < lanes; ++lane)
            {
              const double xi0 = ex[lane], xi1 = ey[lane];
              const double e0 = displacement[2 * nb[lane]] - u0[lane];
              const double e1 = displacement[2 * nb[lane] + 1] - u1[lane];
              // padding has xi = e = 0, its stiffness 0
              const double kk = k[lane] * relative_elongation(xi0, xi1, e0, e1);
              f0[lane] += kk * (xi0 + e0);
              f1[lane] += kk * (xi1 + e1);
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
  ForceKernel::compute(const std::vector<double> &displacement, const std::vector<double> &body_force,
                       std::vector<double> &force) const
  {
    parallel::for_each_range(
      n_slices(),
      [&](const std::size_t begin, const std::size_t end) {
        compute(displacement.data(), body_force.data(), force.data(), begin, end);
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
        const auto         xi = reference_vector(x, i, j);
        const double       e0 = u[2 * j] - u[2 * i], e1 = u[2 * j + 1] - u[2 * i + 1];
        const double       k = bonds.stiffness[b] * relative_elongation(xi[0], xi[1], e0, e1);
        f[0] += k * (xi[0] + e0);
        f[1] += k * (xi[1] + e1);
      }
    return f;
  }
} // namespace pdfe::pd
