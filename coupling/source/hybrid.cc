// The scene's PD/FE hybrid (doc/theory.md §17.6): the Coupling subsection,
// the PD cells of its region, and the quasi-static solver of the hybrid body.
#include <pdfe/base/exceptions.h>
#include <pdfe/base/messages.h>
#include <pdfe/base/parallel.h>
#include <pdfe/base/point_cloud.h>
#include <pdfe/base/rigid_pins.h>
#include <pdfe/coupling/hybrid.h>
#include <pdfe/base/stop_signal.h>
#include <pdfe/solvers/adr.h>
#include <pdfe/solvers/implicit.h>

#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_solver.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>

#include <algorithm>
#include <array>
#include <map>
#include <chrono>
#include <cmath>
#include <limits>
#include <iomanip>
#include <sstream>
#include <tuple>
#include <utility>

namespace pdfe::coupling
{
  namespace
  {
    /// The registered region shapes' syntax: "'box XMIN, ...', 'disc CX, CY, R (R > 0)', ...".
    std::string
    shape_syntax()
    {
      std::string s;
      for (const auto &shape : RegionShapeRegistry::entries())
        s += (s.empty() ? "'" : ", '") + shape.description + "'";
      return s;
    }
  } // namespace

  void
  Parameters::declare_parameters(dealii::ParameterHandler &prm)
  {
    prm.enter_subsection("Coupling");
    prm.declare_entry("Method", "none", dealii::Patterns::Selection(enum_names<Method>()),
                      "none: PD everywhere (FE only as the reference). splice: one body, FE where it is "
                      "elastic and PD in the PD region, solved as one system (doc/theory.md §17).");
    prm.declare_entry("PD region", "all", dealii::Patterns::Anything(),
                      "Where the body is PD (a cell whose barycentre lies in a part), parts separated by "
                      "';': 'all', " +
                        shape_syntax() + " [m], or 'none' (all FE: with Adaptive = true).");
    prm.declare_entry("FE degree", "1", dealii::Patterns::Anything(),
                      "Degree p of the FE cells' Q_p elements: 1 or 2.");
    prm.declare_entry("Switch strain fraction", "0.5", dealii::Patterns::Anything(),
                      "alpha in (0, 1): with fracture, an FE cell whose largest principal strain reaches "
                      "alpha s0 should be PD (doc/theory.md §17.8): the run reports such cells, and with "
                      "Adaptive = true switches them.");
    prm.declare_entry("Adaptive", "false", dealii::Patterns::Anything(),
                      "true: the PD region grows during the run where the FE strain reaches alpha s0 or a bond "
                      "near the FE cells reaches beta s0 (doc/theory.md §17.9); switched cells stay PD. "
                      "Needs Fracture/Enabled and Solver/Method = adr.");
    prm.declare_entry("Switch stretch fraction", "0.8", dealii::Patterns::Anything(),
                      "beta in (alpha, 1): with Adaptive, a PD bond within 2 delta of the FE cells at beta s0 or "
                      "more switches the FE cells near it (doc/theory.md §17.9).");
    prm.declare_entry("Switch margin", "1", dealii::Patterns::Anything(),
                      "With Adaptive: the FE cells within (1 + margin) delta of a marked cell switch with it; "
                      "margin in horizons, at least 0.5 (doc/theory.md §17.9).");
    prm.declare_entry("Refinement levels", "0", dealii::Patterns::Anything(),
                      "With Adaptive: the cells that switch, and the FE cells within 2 delta + h of them, are "
                      "first refined this many times (hanging nodes), 0 to 6; the horizon is then m times the "
                      "largest cell's spacing refined as often (doc/theory.md §17.10).");
    prm.leave_subsection();
  }

  void
  Parameters::parse_parameters(scene::Entries &entries)
  {
    entries.enter_subsection("Coupling");
    method        = enum_value<Method>(entries.get("Method"));
    region_origin = entries.where("PD region");
    pd_region.clear();
    for (const auto &part : scene::split(entries.get("PD region"), ';'))
      {
        const auto blank   = part.find(' ');
        const auto kind    = part.substr(0, blank);
        const auto numbers = scene::split(blank == std::string::npos ? "" : part.substr(blank + 1), ',');
        Region     region;
        region.text = part;
        std::vector<double> values;
        bool                good = true;
        if (!(numbers.size() == 1 && numbers[0].empty()))
          for (const auto &number : numbers)
            {
              double value = 0;
              good         = good && scene::parse_double(number, value) && std::isfinite(value);
              values.push_back(value);
            }
        if (good && (kind == "none" || kind == "all"))
          {
            region.kind = kind == "none" ? Region::Kind::none : Region::Kind::all;
            good        = values.empty();
          }
        else if (good && RegionShapeRegistry::has(kind))
          {
            try
              {
                region.kind  = Region::Kind::shape;
                region.shape = RegionShapeRegistry::create(kind, values);
              }
            catch (const InputError &e)
              {
                entries.fail("PD region", "'" + part + "': " + e.what() + " [m]");
              }
          }
        else
          good = false;
        if (!good)
          entries.fail("PD region", "'" + part + "' is not 'none', 'all' or a shape: " + shape_syntax() + " [m]");
        pd_region.push_back(region);
      }
    if (pd_region.empty())
      entries.fail("PD region", "is empty; 'all' makes the whole body PD");
    const std::string degree = entries.get("FE degree");
    if (degree != "1" && degree != "2")
      entries.fail("FE degree", "must be 1 or 2");
    fe_degree              = degree == "1" ? 1 : 2;
    switch_strain_fraction = entries.get_double_above("Switch strain fraction", 0);
    if (switch_strain_fraction >= 1)
      entries.fail("Switch strain fraction", "must be < 1: a cell at s0 is already breaking");
    adaptive                = entries.get_bool("Adaptive");
    switch_stretch_fraction = entries.get_double_above("Switch stretch fraction", 0);
    if (switch_stretch_fraction >= 1 || switch_stretch_fraction <= switch_strain_fraction)
      entries.fail("Switch stretch fraction",
                   "must lie between Switch strain fraction = " + scene::to_text(switch_strain_fraction) +
                     " and 1: a bond at s0 breaks before the switch");
    switch_margin = entries.get_double_above("Switch margin", 0);
    if (switch_margin < 0.5)
      entries.fail("Switch margin", "must be at least 0.5 (horizons): a thinner dilation leaves the marked cells' "
                                    "families with ghosts");
    const long levels = entries.get_integer("Refinement levels", 0);
    if (levels > 6)
      entries.fail("Refinement levels", "must be at most 6: each level quarters the cells it refines, and 6 levels "
                                        "make 4096 cells of one");
    refinement_levels = static_cast<unsigned int>(levels);
    if (refinement_levels > 0 && !adaptive)
      entries.fail("Refinement levels", "refines the cells an adaptive hybrid switches: it needs Coupling/Adaptive = "
                                        "true (Mesh/Refine refines a fixed region)");
    const bool none =
      std::any_of(pd_region.begin(), pd_region.end(), [](const Region &r) { return r.kind == Region::Kind::none; });
    if (none && pd_region.size() > 1)
      entries.fail("PD region", "'none' cannot be combined with other parts");
    if (none && !adaptive && method == Method::splice)
      entries.fail("PD region", "'none' leaves the body all FE, which cannot crack: set Coupling/Adaptive = true "
                                "to grow the PD region where it is needed, or give a region");
    entries.leave_subsection();
  }

