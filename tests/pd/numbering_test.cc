// The particle numbering (doc/theory.md §1, §18.1): Hilbert keys on a 2^32
// grid, ties by CellId.
#include <pdfe/pd/particles.h>

#include <deal.II/base/utilities.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/tria.h>

#include <gtest/gtest.h>

#include <array>
#include <random>

namespace
{
  /// pdfe's former numbering: deal.II's curve on a 2^16 grid, ties in input order.
  std::vector<unsigned int>
  order_on_a_2_16_grid(const std::vector<double> &points, const pdfe::pd::HilbertSquare &square)
  {
    const std::size_t                         n = points.size() / 2;
    std::vector<std::array<std::uint64_t, 2>> grid(n);
    for (std::size_t i = 0; i < n; ++i)
      for (unsigned int d = 0; d < 2; ++d)
        grid[i][d] = std::min<std::uint32_t>(65535, (points[2 * i + d] - square.low[d]) / square.side * 65536);
    const auto                index = dealii::Utilities::inverse_Hilbert_space_filling_curve<2>(grid, 16);
    std::vector<unsigned int> order(n);
    std::iota(order.begin(), order.end(), 0u);
    std::stable_sort(order.begin(), order.end(),
                     [&](const unsigned int a, const unsigned int b) { return index[a] < index[b]; });
    return order;
  }
} // namespace

// the finer grid only orders points that shared a cell of the 2^16 grid
TEST(Numbering, TheFinerGridKeepsTheOrderOfTheFormerOne)
{
  std::mt19937_64                  random(3);
  std::uniform_real_distribution<> coordinate(-0.3, 0.7);
  std::vector<double>              points(2 * 20000);
  for (auto &x : points)
    x = coordinate(random);
  // and clusters far below the former grid's cell (1e-5 of the side)
  for (std::size_t i = 0; i < 2000; ++i)
    for (unsigned int d = 0; d < 2; ++d)
      points[2 * i + d] = 0.1 + 1e-7 * coordinate(random);
  const auto                 square = pdfe::pd::HilbertSquare::around(points, MPI_COMM_SELF);
  const auto                 keys   = pdfe::pd::hilbert_keys(points, square);
  const auto                 former = order_on_a_2_16_grid(points, square);
  std::vector<std::uint64_t> coarse(keys.size());
  for (std::size_t i = 0; i < keys.size(); ++i)
    coarse[i] = keys[i] >> 32; // the key on the 2^16 grid
  unsigned int out_of_order = 0, refined = 0;
  for (std::size_t k = 0; k + 1 < former.size(); ++k)
    {
      const unsigned int a = former[k], b = former[k + 1];
      out_of_order += coarse[a] > coarse[b];
      refined += coarse[a] == coarse[b] && keys[a] != keys[b];
    }
  EXPECT_EQ(out_of_order, 0u);
  EXPECT_GT(refined, 1000u); // the clusters: ordered now, by the finer grid
}

// on meshes of the tests, the particles keep the former numbering
TEST(Numbering, MeshesKeepTheirFormerNumbering)
{
  dealii::Triangulation<2> plate, strip;
  dealii::GridGenerator::hyper_cube_with_cylindrical_hole(plate, 0.25, 1.0);
  plate.refine_global(4);
  dealii::GridTools::distort_random(0.3, plate, true);
  dealii::GridGenerator::subdivided_hyper_rectangle(strip, {400, 50}, dealii::Point<2>(0, 0),
                                                    dealii::Point<2>(0.8, 0.1));
  for (const auto *tria : {&plate, &strip})
    {
      const pdfe::pd::Particles p = pdfe::pd::make_particles(*tria, 1.);
      std::vector<double>       centroid(2 * p.size());
      for (const auto &cell : tria->active_cell_iterators())
        for (unsigned int d = 0; d < 2; ++d)
          centroid[2 * cell->active_cell_index() + d] = cell->barycenter()[d];
      EXPECT_EQ(p.cell, order_on_a_2_16_grid(centroid, pdfe::pd::HilbertSquare::around(centroid, MPI_COMM_SELF)))
        << tria->n_active_cells() << " cells";
    }
}
