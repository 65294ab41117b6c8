#include <pdfe/base/exceptions.h>
#include <pdfe/base/parallel.h>
#include <pdfe/base/stop_signal.h>
#include <pdfe/pd/distributed.h>
#include <pdfe/solvers/adr.h>

#include <deal.II/base/mpi.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <ostream>
#include <sstream>
#include <utility>

namespace pdfe::solvers
{
  namespace
  {
    /// A candidate of a global selection: the largest value, ties by the lowest global id, with its owner's data.
    struct Pick
    {
      double                value = -std::numeric_limits<double>::infinity();
      std::uint64_t         gid   = std::numeric_limits<std::uint64_t>::max();
      std::array<double, 3> payload{};

      bool
      valid() const
      {
        return gid != std::numeric_limits<std::uint64_t>::max();
      }
    };

    /// The best of every rank's @p mine (doc/theory.md §18.2: the same pick for any split).
    Pick
    best_over_ranks(const Pick &mine, const MPI_Comm communicator)
    {
      int ranks = 1;
      MPI_Comm_size(communicator, &ranks);
      if (ranks == 1)
        return mine;
      std::vector<Pick> all(ranks);
      MPI_Allgather(&mine, sizeof(Pick), MPI_BYTE, all.data(), sizeof(Pick), MPI_BYTE, communicator);
      Pick best;
      for (const Pick &p : all)
        if (p.valid() && (!best.valid() || p.value > best.value || (p.value == best.value && p.gid < best.gid)))
          best = p;
      return best;
    }
    /// The entries [first, last) of every per-entry array of @p bonds.
    pd::Bonds
    slice(const pd::Bonds &bonds, const std::size_t first, const std::size_t last)
    {
      const auto part = [&](const auto &v) {
        using V = std::decay_t<decltype(v)>;
        return v.empty() ? V() : V(v.begin() + first, v.begin() + last);
      };
      return {part(bonds.stiffness), part(bonds.intact), part(bonds.kappa), part(bonds.undamaged_stiffness)};
    }
  } // namespace

  /// This rank's share of a model that every rank holds whole (doc/theory.md §18.6).
  struct AdrSolver::Share
  {
    Share(const pd::Model &model_, const pd::Ranges &ranges, const MPI_Comm communicator)
      : model(model_)
      , rank(dealii::Utilities::MPI::this_mpi_process(communicator))
      , first(ranges.first.at(rank))
      , last(ranges.first.at(rank + 1))
      , local(
          pd::distribute(pd::particle_range(model.particles, first, last), first, model.family.horizon, communicator))
      , halo(local, communicator)
      , first_entry(model.family.offsets[first])
      , last_entry(model.family.offsets[last])
      , bonds(slice(model.bonds, first_entry, last_entry))
    {
      if (ranges.first.back() != model.particles.size() ||
          ranges.n_ranks() != dealii::Utilities::MPI::n_mpi_processes(communicator))
        throw std::logic_error("AdrSolver: ranges for " + std::to_string(ranges.first.back()) + " particles on " +
                               std::to_string(ranges.n_ranks()) + " ranks");
      // the rows are the model's (the same search and criterion), entry for entry
      if (local.family.n_entries() != last_entry - first_entry)
        throw std::logic_error("AdrSolver: the rank's families differ from the model's");
      for (unsigned int r = 0; r < ranges.n_ranks(); ++r)
        {
          counts.push_back(static_cast<int>(2 * (ranges.first[r + 1] - ranges.first[r])));
          starts.push_back(static_cast<int>(2 * ranges.first[r]));
        }
      for (unsigned int l = 0; l < local.particles.size(); ++l)
        gid.push_back(local.gid(l));
    }

    /**
     * The model's bonds above their threshold under the state u (local), of
     * every rank, in entry order: each rank searches its rows with the
     * ghosts' u brought by the halo, and the candidates are gathered in rank
     * order, which is entry order (doc/theory.md §18.6). Collective.
     */
    std::vector<pd::Overstretched>
    overstretched()
    {
      halo.update_ghosts(u, 2);
      return pd::gather_in_rank_order(pd::overstretched(local.particles, local.family, bonds, u, model.law,
                                                        model.unbreakable, pd::Kinematics::nonlinear, gid, first_entry),
                                      halo.communicator());
    }


