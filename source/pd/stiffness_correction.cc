#include <pdfe/pd/distributed.h>
#include <pdfe/pd/stiffness_correction.h>

#include <deal.II/base/mpi.h>

#include <algorithm>
#include <limits>

namespace pdfe::pd
{
  CorrectionReport
  apply_stiffness_correction(const std::string &correction, const Particles &particles, const Family &family,
                             const double youngs_modulus, Bonds &bonds, const Halo *halo)
  {
    CorrectionReport          report;
    const std::vector<double> factor = StiffnessCorrectionRegistry::create(correction)
                                         ->bond_factors(particles, family, youngs_modulus, bonds, report, halo);
    // a rank without bonds has no factors where the others have some
    bool applied = !factor.empty();
    if (halo != nullptr)
      {
        report.n_limited = dealii::Utilities::MPI::sum(report.n_limited, halo->communicator());
        applied          = dealii::Utilities::MPI::logical_or(applied, halo->communicator());
      }
    if (!applied)
      return report;
    report.applied    = true;
    report.min_factor = std::numeric_limits<double>::max();
    report.max_factor = 0;
    for (std::size_t b = 0; b < factor.size(); ++b)
      if (bonds.stiffness[b] > 0)
        {
          bonds.stiffness[b] = static_cast<float>(bonds.stiffness[b] * factor[b]);
          report.min_factor  = std::min(report.min_factor, factor[b]);
          report.max_factor  = std::max(report.max_factor, factor[b]);
        }
    if (halo != nullptr)
      {
        report.min_factor = dealii::Utilities::MPI::min(report.min_factor, halo->communicator());
        report.max_factor = dealii::Utilities::MPI::max(report.max_factor, halo->communicator());
      }
    return report;
  }
} // namespace pdfe::pd

PDFE_INSTANTIATE_REGISTRY(pdfe::Registry<pdfe::pd::StiffnessCorrection>)
