// The PD/FE splice hybrid on one triangulation (doc/theory.md §17): unknowns,
// ghost interpolation N, layer reconstruction R, and the monolithic matrix
// with each unknown's own equation.
#include <pdfe/base/exceptions.h>
#include <pdfe/base/point_cloud.h>
#include <pdfe/coupling/splice.h>
#include <pdfe/fe/fe_values.h>

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_nothing.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/hp/fe_collection.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/lapack_full_matrix.h>
#include <deal.II/lac/sparse_direct.h>


#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <limits>
#include <numeric>

namespace pdfe::coupling
{
  namespace
  {
    /// Adds @p weight times @p e to @p sum, merging equal unknowns.
    void
    add_scaled(Expansion &sum, const Expansion &e, const double weight)
    {
      for (const auto &[unknown, w] : e)
        {
          const auto at = std::find_if(sum.begin(), sum.end(), [u = unknown](const auto &p) { return p.first == u; });
          if (at == sum.end())
            sum.emplace_back(unknown, weight * w);
          else
            at->second += weight * w;
        }
    }

    /**
     * The least-squares reconstruction (doc/theory.md §17.2) at @p y of the
     * nearest real particles: weights R_i with sum_i R_i p(x_i) = p(y) for
     * every polynomial p of degree <= @p degree. It takes 6 (degree 1) or 12
     * (degree 2) particles, more while the fit is ill-conditioned.
     */
    std::vector<std::pair<unsigned int, double>>
    reconstruction(const dealii::Point<2> &y, const std::vector<unsigned int> &real, const KdTree &tree,
                   const pd::Particles &particles, const unsigned int degree)
    {
      const unsigned int n_basis = degree == 1 ? 3 : 6;
      // only the nearest 8 * n_basis are ever used: order those (distance,
      // then index), from the particles no farther than the last of them
      // (all of its ties)
      const std::size_t         most  = std::min<std::size_t>(8 * n_basis, real.size());
      const double              at[2] = {y[0], y[1]};
      std::vector<unsigned int> nearest(most);
      std::vector<double>       squared(most);
      tree.knnSearch(at, most, nearest.data(), squared.data());
      std::vector<std::pair<unsigned int, double>> found;
      tree.radiusSearch(at, squared[most - 1] * (1 + 1e-9) + 1e-300, found, nanoflann::SearchParams(32, 0, false));
      std::vector<std::pair<double, unsigned int>> by_distance;
      for (const auto &[k, unused] : found)
        {
          const unsigned int i = real[k];
          by_distance.emplace_back(std::hypot(particles.position[2 * i] - y[0], particles.position[2 * i + 1] - y[1]),
                                   i);
        }
      std::sort(by_distance.begin(), by_distance.end());
      for (std::size_t n = 2 * n_basis; n <= most; n += 2)
        {
          const double                     scale = std::max(by_distance[n - 1].first, 1e-300);
          dealii::LAPACKFullMatrix<double> A(n, n_basis);
          for (std::size_t k = 0; k < n; ++k)
            {
              const unsigned int i        = by_distance[k].second;
              const double       dx       = (particles.position[2 * i] - y[0]) / scale;
              const double       dy       = (particles.position[2 * i + 1] - y[1]) / scale;
              const double       basis[6] = {1, dx, dy, dx * dx, dx * dy, dy * dy};
              for (unsigned int m = 0; m < n_basis; ++m)
                A(k, m) = basis[m];
            }
          dealii::LAPACKFullMatrix<double> svd = A;
          svd.compute_svd();
          if (!(svd.singular_value(n_basis - 1) > 1e-8 * svd.singular_value(0)))
            continue;
          // R = e_1^T A^+: the first row of the pseudo-inverse
          A.compute_inverse_svd();
          dealii::Vector<double> first(n_basis), row(n);
          first[0] = 1;
          A.Tvmult(row, first);
          std::vector<std::pair<unsigned int, double>> weights(n);
          for (std::size_t k = 0; k < n; ++k)
            weights[k] = {by_distance[k].second, row[k]};
          return weights;
        }
      throw InputError("PD/FE coupling: the real particles near the FE degree of freedom at (" + std::to_string(y[0]) +
                       ", " + std::to_string(y[1]) + ") do not determine a polynomial fit of degree " +
                       std::to_string(degree) + " (too few or collinear); make the PD region larger");
    }
  } // namespace