    /// The local values (owned, then ghosts; @p per_particle each) of the whole @p all.
    std::vector<double>
    local_values(const std::vector<double> &all, const unsigned int per_particle) const
    {
      std::vector<double> values(all.begin() + per_particle * first, all.begin() + per_particle * last);
      for (const std::uint64_t g : local.ghost_gid)
        for (unsigned int c = 0; c < per_particle; ++c)
          values.push_back(all[per_particle * g + c]);
      return values;
    }

    /// The owned displacements of every rank, from @p values (local) into @p all (whole). Collective.
    void
    gather(const std::vector<double> &values, std::vector<double> &all) const
    {
      MPI_Allgatherv(values.data(), counts[rank], MPI_DOUBLE, all.data(), counts.data(), starts.data(), MPI_DOUBLE,
                     halo.communicator());
    }

    const pd::Model           &model;
    const unsigned int         rank;
    const std::uint64_t        first, last;
    const pd::LocalParticles   local;
    const pd::Halo             halo;
    const std::size_t          first_entry, last_entry; ///< the model's family entries of the owned rows
    pd::Bonds                  bonds;
    std::vector<int>           counts, starts; ///< of the displacements of each rank, for MPI_Allgatherv
    std::vector<std::uint64_t> gid;            ///< of the local particles
    std::vector<double>        u;              ///< the local state of the last or current solve (owned, then ghosts)
  };

  AdrSolver::~AdrSolver() = default;

  AdrSolver::AdrSolver(const pd::Particles &particles_, const pd::Family &family_, const pd::Bonds &bonds_,
                       const Parameters &parameters_, const double peak_micromodulus)
    : particles(particles_)
    , family(family_)
    , bonds(bonds_)
    , parameters(parameters_)
    , lambda(family_.n_particles())
    , kernel(particles_, family_, bonds_)
  {
    set_densities(peak_micromodulus);
  }

  AdrSolver::AdrSolver(const pd::Model &model, const Parameters &parameters_, const Loading &)
    : AdrSolver(model.particles, model.family, model.bonds, parameters_, model.peak_micromodulus)
  {}

  AdrSolver::AdrSolver(const pd::LocalParticles &local_, const pd::Bonds &bonds_, const Parameters &parameters_,
                       const double peak_micromodulus, const pd::Halo &halo_)
    : particles(local_.particles)
    , family(local_.family)
    , bonds(bonds_)
    , parameters(parameters_)
    , lambda(local_.family.n_particles())
    , kernel(local_.particles, local_.family, bonds_)
    , local(&local_)
    , halo(&halo_)
  {
    if (parameters.density == FictitiousDensity::paper)
      throw InputError("Solver/Fictitious density = paper: its spacing is the largest cell's over all ranks, "
                       "which the distributed ADR does not gather yet; use the default (gershgorin)");
    set_densities(peak_micromodulus);
  }

  AdrSolver::AdrSolver(const pd::Model &model, const Parameters &parameters_, const pd::Ranges &ranges,
                       const MPI_Comm communicator_)
    : share(std::make_unique<Share>(model, ranges, communicator_))
    , particles(share->local.particles)
    , family(share->local.family)
    , bonds(share->bonds)
    , parameters(parameters_)
    , lambda(share->local.family.n_particles())
    , kernel(share->local.particles, share->local.family, share->bonds)
    , local(&share->local)
    , halo(&share->halo)
  {
    if (parameters.density == FictitiousDensity::paper)
      throw InputError("Solver/Fictitious density = paper: its spacing is the largest cell's over all ranks, "
                       "which the distributed ADR does not gather yet; use the default (gershgorin) under mpirun");
    set_densities(model.peak_micromodulus);
  }

  std::uint64_t
  AdrSolver::n_ghosts() const
  {
    return local == nullptr ? 0 : dealii::Utilities::MPI::sum<std::uint64_t>(local->n_ghosts(), communicator());
  }

  std::vector<double>
  AdrSolver::saved_state() const
  {
    std::vector<double> state{reference_floor};
    if (!share)
      state.insert(state.end(), lambda.begin(), lambda.end());
    else
      {
        // every rank's densities, in gid order
        const auto all = pd::gather_in_rank_order(lambda, share->halo.communicator());
        state.insert(state.end(), all.begin(), all.end());
      }
    return state;
  }

