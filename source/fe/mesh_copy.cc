#include <pdfe/fe/mesh_copy.h>

#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/manifold_lib.h>
#include <deal.II/grid/tria_accessor.h>
#include <deal.II/grid/tria_iterator.h>

#include <utility>
#include <vector>

namespace pdfe::fe
{
  using namespace dealii;

  namespace
  {
    using CellPair = std::pair<Triangulation<2>::cell_iterator, Triangulation<2>::cell_iterator>;

    /// The state of @p from (a cell of the source) given to its twin @p to.
    void
    copy_cell_data(const Triangulation<2>::cell_iterator &from, const Triangulation<2>::cell_iterator &to)
    {
      for (const auto v : from->vertex_indices())
        to->vertex(v) = from->vertex(v);
      to->set_material_id(from->material_id());
      to->set_manifold_id(from->manifold_id());
      for (const auto f : from->face_indices())
        {
          to->face(f)->set_manifold_id(from->face(f)->manifold_id());
          if (from->face(f)->at_boundary())
            to->face(f)->set_boundary_id(from->face(f)->boundary_id());
        }
    }
  } // namespace

  void
  copy_mesh(const Triangulation<2> &source, Triangulation<2> &target)
  {
    AssertThrow(target.n_levels() == 0, ExcMessage("the target mesh must be empty"));
    AssertThrow(source.n_levels() > 0, ExcMessage("the source mesh is empty"));

    auto [vertices, cells, subcell_data] = GridTools::get_coarse_mesh_description(source);
    target.create_triangulation(vertices, cells, subcell_data);

    for (const auto id : source.get_manifold_ids())
      {
        if (id == numbers::flat_manifold_id)
          continue;
        if (dynamic_cast<const TransfiniteInterpolationManifold<2> *>(&source.get_manifold(id)))
          {
            // set_manifold() stores a clone, which initialises itself on
            // target; target holds only its coarse level at this point
            TransfiniteInterpolationManifold<2> transfinite;
            transfinite.initialize(target);
            target.set_manifold(id, transfinite);
          }
        else
          target.set_manifold(id, source.get_manifold(id));
      }

    // Replay the refinement with every id flat: the new vertices are
    // overwritten below anyway, and a manifold asked for a midpoint of
    // distorted vertices may fail. The transfinite manifolds were
    // initialised above with the true ids, which are restored below.
    target.set_all_manifold_ids(numbers::flat_manifold_id);
    std::vector<CellPair> all_pairs;
    std::vector<CellPair> level;
    for (auto from = source.begin(0), to = target.begin(0); from != source.end(0); ++from, ++to)
      level.emplace_back(from, to);
    while (!level.empty())
      {
        all_pairs.insert(all_pairs.end(), level.begin(), level.end());
        bool refined = false;
        for (const auto &[from, to] : level)
          if (from->has_children())
            {
              to->set_refine_flag(from->refinement_case());
              refined = true;
            }
        if (!refined)
          break;
        target.execute_coarsening_and_refinement();

        std::vector<CellPair> next_level;
        for (const auto &[from, to] : level)
          if (from->has_children())
            for (unsigned int c = 0; c < from->n_children(); ++c)
              next_level.emplace_back(from->child(c), to->child(c));
        level = std::move(next_level);
      }
    for (const auto &[from, to] : all_pairs)
      copy_cell_data(from, to);

    AssertThrow(target.n_active_cells() == source.n_active_cells() &&
                  target.n_used_vertices() == source.n_used_vertices(),
                ExcMessage("copy_mesh: the refinement of the source could not be replayed"));
  }
} // namespace pdfe::fe
