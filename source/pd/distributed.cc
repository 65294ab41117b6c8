#include <pdfe/base/parallel.h>
#include <pdfe/base/point_cloud.h>
#include <pdfe/pd/distributed.h>

#include <deal.II/base/index_set.h>
#include <deal.II/base/mpi.h>
#include <deal.II/grid/cell_id.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <random>
#include <stdexcept>
#include <string>

namespace pdfe::pd
{
  Ranges
  Ranges::aligned(const std::uint64_t n, const unsigned int ranks, const std::uint64_t block)
  {
    Ranges r;
    r.first.resize(ranks + 1);
    for (unsigned int k = 0; k < ranks; ++k) // block round(k n / (block P))
      r.first[k] = std::min(n, block * ((2 * k * n + block * ranks) / (2 * block * ranks)));
    r.first[0]     = 0;
    r.first[ranks] = n;
    return r;
  }

  Ranges
  Ranges::random(const std::uint64_t n, const unsigned int ranks, const std::uint64_t block, const std::uint64_t seed)
  {
    // the engine's raw numbers (its sequence is standard), not a distribution (whose is not)
    std::mt19937_64     engine(seed);
    const std::uint64_t blocks = (n + block - 1) / block;
    Ranges              r;
    r.first.push_back(0);
    for (unsigned int k = 1; k < ranks; ++k)
      r.first.push_back(std::min(n, block * (engine() % (blocks + 1))));
    std::sort(r.first.begin(), r.first.end());
    r.first.push_back(n);
    return r;
  }

  unsigned int
  Ranges::owner(const std::uint64_t gid) const
  {
    return static_cast<unsigned int>(std::upper_bound(first.begin(), first.end(), gid) - first.begin() - 1);
  }

  void
  impose_partition(dealii::Triangulation<2> &tria, const Particles &particles, const Ranges &ranges)
  {
    if (particles.size() != tria.n_active_cells() || ranges.first.back() != particles.size())
      throw std::invalid_argument("impose_partition: " + std::to_string(particles.size()) + " particles, " +
                                  std::to_string(tria.n_active_cells()) + " cells and ranges of " +
                                  std::to_string(ranges.first.back()) + " particles");
    for (const auto &cell : tria.active_cell_iterators())
      cell->set_subdomain_id(ranges.owner(particles.particle_of_cell[cell->active_cell_index()]));
  }

  OwnedParticles
  owned_particles(const dealii::Triangulation<2> &tria, const double thickness, const MPI_Comm communicator)
  {
    OwnedParticles   owned{make_particles(tria, thickness, communicator), 0};
    const Particles &p = owned.particles;
    const auto       n = static_cast<std::uint64_t>(p.size());
    MPI_Exscan(&n, &owned.first_gid, 1, MPI_UINT64_T, MPI_SUM, communicator);
    if (dealii::Utilities::MPI::this_mpi_process(communicator) == 0)
      owned.first_gid = 0; // MPI_Exscan leaves rank 0's undefined

    // the first and the last particle of every rank, as (Hilbert key, CellId)
    struct Ends
    {
      std::uint64_t               n = 0, key[2] = {0, 0};
      dealii::CellId::binary_type id[2]{};
    } mine;
    mine.n            = n;
    const auto square = HilbertSquare::around(p.position, communicator); // collective
    if (n > 0)
      {
        const auto                             keys = hilbert_keys(p.position, square);
        std::map<unsigned int, dealii::CellId> id_of;
        for (const auto &cell : tria.active_cell_iterators())
          if (cell->active_cell_index() == p.cell.front() || cell->active_cell_index() == p.cell.back())
            id_of.emplace(cell->active_cell_index(), cell->id());
        mine.key[0] = keys.front();
        mine.key[1] = keys.back();
        mine.id[0]  = id_of.at(p.cell.front()).to_binary<2>();
        mine.id[1]  = id_of.at(p.cell.back()).to_binary<2>();
      }
    const auto  all    = gather_in_rank_order(std::vector<Ends>{mine}, communicator);
    const Ends *before = nullptr;
    for (std::size_t r = 0; r < all.size(); ++r)
      {
        if (all[r].n == 0)
          continue;
        if (before != nullptr &&
            !(before->key[1] < all[r].key[0] ||
              (before->key[1] == all[r].key[0] && dealii::CellId(before->id[1]) < dealii::CellId(all[r].id[0]))))
          throw std::invalid_argument("owned_particles: the particles of rank " + std::to_string(r) +
                                      " do not follow those of the ranks before in Hilbert order: the mesh's "
                                      "partition is not the particles' (impose_partition)");
        before = &all[r];
      }
    return owned;
  }