  void
  AdrSolver::restore_state(const std::vector<double> &state)
  {
    const std::size_t n = share ? share->model.particles.size() : lambda.size();
    if (state.size() != 1 + n)
      throw InputError("the checkpoint's ADR state has " + std::to_string(state.size()) + " values, not " +
                       std::to_string(1 + n));
    reference_floor         = state.front();
    const std::size_t first = share ? share->first : 0;
    std::copy(state.begin() + 1 + first, state.begin() + 1 + first + lambda.size(), lambda.begin());
  }

  Reaction
  AdrSolver::reaction(const pd::LoadedBody &body, const std::vector<double> &u, const double factor) const
  {
    const pd::Model    &m = body.model;
    const std::size_t   n = m.particles.size();
    std::vector<double> internal(2 * n), load(2 * n);
    parallel::for_each_range(n, [&](const std::size_t begin, const std::size_t end) {
      for (std::size_t i = begin; i < end; ++i)
        {
          const double v = m.particles.volume[i];
          const auto   f = pd::internal_force_density(m.particles.position, m.family, m.bonds, u, i);
          for (unsigned int c = 0; c < 2; ++c)
            {
              internal[2 * i + c] = f[c] * v;
              load[2 * i + c]     = factor * body.load[2 * i + c] * v;
            }
        }
    });
    Reaction r = pd_reaction(m, internal, load);
    if (body.free_body)
      {
        // the gauge takes the rigid part of F out (doc/theory.md §4): the free rows' resultant
        for (unsigned int c = 0; c < 2; ++c)
          r.pins[c] = -std::exchange(r.residual[c], 0.);
      }
    return r;
  }

  void
  AdrSolver::set_densities(const double peak_micromodulus)
  {
    const unsigned int n = family.n_particles();
    if (parameters.density == FictitiousDensity::paper)
      {
        // (19): lambda = 1/4 dt^2 pi delta^2 t C / dx_r
        const double delta = family.horizon;
        std::fill(lambda.begin(), lambda.end(),
                  0.25 * M_PI * delta * delta * particles.thickness * peak_micromodulus /
                    particles.reference_spacing());
        return;
      }
    // Gershgorin: row a of the bond stiffness has |diagonal block| +
    // |off-diagonal blocks| <= 2 sum_j k_ij |e_a| (|e_x| + |e_y|)
    const auto &x = particles.position;
    parallel::for_each_range(n, [&](const std::size_t begin, const std::size_t end) {
      for (std::size_t i = begin; i < end; ++i)
        {
          double row[2] = {0, 0};
          for (std::size_t b = family.offsets[i]; b < family.offsets[i + 1]; ++b)
            {
              const unsigned int j  = family.neighbours[b];
              const double       l  = pd::reference_length(x, static_cast<unsigned int>(i), j);
              const double       ex = std::abs(x[2 * j] - x[2 * i]) / l;
              const double       ey = std::abs(x[2 * j + 1] - x[2 * i + 1]) / l;
              const double       k  = bonds.stiffness[b];
              row[0] += 2 * k * ex * (ex + ey);
              row[1] += 2 * k * ey * (ex + ey);
            }
          lambda[i] = 0.25 * std::max(row[0], row[1]);
        }
    });
    // a particle without bonds (rejected at set-up, possible after fracture)
    // keeps a finite density: the largest, over all ranks
    const double largest =
      dealii::Utilities::MPI::max(lambda.empty() ? 0. : *std::max_element(lambda.begin(), lambda.end()),
                                  communicator());
    for (auto &l : lambda)
      if (!(l > 0))
        l = largest > 0 ? largest : 1.;
  }

  MPI_Comm
  AdrSolver::communicator() const
  {
    return halo != nullptr ? halo->communicator() : MPI_COMM_SELF;
  }

  std::uint64_t
  AdrSolver::gid(const std::size_t i) const
  {
    return local != nullptr ? local->gid(static_cast<unsigned int>(i)) : i;
  }

  Result
  AdrSolver::solve(const std::vector<double> &body_force, const FixedDofs &fixed, const bool remove_rigid_modes,
                   std::vector<double> &u, std::ostream *)
  {
    if (share)
      return solve_share(body_force, fixed, remove_rigid_modes, u, nullptr);
    return iterate(body_force, fixed, remove_rigid_modes, u, nullptr);
  }

