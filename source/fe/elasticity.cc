// Plane-stress linear elasticity (deal.II step-8 structure) as the FE
// reference of the PD fracture model, and point evaluation of displacement
// and stress fields on a quad mesh.
#include <pdfe/base/exceptions.h>
#include <pdfe/base/rigid_mode_amg.h>
#include <pdfe/base/rigid_pins.h>
#include <pdfe/base/stop_signal.h>
#include <pdfe/fe/elasticity.h>
#include <pdfe/fe/fe_values.h>
#include <pdfe/fe/mesh_copy.h>

#include <deal.II/base/geometry_info.h>
#include <deal.II/base/quadrature_lib.h>
// GCC 12 sees a potential null dereference in WorkStream's item buffer
// (work_stream.h:385, inlined): a false positive in the library's code
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wnull-dereference"
#include <deal.II/base/work_stream.h>
#pragma GCC diagnostic pop
#include <deal.II/dofs/dof_renumbering.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q_cache.h>
#include <deal.II/grid/filtered_iterator.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/grid_tools_cache.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/sparsity_tools.h>
#include <deal.II/lac/solver_cg.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iterator>
#include <limits>
#include <set>
#include <sstream>

namespace pdfe::fe
{
  using namespace dealii;

  namespace
  {
    /// A SolverControl that a stop request (SIGINT, SIGTERM) ends with StopRequested.
    class StoppableControl : public SolverControl
    {
    public:
      using SolverControl::SolverControl;

      State
      check(const unsigned int step, const double value) override
      {
        throw_if_stop_requested();
        return SolverControl::check(step, value);
      }
    };

    using Clock    = std::chrono::steady_clock;
    using TriaCell = Triangulation<2>::active_cell_iterator;

    double
    seconds_since(const Clock::time_point start)
    {
      return std::chrono::duration<double>(Clock::now() - start).count();
    }

    /// The DoFHandler view of the triangulation cell @p cell.
    DoFHandler<2>::active_cell_iterator
    dof_cell(const DoFHandler<2> &dofs, const TriaCell &cell)
    {
      return {&dofs.get_triangulation(), cell->level(), cell->index(), &dofs};
    }

    /// CG is preconditioned by AMG, so this many iterations means it failed.
    constexpr unsigned int max_cg_iterations = 2000;

    /// How far outside its closest cell [unit-cell lengths] a point may lie
    /// and still take the extrapolated cell polynomial.
    constexpr double max_extrapolation = 0.5;

    /// A cell and the unit-cell coordinates of a point in (or near) it.
    struct Located
    {
      TriaCell cell;
      Point<2> unit;
    };

    /**
     * For a point that no cell contains: the nearest point among the cells
     * at the nearest vertex and their neighbours, each cell's nearest point
     * taken as the projection onto the unit cell (exact for parallelograms,
     * close otherwise). The vertex itself is a candidate too, which covers
     * points so far away that the mapping's inverse is meaningless or fails.
     * Within max_extrapolation the unprojected unit point is kept.
     */
    Located
    locate_outside(const GridTools::Cache<2> &cache, const Point<2> &point)
    {
      std::vector<std::pair<Point<2>, unsigned int>> nearest;
      cache.get_used_vertices_rtree().query(boost::geometry::index::nearest(point, 1), std::back_inserter(nearest));
      Assert(!nearest.empty(), ExcInternalError());
      const unsigned int vertex          = nearest.front().second;
      const auto        &cells_at_vertex = cache.get_vertex_to_cell_map()[vertex];
      std::set<TriaCell> candidates(cells_at_vertex.begin(), cells_at_vertex.end());
      for (const auto &cell : cells_at_vertex)
        {
          std::vector<TriaCell> neighbours;
          GridTools::get_active_neighbors<Triangulation<2>>(cell, neighbours);
          candidates.insert(neighbours.begin(), neighbours.end());
        }

      const Mapping<2> &mapping = cache.get_mapping();
      Located           best{*cells_at_vertex.begin(), Point<2>()};
      for (const auto v : best.cell->vertex_indices())
        if (best.cell->vertex_index(v) == vertex)
          best.unit = GeometryInfo<2>::unit_cell_vertex(v);
      double best_distance = point.distance(nearest.front().first);
      for (const auto &cell : candidates)
        try
          {
            const Point<2> unit      = mapping.transform_real_to_unit_cell(cell, point);
            const Point<2> projected = GeometryInfo<2>::project_to_unit_cell(unit);
            const double   distance  = point.distance(mapping.transform_unit_to_real_cell(cell, projected));
            // the tolerance keeps the vertex on a tie: its value is exact
            if (distance < best_distance * (1 - 1e-12))
              {
                best_distance = distance;
                best = {cell, GeometryInfo<2>::distance_to_unit_cell(unit) <= max_extrapolation ? unit : projected};
              }
          }
        catch (const Mapping<2>::ExcTransformationFailed &)
          {
            // the point is too far from this cell for the mapping's Newton
            // iteration: it is not the nearest cell
          }
      return best;
    }

