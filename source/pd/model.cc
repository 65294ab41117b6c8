#include <pdfe/base/exceptions.h>
#include <pdfe/base/memory.h>
#include <pdfe/mesh/mesh.h>
#include <pdfe/pd/model.h>
#include <pdfe/pd/pieces.h>
#include <pdfe/scene/entries.h>

#include <deal.II/grid/grid_tools.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <ostream>
#include <sstream>

namespace pdfe::pd
{
  namespace
  {
    /// The smallest horizon factor m at which every particle has a neighbour
    /// inside its horizon (nearest particle among the cells sharing a vertex).
    double
    horizon_factor_for_bonds(const dealii::Triangulation<2> &tria, const Particles &particles)
    {
      const auto vertex_cells = dealii::GridTools::vertex_to_cell_map(tria);
      double     largest_gap  = 0;
      for (const auto &cell : tria.active_cell_iterators())
        {
          const unsigned int i       = particles.particle_of_cell[cell->active_cell_index()];
          double             nearest = std::numeric_limits<double>::max();
          for (const auto v : cell->vertex_indices())
            for (const auto &other : vertex_cells[cell->vertex_index(v)])
              if (other != cell)
                {
                  const unsigned int j = particles.particle_of_cell[other->active_cell_index()];
                  nearest =
                    std::min(nearest, std::hypot(particles.position[2 * j] - particles.position[2 * i],
                                                 particles.position[2 * j + 1] - particles.position[2 * i + 1]));
                }
          largest_gap = std::max(largest_gap, nearest);
        }
      return largest_gap / particles.reference_spacing();
    }

    /// The memory bonds take [bytes per family entry]: the family, the bond arrays, the force kernel's copy.
    constexpr double bytes_per_entry = 64;

    /**
     * Refuses a horizon that bonds every particle with every other or whose
     * bonds do not fit in memory, before the family is built: the entries of
     * particle i are about the particles in its horizon disc, pi delta^2 / A_i.
     */
    void
    check_horizon(const Particles &particles, const double delta, const std::string &origin)
    {
      double     low[2] = {1e300, 1e300}, high[2] = {-1e300, -1e300};
      double     entries = 0;
      const auto n       = static_cast<double>(particles.size());
      for (unsigned int i = 0; i < particles.size(); ++i)
        {
          for (unsigned int d = 0; d < 2; ++d)
            {
              low[d]  = std::min(low[d], particles.position[2 * i + d]);
              high[d] = std::max(high[d], particles.position[2 * i + d]);
            }
          entries += std::min(n - 1, M_PI * delta * delta * particles.thickness / particles.volume[i]);
        }
      const double       diagonal = std::hypot(high[0] - low[0], high[1] - low[1]);
      const double       dx_r     = particles.reference_spacing();
      std::ostringstream message;
      message << origin << ": the horizon " << delta << " m (m = " << delta / dx_r << ")";
      if (particles.size() > 1 && delta > diagonal)
        {
          message << " is larger than the body (the particles span a diagonal of " << diagonal
                  << " m): every particle would bond with every other; the paper's default is m = 3";
          throw InputError(message.str());
        }
      if (const auto memory = memory_shortfall(entries * bytes_per_entry + n * mesh::mesh_bytes_per_cell);
          !memory.empty())
        {
          message << std::setprecision(3) << " gives about " << entries / 2 << " bonds for " << n
                  << " particles, which need " << memory;
          throw InputError(message.str());
        }
    }

    /**
     * The particles (of those @p needs_bonds keeps) that the set-up refuses
     * for the @p family and @p bonds: without a force-carrying bond, and
     * without shear stiffness (doc/theory.md §14).
     */
    struct BondProblems
    {
      std::vector<unsigned int> lonely, soft;

      /// Whether the set-up accepts the bonds: every particle has one, at most 1 % lack shear stiffness.
      bool
      accepted(const unsigned int n_particles) const
      {
        return lonely.empty() && soft.size() <= n_particles / 100;
      }
    };

    /// The BondProblems of @p family and @p bonds, among the particles @p needs_bonds keeps.
    template <typename Filter>
    BondProblems
    bond_problems(const Particles &particles, const Family &family, const Bonds &bonds, const Filter &needs_bonds)
    {
      return {needs_bonds(particles_without_bonds(family, bonds)),
              needs_bonds(particles_without_shear_stiffness(particles, family, bonds))};
    }