  Result
  AdrSolver::solve(const std::vector<double> &body_force, const FixedDofs &fixed, const bool remove_rigid_modes,
                   std::vector<double> &u, std::ostream *, const IterationControl &control)
  {
    if (share)
      return solve_share(body_force, fixed, remove_rigid_modes, u, &control);
    return iterate(body_force, fixed, remove_rigid_modes, u, &control);
  }

  Result
  AdrSolver::solve_share(const std::vector<double> &body_force_all, const FixedDofs &fixed_all,
                         const bool remove_rigid_modes, std::vector<double> &u_all, const IterationControl *control_all)
  {
    Share              &s  = *share;
    const std::uint64_t d0 = 2 * s.first, d1 = 2 * s.last;
    std::vector<double> body_force(body_force_all.begin() + d0, body_force_all.begin() + d1);
    // the held degrees of freedom of owned particles, and where their values are in the whole list
    FixedDofs                fixed;
    std::vector<std::size_t> owned_held;
    for (std::size_t k = 0; k < fixed_all.dofs.size(); ++k)
      if (const std::uint64_t d = fixed_all.dofs[k]; d >= d0 && d < d1)
        {
          fixed.dofs.push_back(static_cast<unsigned int>(d - d0));
          fixed.values.push_back(fixed_all.values[k]);
          owned_held.push_back(k);
        }
    IterationControl control;
    if (control_all != nullptr)
      {
        control              = *control_all;
        control.fixed_values = [&](const double factor) {
          const std::vector<double> all = control_all->fixed_values(factor);
          std::vector<double>       values;
          for (const std::size_t k : owned_held)
            values.push_back(all[k]);
          return values;
        };
        if (control_all->after_iteration)
          control.after_iteration = [&](const unsigned int it, const double factor, const double residual,
                                        const std::vector<double> &u, std::vector<std::size_t> &broken) {
            // the whole state, where the protocol reads it (the model's bonds
            // break from the ranks' own search: break_bonds())
            if (!control_all->reads_state || control_all->reads_state(it))
              s.gather(u, u_all);
            const auto next = control_all->after_iteration(it, factor, residual, u_all, broken);
            if (next == IterationControl::Next::reload)
              body_force.assign(body_force_all.begin() + d0, body_force_all.begin() + d1);
            return next;
          };
      }
    std::vector<double> &u = s.u;
    u                      = s.local_values(u_all, 2);
    Result result;
    try
      {
        result = iterate(body_force, fixed, remove_rigid_modes, u, control_all != nullptr ? &control : nullptr);
      }
    catch (const NumericalFailure &)
      {
        // every rank fails in the same iteration (the guards are collective): the state where it failed
        s.gather(u, u_all);
        throw;
      }
    s.gather(u, u_all);
    result.bond_evaluations = dealii::Utilities::MPI::sum(result.bond_evaluations, s.halo.communicator());
    return result;
  }

  Result
  AdrSolver::linear_response(const pd::LoadedBody &body, const Parameters &linear)
  {
    const Result start = QuasiStaticSolver::linear_response(body, linear);
    Result       result =
      solve(body.load, {body.model.constraints.dofs(), body.held_values(1)}, body.free_body, unit_response, nullptr);
    result.linear_iterations = start.linear_iterations;
    result.seconds += start.seconds;
    return result;
  }

  void
  AdrSolver::bonds_broken(const std::vector<std::size_t> &entries)
  {
    if (!share)
      {
        for (const std::size_t b : entries)
          kernel.update(family, bonds, b);
        return;
      }
    // entries of the shared model: those of the owned rows, from the model's bonds
    for (const std::size_t b : entries)
      if (b >= share->first_entry && b < share->last_entry)
        {
          const std::size_t l       = b - share->first_entry;
          share->bonds.stiffness[l] = share->model.bonds.stiffness[b];
          share->bonds.intact[l]    = share->model.bonds.intact[b];
          if (!share->bonds.kappa.empty())
            share->bonds.kappa[l] = share->model.bonds.kappa[b];
          kernel.update(share->local.family, share->bonds, l);
        }
  }