    /// The cell around @p point, searched from @p hint, or locate_outside().
    Located
    locate(const GridTools::Cache<2> &cache, const Point<2> &point, const TriaCell &hint)
    {
      // not found: the end() iterator
      const auto found = GridTools::find_active_cell_around_point(cache, point, hint);
      if (found.first.state() == IteratorState::valid)
        return {found.first, found.second};
      return locate_outside(cache, point);
    }

    /// The first two components of the field with cell values @p local at @p unit.
    Tensor<1, 2>
    value_at(const FiniteElement<2> &fe, const Vector<double> &local, const Point<2> &unit)
    {
      // A Lagrange shape function has the same value in the real cell as in
      // the unit cell, so no mapping is needed.
      Tensor<1, 2> u;
      for (unsigned int i = 0; i < fe.n_dofs_per_cell(); ++i)
        if (fe.is_primitive(i))
          {
            const unsigned int c = fe.system_to_component_index(i).first;
            if (c < 2)
              u[c] += local[i] * fe.shape_value(i, unit);
          }
        else
          for (unsigned int c = 0; c < 2; ++c)
            u[c] += local[i] * fe.shape_value_component(i, unit, c);
      return u;
    }

    void
    check_field(const DoFHandler<2> &dofs, const Vector<double> &field)
    {
      AssertThrow(dofs.get_fe().n_components() >= 2, ExcMessage("the displacement field needs two components"));
      AssertThrow(field.size() == dofs.n_dofs(), ExcDimensionMismatch(field.size(), dofs.n_dofs()));
    }

    /**
     * One thread's FEValues (reinitialised by reinit_afresh(), so that the
     * matrix is the same for any number of threads) and work arrays for the
     * cell matrices.
     */
    struct AssemblyScratch
    {
      AssemblyScratch(const Mapping<2> &mapping, const FiniteElement<2> &fe, const Quadrature<2> &quadrature)
        : mapping(mapping)
        , quadrature(quadrature)
        , fe_values(std::make_unique<FEValues<2>>(mapping, fe, quadrature, update_gradients | update_JxW_values))
        , strain(fe.n_dofs_per_cell())
        , sigma(fe.n_dofs_per_cell())
      {}
      // WorkStream copies the scratch for each thread; FEValues is not copyable
      AssemblyScratch(const AssemblyScratch &other)
        : AssemblyScratch(other.mapping, other.fe_values->get_fe(), other.quadrature)
      {}

      const Mapping<2>                  &mapping;
      const Quadrature<2>                quadrature;
      std::unique_ptr<FEValues<2>>       fe_values;
      std::vector<SymmetricTensor<2, 2>> strain; ///< of each shape function at one point
      std::vector<SymmetricTensor<2, 2>> sigma;
    };

    /// One cell's matrix and DoFs, from the worker to the copier.
    struct CellMatrix
    {
      explicit CellMatrix(const unsigned int n)
        : matrix(n, n)
        , rhs(n)
        , dof_indices(n)
      {}

      FullMatrix<double>                   matrix;
      Vector<double>                       rhs; ///< zero: the loads are tractions and prescribed values
      std::vector<types::global_dof_index> dof_indices;
    };

    /// The plane-stress stiffness of @p cell times the thickness (doc/theory.md §7) into @p local, with its DoFs.
    void
    cell_matrix(const DoFHandler<2>::active_cell_iterator &cell, const scene::Material &material,
                AssemblyScratch &scratch, CellMatrix &local)
    {
      const FEValuesExtractors::Vector u(0);
      reinit_afresh(scratch.fe_values, cell);
      const FEValues<2> &fe_values = *scratch.fe_values;
      const unsigned int n         = fe_values.dofs_per_cell;
      local.matrix                 = 0;
      for (const unsigned int q : fe_values.quadrature_point_indices())
        {
          for (unsigned int i = 0; i < n; ++i)
            {
              scratch.strain[i] = fe_values[u].symmetric_gradient(i, q);
              scratch.sigma[i]  = stress(material, scratch.strain[i]);
            }
          const double dV = material.thickness * fe_values.JxW(q);
          for (unsigned int i = 0; i < n; ++i)
            for (unsigned int j = 0; j <= i; ++j)
              local.matrix(i, j) += scratch.strain[i] * scratch.sigma[j] * dV;
        }
      for (unsigned int i = 0; i < n; ++i)
        for (unsigned int j = i + 1; j < n; ++j)
          local.matrix(i, j) = local.matrix(j, i);
      cell->get_dof_indices(local.dof_indices);
    }
  } // namespace