  std::vector<std::uint8_t>
  pd_cells(const dealii::Triangulation<2> &tria, const Parameters &parameters)
  {
    std::vector<std::uint8_t> is_pd(tria.n_active_cells(), 1);
    if (parameters.method == Parameters::Method::none)
      return is_pd;
    for (const auto &cell : tria.active_cell_iterators())
      is_pd[cell->active_cell_index()] =
        std::any_of(parameters.pd_region.begin(), parameters.pd_region.end(),
                    [x = cell->barycenter()](const Region &region) { return region.contains(x); });
    return is_pd;
  }

  namespace
  {
    constexpr unsigned int invalid = static_cast<unsigned int>(-1);

    std::string
    point_text(const pd::Particles &particles, const unsigned int i)
    {
      std::ostringstream s;
      s << "(" << particles.position[2 * i] << ", " << particles.position[2 * i + 1] << ")";
      return s.str();
    }
  } // namespace

  HybridSolver::HybridSolver(const dealii::Triangulation<2> &tria_, pd::Model &model_, const scene::Loads &loads_,
                             const scene::Material &material, const solvers::Parameters &solver_,
                             const Parameters &parameters_, std::vector<std::uint8_t> initial_pd,
                             std::vector<std::uint8_t> resolved_)
    : tria(tria_)
    , model(model_)
    , loads(loads_)
    , solver(solver_)
    , parameters(parameters_)
    , elasticity{material.youngs_modulus, material.poissons_ratio, material.thickness}
    , method(solver_.method)
    , is_pd(initial_pd.empty() ? pd_cells(tria_, parameters_) : initial_pd)
    , own_unbreakable(model_.unbreakable)
    , resolved(std::move(resolved_))
  {
    AssertThrow(is_pd.size() == tria.n_active_cells(), dealii::ExcMessage("hybrid: one PD flag per active cell"));
    AssertThrow(resolved.empty() || resolved.size() == is_pd.size(),
                dealii::ExcMessage("hybrid: one resolution flag per active cell"));
    n_pd = static_cast<unsigned int>(std::count(is_pd.begin(), is_pd.end(), 1));
    if (n_pd == 0 && !parameters.adaptive)
      throw InputError(parameters.region_origin + ": the PD region holds no cell barycentre of the mesh");
    solvers::Parameters linear;
    linear.method = "implicit";
    w             = solvers::ImplicitSolver(model.particles, model.family, model.bonds, linear).pair_stiffness();
    switched_at.resize(is_pd.size());
    for (std::size_t c = 0; c < is_pd.size(); ++c)
      switched_at[c] = is_pd[c] ? 0. : -1.;
    partition();
    if (parameters.adaptive)
      {
        // the cells near a pre-crack (a cut bond) start PD, dilated as a switch (doc/theory.md §17.9)
        std::vector<unsigned int> cut;
        for (unsigned int i = 0; i < model.particles.size(); ++i)
          if (const unsigned int c = model.particles.cell[i]; !is_pd[c])
            for (std::size_t b = model.family.offsets[i]; b < model.family.offsets[i + 1]; ++b)
              if (!model.bonds.intact[b])
                {
                  cut.push_back(c);
                  break;
                }
        if (!cut.empty())
          grow(dilated(cut), 0);
        find_refinement();
      }
    if (initial_pd.empty())
      {
        // the region's checks (doc/theory.md §17.6)
        if (const auto thin = slivers(); !thin.empty())
          {
            const auto        &t = thin.front();
            std::ostringstream message;
            message << parameters.region_origin << ": the PD region is thinner than the horizon at "
                    << point_text(model.particles, t.particle) << ": about " << t.across << " m from the boundary at ("
                    << t.boundary[0] << ", " << t.boundary[1] << ") to the FE cell at "
                    << point_text(model.particles, nearest_fe[t.particle])
                    << ", less than delta = " << model.family.horizon
                    << " m; move the region's edge at least delta away from that boundary, or across it";
            throw InputError(message.str());
          }
        // every part of the region holds cells, and is at least the horizon
        // across: its thickness, 2 d_i - h_i for its particle i deepest in it
        // (d_i from the nearest FE barycentre, h_i its cell's size: one
        // column of cells is h thick), is at least delta
        const auto  &particles = model.particles;
        const double delta     = model.family.horizon;
        for (const Region &part : parameters.pd_region)
          {
            if (part.kind == Region::Kind::none)
              continue;
            bool   holds    = false;
            double thickest = 0;
            for (unsigned int i = 0; i < particles.size(); ++i)
              if (is_pd[particles.cell[i]] && part.contains({particles.position[2 * i], particles.position[2 * i + 1]}))
                {
                  holds    = true;
                  thickest = std::max(thickest, 2 * depth[i] - std::sqrt(particles.volume[i] / particles.thickness));
                }
            std::ostringstream message;
            message << parameters.region_origin << ": the part '" << part.text << "' ";
            if (!holds)
              message << "holds no cell barycentre of the mesh (is it outside the body?)";
            else if (thickest < delta)
              message << "is thinner than the horizon: about " << thickest
                      << " m across its cells, less than delta = " << delta
                      << " m; make it at least delta + 2 h (two cells more) across";
            else
              continue;
            throw InputError(message.str());
          }
      }
    build();
  }

  void
  HybridSolver::partition()
  {
    // ghost bonds never break: the particles of FE cells are unbreakable
    const auto        &particles   = model.particles;
    const unsigned int n_particles = particles.size();
    model.unbreakable              = own_unbreakable;
    if (model.unbreakable.empty())
      model.unbreakable.assign(n_particles, 0);
    std::vector<unsigned int> of_fe;
    for (unsigned int i = 0; i < n_particles; ++i)
      if (!is_pd[particles.cell[i]])
        {
          model.unbreakable[i] = 1;
          of_fe.push_back(i);
        }
    // the FE cells are one continuum whatever their bonds (an FE cell coarser than the horizon has none)
    std::vector<std::uint8_t> is_fe(is_pd.size());
    for (std::size_t c = 0; c < is_pd.size(); ++c)
      is_fe[c] = !is_pd[c];
    model.links = pd::fe_links(tria, particles, is_fe);

    // per real particle: the nearest FE cell's particle and the distance to it
    depth.assign(n_particles, std::numeric_limits<double>::infinity());
    nearest_fe.assign(n_particles, invalid);
    near_fe.assign(n_particles, invalid);
    if (of_fe.empty())
      return;
    const NearestPoint nearest_point(particles.position, &of_fe);
    for (unsigned int i = 0; i < n_particles; ++i)
      if (is_pd[particles.cell[i]])
        {
          const auto [nearest, distance] = nearest_point(&particles.position[2 * i]);
          depth[i]                       = std::sqrt(distance);
          nearest_fe[i]                  = of_fe[nearest];
          // the damage clearance (doc/theory.md §17.7): within 2 delta of an FE cell
          if (depth[i] <= 2 * model.family.horizon)
            near_fe[i] = nearest_fe[i];
        }
  }

