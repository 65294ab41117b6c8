// probe_model N M: per-array memory of the PD model of benchmarks/memory/square.prm, from the
// pdfe library: counts, element sizes and measured RSS growth per step.
//   (N x N cells, horizon factor M; run it on one core: taskset -c 0)
#include <pdfe/pd/bonds.h>
#include <pdfe/pd/family.h>
#include <pdfe/pd/force.h>
#include <pdfe/pd/fracture.h>
#include <pdfe/pd/micromodulus.h>
#include <pdfe/pd/particles.h>

#include <deal.II/base/data_out_base.h>
#include <deal.II/base/mpi.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/tria.h>

#include <malloc.h>
#include <cstdio>
#include <fstream>
#include <string>

using namespace pdfe;

static double
status_kib(const char *field)
{
  std::ifstream in("/proc/self/status");
  std::string   line;
  while (std::getline(in, line))
    if (line.rfind(std::string(field) + ":", 0) == 0)
      return std::stod(line.substr(std::string(field).size() + 1));
  return 0;
}
static double
rss()
{
  malloc_trim(0);
  return status_kib("VmRSS") * 1024;
}
static void
reset_hwm()
{
  std::ofstream("/proc/self/clear_refs") << "5";
}
static double
hwm()
{
  return status_kib("VmHWM") * 1024;
}

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const unsigned int                       side = argc > 1 ? std::stoi(argv[1]) : 1000;
  const double                             m    = argc > 2 ? std::stod(argv[2]) : 3;
  std::printf("sizeof(Patch<2,2>) = %zu\n", sizeof(dealii::DataOutBase::Patch<2, 2>));
  double r = rss(), r0 = r;
  auto   step = [&](const char *what, double per) {
    const double now = rss();
    std::printf("%-44s RSS +%8.1f MiB  %7.1f B/particle\n", what, (now - r) / 1048576, (now - r) / per);
    r = now;
  };
  reset_hwm();
  dealii::Triangulation<2> tria;
  dealii::GridGenerator::subdivided_hyper_rectangle(tria, {side, side}, dealii::Point<2>(0, 0), dealii::Point<2>(1, 1),
                                                    true);
  dealii::GridTools::distort_random(0.25, tria, true, 1);
  const double n = tria.n_active_cells();
  std::printf("mesh build transient peak above the start: %.1f B/cell\n", (hwm() - r0) / n);
  step("Triangulation", n);
  reset_hwm();
  const pd::Particles particles = pd::make_particles(tria, 1e-3);
  std::printf("make_particles transient peak above the mesh: %.1f B/particle\n", (hwm() - r) / n);
  step("Particles", n);
  const double delta = m * particles.reference_spacing();
  reset_hwm();
  const double before_family = r;
  pd::Family   family        = pd::build_family(particles, delta);
  const double family_peak   = hwm();
  {
    const double untrimmed = status_kib("VmRSS") * 1024;
    const double trimmed   = rss();
    std::printf("after build_family: RSS %.1f B/particle above its start without malloc_trim, %.1f with\n",
                (untrimmed - before_family) / n, (trimmed - before_family) / n);
  }
  step("Family (CSR)", n);
  std::printf("build_family transient peak above its start: %.1f B/particle (the CSR itself included)\n",
              (family_peak - before_family) / n);
  const double           entries = family.n_entries();
  const pd::Micromodulus c("huang", 30e9, 1e-3, delta);
  pd::Bonds              bonds = pd::make_bonds(particles, family, c, pd::PartialVolume::paper);
  step("Bonds (stiffness, intact)", n);
  const auto reverse = pd::reverse_entries(family);
  step("reverse entries", n);
  pd::ForceKernel kernel(particles, family, bonds);
  step("ForceKernel (SELL-8 copy)", n);
  std::size_t carrying = 0;
  for (const float k : bonds.stiffness)
    carrying += k > 0;
  std::printf("particles %.0f, entries %.0f (%.3f per particle), force-carrying %.3f per particle (%.1f %%), "
              "stored in the kernel %.3f per particle (padding %.1f %% of the entries)\n",
              n, entries, entries / n, carrying / n, 100. * carrying / entries, kernel.n_stored() / n,
              100. * (kernel.n_stored() - entries) / entries);
  // the kernel with the force-carrying entries only (what a kernel without them would store)
  {
    std::size_t stored = 0;
    for (std::size_t s = 0; s * 8 < n; ++s)
      {
        std::size_t w = 0;
        for (std::size_t i = s * 8; i < std::min<std::size_t>(n, (s + 1) * 8); ++i)
          {
            std::size_t k = 0;
            for (std::size_t b = family.offsets[i]; b < family.offsets[i + 1]; ++b)
              k += bonds.stiffness[b] > 0;
            w = std::max(w, k);
          }
        stored += 8 * w;
      }
    std::printf("a kernel of the force-carrying entries only would store %.3f per particle (padding %.1f %%)\n",
                stored / n, 100. * (stored - carrying) / carrying);
  }
  std::printf("vertices %u (%.4f per cell)\n", tria.n_vertices(), tria.n_vertices() / n);
  std::printf("total above the start: %.1f B/particle\n", (r - r0) / n);
  return 0;
}
