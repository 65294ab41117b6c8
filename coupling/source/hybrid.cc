// The scene's PD/FE hybrid (doc/theory.md §17.6): the Coupling subsection,
// the PD cells of its region, and the quasi-static solver of the hybrid body.
#include <pdfe/base/exceptions.h>
#include <pdfe/base/rigid_pins.h>
#include <pdfe/coupling/hybrid.h>
#include <pdfe/solvers/implicit.h>

#include <algorithm>
#include <array>
#include <map>
#include <chrono>
#include <cmath>

namespace pdfe::coupling
{
  bool
  Region::contains(const dealii::Point<2> &x) const
  {
    switch (shape)
      {
        case Shape::all:
          return true;
        case Shape::disc:
          return std::hypot(x[0] - values[0], x[1] - values[1]) <= values[2];
        case Shape::ring:
          {
            const double r = std::hypot(x[0] - values[0], x[1] - values[1]);
            return r >= values[2] && r <= values[3];
          }
        case Shape::box:
          return x[0] >= values[0] && x[1] >= values[1] && x[0] <= values[2] && x[1] <= values[3];
      }
    return false;
  }

  void
  Parameters::declare_parameters(dealii::ParameterHandler &prm)
  {
    prm.enter_subsection("Coupling");
    prm.declare_entry("Method", "none", dealii::Patterns::Selection(enum_names<Method>()),
                      "none: PD everywhere (FE only as the reference). splice: one body, FE where it is "
                      "elastic and PD in the PD region, solved as one system (doc/theory.md §17).");
    prm.declare_entry("PD region", "all", dealii::Patterns::Anything(),
                      "Where the body is PD (a cell whose barycentre lies in a part), parts separated by "
                      "';': 'all', 'disc CX, CY, R', 'ring CX, CY, R_INNER, R_OUTER', "
                      "'box XMIN, YMIN, XMAX, YMAX' [m].");
    prm.declare_entry("FE degree", "1", dealii::Patterns::Anything(), "Degree p of the FE cells' Q_p elements: 1 or 2.");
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
        const auto   blank = part.find(' ');
        const auto   kind  = part.substr(0, blank);
        const auto   numbers = scene::split(blank == std::string::npos ? "" : part.substr(blank + 1), ',');
        Region       region;
        const std::map<std::string, std::pair<Region::Shape, std::size_t>> shapes = {
          {"all", {Region::Shape::all, 0}},
          {"disc", {Region::Shape::disc, 3}},
          {"ring", {Region::Shape::ring, 4}},
          {"box", {Region::Shape::box, 4}}};
        const auto shape = shapes.find(kind);
        bool       good  = shape != shapes.end() && (numbers.size() == shape->second.second ||
                                               (shape->second.second == 0 && numbers.size() == 1 && numbers[0].empty()));
        if (good)
          {
            region.shape = shape->second.first;
            for (std::size_t k = 0; k < shape->second.second; ++k)
              {
                double value = 0;
                good         = good && scene::parse_double(numbers[k], value) && std::isfinite(value);
                region.values.push_back(value);
              }
          }
        if (good && region.shape == Region::Shape::disc)
          good = region.values[2] > 0;
        if (good && region.shape == Region::Shape::ring)
          good = region.values[2] >= 0 && region.values[3] > region.values[2];
        if (good && region.shape == Region::Shape::box)
          good = region.values[0] < region.values[2] && region.values[1] < region.values[3];
        if (!good)
          entries.fail("PD region", "'" + part +
                                      "' is not 'all', 'disc CX, CY, R' (R > 0), 'ring CX, CY, R_INNER, R_OUTER' "
                                      "(0 <= R_INNER < R_OUTER) or 'box XMIN, YMIN, XMAX, YMAX' (XMIN < XMAX, "
                                      "YMIN < YMAX) [m]");
        pd_region.push_back(region);
      }
    if (pd_region.empty())
      entries.fail("PD region", "is empty; 'all' makes the whole body PD");
    const std::string degree = entries.get("FE degree");
    if (degree != "1" && degree != "2")
      entries.fail("FE degree", "must be 1 or 2");
    fe_degree = degree == "1" ? 1 : 2;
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

  HybridSolver::HybridSolver(const dealii::Triangulation<2> &tria_,
                             const pd::Model                &model_,
                             const scene::Loads             &loads_,
                             const scene::Material          &material,
                             const Parameters               &parameters_)
    : tria(tria_)
    , model(model_)
    , loads(loads_)
    , parameters(parameters_)
    , elasticity{material.youngs_modulus, material.poissons_ratio, material.thickness}
    , is_pd(pd_cells(tria_, parameters_))
  {
    n_pd = static_cast<unsigned int>(std::count(is_pd.begin(), is_pd.end(), 1));
    if (n_pd == 0)
      throw InputError(parameters.region_origin + ": the PD region holds no cell barycentre of the mesh");
    solvers::Parameters linear;
    linear.method = "implicit";
    w             = solvers::ImplicitSolver(model.particles, model.family, model.bonds, linear).pair_stiffness();
    build();
  }