  std::vector<HybridSolver::Sliver>
  HybridSolver::slivers() const
  {
    // between an FE cell and the boundary of the body on the far side of a
    // real particle (more than 120 degrees apart), the PD material is at
    // least delta across (doc/theory.md §17.6; a thinner wedge gives the
    // splice matrix eigenvalues far off the real axis, which ADR cannot damp)
    std::vector<Sliver> found;
    if (n_pd == tria.n_active_cells())
      return found;
    const auto         &particles = model.particles;
    std::vector<double> face_point;
    for (const auto &cell : tria.active_cell_iterators())
      for (const auto f : cell->face_indices())
        if (cell->face(f)->at_boundary())
          {
            const auto c = cell->face(f)->center();
            face_point.insert(face_point.end(), {c[0], c[1]});
          }
    const NearestPoint nearest_point(face_point);
    const double       delta = model.family.horizon;
    for (unsigned int i = 0; i < particles.size(); ++i)
      if (is_pd[particles.cell[i]] && depth[i] < delta)
        {
          const double *x     = &particles.position[2 * i];
          const auto [b, d_b] = nearest_point(x);
          const double *y = &face_point[2 * b], *z = &particles.position[2 * nearest_fe[i]];
          const double  across = std::sqrt(d_b) + depth[i];
          // on the far side: the boundary and the FE cell more than 120 degrees apart as seen from x
          const double dot = (y[0] - x[0]) * (z[0] - x[0]) + (y[1] - x[1]) * (z[1] - x[1]);
          if (across < delta && dot < -0.5 * std::sqrt(d_b) * depth[i])
            found.push_back({i, dealii::Point<2>(y[0], y[1]), across});
        }
    return found;
  }

  void
  HybridSolver::build()
  {
    rows_changed = false;
    // the cells' FE matrices and strains are computed once, for all the systems of an adaptive run
    if (!cell_cache)
      cell_cache = std::make_shared<SpliceSystem::CellCache>();
    splice      = std::make_unique<SpliceSystem>(tria, model.particles, model.family, w, is_pd, parameters.fe_degree,
                                            elasticity, SpliceSystem::Variant::splice, cell_cache);
    fe_traction = splice->traction_force(loads.tractions);
    q.assign(splice->n_unknowns(), 0.);
    // ADR's density: a quarter of each row's absolute sum (Gershgorin, doc/theory.md §5)
    const auto &k = splice->matrix();
    lambda.assign(splice->n_unknowns(), 0.);
    for (unsigned int r = 0; r < splice->n_unknowns(); ++r)
      {
        for (auto entry = k.begin(r); entry != k.end(r); ++entry)
          lambda[r] += std::abs(entry->value());
        lambda[r] *= 0.25;
      }
    const double largest = *std::max_element(lambda.begin(), lambda.end());
    for (auto &l : lambda)
      if (!(l > 0))
        l = largest > 0 ? largest : 1.;
  }

  HybridSolver::Scan
  HybridSolver::scan(const std::vector<double> &state, const bool fe_strain) const
  {
    // doc/theory.md §17.9: C10 an FE cell at alpha s0; C11 a real particle
    // within 2 delta of the FE cells with a bond at beta s0 or a broken bond
    // marks the FE cells within 2 delta of it
    Scan                      result;
    const auto               &particles = model.particles;
    const auto               &family    = model.family;
    const double              s0        = model.critical_stretch;
    const unsigned int        n_cells   = tria.n_active_cells();
    std::vector<std::uint8_t> mark(n_cells, 0);
    if (fe_strain)
      {
        const auto largest = splice->fe_principal_strain(state);
        for (unsigned int c = 0; c < n_cells; ++c)
          if (!is_pd[c])
            {
              result.strain = std::max(result.strain, largest[c] / s0);
              mark[c]       = largest[c] >= parameters.switch_strain_fraction * s0;
            }
      }
    const auto          u = splice->particle_displacement(state);
    std::vector<double> near_points;
    for (unsigned int i = 0; i < particles.size(); ++i)
      if (near_fe[i] != invalid)
        {
          bool trigger = false;
          for (std::size_t b = family.offsets[i]; b < family.offsets[i + 1]; ++b)
            {
              if (!model.bonds.intact[b])
                {
                  trigger = true;
                  continue;
                }
              // every intact bond, also those beyond delta that count only in the damage
              const unsigned int j       = family.neighbours[b];
              const double       dx      = particles.position[2 * j] - particles.position[2 * i];
              const double       dy      = particles.position[2 * j + 1] - particles.position[2 * i + 1];
              const double       l       = pd::reference_length(particles.position, i, j);
              const double       stretch = (dx * (u[2 * j] - u[2 * i]) + dy * (u[2 * j + 1] - u[2 * i + 1])) / (l * l);
              // against the bond's own s* (doc/theory.md §3.3)
              const double s_star = model.law.critical[b];
              result.stretch      = std::max(result.stretch, stretch / s_star);
              trigger             = trigger || stretch >= parameters.switch_stretch_fraction * s_star;
            }
          if (trigger)
            near_points.insert(near_points.end(), {particles.position[2 * i], particles.position[2 * i + 1]});
        }
    if (!near_points.empty())
      {
        // the FE cells within 2 delta of a triggering particle
        const NearestPoint nearest_point(near_points);
        const double       radius = 2 * model.family.horizon;
        for (unsigned int i = 0; i < particles.size(); ++i)
          if (const unsigned int c = particles.cell[i]; !is_pd[c] && !mark[c])
            {
              const auto [nearest, distance] = nearest_point(&particles.position[2 * i]);
              mark[c]                        = distance <= radius * radius;
            }
      }
    for (unsigned int c = 0; c < n_cells; ++c)
      if (mark[c])
        result.marked.push_back(c);
    return result;
  }

  double
  HybridSolver::switch_onset() const
  {
    if (!parameters.adaptive || unit_q.empty() || model.critical_stretch <= 0)
      return std::numeric_limits<double>::infinity();
    const Scan s     = scan(unit_q, true);
    double     onset = std::numeric_limits<double>::infinity();
    if (s.strain > 0)
      onset = parameters.switch_strain_fraction / s.strain;
    if (s.stretch > 0)
      onset = std::min(onset, parameters.switch_stretch_fraction / s.stretch);
    return onset;
  }

  std::vector<std::uint8_t>
  HybridSolver::dilated(const std::vector<unsigned int> &marked) const
  {
    // the dilation (doc/theory.md §17.9): every FE cell within (1 + margin) delta of a marked cell
    const auto         &particles = model.particles;
    std::vector<double> marked_points;
    for (const unsigned int c : marked)
      {
        const unsigned int i = particles.particle_of_cell[c];
        marked_points.insert(marked_points.end(), {particles.position[2 * i], particles.position[2 * i + 1]});
      }
    std::vector<std::uint8_t> pd = is_pd;
    const NearestPoint        nearest_point(marked_points);
    const double              radius = (1 + parameters.switch_margin) * model.family.horizon;
    for (unsigned int i = 0; i < particles.size(); ++i)
      if (const unsigned int c = particles.cell[i]; !pd[c])
        {
          const auto [nearest, distance] = nearest_point(&particles.position[2 * i]);
          pd[c]                          = distance <= radius * radius;
        }
    return pd;
  }