  Result
  AdrSolver::iterate(const std::vector<double> &body_force_1, const FixedDofs &fixed, const bool remove_rigid_modes,
                     std::vector<double> &u, const IterationControl *control)
  {
    const auto        start  = std::chrono::steady_clock::now();
    const std::size_t n      = family.n_particles(); // the rows: all particles, or this rank's
    const std::size_t n_dofs = 2 * n;
    const auto       &x      = particles.position;
    const MPI_Comm    comm   = communicator();
    if (u.size() != 2 * particles.size())
      throw std::logic_error("AdrSolver: " + std::to_string(u.size()) + " displacements for " +
                             std::to_string(particles.size()) + " particles");
    if (halo != nullptr && !share && control != nullptr)
      throw std::logic_error("AdrSolver: the distributed ADR on a rank's share has no load protocol");

    std::vector<std::uint8_t> is_free(n_dofs, 1);
    for (std::size_t k = 0; k < fixed.dofs.size(); ++k)
      {
        is_free[fixed.dofs[k]] = 0;
        u[fixed.dofs[k]]       = fixed.values[k];
      }
    std::vector<double> v(n_dofs, 0.), f(n_dofs), f_old(n_dofs);
    // after bonds broke at an equilibrium the damping (18) is the Rayleigh
    // quotient of the motion from it, not of u: u is then mostly a part of
    // the body that does not move, whose estimates (20) are ratios of
    // round-off (doc/theory.md §5.2)
    const bool                from_start = control && control->from_equilibrium;
    const std::vector<double> u_start =
      from_start ? std::vector<double>(u.begin(), u.begin() + n_dofs) : std::vector<double>();
    // the ghosts' displacements: their owners' bits
    const auto update_ghosts = [&] {
      if (halo != nullptr)
        halo->update_ghosts(u, 2);
    };
    const pd::RigidModes modes(particles, n, comm);
    std::vector<double>  inverse_lambda(n);
    for (std::size_t i = 0; i < n; ++i)
      inverse_lambda[i] = 1 / lambda[i];
    // ||F_ext||^2 over the free degrees of freedom at load factor 1
    double body_force_norm_1 = std::sqrt(parallel::sum<1>(
      n_dofs,
      [&](const std::size_t d, std::array<double, 1> &acc) {
        acc[0] += is_free[d] * body_force_1[d] * body_force_1[d];
      },
      comm)[0]);
    // under a protocol, b = factor x b_1 and the held values follow the factor
    std::vector<double>        scaled_body_force;
    double                     factor = 1, body_force_norm = body_force_norm_1;
    std::vector<std::size_t>   broken;
    const std::vector<double> &body_force = control ? scaled_body_force : body_force_1;

    // the divergence guard: no displacement may exceed the body's size
    const double body_size = particles.diameter(n, comm);

    Result result;
    // no load at all: the equilibrium is u = 0 exactly (the forces of u = 0
    // are round-off, which no relative tolerance can tell from a residual)
    const auto all_zero = [&](const std::vector<double> &values) {
      const bool any = std::any_of(values.begin(), values.end(), [](const double value) { return value != 0; });
      return !dealii::Utilities::MPI::logical_or(any, comm);
    };
    if (body_force_norm_1 == 0 && all_zero(control ? control->fixed_values(control->final_factor) : fixed.values))
      {
        std::fill(u.begin(), u.end(), 0.);
        result.converged = true;
        result.seconds   = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        return result;
      }
    const double target            = parameters.tolerance;
    double       largest_reference = control ? control->reference_floor : 0.;
    for (unsigned int it = 0;; ++it)
      {
        if (control)
          {
            const double next = std::min(control->load_factor(it), control->final_factor);
            if (it == 0 || next != factor)
              {
                factor = next;
                scaled_body_force.resize(n_dofs);
                for (std::size_t d = 0; d < n_dofs; ++d)
                  scaled_body_force[d] = factor * body_force_1[d];
                body_force_norm                = factor * body_force_norm_1;
                const std::vector<double> held = control->fixed_values(factor);
                for (std::size_t k = 0; k < fixed.dofs.size(); ++k)
                  u[fixed.dofs[k]] = held[k];
              }
          }
        // F = internal + body force density
        update_ghosts();
        kernel.compute(u, body_force, f);
        result.bond_evaluations += static_cast<double>(family.n_entries());
        // Without supports, the part of F along the rigid modes is the
        // reaction of the gauge (u and v without rigid motion): the discrete
        // load's small imbalance, or the net force of non-symmetric bonds.
        // Equilibrium is reached when the rest vanishes.
        pd::RigidMotion reaction;
        if (remove_rigid_modes)
          {
            const auto m = parallel::sum<3>(
              n,
              [&](const std::size_t i, std::array<double, 3> &acc) {
                modes.add_moments(i, f[2 * i], f[2 * i + 1], acc.data());
              },
              comm);
            reaction = modes.motion(m.data());
          }

        // ||F||^2 (free), ||reaction||^2 (fixed), U^T K U, U^T U
        const auto s = parallel::sum<4>(
          n,
          [&](const std::size_t i, std::array<double, 4> &acc) {
            for (std::size_t d = 2 * i; d < 2 * i + 2; ++d)
              {
                if (remove_rigid_modes)
                  f[d] -= reaction(x[2 * i], x[2 * i + 1], d - 2 * i);
                const double total = f[d];
                if (!is_free[d])
                  {
                    acc[1] += total * total;
                    continue;
                  }
                acc[0] += total * total;
                // (20): K_ii = -(F^n - F^(n-1)) / (lambda v^(n-1/2)), skipped where v = 0,
                // weighted by this relaxation's motion
                const double moved = from_start ? u[d] - u_start[d] : u[d];
                if (it > 0 && v[d] != 0)
                  acc[2] += moved * moved * (f_old[d] - total) * inverse_lambda[i] / v[d];
                acc[3] += moved * moved;
              }
          },
          comm);
        const double residual_norm = std::sqrt(s[0]);
        result.reference           = std::max(body_force_norm, std::sqrt(s[1]));
        if (control)
          {
            largest_reference = std::max(largest_reference, result.reference);
            result.reference  = largest_reference;
          }
        result.residual   = result.reference > 0 ? residual_norm / result.reference : residual_norm;
        result.iterations = it;

        if (!std::isfinite(residual_norm))
          {
            // the first non-finite degree of freedom, by global id
            Pick bad;
            for (std::size_t d = 0; d < n_dofs; ++d)
              if (!std::isfinite(u[d]) || !std::isfinite(f[d]))
                {
                  const std::uint64_t dof = 2 * gid(d / 2) + d % 2;
                  bad                     = {-static_cast<double>(dof),
                                             dof,
                                             {std::isfinite(u[d]) ? 0. : 1., x[d - d % 2], x[d - d % 2 + 1]}};
                  break;
                }
            bad = best_over_ranks(bad, comm);
            std::ostringstream message;
            if (bad.valid())
              message << "ADR: non-finite " << (bad.payload[0] == 1 ? "displacement" : "force") << " at particle "
                      << bad.gid / 2 << " (x = " << bad.payload[1] << ", y = " << bad.payload[2] << ") in iteration "
                      << it;
            else
              {
                // every entry finite, their sum of squares not
                Pick largest;
                for (std::size_t d = 0; d < n_dofs; ++d)
                  if (std::abs(f[d]) > largest.value)
                    largest = {std::abs(f[d]), 2 * gid(d / 2) + d % 2, {f[d], 0., 0.}};
                largest = best_over_ranks(largest, comm);
                message << "ADR: the residual norm overflows in iteration " << it << " (the largest force density, "
                        << largest.payload[0] << " N/m^3, at particle " << largest.gid / 2 << ")";
              }
            throw NumericalFailure(message.str());
          }
        if (it % 100 == 0)
          {
            Pick worst;
            for (std::size_t i = 0; i < n; ++i)
              if (const double moved = std::hypot(u[2 * i], u[2 * i + 1]); moved > worst.value)
                worst = {moved, gid(i), {x[2 * i], x[2 * i + 1], 0.}};
            worst = best_over_ranks(worst, comm);
            if (worst.value > body_size)
              {
                std::ostringstream message;
                message << "ADR diverged: the displacement of particle " << worst.gid << " (x = " << worst.payload[0]
                        << ", y = " << worst.payload[1] << ") reached " << worst.value
                        << " m, more than the body's size " << body_size << " m, in iteration " << it << " (residual "
                        << result.residual
                        << "): a mechanism, a loaded piece without support, or a load beyond what the "
                           "body can carry";
                throw NumericalFailure(message.str());
              }
          }
        const bool final_load = !control || factor >= control->final_factor;
        if (final_load && (residual_norm <= target * result.reference || residual_norm == 0))
          {
            result.converged = true;
            break;
          }
        if (it >= parameters.max_iterations)
          break;
        const Damping damping = adr_damping(it == 0, s[2], s[3]);
        const double  keep = damping.keep, push = damping.push;

        // (23) at the start, (21) after, then (22); with the rigid moments of u and v
        const auto m = parallel::sum<6>(
          n,
          [&](const std::size_t i, std::array<double, 6> &acc) {
            const double inverse_l = inverse_lambda[i];
            for (std::size_t d = 2 * i; d < 2 * i + 2; ++d)
              {
                const double total = is_free[d] ? f[d] : 0.;
                v[d]               = it == 0 ? 0.5 * total * inverse_l : keep * v[d] + push * total * inverse_l;
                u[d] += v[d];
                f_old[d] = total;
              }
            if (remove_rigid_modes)
              {
                modes.add_moments(i, u[2 * i], u[2 * i + 1], acc.data());
                modes.add_moments(i, v[2 * i], v[2 * i + 1], acc.data() + 3);
              }
          },
          comm);
        if (remove_rigid_modes)
          {
            const pd::RigidMotion drift_u = modes.motion(m.data()), drift_v = modes.motion(m.data() + 3);
            parallel::for_each_range(n, [&](const std::size_t begin, const std::size_t end) {
              for (std::size_t i = begin; i < end; ++i)
                for (unsigned int c2 = 0; c2 < 2; ++c2)
                  {
                    u[2 * i + c2] -= drift_u(x[2 * i], x[2 * i + 1], c2);
                    v[2 * i + c2] -= drift_v(x[2 * i], x[2 * i + 1], c2);
                  }
            });
          }
        if (control && control->after_iteration)
          {
            broken.clear();
            const auto next = control->after_iteration(it, factor, result.residual, u, broken);
            bonds_broken(broken);
            if (next == IterationControl::Next::stop)
              {
                result.stopped = true;
                break;
              }
            if (next == IterationControl::Next::reload)
              {
                body_force_norm_1 = std::sqrt(parallel::sum<1>(
                  n_dofs,
                  [&](const std::size_t d, std::array<double, 1> &acc) {
                    acc[0] += is_free[d] * body_force_1[d] * body_force_1[d];
                  },
                  comm)[0]);
                for (std::size_t d = 0; d < n_dofs; ++d)
                  scaled_body_force[d] = factor * body_force_1[d];
                body_force_norm = factor * body_force_norm_1;
              }
          }
      }
    result.seconds       = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    result.solve_seconds = result.seconds;
    return result;
  }
} // namespace pdfe::solvers