  Expansion
  SpliceSystem::rows_of(const dealii::types::global_dof_index d) const
  {
    Expansion   e;
    const auto *masters = hanging.get_constraint_entries(d);
    if (masters == nullptr)
      {
        if (fe_unknown[d] != invalid)
          e.emplace_back(fe_unknown[d], 1.);
        return e;
      }
    for (const auto &[master, alpha] : *masters)
      if (fe_unknown[master] != invalid)
        e.emplace_back(fe_unknown[master], alpha);
    return e;
  }

  std::vector<std::uint8_t>
  SpliceSystem::fitted_dofs() const
  {
    // the vertices of the cells of FE_Nothing, and the faces that an FE_Q
    // cell shares with one (also through hanging nodes)
    const auto               &tria = dofs.get_triangulation();
    std::vector<std::uint8_t> nothing_vertex(tria.n_vertices(), 0), fitted(dofs.n_dofs(), 0);
    for (const auto &cell : dofs.active_cell_iterators())
      if (cell->active_fe_index() == 1)
        for (const auto v : cell->vertex_indices())
          nothing_vertex[cell->vertex_index(v)] = 1;
    const auto                                  &fe         = fe_collection[0];
    const unsigned int                           per_vertex = fe.n_dofs_per_vertex();
    std::vector<dealii::types::global_dof_index> local(fe.n_dofs_per_cell());
    for (const auto &cell : dofs.active_cell_iterators())
      if (cell->active_fe_index() == 0)
        {
          cell->get_dof_indices(local);
          // FESystem numbers the DoFs of the vertices first, vertex by vertex
          for (unsigned int l = 0; l < cell->n_vertices() * per_vertex; ++l)
            fitted[local[l]] |= nothing_vertex[cell->vertex_index(l / per_vertex)];
          for (const auto f : cell->face_indices())
            {
              if (cell->face(f)->at_boundary())
                continue;
              bool nothing = false;
              if (cell->neighbor(f)->has_children())
                for (unsigned int sub = 0; sub < cell->face(f)->n_children(); ++sub)
                  nothing = nothing || cell->neighbor_child_on_subface(f, sub)->active_fe_index() == 1;
              else
                nothing = cell->neighbor(f)->active_fe_index() == 1;
              if (nothing)
                for (unsigned int l = 0; l < fe.n_dofs_per_cell(); ++l)
                  fitted[local[l]] |= fe.has_support_on_face(l, f);
            }
        }
    return fitted;
  }