  // ------------------------------------------------------------ Parameters

  void
  Parameters::declare_parameters(ParameterHandler &prm)
  {
    using Patterns::Anything;
    using Patterns::Double;
    prm.enter_subsection("FE reference");
    prm.declare_entry("Enabled", "true", Anything(), "Solve the plane-stress FE reference problem (true or false).");
    prm.declare_entry("Degree", "2", Anything(),
                      "Polynomial degree p of the displacement elements FE_Q(p)^2 "
                      "and of the mapping MappingQ(p): 1 or 2. With 2 the mesh "
                      "follows a curved hole edge and stress concentrations are "
                      "resolved far better.");
    prm.declare_entry("Refinements", "1", Anything(),
                      "Global refinements of the scene mesh for the FE solve "
                      "only, 0 to " +
                        std::to_string(max_refinements) +
                        "; each halves the cell size [m] and quadruples the "
                        "number of unknowns. The PD particles stay on the "
                        "unrefined mesh.");
    prm.declare_entry("Solver tolerance", "1e-10", Double(),
                      "Relative residual |r|/|b| [-] at which the CG iteration "
                      "stops, in (0, 1).");
    prm.declare_entry("Preconditioner", "amg-rigid", Anything(),
                      "The near null space of the smoothed-aggregation AMG (Trilinos "
                      "ML) that preconditions CG: amg-rigid = the three rigid-body "
                      "modes (translations and rotation; about 4 times fewer "
                      "iterations); amg-translations = the two translations only "
                      "(the FE reference before issue 15, kept for comparison).");
    prm.leave_subsection();
  }

  void
  Parameters::parse_parameters(scene::Entries &entries)
  {
    entries.enter_subsection("FE reference");
    // The text is checked here because ParameterHandler::get_bool and
    // get_integer throw deal.II exceptions, not InputError, on bad text.
    const std::string enabled_text = entries.get("Enabled");
    if (enabled_text != "true" && enabled_text != "false" && enabled_text != "yes" && enabled_text != "no")
      entries.fail("Enabled", "must be true or false");
    enabled = entries.get_bool("Enabled");

    const std::string degree_text = entries.get("Degree");
    if (degree_text != "1" && degree_text != "2")
      entries.fail("Degree", "must be 1 or 2 (the degree of FE_Q and MappingQ)");
    degree = degree_text == "1" ? 1 : 2;

    const std::string refinements_text = entries.get("Refinements");
    if (refinements_text.empty() || refinements_text.size() > 2 ||
        refinements_text.find_first_not_of("0123456789") != std::string::npos ||
        std::stoul(refinements_text) > max_refinements)
      entries.fail("Refinements", "must be a whole number from 0 to " + std::to_string(max_refinements));
    refinements = static_cast<unsigned int>(std::stoul(refinements_text));

    tolerance = entries.get_double_above("Solver tolerance", 0);
    if (!(tolerance < 1))
      entries.fail("Solver tolerance", "must be < 1 (a relative residual)");

    const std::string preconditioner_text = entries.get("Preconditioner");
    const auto       &names               = enum_table<Preconditioner>();
    if (std::none_of(names.begin(), names.end(), [&](const auto &name) { return preconditioner_text == name.second; }))
      entries.fail("Preconditioner", "must be amg-rigid or amg-translations");
    preconditioner = enum_value<Preconditioner>(preconditioner_text);
    entries.leave_subsection();
  }

  // ------------------------------------------------------ ElasticitySolver

  /// The assembled system; Trilinos types stay out of the header.
  struct ElasticitySolver::LinearSystem
  {
    TrilinosWrappers::SparseMatrix matrix;
    TrilinosWrappers::MPI::Vector  rhs;
  };