  void
  HybridSolver::switch_marked(const Scan &s, const double factor, solvers::StageObserver &observer)
  {
    const unsigned int before = n_pd;
    const auto         start  = std::chrono::steady_clock::now();
    grow(dilated(s.marked), factor);
    find_refinement();
    const auto refined = static_cast<unsigned int>(std::count(refine.begin(), refine.end(), 1));
    if (refined == 0)
      rebuild();
    Switch event{factor, static_cast<unsigned int>(s.marked.size()), n_pd - before, n_pd, s.strain, s.stretch, refined};
    events.push_back(event);
    std::ostringstream line;
    line << "switch at load factor " << factor << ": " << event.marked << " FE cells marked (FE strain up to "
         << std::setprecision(3) << s.strain << " s0, stretch near the FE cells up to " << s.stretch << " s0), "
         << event.switched << " cells switched to PD, now " << n_pd << " PD cells of " << tria.n_active_cells();
    if (refined > 0)
      line << "; " << refined << " cells to refine " << parameters.refinement_levels << " times first";
    else
      line << " (" << splice->n_unknowns() << " unknowns), rebuilt in "
           << std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() << " s";
    observer.note(line.str());
  }

  void
  HybridSolver::switch_cells(const std::vector<std::uint8_t> &pd, const double factor)
  {
    grow(pd, factor);
    rebuild();
  }

  void
  HybridSolver::find_refinement()
  {
    // doc/theory.md §17.10: the PD cells and the FE cells within 2 delta + h
    // of a PD particle (their ghosts and the ghosts' families) at the PD resolution
    refine.clear();
    if (resolved.empty() || std::all_of(resolved.begin(), resolved.end(), [](const std::uint8_t r) { return r == 1; }))
      return;
    const auto               &particles = model.particles;
    std::vector<unsigned int> of_pd;
    for (unsigned int i = 0; i < particles.size(); ++i)
      if (is_pd[particles.cell[i]])
        of_pd.push_back(i);
    if (of_pd.empty())
      return;
    const NearestPoint        nearest_point(particles.position, &of_pd);
    std::vector<std::uint8_t> flags(is_pd.size(), 0);
    bool                      any = false;
    for (const auto &cell : tria.active_cell_iterators())
      if (const unsigned int c = cell->active_cell_index(); !resolved[c])
        {
          const unsigned int i           = particles.particle_of_cell[c];
          const auto [nearest, distance] = nearest_point(&particles.position[2 * i]);
          const double reach             = 2 * model.family.horizon + cell->diameter();
          flags[c]                       = is_pd[c] || distance <= reach * reach;
          any                            = any || flags[c];
        }
    if (any)
      refine = std::move(flags);
  }

  void
  HybridSolver::continue_from(const std::vector<double> &switch_factors, const std::vector<Switch> &switches)
  {
    AssertThrow(switch_factors.size() == switched_at.size(), dealii::ExcMessage("hybrid: one factor per active cell"));
    for (std::size_t c = 0; c < switched_at.size(); ++c)
      if (switch_factors[c] >= 0)
        switched_at[c] = switch_factors[c];
    events = switches;
    if (!events.empty())
      events.back().pd_cells = n_pd;
  }

  void
  HybridSolver::start_from(const std::vector<double>                                                   &u,
                           const std::function<bool(const dealii::Point<2> &, unsigned int, double &)> &fe_value,
                           const bool                                                                   breaking)
  {
    AssertThrow(u.size() == 2 * model.particles.size(), dealii::ExcMessage("hybrid: 2 displacements per particle"));
    set_unknowns(u, fe_value);
    interrupted = breaking;
  }

  void
  HybridSolver::set_unknowns(const std::vector<double>                                                   &u,
                             const std::function<bool(const dealii::Point<2> &, unsigned int, double &)> &fe_value)
  {
    const auto        &particles = model.particles;
    const NearestPoint nearest_point(particles.position);
    for (unsigned int r = 0; r < splice->n_fe_unknowns(); ++r)
      {
        const auto        &x = splice->unknown_point(r);
        const unsigned int k = splice->unknown_component(r);
        if (!fe_value(x, k, q[r]))
          {
            const double point[2]          = {x[0], x[1]};
            const auto [nearest, distance] = nearest_point(point);
            q[r]                           = u[2 * nearest + k];
          }
      }
    for (unsigned int i = 0; i < particles.size(); ++i)
      for (unsigned int k = 0; k < 2; ++k)
        if (const unsigned int r = splice->particle_unknown(i, k); r < splice->n_unknowns())
          q[r] = u[2 * i + k];
  }

  void
  HybridSolver::rebuild()
  {
    // the state: a new real particle takes its ghost value N U, an FE unknown
    // its old value at the same support point (else the nearest particle's)
    const auto                                                       old   = std::move(splice);
    const std::vector<double>                                        old_q = q;
    std::map<std::tuple<double, double, unsigned int>, unsigned int> old_fe;
    for (unsigned int r = 0; r < old->n_fe_unknowns(); ++r)
      old_fe.emplace(std::make_tuple(old->unknown_point(r)[0], old->unknown_point(r)[1], old->unknown_component(r)), r);
    build();
    set_unknowns(old->particle_displacement(old_q),
                 [&](const dealii::Point<2> &x, const unsigned int k, double &value) {
                   const auto found = old_fe.find(std::make_tuple(x[0], x[1], k));
                   if (found == old_fe.end())
                     return false;
                   value = old_q[found->second];
                   return true;
                 });
    unit_q.clear(); // the linear response of the old partition
  }

  void
  HybridSolver::grow(const std::vector<std::uint8_t> &pd, const double factor)
  {
    AssertThrow(pd.size() == is_pd.size(), dealii::ExcMessage("hybrid: one PD flag per active cell"));
    const auto &particles = model.particles;
    const auto  old_pd    = is_pd;
    for (std::size_t c = 0; c < pd.size(); ++c)
      is_pd[c] = is_pd[c] || pd[c];
    const double       delta = model.family.horizon;
    const unsigned int n     = tria.n_active_cells();
    // the fill (doc/theory.md §17.9): an FE island no cell of which is
    // delta from the PD cells becomes PD, and so do the FE cells within
    // delta of the FE side of a sliver; until there is neither
    for (unsigned int pass = 0; pass < 20; ++pass)
      {
        n_pd = static_cast<unsigned int>(std::count(is_pd.begin(), is_pd.end(), 1));
        partition();
        bool filled = false;
        // FE islands: the FE cells joined by shared vertices
        std::vector<unsigned int> root(n);
        for (unsigned int c = 0; c < n; ++c)
          root[c] = c;
        const auto find = [&root](unsigned int c) {
          while (root[c] != c)
            c = root[c] = root[root[c]];
          return c;
        };
        std::vector<unsigned int> cell_at_vertex(tria.n_vertices(), invalid);
        for (const auto &cell : tria.active_cell_iterators())
          if (const unsigned int c = cell->active_cell_index(); !is_pd[c])
            for (const unsigned int v : cell->vertex_indices())
              {
                unsigned int &other = cell_at_vertex[cell->vertex_index(v)];
                if (other == invalid)
                  other = c;
                else
                  root[find(c)] = find(other);
              }
        // the distance of each FE cell to the PD cells, largest per island
        std::vector<double> island_depth(n, -1);
        if (n_pd > 0)
          {
            std::vector<unsigned int> of_pd;
            for (unsigned int i = 0; i < particles.size(); ++i)
              if (is_pd[particles.cell[i]])
                of_pd.push_back(i);
            const NearestPoint nearest_point(particles.position, &of_pd);
            for (unsigned int i = 0; i < particles.size(); ++i)
              if (const unsigned int c = particles.cell[i]; !is_pd[c])
                {
                  const auto [nearest, distance] = nearest_point(&particles.position[2 * i]);
                  double &d                      = island_depth[find(c)];
                  d                              = std::max(d, std::sqrt(distance));
                }
            for (unsigned int c = 0; c < n; ++c)
              if (!is_pd[c] && island_depth[find(c)] < delta)
                is_pd[c] = 1, filled = true;
          }
        // slivers: the FE cells within delta of the FE particle nearest a sliver
        for (const Sliver &t : slivers())
          {
            const double *z = &particles.position[2 * nearest_fe[t.particle]];
            for (unsigned int i = 0; i < particles.size(); ++i)
              if (const unsigned int c = particles.cell[i];
                  !is_pd[c] &&
                  std::hypot(particles.position[2 * i] - z[0], particles.position[2 * i + 1] - z[1]) <= delta)
                is_pd[c] = 1, filled = true;
          }
        if (!filled)
          break;
      }
    n_pd = static_cast<unsigned int>(std::count(is_pd.begin(), is_pd.end(), 1));
    partition();
    for (unsigned int c = 0; c < n; ++c)
      if (is_pd[c] && !old_pd[c])
        switched_at[c] = factor;
  }

