#pragma once

#include <pdfe/pd/bonds.h>
#include <pdfe/pd/family.h>
#include <pdfe/pd/fracture.h>
#include <pdfe/pd/fracture_parameters.h>
#include <pdfe/pd/loading.h>
#include <pdfe/pd/parameters.h>
#include <pdfe/pd/particles.h>
#include <pdfe/pd/stiffness_correction.h>
#include <pdfe/scene/loads.h>
#include <pdfe/scene/material.h>

#include <deal.II/grid/tria.h>

#include <cstdint>
#include <iosfwd>
#include <utility>
#include <vector>

namespace pdfe::pd
{
  /**
   * Per cell of @p fe_cells (1: flagged; empty: none), the pairs of particles
   * of flagged cells that share a vertex, enough to join each connected set
   * of them in one piece (Model::links).
   */
  std::vector<std::pair<unsigned int, unsigned int>>
  fe_links(const dealii::Triangulation<2> &tria, const Particles &particles, const std::vector<std::uint8_t> &fe_cells);

  /**
   * The PD model of a scene on its mesh: particles at the barycentres, their
   * families, the (corrected) bonds, the body force of the tractions and the
   * particles that follow prescribed displacements. Building it checks that
   * the horizon gives every particle a bond and does not leave a mechanism
   * (InputError otherwise, naming the horizon's origin and what would do).
   * The pre-cracks are cut after the stiffness correction (a crack face is
   * a free surface, not a defect to correct).
   * Not copyable: the constraints refer to the particles.
   */
  class Model
  {
  public:
    /**
     * @param fe_cells per active cell, 1 for a cell that stays FE in a
     *   hybrid whatever happens (an adaptive hybrid's cells coarser than its
     *   PD resolution, doc/theory.md §17.10): its particle may have no bond,
     *   and it is in one piece with the others of them that share a vertex
     *   with it (links). Empty: none.
     */
    Model(const dealii::Triangulation<2> &tria, const scene::Material &material, const Parameters &parameters,
          const FractureParameters &fracture, const scene::Loads &loads, std::ostream &log,
          const std::vector<std::uint8_t> &fe_cells = {});
    Model(const Model &) = delete;
    Model &
    operator=(const Model &) = delete;

    Particles               particles;             ///< at the cell barycentres
    Family                  family;                ///< the family of every particle
    Bonds                   bonds;                 ///< stiffness and state of every family entry
    double                  peak_micromodulus = 0; ///< c0
    CorrectionReport        correction;            ///< what the stiffness correction did
    std::vector<double>     body_force;            ///< at load factor 1, 2 per particle
    DisplacementConstraints constraints;           ///< the particles that follow prescribed displacements

    // fracture
    double                    critical_stretch = 0; ///< s0 of Material/Fracture energy (the continuum's)
    BondLaw                   law;                  ///< how each bond fails (with fracture; doc/theory.md §3.2)
    std::vector<unsigned int> reverse;              ///< the family entry (j, i) of each (i, j); with fracture only
    std::vector<std::uint8_t> unbreakable;          ///< per particle: in a no-fail zone (empty: none)
    std::size_t               n_precut = 0;         ///< bonds (pairs) cut by the pre-cracks
    /// per pre-crack (in the order of Fracture/Pre-cracks), the family entries it cut (both directions)
    std::vector<std::vector<std::size_t>> precut;
    /// pairs of particles in one piece whatever their bonds (the FE cells of a hybrid sharing a vertex)
    std::vector<std::pair<unsigned int, unsigned int>> links;

  private:
    /// InputError when the load drives a piece (after the pre-cracks) along a rigid motion its supports leave
    /// free: the whole body on too few supports, or a piece the pre-cracks cut off (doc/theory.md §13).
    void
    check_pieces(const scene::Loads &loads) const;
  };
} // namespace pdfe::pd