  Particles
  particle_range(const Particles &all, const std::uint64_t first, const std::uint64_t last)
  {
    Particles p;
    p.thickness = all.thickness;
    p.cell.assign(all.cell.begin() + first, all.cell.begin() + last);
    p.position.assign(all.position.begin() + 2 * first, all.position.begin() + 2 * last);
    p.area.assign(all.area.begin() + first, all.area.begin() + last);
    p.volume.assign(all.volume.begin() + first, all.volume.begin() + last);
    p.radius.assign(all.radius.begin() + first, all.radius.begin() + last);
    return p;
  }

  namespace
  {
    /// What a rank sends of a particle that may be another rank's ghost.
    struct GhostRecord
    {
      std::uint64_t gid;
      double        x[2];
      double        area;

      template <class Archive>
      void
      serialize(Archive &archive, const unsigned int)
      {
        archive &gid &x &area;
      }
    };

    using Box = std::array<double, 4>; // x_min, y_min, x_max, y_max

    Box
    bounding_box(const Particles &p, const unsigned int begin, const unsigned int end)
    {
      Box b{1e300, 1e300, -1e300, -1e300};
      for (unsigned int i = begin; i < end; ++i)
        for (unsigned int d = 0; d < 2; ++d)
          {
            b[d]     = std::min(b[d], p.position[2 * i + d]);
            b[2 + d] = std::max(b[2 + d], p.position[2 * i + d]);
          }
      return b;
    }

    bool
    overlap(const Box &a, const Box &b, const double reach)
    {
      return a[0] - reach <= b[2] && b[0] <= a[2] + reach && a[1] - reach <= b[3] && b[1] <= a[3] + reach;
    }

    /// Boxes per rank: its owned particles in this many consecutive chunks (Hilbert pieces: compact).
    constexpr unsigned int boxes_per_rank = 8;
  } // namespace