  ElasticitySolver::ElasticitySolver(const Triangulation<2> &mesh, const Parameters &parameters,
                                     const scene::Material &material, const scene::Loads &loads,
                                     const MPI_Comm communicator)
    : parameters(parameters)
    , material(material)
    , loads(loads)
    , communicator(communicator)
    , fe(FE_Q<2>(parameters.degree), 2)
    , dofs(tria)
    , system(std::make_shared<LinearSystem>())
  {
    Assert(parameters.degree >= 1, ExcMessage("degree must be at least 1"));
    const auto start = Clock::now();
    copy_mesh(mesh, tria);
    tria.refine_global(parameters.refinements);
    // The mapping's support points, which on a curved cell come from the
    // manifolds, computed once for all cells: point location on the FE mesh
    // (the FE -> PD transfer) is then about twice as fast.
    auto cached = std::make_unique<MappingQCache<2>>(parameters.degree);
    cached->initialize(MappingQ<2>(parameters.degree), tria);
    mapping_q           = std::move(cached);
    stats.setup_seconds = seconds_since(start);
  }

  void
  ElasticitySolver::run()
  {
    setup_system();
    assemble_system();
    solve();
    compute_reaction();
  }

  void
  ElasticitySolver::setup_system()
  {
    const auto start = Clock::now();
    // With more than one rank: subdomains in z-order, and the DoFs numbered
    // subdomain by subdomain, so that each rank owns a contiguous range
    const unsigned int ranks = Utilities::MPI::n_mpi_processes(communicator);
    const unsigned int rank  = Utilities::MPI::this_mpi_process(communicator);
    if (ranks > 1)
      GridTools::partition_triangulation_zorder(ranks, tria);
    dofs.distribute_dofs(fe);
    if (ranks > 1)
      DoFRenumbering::subdomain_wise(dofs);
    stats.n_dofs = dofs.n_dofs();
    owned_dofs = ranks > 1 ? DoFTools::locally_owned_dofs_per_subdomain(dofs)[rank] : complete_index_set(dofs.n_dofs());
    stats.n_owned_dofs = owned_dofs.n_elements();

    // Hanging nodes first: a boundary DoF is never hanging, and close()
    // resolves hanging nodes whose masters carry prescribed values.
    constraints.clear();
    DoFTools::make_hanging_node_constraints(dofs, constraints);
    std::vector<PrescribedDoF> prescribed;
    holder.assign(dofs.n_dofs(), numbers::invalid_unsigned_int);
    for (unsigned int k = 0; k < loads.displacements.size(); ++k)
      constrain_prescribed_displacement(k, prescribed);
    pin_free_rigid_motions(prescribed);
    constraints.close();

    // The rows of the DoFs this rank owns, from its cells and (through
    // distribute_sparsity_pattern) its neighbours' (step-40). The constraints
    // above are all of them on every rank, so that every rank can distribute
    // the whole solution. The rows this rank's cells write to: their DoFs,
    // and the masters of their hanging DoFs, which may lie on a cell of
    // another rank.
    IndexSet relevant(dofs.n_dofs());
    {
      std::vector<types::global_dof_index> indices(fe.n_dofs_per_cell()), all;
      for (const auto &cell : dofs.active_cell_iterators())
        if (cell->subdomain_id() == rank)
          {
            cell->get_dof_indices(indices);
            for (const auto dof : indices)
              {
                all.push_back(dof);
                if (const auto *masters = constraints.get_constraint_entries(dof))
                  for (const auto &[master, weight] : *masters)
                    all.push_back(master);
              }
          }
      std::sort(all.begin(), all.end());
      all.erase(std::unique(all.begin(), all.end()), all.end());
      relevant.add_indices(all.begin(), all.end());
    }
    DynamicSparsityPattern sparsity(relevant);
    DoFTools::make_sparsity_pattern(dofs, sparsity, constraints,
                                    /*keep_constrained_dofs=*/false, rank);
    SparsityTools::distribute_sparsity_pattern(sparsity, owned_dofs, communicator, relevant);
    // Only the owned rows go to Trilinos: the entries of other rows are then
    // sent by Epetra_FECrsMatrix at every rank's compress(). (With the rows
    // of other ranks in it, deal.II 9.4 builds an export of them that is
    // collective on the ranks that have such rows only: on 3 ranks, the
    // first owns all DoFs of its cells, and compress() hung.)
    DynamicSparsityPattern               owned_rows(dofs.n_dofs(), dofs.n_dofs(), owned_dofs);
    std::vector<types::global_dof_index> columns;
    for (const auto row : owned_dofs)
      {
        columns.clear();
        for (auto entry = sparsity.begin(row); entry != sparsity.end(row); ++entry)
          columns.push_back(entry->column());
        owned_rows.add_entries(row, columns.begin(), columns.end(), /*indices_are_sorted=*/true);
      }
    system->matrix.reinit(owned_dofs, owned_dofs, owned_rows, communicator);
    system->rhs.reinit(owned_dofs, communicator);
    displacement.reinit(dofs.n_dofs());
    stats.setup_seconds += seconds_since(start);
  }

