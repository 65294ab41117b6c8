// Pieces of a cut body and what holds and drives them (doc/theory.md §13):
// a roller leaves the translation along it free, so a load along it drives
// the piece and a load across it does not; one more held component holds it.
#include <pdfe/pd/bonds.h>
#include <pdfe/pd/fracture.h>
#include <pdfe/pd/micromodulus.h>
#include <pdfe/pd/pieces.h>

#include <gtest/gtest.h>

#include <grids.h>

#include <cmath>

using namespace pdfe;

namespace
{
  constexpr double h = 1e-3; // cell size [m]

  /// A 12 x 4 grid cut in two at x = 6 h: the left half clamped, the right on a roller at y = 0.
  struct CutStrip
  {
    pd::Particles             particles;
    pd::Family                family;
    pd::Bonds                 bonds;
    std::vector<std::uint8_t> held;

    CutStrip()
    {
      dealii::Triangulation<2> tria;
      test::uniform_grid(tria, 12, 4, h);
      particles          = pd::make_particles(tria, 1e-3);
      const double delta = 3 * particles.reference_spacing();
      family             = pd::build_family(particles, delta);
      bonds = pd::make_bonds(particles, family, pd::Micromodulus("huang", 30e9, 1e-3, delta), pd::PartialVolume::paper);
      pd::cut_bonds(particles, family, {{dealii::Point<2>(6 * h, -h), dealii::Point<2>(6 * h, 5 * h)}}, bonds);
      held.assign(2 * particles.size(), 0);
      for (unsigned int i = 0; i < particles.size(); ++i)
        {
          const double x = particles.position[2 * i], y = particles.position[2 * i + 1];
          if (x < h)
            held[2 * i] = held[2 * i + 1] = 1; // the left edge clamped
          if (x > 6 * h && y < h)
            held[2 * i + 1] = 1; // the right half's bottom row on a roller
        }
    }

    /// The nodal force of a uniform pull (fx, fy) on the right edge.
    std::vector<double>
    pull(const double fx, const double fy) const
    {
      std::vector<double> f(2 * particles.size(), 0.);
      for (unsigned int i = 0; i < particles.size(); ++i)
        if (particles.position[2 * i] > 11 * h)
          {
            f[2 * i]     = fx;
            f[2 * i + 1] = fy;
          }
      return f;
    }

    pd::Pieces
    pieces(const std::vector<double> &force) const
    {
      unsigned int n  = 0;
      auto         of = pd::connected_pieces(family, bonds.stiffness, n);
      return pd::describe_pieces(particles, std::move(of), n, held, force);
    }

    unsigned int
    right_piece(const pd::Pieces &p) const
    {
      for (unsigned int i = 0; i < particles.size(); ++i)
        if (particles.position[2 * i] > 11 * h)
          return p.of[i];
      return 0;
    }
  };
} // namespace

TEST(Pieces, ARollerLeavesTheTranslationAlongItFree)
{
  const CutStrip strip;
  const auto     along = strip.pieces(strip.pull(1., 0.));
  ASSERT_EQ(along.size(), 2u);
  const auto &left  = along.list[1 - strip.right_piece(along)];
  const auto &right = along.list[strip.right_piece(along)];
  EXPECT_EQ(left.size + right.size, strip.particles.size());
  EXPECT_TRUE(left.held);
  EXPECT_TRUE(right.supported);
  EXPECT_FALSE(right.held);
  // four particles on the right edge, 1 N each, all along the free translation
  EXPECT_NEAR(right.driving_force, 4., 1e-12);
  EXPECT_NEAR(right.load, 4., 1e-12);

  // pulled across the roller: the roller (a row, no rotation either) takes it
  const auto across = strip.pieces(strip.pull(0., 1.));
  EXPECT_FALSE(across.list[strip.right_piece(across)].held);
  EXPECT_LT(across.list[strip.right_piece(across)].driving_force, 1e-12);
}

TEST(Pieces, OneHeldComponentAlongTheRollerHoldsThePiece)
{
  CutStrip strip;
  for (unsigned int i = 0; i < strip.particles.size(); ++i)
    if (strip.particles.position[2 * i] > 6 * h && strip.particles.position[2 * i + 1] < h)
      {
        strip.held[2 * i] = 1;
        break;
      }
  const auto p = strip.pieces(strip.pull(1., 0.));
  EXPECT_TRUE(p.list[strip.right_piece(p)].held);
  EXPECT_EQ(p.list[strip.right_piece(p)].driving_force, 0.);
}

TEST(Pieces, AFreePieceIsDrivenByAMomentAlone)
{
  CutStrip strip;
  std::fill(strip.held.begin(), strip.held.end(), 0);
  // a couple on the right half: no net force, a moment
  std::vector<double> f(2 * strip.particles.size(), 0.);
  for (unsigned int i = 0; i < strip.particles.size(); ++i)
    if (strip.particles.position[2 * i] > 11 * h)
      f[2 * i + 1] = 1;
    else if (strip.particles.position[2 * i] > 6 * h && strip.particles.position[2 * i] < 7 * h)
      f[2 * i + 1] = -1;
  const auto p     = strip.pieces(f);
  const auto right = p.list[strip.right_piece(p)];
  EXPECT_FALSE(right.supported);
  EXPECT_GT(right.driving_force, 0.1);
}