  void
  HybridSolver::build()
  {
    splice      = std::make_unique<SpliceSystem>(tria, model.particles, model.family, w, is_pd, parameters.fe_degree,
                                            elasticity);
    fe_traction = splice->traction_force(loads.tractions);
  }

  void
  HybridSolver::bonds_broken(const std::vector<std::size_t> &entries)
  {
    for (const std::size_t b : entries)
      w[b] = 0;
    build();
  }

  solvers::Result
  HybridSolver::solve(const std::vector<double> &body_force,
                      const solvers::FixedDofs  &fixed,
                      const bool                 remove_rigid_modes,
                      std::vector<double>       &u,
                      std::ostream *)
  {
    return solve_at(1, body_force, fixed, remove_rigid_modes, u);
  }

  solvers::Result
  HybridSolver::solve_at(const double               factor,
                         const std::vector<double> &body_force,
                         const solvers::FixedDofs  &fixed,
                         const bool                 free_body,
                         std::vector<double>       &u)
  {
    const auto         start = std::chrono::steady_clock::now();
    const SpliceSystem &s    = *splice;
    const unsigned int n     = s.n_unknowns();
    std::vector<double> f(n, 0.), values(n, 0.);
    std::vector<std::uint8_t> held(n, 0);
    for (unsigned int r = 0; r < s.n_fe_unknowns(); ++r)
      f[r] = factor * fe_traction[r];
    for (unsigned int i = 0; i < model.particles.size(); ++i)
      for (unsigned int k = 0; k < 2; ++k)
        if (const unsigned int r = s.particle_unknown(i, k); r < n)
          f[r] = body_force[2 * i + k] * model.particles.volume[i];
    s.hold_prescribed(loads.displacements, factor, held, values);
    for (std::size_t k = 0; k < fixed.dofs.size(); ++k)
      if (const unsigned int r = s.particle_unknown(fixed.dofs[k] / 2, fixed.dofs[k] % 2); r < n)
        held[r] = 1, values[r] = fixed.values[k];

    // pins against the rigid motions the held unknowns leave free (all
    // three for a free body, one for a roller), among the FE unknowns when
    // there are any (doc/theory.md §11)
    std::vector<unsigned int> pins;
    {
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
        if (held[r])
          held_points.emplace_back(s.unknown_point(r), s.unknown_component(r));
      for (const auto &[xy, both] : at_point)
        {
          points.emplace_back(xy.first, xy.second);
          unknowns.push_back(both);
          for (const unsigned int r : both)
            can_pin.push_back(r < n && !held[r]);
        }
      const RigidPins chosen = rigid_motion_pins(points, can_pin, held_points);
      if (!chosen.complete)
        throw NumericalFailure("hybrid: no unknowns are left to pin the free rigid motions of the body");
      for (const auto &pin : chosen.pins)
        {
          const unsigned int r = unknowns[pin.point][pin.component];
          pins.push_back(r);
          held[r]   = 1;
          values[r] = 0;
        }
    }

    const std::vector<double> q = s.solve(f, held, values);
    if (!std::all_of(q.begin(), q.end(), [](const double v) { return std::isfinite(v); }))
      throw NumericalFailure("the hybrid system has no unique solution (a non-finite displacement)");

    // the residual of the free rows and the reaction of the pins
    dealii::Vector<double> kq(n);
    s.matrix().vmult(kq, dealii::Vector<double>(q.begin(), q.end()));
    double residual = 0, load = 0, reaction = 0;
    for (unsigned int r = 0; r < n; ++r)
      {
        load += f[r] * f[r];
        if (std::find(pins.begin(), pins.end(), r) != pins.end())
          reaction += (kq[r] - f[r]) * (kq[r] - f[r]);
        else if (!held[r])
          residual += (kq[r] - f[r]) * (kq[r] - f[r]);
      }
    imbalance = pins.empty() || load == 0 ? 0 : std::sqrt(reaction / load);

    u = s.particle_displacement(q);
    if (free_body && !pins.empty())
      pd::remove_rigid_motion(model.particles, u);

    solvers::Result result;
    result.iterations        = 1;
    result.linear_iterations = 1;
    result.converged         = true;
    result.reference         = std::sqrt(load);
    result.residual          = load > 0 ? std::sqrt(residual / load) : std::sqrt(residual);
    result.seconds = result.solve_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return result;
  }

  solvers::StageResult
  HybridSolver::run_stage(const solvers::LoadStage &stage,
                          pd::LoadedBody           &body,
                          std::vector<double>      &u,
                          solvers::StageObserver   &observer)
  {
    solvers::StageResult r;
    r.factor = stage.factor;
    std::vector<double> b(body.load.size());
    for (std::size_t d = 0; d < b.size(); ++d)
      b[d] = stage.factor * body.load[d];
    r.last              = solve_at(stage.factor, b, {model.constraints.dofs(), body.held_values(stage.factor)},
                                   body.free_body, u);
    r.iterations        = 1;
    r.linear_iterations = 1;
    r.solve_seconds     = r.last.solve_seconds;
    r.equilibrium       = true;
    observer.progress(1, 0, stage.factor, r.last.residual);
    return r;
  }
} // namespace pdfe::coupling