  void
  HybridSolver::bonds_broken(const std::vector<std::size_t> &entries)
  {
    for (const std::size_t b : entries)
      {
        if (w[b] == 0)
          continue;
        splice->remove_bond(model.particles, model.family, model.family.owner(b), b, w[b]);
        w[b]         = 0;
        rows_changed = true;
      }
  }

  std::vector<double>
  HybridSolver::saved_state() const
  {
    // the floor, per cell the load factor it became PD at (-1: FE), the
    // switches (7 numbers each), the unknowns
    std::vector<double> state{reference_floor};
    state.insert(state.end(), switched_at.begin(), switched_at.end());
    state.push_back(static_cast<double>(events.size()));
    for (const Switch &e : events)
      state.insert(state.end(), {e.factor, double(e.marked), double(e.switched), double(e.pd_cells), e.strain,
                                 e.stretch, double(e.refined)});
    state.insert(state.end(), q.begin(), q.end());
    return state;
  }

  void
  HybridSolver::restore_state(const std::vector<double> &state)
  {
    const std::size_t n_cells = switched_at.size();
    AssertThrow(state.size() > n_cells, dealii::ExcMessage("hybrid: the checkpoint holds another hybrid system"));
    std::vector<std::uint8_t> pd(n_cells);
    for (std::size_t c = 0; c < n_cells; ++c)
      pd[c] = state[1 + c] >= 0;
    for (std::size_t c = 0; c < n_cells; ++c)
      AssertThrow(pd[c] || !is_pd[c], dealii::ExcMessage("hybrid: the checkpoint has FE cells that are PD here"));
    if (pd != is_pd)
      switch_cells(pd, 0);
    std::size_t k = 1 + n_cells;
    AssertThrow(state.size() > k, dealii::ExcMessage("hybrid: the checkpoint holds another hybrid system"));
    const auto n_events = static_cast<std::size_t>(state[k++]);
    AssertThrow(state.size() == k + 7 * n_events + q.size(),
                dealii::ExcMessage("hybrid: the checkpoint holds another hybrid system"));
    events.clear();
    for (std::size_t e = 0; e < n_events; ++e, k += 7)
      events.push_back({state[k], static_cast<unsigned int>(state[k + 1]), static_cast<unsigned int>(state[k + 2]),
                        static_cast<unsigned int>(state[k + 3]), state[k + 4], state[k + 5],
                        static_cast<unsigned int>(state[k + 6])});
    reference_floor = state[0];
    std::copy(state.begin() + 1, state.begin() + 1 + n_cells, switched_at.begin());
    std::copy(state.begin() + k, state.end(), q.begin());
  }

  HybridSolver::Held
  HybridSolver::held_at(const double factor, const std::vector<double> &body_force,
                        const solvers::FixedDofs &fixed) const
  {
    const SpliceSystem &s       = *splice;
    const unsigned int  n       = s.n_unknowns();
    const auto          n_loads = static_cast<unsigned int>(loads.displacements.size());
    Held                h{std::vector<double>(n, 0.),
           std::vector<std::uint8_t>(n, 0),
           std::vector<double>(n, 0.),
           {},
           std::vector<unsigned int>(n, n_loads),
           0};
    std::vector<double> unused(n);
    s.hold_prescribed(loads.displacements, factor, h.held, unused, &h.load_of);
    // a held particle's row: the load of its degree of freedom in the model's constraints
    const auto &dofs = model.constraints.dofs();
    for (const unsigned int d : fixed.dofs)
      if (const unsigned int r = s.particle_unknown(d / 2, d % 2); r < n)
        {
          h.held[r]        = 1;
          const auto found = std::lower_bound(dofs.begin(), dofs.end(), d);
          if (found != dofs.end() && *found == d)
            h.load_of[r] = model.constraints.load_of_dof()[found - dofs.begin()];
        }

    // pins against the rigid motions the held unknowns leave free (all
    // three for a free body, one for a roller), among the FE unknowns when
    // there are any (doc/theory.md §11)
    const unsigned int candidates = s.n_fe_unknowns() > 0 ? s.n_fe_unknowns() : n;
    // the candidates by point, with the unknown of each component there
    std::map<std::pair<double, double>, std::array<unsigned int, 2>> at_point;
    for (unsigned int r = 0; r < candidates; ++r)
      at_point.try_emplace({s.unknown_point(r)[0], s.unknown_point(r)[1]}, std::array<unsigned int, 2>{n, n})
        .first->second[s.unknown_component(r)] = r;
    std::vector<dealii::Point<2>>                          points;
    std::vector<std::array<unsigned int, 2>>               unknowns;
    std::vector<std::uint8_t>                              can_pin;
    std::vector<std::pair<dealii::Point<2>, unsigned int>> held_points;
    for (unsigned int r = 0; r < n; ++r)
      if (h.held[r])
        held_points.emplace_back(s.unknown_point(r), s.unknown_component(r));
    for (const auto &[xy, both] : at_point)
      {
        points.emplace_back(xy.first, xy.second);
        unknowns.push_back(both);
        for (const unsigned int r : both)
          can_pin.push_back(r < n && !h.held[r]);
      }
    const RigidPins chosen = rigid_motion_pins(points, can_pin, held_points);
    if (!chosen.complete)
      throw NumericalFailure("hybrid: no unknowns are left to pin the free rigid motions of the body");
    for (const auto &pin : chosen.pins)
      {
        const unsigned int r = unknowns[pin.point][pin.component];
        h.pins.push_back(r);
        h.held[r] = 1;
      }
    load_at(factor, body_force, fixed, h);
    return h;
  }