  void
  ElasticitySolver::constrain_prescribed_displacement(const unsigned int k, std::vector<PrescribedDoF> &prescribed)
  {
    const scene::DisplacementLoad &load = loads.displacements[k];
    // The DoFs of the selected faces themselves, rather than
    // interpolate_boundary_values by id, so that a geometric selector such
    // as y=max works on any mesh. MappingQ(p) puts the support points of a
    // curved face on the manifold.
    if (load.at_point)
      {
        // the vertex nearest the point: a pin or a roller
        types::global_dof_index vertex_dofs[2] = {0, 0};
        Point<2>                vertex;
        double                  best = std::numeric_limits<double>::max();
        for (const auto &cell : dofs.active_cell_iterators())
          for (const unsigned int v : cell->vertex_indices())
            if (const double d = cell->vertex(v).distance(load.point); d < best)
              {
                best   = d;
                vertex = cell->vertex(v);
                for (unsigned int c = 0; c < 2; ++c)
                  vertex_dofs[c] = cell->vertex_dof_index(v, c);
              }
        for (unsigned int c = 0; c < 2; ++c)
          if (load.constrains(c) && !constraints.is_constrained(vertex_dofs[c]))
            {
              constraints.add_line(vertex_dofs[c]);
              constraints.set_inhomogeneity(vertex_dofs[c], load.value(vertex, c, 1.));
              prescribed.emplace_back(vertex, c);
              holder[vertex_dofs[c]] = k;
            }
        return;
      }
    const auto &unit_support_points = fe.get_unit_support_points();
    FEValues<2> support_points(*mapping_q, fe, Quadrature<2>(unit_support_points), update_quadrature_points);
    std::vector<types::global_dof_index> dof_indices(fe.n_dofs_per_cell());
    for (const auto &[cell, face] : load.boundary.select(tria))
      {
        const auto cell_dofs = dof_cell(dofs, cell);
        support_points.reinit(cell_dofs);
        cell_dofs->get_dof_indices(dof_indices);
        for (unsigned int i = 0; i < fe.n_dofs_per_cell(); ++i)
          {
            const unsigned int component = fe.system_to_component_index(i).first;
            // a DoF shared by two loads keeps the value of the first one
            if (!fe.has_support_on_face(i, face) || !load.constrains(component) ||
                constraints.is_constrained(dof_indices[i]))
              continue;
            const Point<2> &x = support_points.quadrature_point(i);
            constraints.add_line(dof_indices[i]);
            constraints.set_inhomogeneity(dof_indices[i], load.value(x, component, 1.));
            prescribed.emplace_back(x, component);
            holder[dof_indices[i]] = k;
          }
      }
  }

  void
  ElasticitySolver::pin_free_rigid_motions(const std::vector<PrescribedDoF> &prescribed)
  {
    // the unconstrained vertex DoFs are the candidates (rigid_motion_pins)
    const unsigned int                                  dofs_per_vertex = fe.n_dofs_per_vertex();
    std::vector<std::array<types::global_dof_index, 2>> vertex_dofs(tria.n_vertices(), {numbers::invalid_dof_index,
                                                                                        numbers::invalid_dof_index});
    for (const auto &cell : dofs.active_cell_iterators())
      for (const auto v : cell->vertex_indices())
        for (unsigned int i = 0; i < dofs_per_vertex; ++i)
          {
            const unsigned int component = fe.system_to_component_index(v * dofs_per_vertex + i).first;
            const auto         dof       = cell->vertex_dof_index(v, i);
            if (component < 2 && !constraints.is_constrained(dof))
              vertex_dofs[cell->vertex_index(v)][component] = dof;
          }
    std::vector<std::uint8_t> can_pin(2 * vertex_dofs.size());
    for (std::size_t v = 0; v < vertex_dofs.size(); ++v)
      for (unsigned int c = 0; c < 2; ++c)
        can_pin[2 * v + c] = vertex_dofs[v][c] != numbers::invalid_dof_index;

    const RigidPins pins = rigid_motion_pins(tria.get_vertices(), can_pin, prescribed);
    for (const auto &pin : pins.pins)
      {
        constraints.add_line(vertex_dofs[pin.point][pin.component]);
        holder[vertex_dofs[pin.point][pin.component]] = static_cast<unsigned int>(loads.displacements.size());
      }
    stats.n_pinned_dofs = pins.pins.size();
    AssertThrow(pins.complete, ExcMessage("FE reference: could not remove the rigid motions"));
  }