  LocalParticles
  distribute(const Particles &owned, const std::uint64_t first_owned, const double horizon, const MPI_Comm communicator)
  {
    namespace MPI           = dealii::Utilities::MPI;
    const unsigned int rank = MPI::this_mpi_process(communicator);
    const unsigned int n    = owned.size();
    const double       r_max =
      MPI::max(n == 0 ? 0. : *std::max_element(owned.radius.begin(), owned.radius.end()), communicator);
    // serial families search delta + R_max and keep |xi| < delta + max(R_i, R_j);
    // the boxes are widened a little more so that rounding cannot lose a candidate
    const double reach = (horizon + r_max) * (1 + 1e-9);

    std::vector<Box> mine;
    for (unsigned int c = 0; c < boxes_per_rank; ++c)
      {
        const unsigned int begin = static_cast<unsigned int>(std::uint64_t(n) * c / boxes_per_rank),
                           end   = static_cast<unsigned int>(std::uint64_t(n) * (c + 1) / boxes_per_rank);
        if (end > begin)
          mine.push_back(bounding_box(owned, begin, end));
      }
    const std::vector<std::vector<Box>> boxes = MPI::all_gather(communicator, mine);

    // each owned particle within reach of another rank's box goes there once
    std::map<unsigned int, std::vector<GhostRecord>> send;
    for (unsigned int c = 0; c < boxes_per_rank; ++c)
      {
        const unsigned int begin = static_cast<unsigned int>(std::uint64_t(n) * c / boxes_per_rank),
                           end   = static_cast<unsigned int>(std::uint64_t(n) * (c + 1) / boxes_per_rank);
        if (end == begin)
          continue;
        const Box chunk = bounding_box(owned, begin, end);
        for (unsigned int r = 0; r < boxes.size(); ++r)
          {
            if (r == rank)
              continue;
            std::vector<Box> near;
            for (const Box &b : boxes[r])
              if (overlap(chunk, b, reach))
                near.push_back(b);
            if (near.empty())
              continue;
            auto &records = send[r];
            for (unsigned int i = begin; i < end; ++i)
              {
                const Box point{owned.position[2 * i], owned.position[2 * i + 1], owned.position[2 * i],
                                owned.position[2 * i + 1]};
                if (std::any_of(near.begin(), near.end(), [&](const Box &b) { return overlap(point, b, reach); }))
                  records.push_back(
                    {first_owned + i, {owned.position[2 * i], owned.position[2 * i + 1]}, owned.area[i]});
              }
          }
      }
    std::vector<GhostRecord> candidates;
    for (const auto &[source, records] : MPI::some_to_some(communicator, send))
      candidates.insert(candidates.end(), records.begin(), records.end());
    std::sort(candidates.begin(), candidates.end(),
              [](const GhostRecord &a, const GhostRecord &b) { return a.gid < b.gid; });

    // owned particles and candidates in one cloud: the serial search and criterion
    const unsigned int         n_candidates = static_cast<unsigned int>(candidates.size());
    std::vector<double>        position(owned.position);
    std::vector<double>        radius(owned.radius);
    std::vector<std::uint64_t> gid(n + n_candidates);
    for (unsigned int i = 0; i < n; ++i)
      gid[i] = first_owned + i;
    for (unsigned int k = 0; k < n_candidates; ++k)
      {
        position.push_back(candidates[k].x[0]);
        position.push_back(candidates[k].x[1]);
        radius.push_back(std::sqrt(candidates[k].area / M_PI)); // as make_particles
        gid[n + k] = candidates[k].gid;
      }
    PointCloud cloud{position};
    KdTree     tree(2, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(16));
    tree.buildIndex();
    std::vector<std::vector<unsigned int>> rows(n); // cloud indices, in gid order
    const double                           search_radius = horizon + r_max;
    parallel::for_each_range(n, [&](const std::size_t begin, const std::size_t end) {
      std::vector<std::pair<unsigned int, double>> found;
      nanoflann::SearchParams                      params(32, 0, false);
      for (std::size_t i = begin; i < end; ++i)
        {
          found.clear();
          tree.radiusSearch(&position[2 * i], search_radius * search_radius, found, params);
          auto &row = rows[i];
          for (const auto &[j, distance_squared] : found)
            if (j != i && std::sqrt(distance_squared) < horizon + std::max(radius[i], radius[j]))
              row.push_back(j);
          std::sort(row.begin(), row.end(),
                    [&](const unsigned int a, const unsigned int b) { return gid[a] < gid[b]; });
        }
    });

    // ghosts: the referenced candidates, in gid order after the owned particles
    std::vector<unsigned int> local_of_candidate(n_candidates, 0);
    for (const auto &row : rows)
      for (const unsigned int j : row)
        if (j >= n)
          local_of_candidate[j - n] = 1;
    LocalParticles local;
    local.first_owned = first_owned;
    local.n_owned     = n;
    for (unsigned int k = 0; k < n_candidates; ++k)
      if (local_of_candidate[k] != 0)
        {
          local_of_candidate[k] = n + local.n_ghosts();
          local.ghost_gid.push_back(candidates[k].gid);
        }

    Particles &p = local.particles;
    p            = owned;
    p.particle_of_cell.clear(); // the owned cells' particles are local = gid - first_owned
    for (unsigned int k = 0; k < n_candidates; ++k)
      if (local_of_candidate[k] != 0)
        {
          p.position.push_back(candidates[k].x[0]);
          p.position.push_back(candidates[k].x[1]);
          p.area.push_back(candidates[k].area);
          p.volume.push_back(candidates[k].area * owned.thickness);
          p.radius.push_back(radius[n + k]);
        }

    Family &family = local.family;
    family.horizon = horizon;
    family.offsets.assign(n + 1, 0);
    for (unsigned int i = 0; i < n; ++i)
      family.offsets[i + 1] = family.offsets[i] + rows[i].size();
    family.neighbours.reserve(family.offsets[n]);
    for (const auto &row : rows)
      for (const unsigned int j : row)
        family.neighbours.push_back(j < n ? j : local_of_candidate[j - n]);
    return local;
  }