  SpliceSystem::SpliceSystem(const dealii::Triangulation<2> &tria, const pd::Particles &particles,
                             const pd::Family &family, const std::vector<double> &w,
                             const std::vector<std::uint8_t> &is_pd_, const unsigned int fe_degree,
                             const Elasticity &elasticity, const Variant variant, std::shared_ptr<CellCache> cache_)
    : cache(cache_ ? std::move(cache_) : std::make_shared<CellCache>())
    , is_pd(is_pd_)
    , thickness(elasticity.thickness)
  {
    cache->stiffness.resize(tria.n_active_cells());
    cache->strain.resize(tria.n_active_cells());
    AssertThrow(fe_degree == 1 || fe_degree == 2, dealii::ExcMessage("SpliceSystem: FE degree 1 or 2"));
    AssertThrow(is_pd.size() == tria.n_active_cells(), dealii::ExcMessage("SpliceSystem: one flag per cell"));
    const unsigned int n_particles = particles.size();

    // real particles, in particle order
    real_position.assign(n_particles, invalid);
    std::vector<unsigned int> real;
    for (unsigned int i = 0; i < n_particles; ++i)
      if (is_pd[particles.cell[i]])
        {
          real_position[i] = static_cast<unsigned int>(real.size());
          real.push_back(i);
        }

    // the layer: PD cells sharing a vertex with an FE cell (none for the energy variant)
    std::vector<std::uint8_t> fe_vertex(tria.n_vertices(), 0), has_fe(tria.n_active_cells(), 0);
    for (const auto &cell : tria.active_cell_iterators())
      if (!is_pd[cell->active_cell_index()])
        for (const auto v : cell->vertex_indices())
          fe_vertex[cell->vertex_index(v)] = 1;
    for (const auto &cell : tria.active_cell_iterators())
      {
        const auto c = cell->active_cell_index();
        has_fe[c]    = !is_pd[c];
        if (is_pd[c] && variant == Variant::splice)
          for (const auto v : cell->vertex_indices())
            if (fe_vertex[cell->vertex_index(v)])
              {
                has_fe[c] = 1;
                ++n_layer;
                break;
              }
      }

    // V_h: Q_p^2 on the FE and layer cells, nothing elsewhere
    fe_collection.push_back(dealii::FESystem<2>(dealii::FE_Q<2>(fe_degree), 2));
    fe_collection.push_back(dealii::FESystem<2>(dealii::FE_Nothing<2>(), 2));
    const auto &fe = fe_collection[0];
    dofs.reinit(tria);
    for (const auto &cell : dofs.active_cell_iterators())
      cell->set_active_fe_index(has_fe[cell->active_cell_index()] ? 0 : 1);
    dofs.distribute_dofs(fe_collection);
    const unsigned int                           dpc = fe.n_dofs_per_cell();
    const dealii::MappingQ<2>                    mapping(fe_degree);
    const auto                                   unit_points = fe.get_unit_support_points();
    std::vector<dealii::types::global_dof_index> local(dpc);
    dealii::DoFTools::make_hanging_node_constraints(dofs, hanging);
    hanging.close();

    // DoF classes, support points, components, boundary
    const auto                    n_dofs = dofs.n_dofs();
    std::vector<std::uint8_t>     is_unknown(n_dofs, 0), boundary_dof(n_dofs, 0);
    std::vector<dealii::Point<2>> support(n_dofs);
    std::vector<unsigned int>     dof_component(n_dofs, 0);
    const auto                    fitted = fitted_dofs(); // touching a cell of FE_Nothing
    for (const auto &cell : dofs.active_cell_iterators())
      if (cell->active_fe_index() == 0)
        {
          cell->get_dof_indices(local);
          for (unsigned int l = 0; l < dpc; ++l)
            {
              support[local[l]]       = mapping.transform_unit_to_real_cell(cell, unit_points[l]);
              dof_component[local[l]] = fe.system_to_component_index(l).first;
              if (!is_pd[cell->active_cell_index()] || !fitted[local[l]])
                is_unknown[local[l]] = 1;
            }
          for (const auto f : cell->face_indices())
            if (cell->face(f)->at_boundary())
              for (unsigned int l = 0; l < dpc; ++l)
                if (fe.has_support_on_face(l, f))
                  boundary_dof[local[l]] = 1;
        }

    // the unknowns: the unconstrained DoFs of FE cells and those of the
    // layer that touch no PD cell outside it, then 2 per real particle
    fe_unknown.assign(n_dofs, invalid);
    for (dealii::types::global_dof_index d = 0; d < n_dofs; ++d)
      if (is_unknown[d] && !hanging.is_constrained(d))
        {
          fe_unknown[d] = n_fe++;
          point.push_back(support[d]);
          component.push_back(dof_component[d]);
          at_boundary.push_back(boundary_dof[d]);
        }
    for (const unsigned int i : real)
      for (unsigned int k = 0; k < 2; ++k)
        {
          point.emplace_back(particles.position[2 * i], particles.position[2 * i + 1]);
          component.push_back(k);
          at_boundary.push_back(0);
        }
    const unsigned int n = n_unknowns();

    // the expansion of a DoF over the unknowns: itself, its hanging-node
    // masters, or (a layer DoF) its reconstruction from real particles
    const PointCloud        real_cloud{particles.position, &real};
    std::unique_ptr<KdTree> real_tree;
    if (!real.empty())
      {
        real_tree = std::make_unique<KdTree>(2, real_cloud, nanoflann::KDTreeSingleIndexAdaptorParams(16));
        real_tree->buildIndex();
      }
    std::vector<Expansion> own(n_dofs); // without the constraints
    for (dealii::types::global_dof_index d = 0; d < n_dofs; ++d)
      if (fe_unknown[d] != invalid)
        own[d] = {{fe_unknown[d], 1.}};
      else if (!is_unknown[d] && !hanging.is_constrained(d))
        for (const auto &[i, r] : reconstruction(support[d], real, *real_tree, particles, fe_degree))
          own[d].emplace_back(n_fe + 2 * real_position[i] + dof_component[d], r);
    const auto full = [&](const dealii::types::global_dof_index d) {
      const auto *masters = hanging.get_constraint_entries(d);
      if (masters == nullptr)
        return own[d];
      Expansion e;
      for (const auto &[master, alpha] : *masters)
        add_scaled(e, own[master], alpha);
      return e;
    };
    dof_expansion.resize(n_dofs);
    for (dealii::types::global_dof_index d = 0; d < n_dofs; ++d)
      dof_expansion[d] = full(d);
    const auto row_of = [this](const dealii::types::global_dof_index d) { return rows_of(d); };

    // N: the FE displacement at the particle of every FE cell
    interpolation.assign(n_particles, {});
    for (const auto &cell : dofs.active_cell_iterators())
      if (!is_pd[cell->active_cell_index()])
        {
          const unsigned int i = particles.particle_of_cell[cell->active_cell_index()];
          const auto         unit =
            mapping.transform_real_to_unit_cell(cell, {particles.position[2 * i], particles.position[2 * i + 1]});
          cell->get_dof_indices(local);
          for (unsigned int l = 0; l < dpc; ++l)
            {
              const unsigned int k = fe.system_to_component_index(l).first;
              add_scaled(interpolation[i][k], dof_expansion[local[l]], fe.shape_value_component(l, unit, k));
            }
        }

    // the entries of each row as added; summed per column in that order at the end
    std::vector<std::vector<std::pair<unsigned int, double>>> rows(n);
    const auto add = [&rows](const unsigned int r, const unsigned int s, const double value) {
      rows[r].emplace_back(s, value);
    };

    // FE rows: the FE cells and the layer, rows by the hanging nodes only, columns fully expanded
    const double E = elasticity.youngs_modulus, nu = elasticity.poissons_ratio;
    const double lambda = E * nu / (1 - nu * nu), mu = E / (2 * (1 + nu)); // plane stress
    auto         fe_values = std::make_unique<dealii::FEValues<2>>(mapping, fe, dealii::QGauss<2>(fe_degree + 1),
                                                           dealii::update_gradients | dealii::update_JxW_values);
    const dealii::FEValuesExtractors::Vector   displacement(0);
    std::vector<dealii::SymmetricTensor<2, 2>> eps(dpc);
    for (const auto &cell : dofs.active_cell_iterators())
      if (cell->active_fe_index() == 0)
        {
          dealii::FullMatrix<double> &k_cell = cache->stiffness[cell->active_cell_index()];
          if (k_cell.m() == 0)
            {
              fe::reinit_afresh(fe_values, cell);
              k_cell.reinit(dpc, dpc);
              for (const unsigned int q : fe_values->quadrature_point_indices())
                {
                  for (unsigned int a = 0; a < dpc; ++a)
                    eps[a] = (*fe_values)[displacement].symmetric_gradient(a, q);
                  for (unsigned int a = 0; a < dpc; ++a)
                    for (unsigned int b = 0; b < dpc; ++b)
                      k_cell(a, b) +=
                        (lambda * dealii::trace(eps[a]) * dealii::trace(eps[b]) + 2 * mu * (eps[a] * eps[b])) *
                        elasticity.thickness * fe_values->JxW(q);
                }
            }
          cell->get_dof_indices(local);
          for (unsigned int a = 0; a < dpc; ++a)
            {
              const Expansion targets = row_of(local[a]);
              if (targets.empty())
                continue;
              for (unsigned int b = 0; b < dpc; ++b)
                for (const auto &[s, beta] : dof_expansion[local[b]])
                  for (const auto &[r, alpha] : targets)
                    add(r, s, alpha * beta * k_cell(a, b));
            }
        }

    // PD rows: sum_j w_ij e e^T (u_j - u_i) over the whole family, ghosts through N
    const auto &x = particles.position;
    for (const unsigned int i : real)
      for (std::size_t b = family.offsets[i]; b < family.offsets[i + 1]; ++b)
        if (w[b] > 0)
          {
            const unsigned int j  = family.neighbours[b];
            const double       dx = x[2 * j] - x[2 * i], dy = x[2 * j + 1] - x[2 * i + 1];
            const double       length = std::hypot(dx, dy);
            const double       e[2]   = {dx / length, dy / length};
            const bool         ghost  = real_position[j] == invalid;
            for (unsigned int c = 0; c < 2; ++c)
              for (unsigned int d = 0; d < 2; ++d)
                {
                  const double       k_cd = w[b] * e[c] * e[d];
                  const unsigned int r    = particle_unknown(i, c);
                  add(r, particle_unknown(i, d), k_cd);
                  if (!ghost)
                    add(r, particle_unknown(j, d), -k_cd);
                  else
                    for (const auto &[s, beta] : interpolation[j][d])
                      add(r, s, -(k_cd * beta));
                  // the energy variant returns the ghost's bond force to the FE rows by N^T
                  if (ghost && variant == Variant::energy)
                    for (const auto &[t, alpha] : interpolation[j][c])
                      {
                        add(t, particle_unknown(i, d), -(alpha * k_cd));
                        for (const auto &[s, beta] : interpolation[j][d])
                          add(t, s, alpha * beta * k_cd);
                      }
                }
          }
    // count the ghosts: particles of FE cells in a real particle's family
    std::vector<std::uint8_t> is_ghost(n_particles, 0);
    for (const unsigned int i : real)
      for (std::size_t b = family.offsets[i]; b < family.offsets[i + 1]; ++b)
        if (real_position[family.neighbours[b]] == invalid)
          is_ghost[family.neighbours[b]] = 1;
    n_ghost = static_cast<unsigned int>(std::count(is_ghost.begin(), is_ghost.end(), 1));
    kind_of_cell.resize(tria.n_active_cells());
    for (unsigned int c = 0; c < tria.n_active_cells(); ++c)
      kind_of_cell[c] = !is_pd[c] ? (is_ghost[particles.particle_of_cell[c]] ? 1 : 0) : (has_fe[c] ? 2 : 3);

    dealii::DynamicSparsityPattern dsp(n, n);
    for (unsigned int r = 0; r < n; ++r)
      {
        auto &row = rows[r];
        std::stable_sort(row.begin(), row.end(), [](const auto &a, const auto &b) { return a.first < b.first; });
        std::size_t last = 0;
        for (std::size_t k = 1; k < row.size(); ++k)
          if (row[k].first == row[last].first)
            row[last].second += row[k].second;
          else
            row[++last] = row[k];
        row.resize(row.empty() ? 0 : last + 1);
        dsp.add(r, r);
        for (const auto &[s, value] : row)
          dsp.add(r, s);
      }
    pattern.copy_from(dsp);
    stiffness.reinit(pattern);
    for (unsigned int r = 0; r < n; ++r)
      for (const auto &[s, value] : rows[r])
        stiffness.set(r, s, value);
  }