  void
  HybridSolver::load_at(const double factor, const std::vector<double> &body_force, const solvers::FixedDofs &fixed,
                        Held &h) const
  {
    const SpliceSystem &s = *splice;
    const unsigned int  n = s.n_unknowns();
    for (unsigned int r = 0; r < s.n_fe_unknowns(); ++r)
      h.f[r] = factor * fe_traction[r];
    for (unsigned int i = 0; i < model.particles.size(); ++i)
      for (unsigned int k = 0; k < 2; ++k)
        if (const unsigned int r = s.particle_unknown(i, k); r < n)
          h.f[r] = factor * body_force[2 * i + k] * model.particles.volume[i];
    // the prescribed values (hold_prescribed marks and sets only rows it has not marked yet)
    std::vector<std::uint8_t> prescribed(n, 0);
    std::vector<double>       values(n, 0.);
    s.hold_prescribed(loads.displacements, factor, prescribed, values);
    for (unsigned int r = 0; r < n; ++r)
      if (prescribed[r])
        h.values[r] = values[r];
    for (std::size_t k = 0; k < fixed.dofs.size(); ++k)
      if (const unsigned int r = s.particle_unknown(fixed.dofs[k] / 2, fixed.dofs[k] % 2); r < n)
        h.values[r] = fixed.values[k];
    double load = 0;
    for (unsigned int r = 0; r < n; ++r)
      if (!h.held[r])
        load += h.f[r] * h.f[r];
    h.free_load = std::sqrt(load);
  }

  solvers::Result
  HybridSolver::check(const Held &h) const
  {
    const unsigned int     n = splice->n_unknowns();
    dealii::Vector<double> kq(n);
    splice->matrix().vmult(kq, dealii::Vector<double>(q.begin(), q.end()));
    double residual = 0, load = 0;
    for (unsigned int r = 0; r < n; ++r)
      {
        load += h.f[r] * h.f[r];
        if (!h.held[r])
          residual += (kq[r] - h.f[r]) * (kq[r] - h.f[r]);
      }
    solvers::Result result;
    result.reference = std::sqrt(load);
    result.residual  = load > 0 ? std::sqrt(residual / load) : std::sqrt(residual);
    return result;
  }

  Reaction
  HybridSolver::reaction(const pd::LoadedBody &body, const std::vector<double> &, const double factor) const
  {
    const Held             h = held_at(factor, body.load, {model.constraints.dofs(), body.held_values(factor)});
    dealii::Vector<double> kq(splice->n_unknowns());
    splice->matrix().vmult(kq, dealii::Vector<double>(q.begin(), q.end()));
    Reaction r;
    r.supports.assign(loads.displacements.size(), {{0, 0}});
    for (unsigned int row = 0; row < splice->n_unknowns(); ++row)
      {
        const unsigned int c = splice->unknown_component(row);
        r.add_load(c, h.f[row]);
        const double force = kq[row] - h.f[row];
        if (!h.held[row])
          r.residual[c] -= force;
        else if (h.load_of[row] < r.supports.size())
          r.supports[h.load_of[row]][c] += force;
        else
          r.pins[c] += force; // pinned against a rigid motion
      }
    return r;
  }

  solvers::Result
  HybridSolver::linear_solve(const Held &h)
  {
    const auto         start = std::chrono::steady_clock::now();
    const unsigned int n     = splice->n_unknowns();
    solvers::Result    result;
    if (solver.linear_solver == solvers::LinearSolver::gmres_amg)
      {
        dealii::SparseMatrix<double> k;
        dealii::Vector<double>       rhs;
        splice->held_system(h.f, h.held, h.values, k, rhs);
        dealii::TrilinosWrappers::SparseMatrix matrix;
        matrix.reinit(k);
        dealii::TrilinosWrappers::PreconditionAMG                 amg;
        dealii::TrilinosWrappers::PreconditionAMG::AdditionalData data;
        data.elliptic              = false; // a non-symmetric operator
        data.higher_order_elements = parameters.fe_degree > 1;
        data.smoother_sweeps       = 2;
        amg.initialize(matrix, data);
        const auto setup     = std::chrono::steady_clock::now();
        result.setup_seconds = std::chrono::duration<double>(setup - start).count();
        dealii::TrilinosWrappers::MPI::Vector x(matrix.locally_owned_domain_indices(), MPI_COMM_SELF),
          b(matrix.locally_owned_range_indices(), MPI_COMM_SELF);
        for (unsigned int r = 0; r < n; ++r)
          x[r] = q[r], b[r] = rhs[r];
        dealii::SolverControl                 control(2000, solver.tolerance * 1e-3 * b.l2_norm());
        dealii::TrilinosWrappers::SolverGMRES gmres(control,
                                                    dealii::TrilinosWrappers::SolverGMRES::AdditionalData(false, 200));
        try
          {
            gmres.solve(matrix, x, b, amg);
          }
        catch (const std::exception &)
          {
            throw NumericalFailure("hybrid: GMRES + AMG did not converge within " +
                                   std::to_string(control.last_step()) + " iterations (residual " +
                                   std::to_string(control.last_value()) + "); the direct solver may still solve it");
          }
        for (unsigned int r = 0; r < n; ++r)
          q[r] = x[r];
        result.linear_iterations = control.last_step();
      }
    else
      {
        try
          {
            q = splice->solve(h.f, h.held, h.values);
          }
        catch (const dealii::ExceptionBase &e)
          {
            // UMFPACK on a singular matrix: a piece that nothing holds; its
            // first sentence names the routine and status, the rest is advice
            const std::string message = library_message(e);
            throw NumericalFailure("hybrid: UMFPACK could not solve the system (" +
                                   message.substr(0, message.find(". ")) +
                                   "): a piece of the body that nothing holds?");
          }
        result.linear_iterations = 1;
      }
    if (!std::all_of(q.begin(), q.end(), [](const double v) { return std::isfinite(v); }))
      throw NumericalFailure("the hybrid system has no unique solution (a non-finite displacement)");
    const solvers::Result checked = check(h);
    result.reference              = checked.reference;
    result.residual               = checked.residual;
    result.iterations             = 1;
    result.converged              = true;
    result.seconds                = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    result.solve_seconds          = result.seconds - result.setup_seconds;
    return result;
  }