namespace pdfe::solvers
{
  StageResult
  AdrSolver::run_stage(const LoadStage &stage, pd::LoadedBody &body, std::vector<double> &u, StageObserver &observer)
  {
    StageResult  r;
    std::size_t  broken_in_stage = 0;
    unsigned int last_check      = 0;
    bool         checked = false, unchecked = false;
    double       reached = stage.ramp() ? stage.start : stage.factor;
    // a ramp records about 200 states on its way
    const unsigned int every =
      stage.ramp() ? std::max(1u, static_cast<unsigned int>((stage.factor - stage.start) / stage.ramp_rate / 200)) : 0;

    IterationControl control;
    control.reads_state     = [&](const unsigned int it) { return every > 0 && it % every == 0; };
    control.final_factor    = stage.factor;
    control.reference_floor = reference_floor;
    control.load_factor     = [&](const unsigned int it) {
      return stage.ramp() ? stage.start + stage.ramp_rate * (it + 1) : stage.factor;
    };
    control.fixed_values    = [&](const double factor) { return body.held_values(factor); };
    control.after_iteration = [&](const unsigned int it, const double factor, const double residual,
                                  const std::vector<double> &u_now, std::vector<std::size_t> &broken) {
      if (stop_requested())
        {
          r.stopped = true;
          return IterationControl::Next::stop;
        }
      auto              next = IterationControl::Next::go_on;
      const std::size_t n    = break_bonds(body, u_now);
      broken                 = body.last_broken;
      reached                = factor;
      if (n > 0)
        {
          broken_in_stage += n;
          unchecked = true;
        }
      if (unchecked && (!checked || it - last_check >= 20))
        {
          checked           = true;
          unchecked         = false;
          last_check        = it;
          bool load_changed = false;
          if (!body.check_pieces(factor, load_changed))
            return IterationControl::Next::stop;
          if (load_changed)
            next = IterationControl::Next::reload;
        }
      if (every > 0 && it % every == 0 && factor < stage.factor)
        observer.intermediate_state(factor, u_now, it);
      observer.progress(it, broken_in_stage, factor, residual);
      return next;
    };
    const FixedDofs fixed{body.model.constraints.dofs(), body.held_values(stage.ramp() ? stage.start : stage.factor)};
    try
      {
        if (!stage.ramp() && body.breaking)
          {
            // load steps (doc/theory.md §12): equilibrium at the new load first,
            // without breaking, so that the jump of the load or of the held
            // values breaks nothing on its way; then the bonds above s0 break
            // and ADR relaxes on, breaking after every iteration
            IterationControl elastic = control;
            elastic.reads_state      = [](unsigned int) { return false; };
            elastic.after_iteration  = [&](const unsigned int it, const double factor, const double residual,
                                          const std::vector<double> &, std::vector<std::size_t> &) {
              if (stop_requested())
                {
                  r.stopped = true;
                  return IterationControl::Next::stop;
                }
              observer.progress(it, 0, factor, residual);
              return IterationControl::Next::go_on;
            };
            const Result first = solve(body.load, fixed, body.free_body, u, nullptr, elastic);
            accumulate(r, first);
            reference_floor         = std::max(reference_floor, first.reference);
            control.reference_floor = reference_floor;
            if (!first.converged || r.stopped)
              {
                r.last = first;
                return finish(r, stage);
              }
            broken_in_stage = break_bonds(body, u);
            bonds_broken(body.last_broken);
            if (body.last_broken.empty())
              {
                r.last        = first;
                r.equilibrium = true;
                r.factor      = stage.factor;
                return r;
              }
            bool load_changed = false;
            if (!body.check_pieces(stage.factor, load_changed))
              {
                r.factor = stage.factor;
                return r;
              }
          }
        // the relaxation from the equilibrium at which bonds broke
        control.from_equilibrium = !stage.ramp() && body.breaking;
        const Result last        = solve(body.load, fixed, body.free_body, u, nullptr, control);
        accumulate(r, last);
        r.last = last;
      }
    catch (const NumericalFailure &e)
      {
        // a free piece after fracture shows as divergence: name it if it is one
        bool load_changed = false;
        if (body.check_pieces(reached, load_changed))
          r.failure = e.what();
        r.factor = reached;
        return r;
      }
    reference_floor = std::max(reference_floor, r.last.reference);
    return finish(r, stage);
  }

