// The load protocols of a Simulation (SPEC §5, §6): load steps with
// breaking and re-equilibration, the paper's per-iteration ramp, the full
// load at once; the fracture measures of every state (damage, crack tip,
// (26), (27)-(28), dissipated energy); pieces that come loose; a clean stop
// on SIGINT / SIGTERM.
#include <pdfe/base/exceptions.h>
#include <pdfe/coupling/simulation.h>
#include <pdfe/pd/fracture.h>
#include <pdfe/pd/loading.h>
#include <pdfe/solvers/adr.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <iomanip>
#include <ostream>
#include <sstream>

namespace pdfe::coupling
{
  /// The boundary layer and geometry of the macroscopic stress and strain (27)-(28).
  struct MacroscopicGauge
  {
    std::vector<unsigned int> layer;  ///< particles
    dealii::Tensor<1, 2>      normal; ///< outward, mean over the faces
    double                    width  = 0;  ///< W: the length of the boundary [m]
    double                    length = 0;  ///< L: the body's extent along the normal [m]
    bool                      traction = false;
    double                    applied  = 0;  ///< the traction's normal stress at load factor 1 [Pa]
  };


  namespace
  {
    volatile std::sig_atomic_t received_signal = 0;

    void
    on_stop_signal(const int s)
    {
      received_signal = s;
    }

    /// SIGINT and SIGTERM ask the protocol to stop, for the lifetime of the guard.
    class SignalGuard
    {
    public:
      SignalGuard()
        : old_int(std::signal(SIGINT, on_stop_signal))
        , old_term(std::signal(SIGTERM, on_stop_signal))
      {
        received_signal = 0;
      }
      ~SignalGuard()
      {
        std::signal(SIGINT, old_int);
        std::signal(SIGTERM, old_term);
      }
      SignalGuard(const SignalGuard &) = delete;
      SignalGuard &
      operator=(const SignalGuard &) = delete;

    private:
      void (*old_int)(int);
      void (*old_term)(int);
    };

    std::string
    signal_name(const int s)
    {
      return s == SIGINT ? "SIGINT" : s == SIGTERM ? "SIGTERM" : "signal " + std::to_string(s);
    }

    MacroscopicGauge
    make_gauge(const dealii::Triangulation<2> &tria, const pd::Model &model, const scene::Scene &scene)
    {
      MacroscopicGauge               gauge;
      const mesh::BoundarySelector *selector = nullptr;
      const auto                    &post     = scene.postprocessing;
      if (!post.stress_strain_boundary.empty())
        selector = &post.stress_strain_boundary.front();
      else if (!scene.loads.tractions.empty())
        selector = &scene.loads.tractions.front().boundary;
      else if (!scene.loads.displacements.empty())
        selector = &scene.loads.displacements.front().boundary;
      if (!selector)
        return gauge;
      for (const auto &[cell, f] : selector->select(tria))
        {
          const dealii::Tensor<1, 2> edge = cell->face(f)->vertex(1) - cell->face(f)->vertex(0);
          dealii::Tensor<1, 2>       n;
          n[0] = edge[1];
          n[1] = -edge[0];
          if (n * (cell->face(f)->center() - cell->center()) < 0)
            n = -n;
          gauge.normal += n;  // |n| = the face length
          gauge.width += edge.norm();
        }
      gauge.normal /= gauge.normal.norm();
      double low = 1e300, high = -1e300;
      for (const auto &v : tria.get_vertices())
        {
          low  = std::min(low, v * gauge.normal);
          high = std::max(high, v * gauge.normal);
        }
      gauge.length = high - low;
      const auto in_layer = pd::boundary_layer(tria, model.particles, *selector, scene.loads.layer_depth);
      for (unsigned int i = 0; i < in_layer.size(); ++i)
        if (in_layer[i])
          gauge.layer.push_back(i);
      for (const auto &t : scene.loads.tractions)
        if (t.boundary.description() == selector->description())
          {
            gauge.traction = true;
            gauge.applied  = t.normal ? t.normal_stress : t.vector * gauge.normal;
          }
      return gauge;
    }
  } // namespace