  solvers::Result
  HybridSolver::relax(pd::LoadedBody &body, const std::function<double(unsigned int)> &factor_of,
                      const double final_factor, const AfterIteration &after)
  {
    const auto             start  = std::chrono::steady_clock::now();
    const unsigned int     n      = splice->n_unknowns();
    double                 factor = factor_of(0);
    Held                   h      = held_at(factor, body.load, {model.constraints.dofs(), body.held_values(factor)});
    std::vector<double>    v(n, 0.), f_old(n, 0.);
    dealii::Vector<double> q_vector(n), kq(n);
    const double           body_size = model.particles.diameter();
    solvers::Result        result;
    double                 largest_reference = reference_floor;
    for (unsigned int it = 0;; ++it)
      {
        if (const double next = std::min(factor_of(it), final_factor); next != factor)
          {
            factor = next;
            load_at(factor, body.load, {model.constraints.dofs(), body.held_values(factor)}, h);
          }
        for (unsigned int r = 0; r < n; ++r)
          if (h.held[r])
            q[r] = h.values[r];
        std::copy(q.begin(), q.end(), q_vector.begin());
        splice->matrix().vmult(kq, q_vector);
        // ||F||^2 of the free rows, ||reaction||^2 of the held ones, q^T K_local q, q^T q
        const auto   sums          = parallel::sum<4>(n, [&](const std::size_t r, std::array<double, 4> &acc) {
          const double force = h.f[r] - kq[r];
          if (h.held[r])
            {
              acc[1] += force * force;
              return;
            }
          acc[0] += force * force;
          if (it > 0 && v[r] != 0)
            acc[2] += q[r] * q[r] * (f_old[r] - force) / (lambda[r] * v[r]);
          acc[3] += q[r] * q[r];
        });
        const double residual_norm = std::sqrt(sums[0]);
        largest_reference          = std::max({largest_reference, h.free_load, std::sqrt(sums[1])});
        result.reference           = largest_reference;
        result.residual            = result.reference > 0 ? residual_norm / result.reference : residual_norm;
        result.iterations          = it;
        if (!std::isfinite(residual_norm))
          throw NumericalFailure("hybrid ADR: a non-finite force in iteration " + std::to_string(it));
        if (it % 100 == 0)
          {
            if (const double largest = largest_unknown(); largest > body_size)
              {
                std::ostringstream message;
                message << "hybrid ADR diverged: a displacement reached " << largest << " m, more than the body's size "
                        << body_size << " m, in iteration " << it << " (residual " << result.residual
                        << "): a mechanism, a loaded piece without support, or a load beyond what the body can carry";
                throw NumericalFailure(message.str());
              }
          }
        if (factor >= final_factor && (residual_norm <= solver.tolerance * result.reference || residual_norm == 0))
          {
            result.converged = true;
            break;
          }
        if (it >= solver.max_iterations)
          break;
        // damping (18), velocity Verlet (21)-(23) with Delta t = 1
        const auto [keep, push] = solvers::adr_damping(it == 0, sums[2], sums[3]);
        for (unsigned int r = 0; r < n; ++r)
          {
            const double force = h.held[r] ? 0. : h.f[r] - kq[r];
            v[r]               = it == 0 ? 0.5 * force / lambda[r] : keep * v[r] + push * force / lambda[r];
            q[r] += v[r];
            f_old[r] = force;
          }
        if (after)
          {
            const Next next = after(it, factor, result.residual);
            if (next == Next::stop)
              {
                result.stopped = true;
                break;
              }
            if (next == Next::reload)
              load_at(factor, body.load, {model.constraints.dofs(), body.held_values(factor)}, h);
          }
      }
    reference_floor = std::max(reference_floor, result.reference);
    result.seconds  = result.solve_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return result;
  }

  double
  HybridSolver::largest_unknown() const
  {
    double largest = 0;
    for (const double value : q)
      largest = std::max(largest, std::abs(value));
    return largest;
  }

  void
  HybridSolver::to_particles(const bool free_body, std::vector<double> &u) const
  {
    u = splice->particle_displacement(q);
    if (free_body)
      pd::remove_rigid_motion(model.particles, u);
  }

  std::string
  HybridSolver::break_bonds(pd::LoadedBody &body, std::size_t &broken)
  {
    // the real particles' displacement is q; the others' bonds do not break
    std::vector<double> u(2 * model.particles.size(), 0.);
    for (unsigned int i = 0; i < model.particles.size(); ++i)
      for (unsigned int k = 0; k < 2; ++k)
        if (const unsigned int r = splice->particle_unknown(i, k); r < splice->n_unknowns())
          u[2 * i + k] = q[r];
    broken = body.break_bonds(u, 0);
    bonds_broken(body.last_broken);
    for (const std::size_t b : body.last_broken)
      {
        for (const unsigned int p : {model.family.owner(b), model.family.neighbours[b]})
          if (near_fe[p] != invalid)
            {
              std::ostringstream message;
              message << "PD/FE coupling: a bond of the particle at " << point_text(model.particles, p)
                      << " broke within 2 delta = " << 2 * model.family.horizon << " m of the FE cell at "
                      << point_text(model.particles, near_fe[p])
                      << " (doc/theory.md §17.7): the PD region is too small there; make it larger ("
                      << parameters.region_origin << ")";
              return message.str();
            }
      }
    return {};
  }

  solvers::Result
  HybridSolver::solve(const std::vector<double> &body_force, const solvers::FixedDofs &fixed,
                      const bool remove_rigid_modes, std::vector<double> &u, std::ostream *)
  {
    solvers::Result result;
    if (method == "adr")
      {
        pd::LoadedBody body(model, false, remove_rigid_modes);
        body.load = body_force;
        result    = relax(body, [](unsigned int) { return 1.; }, 1., {});
      }
    else
      result = linear_solve(held_at(1, body_force, fixed));
    to_particles(remove_rigid_modes, u);
    return result;
  }

  solvers::Result
  HybridSolver::linear_response(const pd::LoadedBody &body, const solvers::Parameters &)
  {
    const auto result = linear_solve(held_at(1, body.load, {model.constraints.dofs(), body.held_values(1)}));
    unit_q            = q;
    unit_free_body    = body.free_body;
    return result;
  }

  void
  HybridSolver::elastic_state(const double factor, std::vector<double> &u)
  {
    for (std::size_t r = 0; r < q.size(); ++r)
      q[r] = factor * unit_q[r];
    to_particles(unit_free_body, u);
  }

  void
  HybridSolver::scale_state(const double ratio, std::vector<double> &u)
  {
    for (double &v : q)
      v *= ratio;
    for (double &v : u)
      v *= ratio;
  }

