#pragma once

#include <pdfe/pd/family.h>
#include <pdfe/pd/particles.h>

#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace pdfe::pd
{
  /// One piece of the body: particles joined by force-carrying bonds (doc/theory.md §13).
  struct Piece
  {
    unsigned int first     = 0;     ///< its lowest particle
    unsigned int size      = 0;     ///< its particles
    bool         supported = false; ///< it has a held degree of freedom
    bool         held      = false; ///< its held degrees of freedom rule out every rigid motion
    /// the largest generalised force of the load along a rigid motion the piece is free to make [N]
    double driving_force = 0;
    double load          = 0; ///< sum of |f_i| over its particles [N]
    /// the free rigid motion (a, b, w L) the load drives most: its work's direction among the free ones
    dealii::Tensor<1, 3> driven_motion;
    dealii::Point<2>     centre;     ///< its volume centroid [m], the origin of driven_motion
    double               length = 0; ///< its diagonal [m], the L of driven_motion
  };

  /// A rigid motion (a, b, w L) about @p centre with length @p length in words: "the rotation about (x, y)" or "the
  /// translation along x" (doc/theory.md §13).
  std::string
  rigid_motion_text(const dealii::Tensor<1, 3> &motion, const dealii::Point<2> &centre, double length);

  /// The pieces of the body and the piece of every particle.
  struct Pieces
  {
    std::vector<unsigned int> of;          ///< the piece of each particle, numbered from the lowest particle
    std::vector<Piece>        list;        ///< the pieces, by number
    unsigned int              largest = 0; ///< the piece with the most particles

    /// The number of pieces.
    std::size_t
    size() const
    {
      return list.size();
    }
  };

  /**
   * The connected components of the particles under the bonds with
   * @p weight[b] > 0 (a bond stiffness or pair stiffness) and the @p links
   * (pairs of particles joined whatever their bonds: the FE cells of a
   * hybrid), as a piece number per particle; @p n_pieces receives their number.
   */
  template <typename Weights>
  std::vector<unsigned int>
  connected_pieces(const Family &family, const Weights &weight, unsigned int &n_pieces,
                   const std::vector<std::pair<unsigned int, unsigned int>> &links = {})
  {
    constexpr unsigned int    none = std::numeric_limits<unsigned int>::max();
    const unsigned int        n    = family.n_particles();
    std::vector<unsigned int> piece(n, none), stack;
    // the links as an adjacency list
    std::vector<unsigned int> link_offsets(n + 1, 0), linked(2 * links.size());
    for (const auto &[i, j] : links)
      ++link_offsets[i + 1], ++link_offsets[j + 1];
    for (unsigned int i = 0; i < n; ++i)
      link_offsets[i + 1] += link_offsets[i];
    {
      std::vector<unsigned int> next(link_offsets.begin(), link_offsets.end() - 1);
      for (const auto &[i, j] : links)
        linked[next[i]++] = j, linked[next[j]++] = i;
    }
    n_pieces = 0;
    for (unsigned int seed = 0; seed < n; ++seed)
      if (piece[seed] == none)
        {
          piece[seed] = n_pieces;
          stack.assign(1, seed);
          while (!stack.empty())
            {
              const unsigned int i = stack.back();
              stack.pop_back();
              for (std::size_t b = family.offsets[i]; b < family.offsets[i + 1]; ++b)
                if (weight[b] > 0 && piece[family.neighbours[b]] == none)
                  {
                    piece[family.neighbours[b]] = n_pieces;
                    stack.push_back(family.neighbours[b]);
                  }
              for (unsigned int k = link_offsets[i]; k < link_offsets[i + 1]; ++k)
                if (piece[linked[k]] == none)
                  {
                    piece[linked[k]] = n_pieces;
                    stack.push_back(linked[k]);
                  }
            }
          ++n_pieces;
        }
    return piece;
  }

  /**
   * The pieces of @p of (from connected_pieces()) with what holds and drives
   * each: a piece is held when its held degrees of freedom (@p held[2 i + c]
   * != 0) rule out all three rigid motions; its driving force is the largest
   * component of its load (the nodal force @p force, 2 per particle [N]; may
   * be empty) along the rigid motions it is still free to make. A piece held
   * by a roller and pulled along the roller's line is free and driven; one
   * pulled across it is not driven.
   */
  Pieces
  describe_pieces(const Particles &particles, std::vector<unsigned int> of, unsigned int n_pieces,
                  const std::vector<std::uint8_t> &held, const std::vector<double> &force);
} // namespace pdfe::pd