  namespace
  {
    dealii::IndexSet
    component_indices(const std::uint64_t n_global, const unsigned int components, const std::uint64_t first,
                      const std::uint64_t count, const std::vector<std::uint64_t> &ghosts)
    {
      if (components * n_global > std::numeric_limits<dealii::types::global_dof_index>::max())
        throw std::runtime_error("the particle halo indexes " + std::to_string(components * n_global) +
                                 " values: more than deal.II's 32-bit global indices hold");
      dealii::IndexSet set(components * n_global);
      if (count > 0)
        set.add_range(components * first, components * (first + count));
      std::vector<dealii::types::global_dof_index> indices;
      for (const std::uint64_t g : ghosts)
        for (unsigned int c = 0; c < components; ++c)
          indices.push_back(components * g + c);
      set.add_indices(indices.begin(), indices.end());
      set.compress();
      return set;
    }
  } // namespace

  Halo::Halo(const LocalParticles &local, const MPI_Comm communicator)
    : comm(communicator)
    , n_global(dealii::Utilities::MPI::sum<std::uint64_t>(local.n_owned, communicator))
    , first_owned(local.first_owned)
    , n_owned(local.n_owned)
    , ghost_gid(local.ghost_gid)
  {}

  const dealii::Utilities::MPI::Partitioner &
  Halo::partitioner(const unsigned int components) const
  {
    auto &p = partitioners[components];
    if (!p)
      p = std::make_unique<dealii::Utilities::MPI::Partitioner>(
        component_indices(n_global, components, first_owned, n_owned, {}),
        component_indices(n_global, components, first_owned, 0, ghost_gid), comm);
    return *p;
  }

  unsigned int
  Halo::n_source_ranks() const
  {
    return static_cast<unsigned int>(partitioner(1).ghost_targets().size());
  }

  void
  Halo::update_ghosts(std::vector<double> &values, const unsigned int components) const
  {
    const std::size_t n_values = std::size_t(components) * (n_owned + ghost_gid.size());
    if (values.size() != n_values)
      throw std::logic_error("Halo::update_ghosts: " + std::to_string(values.size()) + " values for " +
                             std::to_string(n_owned) + " owned and " + std::to_string(ghost_gid.size()) +
                             " ghost particles of " + std::to_string(components));
    int ranks = 1;
    MPI_Comm_size(comm, &ranks);
    if (ranks == 1)
      return;
    const auto &p = partitioner(components);
    buffer.resize(p.n_import_indices());
    std::vector<MPI_Request>        requests;
    const unsigned int              n_owned_values = components * n_owned;
    const dealii::ArrayView<double> ghosts(values.data() + n_owned_values, values.size() - n_owned_values);
    p.export_to_ghosted_array_start<double>(0, dealii::ArrayView<const double>(values.data(), n_owned_values),
                                            dealii::ArrayView<double>(buffer.data(), buffer.size()), ghosts, requests);
    p.export_to_ghosted_array_finish<double>(ghosts, requests);
  }
} // namespace pdfe::pd