  solvers::StageResult
  HybridSolver::run_stage(const solvers::LoadStage &stage, pd::LoadedBody &body, std::vector<double> &u,
                          solvers::StageObserver &observer)
  {
    solvers::StageResult r;
    r.factor              = stage.factor;
    body.kinematics       = pd::Kinematics::linearized; // the hybrid rows are the linearised PD
    const auto accumulate = [&r](const solvers::Result &s) {
      r.iterations += s.iterations;
      r.linear_iterations += s.linear_iterations;
      r.setup_seconds += s.setup_seconds;
      r.solve_seconds += s.solve_seconds;
      r.last = s;
    };
    try
      {
        if (method != "adr")
          {
            accumulate(linear_solve(
              held_at(stage.factor, body.load, {model.constraints.dofs(), body.held_values(stage.factor)})));
            observer.progress(1, 0, stage.factor, r.last.residual);
            r.equilibrium = true;
            to_particles(body.free_body, u);
            return r;
          }
        // after a refinement while bonds broke: the relaxation goes on from the state carried over
        const bool resume = std::exchange(interrupted, false);
        // the rows assembled anew when bonds broke in an earlier stage: a run
        // restarted at a stage (its checkpoint) then has the same matrix
        if (rows_changed)
          {
            const auto kept = q;
            build();
            q = kept;
          }
        // ADR (doc/theory.md §12, §17.7): a load step first relaxes to
        // equilibrium without breaking; then bonds break after every iteration
        std::size_t  broken_in_stage = 0;
        unsigned int last_check      = 0;
        bool         checked = false, unchecked = false;
        const auto   factor_of = [&stage](const unsigned int it) {
          return stage.ramp() ? stage.start + stage.ramp_rate * (it + 1) : stage.factor;
        };
        const auto quiet = [&](const unsigned int it, const double factor, const double residual) {
          if (stop_requested())
            {
              r.stopped = true;
              return Next::stop;
            }
          observer.progress(it, 0, factor, residual);
          return Next::go_on;
        };
        // Coupling/Adaptive (doc/theory.md §17.9): the cells the indicators
        // mark in the breaking phase, for a switch between two relaxations
        const bool   adaptive = parameters.adaptive && body.breaking;
        Scan         pending;
        unsigned int breaking_iterations = 0; // of the stage, over the relaxations a switch restarts
        const auto   breaking            = [&](unsigned int, const double factor, const double residual) {
          if (stop_requested())
            {
              r.stopped = true;
              return Next::stop;
            }
          r.factor      = factor;
          const auto it = breaking_iterations++;
          if (adaptive)
            {
              // before any bond breaks: the bonds near the FE cells every
              // iteration, the FE strain every 10
              pending = scan(q, it % 10 == 0);
              if (!pending.marked.empty())
                {
                  // no switch once the body has come apart: that is its failure
                  bool load_changed = false;
                  if (unchecked && !body.check_pieces(factor, load_changed))
                    pending.marked.clear();
                  checked = true, unchecked = false, last_check = it;
                  return Next::stop;
                }
            }
          std::size_t       found    = 0;
          const std::string too_near = break_bonds(body, found);
          if (!too_near.empty())
            {
              // after the specimen has come apart, bonds break anywhere: that is its failure
              bool load_changed = false;
              if (body.check_pieces(factor, load_changed))
                r.failure = too_near;
              return Next::stop;
            }
          broken_in_stage += found;
          unchecked = unchecked || found > 0;
          Next next = Next::go_on;
          if (unchecked && (!checked || it - last_check >= 20))
            {
              checked = true, unchecked = false, last_check = it;
              bool load_changed = false;
              if (!body.check_pieces(factor, load_changed))
                return Next::stop;
              if (load_changed)
                next = Next::reload;
            }
          observer.progress(it, broken_in_stage, factor, residual);
          return next;
        };
        // a load step first relaxes to equilibrium without breaking (with
        // Adaptive: switching and relaxing again until no cell is marked),
        // then breaks the bonds above s0; false: the stage ends here
        const auto settle = [&]() {
          for (;;)
            {
              // the rows are linear: one linear solve, unless a piece that
              // nothing holds (debris) makes the system singular; then ADR
              try
                {
                  accumulate(linear_solve(
                    held_at(stage.factor, body.load, {model.constraints.dofs(), body.held_values(stage.factor)})));
                  observer.progress(0, 0, stage.factor, r.last.residual);
                }
              catch (const NumericalFailure &)
                {
                  accumulate(relax(body, factor_of, stage.factor, quiet));
                }
              if (!r.last.converged || r.stopped)
                {
                  if (!r.last.converged && !r.stopped)
                    r.failure = "hybrid ADR did not converge within " + std::to_string(r.last.iterations) +
                                " iterations at load factor " + std::to_string(stage.factor);
                  return false;
                }
              if (!adaptive)
                break;
              const Scan s = scan(q, true);
              if (s.marked.empty())
                break;
              switch_marked(s, stage.factor, observer);
              if (!refine.empty())
                {
                  r.remesh = true;
                  return false;
                }
            }
          std::size_t found = 0;
          r.failure         = break_bonds(body, found);
          broken_in_stage += found;
          bool load_changed = false;
          if (!r.failure.empty() || (!body.last_broken.empty() && !body.check_pieces(stage.factor, load_changed)))
            return false;
          if (body.last_broken.empty())
            {
              r.equilibrium = true;
              return false;
            }
          return true;
        };
        // ADR that has not converged while bonds break (doc/theory.md §17.7):
        // the rows are linear, so the equilibrium with the bonds as they are
        // is one linear solve. If it has one, the bonds above s0 there break
        // and ADR goes on from it (true); if the system is singular or its
        // solution leaves the body, the cracked body is a mechanism of the
        // linearised hybrid that ADR drifts along, and the specimen has failed
        // (false, as the failure of a body without broken bonds)
        const auto stalled = [&]() {
          const unsigned int iterations = r.last.iterations;
          std::string        singular;
          try
            {
              accumulate(linear_solve(
                held_at(stage.factor, body.load, {model.constraints.dofs(), body.held_values(stage.factor)})));
              const double largest = largest_unknown();
              if (const double size = model.particles.diameter(); largest > size)
                singular = "its solution reaches " + std::to_string(largest) + " m, more than the body's size " +
                           std::to_string(size) + " m";
            }
          catch (const NumericalFailure &failure)
            {
              singular = failure.what();
            }
          if (singular.empty())
            {
              std::size_t found    = 0;
              const auto  too_near = break_bonds(body, found);
              broken_in_stage += found;
              observer.progress(breaking_iterations, broken_in_stage, stage.factor, r.last.residual);
              bool load_changed = false;
              if (!too_near.empty())
                {
                  if (body.check_pieces(stage.factor, load_changed))
                    r.failure = too_near;
                  return false;
                }
              return found == 0 || body.check_pieces(stage.factor, load_changed);
            }
          r.last.converged       = false;
          const std::string what = "hybrid ADR did not converge within " + std::to_string(iterations) +
                                   " iterations at load factor " + std::to_string(stage.factor) +
                                   ", and the linearised system with the bonds as they are has no bounded solution (" +
                                   singular + ")";
          if (body.broken_bonds > 0)
            {
              body.specimen_failure =
                "the cracked body is a mechanism under the load: " + what + ": the specimen has failed";
              body.specimen_failed = true;
            }
          else
            r.failure = what;
          return false;
        };
        if (!stage.ramp() && body.breaking && !resume && !settle())
          {
            to_particles(body.free_body, u);
            return r;
          }
        for (;;)
          {
            pending.marked.clear();
            accumulate(
              relax(body, factor_of, stage.factor, body.breaking ? AfterIteration(breaking) : AfterIteration(quiet)));
            if (pending.marked.empty())
              {
                if (r.last.converged || r.last.stopped || !body.breaking || !stalled())
                  break;
                continue;
              }
            // the crack runs on in the grown PD region, from the state carried over
            switch_marked(pending, r.factor, observer);
            if (!refine.empty())
              {
                r.remesh    = true;
                interrupted = true;
                to_particles(body.free_body, u);
                return r;
              }
          }
        to_particles(body.free_body, u);
        if (!r.failure.empty() || body.specimen_failed || r.stopped)
          return r;
        r.factor =
          stage.ramp() ? std::min(stage.factor, stage.start + stage.ramp_rate * (r.last.iterations + 1)) : stage.factor;
        r.equilibrium = r.last.converged && !r.last.stopped;
        if (!r.last.converged && !r.last.stopped)
          r.failure = "hybrid ADR did not converge within " + std::to_string(r.last.iterations) +
                      " iterations at load factor " + std::to_string(r.factor);
      }
    catch (const NumericalFailure &failure)
      {
        // a free piece after fracture shows as divergence: name it if it is
        // one; else, after fracture, the cracked body is a mechanism of the
        // linearised hybrid (a piece hinged on its last bonds, which a
        // rotation does not stretch): the specimen has failed
        bool load_changed = false;
        if (body.check_pieces(r.factor, load_changed))
          {
            if (body.breaking && body.broken_bonds > 0)
              {
                body.specimen_failure = "the cracked body is a mechanism under the load at load factor " +
                                        std::to_string(r.factor) + " (" + failure.what() + "): the specimen has failed";
                body.specimen_failed = true;
              }
            else
              r.failure = failure.what();
          }
        to_particles(body.free_body, u);
      }
    return r;
  }
} // namespace pdfe::coupling