    /**
     * The smallest horizon factor m on a grid of 0.01, from @p from on, at
     * which the set-up accepts the bonds (bond_problems()), for the hint of a
     * refused horizon; NaN when none is before check_horizon() refuses the
     * horizon (larger than the body, or beyond the memory). The grid is
     * searched by doubling the step, then bisecting, one family per trial; a
     * trial's horizon is what Peridynamics/Horizon factor = m gives.
     */
    template <typename Filter>
    double
    accepted_horizon_factor(const Particles &particles, const scene::Material &material, const Parameters &parameters,
                            const double from, const Filter &needs_bonds)
    {
      const double dx_r = particles.reference_spacing();
      // a trial that check_horizon() refuses (larger than the body, beyond the memory) ends the search
      const auto affordable = [&](const long k) {
        try
          {
            check_horizon(particles, k / 100. * dx_r, "");
            return true;
          }
        catch (const InputError &)
          {
            return false;
          }
      };
      const auto accepted = [&](const long k) {
        const double       delta  = k / 100. * dx_r;
        const Family       family = build_family(particles, delta);
        const Micromodulus micromodulus(parameters.micromodulus, material.youngs_modulus, material.thickness, delta);
        const Bonds        bonds = make_bonds(particles, family, micromodulus, parameters.partial_volume);
        return bond_problems(particles, family, bonds, needs_bonds).accepted(particles.size());
      };
      long refused = static_cast<long>(std::floor(from * 100)), step = 1;
      for (;; refused += step, step *= 2)
        if (!affordable(refused + step))
          return std::numeric_limits<double>::quiet_NaN();
        else if (accepted(refused + step))
          break;
      // refused + step is accepted, refused is not (or is the start): bisect
      while (step > 1)
        {
          step /= 2;
          if (!accepted(refused + step))
            refused += step;
        }
      return (refused + 1) / 100.;
    }
  } // namespace

  std::vector<std::pair<unsigned int, unsigned int>>
  fe_links(const dealii::Triangulation<2> &tria, const Particles &particles, const std::vector<std::uint8_t> &fe_cells)
  {
    // each flagged cell's particle linked to that of the first flagged cell seen at each of its vertices
    std::vector<std::pair<unsigned int, unsigned int>> links;
    if (fe_cells.empty())
      return links;
    constexpr unsigned int    none = std::numeric_limits<unsigned int>::max();
    std::vector<unsigned int> first(tria.n_vertices(), none);
    for (const auto &cell : tria.active_cell_iterators())
      if (const unsigned int c = cell->active_cell_index(); fe_cells[c])
        for (const unsigned int v : cell->vertex_indices())
          {
            unsigned int &f = first[cell->vertex_index(v)];
            if (f == none)
              f = c;
            else if (f != c)
              links.emplace_back(particles.particle_of_cell[f], particles.particle_of_cell[c]);
          }
    return links;
  }

