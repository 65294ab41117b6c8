#include <pdfe/pd/fracture.h>
#include <pdfe/pd/loaded_body.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>

namespace pdfe::pd
{
  LoadedBody::LoadedBody(Model &model_, const bool breaking_, const bool free_body_)
    : model(model_)
    , breaking(breaking_)
    , free_body(free_body_)
    , load(model_.body_force)
    , held(2 * model_.particles.size(), 0)
    , held_at_0(model_.constraints.values(0.))
    , held_at_1(model_.constraints.values(1.))
  {
    for (const unsigned int d : model.constraints.dofs())
      held[d] = 1;
    // expressions linear in t need no parser calls in the loop
    const auto half = model.constraints.values(0.5);
    for (std::size_t k = 0; k < half.size(); ++k)
      held_linear = held_linear && std::abs(half[k] - (held_at_0[k] + held_at_1[k]) / 2) <=
                                     1e-12 * (std::abs(held_at_0[k]) + std::abs(held_at_1[k]));
    for (std::size_t d = 0; d < load.size(); ++d)
      total_load += std::abs(load[d]) * model.particles.volume[d / 2];
  }

  std::vector<double>
  LoadedBody::held_values(const double factor) const
  {
    if (!held_linear)
      return model.constraints.values(factor);
    std::vector<double> v(held_at_0.size());
    for (std::size_t k = 0; k < v.size(); ++k)
      v[k] = held_at_0[k] + factor * (held_at_1[k] - held_at_0[k]);
    return v;
  }

  bool
  LoadedBody::proportional() const
  {
    return held_linear && std::all_of(held_at_0.begin(), held_at_0.end(), [](const double v) { return v == 0; });
  }

  std::size_t
  LoadedBody::break_bonds(const std::vector<double> &u, const std::size_t max_count, const double energy_scale)
  {
    if (!breaking)
      {
        last_broken.clear();
        return 0;
      }
    return break_bonds(overstretched(model.particles, model.family, model.bonds, u, model.law, model.unbreakable,
                                     kinematics),
                       max_count, energy_scale);
  }

  std::size_t
  LoadedBody::break_bonds(std::vector<Overstretched> candidates, const std::size_t max_count, const double energy_scale)
  {
    last_broken.clear();
    if (!breaking)
      return 0;
    auto      &m = model;
    const auto broken =
      pd::break_bonds(m.particles, m.family, m.reverse, m.law, std::move(candidates), m.bonds, last_broken, max_count);
    broken_bonds += broken.n_broken;
    crack_bonds.insert(crack_bonds.end(), broken.carrying.begin(), broken.carrying.end());
    dissipated_energy += energy_scale * broken.energy;
    fracture_work += broken.fracture_work;
    return broken.n_broken;
  }

  Pieces
  LoadedBody::pieces() const
  {
    unsigned int        n  = 0;
    auto                of = connected_pieces(model.family, model.bonds.stiffness, n, model.links);
    std::vector<double> force(load.size());
    for (std::size_t d = 0; d < load.size(); ++d)
      force[d] = load[d] * model.particles.volume[d / 2];
    return describe_pieces(model.particles, std::move(of), n, held, force);
  }

  bool
  LoadedBody::check_pieces(const double factor, bool &load_changed)
  {
    const Pieces p = pieces();
    n_pieces       = p.size();
    // one piece: nothing came loose, and a body its supports leave free to
    // move under the load is refused at set-up (pd::Model, doc/theory.md §13)
    if (p.size() == 1)
      return true;
    const unsigned int debris = std::max<unsigned int>(10, model.particles.size() / 200);
    const auto        &x      = model.particles.position;
    for (unsigned int k = 0; k < p.size(); ++k)
      {
        const Piece &piece = p.list[k];
        if (piece.held || (free_body && k == p.largest))
          continue;
        if (piece.size <= debris)
          {
            if (piece.load > 0)
              for (unsigned int i = 0; i < model.particles.size(); ++i)
                if (p.of[i] == k)
                  {
                    load[2 * i] = load[2 * i + 1] = 0;
                    load_changed                  = true;
                  }
            continue;
          }
        if (piece.driving_force > 1e-6 * total_load)
          {
            std::ostringstream message;
            message << "the body broke into " << p.size() << " pieces at load factor " << factor << ": a piece of "
                    << piece.size << " particles (the first at (" << x[2 * piece.first] << ", "
                    << x[2 * piece.first + 1] << ")) is "
                    << (piece.supported ? "held only partly (its supports leave a rigid motion free)" : "free")
                    << " and the load drives it along that motion, so there is no equilibrium: the "
                       "specimen has failed";
            specimen_failure = message.str();
            specimen_failed  = true;
            return false;
          }
      }
    return true;
  }

  bool
  LoadedBody::loaded_or_held(const unsigned int i) const
  {
    return held[2 * i] || held[2 * i + 1] || load[2 * i] != 0 || load[2 * i + 1] != 0;
  }

  void
  LoadedBody::release(const unsigned int i, const std::vector<double> &u)
  {
    auto &m = model;
    for (std::size_t b = m.family.offsets[i]; b < m.family.offsets[i + 1]; ++b)
      if (m.bonds.stiffness[b] > 0)
        {
          const unsigned int j = m.family.neighbours[b];
          const std::size_t  r = m.reverse[b];
          const double       e =
            stretch(kinematics, m.particles, m.family, u, i, b) * reference_length(m.particles.position, i, j);
          dissipated_energy += pair_energy(m.particles, m.bonds, i, j, b, r, e);
          crack_bonds.push_back(i < j ? b : r);
          break_bond(m.bonds, b);
          break_bond(m.bonds, r);
          ++broken_bonds;
        }
  }

  void
  LoadedBody::release_hanging(const std::vector<double> &u)
  {
    auto &m = model;
    for (bool again = true; again;)
      {
        again = false;
        for (unsigned int i = 0; i < m.particles.size(); ++i)
          if (!loaded_or_held(i) && bonds_along_one_line(m.particles, m.family, m.bonds.stiffness, i))
            {
              release(i, u);
              again = true;
            }
      }
  }
} // namespace pdfe::pd
