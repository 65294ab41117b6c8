#pragma once

#include <pdfe/pd/family.h>
#include <pdfe/pd/particles.h>

#include <deal.II/base/partitioner.h>

#include <mpi.h>

#include <cstdint>
#include <map>
#include <memory>
#include <type_traits>
#include <vector>

namespace pdfe::pd
{
  /**
   * Contiguous ranges of global particle ids (gids, the serial Hilbert
   * numbering), one per MPI rank: rank r owns [first[r], first[r + 1])
   * (doc/theory.md §18.1).
   */
  struct Ranges
  {
    std::vector<std::uint64_t> first; ///< P + 1 cut points, first[0] = 0, first[P] = N

    /// Cuts [0, @p n) into @p ranks ranges at multiples of @p block
    /// (parallel::reduction_block), as even as the block allows.
    static Ranges
    aligned(std::uint64_t n, unsigned int ranks, std::uint64_t block);

    /// Cuts [0, @p n) into @p ranks ranges at random multiples of @p block
    /// (ranges may be empty), the same for the same @p seed: a test of
    /// partition independence (doc/theory.md §18.6).
    static Ranges
    random(std::uint64_t n, unsigned int ranks, std::uint64_t block, std::uint64_t seed);

    /// The number of ranks.
    unsigned int
    n_ranks() const
    {
      return static_cast<unsigned int>(first.size() - 1);
    }
    /// The rank that owns @p gid.
    unsigned int
    owner(std::uint64_t gid) const;
  };

  /**
   * One rank's share of the particles: the owned ones, local 0 ... n_owned - 1
   * (gid = first_owned + local), then the ghosts, n_owned ... in gid order:
   * every non-owned particle in an owned particle's family (a delta-wide
   * layer, not deal.II's one cell). `particles` holds positions, areas,
   * volumes and radii of both (the ghosts' bitwise their owners'), `cell`
   * only for the owned ones; `family` has the rows of the owned particles,
   * as local indices in the order of the neighbours' gids, so that every row
   * is the serial row.
   */
  struct LocalParticles
  {
    Particles                  particles;       ///< the owned particles, then the ghosts
    Family                     family;          ///< the rows of the owned particles, in local indices
    std::uint64_t              first_owned = 0; ///< the gid of local particle 0
    unsigned int               n_owned     = 0; ///< the owned particles: local 0 ... n_owned - 1
    std::vector<std::uint64_t> ghost_gid;       ///< sorted

    /// The number of ghosts.
    unsigned int
    n_ghosts() const
    {
      return static_cast<unsigned int>(ghost_gid.size());
    }
    /// The gid of local particle @p l.
    std::uint64_t
    gid(const unsigned int l) const
    {
      return l < n_owned ? first_owned + l : ghost_gid[l - n_owned];
    }
  };

  /**
   * Every rank's @p mine, one after another in rank order, on every rank
   * (MPI_Allgatherv of the bytes: @p T must be trivially copyable). With
   * per-rank lists in gid order over contiguous ranges, the result is in gid
   * order. Collective.
   */
  template <typename T>
  std::vector<T>
  gather_in_rank_order(const std::vector<T> &mine, const MPI_Comm communicator)
  {
    static_assert(std::is_trivially_copyable_v<T>);
    int ranks = 1;
    MPI_Comm_size(communicator, &ranks);
    if (ranks == 1)
      return mine;
    const int        bytes = static_cast<int>(mine.size() * sizeof(T));
    std::vector<int> sizes(ranks), offsets(ranks + 1, 0);
    MPI_Allgather(&bytes, 1, MPI_INT, sizes.data(), 1, MPI_INT, communicator);
    for (int r = 0; r < ranks; ++r)
      offsets[r + 1] = offsets[r] + sizes[r];
    std::vector<T> all(static_cast<std::size_t>(offsets[ranks]) / sizeof(T));
    MPI_Allgatherv(mine.data(), bytes, MPI_BYTE, all.data(), sizes.data(), offsets.data(), MPI_BYTE, communicator);
    return all;
  }

  /**
   * Sets the subdomain id of every active cell of the serial mesh @p tria to
   * the rank of @p ranges that owns the cell's particle of @p particles
   * (make_particles(tria)): the particle partition imposed on the mesh, for
   * parallel::fullydistributed::Triangulation through
   * TriangulationDescription::Utilities::create_description_from_triangulation
   * (doc/theory.md §18.8).
   */
  void
  impose_partition(dealii::Triangulation<2> &tria, const Particles &particles, const Ranges &ranges);

  /// A rank's owned particles and the gid of the first of them.
  struct OwnedParticles
  {
    Particles     particles;     ///< in gid order
    std::uint64_t first_gid = 0; ///< the gid of the first
  };

  /**
   * The particles of the locally owned cells of the distributed mesh @p tria
   * (make_particles over @p communicator), with their gids: the counts of
   * the ranks before, which are the serial gids when the mesh's partition is
   * the particles' (impose_partition). Throws std::invalid_argument when the
   * ranks' particles do not follow one another in Hilbert order, i.e. the
   * partition is not contiguous in the particle numbering. Collective.
   */
  OwnedParticles
  owned_particles(const dealii::Triangulation<2> &tria, double thickness, MPI_Comm communicator);

  /// The particles [@p first, @p last) of @p all (a rank's range of the serial particles), with their cells.
  Particles
  particle_range(const Particles &all, std::uint64_t first, std::uint64_t last);

  /**
   * The local particles and families of this rank of @p communicator from the
   * particles it owns (@p owned: the gids [first_owned, first_owned +
   * owned.size()) in order, as make_particles numbers them) for the horizon
   * @p horizon. Ghosts are found from the ranks' bounding boxes
   * (Utilities::MPI::all_gather) and shipped once (Utilities::MPI::some_to_some):
   * any particle within delta + R_max of an owned one. Collective.
   */
  LocalParticles
  distribute(const Particles &owned, std::uint64_t first_owned, double horizon, MPI_Comm communicator);

  /**
   * The particle halo: copies values per particle from their owners to the
   * ghosts (deal.II's Utilities::MPI::Partitioner over the indices
   * k gid + c for k values per particle): the ghosts' values are byte copies.
   * A halo of one rank (serial) has no ghosts and copies nothing.
   */
  class Halo
  {
  public:
    /// The exchange pattern of @p local's ghosts over @p communicator (collective).
    Halo(const LocalParticles &local, MPI_Comm communicator);

    /// @p values: @p components per local particle, owned then ghosts; the
    /// ghosts' are overwritten. Collective.
    void
    update_ghosts(std::vector<double> &values, unsigned int components = 1) const;

    /// The ranks of the exchange.
    MPI_Comm
    communicator() const
    {
      return comm;
    }

    /// The ranks this one receives ghosts from.
    unsigned int
    n_source_ranks() const;

  private:
    const dealii::Utilities::MPI::Partitioner &
    partitioner(unsigned int components) const;

    MPI_Comm                   comm;
    std::uint64_t              n_global, first_owned;
    unsigned int               n_owned;
    std::vector<std::uint64_t> ghost_gid;
    /// by values per particle, made on first use (collectively: every rank
    /// asks for the same counts in the same order)
    mutable std::map<unsigned int, std::unique_ptr<dealii::Utilities::MPI::Partitioner>> partitioners;
    mutable std::vector<double>                                                          buffer;
  };
} // namespace pdfe::pd