  void
  ElasticitySolver::assemble_system()
  {
    const auto start = Clock::now();
    // Stiffness per unit area times the thickness, as the tractions below.
    // Cells in parallel, each into its own CellMatrix; WorkStream's copier
    // adds them to the global matrix one at a time in cell order, so the
    // sums, and the solution, are bitwise the same for any number of
    // threads (doc/theory.md §7, §15).
    const auto local_matrix  = [&](const DoFHandler<2>::active_cell_iterator &cell, AssemblyScratch &scratch,
                                  CellMatrix &local) { cell_matrix(cell, material, scratch, local); };
    const auto add_to_global = [&](const CellMatrix &local) {
      // with the matrix, so that prescribed values enter the right-hand side
      constraints.distribute_local_to_global(local.matrix, local.rhs, local.dof_indices, system->matrix, system->rhs);
    };
    // this rank's cells; rows of DoFs on a cell of the next rank are sent at compress()
    using OwnCell = FilteredIterator<DoFHandler<2>::active_cell_iterator>;
    const IteratorFilters::SubdomainEqualTo own(Utilities::MPI::this_mpi_process(communicator));
    WorkStream::run(OwnCell(own, dofs.begin_active()), OwnCell(own, dofs.end()), local_matrix, add_to_global,
                    AssemblyScratch(*mapping_q, fe, QGauss<2>(fe.degree + 1)), CellMatrix(fe.n_dofs_per_cell()));
    assemble_tractions();
    system->matrix.compress(VectorOperation::add);
    system->rhs.compress(VectorOperation::add);
    stats.assemble_seconds = seconds_since(start);
  }

  void
  ElasticitySolver::assemble_tractions()
  {
    for_each_traction_face(false, [&](const std::vector<types::global_dof_index> &dof_indices,
                                      const Vector<double>                       &face_rhs) {
      constraints.distribute_local_to_global(face_rhs, dof_indices, system->rhs);
    });
  }

  void
  ElasticitySolver::for_each_traction_face(
    const bool                                                                                       all_cells,
    const std::function<void(const std::vector<types::global_dof_index> &, const Vector<double> &)> &add) const
  {
    const QGauss<1> quadrature(fe.degree + 1);
    FEFaceValues<2> face_values(*mapping_q, fe, quadrature, update_values | update_normal_vectors | update_JxW_values);
    const unsigned int                   n = fe.n_dofs_per_cell();
    Vector<double>                       face_rhs(n);
    std::vector<types::global_dof_index> dof_indices(n);
    const FEValuesExtractors::Vector     u(0);
    for (const auto &load : loads.tractions)
      for (const auto &[cell, face] : load.boundary.select(tria))
        {
          if (!all_cells && cell->subdomain_id() != Utilities::MPI::this_mpi_process(communicator))
            continue;
          const auto cell_dofs = dof_cell(dofs, cell);
          face_values.reinit(cell_dofs, face);
          face_rhs = 0;
          for (const unsigned int q : face_values.quadrature_point_indices())
            {
              // the normal of the mapped (curved) face at this point
              const Tensor<1, 2> force_per_area = material.thickness * load.traction(face_values.normal_vector(q));
              for (unsigned int i = 0; i < n; ++i)
                face_rhs(i) += force_per_area * face_values[u].value(i, q) * face_values.JxW(q);
            }
          cell_dofs->get_dof_indices(dof_indices);
          add(dof_indices, face_rhs);
        }
  }

