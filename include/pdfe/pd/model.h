#pragma once

#include <pdfe/pd/bonds.h>
#include <pdfe/pd/family.h>
#include <pdfe/pd/loading.h>
#include <pdfe/pd/parameters.h>
#include <pdfe/pd/particles.h>
#include <pdfe/pd/stiffness_correction.h>
#include <pdfe/scene/loads.h>
#include <pdfe/scene/material.h>

#include <deal.II/grid/tria.h>

#include <iosfwd>

namespace pdfe::pd
{
  /**
   * The PD model of a scene on its mesh: particles at the barycentres, their
   * families, the (corrected) bonds, the body force of the tractions and the
   * particles that follow prescribed displacements. Building it checks that
   * the horizon gives every particle a bond and does not leave a mechanism
   * (InputError otherwise, naming the horizon's origin and what would do).
   * Not copyable: the constraints refer to the particles.
   */
  class Model
  {
  public:
    Model(const dealii::Triangulation<2> &tria,
          const scene::Material          &material,
          const Parameters               &parameters,
          const scene::Loads             &loads,
          std::ostream                   &log);
    Model(const Model &) = delete;
    Model &
    operator=(const Model &) = delete;

    Particles                particles;
    Family                   family;
    Bonds                    bonds;
    double                   peak_micromodulus = 0;  ///< c0
    CorrectionReport         correction;
    std::vector<double>      body_force;  ///< at load factor 1, 2 per particle
    DisplacementConstraints  constraints;
  };
} // namespace pdfe::pd