  void
  SpliceSystem::held_system(const std::vector<double> &f, const std::vector<std::uint8_t> &held,
                            const std::vector<double> &values, dealii::SparseMatrix<double> &k,
                            dealii::Vector<double> &rhs) const
  {
    k.reinit(pattern);
    k.copy_from(stiffness);
    rhs.reinit(n_unknowns());
    std::copy(f.begin(), f.end(), rhs.begin());
    for (unsigned int r = 0; r < n_unknowns(); ++r)
      if (held[r])
        {
          const double scale = std::abs(k.diag_element(r)) > 0 ? std::abs(k.diag_element(r)) : 1.;
          for (auto entry = k.begin(r); entry != k.end(r); ++entry)
            entry->value() = 0;
          k.set(r, r, scale);
          rhs[r] = scale * values[r];
        }
  }

  std::vector<double>
  SpliceSystem::solve(const std::vector<double> &f, const std::vector<std::uint8_t> &held,
                      const std::vector<double> &values) const
  {
    dealii::SparseMatrix<double> k;
    dealii::Vector<double>       rhs;
    held_system(f, held, values, k, rhs);
    dealii::SparseDirectUMFPACK umfpack;
    umfpack.initialize(k);
    umfpack.solve(rhs);
    return {rhs.begin(), rhs.end()};
  }