  void
  ElasticitySolver::compute_reaction()
  {
    // K u - f on the held rows (doc/theory.md §9), from the cells with a held
    // DoF, itself or a master of a hanging one; in cell order on every rank,
    // each of which holds the whole solution
    const auto                n_dofs  = dofs.n_dofs();
    const auto                n_loads = static_cast<unsigned int>(loads.displacements.size());
    AffineConstraints<double> hanging;
    DoFTools::make_hanging_node_constraints(dofs, hanging);
    hanging.close();
    std::vector<std::uint8_t> needed(n_dofs, 0);
    for (types::global_dof_index d = 0; d < n_dofs; ++d)
      needed[d] = holder[d] != numbers::invalid_unsigned_int;
    for (const auto &line : hanging.get_lines())
      for (const auto &[master, weight] : line.entries)
        needed[line.index] = needed[line.index] || holder[master] != numbers::invalid_unsigned_int;

    const unsigned int        dpc = fe.n_dofs_per_cell();
    AssemblyScratch           scratch(*mapping_q, fe, QGauss<2>(fe.degree + 1));
    CellMatrix                local(dpc);
    Vector<double>            cell_u(dpc), cell_force(dpc);
    std::vector<double>       force(n_dofs, 0.);
    std::vector<unsigned int> component(n_dofs, 0);
    for (const auto &cell : dofs.active_cell_iterators())
      {
        cell->get_dof_indices(local.dof_indices);
        bool any = false;
        for (unsigned int i = 0; i < dpc; ++i)
          {
            component[local.dof_indices[i]] = fe.system_to_component_index(i).first;
            any                             = any || needed[local.dof_indices[i]];
          }
        if (!any)
          continue;
        cell_matrix(cell, material, scratch, local);
        for (unsigned int i = 0; i < dpc; ++i)
          cell_u[i] = displacement[local.dof_indices[i]];
        local.matrix.vmult(cell_force, cell_u);
        for (unsigned int i = 0; i < dpc; ++i)
          force[local.dof_indices[i]] += cell_force[i];
      }
    Reaction &r = support_reaction;
    r           = Reaction();
    r.supports.assign(n_loads, {{0, 0}});
    for_each_traction_face(true, [&](const std::vector<types::global_dof_index> &dof_indices,
                                     const Vector<double>                       &face_rhs) {
      for (unsigned int i = 0; i < dof_indices.size(); ++i)
        {
          r.add_load(fe.system_to_component_index(i).first, face_rhs[i]);
          force[dof_indices[i]] -= face_rhs[i];
        }
    });
    // a hanging DoF's row is its masters'
    for (const auto &line : hanging.get_lines())
      for (const auto &[master, weight] : line.entries)
        force[master] += weight * force[line.index];
    for (types::global_dof_index d = 0; d < n_dofs; ++d)
      if (holder[d] < n_loads)
        r.supports[holder[d]][component[d]] += force[d];
      else if (holder[d] == n_loads)
        r.pins[component[d]] += force[d];
  }

  std::vector<double>
  ElasticitySolver::dof_pair_positions() const
  {
    // Each support point carries the DoFs 2k (x) and 2k + 1 (y): FESystem
    // numbers the components of a DoF-carrying object consecutively, and a
    // vertex, edge or cell interior of FE_Q(1 or 2) has one support point.
    // Both DoFs of a support point have the same owner (a DoF's owner is a
    // subdomain of the object that carries it), so the owned ones pair up as well.
    for (auto range = owned_dofs.begin_intervals(); range != owned_dofs.end_intervals(); ++range)
      AssertThrow(*range->begin() % 2 == 0 && range->last() % 2 == 1,
                  ExcMessage("FE reference: a rank owns one DoF of a support point without the other"));
    std::vector<double> positions(owned_dofs.n_elements());
    FEValues<2> support_points(*mapping_q, fe, Quadrature<2>(fe.get_unit_support_points()), update_quadrature_points);
    std::vector<types::global_dof_index> dof_indices(fe.n_dofs_per_cell());
    for (const auto &cell : dofs.active_cell_iterators())
      {
        support_points.reinit(cell);
        cell->get_dof_indices(dof_indices);
        for (unsigned int i = 0; i < fe.n_dofs_per_cell(); ++i)
          {
            const unsigned int component = fe.system_to_component_index(i).first;
            Assert(dof_indices[i] % 2 == component, ExcInternalError());
            if (owned_dofs.is_element(dof_indices[i]))
              positions[owned_dofs.index_within_set(dof_indices[i])] = support_points.quadrature_point(i)[component];
          }
      }
    return positions;
  }

