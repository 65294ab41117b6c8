#pragma once

#include <pdfe/pd/fracture.h>
#include <pdfe/pd/model.h>
#include <pdfe/pd/pieces.h>

#include <cstdint>
#include <string>
#include <vector>

namespace pdfe::pd
{
  /**
   * The PD model under its loads as bonds break (doc/theory.md §12-§13):
   * the load at load factor 1 (pieces that came loose as debris lose
   * theirs), the held degrees of freedom, the bonds broken so far with their
   * energy, and whether the specimen has failed. Both solvers break bonds
   * and check the pieces through it, so that the rules are written once.
   */
  class LoadedBody
  {
  public:
    /**
     * @param breaking bonds break at the critical stretch (Fracture/Enabled)
     * @param free_body a body without supports (pure traction): its largest
     *   piece is held by the gauge of the solvers (no rigid motion)
     */
    LoadedBody(Model &model, bool breaking, bool free_body);

    Model     &model;     ///< the model whose bonds break
    const bool breaking;  ///< bonds break at the critical stretch
    const bool free_body; ///< no supports: the gauge holds the largest piece
    /// the stretch that decides breaking: the implicit solver's is the linearised one
    Kinematics kinematics = Kinematics::nonlinear;

    std::vector<double>       load;                  ///< body force density at load factor 1 [N/m^3], 2 per particle
    std::vector<std::uint8_t> held;                  ///< per degree of freedom: prescribed
    std::size_t               broken_bonds      = 0; ///< force-carrying pairs broken in loading
    double                    dissipated_energy = 0; ///< their energy when they broke [J]
    double                    fracture_work     = 0; ///< their energy at the critical stretch [J]
    unsigned int              n_pieces          = 1; ///< pieces of the body
    bool                      specimen_failed   = false; ///< a piece is free and loaded: no equilibrium
    std::string               specimen_failure;          ///< how, one line
    std::vector<std::size_t>  last_broken;               ///< the entries the last break_bonds() broke
    /// every force-carrying pair broken in loading, as its entry (i, j) with i < j, in order
    std::vector<std::size_t> crack_bonds;

    /// The values of model.constraints.dofs() at load factor @p factor.
    std::vector<double>
    held_values(double factor) const;

    /// The held values are the load factor times their values at 1 (so is the load).
    bool
    proportional() const;

    /**
     * Breaks the bonds above the critical stretch under @p u (all, or the
     * @p max_count most stretched); returns how many force-carrying pairs.
     * Their energy at breaking is counted times @p energy_scale (the
     * sequentially linear analysis breaks past the peak at a scaled load).
     * Nothing without `breaking`.
     */
    std::size_t
    break_bonds(const std::vector<double> &u, std::size_t max_count = 0, double energy_scale = 1);
    /// break_bonds() with the candidates found (pd::overstretched(), on the ranks' shares: doc/theory.md §18.6).
    std::size_t
    break_bonds(std::vector<Overstretched> candidates, std::size_t max_count = 0, double energy_scale = 1);

    /**
     * After bonds broke: the pieces of the body. A piece that its supports
     * do not hold (and, for a free body, not the largest) of at most
     * max(10, N/200) particles is debris and loses its load; a larger one
     * that the load drives along a rigid motion it is free to make has no
     * equilibrium: the specimen has failed (returns false, with the reason in
     * specimen_failure). @p load_changed is set when debris lost its load.
     */
    bool
    check_pieces(double factor, bool &load_changed);

    /**
     * Sequentially linear analysis: releases every unloaded, unheld particle
     * whose intact bonds lie along one line (a mechanism of the linear
     * stiffness): its last bonds break, their energy under @p u counted as
     * dissipated. Repeated, as a release can leave another one hanging.
     */
    void
    release_hanging(const std::vector<double> &u);

    /// Releases particle @p i (see release_hanging()).
    void
    release(unsigned int i, const std::vector<double> &u);

    /// True when particle @p i carries load or a held degree of freedom.
    bool
    loaded_or_held(unsigned int i) const;

    /// The pieces now, with their holds and driving forces.
    Pieces
    pieces() const;

  private:
    std::vector<double> held_at_0, held_at_1;
    bool                held_linear = true; ///< the held values are linear in the load factor
    double              total_load  = 0;    ///< sum |f_i| at load factor 1 [N]
  };
} // namespace pdfe::pd