  void
  SpliceSystem::remove_bond(const pd::Particles &particles, const pd::Family &family, const unsigned int i,
                            const std::size_t b, const double w)
  {
    const unsigned int j = family.neighbours[b];
    AssertThrow(real_position[i] != invalid && real_position[j] != invalid,
                dealii::ExcMessage("SpliceSystem::remove_bond: a ghost bond cannot break"));
    const auto  &x  = particles.position;
    const double dx = x[2 * j] - x[2 * i], dy = x[2 * j + 1] - x[2 * i + 1];
    const double length = std::hypot(dx, dy);
    const double e[2]   = {dx / length, dy / length};
    for (unsigned int c = 0; c < 2; ++c)
      for (unsigned int d = 0; d < 2; ++d)
        {
          const double k_cd = w * e[c] * e[d];
          stiffness.add(particle_unknown(i, c), particle_unknown(i, d), -k_cd);
          stiffness.add(particle_unknown(i, c), particle_unknown(j, d), k_cd);
        }
  }

  void
  SpliceSystem::for_each_fe_strain(const std::vector<double>                                        &q,
                                   const std::function<void(unsigned int cell, unsigned int point,
                                                            const dealii::SymmetricTensor<2, 2> &)> &visit) const
  {
    const auto                   &fe     = fe_collection[0];
    const unsigned int            dpc    = fe.n_dofs_per_cell();
    std::vector<dealii::Point<2>> points = dealii::QGauss<2>(fe.degree + 1).get_points();
    points.emplace_back(0.5, 0.5);
    const dealii::MappingQ<2>                    mapping(fe.degree);
    std::unique_ptr<dealii::FEValues<2>>         values;
    const dealii::FEValuesExtractors::Vector     displacement(0);
    std::vector<dealii::types::global_dof_index> local(dpc);
    std::vector<double>                          cell_values(dpc);
    for (const auto &cell : dofs.active_cell_iterators())
      if (const unsigned int c = cell->active_cell_index(); !is_pd[c])
        {
          auto &strain = cache->strain[c];
          if (strain.empty())
            {
              if (!values)
                values = std::make_unique<dealii::FEValues<2>>(mapping, fe, dealii::Quadrature<2>(points),
                                                               dealii::update_gradients);
              fe::reinit_afresh(values, cell);
              for (unsigned int p = 0; p < points.size(); ++p)
                for (unsigned int a = 0; a < dpc; ++a)
                  strain.push_back((*values)[displacement].symmetric_gradient(a, p));
            }
          cell->get_dof_indices(local);
          for (unsigned int a = 0; a < dpc; ++a)
            {
              cell_values[a] = 0;
              for (const auto &[s, beta] : dof_expansion[local[a]])
                cell_values[a] += beta * q[s];
            }
          for (unsigned int p = 0; p < points.size(); ++p)
            {
              dealii::SymmetricTensor<2, 2> eps;
              for (unsigned int a = 0; a < dpc; ++a)
                eps += cell_values[a] * strain[p * dpc + a];
              visit(c, p, eps);
            }
        }
  }