  void
  ElasticitySolver::solve()
  {
    const auto                        start = Clock::now();
    TrilinosWrappers::PreconditionAMG amg;
    if (parameters.preconditioner == Preconditioner::amg_rigid)
      {
        // The near null space of plane elasticity: both translations and
        // the rotation (doc/theory.md §7), aggregated in 2 x 2 nodal blocks.
        // Measured on B1 (doc/theory.md §7): the Q2 stencil makes aggregates
        // of ~36 nodes, so the smoother does more work: Chebyshev of degree
        // 4 and a W-cycle (nearly free: the coarse levels are 5 % of the
        // fine one) need 27-32 iterations at levels 3-6 against 38-43 for
        // degree 2 and a V-cycle at levels 3-4; a threshold > 0 only worsens
        // the aggregates.
        TrilinosWrappers::PreconditionAMG::AdditionalData amg_data;
        amg_data.elliptic              = true;
        amg_data.higher_order_elements = fe.degree > 1;
        amg_data.w_cycle               = true;
        amg_data.smoother_sweeps       = 4;
        amg_data.aggregation_threshold = 0;
        initialize_rigid_mode_amg(amg, system->matrix.trilinos_matrix(), amg_data, dof_pair_positions());
      }
    else
      {
        // Smoothed aggregation for a vector Laplacian-like operator: one
        // constant mode per displacement component.
        TrilinosWrappers::PreconditionAMG::AdditionalData amg_data;
        amg_data.elliptic              = true;
        amg_data.higher_order_elements = fe.degree > 1;
        amg_data.smoother_sweeps       = 2;
        amg_data.aggregation_threshold = 0.02;
        DoFTools::extract_constant_modes(dofs, fe.component_mask(FEValuesExtractors::Vector(0)),
                                         amg_data.constant_modes);
        amg.initialize(system->matrix, amg_data);
      }
    stats.amg_setup_seconds = seconds_since(start);

    TrilinosWrappers::MPI::Vector solution(system->rhs);
    solution              = 0;
    const double rhs_norm = system->rhs.l2_norm();
    // SolverCG would stop at once with a NaN tolerance
    if (!std::isfinite(rhs_norm))
      throw NumericalFailure("FE reference: the load vector is not finite");
    StoppableControl                        control(max_cg_iterations, parameters.tolerance * rhs_norm,
                                                    /*log_history=*/false, /*log_result=*/false);
    SolverCG<TrilinosWrappers::MPI::Vector> cg(control);
    try
      {
        cg.solve(system->matrix, solution, system->rhs, amg);
      }
    catch (const SolverControl::NoConvergence &failure)
      {
        std::ostringstream message;
        message << "FE reference: CG did not converge in " << failure.last_step << " iterations (relative residual "
                << failure.last_residual / rhs_norm << ", tolerance " << parameters.tolerance << ", " << dofs.n_dofs()
                << " DoFs)";
        throw NumericalFailure(message.str());
      }
    stats.cg_iterations = control.last_step();

    displacement = solution;
    constraints.distribute(displacement);
    if (!std::isfinite(displacement.l2_norm()))
      throw NumericalFailure("FE reference: the displacement is not finite");
    stats.solve_seconds = seconds_since(start);
  }

  // ------------------------------------------------------- free functions

  SymmetricTensor<2, 2>
  stress(const scene::Material &material, const SymmetricTensor<2, 2> &strain)
  {
    return material.lame_lambda() * trace(strain) * unit_symmetric_tensor<2>() + 2 * material.lame_mu() * strain;
  }

  std::vector<Tensor<1, 2>>
  displacement_at_points(const Mapping<2> &mapping, const DoFHandler<2> &dofs, const Vector<double> &field,
                         const std::vector<Point<2>> &points)
  {
    check_field(dofs, field);
    const GridTools::Cache<2> cache(dofs.get_triangulation(), mapping);
    const auto               &fe = dofs.get_fe();
    Vector<double>            local(fe.n_dofs_per_cell());
    TriaCell                  hint;
    std::vector<Tensor<1, 2>> values(points.size());
    for (std::size_t p = 0; p < points.size(); ++p)
      {
        const Located where = locate(cache, points[p], hint);
        if (hint.state() != IteratorState::valid || where.cell != hint)
          dof_cell(dofs, where.cell)->get_dof_values(field, local);
        hint      = where.cell;
        values[p] = value_at(fe, local, where.unit);
      }
    return values;
  }

  SymmetricTensor<2, 2>
  stress_at_point(const Mapping<2> &mapping, const DoFHandler<2> &dofs, const Vector<double> &field,
                  const scene::Material &material, const Point<2> &point)
  {
    check_field(dofs, field);
    // empty when no cell contains the point
    auto cells = GridTools::find_all_active_cells_around_point(mapping, dofs, point, 1e-10);
    if (cells.empty())
      {
        const GridTools::Cache<2> cache(dofs.get_triangulation(), mapping);
        const Located             where = locate_outside(cache, point);
        cells.emplace_back(dof_cell(dofs, where.cell), where.unit);
      }

    SymmetricTensor<2, 2>              sum;
    std::vector<SymmetricTensor<2, 2>> strain(1);
    for (const auto &[cell, unit] : cells)
      {
        FEValues<2> fe_values(mapping, dofs.get_fe(), Quadrature<2>(unit), update_gradients);
        fe_values.reinit(cell);
        fe_values[FEValuesExtractors::Vector(0)].get_function_symmetric_gradients(field, strain);
        sum += stress(material, strain[0]);
      }
    return sum / static_cast<double>(cells.size());
  }
} // namespace pdfe::fe