  void
  Simulation::record_state(const double factor, const unsigned int iterations)
  {
    const auto &m = *model;
    const auto &x = m.particles.position;
    State       s;
    s.step              = history.size() + 1;
    s.load_factor       = factor;
    s.iterations        = iterations;
    s.broken_bonds      = broken_bonds;
    s.dissipated_energy = dissipated_energy;
    const auto damage   = pd::damage(m.family, m.bonds);
    s.max_damage        = damage.empty() ? 0. : *std::max_element(damage.begin(), damage.end());

    // the crack tip: the particle with D >= 1/2 farthest from the crack
    // origin (the start of the first pre-crack, else the body's centroid)
    dealii::Point<2> origin;
    if (!scene.fracture.pre_cracks.empty())
      origin = scene.fracture.pre_cracks.front().front();
    else
      {
        for (unsigned int i = 0; i < m.particles.size(); ++i)
          origin += dealii::Point<2>(x[2 * i], x[2 * i + 1]) / m.particles.size();
      }
    double farthest = -1, deviation = 0;
    unsigned int n_damaged = 0;
    for (unsigned int i = 0; i < m.particles.size(); ++i)
      {
        if (damage[i] > 0)
          {
            deviation += std::abs(x[2 * i + 1] - scene.postprocessing.expected_crack_line);
            ++n_damaged;
          }
        const double r = origin.distance(dealii::Point<2>(x[2 * i], x[2 * i + 1]));
        if (damage[i] >= 0.5)
          {
            s.crack_x_min = farthest < 0 ? x[2 * i] : std::min(s.crack_x_min, x[2 * i]);
            s.crack_x_max = farthest < 0 ? x[2 * i] : std::max(s.crack_x_max, x[2 * i]);
          }
        if (damage[i] >= 0.5 && r > farthest)
          {
            farthest = r;
            s.tip_x  = x[2 * i];
            s.tip_y  = x[2 * i + 1];
          }
      }
    s.crack_deviation = n_damaged > 0 ? deviation / n_damaged : 0.;

    // (27)-(28) on the gauge boundary
    if (!gauge)
      gauge = std::make_shared<const MacroscopicGauge>(make_gauge(tria, m, scene));
    if (!gauge->layer.empty())
      {
        double delta = 0, reaction = 0;
        for (const unsigned int i : gauge->layer)
          {
            delta += (displacement[2 * i] * gauge->normal[0] + displacement[2 * i + 1] * gauge->normal[1]) /
                     gauge->layer.size();
            // the internal force density on i, along the normal
            double f = 0;
            for (std::size_t b = m.family.offsets[i]; b < m.family.offsets[i + 1]; ++b)
              {
                const unsigned int j  = m.family.neighbours[b];
                const double       y0 = x[2 * j] + displacement[2 * j] - x[2 * i] - displacement[2 * i];
                const double       y1 = x[2 * j + 1] + displacement[2 * j + 1] - x[2 * i + 1] - displacement[2 * i + 1];
                const double       y  = std::hypot(y0, y1);
                f += m.bonds.stiffness[b] * (y - m.bonds.length[b]) / y *
                     (y0 * gauge->normal[0] + y1 * gauge->normal[1]);
              }
            reaction -= f * m.particles.volume[i];
          }
        s.strain = 2 * delta / gauge->length;
        s.stress = gauge->traction ? factor * gauge->applied :
                                     reaction / (gauge->width * m.particles.thickness);
      }
    pd::pieces(m.family, m.bonds, s.pieces);
    s.equilibrium = !specimen_failed;
    history.push_back(s);
  }