  std::vector<dealii::SymmetricTensor<2, 2>>
  SpliceSystem::fe_strain(const std::vector<double> &q) const
  {
    // at the centre, the last point
    std::vector<dealii::SymmetricTensor<2, 2>> strain(is_pd.size());
    const unsigned int                         centre = dealii::QGauss<2>(fe_collection[0].degree + 1).size();
    for_each_fe_strain(q, [&](const unsigned int c, const unsigned int p, const dealii::SymmetricTensor<2, 2> &eps) {
      if (p == centre)
        strain[c] = eps;
    });
    return strain;
  }

  std::vector<double>
  SpliceSystem::fe_principal_strain(const std::vector<double> &q) const
  {
    std::vector<double> largest(is_pd.size(), 0.);
    for_each_fe_strain(q, [&](const unsigned int c, unsigned int, const dealii::SymmetricTensor<2, 2> &eps) {
      const double e1 = (eps[0][0] + eps[1][1]) / 2 + std::hypot((eps[0][0] - eps[1][1]) / 2, eps[0][1]);
      largest[c]      = std::max(largest[c], e1);
    });
    return largest;
  }

  std::vector<double>
  SpliceSystem::particle_displacement(const std::vector<double> &q) const
  {
    const auto          n_particles = static_cast<unsigned int>(real_position.size());
    std::vector<double> u(2 * n_particles, 0.);
    for (unsigned int i = 0; i < n_particles; ++i)
      for (unsigned int k = 0; k < 2; ++k)
        if (real_position[i] != invalid)
          u[2 * i + k] = q[particle_unknown(i, k)];
        else
          for (const auto &[s, beta] : interpolation[i][k])
            u[2 * i + k] += beta * q[s];
    return u;
  }