  Model::Model(const dealii::Triangulation<2> &tria, const scene::Material &material, const Parameters &parameters,
               const FractureParameters &fracture, const scene::Loads &loads, std::ostream &log,
               const std::vector<std::uint8_t> &fe_cells)
    : particles(make_particles(tria, material.thickness))
    , constraints(tria, particles, loads.displacements, loads.layer_depth)
  {
    AssertThrow(fe_cells.empty() || fe_cells.size() == tria.n_active_cells(),
                dealii::ExcMessage("pd::Model: one FE flag per active cell"));
    links = fe_links(tria, particles, fe_cells);
    // the particles of fe_cells need no bond of their own
    const auto needs_bonds = [&](const std::vector<unsigned int> &list) {
      std::vector<unsigned int> kept;
      for (const unsigned int i : list)
        if (fe_cells.empty() || !fe_cells[particles.cell[i]])
          kept.push_back(i);
      return kept;
    };
    const double dx_r  = particles.reference_spacing();
    const double delta = parameters.horizon_for(dx_r);
    if (particles.size() < 2)
      throw InputError("the mesh has a single cell, so a single particle: PD needs particles to bond; refine "
                       "it (Mesh/Global refinements) or give it more cells");
    if (constraints.dofs().size() == 2 * particles.size())
      throw InputError(loads.displacements.front().where + ": the prescribed displacements hold every particle (" +
                       std::to_string(particles.size()) + " of " + std::to_string(particles.size()) +
                       "), so nothing is left to solve; use a smaller Loads/Layer depth or a finer mesh");
    check_horizon(particles, delta, parameters.horizon_origin);
    family = build_family(particles, delta);
    const Micromodulus micromodulus(parameters.micromodulus, material.youngs_modulus, material.thickness, delta);
    peak_micromodulus = micromodulus.peak();
    if (!(std::isnormal(peak_micromodulus) && peak_micromodulus > 0 && std::isnormal(1 / peak_micromodulus)))
      {
        std::ostringstream message;
        message << parameters.horizon_origin << ": the micromodulus peak c0 = " << peak_micromodulus
                << " (E = " << material.youngs_modulus << " Pa, t = " << material.thickness << " m, horizon " << delta
                << " m) is outside the range of floating-point numbers";
        throw InputError(message.str());
      }
    bonds = make_bonds(particles, family, micromodulus, parameters.partial_volume);

    const auto problems = bond_problems(particles, family, bonds, needs_bonds);
    if (!problems.accepted(particles.size()))
      {
        // the hint names a horizon factor the set-up accepts (both rules below)
        const bool         lonely = !problems.lonely.empty();
        const unsigned int i      = lonely ? problems.lonely.front() : problems.soft.front();
        const double enough = lonely ? std::max(horizon_factor_for_bonds(tria, particles), delta / dx_r) : delta / dx_r;
        const double hint   = std::isfinite(enough) ?
                                accepted_horizon_factor(particles, material, parameters, enough, needs_bonds) :
                                enough;
        std::ostringstream message;
        message << parameters.horizon_origin << ": ";
        if (lonely)
          message << "the horizon " << delta << " m (m = " << delta / dx_r << ") leaves " << problems.lonely.size()
                  << " of " << particles.size() << " particles without a bond (the first: particle " << i << " at ("
                  << particles.position[2 * i] << ", " << particles.position[2 * i + 1] << "))";
        else
          // a region of particles without shear stiffness is a mechanism (a
          // square lattice at m < 2.51 with the Huang kernel): no solver can relax it
          message << "with the horizon " << delta << " m (m = " << delta / dx_r << ") the bonds of "
                  << problems.soft.size() << " of " << particles.size()
                  << " particles lie along two directions only (the first: particle " << i << " at ("
                  << particles.position[2 * i] << ", " << particles.position[2 * i + 1]
                  << ")), so they have no shear stiffness and the model is a mechanism";
        if (std::isfinite(hint))
          message << "; m >= " << hint << " would do" << (lonely ? "" : ", or the constant micromodulus");
        else if (lonely && !std::isfinite(enough))
          message << "; a cell of the mesh shares no vertex with any other: the mesh is not connected there";
        else
          message << "; no horizon factor the body and the memory allow would do";
        throw InputError(message.str());
      }
    if (!problems.soft.empty())
      log << "  note: " << problems.soft.size() << " particles have no shear stiffness of their own\n";

    correction = apply_stiffness_correction(parameters.correction, particles, family, material.youngs_modulus, bonds);
    if (correction.applied)
      log << "  stiffness correction '" << parameters.correction << "': bond factors " << correction.min_factor
          << " .. " << correction.max_factor
          << (correction.n_limited > 0 ? ", limited at " + std::to_string(correction.n_limited) + " particles" : "")
          << "\n";

    const bool paper = fracture.critical_stretch == CriticalStretch::paper;
    critical_stretch = micromodulus.critical_stretch(material.fracture_energy, paper);
    if (fracture.enabled)
      {
        reverse = reverse_entries(family);
        // the bond law (doc/theory.md §3.2, §3.3), on the corrected bonds before the pre-cracks
        law = BondLaw::brittle(critical_stretch, family.n_entries());
        if (fracture.critical_stretch == CriticalStretch::discrete)
          law.critical =
            discrete_critical_stretch(particles, family, bonds, reverse, material.fracture_energy, critical_stretch);
        if (fracture.bilinear)
          {
            law.kind            = BondLaw::Kind::bilinear;
            law.softening_ratio = fracture.softening_ratio;
            law.peak_stretch    = fracture.tensile_strength / material.youngs_modulus;
            law.teeth           = fracture.teeth;
            bonds.kappa.assign(family.n_entries(), 0.);
            bonds.undamaged_stiffness = bonds.stiffness;
          }
      }
    if (!fracture.no_fail_zones.empty())
      {
        unbreakable.assign(particles.size(), 0);
        for (const auto &zone : fracture.no_fail_zones)
          {
            const auto layer = boundary_layer(tria, particles, zone.boundary, zone.depth);
            for (unsigned int i = 0; i < particles.size(); ++i)
              unbreakable[i] |= layer[i];
          }
      }
    if (!fracture.pre_cracks.empty())
      {
        for (const auto &crack : fracture.pre_cracks)
          {
            precut.emplace_back();
            const std::size_t cut = cut_bonds(particles, family, {crack}, bonds, &precut.back());
            if (cut == 0)
              throw InputError("Fracture/Pre-cracks: the pre-crack from " + scene::point_text(crack.front()) + " to " +
                               scene::point_text(crack.back()) +
                               " cuts no intact bond: it lies outside the body, in a hole, or on an earlier pre-crack");
            n_precut += cut;
          }
        log << "  pre-cracks: " << fracture.pre_cracks.size() << " polylines cut " << n_precut << " bonds\n";
      }
    if (fracture.enabled)
      {
        log << "  fracture: critical stretch s0 = " << critical_stretch << " (G0 = " << material.fracture_energy
            << " J/m^2" << (paper ? ", the paper's constant" : "") << ")\n";
        const auto [low, high] = std::minmax_element(law.critical.begin(), law.critical.end());
        if (fracture.critical_stretch == CriticalStretch::discrete && low != law.critical.end())
          log << "  fracture: discrete calibration, s* = " << *low << " .. " << *high << " (" << *low / critical_stretch
              << " .. " << *high / critical_stretch << " s0)\n";
        if (fracture.bilinear)
          {
            if (law.peak_stretch > 0 && low != law.critical.end() && law.peak_stretch >= *low)
              throw InputError("Fracture/Tensile strength = " + scene::to_text(fracture.tensile_strength) +
                               " Pa gives s_p = f_t / E = " + scene::to_text(law.peak_stretch) +
                               ", not below the smallest critical stretch s* = " + scene::to_text(*low) +
                               ": the bond would break before it softens; use a lower strength, at most " +
                               scene::to_text(*low * material.youngs_modulus) + " Pa, or the softening ratio");
            log << "  fracture: bilinear bonds, "
                << (law.peak_stretch > 0 ?
                      "s_p = f_t / E = " + scene::to_text(law.peak_stretch) + ", s_f = s*^2 / s_p" :
                      "s_p = " + scene::to_text(law.softening_ratio) + " s*, s_f = s* / " +
                        scene::to_text(law.softening_ratio))
                << (law.teeth > 0 ? ", a saw-tooth of " + std::to_string(law.teeth) + " teeth" : std::string()) << "\n";
          }
      }

    body_force = traction_body_force(tria, particles, loads.tractions);
    check_pieces(loads);
    std::size_t force_bonds = 0;
    for (const double k : bonds.stiffness)
      force_bonds += k > 0;
    log << "  peridynamics: " << particles.size() << " particles, dx_r = " << dx_r << " m, horizon = " << delta
        << " m (m = " << delta / dx_r << "), " << family.n_entries() / 2 << " bonds, " << std::setprecision(3)
        << static_cast<double>(force_bonds) / particles.size() << std::setprecision(6)
        << " force-carrying family members per particle, " << constraints.dofs().size() << " prescribed DOFs\n";
  }