  void
  Simulation::run_protocol()
  {
    dealii::TimerOutput::Scope t(timer, "PD load protocol");
    auto             &m        = *model;
    const auto       &loading  = scene.loading;
    const bool        breaking = scene.fracture.enabled;
    const bool        free_body = scene.loads.pure_traction();
    const std::size_t n        = m.particles.size();
    auto              solver   = solvers::make_solver(m, scene.solver);
    solver_name                = solver->name();
    displacement.assign(2 * n, 0.);
    pending_maps = scene.output.damage_maps;
    std::sort(pending_maps.begin(), pending_maps.end());
    const SignalGuard guard;

    // the held values at a load factor: linear in it for the usual
    // expressions (then no parser calls in the loop)
    const auto &constraints = m.constraints;
    const auto  v0 = constraints.values(0.), v1 = constraints.values(1.), vh = constraints.values(0.5);
    bool        linear = true;
    for (std::size_t k = 0; k < v0.size(); ++k)
      linear = linear && std::abs(vh[k] - (v0[k] + v1[k]) / 2) <= 1e-12 * (std::abs(v0[k]) + std::abs(v1[k]));
    const auto held_at = [&](const double factor) {
      if (!linear)
        return constraints.values(factor);
      std::vector<double> v(v0.size());
      for (std::size_t k = 0; k < v.size(); ++k)
        v[k] = v0[k] + factor * (v1[k] - v0[k]);
      return v;
    };
    std::vector<std::uint8_t> constrained(n, 0);
    for (const unsigned int d : constraints.dofs())
      constrained[d / 2] = 1;

    // the load at factor 1; pieces that come loose lose theirs
    std::vector<double> load = m.body_force;
    double              total_load = 0;
    for (std::size_t d = 0; d < 2 * n; ++d)
      total_load += std::abs(load[d]) * m.particles.volume[d / 2];

    // After bonds broke: the pieces of the body. A free piece (no held
    // particle; with a free body, not the largest) of a few particles is
    // debris: it loses its load. A larger free piece under load has no
    // equilibrium: the specimen has failed (false).
    unsigned int n_pieces = 1;
    const auto   check_pieces = [&](const double factor) {
      const auto piece = pd::pieces(m.family, m.bonds, n_pieces);
      if (n_pieces == 1)
        return true;
      struct Piece
      {
        unsigned int size = 0, first = 0;
        bool         held = false;
        double       force[2] = {0, 0};
      };
      std::vector<Piece> p(n_pieces);
      for (unsigned int i = 0; i < n; ++i)
        {
          auto &q = p[piece[i]];
          if (q.size++ == 0)
            q.first = i;
          q.held = q.held || constrained[i];
          for (unsigned int c = 0; c < 2; ++c)
            q.force[c] += load[2 * i + c] * m.particles.volume[i];
        }
      const unsigned int body = std::max_element(p.begin(), p.end(), [](const Piece &a, const Piece &b) {
                                  return a.size < b.size;
                                }) - p.begin();
      const unsigned int debris = std::max<unsigned int>(10, n / 200);
      for (unsigned int k = 0; k < n_pieces; ++k)
        {
          if (p[k].held || (free_body && k == body))
            continue;
          if (p[k].size <= debris)
            {
              for (unsigned int i = 0; i < n; ++i)
                if (piece[i] == k)
                  load[2 * i] = load[2 * i + 1] = 0;
              continue;
            }
          if (std::hypot(p[k].force[0], p[k].force[1]) > 1e-6 * total_load)
            {
              const auto        &x = m.particles.position;
              std::ostringstream message;
              message << "the body broke into " << n_pieces << " pieces at load factor " << factor
                      << ": a piece of " << p[k].size << " particles (the first at (" << x[2 * p[k].first]
                      << ", " << x[2 * p[k].first + 1] << ")) is free and loaded, so there is no "
                      << "equilibrium: the specimen has failed";
              specimen_failure = message.str();
              specimen_failed  = true;
              return false;
            }
        }
      return true;
    };

    std::vector<std::size_t> entries;
    const auto break_bonds = [&](const std::vector<double> &u, const std::size_t max_count) {
      if (!breaking)
        return std::size_t(0);
      const auto broken = pd::break_overstretched(m.particles, m.family, m.reverse, u, m.critical_stretch,
                                                  m.unbreakable, m.bonds, entries, max_count);
      broken_bonds += broken.n_broken;
      dissipated_energy += broken.energy;
      fracture_work += broken.fracture_work;
      return broken.n_broken;
    };
    // Sequentially linear analysis: a particle whose intact bonds all lie
    // along one line hangs as a mechanism of the linear stiffness (it would
    // turn in the nonlinear model); unloaded and unheld, it is released: its
    // last bonds break, their energy at the current state counted as
    // dissipated. Repeated, as releasing can leave another one hanging.
    // releases particle i: its last bonds break, their energy at the current
    // state counted as dissipated
    const auto release = [&](const unsigned int i) {
      for (std::size_t b = m.family.offsets[i]; b < m.family.offsets[i + 1]; ++b)
        if (m.bonds.stiffness[b] > 0)
          {
            const unsigned int j = m.family.neighbours[b];
            const std::size_t  r = m.reverse[b];
            const double       e = pd::stretch(m.particles, m.family, m.bonds, displacement, i, b) * m.bonds.length[b];
            dissipated_energy +=
              (m.particles.volume[i] * m.bonds.stiffness[b] + m.particles.volume[j] * m.bonds.stiffness[r]) * e * e / 4;
            pd::break_bond(m.bonds, b);
            pd::break_bond(m.bonds, r);
            ++broken_bonds;
          }
    };
    const auto release_hanging = [&]() {
      for (bool again = true; again;)
        {
          again = false;
          for (unsigned int i = 0; i < n; ++i)
            {
              if (constrained[i] || load[2 * i] != 0 || load[2 * i + 1] != 0)
                continue;
              if (!pd::bonds_along_one_line(m.particles, m.family, m.bonds, m.bonds.stiffness, i))
                continue;
              release(i);
              again = true;
            }
        }
    };
    const auto progress = [&](const State &s) {
      log << "  load factor " << std::setprecision(4) << s.load_factor << ": " << s.iterations
          << (solver_name == "adr" ? " ADR iterations" : " linear solves") << ", " << s.broken_bonds
          << " bonds broken, max damage " << s.max_damage << ", strain " << s.strain << ", stress "
          << s.stress << " Pa" << std::setprecision(6) << std::endl;
    };

    unsigned int    iterations = 0;
    solvers::Result last;
    const unsigned int n_steps = loading.protocol == solvers::Protocol::steps ? loading.steps : 1;
    if (solver_name == "adr")
      {
        // ADR breaks bonds after every iteration (the paper's way): under the
        // ramp the load factor grows every iteration; under load steps (or
        // at once) it is held while ADR relaxes and bonds break, until
        // equilibrium with no bond above s0
        auto              &adr  = dynamic_cast<solvers::AdrSolver &>(*solver);
        const bool         ramp = loading.protocol == solvers::Protocol::ramp;
        const double       goal = loading.final_factor;
        const unsigned int every =
          std::max(1u, static_cast<unsigned int>(ramp ? goal / loading.ramp_rate / 200 : 1));
        unsigned int last_check = 0;
        bool         checked = false, unchecked = false;
        solvers::AdrSolver::IterationControl control;
        control.fixed_values    = held_at;
        control.after_iteration = [&](const unsigned int it, const double factor,
                                      const std::vector<double> &u, std::vector<std::size_t> &broken) {
          if (received_signal)
            return false;
          if (break_bonds(u, 0) > 0)
            {
              broken    = entries;
              unchecked = true;
            }
          // the pieces, at most every 20 iterations, after bonds broke
          if (unchecked && (!checked || it - last_check >= 20))
            {
              checked    = true;
              unchecked  = false;
              last_check = it;
              if (!check_pieces(factor))
                return false;
            }
          if (ramp && it % every == 0 && factor < goal)
            {
              displacement = u;
              record_state(factor, it);
              write_frame(false);
              if (history.size() % 20 == 0)
                progress(history.back());
            }
          return true;
        };
        const unsigned int n_solves = ramp ? 1 : n_steps;
        for (unsigned int k = 1; k <= n_solves; ++k)
          {
            const double factor  = ramp ? goal : goal * k / n_steps;
            control.final_factor = factor;
            control.load_factor  = [&](const unsigned int it) {
              return ramp ? loading.ramp_rate * (it + 1) : factor;
            };
            checked = false;
            last    = adr.solve(load, {constraints.dofs(), held_at(ramp ? 0. : factor)}, free_body,
                                displacement, nullptr, control);
            iterations += last.iterations;
            control.reference_floor = std::max(control.reference_floor, last.reference);
            if (!last.converged && !last.stopped)
              failure = "adr did not converge within " + std::to_string(last.iterations) +
                        " iterations at load factor " + std::to_string(factor) +
                        (ramp ? " (the ramp)" : "");
            record_state(ramp ? std::min(goal, loading.ramp_rate * (last.iterations + 1)) : factor,
                         iterations);
            progress(history.back());
            if (!last.converged)
              break;
            write_frame(false);
          }
      }
    else
      {
        // the implicit solver: sequentially linear analysis
        const std::size_t batch    = loading.bonds_per_solve;
        unsigned int      releases = 0;
        for (unsigned int k = 1; k <= n_steps && !specimen_failed && !received_signal; ++k)
          {
            const double       factor = loading.final_factor * k / n_steps;
            solvers::FixedDofs fixed{constraints.dofs(), held_at(factor)};
            for (unsigned int resolve = 0;; ++resolve)
              {
                std::vector<double> b(2 * n);
                for (std::size_t d = 0; d < 2 * n; ++d)
                  b[d] = factor * load[d];
                try
                  {
                    last = solver->solve(b, fixed, free_body, displacement, nullptr);
                  }
                catch (const MechanismFailure &mechanism)
                  {
                    // after fracture: a particle or a small group turning
                    // freely; release the particle where it showed, re-solve
                    if (!breaking || broken_bonds == 0 || ++releases > loading.max_resolves)
                      throw;
                    const unsigned int i = mechanism.particle;
                    if (load[2 * i] == 0 && load[2 * i + 1] == 0 && !constrained[i])
                      {
                        release(i);
                        continue;
                      }
                    // a loaded or held particle moves freely: the cracked body
                    // is a mechanism under the load, the linear analysis's
                    // structural failure
                    const auto        &x = m.particles.position;
                    std::ostringstream message;
                    message << "the cracked body is a mechanism under the load at load factor " << factor
                            << " (the loaded particle at (" << x[2 * i] << ", " << x[2 * i + 1]
                            << ") moves freely): the specimen has failed";
                    specimen_failure = message.str();
                    specimen_failed  = true;
                    break;
                  }
                ++iterations;
                if (!last.converged)
                  {
                    failure = "implicit: CG did not converge at load factor " + std::to_string(factor) +
                              " (re-solve " + std::to_string(resolve) + ")";
                    break;
                  }
                if (received_signal || break_bonds(displacement, batch) == 0)
                  break;
                release_hanging();
                if (!check_pieces(factor))
                  break;
                if (resolve + 1 >= loading.max_resolves)
                  {
                    failure = "Loading: bonds still break after " + std::to_string(loading.max_resolves) +
                              " re-solves at load factor " + std::to_string(factor) +
                              " (Loading/Maximum re-solves)";
                    last.converged = false;
                    break;
                  }
              }
            record_state(factor, iterations);
            progress(history.back());
            if (!last.converged)
              break;
            write_frame(false);
          }
      }
    if (received_signal)
      {
        stop_signal = signal_name(received_signal);
        log << "  stopped by " << stop_signal << " at load factor " << history.back().load_factor << "\n";
      }
    if (specimen_failed)
      log << "  " << specimen_failure << "\n";
    write_frame(true);
    solve_result            = last;
    solve_result.iterations = iterations;
    // the specimen's failure ends a fracture test: not a numerical failure
    solve_result.converged = !received_signal && (specimen_failed || last.converged);
  }
} // namespace pdfe::coupling
