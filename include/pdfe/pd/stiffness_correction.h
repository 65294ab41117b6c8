#pragma once

#include <pdfe/pd/bonds.h>
#include <pdfe/pd/family.h>
#include <pdfe/pd/particles.h>

#include <string>

namespace pdfe::pd
{
  /**
   * Corrections of the bond stiffnesses so that the discrete PD model has the
   * continuum's elastic energy under uniform strain (beyond the paper).
   */
  enum class StiffnessCorrection
  {
    none,    ///< the paper's model
    energy,  ///< Madenci & Oterkus (doc/theory.md §2): exact under eps_xx and eps_yy
    tensor   ///< per particle, the whole elastic tensor: exact under any uniform strain
  };

  /// "none|energy|tensor", for Patterns::Selection.
  std::string
  stiffness_correction_names();
  StiffnessCorrection
  stiffness_correction_kind(const std::string &name);
  std::string
  name(StiffnessCorrection kind);

  /// What a correction did.
  struct CorrectionReport
  {
    double       min_factor = 1, max_factor = 1;  ///< range of the bond factors
    unsigned int n_limited  = 0;  ///< tensor: particles whose fit was limited to keep bonds stiff
  };

  /**
   * Scales every bond's stiffness by its correction factor (none: nothing).
   *
   * energy (doc/theory.md §2): with the uniform strains eps_xx = 1e-3 and eps_yy = 1e-3
   * applied separately, g_i^a = W_cont / W_i^a, W_cont = E eps^2 / (2 (1 - nu^2)),
   * nu = 1/3; a bond is scaled by [cos^2/G_x^2 + sin^2/G_y^2]^(-1/2),
   * G_a = (g_i^a + g_j^a)/2.
   *
   * tensor: the linearised energy of particle i under a uniform strain eps is
   * 1/4 sum_j w_j (n_j . eps . n_j)^2, w_j = stiffness_ij |xi_ij|^2, so its
   * elastic tensor is fixed by the angular moments of w: the continuum
   * (plane stress, nu = 1/3) has sum_j w_j = 6 E and no harmonics of order
   * 2 and 4. Each particle gets the factor f_i(theta) = a0 + a1 cos 2theta +
   * b1 sin 2theta + a2 cos 4theta + b2 sin 4theta that gives its family
   * exactly these moments (least squares where the family cannot resolve
   * them, e.g. four bonds); a bond takes (f_i + f_j)/2. Where the fit would
   * take a bond below 1/4 or above 4 times the scalar factor 6 E / sum w, it
   * is blended toward that scalar factor, so that every bond stays stiff and
   * no nearly weightless bond is made to carry the correction.
   */
  CorrectionReport
  apply_stiffness_correction(StiffnessCorrection kind,
                             const Particles    &particles,
                             const Family       &family,
                             double              youngs_modulus,
                             Bonds              &bonds);
} // namespace pdfe::pd