  std::vector<double>
  SpliceSystem::traction_force(const std::vector<scene::TractionLoad> &tractions) const
  {
    std::vector<double>                          f(n_unknowns(), 0.);
    const auto                                  &fe = fe_collection[0];
    const dealii::MappingQ<2>                    mapping(fe.degree);
    dealii::FEFaceValues<2>                      face_values(mapping, fe, dealii::QGauss<1>(fe.degree + 1),
                                                             dealii::update_values | dealii::update_normal_vectors |
                                                               dealii::update_JxW_values);
    std::vector<dealii::types::global_dof_index> local(fe.n_dofs_per_cell());
    for (const auto &load : tractions)
      for (const auto &[cell, face] : load.boundary.select(dofs.get_triangulation()))
        {
          const auto dof_cell =
            dealii::DoFHandler<2>::active_cell_iterator(&dofs.get_triangulation(), cell->level(), cell->index(), &dofs);
          if (dof_cell->active_fe_index() != 0)
            continue; // a PD cell's face loads its particle (the body force), a layer cell's both
          face_values.reinit(dof_cell, face);
          dof_cell->get_dof_indices(local);
          for (const unsigned int q : face_values.quadrature_point_indices())
            {
              const auto traction = load.traction(face_values.normal_vector(q));
              for (unsigned int a = 0; a < fe.n_dofs_per_cell(); ++a)
                {
                  const unsigned int k = fe.system_to_component_index(a).first;
                  const double       value =
                    face_values.shape_value_component(a, q, k) * traction[k] * thickness * face_values.JxW(q);
                  for (const auto &[r, alpha] : rows_of(local[a]))
                    f[r] += alpha * value;
                }
            }
        }
    return f;
  }

  void
  SpliceSystem::hold_prescribed(const std::vector<scene::DisplacementLoad> &loads, const double factor,
                                std::vector<std::uint8_t> &held, std::vector<double> &values,
                                std::vector<unsigned int> *load_of) const
  {
    const auto                                  &fe = fe_collection[0];
    std::vector<dealii::types::global_dof_index> local(fe.n_dofs_per_cell());
    for (unsigned int k = 0; k < loads.size(); ++k)
      {
        const auto &load = loads[k];
        const auto  hold = [&](const unsigned int r) {
          held[r]   = 1;
          values[r] = load.value(point[r], component[r], factor);
          if (load_of != nullptr)
            (*load_of)[r] = k;
        };
        if (load.at_point)
          {
            // the FE unknowns at the support point nearest the point, unless a real particle is nearer
            unsigned int nearest = n_unknowns();
            double       best    = std::numeric_limits<double>::max();
            for (unsigned int r = 0; r < n_unknowns(); ++r)
              if (const double d = point[r].distance(load.point); d < best)
                best = d, nearest = r;
            if (nearest >= n_fe)
              continue; // a real particle: the PD constraints hold it
            for (unsigned int r = 0; r < n_fe; ++r)
              if (point[r].distance(point[nearest]) == 0 && load.constrains(component[r]))
                hold(r);
            continue;
          }
        for (const auto &[cell, face] : load.boundary.select(dofs.get_triangulation()))
          {
            const auto dof_cell = dealii::DoFHandler<2>::active_cell_iterator(&dofs.get_triangulation(), cell->level(),
                                                                              cell->index(), &dofs);
            if (dof_cell->active_fe_index() != 0)
              continue;
            dof_cell->get_dof_indices(local);
            for (unsigned int a = 0; a < fe.n_dofs_per_cell(); ++a)
              if (fe.has_support_on_face(a, face))
                for (const auto &[r, alpha] : rows_of(local[a]))
                  if (load.constrains(component[r]) && !held[r])
                    hold(r);
          }
      }
  }
} // namespace pdfe::coupling