  void
  Model::check_pieces(const scene::Loads &loads) const
  {
    std::vector<std::uint8_t> held(2 * particles.size(), 0);
    for (const unsigned int d : constraints.dofs())
      held[d] = 1;
    std::vector<double> force(body_force.size());
    double              total = 0;
    for (std::size_t d = 0; d < force.size(); ++d)
      {
        force[d] = body_force[d] * particles.volume[d / 2];
        total += std::abs(force[d]);
      }
    unsigned int n      = 0;
    auto         of     = connected_pieces(family, bonds.stiffness, n, links);
    const Pieces pieces = describe_pieces(particles, std::move(of), n, held, force);
    for (unsigned int k = 0; k < pieces.size(); ++k)
      {
        const Piece &p = pieces.list[k];
        if (p.held || (loads.pure_traction() && k == pieces.largest) || !(p.driving_force > 1e-6 * total))
          continue;
        std::ostringstream message;
        if (pieces.size() == 1)
          // doc/theory.md §13: an elastic body on supports that leave a rigid motion free is a mechanism
          message << loads.displacements.front().where << ": the supports leave the body free to make "
                  << rigid_motion_text(p.driven_motion, p.centre, p.length)
                  << ", and the load (Loads/Traction) drives it along that motion, so it has no equilibrium; hold "
                     "that motion too (e.g. with a second support) or load the body so that it does no work along it";
        else
          message << (n_precut > 0 ? "Fracture/Pre-cracks: the pre-cracks cut the body into " :
                                     "the bonds join the mesh's cells into ")
                  << pieces.size() << " pieces, and the piece of " << p.size << " particles (the first at ("
                  << particles.position[2 * p.first] << ", " << particles.position[2 * p.first + 1] << ")) is "
                  << (p.supported ? "held only partly" : "not held") << " but loaded: it has no equilibrium";
        throw InputError(message.str());
      }
  }
} // namespace pdfe::pd