  std::size_t
  AdrSolver::break_bonds(pd::LoadedBody &body, const std::vector<double> &u) const
  {
    if (!share || !body.breaking)
      return body.break_bonds(u, 0);
    return body.break_bonds(share->overstretched(), 0);
  }

  void
  AdrSolver::accumulate(StageResult &r, const Result &solve)
  {
    r.iterations += solve.iterations;
    r.solve_seconds += solve.solve_seconds;
    r.bond_evaluations += solve.bond_evaluations;
  }

  StageResult &
  AdrSolver::finish(StageResult &r, const LoadStage &stage) const
  {
    r.factor =
      stage.ramp() ? std::min(stage.factor, stage.start + stage.ramp_rate * (r.last.iterations + 1)) : stage.factor;
    r.equilibrium = r.last.converged && !r.last.stopped && !r.stopped;
    if (!r.last.converged && !r.last.stopped)
      r.failure = "adr did not converge within " + std::to_string(r.last.iterations) + " iterations at load factor " +
                  std::to_string(r.factor) + (stage.ramp() ? " (the ramp)" : "");
    return r;
  }
} // namespace pdfe::solvers

PDFE_REGISTER(pdfe::solvers::SolverRegistry, pdfe::solvers::AdrSolver, "adr",
              "adaptive dynamic relaxation (nonlinear bond stretch, explicit)")
